//! Physics engine vs Debian's LAMMPS (29 Sep 2021): each case is run live with `lmp` into
//! a temporary directory and compared value by value with the engine.

use crate::support::physics as physics_support;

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

/// Deterministic pseudo-random numbers in [0, 1) (a 64-bit LCG; the values only need to
/// be reproducible, and are printed into the deck with round-trip precision).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A dense periodic 2-d gas of polydisperse discs on a jittered grid with random
/// velocities and spins: many collisions, neighbour rebuilds, periodic images and (with
/// `sort`) atom sorts.
fn gas_2d(name: &str, n_side: usize, newton: bool, steps: i64) -> Case {
    let mut c = Case::new(name, 2);
    c.newton = newton;
    let l = 0.1;
    c.lo = [0.0, 0.0, -0.001];
    c.hi = [l, l, 0.001];
    let mut rng = Lcg(12345);
    let cell = l / n_side as f64;
    for iy in 0..n_side {
        for ix in 0..n_side {
            let d = 0.85 * cell * (0.8 + 0.2 * rng.next());
            let x = (ix as f64 + 0.5 + 0.2 * (rng.next() - 0.5)) * cell;
            let y = (iy as f64 + 0.5 + 0.2 * (rng.next() - 0.5)) * cell;
            let v = [10.0 * (rng.next() - 0.5), 10.0 * (rng.next() - 0.5), 0.0];
            let w = [0.0, 0.0, 100.0 * (rng.next() - 0.5)];
            c.particles
                .push(Particle::new([x, y, 0.0], d, RHO).vel(v).spin(w));
        }
    }
    c.physics = vec![
        "pair_style granular".into(),
        "pair_coeff * * hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.3"
            .into(),
        "neighbor 0.001 bin".into(),
        "neigh_modify delay 0 every 1 check yes".into(),
        "fix 1 all nve/sphere disc".into(),
        "fix 2 all enforce2d".into(),
    ];
    c.dt = 2e-6;
    c.steps = steps;
    c.dump_every = 100;
    c
}

#[test]
fn periodic_gas_2d_newton_on() {
    let mut c = gas_2d("gas2d_newton_on", 6, true, 5000);
    c.virial = true;
    c.contacts = true;
    c.coord = Some(0.013);
    let d = run_and_compare(&c);
    assert!(
        d.max_rel <= 1e-6,
        "deviation {:e} at {}",
        d.max_rel,
        d.where_
    );
}

#[test]
fn periodic_gas_2d_newton_off() {
    let mut c = gas_2d("gas2d_newton_off", 6, false, 5000);
    c.contacts = true;
    c.coord = Some(0.013);
    let d = run_and_compare(&c);
    assert!(
        d.max_rel <= 1e-6,
        "deviation {:e} at {}",
        d.max_rel,
        d.where_
    );
}

/// Two spheres, oblique 3-d collision with spin on all axes.
fn two_sphere_3d(name: &str, coeff: &str, newton: bool, steps: i64) -> Case {
    let mut c = Case::new(name, 3);
    c.newton = newton;
    c.lo = [-0.05, -0.05, -0.05];
    c.hi = [0.05, 0.05, 0.05];
    c.particles = vec![
        Particle::new([-0.0052, 0.0, 0.0], 0.01, RHO)
            .vel([1.0, 0.1, -0.2])
            .spin([5.0, -20.0, 30.0]),
        Particle::new([0.0052, 0.0012, 0.0021], 0.012, RHO)
            .vel([-1.0, 0.0, 0.1])
            .spin([-3.0, 8.0, -10.0]),
    ];
    c.physics = vec![
        "pair_style granular".into(),
        format!("pair_coeff * * {coeff}"),
        "neighbor 0.002 bin".into(),
        "neigh_modify delay 0 every 1 check yes".into(),
        "fix 1 all nve/sphere".into(),
    ];
    c.steps = steps;
    c.dump_every = 20;
    c.virial = true;
    c
}

