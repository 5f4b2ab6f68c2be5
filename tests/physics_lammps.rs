//! Physics engine vs Debian's LAMMPS (29 Sep 2021): each case is run live with `lmp` into
//! a temporary directory and compared value by value with the engine.

mod physics_support;

use physics_support::{run_and_compare, Case, Particle};

const RHO: f64 = 2500.0;

/// Reference §0: two discs, oblique 2-d collision, hertz/material + tsuji + mindlin NULL.
fn two_disc(mu: f64, disc: bool, newton: bool, steps: i64) -> Case {
    let mut c = Case::new(&format!("two_disc_mu{mu}_disc{disc}_newton{newton}"), 2);
    c.newton = newton;
    c.particles = vec![
        Particle::new([-0.0051, 0.0, 0.0], 0.01, RHO)
            .vel([1.0, 0.0, 0.0])
            .spin([0.0, 0.0, 30.0]),
        Particle::new([0.0051, 0.0015, 0.0], 0.01, RHO)
            .vel([-1.0, 0.0, 0.0])
            .spin([0.0, 0.0, -10.0]),
    ];
    c.physics = vec![
        "pair_style granular".into(),
        format!("pair_coeff * * hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 {mu}"),
        "neighbor 0.002 bin".into(),
        "neigh_modify delay 0 every 1 check yes".into(),
        if disc { "fix 1 all nve/sphere disc".into() } else { "fix 1 all nve/sphere".into() },
        "fix 2 all enforce2d".into(),
    ];
    c.steps = steps;
    c.dump_every = 10;
    c
}

#[test]
fn two_disc_oblique_collision_bit_exact_newton_off() {
    let d = run_and_compare(&two_disc(0.5, true, false, 400));
    assert_eq!(d.max_rel, 0.0, "not bit-identical: {}", d.where_);
}

#[test]
fn two_disc_sliding_bit_exact_newton_on() {
    let mut c = two_disc(0.05, false, true, 2000);
    c.virial = true;
    let d = run_and_compare(&c);
    assert_eq!(d.max_rel, 0.0, "not bit-identical: {}", d.where_);
}
