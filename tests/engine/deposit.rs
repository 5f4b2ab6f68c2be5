//! fix deposit against Debian's lmp 2021 and the 2025 binary: the deposited atoms (IDs,
//! positions, velocities in `%.17g` dumps), thermo rows with the warnings between them and
//! the init warning about `near`, on a 2-d pile (walls, gravity, near and attempt, failed
//! depositions) and a 3-d box with a shrink-wrapped top and four deposit fixes at once
//! (global, local, rate, target, gaussian, lattice units, two runs), with compute msd of
//! the growing group; `id next`; and the error messages.

use super::ave_chunk::{run, same};
use crate::support::{LMP, LMP_RS};

const PILE: &str = "\
dimension 2
atom_style sphere
boundary p f p
comm_modify vel yes
region reg block 0 20 0 30 -0.5 0.5 units box
create_box 2 reg
";

/// The pile's settings: after the box, and again after read_restart (a restart holds no
/// fixes, computes or pair style).
const PILE_SETTINGS: &str = "\
neighbor 0.2 bin
neigh_modify delay 0
pair_style gran/hooke/history 4000.0 NULL 100.0 NULL 0.5 0
pair_coeff * *
timestep 0.001
fix 1 all nve/sphere
fix 2 all gravity 1.0 spherical 0.0 -180.0
fix ywalls all wall/gran hooke/history 4000.0 NULL 100.0 NULL 0 1 yplane 0 NULL
region slab block 1.0 19.0 24 26 -0.5 0.5 units box
fix 3 all enforce2d
compute_modify thermo_temp dynamic/dof yes
";

const PILE_THERMO: &str = "\
thermo_style custom step atoms ke
thermo_modify lost ignore norm no format float %.17g
";

fn pile(tail: &str) -> String {
    format!("{PILE}{PILE_SETTINGS}{PILE_THERMO}{tail}")
}

const PILE_RUN: &str = "\
fix dep all deposit 60 1 50 4767548 region slab near 1.0 vy -1.0 -0.5 vx -0.2 0.2 units box attempt 20
dump d all custom 250 dump.dep id type x y z vx vy vz radius mass
dump_modify d sort id format float %.17g
thermo 250
run 4000
";

#[test]
fn a_2d_pile_matches_lmp_with_its_warnings() {
    let (theirs, _) = same(&pile(PILE_RUN), false);
    // some depositions fail: 2021 warns at each
    assert!(
        theirs
            .log
            .matches("Particle deposition was unsuccessful")
            .count()
            > 2
    );
}

#[test]
fn a_2d_pile_matches_lammps_2025_which_warns_once() {
    let (theirs, _) = same(&pile(PILE_RUN), true);
    assert_eq!(
        theirs.log.matches("depositions were unsuccessful").count(),
        1
    );
}

const DEPOSIT_MSD: &str = "\
fix dep all deposit 60 1 50 4767548 region slab near 1.0 vy -1.0 -0.5 vx -0.2 0.2 units box attempt 20
compute m all msd
thermo_style custom step atoms ke c_m[4]
thermo_modify lost ignore norm no format float %.17g
thermo 500
";

/// Thermo rows of the last of `decks`, which `program` runs one after another in one
/// directory.
fn rows_of_last(program: &str, decks: &[&str]) -> Vec<Vec<String>> {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut rows = Vec::new();
    for (k, deck) in decks.iter().enumerate() {
        let name = format!("in.{k}");
        let name = name.as_str();
        std::fs::write(dir.path().join(name), deck).expect("deck");
        let out = std::process::Command::new(program)
            .args(["-in", name, "-log", "log.run", "-screen", "none"])
            .current_dir(dir.path())
            .output()
            .expect("runs");
        let log = std::fs::read_to_string(dir.path().join("log.run")).unwrap_or_default();
        assert!(out.status.success(), "{program} {name}: {log}");
        rows = log
            .lines()
            .skip_while(|l| !l.trim_start().starts_with("Step"))
            .skip(1)
            .take_while(|l| !l.starts_with("Loop time"))
            .filter(|l| !l.starts_with("WARNING"))
            .map(|l| l.split_whitespace().map(String::from).collect())
            .collect();
    }
    rows
}

