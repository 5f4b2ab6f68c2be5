//! The time-integration and force-modifying fixes of the physics side, with LAMMPS 2021
//! semantics, one file per style: `nve/sphere`, `nve`, `enforce2d`, `setforce`,
//! `aveforce`, `move`, `freeze`, `viscous`, `gravity`, `balance`, `pour`, `wall/gran`
//! (wall_gran.rs + wall_gran/), `wall/gran/region` (wall_gran_region.rs), and LIGGGHTS's
//! `particletemplate/sphere`, `particledistribution/discrete`, `insert/pack` and
//! `insert/rate/region` (insert.rs + insert_pack.rs + insert_rate_region.rs),
//! `insert/stream` (insert_stream.rs + insert_stream_step.rs),
//! `check/timestep/gran` and `mesh/surface`, `mesh/surface/planar` (mesh_surface.rs),
//! `deform` (orthogonal boxes).
//!
//! Each style is one type implementing [`FixStyle`] in its own file, with its registry
//! row and its parser; [`Fix`] holds the fix's ID, group and that type, and the run loop
//! calls the hooks through the trait (LAMMPS's `Fix` virtuals: every hook a style does
//! not override does nothing). A new style is one file plus its line in [`PARSERS`],
//! [`STYLES`] and [`REGISTRIES`].

pub mod adapt;
mod aveforce;
mod balance;
pub mod check_timestep_gran;
pub mod deform;
pub mod deposit;
pub mod distribution_discrete;
mod enforce2d;
mod freeze;
mod gravity;
pub mod heat_gran;
pub mod insert;
pub mod insert_pack;
mod insert_rate_region;
mod insert_region;
pub mod insert_stream;
pub mod mesh_surface;
mod move_;
pub mod move_mesh;
mod nve;
mod nve_sphere;
pub mod pour;
mod setforce;
pub mod template_sphere;
mod vars;
mod viscous;
pub mod wall_gran;
pub mod wall_gran_region;

use std::any::Any;

pub use self::freeze::Freeze;
pub use self::gravity::{Gravity, GravitySpec};
pub use self::move_::{MoveStyle, MoveVars};
use self::vars::xyz_or_null;
pub use self::vars::{FixVars, NoVars, VarArg, VarStyle};
use crate::diag::Diagnostic;
use crate::engine::physics::restart::FixState;
use crate::engine::setup::args;
use crate::engine::state::system::{Atoms, Domain};
use crate::engine::state::world::World;
use crate::script::command::{Command, Word};

/// Per-atom loops split into rayon tasks of at least this many atoms (scheduling costs
/// microseconds; small systems stay on one thread).
const PAR_MIN_ATOMS: usize = 2048;

/// What an integration hook reads besides the atoms.
#[derive(Clone, Copy)]
pub struct StepInfo<'a> {
    pub ntimestep: i64,
    pub dt: f64,
    /// The unit style's force-to-velocity factor.
    pub ftm2v: f64,
    pub domain: Option<&'a Domain>,
}

impl StepInfo<'_> {
    /// Half a step of force on velocity, as LAMMPS's dtf.
    pub fn dtf(&self) -> f64 {
        0.5 * self.dt * self.ftm2v
    }
}

/// What a post_force hook reads besides the atoms.
#[derive(Clone, Copy, Debug)]
pub struct ForceStep {
    pub group_bit: u32,
    pub ntimestep: i64,
    /// The run setup's call: no history increments.
    pub setup: bool,
}

/// Where a fix stands in a step's force phase: the 2-D kernel may skip the first
/// `enforce2d` when only integrators come before it (verlet/step.rs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepRole {
    /// Integrates only (nve, nve/sphere, move): reads no force before the pair's.
    Integrator,
    /// `fix enforce2d`.
    Enforce2d,
    /// Anything else.
    Other,
}

/// One fix style: LAMMPS's `Fix` hooks, each a no-op unless the style overrides it.
pub trait FixStyle: std::fmt::Debug + Send + Sync {
    /// Per-run init: checks and local-order data.
    fn init(&mut self, _world: &World, _group_bit: u32) -> Result<(), Diagnostic> {
        Ok(())
    }

