//! The physics side of restart files (engine/restart.rs owns the file): fix states,
//! contact history and the neighbour state needed to continue a run bit for bit.
//!
//! Exact continuation: between two neighbour builds LAMMPS (and lmp-rs) never reorders
//! atoms, so the list of the last build is rebuilt from the positions it was built at
//! (`xhold`) and the atoms' current order; its slots then match the saved per-slot
//! history one to one, which a count and a hash of the (i, j) tag pairs confirm. With
//! the forces of the last step restored too, the first `run` after `read_restart` skips
//! the force computation of its setup and steps on exactly as the writer would have.
//! When anything differs (atoms changed since read_restart, other neighbour settings or
//! pair style), setup runs as usual and contact history is restored by atom tags, which
//! is what LAMMPS does.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::history::Partners;
use super::Physics;
use crate::diag::Diagnostic;
use crate::engine::state::system::{Atoms, Domain};
use crate::engine::state::world::World;

/// Run-time state of one fix (restored into a fix of the same ID and style defined
/// after read_restart, as LAMMPS's "Resetting global/peratom fix info").
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FixState {
    pub id: String,
    pub style: String,
    /// fix move / wall/gran wiggle and shear: the step their motion is timed from.
    #[serde(default)]
    pub time_origin: Option<i64>,
    /// fix move: unwrapped positions at creation, by atom tag, ascending tags.
    #[serde(default)]
    pub x0_by_tag: Vec<(i64, [f64; 3])>,
    /// wall/gran: per-atom contact history (`size` values per entry of `history_tags`).
    #[serde(default)]
    pub history: Vec<f64>,
    #[serde(default)]
    pub history_tags: Vec<i64>,
    /// Global outputs of the last step (setforce/freeze/aveforce vector, gravity scalar),
    /// so the first thermo line after a restart prints what the writer would have.
    #[serde(default)]
    pub values: Vec<f64>,
}

/// Neighbour list and pair contact history at the end of the last step.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NeighState {
    pub skin: f64,
    pub cutneighmax: f64,
    /// History values per contact.
    pub dnum: usize,
    /// Positions at the last build (local order).
    pub xhold: Vec<[f64; 3]>,
    /// Steps since the last build, and the next sort step.
    pub ago: i64,
    pub nextsort: i64,
    pub nslots: usize,
    /// FNV-1a over the (i tag, j tag) of every slot.
    pub slot_hash: u64,
    /// Per-slot history (`dnum` each) and the slots that touch.
    pub hist: Vec<f64>,
    pub touched: Vec<usize>,
    /// The same history by tags, (i tag, j tag, values), both directions, for a setup
    /// that has to rebuild the list from scratch.
    pub partners: Vec<(i64, i64, Vec<f64>)>,
}

/// Everything of [`Physics`] a restart carries.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhysicsState {
    pub fixes: Vec<FixState>,
    /// None when no run has set up the physics (no list, no history).
    pub neigh: Option<NeighState>,
    /// Global / per-atom virial of the last step, when that step tallied it.
    pub virial: Option<[f64; 6]>,
    pub vatom: Option<Vec<[f64; 6]>>,
}

/// A restart read and not yet used by a run setup.
#[derive(Clone, Debug)]
pub struct Pending {
    pub state: PhysicsState,
    /// The atoms as read (a changed atom means the exact continuation is off).
    pub atoms: Atoms,
    pub fixes_applied: bool,
}

/// What the restart did to a run setup.
pub(super) enum Resumed {
    /// No restart pending: an ordinary setup.
    None,
    /// List, history and forces restored: setup is complete.
    Exact,
    /// Setup must run; contact history from the restart, by tags.
    History(Option<(Partners, Vec<f64>)>),
}

fn fnv(h: &mut u64, v: i64) {
    for b in v.to_le_bytes() {
        *h ^= u64::from(b);
        *h = h.wrapping_mul(0x100_0000_01b3);
    }
}

