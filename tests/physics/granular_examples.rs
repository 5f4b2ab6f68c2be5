//! Issue #20, the commands LAMMPS's granular examples lean on, live against Debian's
//! `lmp` (29 Sep 2021): `velocity ... loop geom` bit for bit, and the words of
//! `pair_style hybrid`'s errors (lmp-rs exits 2 with LAMMPS's message).

use crate::support::live_deck;

use live_deck::{
    compare, lines_with, run_lmp, run_lmp_2025, run_lmp_any, run_rs, run_rs_2025, EXACT,
};

fn files(deck: &str) -> Vec<(String, String)> {
    vec![("in.deck".to_string(), deck.to_string())]
}

/// Velocities from `velocity all create ... loop geom` (and a group, a 2-d box, the
/// Gaussian distribution), dumped at step 0 with every digit.
#[test]
fn velocity_loop_geom_matches_lammps() {
    for (dim, dist, group) in [
        ("3", "uniform", "all"),
        ("3", "gaussian", "low"),
        ("2", "gaussian", "all"),
        ("2", "uniform", "low"),
    ] {
        let (z, lattice) = if dim == "2" {
            ("-0.5 0.5", "sq")
        } else {
            ("0 5", "sc")
        };
        let deck = format!(
            "units lj\natom_style sphere\ndimension {dim}\nboundary p p p\n\
             region box block 0 6 0 6 {z}\ncreate_box 1 box\nlattice {lattice} 1.0\n\
             create_atoms 1 box\nset type 1 diameter 0.9 density 1.3\n\
             region lowr block INF INF 0 3 INF INF\ngroup low region lowr\n\
             velocity {group} create 1.7 4928459 loop geom dist {dist}\n\
             comm_modify vel yes\npair_style gran/hooke 1000 NULL 10 NULL 0.5 1\npair_coeff * *\n\
             fix 1 all nve/sphere\n\
             dump d all custom 1 dump.v id x y z vx vy vz\n\
             dump_modify d format float %.17g sort id\n\
             thermo_style custom step ke\nthermo_modify format float %.17g\nrun 0\n"
        );
        let lmp = run_lmp(&files(&deck), "in.deck", &[]);
        let rs = run_rs(&files(&deck), "in.deck", &[]);
        if let Err(report) = compare(&lmp, &rs, EXACT) {
            panic!("loop geom ({dim}-d, {dist}, {group}) differs from lmp:\n{report}");
        }
    }
}

/// Each bad `pair_style hybrid` deck: lmp stops with `message`; lmp-rs exits 2 naming it.
#[test]
fn hybrid_errors_use_lammps_words() {
    let head = "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4\ncreate_box 3 box\n";
    let cases: &[(&str, &str)] = &[
        (
            "pair_style hybrid gran/hooke 1 NULL 1 NULL 0.5 1 hybrid/overlay\n",
            "Pair style hybrid cannot have hybrid as an argument",
        ),
        (
            "pair_style hybrid gran/hooke 1 NULL 1 NULL 0.5 1 none\n",
            // `none` is no pair style name to LAMMPS: gran/hooke gets it as a setting
            "Illegal pair_style command",
        ),
        (
            "pair_style hybrid gran/hooke 1 NULL 1 NULL 0.5 1\npair_coeff * * gran/hertz/history\n",
            "Pair coeff for hybrid has invalid style: gran/hertz/history",
        ),
        (
            "pair_style hybrid gran/hooke 1 NULL 1 NULL 0.5 1 gran/hooke/history 1 NULL 1 NULL 0.5 1\n\
             pair_coeff * * gran/hooke\ncomm_modify vel yes\nrun 0\n",
            "Pair hybrid sub-style is not used",
        ),
        (
            "pair_style hybrid gran/hooke 1 NULL 1 NULL 0.5 1 gran/hooke/history 1 NULL 1 NULL 0.5 1\n\
             pair_coeff 1 1 gran/hooke\npair_coeff 2 3 gran/hooke/history\ncomm_modify vel yes\nrun 0\n",
            "All pair coeffs are not set",
        ),
    ];
    for (body, message) in cases {
        let deck = format!("{head}{body}");
        let lmp = run_lmp_any(&files(&deck), "in.deck");
        assert!(
            lmp.log.contains(&format!("ERROR: {message}")),
            "lmp no longer says '{message}' for:\n{body}\n{}",
            lmp.log
        );
        let rs = run_rs(&files(&deck), "in.deck", &[]);
        assert_eq!(rs.code, Some(2), "{body}: lmp-rs exit code\n{}", rs.stderr);
        assert!(
            rs.stderr.contains(message),
            "{body}: lmp-rs's error does not say '{message}':\n{}",
            rs.stderr
        );
    }
}