    fn initial_integrate(&mut self, _atoms: &mut Atoms, _group_bit: u32, _step: &StepInfo) {}

    /// post_force; also run by the setup of each run (`setup` = true: no history
    /// increments) when [`FixStyle::post_force_in_setup`].
    fn post_force(&mut self, _atoms: &mut Atoms, _at: &ForceStep) -> Result<(), Diagnostic> {
        Ok(())
    }

    /// Whether this fix has a setup() that re-runs post_force.
    fn post_force_in_setup(&self) -> bool {
        false
    }

    /// The second half-kick, `dtf` = ½·dt·ftm2v.
    fn final_integrate(&mut self, _atoms: &mut Atoms, _group_bit: u32, _dtf: f64) {}

    /// Atoms were appended (fix pour): extend local-order data with what LAMMPS's
    /// `create_attribute` gives a new atom.
    fn atoms_added(&mut self, _atoms: &Atoms) {}

    /// Reorder local-order data after atoms were permuted (new k = old `perm[k]`).
    fn permute(&mut self, _perm: &[usize]) {}

    /// After every neighbour-list rebuild (run setup and reneighbouring steps), with the
    /// atoms in their new order and the neighbour skin (LIGGGHTS's mesh neighbour lists).
    fn post_rebuild(&mut self, _atoms: &Atoms, _group_bit: u32, _skin: f64) {}

    /// New atom IDs in the current local order (delete_atoms compress).
    fn retag(&mut self, _tags: &[i64]) {}

    /// Global scalar (`f_ID`), where LAMMPS defines one.
    fn scalar(&self) -> Option<f64> {
        None
    }

    /// Global vector element (`f_ID[i]`, 1-based), where LAMMPS defines one.
    fn vector(&self, _i: usize) -> Option<f64> {
        None
    }

    /// Whether [`FixStyle::update_vars`] has anything to do (`v_` arguments).
    fn has_vars(&self) -> bool {
        false
    }

    /// The init check of the `v_` arguments (FixMove::init and the like): each exists
    /// with a style the fix can use, even when no step will evaluate it (`run 0`).
    fn check_vars(&self, _world: &World, _vars: &dyn FixVars) -> Result<(), Diagnostic> {
        Ok(())
    }

    /// Evaluate the `v_` arguments for the hook about to run (`initial`: the
    /// initial_integrate; otherwise post_force), as LAMMPS does inside it.
    fn update_vars(
        &mut self,
        _world: &mut World,
        _vars: &mut dyn FixVars,
        _initial: bool,
    ) -> Result<(), Diagnostic> {
        Ok(())
    }

    /// The equal-style variables this fix needs each step (dynamic regions).
    fn step_variables(&self) -> Vec<String> {
        Vec::new()
    }

    /// Values of [`FixStyle::step_variables`] for the step about to be computed.
    fn set_step_variables(&mut self, _values: &[(String, f64)]) {}

    /// The state `write_restart` keeps (LAMMPS's `write_restart` of the fix).
    fn save_restart(&self, _state: &mut FixState) {}

    /// The state back from a restart file.
    fn load_restart(&mut self, _state: &FixState) {}

    fn step_role(&self) -> StepRole {
        StepRole::Other
    }

    /// This step must rebuild the neighbour lists (the fix's next_reneighbor).
    fn forces_reneighbor(&self, _ntimestep: i64) -> bool {
        false
    }

    /// For the fixes that look another up by style (pour reads gravity, run setup
    /// resolves LIGGGHTS walls): LAMMPS's `modify->get_fix_by_style`.
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
    fn clone_box(&self) -> Box<dyn FixStyle>;
}

/// The [`FixStyle::as_any`], [`FixStyle::as_any_mut`] and [`FixStyle::clone_box`] of a
/// `Clone` style.
macro_rules! fix_style_any {
    () => {
        fn as_any(&self) -> &dyn std::any::Any {
            self
        }
        fn as_any_mut(&mut self) -> &mut dyn std::any::Any {
            self
        }
        fn clone_box(&self) -> Box<dyn crate::engine::physics::fix::FixStyle> {
            Box::new(self.clone())
        }
    };
}
pub(crate) use fix_style_any;

