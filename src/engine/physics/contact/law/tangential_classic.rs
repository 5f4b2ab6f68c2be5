//! The tangential sub-models LAMMPS 2025 gives the classic wall keywords
//! (`linear_history_classic` for hooke/history, `mindlin_classic` for hertz/history,
//! 2025 §2.2): the old shear-history algorithm, rewritten on the unit normal.

use super::{PairCoeff, Step, Tangent};

/// Force and history at `h[t..t+3]`; `damp` is the tangential damping x_γt·η_n.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn tangential(
    c: &PairCoeff,
    h: &mut [f64],
    t: usize,
    n: [f64; 3],
    a: f64,
    fscrit: f64,
    damp: f64,
    vtr: [f64; 3],
    step: Step,
) -> Tangent {
    let k = c.kt;
    if step.update {
        for d in 0..3 {
            h[t + d] += vtr[d] * step.dt;
        }
    }
    // |h| after the increment and before the projection: the cap's "no history" test.
    let shrmag = (h[t] * h[t] + h[t + 1] * h[t + 1] + h[t + 2] * h[t + 2]).sqrt();
    if step.update {
        // a plain projection onto the tangent plane, without rescaling
        let rsht = h[t] * n[0] + h[t + 1] * n[1] + h[t + 2] * n[2];
        for d in 0..3 {
            h[t + d] -= rsht * n[d];
        }
    }
    // The spring is scaled by the contact radius a = sqrt(δ·R_eff) in both models: the
    // 2025 binary sets contact_radius_flag in linear_history_classic's constructor too,
    // so a hooke/history wall's tangential spring is k·a, not k (2025 §2.2).
    let ks = -k * a;
    let mut f = [0.0; 3];
    for d in 0..3 {
        f[d] = ks * h[t + d] - damp * vtr[d];
    }
    let mut mag = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    if mag > fscrit {
        if shrmag != 0.0 {
            let s = (1.0 / mag) * fscrit;
            // the elastic part of the capped force back into the history, divided by
            // the unscaled k even for mindlin_classic (as the 2025 binary does)
            let kinv = -1.0 / k;
            for d in 0..3 {
                h[t + d] = (s * f[d] + damp * vtr[d]) * kinv;
                f[d] *= s;
            }
            mag *= s;
        } else {
            f = [0.0; 3];
            mag = 0.0;
        }
    }
    Tangent { k, damp, f, mag }
}
