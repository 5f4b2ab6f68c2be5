//! compute coord/atom and compute msd against Debian's lmp 2021 and the 2025 binary: the
//! per-atom counts in dumps (cutoff, group, type ranges), the log's neighbour-list block
//! and run summary (coord/atom's occasional full lists, FullNghs, the larger total), and
//! the msd vector in thermo and fix ave/time (com, average) on a sheared pack, a periodic
//! 3-d gas (image flags) and a pour (atoms created after the compute); and errors.

use super::ave_chunk::{base, run, same};
use crate::support::{LMP, LMP_RS};

/// The lines of a log from the first starting with `from` up to (without) the first
/// after it starting with `to`.
/// The log's lines from the one starting with `from` to the one before `to`, without
/// lmp-rs's own thread line (which LAMMPS does not print).
fn section<'a>(log: &'a str, from: &str, to: &str) -> Vec<&'a str> {
    log.lines()
        .skip_while(|l| !l.starts_with(from))
        .take_while(|l| !l.starts_with(to))
        .filter(|l| !l.starts_with("lmp-rs: this run uses "))
        .collect()
}

fn coord_deck(base_deck: &str, tail: &str) -> String {
    format!("{}{tail}", base(base_deck))
}

const SHEAR_COORD: &str = "\
compute cn all coord/atom cutoff 0.006
compute cn2 bulk coord/atom cutoff 0.0055 group bulk
compute cn3 all coord/atom cutoff 0.0058 1 2 1*2
dump d all custom 500 dump.cn id c_cn c_cn2 c_cn3[1] c_cn3[2] c_cn3[3]
dump_modify d sort id
thermo 500
run 2000
";

/// [`same`], and the log's neighbour-list block and neighbour statistics equal too.
fn same_with_log(deck: &str, v2025: bool) {
    let (theirs, ours) = same(deck, v2025);
    // the block ends at the memory estimate, LAMMPS's own allocation
    for (from, to) in [
        ("Neighbor list info", "Per MPI rank"),
        ("Nlocal:", "Total wall"),
    ] {
        let a = section(&theirs.log, from, to);
        assert!(a.len() > 5, "{from}: {a:?}");
        assert_eq!(section(&ours.log, from, to), a, "{from}");
    }
}

#[test]
fn coord_atom_matches_lmp_on_a_shear() {
    let deck = coord_deck("lammps_decks/physics/in.shear_newton_true", SHEAR_COORD);
    same_with_log(&deck, false);
}

#[test]
fn coord_atom_matches_lammps_2025_on_a_shear() {
    let deck = coord_deck("lammps_decks/physics/in.shear_newton_true", SHEAR_COORD);
    same_with_log(&deck, true);
}

/// pair gran/hooke keeps no history: contact/atom's list is a copy of the pair's, and
/// coord/atom's full lists are built apart.
#[test]
fn coord_atom_beside_contact_atom_matches_lmp() {
    let tail = "\
compute ca all contact/atom
compute cn all coord/atom cutoff 0.016
compute cn3 all coord/atom cutoff 0.015 1 1*1
dump d all custom 500 dump.cn id c_cn c_ca c_cn3[1] c_cn3[2]
dump_modify d sort id
thermo 500
run 2000
";
    let deck = coord_deck("lammps_decks/physics/in.classic_gas_hooke", tail);
    same_with_log(&deck, false);
}

const MSD: &str = "\
compute m1 all msd
compute m2 all msd com yes
compute m3 all msd average yes
compute m4 all msd com yes average yes
variable q equal c_m3[4]*2
fix at all ave/time 100 1 100 c_m1[4] c_m3[1] file m.txt format \" %.17g\"
thermo_style custom step c_m1[1] c_m1[2] c_m1[3] c_m1[4] c_m2[4] c_m2[1] c_m3[4] c_m3[2] c_m4[4] v_q
thermo_modify format float %.17g
thermo 250
run 3000
";

#[test]
fn msd_matches_lmp_on_a_periodic_gas_and_a_shear() {
    same(
        &coord_deck("lammps_decks/physics/in.gas3d_newton_true", MSD),
        false,
    );
    let shear = MSD
        .replace("m2 all", "m2 bulk")
        .replace("m3 all", "m3 bulk");
    same(
        &coord_deck("lammps_decks/physics/in.shear_newton_true", &shear),
        false,
    );
}

#[test]
fn msd_matches_lammps_2025() {
    same(
        &coord_deck("lammps_decks/physics/in.gas3d_newton_true", MSD),
        true,
    );
}

/// Atoms poured after the compute take their insertion point as reference.
#[test]
fn msd_of_a_pour_matches_lmp() {
    let text =
        std::fs::read_to_string(crate::support::repo().join("lammps_decks/physics/in.pour_2d"))
            .expect("deck");
    let head: String = text
        .lines()
        .filter(|l| !l.starts_with("run") && !l.starts_with("dump") && !l.starts_with("thermo"))
        .map(|l| format!("{l}\n"))
        .collect();
    let tail = "\
compute m1 all msd
compute m4 all msd com yes average yes
fix at all ave/time 100 1 100 c_m1[4] c_m4[4] c_m1[2] file m.txt format \" %.17g\"
thermo_style custom step atoms c_m1[1] c_m1[2] c_m1[4] c_m4[4]
thermo_modify format float %.17g lost ignore norm no
thermo 100
run 3000
";
    same(&format!("{head}{tail}"), false);
}

#[test]
fn errors_carry_lmp_words() {
    let cases = [
        (
            "compute c all coord/atom cutoff",
            "Illegal compute coord/atom command",
        ),
        (
            "compute c all coord/atom radius 0.01",
            "Invalid cstyle in compute coord/atom",
        ),
        (
            "compute c all coord/atom cutoff 0.005 group nope",
            "Compute coord/atom group2 ID does not exist",
        ),
        (
            "compute c all coord/atom cutoff 0.05",
            "Compute coord/atom cutoff is longer than pairwise cutoff",
        ),
        ("compute c all msd com", "Illegal compute msd command"),
        (
            "compute c all msd average maybe",
            "Illegal compute msd command",
        ),
        ("compute c all msd wrap yes", "Illegal compute msd command"),
    ];
    let head = base("lammps_decks/physics/in.shear_newton_true");
    for (edit, words) in cases {
        let deck = format!("{head}{edit}\nrun 20\n");
        let theirs = run(LMP, &[], &deck);
        assert!(
            theirs.log.contains(&format!("ERROR: {words}")),
            "lmp on {edit:?}:\n{}",
            theirs.log
        );
        let ours = run(LMP_RS, &[], &deck);
        assert_eq!(ours.code, Some(2), "{edit:?}: {}", ours.stderr);
        assert!(ours.stderr.contains(words), "{edit:?}: {}", ours.stderr);
    }
}
