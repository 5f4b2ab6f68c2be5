//! `fix freeze`: zero force and torque of the group (the pair style skips frozen pairs);
//! its vector is the group force before the reset.

use super::{fix_style_any, Args, FixStyle};
use crate::diag::Diagnostic;
use crate::engine::physics::restart::FixState;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e("freeze", Fix, Full, "")];

/// `fix freeze`: zeroes force and torque; its vector is the group force before.
#[derive(Clone, Debug)]
pub struct Freeze {
    foriginal: [f64; 3],
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    a.no_more(0)?;
    Ok(Box::new(Freeze {
        foriginal: [0.0; 3],
    }))
}

impl FixStyle for Freeze {
    fn post_force(
        &mut self,
        atoms: &mut Atoms,
        bit: u32,
        _ntimestep: i64,
        _setup: bool,
    ) -> Result<(), Diagnostic> {
        post_force(&mut self.foriginal, atoms, bit, atoms.len());
        Ok(())
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fn vector(&self, i: usize) -> Option<f64> {
        self.foriginal.get(i.checked_sub(1)?).copied()
    }

    fn save_restart(&self, s: &mut FixState) {
        s.values = self.foriginal.to_vec();
    }

    fn load_restart(&mut self, s: &FixState) {
        if let Ok(v) = s.values.as_slice().try_into() {
            self.foriginal = v;
        }
    }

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
