//! Argument checking of the physics commands: bad input gives a Diagnostic at the
//! offending word, never a panic.

use crate::support::physics as physics_support;

use lmp_rs::diag::Diagnostic;
use lmp_rs::engine::physics::{ForceFlags, Physics};
use lmp_rs::engine::state::world::World;
use physics_support::{command, Case, Particle};

fn world(dimension: usize, ntypes: usize) -> World {
    let mut c = Case::new("cmd", dimension);
    c.ntypes = ntypes;
    c.particles = vec![Particle::new([0.0, 0.0, 0.0], 0.01, 2500.0)];
    c.build().0
}

fn run(p: &mut Physics, w: &mut World, line: &str) -> Result<bool, Diagnostic> {
    p.command(&command(line), w)
}

/// The error's span starts at the column of `word` in `line`.
fn err_at(p: &mut Physics, w: &mut World, line: &str, word: &str, msg_part: &str) -> Diagnostic {
    let d = run(p, w, line).expect_err(line);
    let col = line
        .find(word)
        .unwrap_or_else(|| panic!("{word} not in {line}")) as u32
        + 1;
    let span = d
        .span
        .unwrap_or_else(|| panic!("no span for `{line}`: {}", d.message));
    assert_eq!(
        span.col, col,
        "`{line}`: error at column {} not {col}: {}",
        span.col, d.message
    );
    assert!(d.message.contains(msg_part), "`{line}`: {}", d.message);
    d
}

#[test]
fn pair_coeff_errors_point_at_the_word() {
    let mut w = world(2, 2);
    let mut p = Physics::new();
    let d = run(
        &mut p,
        &mut w,
        "pair_coeff * * hooke 1 0 tangential linear_nohistory 0 0",
    )
    .unwrap_err();
    assert!(d.message.contains("before pair_style"), "{}", d.message);
    run(&mut p, &mut w, "pair_style granular").unwrap();
    let d = err_at(
        &mut p,
        &mut w,
        "pair_coeff * * hooke 1e4 0.5 tangental linear_nohistory 0 0",
        "tangental",
        "unknown keyword",
    );
    assert_eq!(d.help.as_deref(), Some("did you mean `tangential`?"));
    err_at(
        &mut p,
        &mut w,
        "pair_coeff 1*3 * hooke 1e4 0.5 tangential linear_nohistory 0 0",
        "1*3",
        "out of bounds",
    );
    err_at(
        &mut p,
        &mut w,
        "pair_coeff * * hooke 1e4x 0.5 tangential linear_nohistory 0 0",
        "1e4x",
        "floating point",
    );
    err_at(
        &mut p,
        &mut w,
        "pair_coeff * * hooke 1e4 0.5 tangential mindlin NULL 1 0.5",
        "NULL",
        "material",
    );
    err_at(
        &mut p,
        &mut w,
        "pair_coeff * * jkr 1e7 0.5 0.3 0.1 tangential mindlin NULL 1 0.5 limit_damping",
        "limit_damping",
        "JKR",
    );
    err_at(
        &mut p,
        &mut w,
        "pair_coeff * * hertz/material 1e7 0.5 tangential mindlin NULL 1 0.5",
        "tangential",
        "floating point",
    );
    err_at(
        &mut p,
        &mut w,
        "pair_coeff * * tangential mindlin NULL 1 0.5 hertz/material 1e7 0.5",
        "hertz/material",
        "not enough",
    );
    err_at(
        &mut p,
        &mut w,
        "pair_coeff * * hooke 1e4 0.5 damping tsuij tangential linear_nohistory 0 0",
        "tsuij",
        "unknown keyword",
    );
    let d = run(&mut p, &mut w, "pair_coeff * * hooke 1e4 0.5").unwrap_err();
    assert!(
        d.message.contains("must specify normal or tangential"),
        "{}",
        d.message
    );
    // NULL is fine for a material model whichever order the blocks come in.
    run(
        &mut p,
        &mut w,
        "pair_coeff * * tangential mindlin NULL 1 0.5 hertz/material 1e7 0.5 0.3",
    )
    .unwrap();
}

