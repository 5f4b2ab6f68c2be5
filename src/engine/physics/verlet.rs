//! The velocity-Verlet driver in LAMMPS's stage order (`Verlet::setup`, `Verlet::run`,
//! LAMMPS 29 Sep 2021, single process): run init, the neighbour decision, exchange, sort,
//! borders and list build, the force computation and the fixes' hooks around it.

use rayon::prelude::*;

use super::comm::Comm;
use super::fix::{self, Fix, FixKind};
use super::history::{PartnerTable, SavedHistory};
use super::kernel::{HotModel, HotState};
use super::neighbor::{self, Bins, NeighList};
use super::pair::granular::ComputeCtx;
use super::pair::liggghts_props;
use super::particles::{ForceAccum, Particles};
use super::{parallel, restart, ForceFlags, PairStyle, Physics};
use crate::diag::Diagnostic;
use crate::engine::state::system::{Atoms, Domain};
use crate::engine::state::world::World;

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

/// What a run's init computed, stored into [`RunState`] once the previous run's contact
/// history has been saved.
struct RunInit {
    skin: f64,
    freeze_bit: u32,
    cutneighmax: f64,
    cutforce: f64,
    cutneighsq: Vec<f64>,
    cutsq: Vec<f64>,
    dnum: usize,
    beyond: bool,
    rescale: bool,
    use_history: bool,
    hot_model: Option<HotModel>,
    cutghost: f64,
}

impl RunState {
    fn store_init(&mut self, init: RunInit, dt: f64) {
        self.dnum = init.dnum;
        self.beyond_contact = init.beyond;
        self.rescale = init.rescale;
        self.use_history = init.use_history;
        self.skin = init.skin;
        self.cutneighmax = init.cutneighmax;
        self.cutforce = init.cutforce;
        self.cutneighsq = init.cutneighsq;
        self.cutsq = init.cutsq;
        self.cutghost = init.cutghost;
        self.dt = dt;
        self.freeze_bit = init.freeze_bit;
        self.ncalls = 0;
        self.ndanger = 0;
        self.hot_model = init.hot_model;
    }
}

/// `Domain::pbc`: wrap owned atoms into periodic dimensions, updating image flags.
pub(crate) fn pbc(atoms: &mut Atoms, domain: &Domain) {
    for i in 0..atoms.len() {
        for d in 0..3 {
            if !domain.periodic(d) {
                continue;
            }
            let (lo, hi, period) = (domain.lo[d], domain.hi[d], domain.len(d));
            if atoms.x[i][d] < lo {
                atoms.x[i][d] += period;
                atoms.image[i][d] -= 1;
            }
            if atoms.x[i][d] >= hi {
                atoms.x[i][d] -= period;
                atoms.x[i][d] = atoms.x[i][d].max(lo);
                atoms.image[i][d] += 1;
            }
        }
    }
}

impl Physics {
    /// Pair init: history layout and the neighbour cutoff (LAMMPS `Pair::init` +
    /// `Neighbor::init`): cutneighmax = max over type pairs of sqrt(cutsq) + skin.
    pub(super) fn init_pair(
        pair: &mut PairStyle,
        props: &liggghts_props::Props,
        world: &World,
        fixes: &[Fix],
        freeze_bit: u32,
        skin: f64,
    ) -> Result<(f64, f64, Vec<f64>, Vec<f64>), Diagnostic> {
        let n = world.ntypes;
        let mut dyn_ = vec![0.0f64; n + 1];
        let mut frz = vec![0.0f64; n + 1];
        // future particles of the first fix pour count as dynamic (pair init_style)
        if let Some(p) = fixes.iter().find_map(|f| match &f.kind {
            FixKind::Pour(p) => Some(p),
            _ => None,
        }) {
            for (t, r) in dyn_.iter_mut().enumerate().skip(1) {
                *r = p.radius_of_type(t);
            }
        }
        let a = &world.atoms;
        for i in 0..a.len() {
            let t = a.type_[i];
            if t > n {
                continue;
            }
            if a.mask[i] & freeze_bit != 0 {
                frz[t] = frz[t].max(a.radius[i]);
            } else {
                dyn_[t] = dyn_[t].max(a.radius[i]);
            }
        }
        let cutsq = match pair {
            PairStyle::Granular(p) => p.init(&dyn_, &frz)?,
            PairStyle::Classic(p) => p.init(&dyn_, &frz)?,
            PairStyle::Liggghts(p) => {
                p.resolve(props, world)?;
                p.init(&dyn_, &frz)?
            }
        };
        let mut cutforce: f64 = 0.0;
        for c in &cutsq {
            cutforce = cutforce.max(c.sqrt());
        }
        let mut cutneighmax: f64 = 0.0;
        let mut cutneighsq = vec![0.0; (n + 1) * (n + 1)];
        for i in 1..=n {
            for j in 1..=n {
                let cutoff = cutsq[i * (n + 1) + j].sqrt();
                let cut = if cutoff > 0.0 { cutoff + skin } else { 0.0 };
                cutneighsq[i * (n + 1) + j] = cut * cut;
                cutneighmax = cutneighmax.max(cut);
            }
        }
        Ok((cutneighmax, cutforce, cutneighsq, cutsq))
    }

