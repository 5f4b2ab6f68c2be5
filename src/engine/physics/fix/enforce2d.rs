//! `fix enforce2d`: zero v_z, f_z, ω_x, ω_y, τ_x, τ_y of the group.

use rayon::prelude::*;

use super::{fix_style_any, Args, FixStyle, ForceStep, StepRole, PAR_MIN_ATOMS};
use crate::diag::Diagnostic;
use crate::engine::physics::parallel::in_pool;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e("enforce2d", Fix, Full, "")];

type Enforce2dItem<'a> = (
    (
        ((&'a mut [f64; 3], &'a mut [f64; 3]), &'a mut [f64; 3]),
        &'a mut [f64; 3],
    ),
    &'a u32,
);
/// `fix enforce2d`: zeroes the out-of-plane velocity, force and in-plane spins.
#[derive(Clone, Debug)]
pub(super) struct Enforce2d;

impl FixStyle for Enforce2d {
    fn post_force(&mut self, atoms: &mut Atoms, at: &ForceStep) -> Result<(), Diagnostic> {
        post_force(atoms, at.group_bit);
        Ok(())
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fn step_role(&self) -> StepRole {
        StepRole::Enforce2d
    }

    fix_style_any!();
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    let (world, style) = (a.world, a.style);
    Ok({
        a.no_more(0)?;
        if world.dimension != 2 {
            return Err(Diagnostic::error_at(
                style.span,
                "Cannot use fix enforce2d with 3d simulation",
            ));
        }
        Box::new(Enforce2d)
    })
}

fn post_force(atoms: &mut Atoms, bit: u32) {
    let a = &mut *atoms;
    let per_atom = |((((v, f), w), t), &mask): Enforce2dItem<'_>| {
        if mask & bit != 0 {
            v[2] = 0.0;
            f[2] = 0.0;
            w[0] = 0.0;
            w[1] = 0.0;
            t[0] = 0.0;
            t[1] = 0.0;
        }
    };
    if in_pool() {
        a.v.par_iter_mut()
            .zip(a.f.par_iter_mut())
            .zip(a.omega.par_iter_mut())
            .zip(a.torque.par_iter_mut())
            .zip(a.mask.par_iter())
            .with_min_len(PAR_MIN_ATOMS)
            .for_each(per_atom);
    } else {
        a.v.iter_mut()
            .zip(a.f.iter_mut())
            .zip(a.omega.iter_mut())
            .zip(a.torque.iter_mut())
            .zip(a.mask.iter())
            .for_each(per_atom);
    }
}
