//! The run setup (`lmp->init()` + `Verlet::setup`): pair and fix init, the kernel
//! choice, the first neighbour build with the saved contact history restored, and the
//! forces with history frozen.

use super::pbc;
use super::RunState;
use crate::diag::Diagnostic;
use crate::engine::physics::comm::MultiGhost;
use crate::engine::physics::fix::deposit::Deposit;
use crate::engine::physics::fix::mesh_surface::MeshSurface;
use crate::engine::physics::fix::pour::Pour;
use crate::engine::physics::fix::{self, Fix, Freeze};
use crate::engine::physics::history::{PartnerTable, SavedHistory};
use crate::engine::physics::kernel::HotModel;
use crate::engine::physics::neighbor::{CollectionSpec, Collections};
use crate::engine::physics::pair::liggghts::{LiggghtsWall, MeshWall};
use crate::engine::physics::pair::{liggghts_props, PairInit};
use crate::engine::physics::{restart, ForceFlags, PairStyle, Physics};
use crate::engine::state::system::Domain;
use crate::engine::state::world::World;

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
    cutneighmin: f64,
    collections: Option<Collections>,
    multi_ghost: Option<MultiGhost>,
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
        self.cutneighmin = init.cutneighmin;
        self.collections = init.collections;
        self.multi_ghost = init.multi_ghost;
        self.dt = dt;
        self.freeze_bit = init.freeze_bit;
        self.ncalls = 0;
        self.ndanger = 0;
        self.hot_model = init.hot_model;
    }
}

