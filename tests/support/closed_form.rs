//! Two equal spheres colliding in a large non-periodic box, stepped by the engine, with
//! what the closed-form checks measure (physics_closed_form, physics_extremes).

use super::physics::{Case, Particle};
use lmp_rs::engine::physics::{ForceFlags, Physics};
use lmp_rs::engine::state::world::World;

pub const R: f64 = 0.005;
pub const RHO: f64 = 2500.0;
pub const E: f64 = 1e7;
pub const NU: f64 = 0.3;

/// Mass of one sphere.
pub fn mass() -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * R * R * R * RHO
}

/// Two equal spheres, centres `gap` + 2R apart along x, approaching at ±v0 along x and
/// sliding past each other at ±vt/2 along y.
pub fn two_spheres(coeff: &str, v0: f64, vt: f64, gap: f64, dt: f64) -> (World, Physics) {
    let mut c = Case::new("two_spheres", 3);
    c.boundary = "f f f".into();
    c.lo = [-0.1; 3];
    c.hi = [0.1; 3];
    c.particles = vec![
        Particle::new([-(R + gap / 2.0), 0.0, 0.0], 2.0 * R, RHO).vel([v0, vt / 2.0, 0.0]),
        Particle::new([R + gap / 2.0, 0.0, 0.0], 2.0 * R, RHO).vel([-v0, -vt / 2.0, 0.0]),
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

/// Head-on collision of two equal spheres approaching at ±v0 along x.
pub fn head_on(coeff: &str, v0: f64, dt: f64) -> (World, Physics) {
    two_spheres(coeff, v0, 0.0, 1e-4, dt)
}

pub struct Collision {
    pub max_overlap: f64,
    pub contact_time: f64,
    /// Largest |force| on one sphere during the contact.
    pub max_force: f64,
    /// Relative normal velocity after / before (restitution coefficient).
    pub restitution: f64,
    pub ke_ratio: f64,
    pub separated: bool,
    pub steps_in_contact: u64,
}

/// Kinetic energy (translation and rotation, I = 0.4 m r²) of all atoms.
pub fn kinetic_energy(w: &World) -> f64 {
    let a = &w.atoms;
    (0..a.len())
        .map(|i| {
            let v2: f64 = a.v[i].iter().map(|v| v * v).sum();
            let w2: f64 = a.omega[i].iter().map(|v| v * v).sum();
            0.5 * a.rmass[i] * v2 + 0.5 * 0.4 * a.rmass[i] * a.radius[i] * a.radius[i] * w2
        })
        .sum()
}

/// Step `w` until the spheres have touched and separated again (or `max_steps`), calling
/// `each` after every step. Restitution is measured along x (head-on).
pub fn run_collision(
    w: &mut World,
    p: &mut Physics,
    v0: f64,
    max_steps: u64,
    mut each: impl FnMut(&World, &Physics),
) -> Collision {
    let ke0 = kinetic_energy(w);
    p.setup(w, ForceFlags::default()).unwrap();
    let (mut max_overlap, mut max_force, mut in_contact, mut steps_in_contact) =
        (0.0f64, 0.0f64, false, 0u64);
    let mut separated = false;
    for _ in 0..max_steps {
        p.step(w, ForceFlags::default()).unwrap();
        each(w, p);
        let d: Vec<f64> = (0..3).map(|k| w.atoms.x[1][k] - w.atoms.x[0][k]).collect();
        let r = d.iter().map(|v| v * v).sum::<f64>().sqrt();
        let overlap = 2.0 * R - r;
        if overlap > 0.0 {
            in_contact = true;
            steps_in_contact += 1;
            max_overlap = max_overlap.max(overlap);
            let f = &w.atoms.f[0];
            max_force = max_force.max((f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt());
        } else if in_contact {
            separated = true;
            break;
        }
    }
    let (i, j) = if w.atoms.tag[0] == 1 { (0, 1) } else { (1, 0) };
    let vrel_after = w.atoms.v[j][0] - w.atoms.v[i][0];
    Collision {
        max_overlap,
        contact_time: steps_in_contact as f64 * w.dt,
        max_force,
        restitution: vrel_after / (2.0 * v0),
        ke_ratio: kinetic_energy(w) / ke0,
        separated,
        steps_in_contact,
    }
}

/// Head-on collision until separation; panics if the spheres never separate.
pub fn collide(coeff: &str, v0: f64, dt: f64) -> Collision {
    let (mut w, mut p) = head_on(coeff, v0, dt);
    let col = run_collision(&mut w, &mut p, v0, 200_000, |_, _| {});
    assert!(col.separated, "{coeff}: particles never separated");
    eprintln!(
        "{coeff}: max overlap {:e}, contact steps {}, e = {:.6}, KE ratio {:.6}",
        col.max_overlap, col.steps_in_contact, col.restitution, col.ke_ratio
    );
    col
}

/// Hertz head-on closed forms for two equal spheres of this module (E* = E/(2(1-ν²)),
/// R* = R/2, m* = m/2) at relative speed v: (max overlap, contact time, peak force).
/// δmax = (15 m* v² / (16 E* √R*))^(2/5); t_c = 2.9432 δmax / v (2·∫ dδ / sqrt(v² −
/// (16/15)(E*√R*/m*) δ^{5/2})); F_max = (4/3) E* √R* δmax^{3/2}.
pub fn hertz_closed_form(e_mod: f64, v: f64) -> (f64, f64, f64) {
    let (es, rs, ms) = (e_mod / (2.0 * (1.0 - NU * NU)), R / 2.0, mass() / 2.0);
    let dmax = (15.0 * ms * v * v / (16.0 * es * rs.sqrt())).powf(0.4);
    (
        dmax,
        2.943_2 * dmax / v,
        4.0 / 3.0 * es * rs.sqrt() * dmax.powf(1.5),
    )
}

pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
