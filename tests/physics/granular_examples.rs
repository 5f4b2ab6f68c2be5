//! Issue #20, the commands LAMMPS's granular examples lean on, live against Debian's
//! `lmp` (29 Sep 2021): `velocity ... loop geom` bit for bit, and the words of
//! `pair_style hybrid`'s errors (lmp-rs exits 2 with LAMMPS's message).

use crate::support::live_deck;

use live_deck::{compare, run_lmp, run_lmp_any, run_rs, EXACT};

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