fn atoms_equal(a: &Atoms, b: &Atoms) -> bool {
    fn bits3(v: &[[f64; 3]]) -> Vec<u64> {
        v.iter().flat_map(|x| x.map(f64::to_bits)).collect()
    }
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    a.tag == b.tag
        && a.type_ == b.type_
        && a.mask == b.mask
        && a.image == b.image
        && bits3(&a.x) == bits3(&b.x)
        && bits3(&a.v) == bits3(&b.v)
        && bits3(&a.omega) == bits3(&b.omega)
        && bits3(&a.f) == bits3(&b.f)
        && bits3(&a.torque) == bits3(&b.torque)
        && bits(&a.radius) == bits(&b.radius)
        && bits(&a.rmass) == bits(&b.rmass)
}

impl Physics {
    fn slot_hash(&self) -> u64 {
        let rs = &self.run;
        let mut h = 0xcbf2_9ce4_8422_2325u64;
        for i in 0..rs.p.nlocal {
            for slot in rs.list.first[i]..rs.list.first[i + 1] {
                fnv(&mut h, rs.p.tag[i]);
                fnv(&mut h, rs.p.tag[rs.list.j[slot] as usize]);
            }
        }
        h
    }

    /// The state to write into a restart file. `virial_valid` / `vatom_valid`: the last
    /// step tallied them.
    pub fn restart_state(&self, virial_valid: bool, vatom_valid: bool) -> PhysicsState {
        let fixes = self.fixes.iter().map(fix_state).collect();
        let rs = &self.run;
        let neigh = (rs.ready && rs.list.first.len() == rs.p.nlocal + 1).then(|| {
            let partners = self.save_history();
            let mut flat: Vec<(i64, i64, Vec<f64>)> = Vec::new();
            for itag in partners.keys() {
                for (jtag, code) in partners.get(itag).to_vec() {
                    let mut v = vec![0.0; rs.dnum];
                    super::history::decode_values(&rs.hist, code, rs.rescale, &mut v);
                    flat.push((itag, jtag, v));
                }
            }
            NeighState {
                skin: rs.skin,
                cutneighmax: rs.cutneighmax,
                dnum: rs.dnum,
                xhold: rs.xhold.clone(),
                ago: rs.ago,
                nextsort: rs.nextsort,
                nslots: rs.list.j.len(),
                slot_hash: self.slot_hash(),
                hist: rs.hist.clone(),
                touched: (0..rs.touch.len()).filter(|&s| rs.touch[s]).collect(),
                partners: flat,
            }
        });
        PhysicsState {
            fixes,
            neigh,
            virial: virial_valid.then(|| self.virial_global()),
            vatom: vatom_valid.then(|| self.run.vatom.clone()),
        }
    }

    /// read_restart: the next run setup continues from `state` (atoms as read).
    pub fn set_restart(&mut self, state: PhysicsState, atoms: &Atoms) {
        self.resume = Some(Box::new(Pending {
            state,
            atoms: atoms.clone(),
            fixes_applied: false,
        }));
        self.run.ready = false;
    }

    /// Whether a read restart still waits for its run.
    pub fn restart_pending(&self) -> bool {
        self.resume.is_some()
    }

    /// Copy the saved fix states into the fixes defined since read_restart (same ID and
    /// style). Returns LAMMPS-style notes, one per restored fix. Call before setup.
    pub fn apply_restart_fixes(&mut self) -> Vec<String> {
        let Some(p) = self.resume.as_mut() else {
            return Vec::new();
        };
        if p.fixes_applied {
            return Vec::new();
        }
        p.fixes_applied = true;
        let mut notes = Vec::new();
        for s in &p.state.fixes {
            if let Some(f) = self
                .fixes
                .iter_mut()
                .find(|f| f.id == s.id && f.style == s.style)
            {
                load_fix_state(f, s);
                notes.push(format!(
                    "Resetting fix info from restart file:\n  fix style: {}, fix ID: {}",
                    s.style, s.id
                ));
            }
        }
        notes
    }

