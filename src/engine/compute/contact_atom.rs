//! `compute contact/atom`: the number of touching neighbours of each atom
//! (compute_contact_atom.cpp), from the physics side's occasional list.

use super::{ComputeStyle, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Full};

pub(crate) const REGISTRY: &[Entry] = &[e("contact/atom", K, Full, "")];

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<ComputeStyle, Diagnostic> {
    a.no_args()?;
    engine.require_sphere(a.style_w, "Compute contact/atom requires atom style sphere")?;
    Ok(ComputeStyle::ContactAtom)
}

impl Engine {
    pub(super) fn contact_atom_values(&self, bit: u32) -> Vec<f64> {
        let n = self.world.atoms.len();
        let mut v = self.physics.contact_counts(&self.world, bit);
        v.resize(n, 0.0);
        v
    }
}
