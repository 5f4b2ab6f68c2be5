//! `compute pressure temp-ID|NULL [ke] [virial|pair]`: the scalar pressure and the
//! pressure tensor from a temperature compute's kinetic part and the global virial
//! (compute_pressure.cpp).

use super::{compute_style_any, ComputeStyle, Invocation, Reads, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal};
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "pressure",
    K,
    Partial,
    "temp-ID or NULL, ke, virial/pair; pair/hybrid refused",
)];

/// `compute pressure temp-ID|NULL [ke] [virial|pair]`.
#[derive(Clone, Debug)]
pub(crate) struct Pressure {
    /// The temperature compute of the kinetic part (thermo_modify temp replaces it).
    pub temp: Option<String>,
    pub ke: bool,
    pub virial: bool,
}

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    let StyleArgs {
        cmd,
        args,
        style_w,
        group_w,
        ..
    } = *a;
    if group_w.text != "all" {
        return Err(err_at(group_w, "Compute pressure must use group all"));
    }
    let t = args
        .first()
        .ok_or_else(|| illegal(cmd, style_w, "missing temperature compute ID (or NULL)"))?;
    let temp = engine.temp_reference(t, "Could not find compute pressure temperature ID")?;
    let (mut ke, mut virial) = (true, true);
    if args.len() > 1 {
        ke = false;
        virial = false;
        for w in &args[1..] {
            match w.text.as_str() {
                "ke" => ke = true,
                "virial" | "pair" => virial = true,
                "bond" | "angle" | "dihedral" | "improper" | "kspace" | "fix" => {}
                "pair/hybrid" => {
                    return Err(err_at(
                        w,
                        "compute pressure pair/hybrid is not supported by lmp-rs yet",
                    ))
                }
                _ => return Err(illegal(cmd, w, &format!("unknown keyword '{}'", w.text))),
            }
        }
    }
    if ke && temp.is_none() {
        return Err(err_at(
            &args[0],
            "Compute pressure requires temperature ID to include kinetic energy",
        ));
    }
    Ok(Box::new(Pressure { temp, ke, virial }))
}

impl ComputeStyle for Pressure {
    fn name(&self) -> &'static str {
        "pressure"
    }
    fn has_scalar(&self) -> bool {
        true
    }
    fn vector_len(&self) -> usize {
        6
    }
    fn needs_virial_global(&self) -> bool {
        self.virial
    }
    fn reads(&self) -> Reads {
        Reads::Computes(self.temp.iter().cloned().collect())
    }
    fn scalar(
        &self,
        engine: &mut Engine,
        _: Invocation,
        _: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        engine
            .pressure_scalar(&self.temp, self.ke, self.virial)
            .map(Some)
    }
    fn vector(
        &self,
        engine: &mut Engine,
        _: Invocation,
        i: usize,
        _: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        Ok(Some(
            engine.pressure_tensor(&self.temp, self.ke, self.virial)?[i - 1],
        ))
    }
    compute_style_any!();
}

impl Engine {
    pub(super) fn pressure_scalar(
        &mut self,
        temp: &Option<String>,
        ke: bool,
        virial: bool,
    ) -> Result<f64, Diagnostic> {
        let vir = self.global_virial_checked(virial)?;
        let dofkt = match (ke, temp) {
            (true, Some(t)) => {
                let ti = self.compute_by_id(t)?;
                let dof = self.temp_dof(ti);
                let tval = self.compute_scalar(ti, None)?;
                Some(dof * self.world.units.boltz * tval)
            }
            _ => None,
        };
        let w = &self.world;
        let dimension = w.dimension;
        let d = w.domain.as_ref().ok_or_else(|| {
            Diagnostic::error("Compute pressure before simulation box is defined")
        })?;
        let nktv2p = w.units.nktv2p;
        Ok(if dimension == 3 {
            let inv_volume = 1.0 / (d.len(0) * d.len(1) * d.len(2));
            match dofkt {
                Some(k) => (k + vir[0] + vir[1] + vir[2]) / 3.0 * inv_volume * nktv2p,
                None => (vir[0] + vir[1] + vir[2]) / 3.0 * inv_volume * nktv2p,
            }
        } else {
            let inv_volume = 1.0 / (d.len(0) * d.len(1));
            match dofkt {
                Some(k) => (k + vir[0] + vir[1]) / 2.0 * inv_volume * nktv2p,
                None => (vir[0] + vir[1]) / 2.0 * inv_volume * nktv2p,
            }
        })
    }

    /// The pressure tensor, xx yy zz xy xz yz (2-d: xx yy xy, the rest 0).
    pub(super) fn pressure_tensor(
        &mut self,
        temp: &Option<String>,
        ke: bool,
        virial: bool,
    ) -> Result<[f64; 6], Diagnostic> {
        let vir = self.global_virial_checked(virial)?;
        let ke_tensor = match (ke, temp) {
            (true, Some(t)) => {
                let ti = self.compute_by_id(t)?;
                let mut tt = [0.0; 6];
                for (k, slot) in tt.iter_mut().enumerate() {
                    *slot = self.compute_vector(ti, k + 1, None)?;
                }
                Some(tt)
            }
            _ => None,
        };
        let w = &self.world;
        let d = w.domain.as_ref().ok_or_else(|| {
            Diagnostic::error("Compute pressure before simulation box is defined")
        })?;
        let nktv2p = w.units.nktv2p;
        let mut out = [0.0; 6];
        if w.dimension == 3 {
            let inv_volume = 1.0 / (d.len(0) * d.len(1) * d.len(2));
            for k in 0..6 {
                out[k] = match ke_tensor {
                    Some(t) => (t[k] + vir[k]) * inv_volume * nktv2p,
                    None => vir[k] * inv_volume * nktv2p,
                };
            }
        } else {
            let inv_volume = 1.0 / (d.len(0) * d.len(1));
            for k in [0, 1, 3] {
                out[k] = match ke_tensor {
                    Some(t) => (t[k] + vir[k]) * inv_volume * nktv2p,
                    None => vir[k] * inv_volume * nktv2p,
                };
            }
        }
        Ok(out)
    }

    fn global_virial_checked(&self, wanted: bool) -> Result<[f64; 6], Diagnostic> {
        if !wanted {
            return Ok([0.0; 6]);
        }
        // check mode keeps the values of the last setup (it integrates nothing)
        if self.dry_run {
            return Ok(self.physics.virial_global());
        }
        if self.virial_global_step != Some(self.world.ntimestep) {
            return Err(Diagnostic::error(
                "Virial was not tallied on needed timestep",
            ));
        }
        Ok(self.physics.virial_global())
    }
}
