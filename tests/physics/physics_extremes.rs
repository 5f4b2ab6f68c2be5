//! The contact law at extreme parameters, each against a closed form or a stated bound:
//! friction μp = 0, 1, 10 (Coulomb bound at every step; μp = 0: no tangential force or
//! torque), grazing contact at zero overlap, a contact of a few nanometres, a very large
//! overlap (finite, bit-identical to LAMMPS), and the timestep at 0.5x, 1x and 2x the
//! critical Hertz timestep. Restitution, Hertz forces over E = 1e4..1e9 Pa and energy
//! conservation are in tests/physics_closed_form.rs.

use crate::support::closed_form as closed_form_support;
use crate::support::physics as physics_support;

use closed_form_support::{
    hertz_closed_form, mass, rel, run_collision, two_spheres, Collision, E, NU, R, RHO,
};
use lmp_rs::engine::physics::ForceFlags;
use lmp_rs::engine::state::world::World;
use physics_support::{run_and_compare, Case, Particle};

/// Unit normal from atom 1 to atom 0 and the force on atom 0, split into its normal
/// component and the magnitude of its tangential part.
fn normal_tangential(w: &World) -> (f64, f64, f64) {
    let (i, j) = if w.atoms.tag[0] == 1 { (0, 1) } else { (1, 0) };
    let d: Vec<f64> = (0..3).map(|k| w.atoms.x[i][k] - w.atoms.x[j][k]).collect();
    let r = d.iter().map(|v| v * v).sum::<f64>().sqrt();
    let n: Vec<f64> = d.iter().map(|v| v / r).collect();
    let f = w.atoms.f[i];
    let fn_ = (0..3).map(|k| f[k] * n[k]).sum::<f64>();
    let ft2: f64 = (0..3).map(|k| (f[k] - fn_ * n[k]).powi(2)).sum();
    let fmag = f.iter().map(|v| v * v).sum::<f64>().sqrt();
    (fn_, ft2.sqrt(), fmag)
}

/// Oblique impact (relative normal speed 0.2 m/s, tangential `vt`) with Hertz-Mindlin and
/// Tsuji damping (the dislocation deck's contact law) at friction `mu`. Checks the Coulomb
/// bound |Ft| <= μ |Fn| at every contact step; returns the collision, the largest
/// |Ft| / (μ |Fn|) seen, and the largest |torque| and |ω| seen.
fn oblique(mu: f64, vt: f64) -> (Collision, f64, f64, f64) {
    let coeff =
        format!("hertz/material {E} 0.6 {NU} damping tsuji tangential mindlin NULL 1.0 {mu}");
    let (dmax, tc, _) = hertz_closed_form(E, 0.2);
    let (mut w, mut p) = two_spheres(&coeff, 0.1, vt, 1e-6, tc / 2000.0);
    let (mut ratio_max, mut torque_max, mut omega_max) = (0.0f64, 0.0f64, 0.0f64);
    let col = run_collision(&mut w, &mut p, 0.1, 100_000, |w, _| {
        for i in 0..2 {
            let t = w.atoms.torque[i];
            let o = w.atoms.omega[i];
            assert!(
                t.iter()
                    .chain(&o)
                    .chain(&w.atoms.f[i])
                    .all(|v| v.is_finite()),
                "μ {mu}: non-finite force, torque or ω"
            );
            torque_max = torque_max.max(t.iter().map(|v| v.abs()).fold(0.0, f64::max));
            omega_max = omega_max.max(o.iter().map(|v| v.abs()).fold(0.0, f64::max));
        }
        let (fnorm, ft, fmag) = normal_tangential(w);
        if fmag == 0.0 {
            return;
        }
        // The pair's tangential force is rescaled to μ F_ncrit (F_ncrit = |F_ntot| for
        // Hertz, reference §1.4 step 8); the stored displacement is re-projected only when
        // its normal part exceeds 1e-10 F_scrit, hence the 1e-9 relative slack.
        let bound = mu * fnorm.abs() * (1.0 + 1e-9) + 1e-12 * fmag;
        assert!(
            ft <= bound,
            "μ {mu}: |Ft| {ft:e} > μ|Fn| {:e}",
            mu * fnorm.abs()
        );
        if mu > 0.0 && fnorm.abs() > 0.0 {
            ratio_max = ratio_max.max(ft / (mu * fnorm.abs()));
        }
    });
    assert!(col.separated, "μ {mu}: the spheres never separated");
    assert!(
        col.max_overlap > 0.3 * dmax,
        "μ {mu}: no real contact ({:e})",
        col.max_overlap
    );
    eprintln!(
        "μ {mu}, vt {vt}: max |Ft|/(μ|Fn|) {ratio_max:.6}, max |torque| {torque_max:e}, max |ω| {omega_max:e}, e_n {:.4}",
        col.restitution
    );
    (col, ratio_max, torque_max, omega_max)
}

