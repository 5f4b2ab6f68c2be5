//! `compute stress/atom temp-ID|NULL [ke] [pair|virial]`: the per-atom stress tensor
//! times volume, from the per-atom virial and kinetic part (compute_stress_atom.cpp).

use super::{compute_style_any, ComputeStyle, Invocation, Reads, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::setup::args::illegal;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Full};

pub(crate) const REGISTRY: &[Entry] = &[e(
    "stress/atom",
    K,
    Full,
    "temp-ID or NULL (no velocity bias), ke, pair, virial",
)];

/// `compute stress/atom temp-ID|NULL [ke] [pair|virial]`.
#[derive(Clone, Debug)]
pub(crate) struct StressAtom {
    /// Only selects a velocity bias in LAMMPS; plain temp has none.
    temp: Option<String>,
    ke: bool,
    virial: bool,
}

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    let StyleArgs {
        cmd, args, style_w, ..
    } = *a;
    let t = args
        .first()
        .ok_or_else(|| illegal(cmd, style_w, "missing temperature compute ID (or NULL)"))?;
    let temp = engine.temp_reference(t, "Could not find compute stress/atom temperature ID")?;
    let (mut ke, mut virial) = (true, true);
    if args.len() > 1 {
        ke = false;
        virial = false;
        for w in &args[1..] {
            match w.text.as_str() {
                "ke" => ke = true,
                "pair" | "virial" => virial = true,
                "bond" | "angle" | "dihedral" | "improper" | "kspace" | "fix" => {}
                _ => return Err(illegal(cmd, w, &format!("unknown keyword '{}'", w.text))),
            }
        }
    }
    Ok(Box::new(StressAtom { temp, ke, virial }))
}

impl ComputeStyle for StressAtom {
    fn name(&self) -> &'static str {
        "stress/atom"
    }
    fn peratom_cols(&self) -> Option<usize> {
        Some(6)
    }
    fn needs_virial_atom(&self) -> bool {
        self.virial
    }
    fn reads(&self) -> Reads {
        Reads::Computes(self.temp.iter().cloned().collect())
    }
    fn peratom(
        &self,
        engine: &mut Engine,
        at: Invocation,
        col: usize,
    ) -> Result<Option<Vec<f64>>, Diagnostic> {
        engine
            .stress_atom_values(col, at.bit, self.ke, self.virial)
            .map(Some)
    }
    compute_style_any!();
}

impl Engine {
    /// Column `col` (1..6: xx yy zz xy xz yz) of the per-atom stress of group `bit`.
    pub(super) fn stress_atom_values(
        &self,
        col: usize,
        bit: u32,
        ke: bool,
        virial: bool,
    ) -> Result<Vec<f64>, Diagnostic> {
        let n = self.world.atoms.len();
        let k = col - 1;
        let a = &self.world.atoms;
        let mut s = vec![0.0; n];
        if virial {
            if !self.dry_run && self.virial_atom_step != Some(self.world.ntimestep) {
                return Err(Diagnostic::error(
                    "Per-atom virial was not tallied on needed timestep",
                ));
            }
            // an empty slice means no pair style tallied anything (LAMMPS: no pair)
            let va = self.physics.virial_atom();
            if !va.is_empty() {
                for i in 0..n {
                    s[i] += va.get(i).map(|r| r[k]).unwrap_or(0.0);
                }
            }
        }
        for i in 0..n {
            if a.mask[i] & bit == 0 {
                s[i] = 0.0;
            }
        }
        if ke {
            let (p, q) = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)][k];
            let mvv2e = self.world.units.mvv2e;
            for i in 0..n {
                if a.mask[i] & bit != 0 {
                    let onemass = mvv2e * a.rmass[i];
                    s[i] += onemass * a.v[i][p] * a.v[i][q];
                }
            }
        }
        let nktv2p = -self.world.units.nktv2p;
        for i in 0..n {
            if a.mask[i] & bit != 0 {
                s[i] *= nktv2p;
            }
        }
        Ok(s)
    }
}