fn assert_exact(c: &Case) {
    let d = run_and_compare(c);
    assert_eq!(
        d.max_rel, 0.0,
        "{}: not bit-identical: {}",
        c.name, d.where_
    );
}

#[test]
fn oblique_3d_sticking_and_sliding() {
    for (tag, mu) in [("stick", 10.0), ("slide", 0.02)] {
        for newton in [true, false] {
            let coeff = format!(
                "hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 {mu}"
            );
            assert_exact(&two_sphere_3d(
                &format!("oblique3d_{tag}_{newton}"),
                &coeff,
                newton,
                1500,
            ));
        }
    }
}

/// Every contact model family, each through a full collision.
#[test]
fn contact_model_zoo_3d() {
    let models = [
        ("hooke_vel", "hooke 1e4 0.5 damping velocity tangential linear_nohistory 0.5 0.3"),
        ("hooke_massvel_hist", "hooke 1e4 50 damping mass_velocity tangential linear_history 5e3 0.5 0.2"),
        ("hertz_visco", "hertz 1e6 20 tangential linear_history 5e5 0.5 0.2"),
        ("hertzmat_limit", "hertz/material 1e7 50 0.3 tangential mindlin 5e6 1.0 0.2 limit_damping"),
        ("rescale", "hertz/material 1e7 0.5 0.3 damping tsuji tangential mindlin_rescale NULL 1.0 0.1"),
        ("mindlin_force", "hertz/material 1e7 0.5 0.3 damping tsuji tangential mindlin/force NULL 1.0 0.1"),
        ("rescale_force", "hertz/material 1e7 0.5 0.3 damping tsuji tangential mindlin_rescale/force NULL 1.0 0.1"),
        ("roll_twist_sds", "hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.3 rolling sds 1e3 1e-2 0.1 twisting sds 1e2 1e-3 0.05"),
        ("twist_marshall", "hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.3 twisting marshall"),
        ("dmt", "dmt 1e7 0.5 0.3 0.5 damping tsuji tangential mindlin NULL 1.0 0.3"),
        ("jkr", "jkr 1e7 0.5 0.3 0.5 damping tsuji tangential mindlin NULL 1.0 0.3"),
    ];
    let mut failures = Vec::new();
    for (tag, m) in models {
        let c = two_sphere_3d(&format!("zoo_{tag}"), m, true, 1500);
        let d = run_and_compare(&c);
        if d.max_rel != 0.0 {
            failures.push(format!("{tag}: {:e} at {}", d.max_rel, d.where_));
        }
    }
    assert!(
        failures.is_empty(),
        "not bit-identical:\n{}",
        failures.join("\n")
    );
}

