//! The velocity-Verlet driver in LAMMPS's stage order (`Verlet::setup`, `Verlet::run`,
//! LAMMPS 29 Sep 2021, single process): run init, the neighbour decision, exchange, sort,
//! borders and list build, the force computation and the fixes' hooks around it.
//!
//! `setup` is the run setup (init, cutoffs, the first build and forces), `step` one
//! timestep and the reneighbouring decision, `reneighbor` the stages of a rebuild
//! (insertion, exchange, sort, borders and list), `forces` the force computation.

mod box_change;
mod forces;
mod reneighbor;
mod setup;
mod step;

use super::comm::{Comm, MultiGhost, VRemap};
use super::history::SavedHistory;
use super::kernel::{HotModel, HotState};
use super::neighbor::{Bins, Collections, NeighList, NeighborError};
use super::particles::{ForceAccum, Particles};
use crate::engine::state::system::{Atoms, Domain};

/// Neighbour-list, ghost and force state that lives from one run setup to the next.
#[derive(Debug, Default)]
pub(super) struct RunState {
    pub(super) ready: bool,
    pub(super) newton: bool,
    pub(super) p: Particles,
    pub(super) comm: Comm,
    pub(super) bins: Option<Bins>,
    pub(super) list: NeighList,
    pub(super) hist: Vec<f64>,
    pub(super) touch: Vec<bool>,
    pub(super) acc: ForceAccum,
    pub(super) dnum: usize,
    pub(super) beyond_contact: bool,
    pub(super) rescale: bool,
    pub(super) use_history: bool,
    pub(super) ago: i64,
    pub(super) xhold: Vec<[f64; 3]>,
    /// LIGGGHTS's `atom->radvary_flag`: set at a run init with a fix adapt and never
    /// cleared; the neighbour check then also weighs each radius change since the build.
    pub(super) radvary: bool,
    /// The radii at the last build (kept while `radvary`).
    pub(super) rhold: Vec<f64>,
    pub(super) nextsort: i64,
    pub(super) sort_binsize: f64,
    pub(super) skin: f64,
    pub(super) cutneighmax: f64,
    /// Largest pair cutoff (LAMMPS `cutforce`).
    pub(super) cutforce: f64,
    /// Per type pair (pair cutoff + skin)², index i*(ntypes+1)+j (LAMMPS `cutneighsq`).
    pub(super) cutneighsq: Vec<f64>,
    /// Per type pair cutoff², same indexing (LAMMPS pair `cutsq`).
    pub(super) cutsq: Vec<f64>,
    pub(super) cutghost: f64,
    /// Smallest type-pair neighbour cutoff (LAMMPS `cutneighmin`; the log's multi
    /// bin size is half of it).
    pub(super) cutneighmin: f64,
    /// `neighbor ... multi`: the collections of this run.
    pub(super) collections: Option<Collections>,
    /// `comm_modify mode multi`: the per-collection ghost cutoffs.
    pub(super) multi_ghost: Option<MultiGhost>,
    pub(super) dt: f64,
    pub(super) freeze_bit: u32,
    pub(super) ncalls: u64,
    pub(super) ndanger: u64,
    pub(super) virial: [f64; 6],
    pub(super) vatom: Vec<[f64; 6]>,
    /// The specialised parallel contact kernel, when the pair model allows it.
    pub(super) hot_model: Option<HotModel>,
    pub(super) hot: HotState,
    /// Box lengths at the last run's init, before its shrink-wrap (the log's "bins =").
    pub(super) init_box_len: Option<[f64; 3]>,
    /// The 2-D kernel may leave out f_z and τ_x, τ_y (see [`Physics::enforce2d_first`]).
    pub(super) twod: bool,
    /// New IDs of the owned atoms from delete_atoms compress, until the next borders.
    /// LAMMPS saved the contact history at the end of the run (FixNeighHistory::post_run)
    /// as per-atom partner lists of old IDs, which stay with the atoms: the next setup
    /// finds them under the atoms' new IDs, naming partners by their old ones.
    pub(super) new_tags: Option<Vec<i64>>,
    /// The box of the last `borders` (the ghosts' periodic shifts).
    pub(super) borders_domain: Option<Domain>,
    /// The buffers of the last saved history, reused by the next save (allocating them
    /// at every reneighbouring left the heap with holes that stayed resident).
    pub(super) saved: SavedHistory,
}

impl RunState {
    /// `Neighbor::setup_bins`: standard bins, or multi bins when the run has collections.
    pub(super) fn make_bins(
        &self,
        domain: &Domain,
        dimension: usize,
        binsize_user: f64,
        newton: bool,
    ) -> Result<Bins, NeighborError> {
        match &self.collections {
            Some(c) => Bins::setup_multi(
                c.clone(),
                domain,
                dimension,
                self.cutneighmax,
                self.cutghost,
                binsize_user,
                newton,
            ),
            None => Bins::setup(
                domain,
                dimension,
                self.cutneighmax,
                self.cutghost,
                binsize_user,
                newton,
            ),
        }
    }
}

/// `Domain::pbc`: wrap owned atoms into periodic dimensions, updating image flags (and,
/// under `fix deform ... remap v`, the velocities of its group by the box-edge rate).
pub(crate) fn pbc(atoms: &mut Atoms, domain: &Domain, vremap: Option<&VRemap>) {
    for i in 0..atoms.len() {
        for d in 0..3 {
            if !domain.periodic(d) {
                continue;
            }
            let (lo, hi, period) = (domain.lo[d], domain.hi[d], domain.len(d));
            let remap = vremap.filter(|vr| atoms.mask[i] & vr.group_bit != 0);
            if atoms.x[i][d] < lo {
                atoms.x[i][d] += period;
                if let Some(vr) = remap {
                    vremap_velocity(&mut atoms.v[i], d, vr, 1.0);
                }
                atoms.image[i][d] -= 1;
            }
            if atoms.x[i][d] >= hi {
                atoms.x[i][d] -= period;
                atoms.x[i][d] = atoms.x[i][d].max(lo);
                if let Some(vr) = remap {
                    vremap_velocity(&mut atoms.v[i], d, vr, -1.0);
                }
                atoms.image[i][d] += 1;
            }
        }
    }
}

/// Domain::pbc's velocity change of a crossing in `d` (`sign` +1 for the lower face):
/// the tilt rates it also adds are zero on an orthogonal box, added as LAMMPS does.
fn vremap_velocity(v: &mut [f64; 3], d: usize, vr: &VRemap, sign: f64) {
    let add = |v: &mut f64, r: f64| {
        if sign > 0.0 {
            *v += r
        } else {
            *v -= r
        }
    };
    match d {
        0 => add(&mut v[0], vr.h_rate[0]),
        1 => {
            add(&mut v[0], 0.0);
            add(&mut v[1], vr.h_rate[1]);
        }
        _ => {
            add(&mut v[0], 0.0);
            add(&mut v[1], 0.0);
            add(&mut v[2], vr.h_rate[2]);
        }
    }
}