#[derive(Debug)]
pub struct Fix {
    pub id: String,
    pub group_bit: u32,
    pub style: String,
    /// The style's own state and hooks.
    pub imp: Box<dyn FixStyle>,
}

impl Clone for Fix {
    fn clone(&self) -> Self {
        Fix {
            id: self.id.clone(),
            group_bit: self.group_bit,
            style: self.style.clone(),
            imp: self.imp.clone_box(),
        }
    }
}

/// Styles this side implements.
pub const STYLES: &[&str] = &[
    "nve/sphere",
    "nve",
    "enforce2d",
    "setforce",
    "move",
    "freeze",
    "viscous",
    "gravity",
    "aveforce",
    "wall/gran",
    "wall/gran/region",
    "balance",
    "deform",
];

/// The arguments of `fix ID group style args...` a style's parser reads.
pub(super) struct Args<'a> {
    cmd: &'a Command,
    world: &'a World,
    style: &'a Word,
    /// The arguments after the style.
    rest: &'a [Word],
    group_bit: u32,
}

impl Args<'_> {
    /// Error at `rest[k]` if the command has it (the style takes no more arguments).
    fn no_more(&self, k: usize) -> Result<(), Diagnostic> {
        match self.rest.get(k) {
            Some(w) => Err(Diagnostic::error_at(
                w.span,
                format!(
                    "Illegal fix {} command: unexpected argument '{}'",
                    self.style.text, w.text
                ),
            )),
            None => Ok(()),
        }
    }
}

/// The support rows of the fix styles above, each declared beside its code.
pub(crate) const REGISTRIES: &[&[crate::registry::Entry]] = &[
    nve_sphere::REGISTRY,
    nve::REGISTRY,
    enforce2d::REGISTRY,
    freeze::REGISTRY,
    viscous::REGISTRY,
    setforce::REGISTRY,
    aveforce::REGISTRY,
    gravity::REGISTRY,
    move_::REGISTRY,
    pour::REGISTRY,
    deposit::REGISTRY,
    balance::REGISTRY,
    template_sphere::REGISTRY,
    distribution_discrete::REGISTRY,
    insert_pack::REGISTRY,
    insert_rate_region::REGISTRY,
    insert_stream::REGISTRY,
    check_timestep_gran::REGISTRY,
    mesh_surface::REGISTRY,
    move_mesh::REGISTRY,
    heat_gran::REGISTRY,
    adapt::REGISTRY,
    deform::REGISTRY,
];

type Parser = fn(&Args) -> Result<Box<dyn FixStyle>, Diagnostic>;

/// Style name → parser, for [`STYLES`] (the `REGISTRY` rows sit beside each parser).
const PARSERS: &[(&str, Parser)] = &[
    ("nve/sphere", nve_sphere::parse),
    ("nve", nve::parse),
    ("enforce2d", enforce2d::parse),
    ("setforce", setforce::parse),
    ("move", move_::parse),
    ("freeze", freeze::parse),
    ("viscous", viscous::parse),
    ("gravity", gravity::parse),
    ("aveforce", aveforce::parse),
    ("wall/gran", wall_gran::parse),
    ("wall/gran/region", wall_gran_region::parse),
    ("balance", balance::parse),
    ("deform", deform::parse),
];

