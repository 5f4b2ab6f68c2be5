//! LIGGGHTS's rolling models (rolling_model_cdt.h, _epsd.h, _epsd2.h).

use super::contact::{ContactIn, Surface};
use super::materials::{at, Materials};
use super::normal::Coeffs;
use super::settings::{GranSettings, RollingModel};

/// The rolling torque (subtracted from i, added to j by the caller); epsd and epsd2 keep
/// their spring torque in `shear` after the tangential shear.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(super) fn torque(
    s: &GranSettings,
    mat: &Materials,
    c: &ContactIn,
    sf: &Surface,
    nm: &Coeffs,
    fnorm: f64,
    shear: &mut [f64],
    dt: f64,
    update_history: bool,
    k: usize,
) -> [f64; 3] {
    let rmu = at(&mat.coeff_roll_frict, k);
    // cdt between particles and every epsd use their own relative spin: ω_i − ω_j for
    // pairs, the surface model's cr ω_i / r for walls
    let wr = if c.wall {
        sf.wr
    } else {
        [c.wi[0] - c.wj[0], c.wi[1] - c.wj[1], c.wi[2] - c.wj[2]]
    };
    match s.rolling {
        RollingModel::Cdt => rolling_cdt(s, c, &sf.en, wr, rmu, nm.kn, sf.deltan, nm.reff),
        _ => {
            let off = s.rolling_offset();
            let hist = &mut shear[off..off + 3];
            rolling_epsd(
                s,
                mat,
                c,
                &sf.en,
                wr,
                rmu,
                (nm.kn, nm.kt),
                fnorm,
                nm.reff,
                hist,
                dt,
                update_history,
                k,
            )
        }
    }
}

/// The part of a torque (or spin) along the normal removed, as LIGGGHTS writes it.
fn remove_normal(v: [f64; 3], en: &[f64; 3]) -> [f64; 3] {
    let dot = v[0] * en[0] + v[1] * en[1] + v[2] * en[2];
    let n = [en[0] * dot, en[1] * dot, en[2] * dot];
    [v[0] - n[0], v[1] - n[1], v[2] - n[2]]
}

/// rolling_friction cdt: the torque μ_r k_n δ R* along the relative spin (subtracted from
/// i, added to j by the caller).
#[allow(clippy::too_many_arguments)]
fn rolling_cdt(
    s: &GranSettings,
    c: &ContactIn,
    en: &[f64; 3],
    wr: [f64; 3],
    rmu: f64,
    kn: f64,
    deltan: f64,
    reff: f64,
) -> [f64; 3] {
    let wrmag = (wr[0] * wr[0] + wr[1] * wr[1] + wr[2] * wr[2]).sqrt();
    if wrmag <= 0. {
        return [0.0; 3];
    }
    let t = if c.wall {
        let fn_ = deltan * kn;
        [
            rmu * fn_ * wr[0] / wrmag * reff,
            rmu * fn_ * wr[1] / wrmag * reff,
            rmu * fn_ * wr[2] / wrmag * reff,
        ]
    } else {
        let f = rmu * kn * deltan * reff / wrmag;
        [f * wr[0], f * wr[1], f * wr[2]]
    };
    if s.torsion_torque {
        t
    } else {
        remove_normal(t, en)
    }
}

/// rolling_friction epsd / epsd2: an elastic-plastic spring on the relative rolling
/// angle, kept in `hist` (the spring torque), capped at μ_r |F_n| R*; epsd adds a dashpot
/// while the spring is not at its cap.
#[allow(clippy::too_many_arguments)]
fn rolling_epsd(
    s: &GranSettings,
    mat: &Materials,
    c: &ContactIn,
    en: &[f64; 3],
    wr: [f64; 3],
    rmu: f64,
    (kn, kt): (f64, f64),
    fnorm: f64,
    reff: f64,
    hist: &mut [f64],
    dt: f64,
    update_history: bool,
    k: usize,
) -> [f64; 3] {
    let epsd = s.rolling == RollingModel::Epsd;
    let wr_tot = if s.torsion_torque {
        wr
    } else {
        remove_normal(wr, en)
    };
    let kr = if epsd {
        2.25 * kn * rmu * rmu * reff * reff
    } else {
        kt * reff * reff
    };
    let m = dt * kr;
    let dr = [m * wr_tot[0], m * wr_tot[1], m * wr_tot[2]];
    let mut t = [hist[0] + dr[0], hist[1] + dr[1], hist[2] + dr[2]];
    let mag = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    let max = fnorm.abs() * reff * rmu;
    let capped = mag > max;
    if capped {
        let factor = max / mag;
        t[0] *= factor;
        t[1] *= factor;
        t[2] *= factor;
    }
    if update_history {
        hist.copy_from_slice(&t);
    }
    if epsd && !capped {
        let fac = if mat.dim2 { 1.5 } else { 1.4 };
        let r_inertia = if c.wall {
            fac * c.mi * reff * reff
        } else {
            let ii = c.mi * c.radi * c.radi;
            let ij = c.mj * c.radj * c.radj;
            fac * ii * ij / (ii + ij)
        };
        let visc = mat.coeff_roll_visc.get(k).copied().unwrap_or(0.0);
        let r_coef = visc * 2. * (r_inertia * kr).sqrt();
        t[0] += r_coef * wr_tot[0];
        t[1] += r_coef * wr_tot[1];
        t[2] += r_coef * wr_tot[2];
    }
    t
}
