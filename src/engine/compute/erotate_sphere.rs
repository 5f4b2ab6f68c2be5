//! `compute erotate/sphere`: the group's rotational kinetic energy, inertia 0.4 m r²
//! (compute_erotate_sphere.cpp).

use super::{compute_style_any, ComputeStyle, Invocation, StyleArgs, INERTIA};
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Full};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "erotate/sphere",
    K,
    Full,
    "inertia 0.4 always, as LAMMPS",
)];

/// `compute erotate/sphere`.
#[derive(Clone, Debug)]
pub(crate) struct ERotateSphere;

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    a.no_args()?;
    engine.require_sphere(
        a.style_w,
        "Compute erotate/sphere requires atom style sphere",
    )?;
    Ok(Box::new(ERotateSphere))
}

impl ComputeStyle for ERotateSphere {
    fn name(&self) -> &'static str {
        "erotate/sphere"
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
        Ok(Some(engine.erotate_sphere_scalar(at.bit)))
    }
    compute_style_any!();
}

impl Engine {
    pub(super) fn erotate_sphere_scalar(&self, bit: u32) -> f64 {
        let w = &self.world;
        let a = &w.atoms;
        let mut e = 0.0;
        for i in 0..a.len() {
            if a.mask[i] & bit != 0 {
                let o = a.omega[i];
                e += (o[0] * o[0] + o[1] * o[1] + o[2] * o[2])
                    * a.radius[i]
                    * a.radius[i]
                    * a.rmass[i];
            }
        }
        e * (0.5 * w.units.mvv2e * INERTIA)
    }
}
