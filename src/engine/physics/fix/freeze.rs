//! `fix freeze`: zero force and torque of the group (the pair style skips frozen pairs);
//! its vector is the group force before the reset.

use super::vars::{force_before_hooks, ForceBefore};
use super::{fix_style_any, Args, FixStyle, ForceStep};
use crate::diag::Diagnostic;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e("freeze", Fix, Full, "")];

/// `fix freeze`: zeroes force and torque; its vector is the group force before.
#[derive(Clone, Debug)]
pub struct Freeze {
    foriginal: ForceBefore,
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    a.no_more(0)?;
    Ok(Box::new(Freeze {
        foriginal: ForceBefore::default(),
    }))
}

impl FixStyle for Freeze {
    fn post_force(&mut self, atoms: &mut Atoms, at: &ForceStep) -> Result<(), Diagnostic> {
        post_force(&mut self.foriginal.0, atoms, at.group_bit, atoms.len());
        Ok(())
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    force_before_hooks!(foriginal);

    fix_style_any!();
}

fn post_force(foriginal: &mut [f64; 3], atoms: &mut Atoms, bit: u32, n: usize) {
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
