//! `fix pour` against Debian's LAMMPS (29 Sep 2021), live: the decks
//! lammps_decks/physics/in.pour_* run under `lmp` and lmp-rs must give the same thermo
//! output and dumps bit for bit (same seed: same particles, steps, tags, positions,
//! diameters, densities, velocities), and the same insertion messages and warnings.

use crate::support::live_deck;

use live_deck::{compare, lines_with, repo_file, run_lmp, run_rs, EXACT};

fn same_as_lammps(deck: &str, vars: &[(&str, &str)]) {
    let files = vec![repo_file(&format!("lammps_decks/physics/{deck}"))];
    let lmp = run_lmp(&files, deck, vars);
    let rs = run_rs(&files, deck, vars);
    if let Err(report) = compare(&lmp, &rs, EXACT) {
        panic!("{deck} {vars:?} differs from lmp:\n{report}");
    }
    let msgs = [
        "Particle insertion",
        "WARNING",
        "Neighbor list builds",
        "Dangerous builds",
        "Total # of neighbors",
    ];
    assert_eq!(
        lines_with(&rs.log, &msgs),
        lines_with(&lmp.log, &msgs),
        "{deck}: insertion messages and neighbour statistics"
    );
}

/// 3-d block region, diam range, dens range, vel, id next, wall/gran floor:
/// 300 atoms in 12 insertions (every 1303 steps), then settling.
#[test]
fn pour_3d_block_newton_off() {
    same_as_lammps("in.pour_3d", &[("steps", "15000"), ("every", "1000")]);
}

#[test]
fn pour_3d_block_newton_on() {
    same_as_lammps(
        "in.pour_3d",
        &[("steps", "6000"), ("newton", "on"), ("every", "500")],
    );
}

/// 2-d discs (like examples/pour/in.pour.2d with fixed faces): x and y walls,
/// enforce2d, insertions that run out of attempts ("Less insertions than requested").
#[test]
fn pour_2d_block_walls() {
    same_as_lammps("in.pour_2d", &[("steps", "10000"), ("every", "1000")]);
}

/// Two pours from z-cylinders into two types under pair granular (the second type's
/// cutoff comes from the fallback for radii not yet known), diam poly and one, a sinking
/// region (rate), many failed attempts, and two runs: each run's setup reschedules the
/// insertion to its first step.
#[test]
fn pour_cylinders_two_types_two_runs() {
    same_as_lammps("in.pour_cyl", &[("steps", "2000")]);
}

/// No floor: poured atoms fall out through the fixed bottom face. The lost-atom check
/// counts the inserted ones as LAMMPS does (atom->natoms grows with each insertion).
#[test]
fn lost_atoms_while_pouring() {
    let (name, text) = repo_file("lammps_decks/physics/in.pour_3d");
    let floor = text.lines().find(|l| l.starts_with("fix zlower")).unwrap();
    let text = text.replace(floor, "").replace("lost ignore", "lost warn");
    let files = vec![(name.clone(), text)];
    let vars = [("steps", "8000")];
    let lmp = run_lmp(&files, &name, &vars);
    let rs = run_rs(&files, &name, &vars);
    if let Err(report) = compare(&lmp, &rs, EXACT) {
        panic!("lost atoms deck differs from lmp:\n{report}");
    }
    let warn = lines_with(&lmp.log, &["WARNING"]);
    assert!(warn.iter().any(|l| l.contains("Lost atoms")), "{warn:?}");
    assert_eq!(lines_with(&rs.log, &["WARNING"]), warn);
}

/// Insertion regions reaching the periodic faces: the near-atom test counts images across
/// x and y (whole width, and one side only), and new particles avoid their images.
#[test]
fn regions_at_periodic_faces() {
    let (name, text) = repo_file("lammps_decks/physics/in.pour_3d");
    for slab in ["-5 5 -5 5 9 10.5", "-5 3 -2 5 9 10.5"] {
        let t = text.replace("-4 4 -4 4 9 10.5", slab);
        assert_ne!(t, text);
        let files = vec![(name.clone(), t)];
        let vars = [("steps", "6000")];
        let lmp = run_lmp(&files, &name, &vars);
        let rs = run_rs(&files, &name, &vars);
        if let Err(report) = compare(&lmp, &rs, EXACT) {
            panic!("slab {slab} differs from lmp:\n{report}");
        }
    }
}

/// The comparison sees a one-off seed: the particles depend on it.
#[test]
fn another_seed_is_detected() {
    let files = vec![repo_file("lammps_decks/physics/in.pour_3d")];
    let lmp = run_lmp(&files, "in.pour_3d", &[("steps", "1500")]);
    let rs = run_rs(
        &files,
        "in.pour_3d",
        &[("steps", "1500"), ("seed", "300720")],
    );
    assert!(compare(&lmp, &rs, EXACT).is_err());
}

/// Errors LAMMPS raises for fix pour: lmp-rs exits 2 with LAMMPS's message.
#[test]
fn pour_errors_match_lammps() {
    let base = "units lj\natom_style sphere\nboundary p p f\nregion reg block 0 10 0 10 0 10 units box\ncreate_box 1 reg\n";
    let cases = [
        (
            "region slab block 1 9 1 9 5 8 units box\nfix ins all pour 10 1 5 region slab\n",
            "No fix gravity defined for fix pour",
        ),
        (
            "fix g all gravity 1.0 vector 0 0 -1\nregion slab block 1 9 1 9 5 12 units box\nfix ins all pour 10 1 5 region slab\n",
            "Insertion region extends outside simulation box",
        ),
        (
            "fix g all gravity 1.0 vector 0 0 -1\nregion s sphere 5 5 5 1 units box\nfix ins all pour 10 1 5 region s\n",
            "Must use a block or cylinder region with fix pour",
        ),
        (
            "fix g all gravity 1.0 vector 0 0 -1\nregion c cylinder x 5 5 1 2 8 units box\nfix ins all pour 10 1 5 region c\n",
            "Must use a z-axis cylinder region with fix pour",
        ),
        (
            "fix g all gravity 1.0 vector 0 0 -1\nregion slab block 1 9 1 9 5 8 units box\nfix ins all pour 10 2 5 region slab\n",
            "Invalid atom type in fix pour command",
        ),
        (
            "fix g all gravity 1.0 vector 0 0 -1\nregion slab block 1 9 1 9 5 8 units box\nfix ins all pour 10 1 5 vol 0.0001 10 region slab\n",
            "Fix pour insertion count per timestep is 0",
        ),
        (
            "fix g all gravity 1.0 vector 1 0 0\nregion slab block 1 9 1 9 5 8 units box\nfix ins all pour 10 1 5 region slab\nfix 1 all nve/sphere\nrun 1\n",
            "Gravity must point in -z to use with fix pour in 3d",
        ),
    ];
    for (extra, msg) in cases {
        let files = vec![("in.err".to_string(), format!("{base}{extra}"))];
        let lmp = live_deck::run_lmp_any(&files, "in.err");
        assert!(
            lmp.log.contains(&format!("ERROR: {msg}")),
            "lmp does not say '{msg}':\n{}",
            live_deck::tail(&lmp.log)
        );
        let rs = run_rs(&files, "in.err", &[]);
        assert_eq!(rs.code, Some(2), "lmp-rs exit code for '{msg}'");
        assert!(rs.stderr.contains(msg), "lmp-rs: {}", rs.stderr);
    }
}
