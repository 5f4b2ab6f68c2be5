//! `fix viscous`: drag force -γ v per type (`scale`).

use super::{args, fix_style_any, Args, FixStyle, ForceStep};
use crate::diag::Diagnostic;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e("viscous", Fix, Full, "")];

/// `fix viscous`: a drag force −γ·v, γ per type.
#[derive(Clone, Debug)]
pub(super) struct Viscous {
    /// Drag coefficient per type (index 0 unused).
    gamma: Vec<f64>,
}

impl FixStyle for Viscous {
    fn post_force(&mut self, atoms: &mut Atoms, at: &ForceStep) -> Result<(), Diagnostic> {
        post_force(&self.gamma, atoms, at.group_bit, atoms.len());
        Ok(())
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fix_style_any!();
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    let (cmd, world, rest) = (a.cmd, a.world, a.rest);
    Ok({
        let g = rest.first().ok_or_else(|| args::missing(cmd, "gamma"))?;
        let gamma_one = args::float(g, "fix viscous gamma")?;
        let ntypes = world.ntypes.max(1);
        let mut gamma = vec![gamma_one; ntypes + 1];
        let mut k = 1;
        while k < rest.len() {
            let w = &rest[k];
            if w.text != "scale" {
                return Err(args::unknown(w, "fix viscous", &["scale"]));
            }
            if k + 2 >= rest.len() {
                return Err(args::missing(cmd, "scale type factor"));
            }
            let t = args::int(&rest[k + 1], "fix viscous scale type")?;
            if t <= 0 || t as usize > ntypes {
                return Err(Diagnostic::error_at(
                    rest[k + 1].span,
                    format!("Illegal fix viscous command: type {t} out of range 1-{ntypes}"),
                ));
            }
            let s = args::float(&rest[k + 2], "fix viscous scale factor")?;
            gamma[t as usize] = gamma_one * s;
            k += 3;
        }
        Box::new(Viscous { gamma })
    })
}

fn post_force(gamma: &[f64], atoms: &mut Atoms, bit: u32, n: usize) {
    for i in 0..n {
        if atoms.mask[i] & bit != 0 {
            let drag = gamma.get(atoms.type_[i]).copied().unwrap_or(0.0);
            for d in 0..3 {
                atoms.f[i][d] -= drag * atoms.v[i][d];
            }
        }
    }
}