impl Physics {
    /// Pair init: history layout and the neighbour cutoff (LAMMPS `Pair::init` +
    /// `Neighbor::init`): cutneighmax = max over type pairs of sqrt(cutsq) + skin.
    pub(in crate::engine::physics) fn init_pair(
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
        if let Some(p) = fixes.iter().find_map(|f| f.get::<Pour>()) {
            for (t, r) in dyn_.iter_mut().enumerate().skip(1) {
                *r = p.radius_of_type(t);
            }
        }
        // ... and those of the first fix deposit, which replace them
        if let Some(d) = crate::engine::physics::fix::deposit::first(fixes) {
            for (t, r) in dyn_.iter_mut().enumerate().skip(1) {
                *r = d.radius_of_type(t);
            }
        }
        // LIGGGHTS: every insertion fix's and distribution's max_rad
        for (t, r) in dyn_.iter_mut().enumerate().skip(1) {
            *r = r.max(Physics::insertion_radius(fixes, t));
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
        let cutsq = pair.pair_mut().init(&PairInit {
            world,
            props,
            dynamic_radius: &dyn_,
            frozen_radius: &frz,
        })?;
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

    pub(in crate::engine::physics) fn freeze_bit(&self) -> u32 {
        self.fixes
            .iter()
            .find(|f| f.get::<Freeze>().is_some())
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
        // Modify::init after the pair's init: fix property/global's length checks
        self.liggghts_props.check_lengths(world.ntypes)?;
        for f in &self.fixes {
            f.check_vars(world, vars)?;
        }

        // --- setup_pre_exchange: fix pour schedules its insertion, the contact history
        // of the previous run is saved ---
        for f in &mut self.fixes {
            if let Some(p) = f.get_mut::<Pour>() {
                p.setup_pre_exchange(world.ntimestep);
            }
            if let Some(d) = f.get_mut::<Deposit>() {
                d.setup_pre_exchange(world.ntimestep);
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
                // Modify::setup still runs: LIGGGHTS's FixInsert::setup
                self.insert_setup(&domain, world.dt, world.ntypes)?;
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

        // --- forces with history frozen (after the pre_force of fix adapt) ---
        self.adapt_pre_force(world, vars, true)?;
        self.compute_forces(world, flags, false);
        // Modify::setup: LIGGGHTS's FixInsert::setup (first run only)
        if let Some(domain) = world.domain.clone() {
            self.insert_setup(&domain, world.dt, world.ntypes)?;
        }
        vars.post_integrate(world, true).map_err(Diagnostic::from)?;
        for k in 0..self.fixes.len() {
            self.move_mesh_setup(k);
            if self.mesh_wall_post_force(k, &mut world.atoms, true) {
                continue;
            }
            let f = &mut self.fixes[k];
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
        let hot_model = match self.pair.as_ref().and_then(|p| p.granular()) {
            // The kernels follow the release's operation orders where they have an
            // instance for them (kernel/orders.rs); detect says None otherwise.
            Some(p) if std::env::var_os("LMP_RS_GENERIC_KERNEL").is_none() => HotModel::detect(p),
            _ => None,
        };
        self.check_timestep_init(world)?;
        self.heat_init(world)?;
        self.deform_init(world)?;
        if self.fixes.iter().any(|f| {
            f.get::<crate::engine::physics::fix::adapt::Adapt>()
                .is_some()
        }) {
            self.run.radvary = true;
        }
        self.mesh_setup(world)?;
        self.mesh_run_setup(world)?;
        let others: Vec<_> = self
            .fixes
            .iter()
            .filter(|f| f.get::<MeshSurface>().is_some())
            .cloned()
            .collect();
        for f in &mut self.fixes {
            if let Some(w) = f.get_mut::<LiggghtsWall>() {
                w.resolve(&self.liggghts_props, world)?;
            }
            if let Some(w) = f.get_mut::<MeshWall>() {
                w.resolve(&self.liggghts_props, world, &others)?;
            }
            f.init(world)?;
        }
        for f in &mut self.fixes {
            if let Some(p) = f.get_mut::<Pour>() {
                if let Some(line) = p.first_init(world.dt, world.ntimestep) {
                    self.init_notes.push(line);
                }
            }
        }
        for f in &self.fixes {
            if let Some(p) = f.get::<Pour>() {
                p.init(world, &self.fixes)?;
            }
            if let Some(d) = f.get::<Deposit>() {
                let v2025 = world.lammps.semantics().deposit_warn_once;
                if let Some(w) = d.init_warning(&world.atoms, v2025) {
                    self.init_notes.push(w);
                }
            }
        }
        let cutghost = cutneighmax.max(world.comm_cutoff);
        let (collections, multi_ghost) = self.multi_init(world, &cutneighsq, skin, beyond)?;
        // LAMMPS's cutneighmin starts at BIG and takes every type pair's cutoff
        let cutneighmin = (1..=world.ntypes)
            .flat_map(|i| (1..=world.ntypes).map(move |j| (i, j)))
            .map(|(i, j)| {
                let k = i * (world.ntypes + 1) + j;
                cutneighsq.get(k).copied().unwrap_or(0.0).sqrt()
            })
            .fold(1.0e20, f64::min);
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
            cutneighmin,
            collections,
            multi_ghost,
        })
    }

    /// `Neighbor::init`'s collections under `neighbor ... multi`, and `CommBrick::setup`'s
    /// per-collection ghost cutoffs under `comm_modify mode multi`.
    fn multi_init(
        &self,
        world: &World,
        cutneighsq: &[f64],
        skin: f64,
        beyond: bool,
    ) -> Result<(Option<Collections>, Option<MultiGhost>), Diagnostic> {
        if world.comm_multi && !self.neigh.multi {
            return Err(Diagnostic::error(
                "Cannot use comm mode multi without multi-style neighbor lists",
            ));
        }
        // reduce/multi survives a later `mode single`; Comm::init refuses it then
        if world.comm_reduce_multi && !world.comm_multi {
            return Err(Diagnostic::error(
                "Cannot use multi/reduce communication without mode multi",
            ));
        }
        if !self.neigh.multi {
            return Ok((None, None));
        }
        if self.pair.as_ref().is_some_and(|p| p.pair().is_liggghts()) {
            return Err(Diagnostic::error(
                "neighbor multi is implemented as LAMMPS 2021 has it, not for LIGGGHTS's pair styles",
            ));
        }
        if beyond && matches!(self.neigh.collections, CollectionSpec::Interval(_)) {
            return Err(Diagnostic::error(
                "neigh_modify collection/interval with a pair that acts beyond contact (JKR) \
                 is not supported by lmp-rs yet",
            ));
        }
        let ntypes = world.ntypes;
        let coll = Collections::new(&self.neigh.collections, ntypes, cutneighsq, skin, true)
            .map_err(Diagnostic::from)?;
        if !world.comm_multi {
            return Ok((Some(coll), None));
        }
        if world.comm_reduce_multi && !world.newton_any {
            return Err(Diagnostic::error(
                "Cannot use multi/reduce communication with Newton off",
            ));
        }
        // cutoff/multi given for another number of collections is discarded (LAMMPS warns)
        let user = world
            .comm_cut_multi
            .as_deref()
            .filter(|u| u.len() == coll.len());
        let cut = coll.ghost_cutoffs(user, world.comm_reduce_multi);
        Ok((
            Some(coll.clone()),
            Some(MultiGhost {
                collections: coll,
                cut,
            }),
        ))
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
        let cutneighmax = rs.cutneighmax;
        pbc(&mut world.atoms, &domain, rs.comm.vremap.as_ref());
        // Neighbor::init reports bins of the box before Verlet::setup shrink-wraps it
        rs.init_box_len = Some([domain.len(0), domain.len(1), domain.len(2)]);
        world
            .reset_box_with(self.mesh_extent())
            .map_err(Diagnostic::from)?;
        let domain = world.domain.clone().unwrap_or(domain);
        self.setup_bins(world, &domain)?;
        // Atom::setup: sort bins from the current cutoff (the exchange does not read it).
        self.run.sort_binsize = if world.sort_every > 0 {
            if world.sort_binsize > 0.0 {
                world.sort_binsize
            } else {
                0.5 * cutneighmax
            }
        } else {
            0.0
        };
        self.rebuild(world, &domain, partners, true)?;
        self.run.ncalls = 0;
        // LMP_RS_KERNEL_3D: keep the 3-D kernel (tests compare the two).
        self.run.twod =
            self.enforce2d_first(world) && std::env::var_os("LMP_RS_KERNEL_3D").is_none();
        Ok(())
    }
}
