//! Closed-form checks of the contact laws (no LAMMPS needed): Hertz contact time, maximum
//! overlap and peak force from 1e4 to 1e9 Pa of Young's modulus (Chung & Ooi 2011, cases 1-2
//! style), the 2021 Tsuji restitution, the restitution of a linear spring-dashpot from
//! e = 0.01 to 1, energy conservation without damping, the spin after an oblique impact in
//! gross sliding.

use crate::support::closed_form as closed_form_support;

use closed_form_support::{
    collide, hertz_closed_form, mass, rel, run_collision, two_spheres, E, NU, R,
};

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
    let (dmax, tc, _) = hertz_closed_form(E, 2.0 * v0);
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
    let ms = mass() / 2.0;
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

#[test]
fn hertz_peak_force_overlap_and_contact_time_from_1e4_to_1e9_pa() {
    // Chung & Ooi (2011) cases 1-2 style: a fixed impact speed (0.2 m/s relative) and
    // E over five decades (δmax / R from 0.3 down to 0.003); dt is a fixed 1/500 of the
    // closed-form contact time, so each collision takes ~500 steps whatever E is.
    let v0 = 0.1;
    for e_mod in [1e4, 1e5, 1e6, 1e7, 1e8, 1e9] {
        let (dmax, tc, fmax) = hertz_closed_form(e_mod, 2.0 * v0);
        let col = collide(
            &format!(
                "hertz/material {e_mod:e} 0.0 {NU} damping viscoelastic tangential linear_nohistory 0.0 0.0"
            ),
            v0,
            tc / 500.0,
        );
        eprintln!(
            "E {e_mod:e}: δmax {:.4e} (theory {dmax:.4e}), t_c {:.4e} ({tc:.4e}), F_max {:.4e} ({fmax:.4e})",
            col.max_overlap, col.contact_time, col.max_force
        );
        assert!(rel(col.max_overlap, dmax) < 0.01, "E {e_mod}: overlap");
        assert!(rel(col.contact_time, tc) < 0.01, "E {e_mod}: contact time");
        assert!(rel(col.max_force, fmax) < 0.01, "E {e_mod}: peak force");
        assert!((col.restitution - 1.0).abs() < 1e-3, "E {e_mod}: e");
    }
}

/// Normal damping coefficient η of `damping mass_velocity` (force −η m* v_n) for which a
/// linear spring k gives restitution e: m* δ'' + η m* δ' + k δ = 0 separates at δ = 0
/// after half a damped period, so e = exp(−π ζ / sqrt(1 − ζ²)) with ζ = η / (2 ω0),
/// ω0 = sqrt(k / m*): ζ = −ln e / sqrt(π² + ln² e).
fn mass_velocity_eta(e: f64, kn: f64, ms: f64) -> f64 {
    let l = e.ln();
    let zeta = l.abs() / (std::f64::consts::PI.powi(2) + l * l).sqrt();
    2.0 * zeta * (kn / ms).sqrt()
}

#[test]
fn spring_dashpot_restitution_from_0_01_to_1() {
    let kn = 1e4;
    let ms = mass() / 2.0;
    let w0 = (kn / ms).sqrt();
    // ω0 dt = 9.7e-4 (~3200 steps per undamped contact). The damping force sees the
    // half-step velocity, an O(ω0 dt) error in ζ that ln e amplifies: at e = 0.01 and
    // dt = 1e-6 the measured e was 1.8 % low; here it is ~0.5 %.
    let dt = 2.5e-7;
    for e in [0.01, 0.6, 0.99, 1.0] {
        let eta = mass_velocity_eta(e, kn, ms);
        let col = collide(
            &format!(
                "hooke {kn} {eta:e} damping mass_velocity tangential linear_nohistory 0.0 0.0"
            ),
            0.05,
            dt,
        );
        eprintln!("e {e}: measured {:.6}", col.restitution);
        assert!(
            rel(col.restitution, e) < 0.01,
            "e {e}: measured {}",
            col.restitution
        );
        if e == 1.0 {
            // velocity Verlet on an undamped spring: the energy error comes from the
            // steps where the contact starts and ends, O((ω0 dt)²) of the kinetic energy
            let bound = (w0 * dt).powi(2);
            assert!(
                (col.ke_ratio - 1.0).abs() < bound,
                "KE ratio {} (bound {bound:e})",
                col.ke_ratio
            );
        }
    }
}

#[test]
fn oblique_impact_in_gross_sliding_spins_by_the_coulomb_impulse() {
    // Chung & Ooi (2011) oblique-impact style: relative normal speed vn = 0.2 m/s,
    // tangential vt = 0.2 m/s, μ = 0.05, no damping (e = 1). Sliding lasts the whole
    // contact when the contact-point slip 3.5 μ (1 + e) vn = 0.07 m/s is below vt. Then the
    // tangential impulse is μ times the normal one, J_n = m* (1 + e) vn, and each sphere
    // leaves spinning at |ω| = μ J_n R / I = 1.25 μ (1 + e) vn / R = 5 rad/s.
    // The closed form is for a flat contact: sliding past each other by Δy shortens the
    // overlap by Δy²/4R, so ω comes out 0.35 % low here (E = 1e9, vt/vn = 1; it was 1 %
    // low at vt/vn = 2, μ = 0.1).
    let (mu, v0, vt) = (0.05, 0.1, 0.2);
    let e_mod = 1e9;
    let (_, tc, _) = hertz_closed_form(e_mod, 2.0 * v0);
    let coeff = format!(
        "hertz/material {e_mod:e} 0.0 {NU} damping viscoelastic tangential mindlin NULL 0.0 {mu}"
    );
    let (mut w, mut p) = two_spheres(&coeff, v0, vt, 1e-6, tc / 2000.0);
    let col = run_collision(&mut w, &mut p, v0, 100_000, |_, _| {});
    assert!(col.separated, "never separated");
    let expect = 1.25 * mu * 2.0 * (2.0 * v0) / R;
    for i in 0..2 {
        let wz = w.atoms.omega[i][2].abs();
        eprintln!(
            "sphere {i}: |ω_z| {wz:.6} (theory {expect:.6}), e_n {}",
            col.restitution
        );
        assert!(rel(wz, expect) < 0.01, "sphere {i}: |ω_z| {wz} vs {expect}");
    }
    assert!(
        (col.restitution - 1.0).abs() < 0.01,
        "e_n {}",
        col.restitution
    );
}
