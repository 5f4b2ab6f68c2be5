//! `compute property/atom`: atom attributes as per-atom values
//! (compute_property_atom.cpp).

use super::{compute_style_any, ComputeStyle, Invocation, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal};
use crate::engine::state::atomfield::AtomField;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};

pub(crate) const REGISTRY: &[Entry] = &[e(
    "property/atom",
    K,
    Partial,
    "id type mass radius diameter x y z xu yu zu ix iy iz vx vy vz fx fy fz omegax.. tqx..",
)];

/// `compute property/atom fields...`.
#[derive(Clone, Debug)]
pub(crate) struct PropertyAtom(pub Vec<AtomField>);

pub(super) fn parse(_: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    let StyleArgs {
        cmd, args, style_w, ..
    } = *a;
    if args.is_empty() {
        return Err(illegal(cmd, style_w, "missing attribute names"));
    }
    let mut fields = Vec::new();
    for w in args {
        match AtomField::parse(&w.text) {
            Some(f) => fields.push(f),
            None => {
                return Err(err_at(
                    w,
                    format!(
                        "Compute property/atom attribute '{}' is not supported by lmp-rs",
                        w.text
                    ),
                ))
            }
        }
    }
    Ok(Box::new(PropertyAtom(fields)))
}

impl ComputeStyle for PropertyAtom {
    fn name(&self) -> &'static str {
        "property/atom"
    }
    fn peratom_cols(&self) -> Option<usize> {
        Some(if self.0.len() == 1 { 0 } else { self.0.len() })
    }
    fn reads_only_atoms(&self) -> bool {
        true
    }
    fn peratom(
        &self,
        engine: &mut Engine,
        at: Invocation,
        col: usize,
    ) -> Result<Option<Vec<f64>>, Diagnostic> {
        let field = self.0[if self.0.len() == 1 { 0 } else { col - 1 }];
        Ok(Some(engine.property_atom_values(field, at.bit)))
    }
    compute_style_any!();
}

impl Engine {
    /// Field `f` of the atoms in group `bit`, 0 for the others.
    pub(super) fn property_atom_values(&self, f: AtomField, bit: u32) -> Vec<f64> {
        let a = &self.world.atoms;
        (0..a.len())
            .map(|i| {
                if a.mask[i] & bit != 0 {
                    f.value(&self.world, i)
                } else {
                    0.0
                }
            })
            .collect()
    }
}
