//! `compute ID group msd [com yes|no] [average yes|no]`: the mean-squared displacement of
//! the group from each atom's unwrapped position when the compute was defined, as a vector
//! (dx², dy², dz², total), following LAMMPS 2021's compute_msd.cpp: `com yes` measures
//! both positions from the group's centre of mass (mass and atom count taken at each run's
//! init), `average yes` replaces the reference by the running mean of the positions seen,
//! one more sample at each evaluation. 2025 stops when the group's atom count changed
//! since the init (`Semantics::msd_count_fixed`). LAMMPS keeps the reference in a per-atom store that
//! moves with its atom, so here it is kept by atom ID.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::{compute_style_any, ComputeStyle, Invocation, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::setup::args::err_at;
use crate::engine::state::world::World;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "msd",
    K,
    Partial,
    "com yes|no, average yes|no; the references kept in restart files",
)];

#[derive(Clone, Debug)]
pub(crate) struct Msd {
    com: bool,
    average: bool,
    /// Reference positions by atom ID.
    reference: HashMap<i64, [f64; 3]>,
    naverage: u64,
    /// Group size and mass at the last run init (LAMMPS `nmsd`, `masstotal`).
    nmsd: usize,
    masstotal: f64,
    /// The vector of the last evaluation.
    last: [f64; 4],
}

/// A compute msd's references in a restart file (LAMMPS keeps them in the per-atom fix
/// STORE `ID_COMPUTE_STORE`, which a compute of the same ID defined after read_restart
/// takes back).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MsdState {
    pub id: String,
    /// Reference positions by atom ID, ascending IDs.
    pub reference: Vec<(i64, [f64; 3])>,
}

/// Unwrapped coordinate `d` of atom `i` (Domain::unmap of an orthogonal box).
fn unmapped(w: &World, i: usize, d: usize) -> f64 {
    let x = w.atoms.x[i][d];
    match &w.domain {
        Some(dom) => x + w.atoms.image[i][d] as f64 * dom.len(d),
        None => x,
    }
}

/// Group::mass: the sum of the group's masses in local order.
fn group_mass(w: &World, bit: u32) -> f64 {
    let a = &w.atoms;
    (0..a.len())
        .filter(|&i| a.mask[i] & bit != 0)
        .fold(0.0, |m, i| m + a.rmass[i])
}

/// Group::xcm: the mass-weighted mean of the unwrapped positions.
fn group_xcm(w: &World, bit: u32, masstotal: f64) -> [f64; 3] {
    let a = &w.atoms;
    let mut cm = [0.0; 3];
    for i in 0..a.len() {
        if a.mask[i] & bit != 0 {
            let m = a.rmass[i];
            for (d, c) in cm.iter_mut().enumerate() {
                *c += unmapped(w, i, d) * m;
            }
        }
    }
    if masstotal > 0.0 {
        cm.iter_mut().for_each(|c| *c /= masstotal);
    }
    cm
}

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    let illegal = |w| err_at(w, "Illegal compute msd command");
    let (mut com, mut average) = (false, false);
    let mut i = 0;
    while i < a.args.len() {
        let kw = &a.args[i];
        let v = a.args.get(i + 1).ok_or_else(|| illegal(kw))?;
        let yes = match v.text.as_str() {
            "yes" => true,
            "no" => false,
            _ => return Err(illegal(v)),
        };
        match kw.text.as_str() {
            "com" => com = yes,
            "average" => average = yes,
            _ => return Err(illegal(kw)),
        }
        i += 2;
    }
    let w = &engine.world;
    let bit = w
        .group_bit(&a.group_w.text)
        .ok_or_else(|| err_at(a.group_w, "Could not find compute group ID"))?;
    // defined again after read_restart: the references continue (com or not, they were
    // stored as computed)
    let id = a.cmd.arg(0, "compute ID")?;
    if let Some(saved) = engine.restart_msd.iter().find(|m| m.id == id.text) {
        return Ok(Box::new(Msd {
            com,
            average,
            reference: saved.reference.iter().copied().collect(),
            naverage: 0,
            nmsd: 0,
            masstotal: 0.0,
            last: [0.0; 4],
        }));
    }
    let mut reference = HashMap::new();
    let at = &w.atoms;
    for k in 0..at.len() {
        let r = if at.mask[k] & bit != 0 {
            std::array::from_fn(|d| unmapped(w, k, d))
        } else {
            [0.0; 3]
        };
        reference.insert(at.tag[k], r);
    }
    if com {
        let masstotal = group_mass(w, bit);
        let cm = group_xcm(w, bit, masstotal);
        for k in 0..at.len() {
            if at.mask[k] & bit != 0 {
                if let Some(r) = reference.get_mut(&at.tag[k]) {
                    for d in 0..3 {
                        r[d] -= cm[d];
                    }
                }
            }
        }
    }
    Ok(Box::new(Msd {
        com,
        average,
        reference,
        naverage: 0,
        nmsd: 0,
        masstotal: 0.0,
        last: [0.0; 4],
    }))
}

