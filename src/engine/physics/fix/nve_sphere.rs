//! `fix nve/sphere`: velocity-Verlet of x, v and ω for finite-size spheres (`disc`: the
//! 2-d moment of inertia).

use rayon::prelude::*;

use super::{args, fix_style_any, Args, FixStyle, StepInfo, StepRole, PAR_MIN_ATOMS};
use crate::diag::Diagnostic;
use crate::engine::physics::parallel::in_pool;
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e("nve/sphere", Fix, Full, "disc")];

/// Per-atom items of the zipped integrator loops (x, v, ω, (f, τ), (m, r), mask) etc.
type NveSphereItem<'a> = (
    (
        (
            ((&'a mut [f64; 3], &'a mut [f64; 3]), &'a mut [f64; 3]),
            (&'a [f64; 3], &'a [f64; 3]),
        ),
        (&'a f64, &'a f64),
    ),
    &'a u32,
);
type NveSphereFinalItem<'a> = (
    (
        (
            (&'a mut [f64; 3], &'a mut [f64; 3]),
            (&'a [f64; 3], &'a [f64; 3]),
        ),
        (&'a f64, &'a f64),
    ),
    &'a u32,
);

/// `fix nve/sphere`: velocity Verlet with rotation; inertia prefactor 0.4, or 0.5
/// with `disc`.
#[derive(Clone, Debug)]
pub(super) struct NveSphere {
    inertia: f64,
}

impl FixStyle for NveSphere {
    fn init(&mut self, world: &World, group_bit: u32) -> Result<(), Diagnostic> {
        init(world, group_bit)
    }

    fn initial_integrate(&mut self, atoms: &mut Atoms, bit: u32, step: &StepInfo) {
        initial_integrate(&self.inertia, atoms, bit, step.dt, step.dtf())
    }

    fn final_integrate(&mut self, atoms: &mut Atoms, bit: u32, dtf: f64) {
        final_integrate(&self.inertia, atoms, bit, dtf)
    }

    fn step_role(&self) -> StepRole {
        StepRole::Integrator
    }

    fix_style_any!();
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    let (world, rest) = (a.world, a.rest);
    Ok({
        // LIGGGHTS integrates 2-d granular atoms as discs by itself
        let lig2d = world.liggghts_atoms && world.dimension == 2;
        let mut inertia = if lig2d { 0.5 } else { 0.4 };
        let mut k = 0;
        while k < rest.len() {
            let w = &rest[k];
            match w.text.as_str() {
                        "disc" => {
                            if world.dimension != 2 {
                                return Err(Diagnostic::error_at(
                                    w.span,
                                    "Fix nve/sphere disc requires 2d simulation",
                                ));
                            }
                            inertia = 0.5;
                            k += 1;
                        }
                        "update" => {
                            return Err(Diagnostic::error_at(
                                w.span,
                                "fix nve/sphere update dipole is not supported (atom style sphere has no dipole)",
                            ))
                        }
                        _ => return Err(args::unknown(w, "fix nve/sphere", &["disc", "update"])),
                    }
        }
        Box::new(NveSphere { inertia })
    })
}

/// Init: every atom of the group must have a radius.
fn init(world: &World, group_bit: u32) -> Result<(), Diagnostic> {
    for i in 0..world.atoms.len() {
        if world.atoms.mask[i] & group_bit != 0 && world.atoms.radius[i] == 0.0 {
            return Err(Diagnostic::error(format!(
                "Fix nve/sphere requires extended particles (atom {} has radius 0)",
                world.atoms.tag[i]
            )));
        }
    }
    Ok(())
}

fn initial_integrate(inertia: &f64, atoms: &mut Atoms, bit: u32, dtv: f64, dtf: f64) {
    let dtfrotate = dtf / *inertia;
    // Zipped iterators (no bounds checks), atoms in parallel: each atom's
    // update is independent, so every thread count gives the same bits.
    let a = &mut *atoms;
    let per_atom = |(((((x, v), w), (f, t)), (&m, &r)), &mask): NveSphereItem<'_>| {
        if mask & bit == 0 {
            return;
        }
        let dtfm = dtf / m;
        for d in 0..3 {
            v[d] += dtfm * f[d];
        }
        for d in 0..3 {
            x[d] += dtv * v[d];
        }
        let dtirotate = dtfrotate / (r * r * m);
        for d in 0..3 {
            w[d] += dtirotate * t[d];
        }
    };
    if in_pool() {
        a.x.par_iter_mut()
            .zip(a.v.par_iter_mut())
            .zip(a.omega.par_iter_mut())
            .zip(a.f.par_iter().zip(a.torque.par_iter()))
            .zip(a.rmass.par_iter().zip(a.radius.par_iter()))
            .zip(a.mask.par_iter())
            .with_min_len(PAR_MIN_ATOMS)
            .for_each(per_atom);
    } else {
        a.x.iter_mut()
            .zip(a.v.iter_mut())
            .zip(a.omega.iter_mut())
            .zip(a.f.iter().zip(a.torque.iter()))
            .zip(a.rmass.iter().zip(a.radius.iter()))
            .zip(a.mask.iter())
            .for_each(per_atom);
    }
}

fn final_integrate(inertia: &f64, atoms: &mut Atoms, bit: u32, dtf: f64) {
    let dtfrotate = dtf / *inertia;
    let a = &mut *atoms;
    let per_atom = |((((v, w), (f, t)), (&m, &r)), &mask): NveSphereFinalItem<'_>| {
        if mask & bit == 0 {
            return;
        }
        let dtfm = dtf / m;
        for d in 0..3 {
            v[d] += dtfm * f[d];
        }
        let dtirotate = dtfrotate / (r * r * m);
        for d in 0..3 {
            w[d] += dtirotate * t[d];
        }
    };
    if in_pool() {
        a.v.par_iter_mut()
            .zip(a.omega.par_iter_mut())
            .zip(a.f.par_iter().zip(a.torque.par_iter()))
            .zip(a.rmass.par_iter().zip(a.radius.par_iter()))
            .zip(a.mask.par_iter())
            .with_min_len(PAR_MIN_ATOMS)
            .for_each(per_atom);
    } else {
        a.v.iter_mut()
            .zip(a.omega.iter_mut())
            .zip(a.f.iter().zip(a.torque.iter()))
            .zip(a.rmass.iter().zip(a.radius.iter()))
            .zip(a.mask.iter())
            .for_each(per_atom);
    }
}
