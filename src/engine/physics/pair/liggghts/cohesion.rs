//! LIGGGHTS's cohesion models (cohesion_model_sjkr.h, cohesion_model_sjkr2.h).

use super::contact::{ContactIn, ContactOut};
use super::materials::{at, Materials};
use super::settings::{CohesionModel, GranSettings};

/// Add the cohesive force −k_c A along the normal (sidata.Fn only changes with
/// `tangential_reduce`).
#[inline]
pub(super) fn add(
    s: &GranSettings,
    mat: &Materials,
    c: &ContactIn,
    k: usize,
    en: &[f64; 3],
    fnorm: &mut f64,
    out: &mut ContactOut,
) {
    let pi = std::f64::consts::PI;
    let r = c.r;
    let (ri, rj) = (c.radi, c.radj);
    // primitive walls have area_ratio 1 (applied twice by LIGGGHTS, exact either way)
    let acont = match (s.cohesion, c.wall) {
        (CohesionModel::Sjkr, true) => (ri * ri - r * r) * pi * 1.0,
        (CohesionModel::Sjkr, false) => {
            -pi / 4. * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj)) / (r * r)
        }
        (_, true) => pi * 2. * ri * (ri - r) * 1.0,
        (_, false) => pi * 2. * (2. * ri * rj / (ri + rj)) * (ri + rj - r),
    };
    let fn_coh = -at(&mat.coh_energy_dens, k) * acont;
    if s.tangential_reduce {
        *fnorm += fn_coh;
    }
    let f = [fn_coh * en[0], fn_coh * en[1], fn_coh * en[2]];
    for d in 0..3 {
        out.fi[d] += f[d];
        if !c.wall {
            out.fj[d] -= f[d];
        }
    }
}
