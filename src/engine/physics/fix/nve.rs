//! `fix nve`: velocity-Verlet of x and v for point particles.

use super::{fix_style_any, Args, FixStyle, StepInfo, StepRole};
use crate::diag::Diagnostic;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e("nve", Fix, Full, "")];

/// `fix nve`: velocity Verlet on the group's positions and velocities.
#[derive(Clone, Debug)]
pub(super) struct Nve;

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    a.no_more(0).map_err(|d| {
        d.with_help(
            "LAMMPS 2021 and LIGGGHTS accept and ignore extra arguments to fix nve; \
             LAMMPS 2025 refuses them, and so does lmp-rs",
        )
    })?;
    Ok(Box::new(Nve))
}

impl FixStyle for Nve {
    fn initial_integrate(&mut self, atoms: &mut Atoms, bit: u32, step: &StepInfo) {
        let n = atoms.len();
        initial_integrate(atoms, bit, n, step.dt, step.dtf())
    }

    fn final_integrate(&mut self, atoms: &mut Atoms, bit: u32, dtf: f64) {
        let n = atoms.len();
        final_integrate(atoms, bit, n, dtf)
    }

    fn step_role(&self) -> StepRole {
        StepRole::Integrator
    }

    fix_style_any!();
}

fn initial_integrate(atoms: &mut Atoms, bit: u32, n: usize, dtv: f64, dtf: f64) {
    for i in 0..n {
        if atoms.mask[i] & bit == 0 {
            continue;
        }
        let dtfm = dtf / atoms.rmass[i];
        for d in 0..3 {
            atoms.v[i][d] += dtfm * atoms.f[i][d];
        }
        for d in 0..3 {
            atoms.x[i][d] += dtv * atoms.v[i][d];
        }
    }
}

fn final_integrate(atoms: &mut Atoms, bit: u32, n: usize, dtf: f64) {
    for i in 0..n {
        if atoms.mask[i] & bit == 0 {
            continue;
        }
        let dtfm = dtf / atoms.rmass[i];
        for d in 0..3 {
            atoms.v[i][d] += dtfm * atoms.f[i][d];
        }
    }
}
