//! `compute ke`: the group's translational kinetic energy (compute_ke.cpp).

use super::{compute_style_any, ComputeStyle, Invocation, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Full};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e("ke", K, Full, "")];

/// `compute ke`.
#[derive(Clone, Debug)]
pub(crate) struct Ke;

pub(super) fn parse(_: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    a.no_args()?;
    Ok(Box::new(Ke))
}

impl ComputeStyle for Ke {
    fn name(&self) -> &'static str {
        "ke"
    }
    fn has_scalar(&self) -> bool {
        true
    }
    fn extensive_scalar(&self) -> bool {
        true
    }
    fn scalar(
        &self,
        engine: &mut Engine,
        at: Invocation,
        _: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        Ok(Some(engine.ke_scalar(at.bit)))
    }
    compute_style_any!();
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
