//! `compute erotate/sphere`: the group's rotational kinetic energy, inertia 0.4 m r²
//! (compute_erotate_sphere.cpp).

use super::{ComputeStyle, StyleArgs, INERTIA};
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Full};

pub(crate) const REGISTRY: &[Entry] = &[e(
    "erotate/sphere",
    K,
    Full,
    "inertia 0.4 always, as LAMMPS",
)];

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<ComputeStyle, Diagnostic> {
    a.no_args()?;
    engine.require_sphere(
        a.style_w,
        "Compute erotate/sphere requires atom style sphere",
    )?;
    Ok(ComputeStyle::ERotateSphere)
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