#[test]
fn frictionless_contact_has_no_tangential_force_or_torque() {
    let (_, _, torque, omega) = oblique(0.0, 1.0);
    assert_eq!(torque, 0.0, "torque with μ = 0");
    assert_eq!(omega, 0.0, "spin with μ = 0");
}

#[test]
fn coulomb_bound_holds_at_mu_1_and_10() {
    // vt/vn = 5. Sliding from the first contact step needs |Ft|/|Fn| = (k_t/k_n)(vt/vn)
    // > μ, with k_t/k_n = 8G*/((4/3)E*) = 2.2 here: true at μ = 1, so the bound must be
    // reached there, not only respected. At μ = 10 the contact sticks at first and slides
    // near separation, where Fn ∝ a³ falls faster than the Mindlin Ft ∝ a.
    let (_, r1, t1, _) = oblique(1.0, 1.0);
    assert!(
        r1 > 0.999_999,
        "μ = 1 never reached the Coulomb limit ({r1})"
    );
    assert!(t1 > 0.0, "μ = 1 gave no torque");
    let (_, r10, t10, _) = oblique(10.0, 1.0);
    assert!(t10 > 0.0, "μ = 10 gave no torque");
    assert!(
        r10 > 0.999_999,
        "μ = 10 never reached the Coulomb limit ({r10})"
    );
}

#[test]
fn grazing_at_zero_overlap_gives_no_force_and_no_nan() {
    // Centres exactly 2R apart (rsq == radsum², not touching: LAMMPS's test is strict),
    // sliding past each other: the distance only grows, so no force, ever.
    let coeff =
        format!("hertz/material {E} 0.6 {NU} damping tsuji tangential mindlin NULL 1.0 0.5");
    let (mut w, mut p) = two_spheres(&coeff, 0.0, 1.0, 0.0, 1e-6);
    let r0 = w.atoms.x[1][0] - w.atoms.x[0][0];
    assert_eq!(r0, 2.0 * R, "setup: centres not exactly 2R apart");
    p.setup(&mut w, ForceFlags::default()).unwrap();
    for step in 0..200 {
        if step > 0 {
            p.step(&mut w, ForceFlags::default()).unwrap();
        }
        for i in 0..2 {
            for v in w.atoms.f[i].iter().chain(&w.atoms.torque[i]) {
                assert_eq!(*v, 0.0, "step {step}: force or torque at zero overlap");
            }
            assert!(w.atoms.x[i].iter().all(|v| v.is_finite()));
        }
    }
}

#[test]
fn nanometre_overlap_force_is_the_hertz_law() {
    // Approach at 1e-6 m/s with no damping: the overlap grows to ~2e-10 m in 200 steps of
    // 1e-6 s. At every step the force is (4/3) E* sqrt(R* δ) δ (Hertz; reference §1.4 step
    // 4), to 1e-9 relative: no cancellation or NaN at a vanishing contact.
    let coeff = format!(
        "hertz/material {E} 0.0 {NU} damping viscoelastic tangential linear_nohistory 0.0 0.0"
    );
    let (mut w, mut p) = two_spheres(&coeff, 1e-6, 0.0, 0.0, 1e-6);
    p.setup(&mut w, ForceFlags::default()).unwrap();
    let es = E / (2.0 * (1.0 - NU * NU));
    let mut touched = 0;
    for _ in 0..200 {
        p.step(&mut w, ForceFlags::default()).unwrap();
        let r = w.atoms.x[1][0] - w.atoms.x[0][0];
        let delta = 2.0 * R - r;
        let f = w.atoms.f[0][0].abs();
        assert!(f.is_finite());
        if delta > 0.0 {
            touched += 1;
            let hertz = 4.0 / 3.0 * es * (R / 2.0 * delta).sqrt() * delta;
            assert!(
                rel(f, hertz) < 1e-9,
                "δ {delta:e}: F {f:e} vs Hertz {hertz:e}"
            );
        } else {
            assert_eq!(f, 0.0, "force without overlap");
        }
    }
    assert!(touched > 100, "only {touched} steps in contact");
}

/// Two spheres whose centres are `frac` · 2R apart, at rest.
fn deep_overlap_case(frac: f64) -> Case {
    let mut c = Case::new(&format!("deep_overlap_{frac}"), 3);
    c.boundary = "f f f".into();
    c.lo = [-0.1; 3];
    c.hi = [0.1; 3];
    c.particles = vec![
        Particle::new([-frac * R, 0.0, 0.0], 2.0 * R, RHO),
        Particle::new([frac * R, 0.0, 0.0], 2.0 * R, RHO),
    ];
    c.physics = vec![
        "pair_style granular".into(),
        format!("pair_coeff * * hertz/material {E} 0.6 {NU} damping tsuji tangential mindlin NULL 1.0 0.5"),
        "neighbor 0.002 bin".into(),
        "neigh_modify delay 0 every 1 check yes".into(),
        "fix 1 all nve/sphere".into(),
    ];
    c.dt = 1e-7;
    c.steps = 200;
    c.dump_every = 20;
    c
}