    pub(super) fn freeze_bit(&self) -> u32 {
        self.fixes
            .iter()
            .find(|f| matches!(f.kind, FixKind::Freeze { .. }))
            .map(|f| f.group_bit)
            .unwrap_or(0)
    }

    /// [`Physics::setup`] with the variables the fixes' `v_` arguments name.
    pub fn setup_with(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        vars: &mut dyn fix::FixVars,
    ) -> Result<(), Diagnostic> {
        let Some(domain) = world.domain.clone() else {
            return Err(Diagnostic::error(
                "Run command before simulation box is defined",
            ));
        };
        let init = self.run_init(world)?;

        // --- setup_pre_exchange: fix pour schedules its insertion, the contact history
        // of the previous run is saved ---
        for f in &mut self.fixes {
            if let FixKind::Pour(p) = &mut f.kind {
                p.setup_pre_exchange(world.ntimestep);
            }
        }
        let partners = if self.run.ready
            && self.run.use_history
            && init.use_history
            && self.run.dnum == init.dnum
        {
            Some(self.take_history())
        } else {
            None
        };
        let rescale = init.rescale;
        self.run.store_init(init, world.dt);
        // read_restart: continue exactly, or restore contact history by tags (restart.rs)
        let partners = match self.resume_setup(world, &domain, flags)? {
            restart::Resumed::Exact => {
                self.run.ready = true;
                return Ok(());
            }
            restart::Resumed::History(p) => p.map(|(mut m, v)| {
                for e in m.values_mut().flatten() {
                    e.1 <<= 1;
                }
                SavedHistory {
                    table: PartnerTable::from_map(&m),
                    values: v,
                    rescale,
                }
            }),
            restart::Resumed::None => partners,
        };
        self.setup_neighbors(world, domain, partners)?;

        // --- forces with history frozen ---
        self.compute_forces(world, flags, false);
        vars.post_integrate(world, true)
            .map_err(Diagnostic::error)?;
        for f in &mut self.fixes {
            if f.post_force_in_setup() {
                if f.has_vars() {
                    f.update_vars(world, vars, false)?;
                }
                f.post_force(&mut world.atoms, world.ntimestep, true)?;
            }
        }
        self.run.ready = true;
        Ok(())
    }

    /// The init part of a run setup (`lmp->init()`): pair init (cutoffs, history
    /// layout), the kernel choice, the fixes' init.
    fn run_init(&mut self, world: &World) -> Result<RunInit, Diagnostic> {
        let skin = self.skin(world);
        let freeze_bit = self.freeze_bit();
        let mut cutneighmax = 0.0;
        let mut cutforce = 0.0;
        let mut cutneighsq = Vec::new();
        let mut cutsq = Vec::new();
        let (mut dnum, mut beyond, mut rescale, mut use_history) = (0, false, false, false);
        if let Some(pair) = &mut self.pair {
            if !world.comm_vel {
                return Err(
                    Diagnostic::error("Pair granular requires ghost atoms store velocity")
                        .with_help("add `comm_modify vel yes` before the run"),
                );
            }
            (cutneighmax, cutforce, cutneighsq, cutsq) = Self::init_pair(
                pair,
                &self.liggghts_props,
                world,
                &self.fixes,
                freeze_bit,
                skin,
            )?;
            (dnum, beyond, rescale) = pair.layout();
            use_history = dnum > 0 || beyond;
        }
        let hot_model = match &self.pair {
            // The kernels follow 2021's operation order: other releases take the general
            // law (issue #16; their speed is a later step).
            Some(PairStyle::Granular(p))
                if std::env::var_os("LMP_RS_GENERIC_KERNEL").is_none()
                    && p.sem.fast_kernel_exact() =>
            {
                HotModel::detect(p)
            }
            _ => None,
        };
        for f in &mut self.fixes {
            if let FixKind::LiggghtsWall(w) = &mut f.kind {
                w.resolve(&self.liggghts_props, world)?;
            }
            f.init(world)?;
        }
        for f in &mut self.fixes {
            if let FixKind::Pour(p) = &mut f.kind {
                p.first_init(world.dt, world.ntimestep);
            }
        }
        for f in &self.fixes {
            if let FixKind::Pour(p) = &f.kind {
                p.init(world, &self.fixes)?;
            }
        }
        let cutghost = cutneighmax.max(world.comm_cutoff);
        Ok(RunInit {
            skin,
            freeze_bit,
            cutneighmax,
            cutforce,
            cutneighsq,
            cutsq,
            dnum,
            beyond,
            rescale,
            use_history,
            hot_model,
            cutghost,
        })
    }

