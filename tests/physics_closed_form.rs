//! Closed-form checks of the contact laws (no LAMMPS needed): Hertz contact time and
//! maximum overlap, the 2021 Tsuji restitution, energy conservation without damping.

mod physics_support;

use lmp_rs::engine::physics::{ForceFlags, Physics};
use lmp_rs::engine::world::World;
use physics_support::{Case, Particle};

const R: f64 = 0.005;
const RHO: f64 = 2500.0;
const E: f64 = 1e7;
const NU: f64 = 0.3;

/// Head-on collision of two equal spheres approaching at ±v0 along x in a large
/// non-periodic box.
fn head_on(coeff: &str, v0: f64, dt: f64) -> (World, Physics) {
    let mut c = Case::new("head_on", 3);
    c.boundary = "f f f".into();
    c.lo = [-0.1; 3];
    c.hi = [0.1; 3];
    let gap = 1e-4;
    c.particles = vec![
        Particle::new([-(R + gap / 2.0), 0.0, 0.0], 2.0 * R, RHO).vel([v0, 0.0, 0.0]),
        Particle::new([R + gap / 2.0, 0.0, 0.0], 2.0 * R, RHO).vel([-v0, 0.0, 0.0]),
    ];
    c.physics = vec![
        "pair_style granular".into(),
        format!("pair_coeff * * {coeff}"),
        "neighbor 0.002 bin".into(),
        "neigh_modify delay 0 every 1 check yes".into(),
        "fix 1 all nve/sphere".into(),
    ];
    c.dt = dt;
    c.build()
}

struct Collision {
    max_overlap: f64,
    contact_time: f64,
    /// Relative normal velocity after / before (restitution coefficient).
    restitution: f64,
    ke_ratio: f64,
}

fn collide(coeff: &str, v0: f64, dt: f64) -> Collision {
    let (mut w, mut p) = head_on(coeff, v0, dt);
    let ke = |w: &World| -> f64 {
        (0..2)
            .map(|i| 0.5 * w.atoms.rmass[i] * w.atoms.v[i][0] * w.atoms.v[i][0])
            .sum()
    };
    let ke0 = ke(&w);
    p.setup(&mut w, ForceFlags::default()).unwrap();
    let (mut max_overlap, mut in_contact, mut steps_in_contact) = (0.0f64, false, 0u64);
    let mut separated = false;
    for _ in 0..200_000 {
        p.step(&mut w, ForceFlags::default()).unwrap();
        let r = (w.atoms.x[1][0] - w.atoms.x[0][0]).abs();
        let overlap = 2.0 * R - r;
        if overlap > 0.0 {
            in_contact = true;
            steps_in_contact += 1;
            max_overlap = max_overlap.max(overlap);
        } else if in_contact {
            separated = true;
            break;
        }
    }
    assert!(separated, "particles never separated");
    eprintln!("{coeff}: max overlap {max_overlap:e}, contact steps {steps_in_contact}");
    let (i, j) = if w.atoms.tag[0] == 1 { (0, 1) } else { (1, 0) };
    let vrel_after = w.atoms.v[j][0] - w.atoms.v[i][0];
    eprintln!(
        "  e = {:.6}, KE ratio {:.6}",
        vrel_after / (2.0 * v0),
        ke(&w) / ke0
    );
    Collision {
        max_overlap,
        contact_time: steps_in_contact as f64 * dt,
        restitution: vrel_after / (2.0 * v0),
        ke_ratio: ke(&w) / ke0,
    }
}

#[test]
fn hertz_head_on_matches_theory() {
    let v0 = 0.5;
    let col = collide(
        &format!(
            "hertz/material {E} 0.0 {NU} damping viscoelastic tangential linear_nohistory 0.0 0.0"
        ),
        v0,
        1e-7,
    );
    // Hertz theory for equal spheres: E* = E/(2(1-ν²)), R* = R/2, m* = m/2, v = 2 v0.
    let m = 4.0 / 3.0 * std::f64::consts::PI * R * R * R * RHO;
    let (es, rs, ms, v) = (E / (2.0 * (1.0 - NU * NU)), R / 2.0, m / 2.0, 2.0 * v0);
    let dmax = (15.0 * ms * v * v / (16.0 * es * rs.sqrt())).powf(0.4);
    // Contact time 2·∫ dδ/sqrt(v² - (16/15)(E*√R*/m*) δ^{5/2}) = 2.9432 δmax / v.
    let tc = 2.943_2 * dmax / v;
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    assert!(
        rel(col.max_overlap, dmax) < 0.01,
        "overlap {} vs {}",
        col.max_overlap,
        dmax
    );
    assert!(
        rel(col.contact_time, tc) < 0.01,
        "contact time {} vs {}",
        col.contact_time,
        tc
    );
    // No damping: elastic to integration accuracy.
    assert!(
        (col.ke_ratio - 1.0).abs() < 1e-6,
        "KE ratio {}",
        col.ke_ratio
    );
    assert!(
        (col.restitution - 1.0).abs() < 1e-6,
        "e {}",
        col.restitution
    );
}

#[test]
fn tsuji_2021_restitution_is_0_8534_for_input_0_8() {
    // Reference §8.3: the 2021 polynomial under-damps; e_in = 0.8 gives e ≈ 0.8534,
    // KE_after/KE_before = 0.72830, independent of impact speed for Hertz.
    for v0 in [0.2, 1.0] {
        let col = collide(
            &format!(
                "hertz/material {E} 0.8 {NU} damping tsuji tangential linear_nohistory 0.0 0.0"
            ),
            v0,
            1e-7,
        );
        assert!(
            (col.restitution - 0.85338).abs() < 1e-4,
            "v0 {v0}: e = {}",
            col.restitution
        );
        assert!(
            (col.ke_ratio - 0.72830).abs() < 1e-3,
            "v0 {v0}: KE ratio {}",
            col.ke_ratio
        );
    }
}

#[test]
fn tsuji_with_unit_restitution_is_nearly_elastic() {
    // α(1) = 3e-4 (the polynomial does not vanish exactly at e = 1).
    let col = collide(
        &format!("hertz/material {E} 1.0 {NU} damping tsuji tangential linear_nohistory 0.0 0.0"),
        0.5,
        1e-7,
    );
    assert!(
        col.restitution > 0.999 && col.restitution <= 1.0 + 1e-9,
        "e = {}",
        col.restitution
    );
}

#[test]
fn hooke_contact_time_is_half_period() {
    // Linear spring without damping: t_c = π sqrt(m*/k), δmax = v sqrt(m*/k).
    let kn = 1e4;
    let col = collide(
        &format!("hooke {kn} 0.0 damping velocity tangential linear_nohistory 0.0 0.0"),
        0.05,
        1e-6,
    );
    let m = 4.0 / 3.0 * std::f64::consts::PI * R * R * R * RHO;
    let ms = m / 2.0;
    let tc = std::f64::consts::PI * (ms / kn).sqrt();
    let dmax = 0.1 * (ms / kn).sqrt();
    assert!(
        (col.contact_time - tc).abs() / tc < 0.01,
        "{} vs {}",
        col.contact_time,
        tc
    );
    assert!(
        (col.max_overlap - dmax).abs() / dmax < 0.01,
        "{} vs {}",
        col.max_overlap,
        dmax
    );
}
