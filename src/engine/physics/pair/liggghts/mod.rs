//! LIGGGHTS-PUBLIC 3.8.0 `pair_style gran model hertz|hooke [tangential history|no_history]
//! [key on|off ...]` with its own contact laws (not LAMMPS's): material properties from
//! `fix property/global` mixed per type pair, damping from the restitution coefficient,
//! the elastic-only Coulomb test, shear += v dt then projected, lever arms r − δ/2.
//!
//! Written from the LIGGGHTS sources as facts (surface_model_default.h,
//! normal_model_hertz.h, normal_model_hooke.h, tangential_model_history.h,
//! tangential_model_no_history.h, global_properties.cpp, pair_gran_base.h); arithmetic is
//! in LIGGGHTS's evaluation order so results agree bit for bit on x86-64 (no FMA).
//!
//! History semantics that differ from LAMMPS: a contact's shear is **not** reset when the
//! pair separates (LIGGGHTS only clears it in `surfacesClose`, which with the default
//! contact distance factor 1 is never called). It survives until the next neighbour
//! rebuild, where only pairs overlapping at build time keep it (as in LAMMPS).
//!
//! Layout: settings.rs (the model words), materials.rs (the per-type-pair tables),
//! contact.rs (the surface model and the order of the models), normal.rs, cohesion.rs,
//! tangential.rs, rolling.rs (one model each), wall.rs (LIGGGHTS's primitive walls);
//! this file holds the pair style itself.

/// Support rows of LIGGGHTS's pair style and its `communicate` command.
pub(crate) const REGISTRY: &[crate::registry::Entry] = {
    use crate::registry::{e, Kind::*, Support::*};
    &[
        e("gran", PairStyle, Partial, "LIGGGHTS 3.8.0 model hertz|hooke|hooke/hysteresis, tangential history|no_history, rolling_friction cdt|epsd|epsd2, cohesion sjkr|sjkr2"),
        e("communicate", Command, Partial, "LIGGGHTS: single vel yes|no; multi refused"),
    ]
};

/// The constructor row of LIGGGHTS's pair style (joined in [`super::STYLES`]).
pub(crate) const STYLES: &[(&str, super::PairNew)] = &[("gran", new_style)];

fn new_style(cmd: &Command, world: &World) -> Result<Box<dyn Pair>, Diagnostic> {
    Ok(Box::new(PairGran::new(
        cmd,
        world.ntypes,
        world.units.nktv2p,
    )?))
}

mod cohesion;
mod contact;
mod hysteresis;
mod materials;
mod normal;
mod rolling;
mod settings;
mod tangential;
mod wall;
mod wall_mesh;

pub use self::contact::{contact, ContactIn, ContactOut};
pub use self::materials::Materials;
pub use self::settings::{
    parse_models, CohesionModel, GranSettings, NormalModel, RollingModel, TangentialModel,
};
pub use self::wall::{add_wall, LiggghtsWall, WallGeom};
pub use self::wall_mesh::{MeshFixes, MeshWall};

use crate::diag::Diagnostic;
use crate::engine::physics::contact::stability::ContactLaw;
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::pair::liggghts_props::Props;
use crate::engine::physics::pair::{ForceCall, Pair, PairInit};
use crate::engine::physics::particles::{ForceAccum, Particles};
use crate::engine::setup::args;
use crate::engine::state::world::World;
use crate::script::command::Command;

/// `pair_style gran ...` with its resolved materials.
#[derive(Clone, Debug)]
pub struct PairGran {
    pub settings: GranSettings,
    pub ntypes: usize,
    /// setflag per (i,j), i ≤ j, from `pair_coeff`.
    pub set: Vec<bool>,
    /// Resolved at run init from the property/global fixes ([`PairGran::resolve`]).
    pub mat: Materials,
    pub nktv2p: f64,
}

impl PairGran {
    /// `pair_style gran model ... `.
    pub fn new(cmd: &Command, ntypes: usize, nktv2p: f64) -> Result<Self, Diagnostic> {
        let a = &cmd.args[1..];
        let (settings, used) = parse_models(a, &cmd.args[0], "pair_style gran")?;
        if let Some(w) = a.get(used) {
            return Err(Diagnostic::error_at(
                w.span,
                format!("Illegal pair_style gran command: unexpected '{}'", w.text),
            )
            .with_help("pair_style gran model hertz|hooke [tangential history|no_history] [limitForce on|off] [tangential_damping on|off]"));
        }
        Ok(PairGran {
            settings,
            ntypes,
            set: vec![false; (ntypes + 1) * (ntypes + 1)],
            mat: Materials::default(),
            nktv2p,
        })
    }