    /// Called by setup after the init: continue exactly when possible.
    pub(super) fn resume_setup(
        &mut self,
        world: &mut World,
        domain: &Domain,
        flags: super::ForceFlags,
    ) -> Result<Resumed, Diagnostic> {
        let Some(pending) = self.resume.take() else {
            return Ok(Resumed::None);
        };
        let Some(ns) = &pending.state.neigh else {
            return Ok(Resumed::History(None));
        };
        let by_tags = || {
            let mut partners: Partners = HashMap::new();
            let mut values = Vec::new();
            for (i, j, v) in &ns.partners {
                partners.entry(*i).or_default().push((*j, values.len()));
                values.extend_from_slice(v);
            }
            Resumed::History(Some((partners, values)))
        };
        let rs = &self.run;
        let same = atoms_equal(&pending.atoms, &world.atoms)
            && ns.dnum == rs.dnum
            && ns.skin.to_bits() == rs.skin.to_bits()
            && ns.cutneighmax.to_bits() == rs.cutneighmax.to_bits()
            && ns.xhold.len() == world.atoms.len()
            && ns.hist.len() == ns.nslots * ns.dnum;
        if !same {
            return Ok(by_tags());
        }
        let bins = self
            .run
            .make_bins(
                domain,
                world.dimension,
                self.neigh.binsize_user,
                world.newton_pair,
            )
            .map_err(Diagnostic::from)?;
        self.run.bins = Some(bins);
        self.run.sort_binsize = if world.sort_every > 0 {
            if world.sort_binsize > 0.0 {
                world.sort_binsize
            } else {
                0.5 * self.run.cutneighmax
            }
        } else {
            0.0
        };
        // rebuild the last build's list where it was built
        let now = std::mem::replace(&mut world.atoms.x, ns.xhold.clone());
        let built = self.borders_and_build(world, domain);
        world.atoms.x = now;
        built?;
        if self.run.list.j.len() != ns.nslots || self.slot_hash() != ns.slot_hash {
            return Ok(by_tags());
        }
        let rs = &mut self.run;
        rs.hist.clone_from(&ns.hist);
        rs.touch.clear();
        rs.touch.resize(ns.nslots, false);
        for &s in &ns.touched {
            if let Some(t) = rs.touch.get_mut(s) {
                *t = true;
            }
        }
        rs.p.load_local(&world.atoms);
        rs.comm.forward(&mut rs.p);
        rs.ago = ns.ago;
        rs.nextsort = ns.nextsort;
        rs.ncalls = 0;
        rs.newton = world.newton_pair;
        if let Some(v) = pending.state.virial {
            rs.virial = v;
        }
        if let Some(v) = &pending.state.vatom {
            rs.vatom.clone_from(v);
        }
        let st = &pending.state;
        if (flags.virial_global && st.virial.is_none()) || (flags.virial_atom && st.vatom.is_none())
        {
            self.resume_virial(world, flags);
        }
        Ok(Resumed::Exact)
    }

    /// After an exact resume: when the setup output needs a virial the writer did not
    /// tally, compute one without touching forces or history.
    fn resume_virial(&mut self, world: &mut World, flags: super::ForceFlags) {
        let (f, t) = (world.atoms.f.clone(), world.atoms.torque.clone());
        let (h, touch) = (self.run.hist.clone(), self.run.touch.clone());
        self.compute_forces(world, flags, false);
        world.atoms.f = f;
        world.atoms.torque = t;
        self.run.hist = h;
        self.run.touch = touch;
    }
}

fn fix_state(f: &super::Fix) -> FixState {
    let mut s = FixState {
        id: f.id.clone(),
        style: f.style.clone(),
        ..FixState::default()
    };
    f.imp.save_restart(&mut s);
    s
}

fn load_fix_state(f: &mut super::Fix, s: &FixState) {
    f.imp.load_restart(s);
}