    /// The neighbour part of a run setup: wrap and shrink-wrap the box, bin, exchange,
    /// sort, borders and the list build, the saved contact history restored.
    fn setup_neighbors(
        &mut self,
        world: &mut World,
        domain: Domain,
        partners: Option<SavedHistory>,
    ) -> Result<(), Diagnostic> {
        let rs = &mut self.run;
        let (cutneighmax, cutghost) = (rs.cutneighmax, rs.cutghost);
        pbc(&mut world.atoms, &domain);
        // Neighbor::init reports bins of the box before Verlet::setup shrink-wraps it
        rs.init_box_len = Some([domain.len(0), domain.len(1), domain.len(2)]);
        world.reset_box().map_err(Diagnostic::error)?;
        let domain = world.domain.clone().unwrap_or(domain);
        rs.bins = Some(
            Bins::setup(
                &domain,
                world.dimension,
                cutneighmax,
                cutghost,
                self.neigh.binsize_user,
                world.newton_pair,
            )
            .map_err(Diagnostic::error)?,
        );
        self.exchange(world, &domain)?;
        // Atom::setup: sort bins from the current cutoff.
        self.run.sort_binsize = if world.sort_every > 0 {
            if world.sort_binsize > 0.0 {
                world.sort_binsize
            } else {
                0.5 * cutneighmax
            }
        } else {
            0.0
        };
        if world.sort_every > 0 && self.run.sort_binsize > 0.0 {
            self.sort(world, &domain);
        }
        self.borders_and_build(world, &domain)?;
        self.restore_history(partners.as_ref());
        self.keep_history(partners);
        self.run.ncalls = 0;
        // LMP_RS_KERNEL_3D: keep the 3-D kernel (tests compare the two).
        self.run.twod =
            self.enforce2d_first(world) && std::env::var_os("LMP_RS_KERNEL_3D").is_none();
        Ok(())
    }

    /// [`Physics::step`] with the variables the fixes' `v_` arguments name (such steps
    /// run serially: the evaluator stays on this thread).
    pub fn step_with(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        vars: &mut dyn fix::FixVars,
    ) -> Result<(), Diagnostic> {
        let par =
            rayon::current_num_threads() > 1 && world.atoms.len() >= parallel::par_min_atoms();
        let pool_thread = rayon::current_thread_index().is_some();
        if self.fixes.iter().any(Fix::has_vars) || vars.post_integrate_due(world.ntimestep + 1) {
            // Variables are evaluated on this thread: parallel loops only if it is a
            // worker itself (the command-line pool makes the main thread worker 0).
            return parallel::with_parallel(par && pool_thread, || {
                self.step_in_pool(world, flags, vars)
            });
        }
        // The step's parallel loops run on rayon's pool, only with several threads and
        // enough atoms. From a thread outside the pool the step is handed to a worker
        // (one cross-thread hand-off per step).
        if par && !pool_thread {
            return rayon::scope(|_| {
                parallel::with_parallel(true, || self.step_in_pool(world, flags, &mut fix::NoVars))
            });
        }
        parallel::with_parallel(par, || self.step_in_pool(world, flags, vars))
    }