impl ComputeStyle for Msd {
    fn name(&self) -> &'static str {
        "msd"
    }
    fn vector_len(&self) -> usize {
        4
    }
    fn reads_only_atoms(&self) -> bool {
        true
    }
    fn vector(
        &self,
        engine: &mut Engine,
        at: Invocation,
        i: usize,
        _: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        // the whole vector is computed once per request (element 1 comes first): an
        // average reference takes one sample per compute_vector, as in LAMMPS
        if i == 1 {
            engine.msd_compute(at)?;
        }
        let c = engine.computes[at.idx].get::<Msd>();
        Ok(c.and_then(|m| m.last.get(i - 1).copied()))
    }
    compute_style_any!();
}

impl Engine {
    fn msd_mut(&mut self, idx: usize) -> Option<&mut Msd> {
        self.computes
            .get_mut(idx)?
            .style
            .as_any_mut()
            .downcast_mut::<Msd>()
    }

    /// The references of every compute msd, for write_restart.
    pub(crate) fn msd_restart_states(&self) -> Vec<MsdState> {
        self.computes
            .iter()
            .filter_map(|c| {
                let m = c.get::<Msd>()?;
                let mut reference: Vec<(i64, [f64; 3])> =
                    m.reference.iter().map(|(t, x)| (*t, *x)).collect();
                reference.sort_by_key(|e| e.0);
                Some(MsdState {
                    id: c.id.clone(),
                    reference,
                })
            })
            .collect()
    }

    /// ComputeMSD::init at each run: the group's atom count and mass.
    pub(crate) fn msd_init(&mut self) -> Result<(), Diagnostic> {
        for idx in 0..self.computes.len() {
            if self.computes[idx].get::<Msd>().is_none() {
                continue;
            }
            let bit = self.group_bit_of(&self.computes[idx].group.clone())?;
            let a = &self.world.atoms;
            let n = (0..a.len()).filter(|&i| a.mask[i] & bit != 0).count();
            let mass = group_mass(&self.world, bit);
            if let Some(m) = self.msd_mut(idx) {
                m.nmsd = n;
                m.masstotal = mass;
            }
        }
        Ok(())
    }

    /// An atom made after the compute (fix pour, deposit) takes its position as its
    /// reference (ComputeMSD::set_arrays). Called at the end of the step that made it:
    /// nothing moves an atom between its insertion and then.
    pub(crate) fn msd_new_atoms(&mut self) {
        for idx in 0..self.computes.len() {
            let w = &self.world;
            let Some(m) = self.computes[idx].style.as_any_mut().downcast_mut::<Msd>() else {
                continue;
            };
            for k in 0..w.atoms.len() {
                m.reference.entry(w.atoms.tag[k]).or_insert(w.atoms.x[k]);
            }
        }
    }

    /// ComputeMSD::compute_vector.
    fn msd_compute(&mut self, at: Invocation) -> Result<(), Diagnostic> {
        self.msd_new_atoms();
        let Some(mut m) = self.computes[at.idx].get::<Msd>().cloned() else {
            return Ok(());
        };
        let w = &self.world;
        let cm = if m.com {
            group_xcm(w, at.bit, m.masstotal)
        } else {
            [0.0; 3]
        };
        let navfac = if m.average {
            m.naverage += 1;
            1.0 / (m.naverage + 1) as f64
        } else {
            0.0
        };
        let nav = m.naverage as f64;
        let mut msd = [0.0; 4];
        let a = &w.atoms;
        if w.lammps.semantics().msd_count_fixed {
            let n = (0..a.len()).filter(|&i| a.mask[i] & at.bit != 0).count();
            if n != m.nmsd {
                return Err(Diagnostic::error(
                    "Number of atoms in compute msd group must not change.",
                ));
            }
        }
        for i in 0..a.len() {
            if a.mask[i] & at.bit == 0 {
                continue;
            }
            let x: [f64; 3] = std::array::from_fn(|d| unmapped(w, i, d) - cm[d]);
            let r = m.reference.entry(a.tag[i]).or_insert(a.x[i]);
            if m.average {
                for d in 0..3 {
                    r[d] = (r[d] * nav + x[d]) * navfac;
                }
            }
            let (dx, dy, dz) = (x[0] - r[0], x[1] - r[1], x[2] - r[2]);
            msd[0] += dx * dx;
            msd[1] += dy * dy;
            msd[2] += dz * dz;
            msd[3] += dx * dx + dy * dy + dz * dz;
        }
        if m.nmsd > 0 {
            let n = m.nmsd as f64;
            msd.iter_mut().for_each(|v| *v /= n);
        }
        m.last = msd;
        if let Some(slot) = self.msd_mut(at.idx) {
            *slot = m;
        }
        Ok(())
    }
}