/// A 2-d pack between particle walls, `boundary p f p`: the bottom row is frozen (fix
/// freeze, also the meff rule), the top row is driven by fix move (shear + compression,
/// default lattice units), the bulk has nve/sphere disc + viscous, one probe particle has
/// setforce, enforce2d comes last.
fn sheared_pack(name: &str, newton: bool, steps: i64, sort: Option<(i64, f64)>) -> Case {
    let mut c = Case::new(name, 2);
    c.newton = newton;
    c.boundary = "p f p".into();
    let l = 0.06;
    c.lo = [0.0, 0.0, -0.001];
    c.hi = [l, l, 0.001];
    c.ntypes = 2;
    c.sort = sort;
    let mut rng = Lcg(777);
    let nwall = 10;
    let dw = l / nwall as f64;
    let mut bottom = Vec::new();
    let mut top = Vec::new();
    let mut bulk = Vec::new();
    for k in 0..nwall {
        c.particles
            .push(Particle::new([(k as f64 + 0.5) * dw, 0.004, 0.0], dw, RHO).of_type(2));
        bottom.push(c.particles.len());
    }
    let (nx, ny) = (8, 7);
    let (cx, cy) = (l / nx as f64, 0.044 / ny as f64);
    for iy in 0..ny {
        for ix in 0..nx {
            let d = 0.9 * cx.min(cy) * (0.85 + 0.15 * rng.next());
            let x = (ix as f64 + 0.5 + 0.1 * (rng.next() - 0.5)) * cx;
            let y = 0.008 + (iy as f64 + 0.5) * cy;
            let v = [0.2 * (rng.next() - 0.5), 0.2 * (rng.next() - 0.5), 0.0];
            c.particles.push(Particle::new([x, y, 0.0], d, RHO).vel(v));
            bulk.push(c.particles.len());
        }
    }
    for k in 0..nwall {
        c.particles
            .push(Particle::new([(k as f64 + 0.5) * dw, 0.056, 0.0], dw, RHO).of_type(2));
        top.push(c.particles.len());
    }
    let probe = vec![bulk[bulk.len() / 2]];
    c.groups = vec![
        ("bottom".into(), bottom),
        ("top".into(), top),
        ("bulk".into(), bulk),
        ("probe".into(), probe),
    ];
    c.physics = vec![
        "pair_style granular".into(),
        "pair_coeff * * hertz/material 1e7 0.5 0.3 damping tsuji tangential mindlin NULL 1.0 0.4"
            .into(),
        "pair_coeff 1 2 hertz/material 2e7 0.6 0.25 damping tsuji tangential mindlin_rescale NULL 1.0 0.5".into(),
        "neighbor 0.001 bin".into(),
        "neigh_modify delay 0 every 1 check yes".into(),
        "fix 1 bulk nve/sphere disc".into(),
        "fix 2 top move linear 0.5 -0.2 0".into(),
        "fix 3 bottom freeze".into(),
        "fix 4 bulk viscous 1e-3".into(),
        "fix 5 probe setforce NULL 0.0 NULL".into(),
        "fix 6 all enforce2d".into(),
    ];
    c.dt = 2e-6;
    c.steps = steps;
    c.dump_every = 250;
    c.virial = true;
    c.contacts = true;
    c
}