    pub(super) fn step_in_pool(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        vars: &mut dyn fix::FixVars,
    ) -> Result<(), Diagnostic> {
        // A run without setup after the atom count changed would index stale lists.
        if !self.run.ready || world.atoms.len() != self.run.xhold.len() {
            self.setup_with(world, flags, vars)?;
        }
        let Some(domain) = world.domain.clone() else {
            return Err(Diagnostic::error(
                "Run command before simulation box is defined",
            ));
        };
        world.ntimestep += 1;
        let dt = self.run.dt;
        let ftm2v = world.units.ftm2v;
        let ntimestep = world.ntimestep;
        for f in &mut self.fixes {
            if f.has_vars() {
                f.update_vars(world, vars, true)?;
            }
            f.initial_integrate(&mut world.atoms, ntimestep, dt, ftm2v, Some(&domain));
        }
        if vars.post_integrate_due(ntimestep) {
            vars.post_integrate(world, false)
                .map_err(Diagnostic::error)?;
        }
        if self.decide(world) {
            let partners = if self.run.use_history {
                Some(self.take_history())
            } else {
                None
            };
            self.pre_exchange(world, &domain);
            pbc(&mut world.atoms, &domain);
            let domain = self.shrink_wrap(world, domain)?;
            self.exchange(world, &domain)?;
            if world.sort_every > 0 && self.run.sort_binsize > 0.0 && ntimestep >= self.run.nextsort
            {
                self.sort(world, &domain);
            }
            self.borders_and_build(world, &domain)?;
            self.restore_history(partners.as_ref());
            self.keep_history(partners);
            self.run.ready = true;
        } else {
            if self.run.p.load_step(&world.atoms) {
                self.run.comm.forward(&mut self.run.p);
            } else {
                self.run.comm.forward_moving(&mut self.run.p);
            }
        }
        self.compute_forces(world, flags, true);
        // After the 2-D kernel, the first enforce2d (only integrators before it) is a
        // no-op (HotState::used_2d): skipped.
        let mut skip2d = self.run.hot_model.is_some() && self.run.hot.used_2d();
        for f in &mut self.fixes {
            if skip2d && matches!(f.kind, FixKind::Enforce2d) && !f.has_vars() {
                skip2d = false;
                continue;
            }
            skip2d &= matches!(
                f.kind,
                FixKind::Nve | FixKind::NveSphere { .. } | FixKind::Move { .. }
            );
            if f.has_vars() {
                f.update_vars(world, vars, false)?;
            }
            f.post_force(&mut world.atoms, ntimestep, false)?;
        }
        for f in &mut self.fixes {
            f.final_integrate(&mut world.atoms, dt, ftm2v);
        }
        Ok(())
    }

    /// Verlet's `if (domain->box_change)` at a reneighbouring: shrink-wrap the box to the
    /// atoms and re-bin for it (`reset_box`, `neighbor->setup_bins`); returns the new box.
    pub(super) fn shrink_wrap(
        &mut self,
        world: &mut World,
        domain: Domain,
    ) -> Result<Domain, Diagnostic> {
        if !domain.shrink_wrapped() {
            return Ok(domain);
        }
        world.reset_box().map_err(Diagnostic::error)?;
        let domain = world.domain.clone().unwrap_or(domain);
        let rs = &mut self.run;
        rs.bins = Some(
            Bins::setup(
                &domain,
                world.dimension,
                rs.cutneighmax,
                rs.cutghost,
                self.neigh.binsize_user,
                world.newton_pair,
            )
            .map_err(Diagnostic::error)?,
        );
        Ok(domain)
    }

    /// `Modify::pre_exchange`: fix pour inserts, in fix order; the other fixes grow
    /// their per-atom data for the new atoms.
    pub(super) fn pre_exchange(&mut self, world: &mut World, domain: &Domain) {
        let n0 = world.atoms.len();
        for f in &mut self.fixes {
            if let FixKind::Pour(p) = &mut f.kind {
                let ins = p.pre_exchange(
                    &mut world.atoms,
                    domain,
                    world.dimension,
                    world.ntimestep,
                    world.dt,
                    f.group_bit,
                );
                self.inserted.atoms += ins.atoms;
                self.inserted.messages.extend(ins.messages);
            }
        }
        if world.atoms.len() != n0 {
            for f in &mut self.fixes {
                f.atoms_added(&world.atoms);
            }
        }
    }

    /// Whether, after the pair forces, the first fix to touch forces is `fix enforce2d`
    /// over every atom, in a 2-D run: it overwrites f_z, τ_x and τ_y with +0 before
    /// anything reads them, so a kernel may store +0 there instead of computing them.
    /// Fixes that only integrate (nve, nve/sphere, move) come before forces are read;
    /// any other fix before it disables this.
    pub(super) fn enforce2d_first(&self, world: &World) -> bool {
        if world.dimension != 2 {
            return false;
        }
        for f in &self.fixes {
            match f.kind {
                FixKind::Nve | FixKind::NveSphere { .. } | FixKind::Move { .. } => {}
                FixKind::Enforce2d => {
                    return world.atoms.mask.iter().all(|&m| m & f.group_bit != 0);
                }
                _ => return false,
            }
        }
        false
    }