/// `region cone` as create_atoms's region, LAMMPS 2021's bound quirks included (`hi`
/// is the box edge when `lo` is EDGE; a y-axis cone's `hi INF` is the box edge): the
/// atoms created are lmp's, position for position.
#[test]
fn cone_regions_fill_like_lammps() {
    for cone in [
        "z 0.5 -0.5 1 3.5 EDGE 2",
        "y 0 0 3 0.5 -3 INF",
        "x 1 1 0 2.5 INF 4 side out",
        "z 0 0 2 2 -2 2 units lattice",
        "x 0 0.5 2.5 1 EDGE EDGE open 2",
    ] {
        let deck = format!(
            "units lj\natom_style sphere\nboundary p p p\nregion box block -5 5 -5 5 -5 5\n\
             create_box 1 box\nlattice sc 0.8\nregion c cone {cone}\ncreate_atoms 1 region c\n\
             dump d all custom 1 dump.c id x y z\ndump_modify d format float %.17g sort id\n\
             thermo_style custom step atoms\nrun 0\n"
        );
        let lmp = run_lmp(&files(&deck), "in.deck", &[]);
        let rs = run_rs(&files(&deck), "in.deck", &[]);
        if let Err(report) = compare(&lmp, &rs, EXACT) {
            panic!("create_atoms in cone {cone} differs from lmp:\n{report}");
        }
    }
}

/// Bad `region cone` lines: lmp's words, exit 2.
#[test]
fn cone_errors_use_lammps_words() {
    let head = "units lj\natom_style sphere\nregion box block -5 5 -5 5 -5 5\ncreate_box 1 box\n";
    for (line, message) in [
        (
            "region c cone z 0 0 1 2 -1 1 open 4",
            "Invalid region cone open setting",
        ),
        (
            "region c cone w 0 0 1 2 -1 1",
            "Illegal region cylinder command",
        ),
        (
            "region c cone z 0 0 -1 2 -1 1",
            "Illegal radius in region cone command",
        ),
        (
            "region c cone z 0 0 0 0 -1 1",
            "Illegal radius in region cone command",
        ),
        (
            "region c cone z 0 0 1 2 1 1",
            "Illegal cone length in region cone command",
        ),
    ] {
        let deck = format!("{head}{line}\n");
        let lmp = run_lmp_any(&files(&deck), "in.deck");
        assert!(
            lmp.log.contains(&format!("ERROR: {message}")),
            "lmp no longer says '{message}' for {line}:\n{}",
            lmp.log
        );
        let rs = run_rs(&files(&deck), "in.deck", &[]);
        assert_eq!(rs.code, Some(2), "{line}: lmp-rs exit code\n{}", rs.stderr);
        assert!(
            rs.stderr.contains(message),
            "{line}: lmp-rs's error does not say '{message}':\n{}",
            rs.stderr
        );
    }
}

/// `create_atoms random` with LAMMPS 2025's `overlap` and `maxtry` (and the attempt bound
/// that applies without them): `lmp-rs -lammps 2025` against the 2025 binary, atom for
/// atom, with its "Only inserted" warnings; LAMMPS 2021 has neither keyword, and lmp-rs
/// refuses them there in its words.
#[test]
fn create_atoms_random_overlap_maxtry_match_lammps_2025() {
    let deck = "units lj\natom_style sphere\nboundary p p f\n\
                region box block 0 10 0 10 0 10 units box\ncreate_box 2 box\n\
                region a sphere 1 1 1 0.5 units box\nregion b sphere 9 9 9 0.5 units box\n\
                region u union 2 a b\nregion s sphere 5 5 5 1 side out units box\n\
                create_atoms 1 random 50 4811 NULL\n\
                create_atoms 1 random 300 4711 NULL overlap 1.3 maxtry 5\n\
                create_atoms 2 random 200 4712 s overlap 0.8\n\
                create_atoms 2 random 100 991 u\n\
                create_atoms 1 random 100 992 u maxtry 2000\n\
                dump d all custom 1 dump.c id type x y z\n\
                dump_modify d format float %.17g sort id\nthermo_style custom step atoms\nrun 0\n";
    let lmp = run_lmp_2025(&files(deck), "in.deck", &[]);
    let rs = run_rs_2025(&files(deck), "in.deck", &[]);
    if let Err(report) = compare(&lmp, &rs, EXACT) {
        panic!("create_atoms random overlap/maxtry differs from LAMMPS 2025:\n{report}");
    }
    let msgs = ["Created", "WARNING: Only inserted"];
    let theirs = lines_with(&lmp.log, &msgs);
    assert_eq!(lines_with(&rs.log, &msgs), theirs);
    assert!(
        theirs.iter().filter(|l| l.starts_with("WARNING")).count() >= 2,
        "the deck no longer makes LAMMPS 2025 give up on atoms:\n{theirs:?}"
    );
    for kw in ["overlap 1.0", "maxtry 10"] {
        let bad = format!(
            "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\n\
             create_atoms 1 random 10 4811 NULL {kw}\n"
        );
        let lmp = run_lmp_any(&files(&bad), "in.deck");
        assert!(
            lmp.log.contains("ERROR: Illegal create_atoms command"),
            "{}",
            lmp.log
        );
        let rs = run_rs(&files(&bad), "in.deck", &[]);
        assert_eq!(rs.code, Some(2), "{kw}: {}", rs.stderr);
        assert!(
            rs.stderr.contains("Illegal create_atoms command"),
            "{}",
            rs.stderr
        );
    }
}
