//! `compute temp`: the translational temperature of a group, its kinetic-energy tensor,
//! and the degrees of freedom every temperature compute shares (compute_temp.cpp).

use super::{compute_style_any, Compute, ComputeStyle, Invocation, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Full};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e("temp", K, Full, "")];

/// `compute temp`.
#[derive(Clone, Debug)]
pub(crate) struct Temp;

pub(super) fn parse(_: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    a.no_args()?;
    Ok(Box::new(Temp))
}

impl ComputeStyle for Temp {
    fn name(&self) -> &'static str {
        "temp"
    }
    fn has_scalar(&self) -> bool {
        true
    }
    fn vector_len(&self) -> usize {
        6
    }
    fn extensive_vector(&self) -> bool {
        true
    }
    fn is_temperature(&self) -> bool {
        true
    }
    fn scalar(
        &self,
        engine: &mut Engine,
        at: Invocation,
        _: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        Ok(Some(engine.temp_scalar(at.idx, at.bit)))
    }
    fn vector(
        &self,
        engine: &mut Engine,
        at: Invocation,
        i: usize,
        _: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        Ok(Some(engine.temp_tensor(at.bit)[i - 1]))
    }
    compute_style_any!();
}

impl Engine {
    /// Σ m v² over the group, as a temperature.
    pub(super) fn temp_scalar(&self, idx: usize, bit: u32) -> f64 {
        let w = &self.world;
        let a = &w.atoms;
        let mut t = 0.0;
        for i in 0..a.len() {
            if a.mask[i] & bit != 0 {
                let v = a.v[i];
                t += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * a.rmass[i];
            }
        }
        let dof = self.temp_dof(idx);
        let tfactor = if dof > 0.0 {
            w.units.mvv2e / (dof * w.units.boltz)
        } else {
            0.0
        };
        t * tfactor
    }

    /// Σ m v_a v_b over the group, LAMMPS order xx yy zz xy xz yz.
    pub(super) fn temp_tensor(&self, bit: u32) -> [f64; 6] {
        let a = &self.world.atoms;
        let mut t = [0.0; 6];
        for i in 0..a.len() {
            if a.mask[i] & bit != 0 {
                let m = a.rmass[i];
                let v = a.v[i];
                t[0] += m * v[0] * v[0];
                t[1] += m * v[1] * v[1];
                t[2] += m * v[2] * v[2];
                t[3] += m * v[0] * v[1];
                t[4] += m * v[0] * v[2];
                t[5] += m * v[1] * v[2];
            }
        }
        let mvv2e = self.world.units.mvv2e;
        t.map(|x| x * mvv2e)
    }

    /// Degrees of freedom of temperature compute `ci`: dimension·N − extra (default
    /// the dimension). Without `dynamic/dof` it is the count fixed at the last run init.
    pub(crate) fn temp_dof(&self, ci: usize) -> f64 {
        let Some(c) = self.computes.get(ci) else {
            return 0.0;
        };
        if !c.dynamic_dof {
            if let Some(d) = c.dof_at_init {
                return d;
            }
        }
        self.current_dof(c)
    }

    fn current_dof(&self, c: &Compute) -> f64 {
        let bit = self.world.group_bit(&c.group).unwrap_or(0);
        let n = self
            .world
            .atoms
            .mask
            .iter()
            .filter(|&&m| m & bit != 0)
            .count() as f64;
        let dim = self.world.dimension as f64;
        if let Some(dof) = c.style.current_dof(self, c) {
            return dof;
        }
        dim * n - c.extra_dof.unwrap_or(dim)
    }

    /// Run init: temperature computes fix their degrees of freedom (ComputeTemp::setup).
    pub(crate) fn init_computes(&mut self) {
        let dofs: Vec<Option<f64>> = self
            .computes
            .iter()
            .map(|c| c.is_temperature().then(|| self.current_dof(c)))
            .collect();
        for (c, d) in self.computes.iter_mut().zip(dofs) {
            c.dof_at_init = d;
        }
    }
}
