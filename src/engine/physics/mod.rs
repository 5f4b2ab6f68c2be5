//! The force and time-integration side of the engine: pair styles, neighbour lists with
//! contact history, fixes, and one velocity-Verlet step in LAMMPS's stage order
//! (`Verlet::setup`, `Verlet::run`, LAMMPS 29 Sep 2021, single process).
//!
//! Public API used by the setup side (`engine::mod`):
//! * [`Physics::new`]; [`Physics::command`] handles `pair_style` (granular, gran/hooke,
//!   gran/hooke/history, gran/hertz/history, none), `pair_coeff`, `neighbor`,
//!   `neigh_modify`, `fix` for the styles in [`fixes::STYLES`] (and `fix pour` through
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

mod args;
pub mod classic;
pub mod fixes;
pub mod granular;
mod history;
pub mod hot;
mod libm;
pub mod liggghts;
pub mod liggghts_props;
pub mod neighbor;
pub mod pour;
pub mod restart;
pub mod stability;
pub mod validate;
pub mod wall;
pub mod wall_region;

use std::collections::HashMap;

use rayon::prelude::*;

use self::classic::ClassicPair;
use self::fixes::{Fix, FixKind};
use self::granular::{ComputeCtx, PairGranular};
use self::hot::{HotModel, HotState};
use self::neighbor::{Bins, Comm, ForceAccum, NeighList, Particles};
use super::system::{Atoms, Domain};
use super::world::World;
use crate::command::Command;
use crate::diag::Diagnostic;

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
    /// Ghost atoms after the last rebuild (run summary "Nghost").
    pub nghost: usize,
}

/// `neighbor` / `neigh_modify` settings (LAMMPS 2021 defaults).
#[derive(Clone, Debug)]
pub struct NeighSettings {
    /// `None`: the unit style's default skin.
    pub skin: Option<f64>,
    pub every: i64,
    pub delay: i64,
    pub check: bool,
    pub once: bool,
    pub one: usize,
    pub page: usize,
    pub binsize_user: f64,
}

impl Default for NeighSettings {
    fn default() -> Self {
        NeighSettings {
            skin: None,
            every: 1,
            delay: 10,
            check: true,
            once: false,
            one: 2000,
            page: 100000,
            binsize_user: 0.0,
        }
    }
}

#[derive(Clone, Debug)]
enum PairStyle {
    Granular(PairGranular),
    Classic(ClassicPair),
    Liggghts(liggghts::PairGran),
}

impl PairStyle {
    /// (history values per contact, JKR keeps all slots, rescale transfer rule).
    fn layout(&self) -> (usize, bool, bool) {
        match self {
            PairStyle::Granular(p) => (p.layout.size, p.layout.beyond_contact, p.layout.rescale),
            PairStyle::Classic(p) => (if p.history() { 3 } else { 0 }, false, false),
            PairStyle::Liggghts(p) => (p.history_size(), false, false),
        }
    }
}