    /// Whether contacts keep history (tangential shear or the epsd rolling torque).
    pub fn history(&self) -> bool {
        self.history_size() > 0
    }

    /// History values per contact slot.
    pub fn history_size(&self) -> usize {
        self.settings.history_size()
    }

    /// `pair_coeff I J` (no further arguments for the gran styles).
    pub fn coeff(&mut self, cmd: &Command, ntypes: usize) -> Result<(), Diagnostic> {
        let a = &cmd.args;
        if a.len() < 2 {
            return Err(args::missing(cmd, "type ranges I J"));
        }
        if let Some(w) = a.get(2) {
            return Err(Diagnostic::error_at(
                w.span,
                "Incorrect args for pair coefficients: pair_style gran takes its parameters from fix property/global",
            ));
        }
        if self.ntypes != ntypes || self.set.len() != (ntypes + 1) * (ntypes + 1) {
            self.ntypes = ntypes;
            self.set = vec![false; (ntypes + 1) * (ntypes + 1)];
        }
        let (ilo, ihi) = args::type_range(&a[0], ntypes)?;
        let (jlo, jhi) = args::type_range(&a[1], ntypes)?;
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.set[i * (ntypes + 1) + j] = true;
                count += 1;
            }
        }
        if count == 0 {
            return Err(Diagnostic::error_at(
                a[1].span,
                "Incorrect args for pair coefficients",
            ));
        }
        Ok(())
    }

    /// Run init: read the materials from the property/global fixes.
    pub fn resolve(
        &mut self,
        props: &Props,
        world: &crate::engine::state::world::World,
    ) -> Result<(), Diagnostic> {
        refuse_2d(world)?;
        if self.history() && world.newton_pair {
            return Err(Diagnostic::error(
                "Pair granular with shear history requires newton pair off",
            )
            .with_help("add `newton off` (LIGGGHTS refuses newton on here)"));
        }
        self.mat = Materials::from_props(
            props,
            world.ntypes,
            world.units.name,
            &self.settings,
            "pair gran",
        )?;
        self.mat.dim2 = world.dimension == 2;
        Ok(())
    }

    /// `init_one` for every pair: cutsq (index i*(n+1)+j), from the largest radii.
    pub fn init(&self, dyn_: &[f64], frz: &[f64]) -> Result<Vec<f64>, Diagnostic> {
        let n = self.ntypes;
        let g = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(0.0);
        let mut cutsq = vec![0.0; (n + 1) * (n + 1)];
        for i in 1..=n {
            for j in i..=n {
                if !self.set.get(i * (n + 1) + j).copied().unwrap_or(false) {
                    return Err(Diagnostic::error(format!(
                        "All pair coeffs are not set (types {i} {j})"
                    ))
                    .with_help("add `pair_coeff * *`"));
                }
                let mut cut = g(dyn_, i) + g(dyn_, j);
                cut = cut.max(g(frz, i) + g(dyn_, j));
                cut = cut.max(g(dyn_, i) + g(frz, j));
                cutsq[i * (n + 1) + j] = cut * cut;
                cutsq[j * (n + 1) + i] = cut * cut;
            }
        }
        Ok(cutsq)
    }
}

impl PairGran {
    /// The pair loop (`PairStyles::Granular::compute_force`): i in list order, j in i's
    /// list. Touching slots get `touch = true` and keep it (and their shear) until the next
    /// rebuild, as LIGGGHTS's contact flags do.
    #[allow(clippy::too_many_arguments)]
    pub fn compute(
        &self,
        p: &Particles,
        list: &NeighList,
        hist: &mut [f64],
        touch: &mut [bool],
        dt: f64,
        shearupdate: bool,
        newton_pair: bool,
        freeze_group_bit: u32,
        acc: &mut ForceAccum,
    ) {
        let nlocal = p.nlocal;
        let hs = self.history_size();
        let mut scratch = [0.0f64; 6];
        for i in 0..nlocal {
            let xi = p.x[i];
            let radi = p.radius[i];
            for slot in list.first[i]..list.first[i + 1] {
                let j = list.j[slot] as usize;
                let delx = xi[0] - p.x[j][0];
                let dely = xi[1] - p.x[j][1];
                let delz = xi[2] - p.x[j][2];
                let rsq = delx * delx + dely * dely + delz * delz;
                let radj = p.radius[j];
                let radsum = radi + radj;
                if rsq >= radsum * radsum {
                    continue;
                }
                let (mi, mj) = (p.rmass[i], p.rmass[j]);
                let mut meff = mi * mj / (mi + mj);
                if p.mask[i] & freeze_group_bit != 0 {
                    meff = mj;
                }
                if p.mask[j] & freeze_group_bit != 0 {
                    meff = mi;
                }
                let c = ContactIn {
                    del: [delx, dely, delz],
                    r: rsq.sqrt(),
                    wall_overlap: 0.0,
                    radi,
                    radj,
                    radsum,
                    vi: p.v[i],
                    vj: p.v[j],
                    wi: p.omega[i],
                    wj: p.omega[j],
                    meff,
                    mi,
                    mj,
                    itype: p.type_[i],
                    jtype: p.type_[j],
                    wall: false,
                };
                let shear: &mut [f64] = if hs > 0 {
                    touch[slot] = true;
                    &mut hist[hs * slot..hs * slot + hs]
                } else {
                    &mut scratch
                };
                let o = contact(
                    &self.settings,
                    &self.mat,
                    self.nktv2p,
                    &c,
                    shear,
                    dt,
                    shearupdate,
                );
                // force_update with relax = 1
                for d in 0..3 {
                    acc.f[i][d] += 1.0 * o.fi[d];
                    acc.torque[i][d] += 1.0 * o.ti[d];
                }
                if newton_pair || j < nlocal {
                    for d in 0..3 {
                        acc.f[j][d] += 1.0 * o.fj[d];
                        acc.torque[j][d] += 1.0 * o.tj[d];
                    }
                }
                acc.tally(i, j, nlocal, newton_pair, o.fi, [delx, dely, delz]);
            }
        }
    }
}