    /// `Neighbor::decide` + `check_distance`.
    pub(super) fn decide(&mut self, world: &World) -> bool {
        // a fix that inserts atoms forces the rebuild (before `ago` advances)
        let n = world.ntimestep;
        if self.fixes.iter().any(|f| match &f.kind {
            FixKind::Pour(p) => p.next_reneighbor == n,
            // its next_reneighbor is the next multiple of nevery after the setup step
            FixKind::Balance { nevery } => *nevery > 0 && n % nevery == 0,
            _ => false,
        }) {
            return true;
        }
        let rs = &mut self.run;
        rs.ago += 1;
        let (every, delay) = (self.neigh.every, self.neigh.delay);
        if rs.ago >= delay && rs.ago % every == 0 {
            if self.neigh.once {
                return false;
            }
            if !self.neigh.check {
                return true;
            }
            let triggersq = 0.25 * rs.skin * rs.skin;
            let moved = |(x, h): (&[f64; 3], &[f64; 3])| {
                let dx = x[0] - h[0];
                let dy = x[1] - h[1];
                let dz = x[2] - h[2];
                dx * dx + dy * dy + dz * dz > triggersq
            };
            // Parallel over atoms (an OR is the same for any split).
            let flag = world.atoms.x.len() != rs.xhold.len()
                || if parallel::in_pool() {
                    world
                        .atoms
                        .x
                        .par_iter()
                        .zip(rs.xhold.par_iter())
                        .with_min_len(4096)
                        .any(moved)
                } else {
                    world.atoms.x.iter().zip(rs.xhold.iter()).any(moved)
                };
            if flag && rs.ago == every.max(delay) {
                rs.ndanger += 1;
            }
            flag
        } else {
            false
        }
    }

    /// `comm->exchange` on one process: atoms outside a non-periodic face are deleted
    /// (the last atom fills the hole, as in LAMMPS). Like LAMMPS this is silent; the
    /// thermo output's lost-atom check (`thermo_modify lost`) decides what to do.
    pub(super) fn exchange(
        &mut self,
        world: &mut World,
        domain: &Domain,
    ) -> Result<(), Diagnostic> {
        let n = world.atoms.len();
        let mut idx: Vec<usize> = (0..n).collect();
        let mut nlocal = n;
        for dim in 0..world.dimension {
            let (lo, hi) = (domain.lo[dim], domain.hi[dim]);
            let mut i = 0;
            while i < nlocal {
                let c = world.atoms.x[idx[i]][dim];
                if c < lo || c >= hi {
                    idx[i] = idx[nlocal - 1];
                    nlocal -= 1;
                } else {
                    i += 1;
                }
            }
        }
        if nlocal != n {
            idx.truncate(nlocal);
            world.atoms.permute(&idx);
            for f in &mut self.fixes {
                f.permute(&idx);
            }
        }
        Ok(())
    }

    /// `Atom::sort`.
    pub(super) fn sort(&mut self, world: &mut World, domain: &Domain) {
        let every = world.sort_every;
        self.run.nextsort = (world.ntimestep / every) * every + every;
        if let Some(perm) =
            neighbor::sort_permutation(&world.atoms, domain, world.dimension, self.run.sort_binsize)
        {
            world.atoms.permute(&perm);
            for f in &mut self.fixes {
                f.permute(&perm);
            }
        }
    }

    pub(super) fn borders_and_build(
        &mut self,
        world: &World,
        domain: &Domain,
    ) -> Result<(), Diagnostic> {
        let rs = &mut self.run;
        rs.p.load_local(&world.atoms);
        rs.new_tags = None;
        rs.borders_domain = None;
        rs.comm
            .borders(&mut rs.p, domain, world.dimension, rs.cutghost)
            .map_err(Diagnostic::error)?;
        rs.borders_domain = Some(domain.clone());
        rs.ago = 0;
        rs.ncalls += 1;
        rs.hot.invalidate();
        rs.xhold.clear();
        rs.xhold.extend_from_slice(&world.atoms.x);
        if let Some(bins) = &mut rs.bins {
            bins.build(&rs.p, rs.skin, self.neigh.one, &mut rs.list)
                .map_err(Diagnostic::error)?;
        }
        Ok(())
    }

