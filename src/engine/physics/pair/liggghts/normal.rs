//! LIGGGHTS's normal models (normal_model_hertz.h, normal_model_hooke.h): stiffness and
//! damping from the material tables.

use super::contact::ContactIn;
use super::materials::{at, Materials};
use super::settings::{GranSettings, NormalModel};

/// √(5/6), the literal LIGGGHTS writes (rounded to a double by the compiler, as in C).
#[allow(clippy::excessive_precision)]
const SQRT_FIVE_OVER_SIX: f64 = 0.91287092917527685576161630466800355658790782499663875;

/// The normal model's coefficients for one contact (kn, kt already divided by nktv2p).
pub(super) struct Coeffs {
    pub reff: f64,
    pub kn: f64,
    pub kt: f64,
    pub gamman: f64,
    pub gammat: f64,
}

impl Coeffs {
    /// The normal force: damping plus the spring, clipped at 0 with `limitForce`.
    #[inline]
    pub fn force(&self, s: &GranSettings, vn: f64, deltan: f64) -> f64 {
        let fn_damping = -self.gamman * vn;
        let fn_contact = self.kn * deltan;
        let mut fnorm = fn_damping + fn_contact;
        if s.limit_force && fnorm < 0.0 {
            fnorm = 0.0;
        }
        fnorm
    }
}

/// Stiffness and damping of the chosen normal model at overlap `deltan`.
#[inline]
pub(super) fn model(
    s: &GranSettings,
    mat: &Materials,
    c: &ContactIn,
    k: usize,
    deltan: f64,
    nktv2p: f64,
) -> Coeffs {
    let reff = if c.wall {
        c.radi
    } else {
        c.radi * c.radj / (c.radi + c.radj)
    };
    let meff = c.meff;
    let yeff = at(&mat.yeff, k);
    let (mut kn, mut kt, gamman, gammat);
    match s.normal {
        NormalModel::Hertz => {
            let sqrtval = (reff * deltan).sqrt();
            let sn = 2. * yeff * sqrtval;
            let st = 8. * at(&mat.geff, k) * sqrtval;
            kn = 4. / 3. * yeff * sqrtval;
            kt = st;
            let beta = at(&mat.betaeff, k);
            gamman = -2. * SQRT_FIVE_OVER_SIX * beta * (sn * meff).sqrt();
            gammat = if s.tangential_damping {
                -2. * SQRT_FIVE_OVER_SIX * beta * (st * meff).sqrt()
            } else {
                0.0
            };
        }
        NormalModel::HookeHysteresis => return super::hysteresis::coeffs(mat, c, k, nktv2p),
        NormalModel::Hooke => {
            let sqrtval = reff.sqrt();
            let cv = mat.char_vel;
            kn = 16. / 15.
                * sqrtval
                * yeff
                * (15. * meff * cv * cv / (16. * sqrtval * yeff)).powf(0.2);
            kt = kn;
            if s.kt_to_kn {
                kt *= 0.285714286;
            }
            let l = at(&mat.coeff_rest_log, k);
            let lsq = l * l;
            let pi = std::f64::consts::PI;
            gamman = (4. * meff * kn * lsq / (lsq + pi * pi)).sqrt();
            gammat = if s.tangential_damping { gamman } else { 0.0 };
        }
    }
    kn /= nktv2p;
    kt /= nktv2p;
    Coeffs {
        reff,
        kn,
        kt,
        gamman,
        gammat,
    }
}
