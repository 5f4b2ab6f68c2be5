//! `fix nve`: velocity-Verlet of x and v for point particles.

use super::{Args, FixKind};
use crate::diag::Diagnostic;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e("nve", Fix, Full, "")];

pub(super) fn parse(a: &Args) -> Result<FixKind, Diagnostic> {
    a.no_more(0)?;
    Ok(FixKind::Nve)
}

pub(super) fn initial_integrate(atoms: &mut Atoms, bit: u32, n: usize, dtv: f64, dtf: f64) {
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

pub(super) fn final_integrate(atoms: &mut Atoms, bit: u32, n: usize, dtf: f64) {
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