#[test]
fn sheared_pack_2d_newton_on_and_off() {
    let mut failures = Vec::new();
    for newton in [true, false] {
        let mut c = sheared_pack(&format!("shear_newton_{newton}"), newton, 12000, None);
        // contact/atom on a partial group: counts are asymmetric in LAMMPS too.
        c.contacts_group = "bulk".into();
        let d = run_and_compare(&c);
        if d.max_rel > 1e-6 {
            failures.push(format!("newton {newton}: {:e} at {}", d.max_rel, d.where_));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A dense periodic 3-d gas (3-d stencils, z ghosts), both newton settings.
#[test]
fn periodic_gas_3d() {
    let mut failures = Vec::new();
    for newton in [true, false] {
        let mut c = Case::new(&format!("gas3d_newton_{newton}"), 3);
        c.newton = newton;
        let l = 0.04;
        c.lo = [0.0; 3];
        c.hi = [l; 3];
        let n = 4;
        let cell = l / n as f64;
        let mut rng = Lcg(4242);
        for iz in 0..n {
            for iy in 0..n {
                for ix in 0..n {
                    let d = 0.85 * cell * (0.8 + 0.2 * rng.next());
                    let j = |k: usize, r: f64| (k as f64 + 0.5 + 0.2 * (r - 0.5)) * cell;
                    let x = [j(ix, rng.next()), j(iy, rng.next()), j(iz, rng.next())];
                    let v = [0.0, 1.0, 2.0].map(|_| 6.0 * (rng.next() - 0.5));
                    let w = [0.0, 1.0, 2.0].map(|_| 100.0 * (rng.next() - 0.5));
                    c.particles.push(Particle::new(x, d, RHO).vel(v).spin(w));
                }
            }
        }
        c.physics = vec![
            "pair_style granular".into(),
            "pair_coeff * * hertz/material 1e7 0.7 0.3 damping tsuji tangential mindlin NULL 1.0 0.3 rolling sds 1e3 1e-2 0.1".into(),
            "neighbor 0.001 bin".into(),
            "neigh_modify delay 0 every 1 check yes".into(),
            "fix 1 all nve/sphere".into(),
        ];
        c.dt = 2e-6;
        c.steps = 4000;
        c.dump_every = 200;
        c.virial = true;
        c.contacts = true;
        c.coord = Some(0.008);
        let d = run_and_compare(&c);
        if d.max_rel > 1e-6 {
            failures.push(format!("newton {newton}: {:e} at {}", d.max_rel, d.where_));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The classic gran/* pair styles through oblique 3-d collisions and the 2-d gas.
#[test]
fn classic_gran_styles() {
    let styles = [
        ("hooke", "gran/hooke 2e4 NULL 50 NULL 0.5 1"),
        ("hooke_history", "gran/hooke/history 2e4 NULL 50 NULL 0.5 1"),
        (
            "hooke_history_limit",
            "gran/hooke/history 2e4 1e4 200 NULL 0.3 1 limit_damping",
        ),
        (
            "hertz_history",
            "gran/hertz/history 2e6 NULL 2e3 NULL 0.3 1",
        ),
        (
            "hertz_history_nodamp_t",
            "gran/hertz/history 2e6 NULL 2e3 NULL 0.05 0",
        ),
    ];
    let mut failures = Vec::new();
    for (tag, st) in styles {
        for newton in [true, false] {
            let mut c = two_sphere_3d(&format!("classic_{tag}_{newton}"), "", newton, 1500);
            c.physics[0] = format!("pair_style {st}");
            c.physics[1] = "pair_coeff * *".into();
            let d = run_and_compare(&c);
            if d.max_rel != 0.0 {
                failures.push(format!(
                    "{tag} newton {newton}: {:e} at {}",
                    d.max_rel, d.where_
                ));
            }
        }
        let mut g = gas_2d(&format!("classic_gas_{tag}"), 5, true, 3000);
        g.physics[0] = format!("pair_style {st}");
        g.physics[1] = "pair_coeff * *".into();
        let d = run_and_compare(&g);
        if d.max_rel > 1e-6 {
            failures.push(format!("{tag} gas: {:e} at {}", d.max_rel, d.where_));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `run 250` + `run 150` re-runs setup (forces from full-step velocities, history frozen,
/// history carried over); `run ... pre no` continues without setup.
#[test]
fn consecutive_runs_with_and_without_setup() {
    let mut failures = Vec::new();
    for pre in [true, false] {
        for newton in [true, false] {
            let mut c = sheared_pack(&format!("runs_pre{pre}_newton{newton}"), newton, 3000, None);
            c.runs = vec![(1250, true), (1000, pre), (750, pre)];
            let d = run_and_compare(&c);
            if d.max_rel != 0.0 {
                failures.push(format!(
                    "pre {pre} newton {newton}: {:e} at {}",
                    d.max_rel, d.where_
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// fix move wiggle in lattice units (the default), NULL components integrated, and a
/// user atom-sort bin size with frequent sorts.
#[test]
fn wiggle_lattice_units_and_frequent_sort() {
    let mut failures = Vec::new();
    for newton in [true, false] {
        let mut c = sheared_pack(
            &format!("wiggle_newton_{newton}"),
            newton,
            6000,
            Some((100, 0.004)),
        );
        c.lattice = Some(("sq".into(), 0.01));
        for l in c.physics.iter_mut() {
            if l.starts_with("fix 2 ") {
                *l = "fix 2 top move wiggle 0.2 NULL 0 0.004".into();
            }
        }
        let d = run_and_compare(&c);
        if d.max_rel != 0.0 {
            failures.push(format!("newton {newton}: {:e} at {}", d.max_rel, d.where_));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Gravity-driven settling onto a frozen floor (fix gravity vector and spherical forms,
/// 2-d and 3-d).
#[test]
fn gravity_settling() {
    let mut failures = Vec::new();
    let cases = [
        (2, "fix g bulk gravity 9.81 vector 0 -1 0"),
        (2, "fix g bulk gravity 9.81 spherical 0 -170"),
        // Thin periodic z slab: ghosts need two swaps per side, images of an atom meet
        // their own original.
        (3, "fix g bulk gravity 9.81 vector 0.1 -1 0.05"),
    ];
    for (k, (dim, grav)) in cases.into_iter().enumerate() {
        let mut c = sheared_pack(&format!("gravity_{k}_{dim}d"), true, 8000, None);
        c.physics
            .retain(|l| !l.starts_with("fix 2 ") && !l.starts_with("fix 5 "));
        if dim == 3 {
            c.dimension = 3;
            c.lo[2] = -0.004;
            c.hi[2] = 0.004;
            c.physics.retain(|l| !l.contains("enforce2d"));
            for l in c.physics.iter_mut() {
                if l.starts_with("fix 1 ") {
                    *l = "fix 1 bulk nve/sphere".into();
                }
            }
        }
        let k = c
            .physics
            .iter()
            .position(|l| l.starts_with("fix 3 "))
            .unwrap();
        c.physics.insert(k + 1, grav.into());
        let d = run_and_compare(&c);
        if d.max_rel != 0.0 {
            failures.push(format!("{grav} ({dim}d): {:e} at {}", d.max_rel, d.where_));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A larger 2-d gas (400 discs, 8000 steps): many bins, sorts and rebuilds.
#[test]
fn larger_gas_2d_stays_bit_identical() {
    let mut c = gas_2d("gas2d_400", 20, true, 8000);
    c.dump_every = 1000;
    c.contacts = true;
    let d = run_and_compare(&c);
    assert_eq!(d.max_rel, 0.0, "deviation {:e} at {}", d.max_rel, d.where_);
}

/// Rebuild decisions: LAMMPS defaults (delay 10, with dangerous builds), `every`/`check
/// no`, `once`-free variants; counts of builds and dangerous builds are compared too.
#[test]
fn neighbor_rebuild_policies() {
    let mut failures = Vec::new();
    let policies = [
        ("default", None),
        (
            "every3_nocheck",
            Some("neigh_modify delay 0 every 3 check no"),
        ),
        (
            "every2_delay4",
            Some("neigh_modify delay 4 every 2 check yes"),
        ),
        // Tiny skin with the default delay 10: dangerous builds (missed contacts) happen,
        // identically in both.
        ("default_tinyskin", Some("neighbor 0.00005 bin")),
    ];
    for (tag, policy) in policies {
        let mut c = gas_2d(&format!("neigh_{tag}"), 6, true, 4000);
        c.physics.retain(|l| !l.starts_with("neigh_modify"));
        if let Some(p) = policy {
            c.physics.push(p.into());
        }
        let d = run_and_compare(&c);
        if d.max_rel != 0.0 {
            failures.push(format!("{tag}: {:e} at {}", d.max_rel, d.where_));
        }
    }
    // Non-periodic box: no ghosts at all.
    let mut c = two_sphere_3d(
        "oblique3d_fff",
        "hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.3",
        true,
        1500,
    );
    c.boundary = "f f f".into();
    let d = run_and_compare(&c);
    if d.max_rel != 0.0 {
        failures.push(format!("fff: {:e} at {}", d.max_rel, d.where_));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The paper's protocol in miniature: a hexagonal 2-d crystal between particle walls
/// (Hertz–Mindlin–Tsuji, e = 0.6, ν = 0.45, E = 1 MPa), relaxed frictionless with the
/// walls' y fixed and the top wall free to slide as a unit (aveforce), then friction is
/// switched on (pair_coeff between runs, history carried) and the top wall is driven.
#[test]
fn paper_like_shear_of_a_hexagonal_crystal() {
    for newton in [true, false] {
        let mut c = Case::new(&format!("paper_like_newton_{newton}"), 2);
        c.newton = newton;
        c.boundary = "p f p".into();
        let d = 0.01;
        let alpha = 0.95;
        let (nx, ny) = (8usize, 6usize);
        let a = alpha * d;
        let h = 3f64.sqrt() / 2.0 * a;
        let l = nx as f64 * a;
        c.lo = [0.0, -0.5 * d, -0.001];
        c.hi = [l, (ny as f64 + 1.0) * h + 0.5 * d, 0.001];
        let mut groups: [Vec<usize>; 3] = Default::default();
        for row in 0..=ny + 1 {
            let off = if row % 2 == 1 { 0.5 * a } else { 0.0 };
            for k in 0..nx {
                let x = (k as f64 + 0.25) * a + off;
                // Slight polydispersity so the crystal is not perfectly symmetric.
                let dk = d * (1.0 - 0.01 * ((row * 7 + k * 3) % 5) as f64);
                c.particles
                    .push(Particle::new([x, row as f64 * h, 0.0], dk, 1000.0));
                let g = if row == 0 {
                    0
                } else if row == ny + 1 {
                    1
                } else {
                    2
                };
                groups[g].push(c.particles.len());
            }
        }
        let [bottom, top, bulk] = groups;
        c.groups = vec![
            ("bottom".into(), bottom),
            ("top".into(), top),
            ("bulk".into(), bulk),
        ];
        c.physics = vec![
            "pair_style granular".into(),
            "pair_coeff * * hertz/material 1e6 0.6 0.45 damping tsuji tangential mindlin NULL 1.0 0.0".into(),
            "neighbor 0.002 bin".into(),
            "neigh_modify delay 0".into(),
            "fix 1 all nve/sphere disc".into(),
            "fix 2 bottom setforce 0 0 0".into(),
            "fix 3 top setforce NULL 0 NULL".into(),
            "fix 4 top aveforce 0 NULL NULL".into(),
            "fix 5 all enforce2d".into(),
        ];
        c.dt = 8.9e-6;
        c.runs = vec![(1500, true), (2500, true)];
        c.interludes = vec![vec![
            "pair_coeff * * hertz/material 1e6 0.6 0.45 damping tsuji tangential mindlin NULL 1.0 0.3".into(),
            "unfix 4".into(),
            "fix 6 top move linear 0.2 0 0 units box".into(),
            "fix 5 all enforce2d".into(),
        ]];
        c.dump_every = 250;
        c.virial = true;
        c.contacts = true;
        c.contacts_group = "bulk".into();
        let dev = run_and_compare(&c);
        assert_eq!(
            dev.max_rel, 0.0,
            "newton {newton}: {:e} at {}",
            dev.max_rel, dev.where_
        );
    }
}

/// fix wall/gran: granular (2021 wall modulus, Mindlin-NULL and re-applied Tsuji bugs),
/// classic styles, both planes of `zplane lo hi`, wiggle, shear and a z cylinder.
#[test]
fn granular_walls() {
    let walls = [
        ("granular_zplane", "p p f", "fix w all wall/gran granular hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.4 zplane 0.0 NULL"),
        ("granular_roll_limit", "p p f", "fix w all wall/gran granular hertz/material 1e7 0.8 0.3 tangential mindlin_rescale 1e6 1.0 0.4 rolling sds 1e3 1e-3 0.1 twisting marshall limit_damping zplane 0.0 NULL"),
        // Not compared: a JKR wall makes lmp itself fail (non-numeric coordinates), and
        // LAMMPS's DMT wall reads an uninitialised surface energy in its friction limit.
        ("hooke_hist_two_planes", "p p f", "fix w all wall/gran hooke/history 2e4 NULL 50 NULL 0.5 1 zplane 0.0 0.03"),
        ("hertz_hist_wiggle", "p p f", "fix w all wall/gran hertz/history 2e6 NULL 2e3 NULL 0.3 1 zplane 0.0 NULL wiggle z 0.001 0.01"),
        ("hooke_shear", "p p f", "fix w all wall/gran hooke 2e4 NULL 50 NULL 0.5 1 zplane 0.0 NULL shear x 0.3"),
        ("cylinder", "f f p", "fix w all wall/gran hertz/history 2e6 NULL 2e3 NULL 0.3 1 zcylinder 0.012"),
    ];
    let mut failures = Vec::new();
    for (tag, boundary, wall) in walls {
        let mut c = Case::new(&format!("wall_{tag}"), 3);
        c.boundary = boundary.into();
        c.lo = [-0.015, -0.015, 0.0];
        c.hi = [0.015, 0.015, 0.03];
        let mut rng = Lcg(99);
        for iz in 0..2 {
            for iy in 0..3 {
                for ix in 0..3 {
                    let x = [
                        -0.008 + 0.008 * ix as f64 + 0.001 * (rng.next() - 0.5),
                        -0.008 + 0.008 * iy as f64 + 0.001 * (rng.next() - 0.5),
                        0.006 + 0.008 * iz as f64,
                    ];
                    let v = [0.5 * (rng.next() - 0.5), 0.5 * (rng.next() - 0.5), -0.3];
                    let w = [20.0 * (rng.next() - 0.5), 20.0 * (rng.next() - 0.5), 0.0];
                    c.particles.push(
                        Particle::new(x, 0.006 + 0.001 * rng.next(), RHO)
                            .vel(v)
                            .spin(w),
                    );
                }
            }
        }
        c.physics = vec![
            "pair_style granular".into(),
            "pair_coeff * * hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.3".into(),
            "neighbor 0.001 bin".into(),
            "neigh_modify delay 0".into(),
            "fix 1 all nve/sphere".into(),
            "fix g all gravity 9.81 vector 0 0 -1".into(),
            wall.into(),
        ];
        c.dt = 2e-6;
        // Several runs: the 2021 wall re-applies its Tsuji conversion at every init.
        c.runs = vec![(2000, true), (2000, true), (2000, false)];

        c.dump_every = 200;
        c.virial = true;
        let d = run_and_compare(&c);
        if d.max_rel != 0.0 {
            failures.push(format!("{tag}: {:e} at {}", d.max_rel, d.where_));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// fix move rotate: the top wall row of the pack swings about the box centre (2-d), and
/// in 3-d a group spins about a tilted axis (positions, velocities and ω prescribed).
#[test]
fn move_rotate() {
    let mut failures = Vec::new();
    let mut c = sheared_pack("rotate_2d", true, 4000, None);
    for l in c.physics.iter_mut() {
        if l.starts_with("fix 2 ") {
            *l = "fix 2 top move rotate 0.03 0.03 0 0 0 1 0.5 units box".into();
        }
    }
    let d = run_and_compare(&c);
    if d.max_rel != 0.0 {
        failures.push(format!("2d: {:e} at {}", d.max_rel, d.where_));
    }
    let mut c = Case::new("rotate_3d", 3);
    c.lo = [0.0; 3];
    c.hi = [0.04; 3];
    let mut rng = Lcg(31);
    for iz in 0..3 {
        for iy in 0..3 {
            for ix in 0..3 {
                let mut j = |k: usize| 0.0067 + 0.0133 * k as f64 + 0.001 * (rng.next() - 0.5);
                let x = [j(ix), j(iy), j(iz)];
                let v = [0.0, 1.0, 2.0].map(|_| 2.0 * (rng.next() - 0.5));
                c.particles.push(Particle::new(x, 0.009, RHO).vel(v));
            }
        }
    }
    c.groups = vec![("spin".into(), (1..=9).collect())];
    c.physics = vec![
        "pair_style granular".into(),
        "pair_coeff * * hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.3"
            .into(),
        "neighbor 0.001 bin".into(),
        "neigh_modify delay 0".into(),
        "fix 1 all nve/sphere".into(),
        "fix 2 spin move rotate 0.02 0.02 0.02 1 2 0.5 0.2".into(),
    ];
    c.steps = 3000;
    c.dt = 2e-6;
    c.dump_every = 300;
    let d = run_and_compare(&c);
    if d.max_rel != 0.0 {
        failures.push(format!("3d: {:e} at {}", d.max_rel, d.where_));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Cutoffs and bin sizes change the bins and therefore the neighbour order (and so the
/// force summation order): global and per-pair pair cutoffs, `neigh_modify binsize`,
/// `comm_modify cutoff`, atom sort bin size.
#[test]
fn cutoffs_and_bin_sizes() {
    let mut failures = Vec::new();
    type Variant = (&'static str, fn(&mut Case));
    let variants: [Variant; 6] = [
        ("no_sort", |c| c.sort = Some((0, 0.0))),
        ("global_cutoff", |c| {
            c.physics[0] = "pair_style granular 0.025".into()
        }),
        ("pair_cutoff", |c| c.physics[1].push_str(" cutoff 0.03")),
        ("user_binsize", |c| {
            c.physics.push("neigh_modify binsize 0.004".into())
        }),
        ("comm_cutoff", |c| c.comm_cutoff = 0.04),
        ("sort_binsize", |c| c.sort = Some((50, 0.02))),
    ];
    for (tag, f) in variants {
        let mut c = gas_2d(&format!("cut_{tag}"), 7, true, 3000);
        f(&mut c);
        let d = run_and_compare(&c);
        if d.max_rel != 0.0 {
            failures.push(format!("{tag}: {:e} at {}", d.max_rel, d.where_));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// compute pair/local (both cutoff styles, newton on/off de-duplication, rolling and
/// twisting columns) against lmp's dump local.
#[test]
fn pair_local_rows() {
    let mut failures = Vec::new();
    for (newton, radius) in [(true, false), (false, false), (true, true), (false, true)] {
        let mut c = gas_2d(&format!("pair_local_{newton}_{radius}"), 5, newton, 2000);
        c.physics[1] = "pair_coeff * * hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.3 rolling sds 1e3 1e-2 0.1 twisting marshall".into();
        c.pair_local = Some(radius);
        let d = run_and_compare(&c);
        if d.max_rel != 0.0 {
            failures.push(format!(
                "newton {newton} radius {radius}: {:e} at {}",
                d.max_rel, d.where_
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Atoms leaving through fixed boundaries are deleted (the last atom fills the hole),
/// which reorders the survivors; `thermo_modify lost ignore` keeps lmp running.
#[test]
fn lost_atoms_through_fixed_faces() {
    let mut c = gas_2d("lost_atoms", 6, true, 3000);
    c.boundary = "f f p".into();
    c.deck_only = vec!["thermo_modify lost ignore".into()];
    let d = run_and_compare(&c);
    assert_eq!(d.max_rel, 0.0, "deviation {:e} at {}", d.max_rel, d.where_);
}

/// LAMMPS quirk: a repeated `pair_style granular` keeps the coefficients but clears the
/// history flags, so Mindlin contacts fall back to the history-free tangential branch.
#[test]
fn reissued_pair_style_drops_tangential_history() {
    let mut c = two_sphere_3d(
        "reissued_pair_style",
        "hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.3",
        true,
        1500,
    );
    c.physics.insert(2, "pair_style granular".into());
    let d = run_and_compare(&c);
    assert_eq!(d.max_rel, 0.0, "deviation {:e} at {}", d.max_rel, d.where_);
}
