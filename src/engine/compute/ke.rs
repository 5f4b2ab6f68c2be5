//! `compute ke`: the group's translational kinetic energy (compute_ke.cpp).

use super::{ComputeStyle, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Full};

pub(crate) const REGISTRY: &[Entry] = &[e("ke", K, Full, "")];

pub(super) fn parse(_: &Engine, a: &StyleArgs) -> Result<ComputeStyle, Diagnostic> {
    a.no_args()?;
    Ok(ComputeStyle::Ke)
}

impl Engine {
    pub(crate) fn ke_scalar(&self, bit: u32) -> f64 {
        let w = &self.world;
        let a = &w.atoms;
        let mut ke = 0.0;
        for i in 0..a.len() {
            if a.mask[i] & bit != 0 {
                let v = a.v[i];
                ke += a.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
        }
        ke * (0.5 * w.units.mvv2e)
    }
}
