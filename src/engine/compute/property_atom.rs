//! `compute property/atom`: atom attributes as per-atom values
//! (compute_property_atom.cpp).

use super::{ComputeStyle, StyleArgs};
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

pub(super) fn parse(_: &Engine, a: &StyleArgs) -> Result<ComputeStyle, Diagnostic> {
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
    Ok(ComputeStyle::PropertyAtom(fields))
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
