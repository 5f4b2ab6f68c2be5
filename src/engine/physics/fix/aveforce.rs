//! `fix aveforce`: set force components of the group to their average plus a value;
//! its vector is the group force before the change.

use super::vars::force_components;
use super::{Args, FixKind, VarArg};
use crate::diag::Diagnostic;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "aveforce",
    Fix,
    Partial,
    "constants, NULL, equal-style v_; region refused",
)];

pub(super) fn parse(a: &Args) -> Result<FixKind, Diagnostic> {
    let (value, vars) = force_components(a, "aveforce")?;
    Ok(FixKind::AveForce {
        value,
        vars,
        fsum: [0.0; 3],
    })
}

pub(super) fn post_force(
    value: &mut [Option<f64>; 3],
    vars: &[Option<VarArg>; 3],
    fsum: &mut [f64; 3],
    atoms: &mut Atoms,
    bit: u32,
    n: usize,
) {
    for d in 0..3 {
        if let Some(var) = &vars[d] {
            value[d] = Some(var.value);
        }
    }
    let mut sum = [0.0f64; 4];
    for i in 0..n {
        if atoms.mask[i] & bit != 0 {
            for d in 0..3 {
                sum[d] += atoms.f[i][d];
            }
            sum[3] += 1.0;
        }
    }
    *fsum = [sum[0], sum[1], sum[2]];
    let ncount = sum[3] as i64;
    if ncount == 0 {
        return;
    }
    let mut fave = [0.0; 3];
    for d in 0..3 {
        fave[d] = sum[d] / ncount as f64 + value[d].unwrap_or(0.0);
    }
    for i in 0..n {
        if atoms.mask[i] & bit != 0 {
            for d in 0..3 {
                if value[d].is_some() {
                    atoms.f[i][d] = fave[d];
                }
            }
        }
    }
}
