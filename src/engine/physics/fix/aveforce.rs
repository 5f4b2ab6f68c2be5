//! `fix aveforce`: set force components of the group to their average plus a value;
//! its vector is the group force before the change.

use super::vars::{evaluate_components, force_before_hooks, force_components, ForceBefore};
use super::{fix_style_any, Args, FixStyle, FixVars, ForceStep, VarArg};
use crate::diag::Diagnostic;
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "aveforce",
    Fix,
    Partial,
    "constants, NULL, equal-style v_; region refused",
)];

/// Sets each non-NULL component to the group average plus the value; `fsum` is the
/// group's total force before the change (the fix's global vector).
#[derive(Clone, Debug)]
pub(super) struct AveForce {
    value: [Option<f64>; 3],
    /// `v_name` components (equal-style), evaluated at each post_force.
    vars: [Option<VarArg>; 3],
    fsum: ForceBefore,
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    let (value, vars) = force_components(a, "aveforce")?;
    Ok(Box::new(AveForce {
        value,
        vars,
        fsum: ForceBefore::default(),
    }))
}

impl FixStyle for AveForce {
    fn post_force(&mut self, atoms: &mut Atoms, at: &ForceStep) -> Result<(), Diagnostic> {
        let n = atoms.len();
        post_force(
            &mut self.value,
            &self.vars,
            &mut self.fsum.0,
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
        evaluate_components(&mut self.vars, world, vars, "aveforce", false)
    }

    force_before_hooks!(fsum);

    fix_style_any!();
}

fn post_force(
    value: &mut [Option<f64>; 3],
    vars: &[Option<VarArg>; 3],
    fsum: &mut [f64; 3],
    atoms: &mut Atoms,
    bit: u32,
    n: usize,
) {
    for d in 0..3 {
        if let Some(var) = &vars[d] {
            value[d] = Some(var.value);
        }
    }
    let mut sum = [0.0f64; 4];
    for i in 0..n {
        if atoms.mask[i] & bit != 0 {
            for d in 0..3 {
                sum[d] += atoms.f[i][d];
            }
            sum[3] += 1.0;
        }
    }
    *fsum = [sum[0], sum[1], sum[2]];
    let ncount = sum[3] as i64;
    if ncount == 0 {
        return;
    }
    let mut fave = [0.0; 3];
    for d in 0..3 {
        fave[d] = sum[d] / ncount as f64 + value[d].unwrap_or(0.0);
    }
    for i in 0..n {
        if atoms.mask[i] & bit != 0 {
            for d in 0..3 {
                if value[d].is_some() {
                    atoms.f[i][d] = fave[d];
                }
            }
        }
    }
}
