//! `fix setforce`: set force components of the group (constants, NULL, `v_name`);
//! its vector is the group force before the reset.

use super::vars::{evaluate_components, force_before_hooks, force_components, ForceBefore};
use super::{fix_style_any, Args, FixStyle, FixVars, ForceStep, VarArg};
use crate::diag::Diagnostic;
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "setforce",
    Fix,
    Partial,
    "constants, NULL, equal- or atom-style v_; region refused",
)];

#[derive(Clone, Debug)]
pub(super) struct SetForce {
    value: [Option<f64>; 3],
    /// `v_name` components (equal- or atom-style), evaluated at each post_force.
    vars: [Option<VarArg>; 3],
    foriginal: ForceBefore,
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    let (value, vars) = force_components(a, "setforce")?;
    Ok(Box::new(SetForce {
        value,
        vars,
        foriginal: ForceBefore::default(),
    }))
}

impl FixStyle for SetForce {
    fn post_force(&mut self, atoms: &mut Atoms, at: &ForceStep) -> Result<(), Diagnostic> {
        let n = atoms.len();
        post_force(
            &self.value,
            &self.vars,
            &mut self.foriginal.0,
            atoms,
            at.group_bit,
            n,
        );
        Ok(())
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fn has_vars(&self) -> bool {
        self.vars.iter().any(Option::is_some)
    }

    fn update_vars(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        initial: bool,
    ) -> Result<(), Diagnostic> {
        if initial {
            return Ok(());
        }
        evaluate_components(&mut self.vars, world, vars, "setforce", true)
    }

    force_before_hooks!(foriginal);

    fix_style_any!();
}

fn post_force(
    value: &[Option<f64>; 3],
    vars: &[Option<VarArg>; 3],
    foriginal: &mut [f64; 3],
    atoms: &mut Atoms,
    bit: u32,
    n: usize,
) {
    *foriginal = [0.0; 3];
    for i in 0..n {
        if atoms.mask[i] & bit != 0 {
            for d in 0..3 {
                foriginal[d] += atoms.f[i][d];
            }
            for d in 0..3 {
                if let Some(var) = &vars[d] {
                    atoms.f[i][d] = var.get(i);
                } else if let Some(v) = value[d] {
                    atoms.f[i][d] = v;
                }
            }
        }
    }
}
