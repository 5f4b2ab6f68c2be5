//! LIGGGHTS's `model hooke/hysteresis` (normal_model_hooke_hysteresis.h, written from it
//! as facts): Hooke's stiffness k_n on loading; unloading and reloading on a stiffer
//! branch k_2 that grows with the largest overlap δ_max reached (up to k2max at the
//! plastic limit), down to an adhesive branch −k_c δ. δ_max is the contact's history.
//!
//! Its damping is Hooke's, written in another order: γ_n = sqrt(4 m k_n / (1 + (π/ln e)²)).
//! It reads neither `limitForce` nor `ktToKnUser` (k_t = k_n).

use super::contact::ContactIn;
use super::materials::{at, Materials};
use super::normal::Coeffs;

/// Stiffness and damping of one contact (before the hysteresis branch is chosen).
#[inline]
pub(super) fn coeffs(mat: &Materials, c: &ContactIn, k: usize, nktv2p: f64) -> Coeffs {
    let reff = if c.wall {
        c.radi
    } else {
        c.radi * c.radj / (c.radi + c.radj)
    };
    let meff = c.meff;
    let yeff = at(&mat.yeff, k);
    let cv = mat.char_vel;
    let sqrtval = reff.sqrt();
    let mut kn =
        16. / 15. * sqrtval * yeff * (15. * meff * cv * cv / (16. * sqrtval * yeff)).powf(0.2);
    let mut kt = kn;
    let pi = std::f64::consts::PI;
    let l = at(&mat.coeff_rest_log, k);
    let gamman = (4. * meff * kn / (1. + (pi / l) * (pi / l))).sqrt();
    kn /= nktv2p;
    kt /= nktv2p;
    Coeffs {
        reff,
        kn,
        kt,
        gamman,
        gammat: gamman,
    }
}

/// The normal force (spring branch plus damping), updating the largest overlap
/// `delta_max` as LIGGGHTS does: raised to δ unconditionally, moved along the adhesive
/// branch only when the history is updated.
#[inline]
pub(super) fn force(
    mat: &Materials,
    nm: &Coeffs,
    k: usize,
    vn: f64,
    deltan: f64,
    delta_max: &mut f64,
    update_history: bool,
) -> f64 {
    let kn = nm.kn;
    let k2max = kn * at(&mat.kn2k2max, k);
    let kc = kn * at(&mat.kn2kc, k);
    if deltan > *delta_max {
        *delta_max = deltan;
    }
    let dmax = *delta_max;
    let dlim = (k2max / (k2max - kn)) * at(&mat.phif, k) * 2. * nm.reff;
    // the δ_max that puts the current overlap on the adhesive branch
    let on_adhesion = || {
        0.5 * (deltan + (deltan * deltan + 4. * ((kn + kc) * deltan * dlim / (k2max - kn))).sqrt())
    };
    let fhys = if dmax >= dlim {
        let ftmp = k2max * (deltan - dlim) + kn * dlim;
        if ftmp >= -kc * deltan {
            ftmp
        } else {
            if update_history {
                *delta_max = on_adhesion();
            }
            -kc * deltan
        }
    } else {
        let k2 = kn + (k2max - kn) * dmax / dlim;
        let ftmp = k2 * (deltan - dmax) + kn * dmax;
        if ftmp >= kn * deltan {
            kn * deltan
        } else if ftmp > -kc * deltan {
            ftmp
        } else {
            if update_history {
                *delta_max = on_adhesion();
            }
            -kc * deltan
        }
    };
    let fn_damping = -nm.gamman * vn;
    fhys + fn_damping
}