/// fix deposit's generator, count and schedule and compute msd's references survive
/// write_restart / read_restart, as in LAMMPS (its "Resetting global fix info" and
/// fix STORE): after the restart lmp-rs deposits the same atoms on the same steps as lmp
/// and the displacement continues from the old references. lmp-rs's restart continues
/// the run exactly, so its atoms and energies equal the run done in one go; lmp redoes the
/// setup at the restart (a new neighbour list and forces), so its values differ in the
/// last bits. (The displacement is not the one-go run's: msd divides by the group's atom
/// count at each run's init, and the first run started with none.)
#[test]
fn deposit_and_msd_state_survive_a_restart() {
    let first = pile(&format!("{DEPOSIT_MSD}run 2000\nwrite_restart r.bin\n"));
    let second = format!("read_restart r.bin\n{PILE_SETTINGS}{DEPOSIT_MSD}run 2000\n");
    let ours = rows_of_last(LMP_RS, &[&first, &second]);
    let theirs = rows_of_last(LMP, &[&first, &second]);
    let whole = rows_of_last(LMP_RS, &[&pile(&format!("{DEPOSIT_MSD}run 4000\n"))]);
    assert_eq!(ours.len(), 5, "{ours:?}");
    let one_go = &whole[whole.len() - 5..];
    for (o, w) in ours.iter().zip(one_go) {
        assert_eq!(o[..3], w[..3], "restarted {o:?}, in one go {w:?}");
    }
    for (o, t) in ours.iter().zip(&theirs) {
        assert_eq!(
            o[..2],
            t[..2],
            "step and atom count: lmp-rs {o:?}, lmp {t:?}"
        );
        for k in 2..4 {
            let (a, b): (f64, f64) = (o[k].parse().unwrap(), t[k].parse().unwrap());
            assert!(
                (a - b).abs() <= 1e-6 * b.abs(),
                "column {k}: lmp-rs {o:?}, lmp {t:?}"
            );
        }
    }
    // the references came back: without them the displacement would restart from 0
    assert!(ours[0][3].parse::<f64>().unwrap() > 1.0, "{:?}", ours[0]);
}

#[test]
fn id_next_and_a_second_run_match_lmp() {
    let tail = "\
create_atoms 1 single 10 5 0 units box
create_atoms 1 single 4 5 0 units box
fix dep all deposit 12 2 100 99 region slab near 0.6 id next vy -2 -1 units box
dump d all custom 200 dump.dep id type x y z vx vy vz
dump_modify d sort id format float %.17g
thermo 200
run 700
run 900
";
    same(&pile(tail), false);
}

const BOX3D: &str = "\
atom_style sphere
boundary p p fm
comm_modify vel yes
lattice sc 2.0
region reg block 0 6 0 6 0 12
create_box 2 reg
neighbor 0.2 bin
neigh_modify delay 0
pair_style granular
pair_coeff * * hertz/material 1e4 0.5 0.3 damping tsuji tangential mindlin NULL 1.0 0.4
timestep 0.002
fix 1 all nve/sphere
fix 2 all gravity 1.0 vector 0 0 -1
fix floor all wall/gran granular hertz/material 1e4 0.5 0.3 tangential mindlin NULL 1.0 0.4 damping tsuji zplane 0 NULL
region slab block 0 6 0 6 9 11
region ball sphere 3 3 8 2
region spot block 2 4 2 4 4 6
compute_modify thermo_temp dynamic/dof yes
thermo_modify lost ignore norm no
fix d1 all deposit 30 1 40 12345 region slab near 0.9 vz -1 -0.5 global 0.5 1.5 attempt 30
fix d2 all deposit 20 2 60 555 region ball near 1.0 vx -0.3 0.3 vy -0.3 0.3 local 0.5 1.0 1.5 units box
fix d3 all deposit 10 1 150 777 region spot near 0.2 rate 0.001 target 3 3 0 vz -1 -1 units box
fix d4 all deposit 10 2 200 999 region reg gaussian 3 3 9 1.0 near 1.0 units box
dump d all custom 200 dump.dep id type x y z vx vy vz radius mass
dump_modify d sort id format float %.17g
thermo 200
";

