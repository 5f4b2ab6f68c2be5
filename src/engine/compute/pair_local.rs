//! `compute pair/local values... [cutoff type|radius]`: one row per neighbour pair with
//! the pair style's single() values (compute_pair_local.cpp).

use super::{compute_style_any, ComputeStyle, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal};
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};

pub(crate) const REGISTRY: &[Entry] = &[e(
    "pair/local",
    K,
    Partial,
    "dist eng force fx fy fz p1..p12, cutoff type|radius; granular pair styles",
)];

/// One value of `compute pair/local` (compute_pair_local.cpp keywords).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairValue {
    Dist,
    Eng,
    Force,
    /// `fx fy fz`: component 0..2.
    F(usize),
    /// `pN`: 0-based index into the pair's single() extra values.
    P(usize),
}

/// Extra values pair granular's single() provides (LAMMPS `single_extra`).
const PAIR_GRANULAR_EXTRA: usize = 12;

/// `compute ID g pair/local values... [cutoff type|radius]` (values end at the first
/// word that is not one; only the cutoff keyword may follow).
/// `compute pair/local values... [cutoff type|radius]`.
#[derive(Clone, Debug)]
pub(crate) struct PairLocal {
    values: Vec<PairValue>,
    cutoff_radius: bool,
}

pub(super) fn parse(_: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    let StyleArgs {
        cmd, args, style_w, ..
    } = *a;
    if args.is_empty() {
        return Err(illegal(cmd, style_w, "missing values"));
    }
    let mut values = Vec::new();
    let mut k = 0;
    while let Some(w) = args.get(k) {
        let v = match w.text.as_str() {
            "dist" => PairValue::Dist,
            "eng" => PairValue::Eng,
            "force" => PairValue::Force,
            "fx" => PairValue::F(0),
            "fy" => PairValue::F(1),
            "fz" => PairValue::F(2),
            t if t.starts_with('p') && t != "p" => {
                let n = t[1..]
                    .parse::<usize>()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| err_at(w, "Invalid keyword in compute pair/local command"))?;
                PairValue::P(n - 1)
            }
            _ => break,
        };
        values.push(v);
        k += 1;
    }
    if values.is_empty() {
        return Err(illegal(
            cmd,
            &args[0],
            &format!("'{}' is not a pair/local value", args[0].text),
        ));
    }
    let mut cutoff_radius = false;
    while let Some(w) = args.get(k) {
        if w.text != "cutoff" {
            return Err(illegal(cmd, w, &format!("unknown keyword '{}'", w.text)));
        }
        let v = cmd.arg(3 + k + 1, "type or radius")?;
        cutoff_radius = match v.text.as_str() {
            "type" => false,
            "radius" => true,
            _ => return Err(illegal(cmd, v, "cutoff must be type or radius")),
        };
        k += 2;
    }
    Ok(Box::new(PairLocal {
        values,
        cutoff_radius,
    }))
}

impl ComputeStyle for PairLocal {
    fn name(&self) -> &'static str {
        "pair/local"
    }
    fn local_cols(&self) -> Option<usize> {
        Some(if self.values.len() == 1 {
            0
        } else {
            self.values.len()
        })
    }
    fn occasional_list(&self) -> bool {
        true
    }
    compute_style_any!();
}

impl Engine {
    /// Run init checks of the local computes (ComputePairLocal::init).
    pub(crate) fn check_local_computes(&self) -> Result<(), Diagnostic> {
        let pair = self.physics.neighbor_info(&self.world).pair_style;
        for c in &self.computes {
            let Some(PairLocal { values, .. }) = c.get::<PairLocal>() else {
                continue;
            };
            let Some(style) = pair.as_deref() else {
                // LAMMPS needs no pair for `dist` alone, but lmp-rs's list comes from it
                return Err(if values.iter().all(|v| *v == PairValue::Dist) {
                    Diagnostic::error(
                        "compute pair/local without a pair style is not supported by lmp-rs yet",
                    )
                } else {
                    Diagnostic::error("No pair style is defined for compute pair/local")
                });
            };
            if style != "granular" {
                return Err(Diagnostic::error(format!(
                    "compute pair/local with pair_style {style} is not supported by lmp-rs yet"
                )));
            }
            if values
                .iter()
                .any(|v| matches!(v, PairValue::P(n) if *n >= PAIR_GRANULAR_EXTRA))
            {
                return Err(Diagnostic::error(
                    "Pair style does not have extra field requested by compute pair/local",
                ));
            }
        }
        Ok(())
    }

    /// Rows of local compute `idx` at the current step (cached per step), each with one
    /// value per column of the compute.
    pub(crate) fn compute_local(
        &mut self,
        idx: usize,
    ) -> Result<std::rc::Rc<Vec<Vec<f64>>>, Diagnostic> {
        let step = self.world.ntimestep;
        let c = self
            .computes
            .get(idx)
            .ok_or_else(|| Diagnostic::error("invalid compute"))?;
        if let Some((s, rows)) = &c.cache.local {
            if *s == step {
                return Ok(rows.clone());
            }
        }
        let Some(PairLocal {
            values,
            cutoff_radius,
        }) = c.get::<PairLocal>().cloned()
        else {
            return Err(Diagnostic::error(format!(
                "Compute {} does not compute local info",
                c.id
            )));
        };
        let bit = self.group_bit_of(&c.group.clone())?;
        let pairs = self
            .physics
            .pair_local(&self.world, bit, cutoff_radius)
            .map_err(|d| Diagnostic::error(d.message))?;
        let rows: Vec<Vec<f64>> = pairs
            .iter()
            .map(|r| {
                values
                    .iter()
                    .map(|v| match *v {
                        PairValue::Dist => r.dist,
                        // pair styles lmp-rs implements (granular) tally no energy
                        PairValue::Eng => 0.0,
                        PairValue::Force => r.force,
                        PairValue::F(k) => r.fxyz[k],
                        PairValue::P(k) => r.p.get(k).copied().unwrap_or(0.0),
                    })
                    .collect()
            })
            .collect();
        let rows = std::rc::Rc::new(rows);
        if let Some(cm) = self.computes.get_mut(idx) {
            cm.invoked = Some(step);
            cm.cache.local = Some((step, rows.clone()));
        }
        Ok(rows)
    }
}
