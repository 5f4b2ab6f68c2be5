//! The force and time-integration side of the engine: pair styles, neighbour lists with
//! contact history, fixes, and one velocity-Verlet step in LAMMPS's stage order
//! (`Verlet::setup`, `Verlet::run`, LAMMPS 29 Sep 2021, single process).
//!
//! Public API used by the setup side (`engine::mod`):
//! * [`Physics::new`]; [`Physics::command`] handles `pair_style` (granular, gran/hooke,
//!   gran/hooke/history, gran/hertz/history, none), `pair_coeff`, `neighbor`,
//!   `neigh_modify`, `fix` for the styles in [`fix::STYLES`] (and `fix pour` through
//!   [`Physics::fix_pour`], which needs the regions) and `unfix` of those fixes;
//!   it returns `Ok(false)` for other commands, other fix styles and unknown unfix IDs.
//! * `run N`: call [`Physics::setup`] at the start unless `pre no` (and not the first run),
//!   then [`Physics::step`] N times. `step` increments `world.ntimestep` itself. Pass
//!   [`ForceFlags`] asking for the virial on the steps whose output needs it.
//! * After `setup`/`step`, `world.atoms` holds x, v, ω, f, τ as LAMMPS has them at the end
//!   of that step (f after the post_force fixes). Atoms may have been re-ordered (LAMMPS's
//!   spatial sort) and wrapped into periodic boxes (image flags updated).
//! * Results: [`Physics::virial_global`], [`Physics::virial_atom`] (local order),
//!   [`Physics::contact_counts`] (compute contact/atom), [`Physics::coord_counts`]
//!   (compute coord/atom), [`Physics::pair_local`] (compute pair/local),
//!   [`Physics::fix_scalar`] / [`Physics::fix_vector`] (`f_ID`, `f_ID[i]`),
//!   [`Physics::neighbor_stats`] and [`Physics::neighbor_info`] (log lines),
//!   [`Physics::has_fix`].
//! * [`Physics::reinit`] where LAMMPS runs `init()` outside a run (write_data, ...).
//!
//! World fields read: units, dimension, domain, atoms, groups (mask bits), ntypes,
//! lattice_spacing (fix move default units), ntimestep, dt, newton_pair, comm_vel,
//! comm_cutoff, sort_every, sort_binsize.

pub mod comm;
pub mod contact;
pub mod fix;
mod history;
pub mod kernel;
pub mod liggghts_adapt;
pub mod liggghts_heat;
pub mod liggghts_insert;
mod liggghts_mesh;
pub mod mesh;
mod neigh_cmd;
pub mod neighbor;
pub mod pair;
pub mod parallel;
pub mod particles;
pub mod query;
pub mod restart;
mod verlet;

use self::contact::stability;
use self::contact::validate;
use self::fix::pour;
use self::fix::{Fix, Gravity};
pub use self::liggghts_mesh::{
    is_mesh_fix, is_move_mesh_fix, MeshView, MOVE_STYLES as MESH_MOVE_STYLES, SCREEN_ONLY,
    STYLES as MESH_STYLES,
};
pub use self::neigh_cmd::NeighSettings;
pub(crate) use self::neigh_cmd::REGISTRY as NEIGH_REGISTRY;
pub(crate) use self::pair::PairStyle;
use self::pair::{liggghts, liggghts_props};
pub use self::query::PairLocalRow;
pub(crate) use self::verlet::pbc;
use self::verlet::RunState;
use super::setup::args;
use super::state::world::World;
use crate::diag::Diagnostic;
use crate::script::command::Command;

/// Support rows of the commands the physics facade handles itself.
pub(crate) const REGISTRY: &[crate::registry::Entry] = {
    use crate::registry::{e, Kind::*, Support::*};
    &[
        e("unfix", Command, Full, ""),
        e("fix", Command, Full, "styles listed below"),
        e("pair_style", Command, Full, "styles listed below"),
        e("pair_coeff", Command, Full, "styles listed below"),
        e("none", PairStyle, Full, "no pair interactions"),
    ]
};