#[test]
fn unset_type_pairs_are_refused_with_advice() {
    let mut w = world(2, 2);
    let mut p = Physics::new();
    for l in [
        "pair_style granular",
        "pair_coeff 1 1 hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1 0.5",
        "pair_coeff 2 2 hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1 0.5",
        "fix 1 all nve/sphere",
    ] {
        run(&mut p, &mut w, l).unwrap();
    }
    let d = p.setup(&mut w, ForceFlags::default()).unwrap_err();
    assert!(d.message.contains("types 1 2"), "{}", d.message);
    assert!(d.help.unwrap_or_default().contains("pair_coeff 1 2"));
    run(
        &mut p,
        &mut w,
        "pair_coeff 1 2 hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1 0.5",
    )
    .unwrap();
    p.setup(&mut w, ForceFlags::default()).unwrap();
}

#[test]
fn setup_requires_ghost_velocities() {
    let mut w = world(3, 1);
    w.comm_vel = false;
    let mut p = Physics::new();
    run(&mut p, &mut w, "pair_style granular").unwrap();
    run(
        &mut p,
        &mut w,
        "pair_coeff * * hooke 1e4 0.5 tangential linear_nohistory 0 0",
    )
    .unwrap();
    let d = p.setup(&mut w, ForceFlags::default()).unwrap_err();
    assert!(
        d.message.contains("ghost atoms store velocity"),
        "{}",
        d.message
    );
}

#[test]
fn fix_and_neighbor_errors() {
    let mut w3 = world(3, 1);
    let mut w2 = world(2, 1);
    let mut p = Physics::new();
    err_at(&mut p, &mut w3, "fix 1 all nve/sphere disc", "disc", "2d");
    err_at(&mut p, &mut w3, "fix 1 all enforce2d", "enforce2d", "3d");
    err_at(
        &mut p,
        &mut w2,
        "fix 1 all move linear 1 0 0.5",
        "0.5",
        "z motion",
    );
    err_at(
        &mut p,
        &mut w2,
        "fix 1 all move rotate 0 0 0 1 0 0 1",
        "1 0 0 1",
        "non z-axis",
    );
    err_at(
        &mut p,
        &mut w2,
        "fix 1 all move variable v_a NULL v_z NULL NULL NULL",
        "variable",
        "z or vz variable for 2d",
    );
    err_at(
        &mut p,
        &mut w2,
        "fix 1 all move variable a NULL NULL NULL NULL NULL",
        "a NULL",
        "v_name or NULL",
    );
    err_at(
        &mut p,
        &mut w2,
        "fix 1 nosuchgroup nve",
        "nosuchgroup",
        "group",
    );
    err_at(
        &mut p,
        &mut w2,
        "fix 1 all viscous 0.1 scale 3 2",
        "3",
        "out of range",
    );
    err_at(
        &mut p,
        &mut w2,
        "fix 1 all move wiggle 1 0 0 -1",
        "-1",
        "period",
    );
    err_at(&mut p, &mut w2, "neigh_modify every 0", "0", "every");
    err_at(
        &mut p,
        &mut w2,
        "neigh_modify exclude type 1 1",
        "exclude",
        "not supported",
    );
    err_at(
        &mut p,
        &mut w2,
        "neigh_modify dealy 0",
        "dealy",
        "unknown keyword",
    );
    err_at(
        &mut p,
        &mut w2,
        "neighbor 0.001 nsq",
        "nsq",
        "not supported",
    );
    err_at(&mut p, &mut w2, "neighbor -1 bin", "-1", "skin");
    err_at(
        &mut p,
        &mut w2,
        "fix w all wall/gran hooke 1 NULL 1 NULL 0.5 1 xplane 0 1",
        "xplane",
        "periodic",
    );
    err_at(
        &mut p,
        &mut w2,
        "fix w all wall/gran granular hooke 1 0 tangential mindlin NULL 1 0.5 yplane 0 1",
        "NULL",
        "material",
    );
    err_at(&mut p, &mut w2, "fix w all wall/gran granular tangential mindlin NULL 1 0.5 hertz/material 1e7 0.5 0.3 yplane 0 1", "NULL", "before");
    // Styles and IDs owned elsewhere are not ours.
    assert!(!run(&mut p, &mut w2, "fix p all print 10 hello").unwrap());
    assert!(!run(&mut p, &mut w2, "unfix p").unwrap());
    assert!(run(&mut p, &mut w2, "fix f all freeze").unwrap());
    err_at(
        &mut p,
        &mut w2,
        "fix g all freeze",
        "freeze",
        "More than one fix freeze",
    );
    assert!(p.has_fix("f"));
    err_at(
        &mut p,
        &mut w2,
        "fix f all nve",
        "nve",
        "new style != old style",
    );
    assert!(run(&mut p, &mut w2, "unfix f").unwrap());
    assert!(!p.has_fix("f"));
}