impl Fix {
    /// Parse `fix ID group style args...` for one of [`STYLES`].
    pub fn parse(cmd: &Command, world: &World) -> Result<Fix, Diagnostic> {
        let a = &cmd.args;
        let id = a.first().ok_or_else(|| args::missing(cmd, "fix ID"))?;
        let group = a.get(1).ok_or_else(|| args::missing(cmd, "group ID"))?;
        let style = a.get(2).ok_or_else(|| args::missing(cmd, "fix style"))?;
        if !id.text.chars().all(|c| c.is_alphanumeric() || c == '_') {
            return Err(Diagnostic::error_at(
                id.span,
                "Fix ID must be alphanumeric or underscore characters",
            ));
        }
        let group_bit = args::group_bit(world, group)?;
        if world.domain.is_none() {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Fix command before simulation box is defined",
            ));
        }
        let Some(&(_, parse)) = PARSERS.iter().find(|(name, _)| *name == style.text) else {
            return Err(args::unknown(style, "fix (physics)", STYLES));
        };
        let imp = parse(&Args {
            cmd,
            world,
            style,
            rest: &a[3..],
            group_bit,
        })?;
        Ok(Fix {
            id: id.text.clone(),
            group_bit,
            style: style.text.clone(),
            imp,
        })
    }

    /// The style as type `T`, if it is one (`fix pour`, `fix gravity`, ...).
    pub fn get<T: 'static>(&self) -> Option<&T> {
        self.imp.as_any().downcast_ref::<T>()
    }

    pub fn get_mut<T: 'static>(&mut self) -> Option<&mut T> {
        self.imp.as_any_mut().downcast_mut::<T>()
    }

    pub fn update_vars(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        initial: bool,
    ) -> Result<(), Diagnostic> {
        self.imp.update_vars(world, vars, initial)
    }

    pub fn has_vars(&self) -> bool {
        self.imp.has_vars()
    }

    pub fn check_vars(&self, world: &World, vars: &dyn FixVars) -> Result<(), Diagnostic> {
        self.imp.check_vars(world, vars)
    }

    pub fn init(&mut self, world: &World) -> Result<(), Diagnostic> {
        self.imp.init(world, self.group_bit)
    }

    pub fn atoms_added(&mut self, atoms: &Atoms) {
        self.imp.atoms_added(atoms)
    }

    pub fn permute(&mut self, perm: &[usize]) {
        self.imp.permute(perm)
    }

    pub fn post_rebuild(&mut self, atoms: &Atoms, skin: f64) {
        self.imp.post_rebuild(atoms, self.group_bit, skin)
    }

    pub fn initial_integrate(
        &mut self,
        atoms: &mut Atoms,
        ntimestep: i64,
        dt: f64,
        ftm2v: f64,
        domain: Option<&Domain>,
    ) {
        let step = StepInfo {
            ntimestep,
            dt,
            ftm2v,
            domain,
        };
        self.imp.initial_integrate(atoms, self.group_bit, &step)
    }

    pub fn post_force(
        &mut self,
        atoms: &mut Atoms,
        ntimestep: i64,
        setup: bool,
    ) -> Result<(), Diagnostic> {
        let at = ForceStep {
            group_bit: self.group_bit,
            ntimestep,
            setup,
        };
        self.imp.post_force(atoms, &at)
    }

    pub fn post_force_in_setup(&self) -> bool {
        self.imp.post_force_in_setup()
    }

    pub fn final_integrate(&mut self, atoms: &mut Atoms, dt: f64, ftm2v: f64) {
        self.imp
            .final_integrate(atoms, self.group_bit, 0.5 * dt * ftm2v)
    }

    pub fn scalar(&self) -> Option<f64> {
        self.imp.scalar()
    }

    pub fn vector(&self, i: usize) -> Option<f64> {
        self.imp.vector(i)
    }

    pub fn step_variables(&self) -> Vec<String> {
        self.imp.step_variables()
    }

    pub fn retag(&mut self, tags: &[i64]) {
        self.imp.retag(tags)
    }

    pub fn set_step_variables(&mut self, values: &[(String, f64)]) {
        self.imp.set_step_variables(values)
    }
}

#[cfg(test)]
mod tests {
    use super::{PARSERS, REGISTRIES, STYLES};

    /// The rows beside the code are the registry's (the same text wherever it is joined).
    #[test]
    fn rows_match_the_registry() {
        for row in REGISTRIES.iter().flat_map(|r| r.iter()) {
            let found = crate::registry::entries().into_iter().any(|e| {
                e.name == row.name
                    && e.kind == row.kind
                    && e.support == row.support
                    && e.note == row.note
            });
            assert!(found, "{} is not in the registry", row.name);
        }
    }

    #[test]
    fn every_style_has_a_parser() {
        let names: Vec<&str> = PARSERS.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, STYLES);
    }
}