#[test]
fn four_deposits_in_a_3d_box_match_lmp_with_msd() {
    let deck = format!(
        "{BOX3D}compute m all msd\nthermo_style custom step atoms ke c_m[1] c_m[4]\n\
         thermo_modify format float %.17g\nrun 1500\nrun 1000\n"
    );
    same(&deck, false);
}

#[test]
fn four_deposits_in_a_3d_box_match_lammps_2025() {
    let deck = format!(
        "{BOX3D}thermo_style custom step atoms ke\nthermo_modify format float %.17g\n\
         run 1500\nrun 1000\n"
    );
    same(&deck, true);
}

/// 2025 refuses compute msd of a group that grew (2021 keeps dividing by the init count).
#[test]
fn msd_of_a_growing_group_stops_lammps_2025_only() {
    let deck = pile(
        "fix dep all deposit 3 1 10 4767548 region slab near 1.0 vy -1.0 -0.5 units box\n\
         compute m all msd\nthermo_style custom step atoms c_m[2] c_m[4]\n\
         thermo_modify format float %.17g\nthermo 5\nrun 40\n",
    );
    let p = crate::support::lmp_2025();
    let theirs = run(&p.to_string_lossy(), &[], &deck);
    let words = "Number of atoms in compute msd group must not change.";
    assert!(
        theirs.log.contains(&format!("ERROR: {words}")),
        "{}",
        theirs.log
    );
    let ours = run(LMP_RS, &["-lammps", "2025"], &deck);
    assert_eq!(ours.code, Some(2), "{}", ours.stderr);
    assert!(ours.stderr.contains(words), "{}", ours.stderr);
    let theirs = run(LMP, &[], &deck);
    let ours = run(LMP_RS, &[], &deck);
    assert_eq!(
        (theirs.code, ours.code),
        (Some(0), Some(0)),
        "{}",
        ours.stderr
    );
    let rows = |log: &str| -> Vec<String> {
        log.lines()
            .skip_while(|l| !l.starts_with("Step"))
            .take_while(|l| !l.starts_with("Loop"))
            .map(str::to_string)
            .collect()
    };
    assert!(rows(&theirs.log).len() > 5);
    assert_eq!(rows(&ours.log), rows(&theirs.log));
}

#[test]
fn errors_carry_lmp_words() {
    let cases = [
        (
            "fix d all deposit 10 1 100 0 region slab",
            "Illegal fix deposit command",
        ),
        (
            "fix d all deposit 10 3 100 5 region slab",
            "Invalid atom type in fix deposit command",
        ),
        (
            "fix d all deposit 10 1 100 5",
            "Must specify a region in fix deposit",
        ),
        (
            "fix d all deposit 10 1 100 5 region nope",
            "Region ID for fix deposit does not exist",
        ),
        (
            "fix d all deposit 10 1 100 5 region big",
            "Deposition region extends outside simulation box",
        ),
        (
            "fix d all deposit 10 1 100 5 region slab units fancy",
            "Illegal fix deposit command",
        ),
        (
            "fix d all deposit 10 1 100 5 region slab vx 1",
            "Illegal fix deposit command",
        ),
        (
            "fix d all deposit 10 1 100 5 region slab bogus 1",
            "Illegal fix deposit command",
        ),
        (
            "fix d all deposit 10 1 100 5 region pl",
            "Fix deposit region does not support a bounding box",
        ),
    ];
    for (edit, words) in cases {
        let deck = pile(&format!(
            "region big block 0 30 0 10 -0.5 0.5 units box\nregion pl plane 0 0 0 0 1 0\n{edit}\nrun 20\n"
        ));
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