/// `fix ID group property/global ...` (physics.rs forwards it here).
pub fn fix_property_global(
    phys: &mut crate::engine::physics::Physics,
    cmd: &Command,
) -> Result<bool, Diagnostic> {
    let p = crate::engine::physics::pair::liggghts_props::GlobalProperty::parse(cmd)?;
    phys.liggghts_props.add(p, cmd)?;
    Ok(true)
}

/// LIGGGHTS `communicate single vel yes|no` (= `comm_modify vel ...`; `multi` refused).
pub fn communicate(cmd: &Command, comm_vel: &mut bool) -> Result<(), Diagnostic> {
    let a = &cmd.args;
    let Some(mode) = a.first() else {
        return Err(args::missing(cmd, "communicate style (single)"));
    };
    if mode.text != "single" {
        return Err(Diagnostic::error_at(
            mode.span,
            format!(
                "communicate {} is not supported by lmp-rs yet (use single)",
                mode.text
            ),
        ));
    }
    let mut k = 1;
    while k < a.len() {
        let v = a
            .get(k + 1)
            .ok_or_else(|| args::missing(cmd, &format!("value for {}", a[k].text)))?;
        match a[k].text.as_str() {
            "vel" => *comm_vel = args::yes_no(v, "communicate vel")?,
            _ => return Err(args::unknown(&a[k], "communicate", &["vel"])),
        }
        k += 2;
    }
    Ok(())
}

/// The classic LAMMPS granular pair styles, which LIGGGHTS 2.x had and 3.8.0 no longer
/// knows.
const CLASSIC_GRAN: &[&str] = &["gran/hooke", "gran/hooke/history", "gran/hertz/history"];

/// `pair_style gran/hooke|gran/hooke/history|gran/hertz/history ...` in a deck written
/// for LIGGGHTS (`atom_style granular`, LIGGGHTS's name of the style): LIGGGHTS 3.8.0's
/// Force::create_pair refuses it with "Invalid pair style", as it does the old tutorial
/// syntax `pair_style gran/hertz/history kn kt γn γt μ flag`.
pub fn check_pair_style_in_liggghts_deck(
    cmd: &Command,
    granular_atom_style: bool,
) -> Result<(), Diagnostic> {
    let Some(style) = cmd.args.first().filter(|_| cmd.name.text == "pair_style") else {
        return Ok(());
    };
    if granular_atom_style && CLASSIC_GRAN.contains(&style.text.as_str()) {
        return Err(Diagnostic::error_at(style.span, "Invalid pair style").with_help(format!(
            "LIGGGHTS 3.8.0 has no pair style {}: its granular model is `pair_style gran model hertz|hooke ...` (with `atom_style sphere` the deck is read as LAMMPS's)",
            style.text
        )));
    }
    Ok(())
}

/// Whether the deck is a LIGGGHTS deck (LIGGGHTS's pair style, walls or material
/// properties): its runs then print LIGGGHTS's log layout (engine/liggghts_log.rs).
pub fn is_liggghts_deck(phys: &crate::engine::physics::Physics) -> bool {
    phys.pair.as_ref().is_some_and(|p| p.pair().is_liggghts())
        || !phys.liggghts_props.list.is_empty()
        || phys
            .fixes
            .iter()
            .any(|f| f.get::<LiggghtsWall>().is_some() || f.get::<MeshWall>().is_some())
}

