//! The rolling (SDS) and twisting (marshall, SDS) sub-models of the contact law, with the
//! history rotation they share.

use super::*;

/// The rolling sub-model (SDS): the rolling resistance force and |F_r| as single()
/// reports it; history at `h[r..r+3]`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn rolling(
    v: &Variant,
    c: &PairCoeff,
    h: &mut [f64],
    r: usize,
    n: [f64; 3],
    relrot: [f64; 3],
    reff: f64,
    fncrit: f64,
    step: Step,
) -> ([f64; 3], f64) {
    let [nx, ny, nz] = n;
    let [relrot1, relrot2, relrot3] = relrot;
    let vrl1 = reff * (relrot2 * nz - relrot3 * ny);
    let vrl2 = reff * (relrot3 * nx - relrot1 * nz);
    let vrl3 = reff * (relrot1 * ny - relrot2 * nx);
    let [k_roll, damp_roll, mu_roll] = c.roll_coeffs;
    let frcrit = mu_roll * fncrit;
    if v.sem.rolling_form == RollingForm::Lammps2025 {
        return rolling_2025(c, h, r, n, [vrl1, vrl2, vrl3], frcrit, step);
    }
    if step.update {
        let rolldotn = h[r] * nx + h[r + 1] * ny + h[r + 2] * nz;
        if rolldotn.abs() * k_roll > EPSILON * frcrit {
            rotate_into_plane(h, r, rolldotn, n);
        }
        let dt = step.dt;
        h[r] += vrl1 * dt;
        h[r + 1] += vrl2 * dt;
        h[r + 2] += vrl3 * dt;
    }
    let mut fr1 = -k_roll * h[r] - damp_roll * vrl1;
    let mut fr2 = -k_roll * h[r + 1] - damp_roll * vrl2;
    let mut fr3 = -k_roll * h[r + 2] - damp_roll * vrl3;
    let mut fr = (fr1 * fr1 + fr2 * fr2 + fr3 * fr3).sqrt();
    if fr > frcrit {
        let rollmag = (h[r] * h[r] + h[r + 1] * h[r + 1] + h[r + 2] * h[r + 2]).sqrt();
        if rollmag != 0.0 {
            if !step.probe {
                h[r] = -1.0 / k_roll * (frcrit * fr1 / fr + damp_roll * vrl1);
                h[r + 1] = -1.0 / k_roll * (frcrit * fr2 / fr + damp_roll * vrl2);
                h[r + 2] = -1.0 / k_roll * (frcrit * fr3 / fr + damp_roll * vrl3);
            }
            fr1 *= frcrit / fr;
            fr2 *= frcrit / fr;
            fr3 *= frcrit / fr;
            fr *= frcrit / fr;
        } else {
            fr1 = 0.0;
            fr2 = 0.0;
            fr3 = 0.0;
            fr = 0.0;
        }
    }
    ([fr1, fr2, fr3], fr)
}

/// SDS rolling as LAMMPS 2025 has it (2025 §1.12): on a copy of the history, written back
/// only when the history is being updated; the cap in its own order.
#[inline(always)]
fn rolling_2025(
    c: &PairCoeff,
    h: &mut [f64],
    r: usize,
    n: [f64; 3],
    vrl: [f64; 3],
    frcrit: f64,
    step: Step,
) -> ([f64; 3], f64) {
    let [nx, ny, nz] = n;
    let [vrl1, vrl2, vrl3] = vrl;
    let [k_roll, damp_roll, _] = c.roll_coeffs;
    let mut hr = [h[r], h[r + 1], h[r + 2]];
    if step.update {
        let rolldotn = hr[0] * nx + hr[1] * ny + hr[2] * nz;
        if rolldotn.abs() * k_roll > EPSILON * frcrit {
            rotate_into_plane(&mut hr, 0, rolldotn, n);
        }
        let dt = step.dt;
        hr[0] += vrl1 * dt;
        hr[1] += vrl2 * dt;
        hr[2] += vrl3 * dt;
    }
    let mut fr1 = -k_roll * hr[0] - damp_roll * vrl1;
    let mut fr2 = -k_roll * hr[1] - damp_roll * vrl2;
    let mut fr3 = -k_roll * hr[2] - damp_roll * vrl3;
    let mut fr = (fr1 * fr1 + fr2 * fr2 + fr3 * fr3).sqrt();
    if fr > frcrit {
        let rollmag = (hr[0] * hr[0] + hr[1] * hr[1] + hr[2] * hr[2]).sqrt();
        if rollmag != 0.0 {
            let kinv = 1.0 / k_roll;
            let frinv = 1.0 / fr;
            let a = (-frcrit * kinv) * frinv;
            let b = -damp_roll * kinv;
            hr = [a * fr1 + b * vrl1, a * fr2 + b * vrl2, a * fr3 + b * vrl3];
            let s = frcrit * frinv;
            fr1 *= s;
            fr2 *= s;
            fr3 *= s;
            fr *= s;
        } else {
            fr1 = 0.0;
            fr2 = 0.0;
            fr3 = 0.0;
            fr = 0.0;
        }
    }
    if step.update && !step.probe {
        h[r..r + 3].copy_from_slice(&hr);
    }
    ([fr1, fr2, fr3], fr)
}

/// The twisting sub-model (Marshall or SDS): the twisting torque magnitude; history at
/// `h[w]`. `tan` is the tangential result (Marshall derives its coefficients from it).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn twisting(
    v: &Variant,
    c: &PairCoeff,
    h: &mut [f64],
    w: usize,
    n: [f64; 3],
    relrot: [f64; 3],
    a: f64,
    tan: &Tangent,
    fncrit: f64,
    step: Step,
) -> f64 {
    let magtwist = relrot[0] * n[0] + relrot[1] * n[1] + relrot[2] * n[2];
    let v2025 = v.sem.twist_form == TwistForm::Lammps2025;
    let (k_twist, damp_twist, mu_twist) = if c.twist == Twist::Marshall && v2025 {
        // 2025 §1.11: the unscaled tangential k (a semantic change with Mindlin).
        (
            0.5 * c.kt * a * a,
            0.5 * tan.damp * a * a,
            c.mu * TWOTHIRDS * a,
        )
    } else if c.twist == Twist::Marshall {
        (
            0.5 * tan.k * a * a,
            0.5 * tan.damp * a * a,
            TWOTHIRDS * a * c.mu,
        )
    } else {
        (c.twist_coeffs[0], c.twist_coeffs[1], c.twist_coeffs[2])
    };
    if step.update {
        h[w] += magtwist * step.dt;
    }
    let magtortwist = -k_twist * h[w] - damp_twist * magtwist;
    let signtwist = ((magtwist > 0.0) as i32 - (magtwist < 0.0) as i32) as f64;
    let mtcrit = mu_twist * fncrit;
    if magtortwist.abs() > mtcrit {
        if !step.probe && v2025 {
            h[w] = (mtcrit * signtwist - damp_twist * magtwist) / k_twist;
        } else if !step.probe {
            h[w] = 1.0 / k_twist * (mtcrit * signtwist - damp_twist * magtwist);
        }
        -mtcrit * signtwist
    } else if step.probe {
        // As in LAMMPS 2021: below the limit single() reports 0.
        0.0
    } else {
        magtortwist
    }
}
