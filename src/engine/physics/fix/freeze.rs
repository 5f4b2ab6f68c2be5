//! `fix freeze`: zero force and torque of the group (the pair style skips frozen pairs);
//! its vector is the group force before the reset.

use super::{Args, FixKind};
use crate::diag::Diagnostic;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e("freeze", Fix, Full, "")];

pub(super) fn parse(a: &Args) -> Result<FixKind, Diagnostic> {
    Ok({
        a.no_more(0)?;
        FixKind::Freeze {
            foriginal: [0.0; 3],
        }
    })
}

pub(super) fn post_force(foriginal: &mut [f64; 3], atoms: &mut Atoms, bit: u32, n: usize) {
    *foriginal = [0.0; 3];
    for i in 0..n {
        if atoms.mask[i] & bit != 0 {
            for d in 0..3 {
                foriginal[d] += atoms.f[i][d];
            }
            atoms.f[i] = [0.0; 3];
            atoms.torque[i] = [0.0; 3];
        }
    }
}
