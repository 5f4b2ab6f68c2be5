//! `compute contact/atom`: the number of touching neighbours of each atom
//! (compute_contact_atom.cpp), from the physics side's occasional list.

use super::{compute_style_any, ComputeStyle, Invocation, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Full};

pub(crate) const REGISTRY: &[Entry] = &[e("contact/atom", K, Full, "")];

/// `compute contact/atom`.
#[derive(Clone, Debug)]
pub(crate) struct ContactAtom;

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    a.no_args()?;
    engine.require_sphere(a.style_w, "Compute contact/atom requires atom style sphere")?;
    Ok(Box::new(ContactAtom))
}

impl ComputeStyle for ContactAtom {
    fn name(&self) -> &'static str {
        "contact/atom"
    }
    fn peratom_cols(&self) -> Option<usize> {
        Some(0)
    }
    fn occasional_list(&self) -> bool {
        true
    }
    fn peratom(
        &self,
        engine: &mut Engine,
        at: Invocation,
        _: usize,
    ) -> Result<Option<Vec<f64>>, Diagnostic> {
        Ok(Some(engine.contact_atom_values(at.bit)))
    }
    compute_style_any!();
}

impl Engine {
    pub(super) fn contact_atom_values(&self, bit: u32) -> Vec<f64> {
        let n = self.world.atoms.len();
        let mut v = self.physics.contact_counts(&self.world, bit);
        v.resize(n, 0.0);
        v
    }
}
