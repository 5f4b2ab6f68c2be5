//! `fix setforce`: set force components of the group (constants, NULL, `v_name`);
//! its vector is the group force before the reset.

use super::vars::force_components;
use super::{Args, FixKind, VarArg};
use crate::diag::Diagnostic;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "setforce",
    Fix,
    Partial,
    "constants, NULL, equal- or atom-style v_; region refused",
)];

pub(super) fn parse(a: &Args) -> Result<FixKind, Diagnostic> {
    let (value, vars) = force_components(a, "setforce")?;
    Ok(FixKind::SetForce {
        value,
        vars,
        foriginal: [0.0; 3],
    })
}

pub(super) fn post_force(
    value: &[Option<f64>; 3],
    vars: &[Option<VarArg>; 3],
    foriginal: &mut [f64; 3],
    atoms: &mut Atoms,
    bit: u32,
    n: usize,
) {
    *foriginal = [0.0; 3];
    for i in 0..n {
        if atoms.mask[i] & bit != 0 {
            for d in 0..3 {
                foriginal[d] += atoms.f[i][d];
            }
            for d in 0..3 {
                if let Some(var) = &vars[d] {
                    atoms.f[i][d] = var.get(i);
                } else if let Some(v) = value[d] {
                    atoms.f[i][d] = v;
                }
            }
        }
    }
}