/// Garbage in any position never panics.
#[test]
fn no_panic_on_truncated_or_garbage_arguments() {
    let lines = [
        "pair_style granular 0.01 extra",
        "pair_style granular",
        "pair_coeff",
        "pair_coeff *",
        "pair_coeff * * hooke",
        "pair_coeff * * hooke 1",
        "pair_coeff * * tangential",
        "pair_coeff * * tangential mindlin",
        "pair_coeff * * rolling sds 1 2",
        "pair_coeff * * twisting",
        "pair_coeff * * cutoff",
        "pair_coeff 0 1 hooke 1 1 tangential linear_nohistory 0 0",
        "pair_coeff 2*1 * hooke 1 1 tangential linear_nohistory 0 0",
        "pair_coeff ** * hooke 1 1 tangential linear_nohistory 0 0",
        "pair_coeff * * hooke nan inf tangential linear_nohistory 0 0",
        "pair_style gran/hooke/history 1 2 3",
        "pair_style gran/hooke/history 1 NULL 3 NULL 0.5 2",
        "pair_style gran/hertz/history 1 NULL 3 NULL 0.5 1 limit",
        "neighbor",
        "neighbor 0.1",
        "neigh_modify",
        "neigh_modify every",
        "neigh_modify one 10 page 5",
        "fix",
        "fix 1",
        "fix 1 all",
        "fix 1 all setforce 1",
        "fix 1 all move",
        "fix 1 all move linear 1",
        "fix 1 all move wiggle 1 1 0",
        "fix 1 all move linear 1 1 0 units",
        "fix 1 all move linear 1 1 0 units parsec",
        "fix 1 all viscous",
        "fix 1 all viscous 1 scale",
        "fix 1 all nve/sphere update dipole",
        "fix 1 all nve extra",
        "fix a-b all nve",
        "unfix",
        "unfix a b",
    ];
    let mut w = world(2, 1);
    let mut p = Physics::new();
    for l in lines {
        let _ = run(&mut p, &mut w, l);
    }
}

#[test]
fn atoms_leaving_a_fixed_box_are_deleted_silently() {
    let mut c = Case::new("lost", 3);
    c.boundary = "f f f".into();
    c.lo = [-0.01; 3];
    c.hi = [0.01; 3];
    c.particles = vec![
        Particle::new([0.0, 0.0, 0.0], 0.002, 2500.0).vel([10.0, 0.0, 0.0]),
        Particle::new([0.0, 0.005, 0.0], 0.002, 2500.0),
    ];
    c.physics = vec![
        "pair_style granular".into(),
        "pair_coeff * * hooke 1e4 0.5 tangential linear_nohistory 0 0".into(),
        "neighbor 0.001 bin".into(),
        "neigh_modify delay 0".into(),
        "fix 1 all nve/sphere".into(),
    ];
    c.dt = 1e-5;
    let (mut w, mut p) = c.build();
    p.setup(&mut w, ForceFlags::default()).unwrap();
    // As in LAMMPS the atom is dropped at the next rebuild without an error; the thermo
    // output's `thermo_modify lost` check reports it.
    for _ in 0..1000 {
        p.step(&mut w, ForceFlags::default()).unwrap();
    }
    assert_eq!(w.atoms.tag, vec![2]);
    assert_eq!(
        (w.atoms.x.len(), w.atoms.f.len(), w.atoms.v.len()),
        (1, 1, 1)
    );
}

#[test]
fn reissued_pair_style_with_rolling_is_refused_not_a_crash() {
    let mut w = world(3, 1);
    let mut p = Physics::new();
    for l in [
        "pair_style granular",
        "pair_coeff * * hertz/material 1e7 0.5 0.3 tangential mindlin NULL 1 0.5 rolling sds 1 1 1",
        "pair_style granular",
        "fix 1 all nve/sphere",
    ] {
        run(&mut p, &mut w, l).unwrap();
    }
    let d = p.setup(&mut w, ForceFlags::default()).unwrap_err();
    assert!(d.message.contains("given again"), "{}", d.message);
}