#[test]
fn very_large_overlap_is_finite_hertz_and_matches_lammps() {
    // Overlap 1.9 R (centres 0.1 R apart): the setup force is the Hertz law at that
    // overlap, and the violent separation that follows is finite and bit-identical to
    // Debian's lmp. (Coincident centres are not tested: LAMMPS divides by r = 0 there.)
    for frac in [0.05, 0.5] {
        let c = deep_overlap_case(frac);
        let (mut w, mut p) = c.build();
        p.setup(&mut w, ForceFlags::default()).unwrap();
        let r = w.atoms.x[1][0] - w.atoms.x[0][0];
        let delta = 2.0 * R - r;
        let es = E / (2.0 * (1.0 - NU * NU));
        let hertz = 4.0 / 3.0 * es * (R / 2.0 * delta).sqrt() * delta;
        let f = w.atoms.f[0][0].abs();
        assert!(rel(f, hertz) < 1e-12, "δ {delta:e}: F {f:e} vs {hertz:e}");
        for _ in 0..c.steps {
            p.step(&mut w, ForceFlags::default()).unwrap();
            for i in 0..2 {
                assert!(w.atoms.f[i]
                    .iter()
                    .chain(&w.atoms.x[i])
                    .chain(&w.atoms.v[i])
                    .all(|v| v.is_finite()));
            }
        }
        let d = run_and_compare(&c);
        assert_eq!(
            d.max_rel, 0.0,
            "overlap {frac}: not bit-identical: {}",
            d.where_
        );
    }
}

/// Critical timestep of the head-on Hertz collision: velocity Verlet on a spring k is
/// stable for dt < 2/ω, ω = sqrt(k/m*). The stiffest point of the contact is the maximum
/// overlap, k_max = dF/dδ = 2 E* sqrt(R* δmax), so dt_crit = 2 sqrt(m*/k_max). With
/// E* sqrt(R*) δmax^{5/2} = (15/16) m* v², ω_max = sqrt(15/8) v/δmax and
/// dt_crit = t_c / 2.015 (t_c = 2.9432 δmax/v, the Hertz contact time).
fn hertz_critical_dt(e_mod: f64, v: f64) -> f64 {
    let (dmax, _, _) = hertz_closed_form(e_mod, v);
    let es = e_mod / (2.0 * (1.0 - NU * NU));
    let kmax = 2.0 * es * (R / 2.0 * dmax).sqrt();
    2.0 * (mass() / 2.0 / kmax).sqrt()
}

#[test]
fn timestep_at_half_one_and_two_critical() {
    let v0 = 0.5;
    let (_, tc, _) = hertz_closed_form(E, 2.0 * v0);
    let dtc = hertz_critical_dt(E, 2.0 * v0);
    assert!(rel(tc / dtc, 2.015) < 1e-3, "t_c/dt_crit = {}", tc / dtc);
    let coeff = format!(
        "hertz/material {E} 0.0 {NU} damping viscoelastic tangential linear_nohistory 0.0 0.0"
    );
    // The phase of the first contact step within dt matters at large dt: several start gaps.
    let gaps = [1.0e-4, 1.13e-4, 1.29e-4, 1.41e-4, 1.57e-4];
    let mut worst = [0.0f64; 3];
    for (k, factor) in [0.5, 1.0, 2.0].into_iter().enumerate() {
        for gap in gaps {
            let (mut w, mut p) = two_spheres(&coeff, v0, 0.0, gap, factor * dtc);
            let col = run_collision(&mut w, &mut p, v0, 10_000, |_, _| {});
            let err = if col.separated && col.restitution.is_finite() {
                (col.restitution - 1.0).abs()
            } else {
                f64::INFINITY
            };
            eprintln!(
                "dt = {factor} dt_crit ({:.3e} s), gap {gap:e}: {} steps in contact, e = {:.4}, KE ratio {:.4}",
                factor * dtc,
                col.steps_in_contact,
                col.restitution,
                col.ke_ratio
            );
            worst[k] = worst[k].max(err);
        }
    }
    // elastic contact: the exact restitution is 1
    assert!(worst[0] < 0.05, "0.5 dt_crit: |e - 1| up to {}", worst[0]);
    assert!(worst[2] > 0.05, "2 dt_crit: |e - 1| only {}", worst[2]);
    eprintln!(
        "worst |e - 1|: 0.5x {:.3e}, 1x {:.3e}, 2x {:.3e}",
        worst[0], worst[1], worst[2]
    );
}