/// Neighbour-list, ghost and force state that lives from one run setup to the next.
#[derive(Debug, Default)]
struct RunState {
    ready: bool,
    newton: bool,
    p: Particles,
    comm: Comm,
    bins: Option<Bins>,
    list: NeighList,
    hist: Vec<f64>,
    touch: Vec<bool>,
    acc: ForceAccum,
    dnum: usize,
    beyond_contact: bool,
    rescale: bool,
    use_history: bool,
    ago: i64,
    xhold: Vec<[f64; 3]>,
    nextsort: i64,
    sort_binsize: f64,
    skin: f64,
    cutneighmax: f64,
    /// Largest pair cutoff (LAMMPS `cutforce`).
    cutforce: f64,
    /// Per type pair (pair cutoff + skin)², index i*(ntypes+1)+j (LAMMPS `cutneighsq`).
    cutneighsq: Vec<f64>,
    /// Per type pair cutoff², same indexing (LAMMPS pair `cutsq`).
    cutsq: Vec<f64>,
    cutghost: f64,
    dt: f64,
    freeze_bit: u32,
    ncalls: u64,
    ndanger: u64,
    virial: [f64; 6],
    vatom: Vec<[f64; 6]>,
    /// The specialised parallel contact kernel, when the pair model allows it.
    hot_model: Option<HotModel>,
    hot: HotState,
    /// Box lengths at the last run's init, before its shrink-wrap (the log's "bins =").
    init_box_len: Option<[f64; 3]>,
    /// The 2-D kernel may leave out f_z and τ_x, τ_y (see [`Physics::enforce2d_first`]).
    twod: bool,
    /// New IDs of the owned atoms from delete_atoms compress, until the next borders.
    /// LAMMPS saved the contact history at the end of the run (FixNeighHistory::post_run)
    /// as per-atom partner lists of old IDs, which stay with the atoms: the next setup
    /// finds them under the atoms' new IDs, naming partners by their old ones.
    new_tags: Option<Vec<i64>>,
    /// The box of the last `borders` (the ghosts' periodic shifts).
    borders_domain: Option<Domain>,
    /// The buffers of the last saved history, reused by the next save (allocating them
    /// at every reneighbouring left the heap with holes that stayed resident).
    saved: SavedHistory,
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
    /// A restart read and not yet used by a run setup (restart.rs).
    resume: Option<Box<restart::Pending>>,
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

/// Contact history saved before a rebuild: for each owner tag, (partner tag, values).
type Partners = HashMap<i64, Vec<(i64, usize)>>;
use history::PartnerTable;

/// Contact history saved across a rebuild: per owner tag, (partner tag, code) entries,
/// code = offset into `values` << 1, | 1 for the partner side's view (the values
/// negated, except a rescale variant's contact radius, value 3).
#[derive(Debug, Default)]
struct SavedHistory {
    table: PartnerTable,
    values: Vec<f64>,
    rescale: bool,
}

impl SavedHistory {
    /// The values of entry `code` into `dst` (one contact's worth).
    fn values_into(&self, code: usize, dst: &mut [f64]) {
        decode_values(&self.values, code, self.rescale, dst);
    }
}

/// See [`SavedHistory`]: the values an entry's code names.
fn decode_values(values: &[f64], code: usize, rescale: bool, dst: &mut [f64]) {
    let k = code >> 1;
    let Some(src) = values.get(k..k + dst.len()) else {
        return;
    };
    if code & 1 == 0 {
        dst.copy_from_slice(src);
    } else {
        for (c, (d, &v)) in dst.iter_mut().zip(src).enumerate() {
            *d = if rescale && c == 3 { v } else { -v };
        }
    }
}

impl Physics {
    pub fn new() -> Self {
        Physics::default()
    }