/// What the force computation of a step must also produce (LAMMPS's vflag).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ForceFlags {
    /// Global virial (thermo `press`, `pxx`, ..., `compute pressure`).
    pub virial_global: bool,
    /// Per-atom virial (`compute stress/atom`).
    pub virial_atom: bool,
}

/// What LAMMPS prints in its "Neighbor list info ..." block and run summary, from the
/// last run setup (see [`Physics::neighbor_info`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NeighborInfo {
    pub every: i64,
    pub delay: i64,
    pub check: bool,
    pub one: usize,
    pub page: usize,
    /// "master list distance cutoff" (pair cutoff + skin).
    pub cutneighmax: f64,
    /// "ghost atom cutoff".
    pub cutghost: f64,
    /// "binsize = ..., bins = nx ny nz" as printed (ceil(box/binsize) per axis).
    pub binsize: f64,
    pub bins: [f64; 3],
    /// Pair style name, e.g. `granular`, `gran/hooke/history`; None without a pair style.
    pub pair_style: Option<String>,
    /// "pair build: half/size/bin/newton" etc. and "stencil: half/bin/2d" etc.
    pub pair_build: String,
    pub stencil: String,
    /// "bin: standard" or "bin: multi".
    pub bin: &'static str,
    /// Ghost atoms after the last rebuild (run summary "Nghost").
    pub nghost: usize,
}

/// Pair style, neighbour settings, fixes, and the run loop's physics.
#[derive(Debug, Default)]
pub struct Physics {
    pair: Option<PairStyle>,
    neigh: NeighSettings,
    fixes: Vec<Fix>,
    run: RunState,
    /// LIGGGHTS `fix property/global` material tables.
    pub liggghts_props: liggghts_props::Props,
    /// Atoms and warnings from fix pour since the last [`Physics::take_inserted`].
    inserted: pour::Inserted,
    /// Lines the last run init printed after the pair init (2025's fix pour line).
    init_notes: Vec<String>,
    /// Lines the last run setup printed before the memory line (LIGGGHTS's insertion).
    setup_notes: Vec<String>,
    /// A restart read and not yet used by a run setup (restart.rs).
    resume: Option<Box<restart::Pending>>,
    /// The last pair_style was refused: its pair_coeff lines are not reported again as
    /// "before pair_style" (a knock-on of the error already given).
    pair_refused: bool,
    /// A LIGGGHTS insertion fix was defined (`check`, which inserts nothing, then lets
    /// a later `set` find no atoms).
    insertion_defined: bool,
    /// The current run's first, start and stop steps (fix deform's init reads them).
    run_span: fix::deform::RunSpan,
    /// fix deform's end_of_step is the run loop's (see Physics::set_deform_by_caller).
    deform_by_caller: bool,
}

/// `fix ID group wall/gran granular ...` or `wall/gran/region granular ...`: the commands
/// whose law `-wall-law` selects.
pub fn is_granular_wall(cmd: &Command) -> bool {
    cmd.name.text == "fix"
        && cmd
            .args
            .get(2)
            .is_some_and(|w| w.text == "wall/gran" || w.text == "wall/gran/region")
        && cmd.args.get(3).is_some_and(|w| w.text == "granular")
}

impl Physics {
    pub fn new() -> Self {
        Physics::default()
    }

    /// Whether the deck asked for `neighbor ... multi`.
    pub fn neighbor_multi_requested(&self) -> bool {
        self.neigh.multi_requested
    }