    pub(super) fn compute_forces(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        history_update: bool,
    ) {
        let newton = world.newton_pair;
        let rs = &mut self.run;
        rs.newton = newton;
        let nall = rs.p.nall();
        let nlocal = rs.p.nlocal;
        // One buffer each for the atoms' f and τ and the evaluation's (owned + ghost):
        // the atoms' are handed over here (their values are recomputed from scratch)
        // and come back below; the per-atom virial likewise reuses the last one's.
        let handed = world.atoms.f.len() == nlocal && world.atoms.torque.len() == nlocal;
        if handed {
            rs.acc.f = std::mem::take(&mut world.atoms.f);
            rs.acc.torque = std::mem::take(&mut world.atoms.torque);
        }
        if flags.virial_atom {
            rs.acc.vatom = std::mem::take(&mut rs.vatom);
        } else {
            // only the step that tallied it reads it (compute stress/atom, restart)
            rs.vatom = Vec::new();
        }
        let overwrite = matches!(self.pair, Some(PairStyle::Granular(_))) && rs.hot_model.is_some();
        if overwrite {
            rs.acc.prepare(nall, flags.virial_global, flags.virial_atom);
        } else {
            rs.acc.clear(nall, flags.virial_global, flags.virial_atom);
        }
        match &self.pair {
            Some(PairStyle::Granular(_)) if rs.hot_model.is_some() => {
                if let Some(model) = &rs.hot_model {
                    rs.hot.compute(
                        model,
                        &rs.p,
                        &rs.list,
                        &mut rs.hist,
                        &mut rs.touch,
                        rs.dt,
                        history_update,
                        newton,
                        rs.freeze_bit,
                        rs.twod,
                        &mut rs.acc,
                    );
                }
            }
            Some(PairStyle::Granular(pair)) => {
                let ctx = ComputeCtx {
                    dt: rs.dt,
                    history_update,
                    newton_pair: newton,
                    freeze_group_bit: rs.freeze_bit,
                };
                pair.compute(
                    &rs.p,
                    &rs.list,
                    &mut rs.hist,
                    &mut rs.touch,
                    &ctx,
                    &mut rs.acc,
                );
            }
            Some(PairStyle::Classic(pair)) if pair.uses_fdotr(newton) && rs.acc.virial_global => {
                // gran/hooke with newton on: LAMMPS sums the global virial as F·r over
                // owned + ghost atoms after the pair loop, not pair by pair.
                rs.acc.virial_global = false;
                pair.compute(
                    &rs.p,
                    &rs.list,
                    &mut rs.hist,
                    &mut rs.touch,
                    rs.dt,
                    history_update,
                    newton,
                    rs.freeze_bit,
                    &mut rs.acc,
                );
                rs.acc.virial_global = true;
                rs.acc.virial_fdotr(&rs.p);
            }
            Some(PairStyle::Classic(pair)) => pair.compute(
                &rs.p,
                &rs.list,
                &mut rs.hist,
                &mut rs.touch,
                rs.dt,
                history_update,
                newton,
                rs.freeze_bit,
                &mut rs.acc,
            ),
            Some(PairStyle::Liggghts(pair)) => pair.compute(
                &rs.p,
                &rs.list,
                &mut rs.hist,
                &mut rs.touch,
                rs.dt,
                history_update,
                newton,
                rs.freeze_bit,
                &mut rs.acc,
            ),
            None => {}
        }
        if newton {
            rs.comm.reverse(&mut rs.acc);
        }
        let atoms: &mut Atoms = &mut world.atoms;
        if handed {
            atoms.f = std::mem::take(&mut rs.acc.f);
            atoms.torque = std::mem::take(&mut rs.acc.torque);
            atoms.f.truncate(nlocal);
            atoms.torque.truncate(nlocal);
        } else {
            parallel::copy_par(&mut atoms.f[..nlocal], &rs.acc.f[..nlocal]);
            parallel::copy_par(&mut atoms.torque[..nlocal], &rs.acc.torque[..nlocal]);
        }
        if flags.virial_global {
            rs.virial = rs.acc.virial;
        }
        if flags.virial_atom {
            if newton {
                rs.comm.reverse_vatom(&mut rs.acc.vatom);
            }
            rs.vatom = std::mem::take(&mut rs.acc.vatom);
            rs.vatom.truncate(nlocal);
        }
    }
}