    /// Handle a physics command: `pair_style`, `pair_coeff`, `fix` (the styles this side
    /// implements), `unfix`, `neighbor`, `neigh_modify`. Returns `Ok(false)` when `cmd` is
    /// not one of them (including `fix` styles and `unfix` IDs this side does not own).
    pub fn command(&mut self, cmd: &Command, world: &mut World) -> Result<bool, Diagnostic> {
        match cmd.name.text.as_str() {
            "pair_style" => self.pair_style(cmd, world).map(|_| true),
            "pair_coeff" => {
                if matches!(self.pair, Some(PairStyle::Granular(_))) {
                    validate::granular_models(cmd.args.get(2..).unwrap_or(&[]), "pair_coeff")?;
                }
                self.pair_coeff(cmd, world).map(|_| true)
            }
            "neighbor" => self.neighbor(cmd).map(|_| true),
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
                if !fixes::STYLES.contains(&style.text.as_str()) {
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
    fn install(&mut self, fix: Fix, style: &crate::command::Word) -> Result<(), Diagnostic> {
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
    /// Returns the "Particle insertion: ..." line to print.
    pub fn fix_pour(
        &mut self,
        cmd: &Command,
        world: &World,
        regions: &[super::region::Region],
    ) -> Result<String, Diagnostic> {
        let id = cmd.arg(0, "fix ID")?;
        let group = cmd.arg(1, "group ID")?;
        let style = cmd.arg(2, "fix style")?;
        let group_bit = args::group_bit(world, group)?;
        let (p, message) = pour::Pour::parse(cmd, world, regions, &self.fixes)?;
        let fix = Fix {
            id: id.text.clone(),
            group_bit,
            style: "pour".into(),
            kind: FixKind::Pour(Box::new(p)),
        };
        self.install(fix, style)?;
        Ok(message)
    }

    /// Atoms fix pour added and the warnings it raised since the last call.
    pub fn take_inserted(&mut self) -> (usize, Vec<String>) {
        let t = std::mem::take(&mut self.inserted);
        (t.atoms, t.messages)
    }

    fn pair_style(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        let style = cmd.arg(0, "pair style")?;
        match style.text.as_str() {
            "granular" => {
                if let Some(PairStyle::Granular(p)) = &mut self.pair {
                    return p.settings(cmd);
                }
                self.pair = Some(PairStyle::Granular(PairGranular::new(cmd, world.ntypes)?));
                self.run.ready = false;
                Ok(())
            }
            "gran" => {
                let p = liggghts::PairGran::new(cmd, world.ntypes, world.units.nktv2p)?;
                self.pair = Some(PairStyle::Liggghts(p));
                self.run.ready = false;
                Ok(())
            }
            "none" => {
                self.pair = None;
                self.run.ready = false;
                Ok(())
            }
            "gran/hooke" | "gran/hooke/history" | "gran/hertz/history" => {
                let mut p = ClassicPair::new(cmd, world.ntypes, world.units.nktv2p)?;
                // Re-issuing the same classic style keeps its pair_coeff settings.
                if let Some(PairStyle::Classic(old)) = &self.pair {
                    if old.kind == p.kind {
                        p.set = old.set.clone();
                    }
                }
                self.pair = Some(PairStyle::Classic(p));
                self.run.ready = false;
                Ok(())
            }
            _ => Err(Diagnostic::error_at(
                style.span,
                format!("Unrecognized pair style '{}'", style.text),
            )
            .with_help("this engine implements `pair_style granular`")),
        }
    }

    fn pair_coeff(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        world.domain_or_err(cmd, "Pair_coeff")?;
        match &mut self.pair {
            None => Err(Diagnostic::error_at(
                cmd.name.span,
                "Pair_coeff command before pair_style is defined",
            )),
            Some(PairStyle::Granular(p)) => {
                if p.ntypes != world.ntypes {
                    // pair_style came before create_box: allocate now (LAMMPS allocates
                    // at the first pair_coeff).
                    p.ntypes = world.ntypes;
                    p.coeffs = vec![None; (world.ntypes + 1) * (world.ntypes + 1)];
                }
                p.coeff(cmd)
            }
            Some(PairStyle::Classic(p)) => {
                if p.ntypes != world.ntypes {
                    p.ntypes = world.ntypes;
                    p.set = vec![false; (world.ntypes + 1) * (world.ntypes + 1)];
                }
                p.coeff(cmd)
            }
            Some(PairStyle::Liggghts(p)) => p.coeff(cmd, world.ntypes),
        }
    }

    fn neighbor(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let skin_w = cmd.arg(0, "skin distance")?;
        let style = cmd.arg(1, "neighbor style (bin)")?;
        if let Some(w) = cmd.args.get(2) {
            return Err(Diagnostic::error_at(
                w.span,
                "Illegal neighbor command: too many arguments",
            ));
        }
        let skin = args::float(skin_w, "the neighbor skin")?;
        if skin < 0.0 {
            return Err(Diagnostic::error_at(
                skin_w.span,
                "Illegal neighbor command: skin must be >= 0",
            ));
        }
        match style.text.as_str() {
            "bin" => {}
            "nsq" | "multi" | "multi/old" => {
                return Err(Diagnostic::error_at(
                    style.span,
                    format!(
                        "neighbor style {} is not supported yet (use bin)",
                        style.text
                    ),
                ))
            }
            _ => {
                return Err(args::unknown(
                    style,
                    "neighbor",
                    &["bin", "nsq", "multi", "multi/old"],
                ))
            }
        }
        self.neigh.skin = Some(skin);
        Ok(())
    }

    fn neigh_modify(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        let a = &cmd.args;
        if a.is_empty() {
            return Err(args::missing(cmd, "keyword"));
        }
        let mut k = 0;
        while k < a.len() {
            let w = &a[k];
            let val = || {
                a.get(k + 1)
                    .ok_or_else(|| args::missing(cmd, &format!("value for {}", w.text)))
            };
            match w.text.as_str() {
                "every" => {
                    let v = val()?;
                    let n = args::int(v, "neigh_modify every")?;
                    if n <= 0 {
                        return Err(Diagnostic::error_at(
                            v.span,
                            "Illegal neigh_modify command: every must be > 0",
                        ));
                    }
                    self.neigh.every = n;
                }
                "delay" => {
                    let v = val()?;
                    let n = args::int(v, "neigh_modify delay")?;
                    if n < 0 {
                        return Err(Diagnostic::error_at(
                            v.span,
                            "Illegal neigh_modify command: delay must be >= 0",
                        ));
                    }
                    self.neigh.delay = n;
                }
                "check" => self.neigh.check = args::yes_no(val()?, "neigh_modify check")?,
                "once" => self.neigh.once = args::yes_no(val()?, "neigh_modify once")?,
                "one" | "page" => {
                    let v = val()?;
                    let n = args::int(v, &format!("neigh_modify {}", w.text))?;
                    if n <= 0 {
                        return Err(Diagnostic::error_at(
                            v.span,
                            format!("Illegal neigh_modify command: {} must be > 0", w.text),
                        ));
                    }
                    if w.text == "one" {
                        self.neigh.one = n as usize;
                    } else {
                        self.neigh.page = n as usize;
                    }
                }
                "binsize" => {
                    let v = val()?;
                    self.neigh.binsize_user = args::float(v, "neigh_modify binsize")?.max(0.0);
                }
                "exclude" => {
                    let v = val()?;
                    if v.text == "none" {
                        k += 2;
                        continue;
                    }
                    return Err(Diagnostic::error_at(
                        w.span,
                        "neigh_modify exclude is not supported by this engine",
                    )
                    .with_help("excluded pairs would change which contacts exist; remove it or use `exclude none`"));
                }
                "include" | "cluster" | "collection/type" | "collection/interval" => {
                    return Err(Diagnostic::error_at(
                        w.span,
                        format!("neigh_modify {} is not supported by this engine", w.text),
                    ))
                }
                _ => {
                    return Err(args::unknown(
                        w,
                        "neigh_modify",
                        &[
                            "every", "delay", "check", "once", "one", "page", "binsize", "exclude",
                        ],
                    ))
                }
            }
            k += 2;
        }
        let _ = world;
        if self.neigh.page < 10 * self.neigh.one {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Neighbor page size must be >= 10x the one atom setting",
            ));
        }
        Ok(())
    }

    /// The neighbour settings in force (`neighbor`, `neigh_modify`, or the defaults).
    pub fn neigh_settings(&self) -> &NeighSettings {
        &self.neigh
    }

    /// The equal-style variables the fixes read each step (dynamic regions of
    /// wall/gran/region), which the run loop evaluates before each setup and step.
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
        let mut binsize = if self.neigh.binsize_user > 0.0 {
            self.neigh.binsize_user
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
            delay: self.neigh.delay,
            check: self.neigh.check,
            one: self.neigh.one,
            page: self.neigh.page,
            cutneighmax: rs.cutneighmax,
            cutghost: rs.cutghost,
            binsize,
            bins,
            pair_style: self.pair.as_ref().map(|p| match p {
                PairStyle::Granular(_) => "granular".to_string(),
                PairStyle::Classic(c) => match c.kind {
                    classic::ClassicKind::Hooke => "gran/hooke".into(),
                    classic::ClassicKind::HookeHistory => "gran/hooke/history".into(),
                    classic::ClassicKind::HertzHistory => "gran/hertz/history".into(),
                },
                PairStyle::Liggghts(_) => "gran".into(),
            }),
            pair_build: format!(
                "half/size/bin/{}",
                if newton { "newton" } else { "newtoff" }
            ),
            stencil: format!("{}/bin/{dim}", if newton { "half" } else { "full" }),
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

    /// Pair init: history layout and the neighbour cutoff (LAMMPS `Pair::init` +
    /// `Neighbor::init`): cutneighmax = max over type pairs of sqrt(cutsq) + skin.
    fn init_pair(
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

    fn freeze_bit(&self) -> u32 {
        self.fixes
            .iter()
            .find(|f| matches!(f.kind, FixKind::Freeze { .. }))
            .map(|f| f.group_bit)
            .unwrap_or(0)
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
        self.setup_with(world, flags, &mut fixes::NoVars)
    }

    /// [`Physics::setup`] with the variables the fixes' `v_` arguments name.
    pub fn setup_with(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        vars: &mut dyn fixes::FixVars,
    ) -> Result<(), Diagnostic> {
        let Some(domain) = world.domain.clone() else {
            return Err(Diagnostic::error(
                "Run command before simulation box is defined",
            ));
        };
        // --- init ---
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
            Some(PairStyle::Granular(p)) if std::env::var_os("LMP_RS_GENERIC_KERNEL").is_none() => {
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
        for f in &self.fixes {
            if let FixKind::Pour(p) = &f.kind {
                p.init(world, &self.fixes)?;
            }
        }
        let cutghost = cutneighmax.max(world.comm_cutoff);
        let dimension = world.dimension;

        // --- setup_pre_exchange: fix pour schedules its insertion, the contact history
        // of the previous run is saved ---
        for f in &mut self.fixes {
            if let FixKind::Pour(p) = &mut f.kind {
                p.setup_pre_exchange(world.ntimestep);
            }
        }
        let partners =
            if self.run.ready && self.run.use_history && use_history && self.run.dnum == dnum {
                Some(self.take_history())
            } else {
                None
            };

        let rs = &mut self.run;
        rs.dnum = dnum;
        rs.beyond_contact = beyond;
        rs.rescale = rescale;
        rs.use_history = use_history;
        rs.skin = skin;
        rs.cutneighmax = cutneighmax;
        rs.cutforce = cutforce;
        rs.cutneighsq = cutneighsq;
        rs.cutsq = cutsq;
        rs.cutghost = cutghost;
        rs.dt = world.dt;
        rs.freeze_bit = freeze_bit;
        rs.ncalls = 0;
        rs.ndanger = 0;
        rs.hot_model = hot_model;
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
        let rs = &mut self.run;

        pbc(&mut world.atoms, &domain);
        // Neighbor::init reports bins of the box before Verlet::setup shrink-wraps it
        rs.init_box_len = Some([domain.len(0), domain.len(1), domain.len(2)]);
        world.reset_box().map_err(Diagnostic::error)?;
        let domain = world.domain.clone().unwrap_or(domain);
        rs.bins = Some(
            Bins::setup(
                &domain,
                dimension,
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

    /// A run is starting (with or without setup): atom properties may have been edited
    /// since the last step, so the next one reloads them all.
    pub fn begin_run(&mut self) {
        self.run.p.invalidate_static();
    }

    /// One timestep: increments `world.ntimestep`, integrates, rebuilds neighbours when
    /// due, computes forces, applies fixes. `flags` say what this step's output needs.
    pub fn step(&mut self, world: &mut World, flags: ForceFlags) -> Result<(), Diagnostic> {
        self.step_with(world, flags, &mut fixes::NoVars)
    }

    /// [`Physics::step`] with the variables the fixes' `v_` arguments name (such steps
    /// run serially: the evaluator stays on this thread).
    pub fn step_with(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        vars: &mut dyn fixes::FixVars,
    ) -> Result<(), Diagnostic> {
        let par = rayon::current_num_threads() > 1 && world.atoms.len() >= hot::par_min_atoms();
        let pool_thread = rayon::current_thread_index().is_some();
        if self.fixes.iter().any(Fix::has_vars) || vars.post_integrate_due(world.ntimestep + 1) {
            // Variables are evaluated on this thread: parallel loops only if it is a
            // worker itself (the command-line pool makes the main thread worker 0).
            return hot::with_parallel(par && pool_thread, || {
                self.step_in_pool(world, flags, vars)
            });
        }
        // The step's parallel loops run on rayon's pool, only with several threads and
        // enough atoms. From a thread outside the pool the step is handed to a worker
        // (one cross-thread hand-off per step).
        if par && !pool_thread {
            return rayon::scope(|_| {
                hot::with_parallel(true, || self.step_in_pool(world, flags, &mut fixes::NoVars))
            });
        }
        hot::with_parallel(par, || self.step_in_pool(world, flags, vars))
    }

    fn step_in_pool(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        vars: &mut dyn fixes::FixVars,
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
    fn shrink_wrap(&mut self, world: &mut World, domain: Domain) -> Result<Domain, Diagnostic> {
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
    fn pre_exchange(&mut self, world: &mut World, domain: &Domain) {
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
    fn enforce2d_first(&self, world: &World) -> bool {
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
    fn decide(&mut self, world: &World) -> bool {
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
                || if hot::in_pool() {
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
    fn exchange(&mut self, world: &mut World, domain: &Domain) -> Result<(), Diagnostic> {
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
    fn sort(&mut self, world: &mut World, domain: &Domain) {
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

    fn borders_and_build(&mut self, world: &World, domain: &Domain) -> Result<(), Diagnostic> {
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

    /// `FixNeighHistory::pre_exchange`: every touching slot's values go into per-owner
    /// partner lists keyed by tag; the partner side gets the negated values (rescale
    /// variants keep the sign of the stored contact radius). The table's codes point into
    /// the current `hist` (see [`SavedHistory`]); nothing is copied.
    fn save_history(&self) -> PartnerTable {
        let mut table = PartnerTable::default();
        self.save_history_into(&mut table);
        table
    }

    /// [`Physics::save_history`] into `table`'s buffers.
    fn save_history_into(&self, table: &mut PartnerTable) {
        let rs = &self.run;
        let dnum = rs.dnum;
        let p = &rs.p;
        let nlocal = p.nlocal;
        if rs.list.first.len() != nlocal + 1 || nlocal == 0 {
            *table = PartnerTable::default();
            return;
        }
        let key = |i: usize| rs.new_tags.as_ref().map_or(p.tag[i], |t| t[i]);
        // Newton on: ghost partners go to the owner, under its current ID.
        let owners = (rs.new_tags.is_some() && rs.newton).then(|| rs.comm.owners(p));
        let touching = |slot: usize| rs.touch.get(slot).copied().unwrap_or(false);
        let slots = |i: usize| rs.list.first[i]..rs.list.first[i + 1];
        let each = |emit: &mut dyn FnMut(i64, i64, usize)| {
            for i in 0..nlocal {
                for slot in slots(i) {
                    if !touching(slot) {
                        continue;
                    }
                    let j = rs.list.j[slot] as usize;
                    emit(key(i), p.tag[j], (slot * dnum) << 1);
                    if j < nlocal {
                        emit(key(j), p.tag[i], (slot * dnum) << 1 | 1);
                    }
                }
            }
            // the ghost partners' entries arrive after the owners' own (reverse comm)
            if rs.newton {
                for i in 0..nlocal {
                    for slot in slots(i) {
                        let j = rs.list.j[slot] as usize;
                        if j < nlocal || !touching(slot) {
                            continue;
                        }
                        let owner = owners.as_ref().map_or(j, |o| o[j]);
                        emit(key(owner), p.tag[i], (slot * dnum) << 1 | 1);
                    }
                }
            }
        };
        let (mut lo, mut hi) = (i64::MAX, i64::MIN);
        for i in 0..nlocal {
            lo = lo.min(key(i));
            hi = hi.max(key(i));
        }
        let dense = hi.abs_diff(lo) <= 4 * nlocal as u64 + 1024;
        table.refill(lo, hi, dense, each);
    }

    /// [`Physics::save_history`] before a rebuild: the table and the history it points
    /// into (swapped with the spare buffer, which becomes the new history); hand it
    /// back with [`Physics::keep_history`] after the restore.
    fn take_history(&mut self) -> SavedHistory {
        let mut saved = std::mem::take(&mut self.run.saved);
        self.save_history_into(&mut saved.table);
        std::mem::swap(&mut saved.values, &mut self.run.hist);
        saved.rescale = self.run.rescale;
        // `hist` is not the list's until the restore: an error before it leaves the
        // state for a fresh setup.
        self.run.ready = false;
        saved
    }

    /// Keeps the buffers of a restored history for the next save.
    fn keep_history(&mut self, saved: Option<SavedHistory>) {
        if let Some(s) = saved {
            self.run.saved = s;
        }
    }

    /// `FixNeighHistory::post_neighbor`: restore values for slots touching at build time
    /// (every slot for JKR), zero the rest.
    fn restore_history(&mut self, saved: Option<&SavedHistory>) {
        let rs = &mut self.run;
        let dnum = rs.dnum;
        let nslots = rs.list.j.len();
        rs.hist.clear();
        rs.hist.resize(nslots * dnum, 0.0);
        rs.touch.clear();
        rs.touch.resize(nslots, false);
        let Some(saved) = saved else {
            return;
        };
        let p = &rs.p;
        for i in 0..p.nlocal {
            let plist = saved.table.get(p.tag[i]);
            if plist.is_empty() {
                continue;
            }
            for slot in rs.list.first[i]..rs.list.first[i + 1] {
                if !(rs.list.touch_bit[slot] || rs.beyond_contact) {
                    continue;
                }
                let jtag = p.tag[rs.list.j[slot] as usize];
                if let Some(code) = plist.find(jtag) {
                    rs.touch[slot] = true;
                    saved.values_into(code, &mut rs.hist[slot * dnum..slot * dnum + dnum]);
                }
            }
        }
    }

    fn compute_forces(&mut self, world: &mut World, flags: ForceFlags, history_update: bool) {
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
            neighbor::copy_par(&mut atoms.f[..nlocal], &rs.acc.f[..nlocal]);
            neighbor::copy_par(&mut atoms.torque[..nlocal], &rs.acc.torque[..nlocal]);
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

    /// Global virial of the last force computation that asked for it, LAMMPS order
    /// xx yy zz xy xz yz (Σ over pairs of d_a·F_b).
    pub fn virial_global(&self) -> [f64; 6] {
        self.run.virial
    }

    /// Per-atom virial (local order) of the last force computation that asked for it.
    pub fn virial_atom(&self) -> &[[f64; 6]] {
        &self.run.vatom
    }

    /// Whether the run's particles are the current atoms' with their ghosts as a fresh
    /// `borders` would make them: same box, ghost cutoff and owned x, radius and mask
    /// (bits), which a step's forward communication keeps the ghosts in line with.
    fn run_particles_current(&self, world: &World, domain: &Domain, cutghost: f64) -> bool {
        let rs = &self.run;
        let a = &world.atoms;
        let n = a.len();
        let p = &rs.p;
        let bits = |u: &[[f64; 3]], v: &[[f64; 3]]| {
            u.iter()
                .zip(v)
                .all(|(x, y)| (0..3).all(|c| x[c].to_bits() == y[c].to_bits()))
        };
        rs.ready
            && rs.borders_domain.as_ref() == Some(domain)
            && rs.comm.cutghost.to_bits() == cutghost.to_bits()
            && p.nlocal == n
            && p.x.len() >= n
            && p.radius.len() >= n
            && p.mask.len() >= n
            && p.x.len() == p.radius.len()
            && bits(&p.x[..n], &a.x)
            && p.radius[..n]
                .iter()
                .zip(&a.radius)
                .all(|(x, y)| x.to_bits() == y.to_bits())
            && p.mask[..n] == a.mask[..]
    }

    /// `compute contact/atom`: for each local atom, the number of atoms j with
    /// r_ij ≤ r_i + r_j, counted for pairs whose i is in `group_bit` (both i and j are
    /// incremented), from a fresh half list of the current positions.
    pub fn contact_counts(&self, world: &World, group_bit: u32) -> Vec<f64> {
        let n = world.atoms.len();
        let mut counts = vec![0.0; n];
        let Some(domain) = &world.domain else {
            return counts;
        };
        let (cutneighmax, skin) = if self.run.ready {
            (self.run.cutneighmax, self.run.skin)
        } else {
            let skin = self.skin(world);
            match &self.pair {
                Some(p) => {
                    let mut p = p.clone();
                    match Self::init_pair(
                        &mut p,
                        &self.liggghts_props,
                        world,
                        &self.fixes,
                        self.freeze_bit(),
                        skin,
                    ) {
                        Ok((c, _, _, _)) => (c, skin),
                        Err(_) => return counts,
                    }
                }
                None => return counts,
            }
        };
        let cutghost = cutneighmax.max(world.comm_cutoff);
        // The run's owned and ghost particles when they are those of the current atoms
        // (as LAMMPS's occasional list uses the ghosts it has); otherwise fresh ones.
        let (mut fresh_p, mut fresh_comm) = (Particles::default(), Comm::default());
        let (p, comm) = if self.run_particles_current(world, domain, cutghost) {
            (&self.run.p, &self.run.comm)
        } else {
            fresh_p.load_local(&world.atoms);
            if fresh_comm
                .borders(&mut fresh_p, domain, world.dimension, cutghost)
                .is_err()
            {
                return counts;
            }
            (&fresh_p, &fresh_comm)
        };
        let newton = world.newton_pair;
        let Ok(mut bins) = Bins::setup(
            domain,
            world.dimension,
            cutneighmax,
            cutghost,
            self.neigh.binsize_user,
            newton,
        ) else {
            return counts;
        };
        // Counted as the pairs are found: the list itself is not needed.
        let mut all = vec![0.0; p.nall()];
        let counted = bins.each_listed_pair(p, skin, |i, j, rsq, radsum| {
            if p.mask[i] & group_bit != 0 && rsq <= radsum * radsum {
                all[i] += 1.0;
                all[j] += 1.0;
            }
        });
        if counted.is_err() {
            return counts;
        }
        if newton {
            comm.reverse_counts(&mut all);
        }
        counts.copy_from_slice(&all[..n]);
        counts
    }
}

impl Physics {
    /// `compute ID g coord/atom cutoff rc [group g2]`: for each local atom in `group_bit`,
    /// the number of atoms in `jgroup_bit` (ghost images included) closer than `rc`;
    /// 0 for atoms outside the group. Uses the current positions and the cutoffs of the
    /// last run setup. Errors as LAMMPS: no pair style, or rc longer than the pair cutoff.
    /// Also returns the size of LAMMPS's occasional full list, which LAMMPS's run summary
    /// uses: "Total # of neighbors" = max(pair list size, this) when coord/atom ran last.
    pub fn coord_counts(
        &self,
        world: &World,
        rc: f64,
        group_bit: u32,
        jgroup_bit: u32,
    ) -> Result<(Vec<f64>, usize), Diagnostic> {
        if self.pair.is_none() {
            return Err(Diagnostic::error(
                "Compute coord/atom requires a pair style be defined",
            ));
        }
        if !self.run.ready {
            return Err(Diagnostic::error(
                "compute coord/atom is available after the first run setup",
            ));
        }
        if rc > self.run.cutforce {
            return Err(Diagnostic::error(format!(
                "Compute coord/atom cutoff is longer than pairwise cutoff ({} > {})",
                rc, self.run.cutforce
            )));
        }
        let Some(domain) = &world.domain else {
            return Err(Diagnostic::error(
                "compute coord/atom before the box exists",
            ));
        };
        let mut p = Particles::default();
        p.load_local(&world.atoms);
        let mut comm = Comm::default();
        comm.borders(&mut p, domain, world.dimension, self.run.cutghost)
            .map_err(Diagnostic::error)?;
        let mut bins = Bins::setup(
            domain,
            world.dimension,
            self.run.cutneighmax,
            self.run.cutghost,
            self.neigh.binsize_user,
            false,
        )
        .map_err(Diagnostic::error)?;
        bins.count_within(
            &p,
            rc,
            group_bit,
            jgroup_bit,
            &self.run.cutneighsq,
            world.ntypes,
        )
        .map_err(Diagnostic::error)
    }
}

/// One row of `compute pair/local` (see [`Physics::pair_local`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PairLocalRow {
    pub itag: i64,
    pub jtag: i64,
    /// `dist`
    pub dist: f64,
    /// `force` (= F_ntot, the signed normal force including damping)
    pub force: f64,
    /// `fx fy fz` (normal part only: del·F_ntot/r)
    pub fxyz: [f64; 3],
    /// `p1 .. p12`: tangential force (3), |fs|, rolling force (3), |fr|, twisting torque,
    /// del (3).
    pub p: [f64; 12],
}

impl Physics {
    /// `compute ID g pair/local ... [cutoff type|radius]` for pair granular: one row per
    /// pair with both atoms in `group_bit`, in LAMMPS's row order (a half size list built
    /// from the current positions), with its newton-off de-duplication of own-ghost pairs;
    /// contact history comes from the pair's own list. `cutoff_radius` selects
    /// `cutoff radius` (r < ri+rj) instead of the default `cutoff type`. Like LAMMPS, the
    /// values use the current owned velocities but the ghost velocities of the last
    /// force computation.
    pub fn pair_local(
        &self,
        world: &World,
        group_bit: u32,
        cutoff_radius: bool,
    ) -> Result<Vec<PairLocalRow>, Diagnostic> {
        let Some(PairStyle::Granular(pair)) = &self.pair else {
            return Err(Diagnostic::error(
                "compute pair/local is implemented for pair_style granular only",
            ));
        };
        let rs = &self.run;
        if !rs.ready || rs.list.first.len() != rs.p.nlocal + 1 {
            return Err(Diagnostic::error(
                "compute pair/local is available after a run setup",
            ));
        }
        let p = &rs.p;
        let a = &world.atoms;
        let nlocal = p.nlocal;
        if a.len() != nlocal {
            return Err(Diagnostic::error(
                "atoms changed since the last force computation",
            ));
        }
        let n1 = world.ntypes + 1;
        let dnum = rs.dnum;
        // LAMMPS builds this occasional list at output time: bins of the last rebuild,
        // distances of the current (ghost: last communicated) positions.
        let Some(bins) = &rs.bins else {
            return Err(Diagnostic::error(
                "compute pair/local is available after a run setup",
            ));
        };
        let mut list = NeighList::default();
        bins.build_from_bins(p, rs.skin, usize::MAX, &mut list)
            .map_err(Diagnostic::error)?;
        let vel = |k: usize| -> ([f64; 3], [f64; 3]) {
            if k < nlocal {
                (a.v[k], a.omega[k])
            } else {
                (p.v[k], p.omega[k])
            }
        };
        let mut rows = Vec::new();
        for i in 0..nlocal {
            if p.mask[i] & group_bit == 0 {
                continue;
            }
            let (xi, itag, itype) = (p.x[i], p.tag[i], p.type_[i]);
            for slot in list.first[i]..list.first[i + 1] {
                let j = list.j[slot] as usize;
                if p.mask[j] & group_bit == 0 {
                    continue;
                }
                if !rs.newton && j >= nlocal {
                    let jtag = p.tag[j];
                    let xj = p.x[j];
                    let skip = if itag > jtag {
                        (itag + jtag) % 2 == 0
                    } else if itag < jtag {
                        (itag + jtag) % 2 == 1
                    } else {
                        xj[2] < xi[2]
                            || (xj[2] == xi[2]
                                && (xj[1] < xi[1] || (xj[1] == xi[1] && xj[0] < xi[0])))
                    };
                    if skip {
                        continue;
                    }
                }
                let delx = xi[0] - p.x[j][0];
                let dely = xi[1] - p.x[j][1];
                let delz = xi[2] - p.x[j][2];
                let rsq = delx * delx + dely * dely + delz * delz;
                let jtype = p.type_[j];
                if cutoff_radius {
                    let radsum = p.radius[i] + p.radius[j];
                    if rsq >= radsum * radsum {
                        continue;
                    }
                } else if rsq >= rs.cutsq.get(itype * n1 + jtype).copied().unwrap_or(0.0) {
                    continue;
                }
                let (vi, wi) = vel(i);
                let (vj, wj) = vel(j);
                // The pair's history slot for (i, j) (LAMMPS searches i's pair list).
                let (s0, s1) = (rs.list.first[i], rs.list.first[i + 1]);
                let pslot = (s0..s1).find(|&k| rs.list.j[k] as usize == j);
                let hist = pslot
                    .and_then(|k| rs.hist.get(k * dnum..k * dnum + dnum))
                    .unwrap_or(&[]);
                let s = pair.single(
                    xi,
                    p.x[j],
                    vi,
                    vj,
                    wi,
                    wj,
                    p.radius[i],
                    p.radius[j],
                    p.rmass[i],
                    p.rmass[j],
                    itype,
                    jtype,
                    p.mask[i] & rs.freeze_bit != 0,
                    p.mask[j] & rs.freeze_bit != 0,
                    hist,
                );
                let r = rsq.sqrt();
                rows.push(PairLocalRow {
                    itag,
                    jtag: p.tag[j],
                    dist: r,
                    force: r * s.fforce,
                    fxyz: [delx * s.fforce, dely * s.fforce, delz * s.fforce],
                    p: s.svector,
                });
            }
        }
        Ok(rows)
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
