//! `compute temp/sphere [dof all|rotate]`: translational plus rotational temperature
//! (inertia 0.4 m r², compute_temp_sphere.cpp).

use super::{compute_style_any, Compute, ComputeStyle, Invocation, StyleArgs, INERTIA};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal};
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] =
    &[e("temp/sphere", K, Partial, "dof all|rotate; bias refused")];

/// `compute temp/sphere [dof all|rotate]`.
#[derive(Clone, Debug)]
pub(crate) struct TempSphere {
    rotate_only: bool,
}

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    let StyleArgs {
        cmd, args, style_w, ..
    } = *a;
    engine.require_sphere(style_w, "Compute temp/sphere requires atom style sphere")?;
    let mut rotate_only = false;
    let mut k = 0;
    while k < args.len() {
        let kw = &args[k];
        let v = cmd.arg(3 + k + 1, "keyword value")?;
        match kw.text.as_str() {
            "dof" => {
                rotate_only = match v.text.as_str() {
                    "all" => false,
                    "rotate" => true,
                    _ => return Err(illegal(cmd, v, "dof must be all or rotate")),
                }
            }
            "bias" => {
                return Err(err_at(
                    kw,
                    "compute temp/sphere bias is not supported by lmp-rs yet",
                ))
            }
            _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
        }
        k += 2;
    }
    Ok(Box::new(TempSphere { rotate_only }))
}

impl ComputeStyle for TempSphere {
    fn name(&self) -> &'static str {
        "temp/sphere"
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
    fn current_dof(&self, engine: &Engine, c: &Compute) -> Option<f64> {
        let bit = engine.world.group_bit(&c.group).unwrap_or(0);
        Some(engine.temp_sphere_dof(bit, self.rotate_only, c.extra_dof))
    }
    fn scalar(
        &self,
        engine: &mut Engine,
        at: Invocation,
        _: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        Ok(Some(engine.temp_sphere_scalar(
            at.idx,
            at.bit,
            self.rotate_only,
        )))
    }
    fn vector(
        &self,
        engine: &mut Engine,
        at: Invocation,
        i: usize,
        _: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        Ok(Some(
            engine.temp_sphere_tensor(at.bit, self.rotate_only)[i - 1],
        ))
    }
    compute_style_any!();
}

impl Engine {
    /// Σ m v² (unless rotate) + Σ 0.4 m r² ω² over the group, as a temperature.
    pub(super) fn temp_sphere_scalar(&self, idx: usize, bit: u32, rotate_only: bool) -> f64 {
        let w = &self.world;
        let a = &w.atoms;
        let mut t = 0.0;
        for i in 0..a.len() {
            if a.mask[i] & bit != 0 {
                let (v, o, m, r) = (a.v[i], a.omega[i], a.rmass[i], a.radius[i]);
                if !rotate_only {
                    t += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * m;
                }
                t += (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) * INERTIA * m * r * r;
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

    /// temp/sphere's tensor: Σ m v_a v_b (unless rotate) + Σ 0.4 m r² ω_a ω_b.
    pub(super) fn temp_sphere_tensor(&self, bit: u32, rotate_only: bool) -> [f64; 6] {
        let a = &self.world.atoms;
        let mut t = [0.0; 6];
        for i in 0..a.len() {
            if a.mask[i] & bit == 0 {
                continue;
            }
            let (v, o) = (a.v[i], a.omega[i]);
            if !rotate_only {
                let m = a.rmass[i];
                t[0] += m * v[0] * v[0];
                t[1] += m * v[1] * v[1];
                t[2] += m * v[2] * v[2];
                t[3] += m * v[0] * v[1];
                t[4] += m * v[0] * v[2];
                t[5] += m * v[1] * v[2];
            }
            let inertia = INERTIA * a.rmass[i] * a.radius[i] * a.radius[i];
            t[0] += inertia * o[0] * o[0];
            t[1] += inertia * o[1] * o[1];
            t[2] += inertia * o[2] * o[2];
            t[3] += inertia * o[0] * o[1];
            t[4] += inertia * o[0] * o[2];
            t[5] += inertia * o[1] * o[2];
        }
        let mvv2e = self.world.units.mvv2e;
        t.map(|x| x * mvv2e)
    }

    /// The current dof of a temp/sphere compute over group `bit`.
    pub(super) fn temp_sphere_dof(&self, bit: u32, rotate_only: bool, extra: Option<f64>) -> f64 {
        let dim = self.world.dimension as f64;
        // 6/3 dof per finite/point particle in 3-d, 3/2 in 2-d (rotate: 3/0, 1/0);
        // dof rotate has no default extra dof
        let a = &self.world.atoms;
        let mut count = 0i64;
        for i in 0..a.len() {
            if a.mask[i] & bit == 0 {
                continue;
            }
            let point = a.radius[i] == 0.0;
            count += match (self.world.dimension == 3, point, rotate_only) {
                (true, true, false) => 3,
                (true, false, false) => 6,
                (true, false, true) => 3,
                (false, true, false) => 2,
                (false, false, false) => 3,
                (false, false, true) => 1,
                (_, true, true) => 0,
            };
        }
        let extra = extra.unwrap_or(if rotate_only { 0.0 } else { dim });
        count as f64 - extra
    }
}