    /// Handle a physics command: `pair_style`, `pair_coeff`, `fix` (the styles this side
    /// implements), `unfix`, `neighbor`, `neigh_modify`. Returns `Ok(false)` when `cmd` is
    /// not one of them (including `fix` styles and `unfix` IDs this side does not own).
    pub fn command(&mut self, cmd: &Command, world: &mut World) -> Result<bool, Diagnostic> {
        match cmd.name.text.as_str() {
            "pair_style" => {
                let r = self.pair_style(cmd, world);
                self.pair_refused = r.is_err() && self.pair.is_none();
                r.map(|_| true)
            }
            "pair_coeff" => self.pair_coeff(cmd, world).map(|_| true),
            "neighbor" => self.neighbor(cmd, world).map(|_| true),
            "neigh_modify" => self.neigh_modify(cmd, world).map(|_| true),
            "fix" => {
                let Some(style) = cmd.args.get(2) else {
                    return Err(args::missing(cmd, "fix ID, group and style"));
                };
                if liggghts_props::STYLES.contains(&style.text.as_str()) {
                    return liggghts::fix_property_global(self, cmd);
                }
                if liggghts::LiggghtsWall::is_liggghts_syntax(cmd) {
                    return liggghts::add_wall(self, cmd, world);
                }
                if !fix::STYLES.contains(&style.text.as_str()) {
                    return Ok(false);
                }
                if style.text == "wall/gran"
                    && cmd.args.get(3).is_some_and(|w| w.text == "granular")
                {
                    validate::granular_models(&cmd.args[4..], "fix wall/gran")?;
                }
                let fix = Fix::parse(cmd, world)?;
                self.install(fix, style)?;
                Ok(true)
            }
            "unfix" => {
                let id = cmd.arg(0, "fix ID")?;
                if let Some(w) = cmd.args.get(1) {
                    return Err(Diagnostic::error_at(w.span, "Illegal unfix command"));
                }
                match self.fixes.iter().position(|f| f.id == id.text) {
                    Some(k) => {
                        self.unfix_mesh(k, cmd)?;
                        self.fixes.remove(k);
                        Ok(true)
                    }
                    None => Ok(self.liggghts_props.remove(&id.text)),
                }
            }
            _ => Ok(false),
        }
    }

    /// Add `fix` or replace the fix of the same ID (LAMMPS `Modify::add_fix`).
    fn install(
        &mut self,
        fix: Fix,
        style: &crate::script::command::Word,
    ) -> Result<(), Diagnostic> {
        if fix.style == "freeze"
            && self
                .fixes
                .iter()
                .any(|f| f.style == "freeze" && f.id != fix.id)
        {
            return Err(Diagnostic::error_at(style.span, "More than one fix freeze"));
        }
        match self.fixes.iter().position(|f| f.id == fix.id) {
            Some(k) => {
                if self.fixes[k].style != fix.style {
                    return Err(Diagnostic::error_at(
                        style.span,
                        "Replacing a fix, but new style != old style",
                    ));
                }
                self.fixes[k] = fix;
            }
            None => self.fixes.push(fix),
        }
        Ok(())
    }

    /// `fix ID group pour ...` (it needs the regions, which the setup side owns).
    /// Returns the "Particle insertion: ..." line to print there, if the release prints
    /// it at the command.
    pub fn fix_pour(
        &mut self,
        cmd: &Command,
        world: &World,
        regions: &[super::geometry::region::Region],
    ) -> Result<Option<String>, Diagnostic> {
        let id = cmd.arg(0, "fix ID")?;
        let group = cmd.arg(1, "group ID")?;
        let style = cmd.arg(2, "fix style")?;
        let group_bit = args::group_bit(world, group)?;
        let (p, message) = pour::Pour::parse(cmd, world, regions, &self.fixes)?;
        let fix = Fix {
            id: id.text.clone(),
            group_bit,
            style: "pour".into(),
            imp: Box::new(p),
        };
        self.install(fix, style)?;
        Ok(message)
    }