/// First line of the header of a deck emitted for LIGGGHTS (`lmp-rs emit --dialect
/// liggghts`): the cli writes `DIR/in.liggghts` with it instead of the LAMMPS note.
pub const EMIT_HEADER_NOTE: &str =
    "LIGGGHTS-PUBLIC 3.8.0 syntax; variables, loops and includes are resolved.";

/// Whether the deck recorded by the emitter (its dry-run engine's physics) can be written
/// for LIGGGHTS as recorded. The recorder writes the commands as given, so a deck in
/// LIGGGHTS syntax goes through unchanged (checked: the emitted in.wall reproduces
/// liggghts's dump byte for byte). LAMMPS-only physics (pair_style granular or gran/*,
/// LAMMPS's fix wall/gran) has no LIGGGHTS equivalent with the same numbers, so it is
/// refused here rather than translated (see lammps_decks/liggghts/README.md).
pub fn check_emit_liggghts(phys: &crate::engine::physics::Physics) -> Result<(), Diagnostic> {
    let help = "LIGGGHTS has other contact formulas (lammps_decks/liggghts/README.md); write the deck with pair_style gran and fix property/global";
    if let Some(what) = phys.pair.as_ref().and_then(|p| p.pair().lammps_only()) {
        return Err(Diagnostic::error(format!(
            "emit --dialect liggghts: {what} has no LIGGGHTS equivalent with the same numbers"
        ))
        .with_help(help));
    }
    for f in &phys.fixes {
        if f.get::<crate::engine::physics::fix::wall_gran::WallGran>()
            .is_some()
        {
            return Err(Diagnostic::error(format!(
                "emit --dialect liggghts: fix {} is LAMMPS's wall/gran, which LIGGGHTS cannot reproduce",
                f.id
            ))
            .with_help(help));
        }
    }
    Ok(())
}

/// 2-d LIGGGHTS runs differ from LAMMPS's outside the contact law: LIGGGHTS gives discs
/// the mass π r² ρ and `fix nve/sphere` the inertia 0.5 m r² by itself. lmp-rs does the
/// same for `atom_style granular` (World::liggghts_atoms); a 2-d deck that uses LIGGGHTS's
/// physics with `atom_style sphere` would get LAMMPS's sphere masses, so it is refused.
pub(super) fn refuse_2d(world: &crate::engine::state::world::World) -> Result<(), Diagnostic> {
    if world.dimension == 2 && !world.liggghts_atoms {
        return Err(Diagnostic::error(
            "2-d LIGGGHTS decks need atom_style granular in lmp-rs",
        )
        .with_help("LIGGGHTS uses disc masses (pi r^2 rho) and disc inertia in 2-d; lmp-rs does so for atom_style granular"));
    }
    Ok(())
}

impl Pair for PairGran {
    fn name(&self) -> &'static str {
        "gran"
    }

    /// LIGGGHTS builds a new pair style: its pair_coeff settings are gone.
    fn restyle(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        *self = PairGran::new(cmd, world.ntypes, world.units.nktv2p)?;
        Ok(())
    }

    fn coeff(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        PairGran::coeff(self, cmd, world.ntypes)
    }

    fn init(&mut self, ctx: &PairInit) -> Result<Vec<f64>, Diagnostic> {
        self.resolve(ctx.props, ctx.world)?;
        PairGran::init(self, ctx.dynamic_radius, ctx.frozen_radius)
    }

    fn compute(&self, mut call: ForceCall) {
        call.half_list(self, PairGran::compute);
    }

    /// hooke/hysteresis's largest overlap (slot 3) keeps its sign in the partner's view,
    /// the rule the third value turns on.
    fn history_layout(&self) -> (usize, bool, bool) {
        let keep_slot3 = self.settings.normal == NormalModel::HookeHysteresis;
        (self.history_size(), false, keep_slot3)
    }

    /// LIGGGHTS derives both of its models from Y*, its hooke stiffness matched to Hertz
    /// at the characteristic velocity: the Hertz bound is a fair estimate.
    fn contact_law(&self, i: usize, j: usize, r_star: f64) -> Option<ContactLaw> {
        let k = i * (self.mat.ntypes + 1) + j;
        let e_star = *self.mat.yeff.get(k)?;
        Some(ContactLaw::Hertz { e_star, r_star })
    }

    fn is_liggghts(&self) -> bool {
        true
    }

    fn lammps_only(&self) -> Option<&'static str> {
        None
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn clone_box(&self) -> Box<dyn Pair> {
        Box::new(self.clone())
    }
}
