//! How LAMMPS 2025 adds one contact's forces and torques to its atoms (2025 §1.13):
//! `GranularModel` forms each side's torque total first (tangential, then rolling, then
//! twisting) and the pair style adds that total to the atom. Without rolling and twisting
//! this is bitwise 2021's order.

use super::{ComputeCtx, Kinematics, Outcome, PairCoeff, Roll, Twist, Variant};
use crate::engine::physics::particles::ForceAccum;

#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn accumulate_per_contact(
    acc: &mut ForceAccum,
    c: &PairCoeff,
    k: &Kinematics,
    out: &Outcome,
    (i, j): (usize, usize),
    (radi, radj): (f64, f64),
    nlocal: usize,
    ctx: &ComputeCtx,
) {
    let n = k.n;
    let [fx, fy, fz] = out.force(n);
    let t = out.tangential_torque(n);
    let roll = if c.roll != Roll::None {
        Some(out.roll_torque(n, k.reff))
    } else {
        None
    };
    let twist = if c.twist != Twist::None {
        Some(out.twist_torque(n))
    } else {
        None
    };
    // T = (−(n×f_s))·d, then ± τ_roll, then ± τ_twist.
    let total = |dist: f64, sign: f64| {
        let mut tq = [-t[0] * dist, -t[1] * dist, -t[2] * dist];
        for extra in [roll, twist].into_iter().flatten() {
            for d in 0..3 {
                if sign > 0.0 {
                    tq[d] += extra[d];
                } else {
                    tq[d] -= extra[d];
                }
            }
        }
        tq
    };
    let ti = total(Variant::PAIR.arm(radi, k.delta), 1.0);
    acc.f[i][0] += fx;
    acc.f[i][1] += fy;
    acc.f[i][2] += fz;
    for d in 0..3 {
        acc.torque[i][d] += ti[d];
    }
    if ctx.newton_pair || j < nlocal {
        let tj = total(Variant::PAIR.arm(radj, k.delta), -1.0);
        acc.f[j][0] -= fx;
        acc.f[j][1] -= fy;
        acc.f[j][2] -= fz;
        for d in 0..3 {
            acc.torque[j][d] += tj[d];
        }
    }
}