    /// `fix ID group deposit ...` (it needs the regions, which the setup side owns).
    pub fn fix_deposit(
        &mut self,
        cmd: &Command,
        world: &World,
        regions: &[super::geometry::region::Region],
    ) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "fix ID")?;
        let group = cmd.arg(1, "group ID")?;
        let style = cmd.arg(2, "fix style")?;
        let group_bit = args::group_bit(world, group)?;
        let d = fix::deposit::Deposit::parse(cmd, world, regions)?;
        let fix = Fix {
            id: id.text.clone(),
            group_bit,
            style: "deposit".into(),
            imp: Box::new(d),
        };
        self.install(fix, style)
    }

    /// The lines the last run init printed after the pair init (in fix order).
    pub fn take_init_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.init_notes)
    }

    /// Atoms fix pour added and the warnings it raised since the last call.
    pub fn take_inserted(&mut self) -> (usize, Vec<String>) {
        let t = std::mem::take(&mut self.inserted);
        (t.atoms, t.messages)
    }

    /// `pair_style NAME ...`: the same style again re-reads its settings and keeps its
    /// coefficients (LAMMPS's `Force::create_pair`); another builds a new one from the
    /// style table (pair/mod.rs).
    fn pair_style(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        let style = cmd.arg(0, "pair style")?;
        self.run.ready = false;
        if style.text == "none" {
            self.pair = None;
            return Ok(());
        }
        if let Some(p) = self.pair.as_mut().filter(|p| p.pair().name() == style.text) {
            return p.pair_mut().restyle(cmd, world);
        }
        // LAMMPS 2021's granular pair styles add their history fix in the constructor,
        // which needs the box (LIGGGHTS's `gran` does not)
        if world.domain.is_none()
            && style.text != "gran"
            && world.lammps.semantics().pair_style_needs_box
            && pair::constructor(&style.text).is_some()
        {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                format!("Pair style {} before simulation box is defined", style.text),
            )
            .with_help(
                "LAMMPS 2021 refuses this line as \"Fix command before simulation box is \
                 defined\": the granular pair styles add an internal fix here, which needs \
                 the box; move pair_style after create_box (LAMMPS 2025 accepts it)",
            ));
        }
        let Some(new) = pair::constructor(&style.text) else {
            // a LAMMPS or LIGGGHTS style lmp-rs lacks, or a misspelling (with a near name)
            let (msg, near) = crate::registry::names::style_error(
                crate::registry::Kind::PairStyle,
                &style.text,
                format!("Pair style {} is not supported by lmp-rs yet", style.text),
            );
            return Err(
                Diagnostic::error_at(style.span, msg).with_help(near.unwrap_or_else(|| {
                    format!(
                        "lmp-rs implements the pair styles {} and none",
                        pair::style_names().join(", ")
                    )
                })),
            );
        };
        self.pair = Some(PairStyle(new(cmd, world)?));
        Ok(())
    }

    fn pair_coeff(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        world.domain_or_err(cmd, "Pair_coeff")?;
        match &mut self.pair {
            None if self.pair_refused => Ok(()),
            None => Err(Diagnostic::error_at(
                cmd.name.span,
                "Pair_coeff command before pair_style is defined",
            )),
            Some(p) => p.pair_mut().coeff(cmd, world),
        }
    }

    /// The neighbour settings in force (`neighbor`, `neigh_modify`, or the defaults).
    pub fn neigh_settings(&self) -> &NeighSettings {
        &self.neigh
    }

    /// The equal-style variables the fixes read each step (dynamic regions of
    /// wall/gran/region), which the run loop evaluates before each setup and step.
    /// Each fix wall/gran/region takes up its region again if it was redefined (before
    /// the run setup reads the step variables; errors are left to the fix's init).
    pub fn resolve_wall_regions(&mut self, world: &World) {
        for f in &mut self.fixes {
            if let Some(w) = f.get_mut::<fix::wall_gran_region::WallGranRegion>() {
                let _ = w.resolve_region(world);
            }
        }
    }

    pub fn step_variables(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for v in self.fixes.iter().flat_map(|f| f.step_variables()) {
            if !out.contains(&v) {
                out.push(v);
            }
        }
        out
    }

    /// Reorder (or drop) atoms between runs (new k = old `perm[k]`), moving the fixes'
    /// per-atom data along, as LAMMPS's `avec->copy` does (delete_atoms).
    pub fn permute_atoms(&mut self, world: &mut World, perm: &[usize]) {
        world.atoms.permute(perm);
        for f in &mut self.fixes {
            f.permute(perm);
        }
    }

    /// The atoms were given new IDs in place (delete_atoms compress): per-atom fix data
    /// stays with the atoms.
    pub fn retag(&mut self, tags: &[i64]) {
        for f in &mut self.fixes {
            f.retag(tags);
        }
        if self.run.p.nlocal == tags.len() && self.run.p.tag.len() >= tags.len() {
            self.run.new_tags = Some(tags.to_vec());
        }
    }

    /// Hand the values of [`Physics::step_variables`] to the fixes.
    pub fn set_step_variables(&mut self, values: &[(String, f64)]) {
        for f in &mut self.fixes {
            f.set_step_variables(values);
        }
    }

    /// Whether a fix with this ID exists (for `f_ID` references and `unfix`).
    pub fn has_fix(&self, id: &str) -> bool {
        self.fixes.iter().any(|f| f.id == id) || self.liggghts_props.has_fix(id)
    }

    /// Whether some fix of this style exists.
    pub fn has_fix_style(&self, style: &str) -> bool {
        self.fixes.iter().any(|f| f.style == style)
    }

    /// Some fix has `v_name` arguments (see [`Physics::step_with`]).
    pub fn fixes_need_vars(&self) -> bool {
        self.fixes.iter().any(Fix::has_vars)
    }

    /// Style name of a fix (e.g. `setforce`), for the output side's LAMMPS flags
    /// (extensive or intensive values).
    pub fn fix_style(&self, id: &str) -> Option<&str> {
        self.fixes
            .iter()
            .find(|f| f.id == id)
            .map(|f| f.style.as_str())
    }

    /// `f_ID[i]` (1-based) of a fix with a global vector (setforce, freeze: the force on
    /// the group before it was reset).
    pub fn fix_vector(&self, id: &str, i: usize) -> Option<f64> {
        self.fixes.iter().find(|f| f.id == id)?.vector(i)
    }

    /// Neighbour-list facts of the last setup, for the log (valid after [`Physics::setup`]).
    pub fn neighbor_info(&self, world: &World) -> NeighborInfo {
        let rs = &self.run;
        let mut bins = [0.0; 3];
        let multi = self.neigh.multi;
        // Neighbor::print_pairwise_info: multi reports the bins of the smallest cutoff
        let mut binsize = if self.neigh.binsize_user > 0.0 {
            self.neigh.binsize_user
        } else if multi {
            0.5 * rs.cutneighmin
        } else {
            0.5 * rs.cutneighmax
        };
        if let Some(d) = &world.domain {
            let len = match rs.init_box_len {
                Some(l) if rs.ready => l,
                _ => [d.len(0), d.len(1), d.len(2)],
            };
            if binsize == 0.0 {
                binsize = len[0];
            }
            for (k, b) in bins.iter_mut().enumerate() {
                *b = (len[k] / binsize).ceil();
            }
        }
        let dim = if world.dimension == 2 { "2d" } else { "3d" };
        let newton = world.newton_pair;
        NeighborInfo {
            every: self.neigh.every,
            delay: self.neigh.delay_in(world.lammps.semantics()),
            check: self.neigh.check,
            one: self.neigh.one,
            page: self.neigh.page,
            cutneighmax: rs.cutneighmax,
            cutghost: rs.cutghost,
            binsize,
            bins,
            pair_style: self.pair.as_ref().map(|p| p.pair().name().to_string()),
            pair_build: format!(
                "half/size/{}/{}",
                if multi { "multi" } else { "bin" },
                if newton { "newton" } else { "newtoff" }
            ),
            stencil: format!(
                "{}/{}/{dim}",
                if newton { "half" } else { "full" },
                if multi { "multi" } else { "bin" }
            ),
            bin: if multi { "multi" } else { "standard" },
            nghost: rs.p.nall().saturating_sub(rs.p.nlocal),
        }
    }

    /// `f_ID` of a fix with a global scalar (gravity: its potential energy).
    pub fn fix_scalar(&self, id: &str) -> Option<f64> {
        self.fixes.iter().find(|f| f.id == id)?.scalar()
    }

    /// Number of fixes defined (LAMMPS warns "No fixes defined" at run init when 0).
    /// (ID, style, group bit) of every fix, in order.
    pub fn fix_groups(&self) -> impl Iterator<Item = (&str, &str, u32)> {
        self.fixes
            .iter()
            .map(|f| (f.id.as_str(), f.style.as_str(), f.group_bit))
    }

    pub fn fix_count(&self) -> usize {
        self.fixes.len()
    }

    /// Whether the pair style of the last setup keeps contact history (the `history`
    /// attribute of its neighbour request in the "Neighbor list info" block).
    pub fn pair_uses_history(&self) -> bool {
        self.run.use_history
    }

    /// (total neighbours in the pair list, list builds since the last setup, dangerous
    /// builds) as LAMMPS prints them after a run.
    pub fn neighbor_stats(&self) -> (usize, u64, u64) {
        (self.run.list.j.len(), self.run.ncalls, self.run.ndanger)
    }

    fn skin(&self, world: &World) -> f64 {
        self.neigh.skin.unwrap_or(world.units.skin)
    }

    /// LAMMPS `lmp->init()` outside a run: call it where LAMMPS re-initialises without
    /// running (`write_data` without `noinit`, `write_restart`, `minimize`,
    /// `delete_atoms`, ...). It matters only for the 2021 `fix wall/gran` bug that
    /// re-applies its Tsuji conversion at every init. [`Physics::setup`] does this itself.
    pub fn reinit(&mut self, world: &World) -> Result<(), Diagnostic> {
        for f in &mut self.fixes {
            f.init(world)?;
        }
        Ok(())
    }

    /// Run setup (LAMMPS `Verlet::setup`): neighbour build, forces with history frozen,
    /// fix setup hooks. Called at the start of every `run` without `pre no`.
    pub fn setup(&mut self, world: &mut World, flags: ForceFlags) -> Result<(), Diagnostic> {
        self.setup_with(world, flags, &mut fix::NoVars)
    }

    /// A run is starting (with or without setup): atom properties may have been edited
    /// since the last step, so the next one reloads them all.
    pub fn begin_run(&mut self) {
        self.run.p.invalidate_static();
    }

    /// One timestep: increments `world.ntimestep`, integrates, rebuilds neighbours when
    /// due, computes forces, applies fixes. `flags` say what this step's output needs.
    pub fn step(&mut self, world: &mut World, flags: ForceFlags) -> Result<(), Diagnostic> {
        self.step_with(world, flags, &mut fix::NoVars)
    }

    /// Global virial of the last force computation that asked for it, LAMMPS order
    /// xx yy zz xy xz yz (Σ over pairs of d_a·F_b).
    pub fn virial_global(&self) -> [f64; 6] {
        self.run.virial
    }

    /// Per-atom virial (local order) of the last force computation that asked for it.
    pub fn virial_atom(&self) -> &[[f64; 6]] {
        &self.run.vatom
    }

    /// Estimate the critical timestep of the current pair style over the atoms present
    /// ([`stability::smallest_bound`], with the box's longest side as the free-fall
    /// height under `fix gravity`). None without a pair style, atoms or a finite bound.
    pub fn critical_timestep_estimate(&self, world: &World) -> Option<stability::Estimate> {
        let pair = self.pair.as_ref()?;
        let a = &world.atoms;
        let atoms = stability::Sample {
            type_: &a.type_,
            radius: &a.radius,
            rmass: &a.rmass,
            v: &a.v,
        };
        let span = world
            .domain
            .as_ref()
            .map(|d| (0..world.dimension).map(|k| d.len(k)).fold(0.0, f64::max));
        let gravity = self
            .fixes
            .iter()
            .filter_map(|f| f.get::<Gravity>().map(|g| g.acc));
        stability::smallest_bound(world.ntypes, atoms, span, gravity, |i, j, r_star| {
            pair.pair().contact_law(i, j, r_star)
        })
    }
}
