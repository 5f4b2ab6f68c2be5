//! The time-integration and force-modifying fixes of the physics side, with LAMMPS 2021
//! semantics, one file per style: `nve/sphere`, `nve`, `enforce2d`, `setforce`,
//! `aveforce`, `move`, `freeze`, `viscous`, `gravity`, `balance`, `pour`, `wall/gran`
//! (wall_gran.rs + wall_gran/), `wall/gran/region` (wall_gran_region.rs). [`Fix`] holds
//! the fix's ID, group and [`FixKind`]; its hooks dispatch to the style's file.

mod aveforce;
mod balance;
mod enforce2d;
mod freeze;
mod gravity;
mod move_;
mod nve;
mod nve_sphere;
pub mod pour;
mod setforce;
mod vars;
mod viscous;
pub mod wall_gran;
pub mod wall_gran_region;

use std::collections::HashMap;

pub use self::gravity::GravitySpec;
pub use self::move_::{MoveStyle, MoveVars};
use self::vars::xyz_or_null;
pub use self::vars::{FixVars, NoVars, VarArg, VarStyle};
use crate::diag::Diagnostic;
use crate::engine::setup::args;
use crate::engine::state::system::{Atoms, Domain};
use crate::engine::state::world::World;
use crate::script::command::{Command, Word};

/// Per-atom loops split into rayon tasks of at least this many atoms (scheduling costs
/// microseconds; small systems stay on one thread).
const PAR_MIN_ATOMS: usize = 2048;

#[derive(Clone, Debug)]
pub enum FixKind {
    /// Inertia prefactor 0.4, or 0.5 with `disc`.
    NveSphere {
        inertia: f64,
    },
    Nve,
    Enforce2d,
    SetForce {
        value: [Option<f64>; 3],
        /// `v_name` components (equal- or atom-style), evaluated at each post_force.
        vars: [Option<VarArg>; 3],
        foriginal: [f64; 3],
    },
    Move {
        style: MoveStyle,
        time_origin: i64,
        /// Unwrapped position at creation, by atom tag (LAMMPS `xoriginal`).
        x0_by_tag: HashMap<i64, [f64; 3]>,
        /// The same in the current local order (rebuilt at run setup, permuted on sort).
        x0: Vec<[f64; 3]>,
    },
    Freeze {
        foriginal: [f64; 3],
    },
    /// Drag coefficient per type (index 0 unused).
    Viscous {
        gamma: Vec<f64>,
    },
    /// Sets each non-NULL component to the group average plus the value; `fsum` is the
    /// group's total force before the change (the fix's global vector).
    AveForce {
        value: [Option<f64>; 3],
        /// `v_name` components (equal-style), evaluated at each post_force.
        vars: [Option<VarArg>; 3],
        fsum: [f64; 3],
    },
    WallGran(Box<wall_gran::WallGran>),
    WallGranRegion(Box<wall_gran_region::WallGranRegion>),
    /// `fix balance`: moves work between MPI ranks, so nothing to do on one process;
    /// its scalar (the imbalance factor after the last rebalance) stays 0 because with
    /// one rank LAMMPS never computes one. It still forces a reneighbouring every
    /// `nevery` steps (its next_reneighbor), which moves the atom sort.
    Balance {
        nevery: i64,
    },
    /// LIGGGHTS `wall/gran model ... primitive` (built by physics.rs, see pair/liggghts/wall.rs).
    LiggghtsWall(Box<super::pair::liggghts::LiggghtsWall>),
    /// Constant acceleration (xacc, yacc, zacc); `egrav` is the scalar (potential energy).
    Gravity {
        acc: [f64; 3],
        egrav: f64,
        /// With `v_` arguments: the arguments, re-evaluated at each post_force.
        spec: Option<Box<GravitySpec>>,
    },
    /// Particle insertion (built by physics.rs from the regions, see pour.rs).
    Pour(Box<pour::Pour>),
}

#[derive(Clone, Debug)]
pub struct Fix {
    pub id: String,
    pub group_bit: u32,
    pub style: String,
    pub kind: FixKind,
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
    balance::REGISTRY,
];

type Parser = fn(&Args) -> Result<FixKind, Diagnostic>;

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
    ("wall/gran", parse_wall_gran),
    ("wall/gran/region", parse_wall_gran_region),
    ("balance", balance::parse),
];

fn parse_wall_gran(a: &Args) -> Result<FixKind, Diagnostic> {
    Ok(FixKind::WallGran(Box::new(wall_gran::WallGran::parse(
        a.cmd, a.world, a.rest,
    )?)))
}

fn parse_wall_gran_region(a: &Args) -> Result<FixKind, Diagnostic> {
    Ok(FixKind::WallGranRegion(Box::new(
        wall_gran_region::WallGranRegion::parse(a.cmd, a.world, a.rest)?,
    )))
}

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
        let kind = parse(&Args {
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
            kind,
        })
    }

    /// Evaluate the fix's `v_` arguments for the hook about to run (`initial`: the
    /// initial_integrate of fix move; otherwise post_force), as LAMMPS does inside it.
    pub fn update_vars(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        initial: bool,
    ) -> Result<(), Diagnostic> {
        match &mut self.kind {
            FixKind::SetForce { vars: v, .. } if !initial => {
                for a in v.iter_mut().flatten() {
                    a.evaluate(world, vars, "setforce", true)?;
                }
            }
            FixKind::AveForce { vars: v, .. } if !initial => {
                for a in v.iter_mut().flatten() {
                    a.evaluate(world, vars, "aveforce", false)?;
                }
            }
            FixKind::Gravity {
                acc,
                spec: Some(spec),
                ..
            } if !initial => gravity::update_vars(acc, spec, world, vars)?,
            FixKind::Move {
                style: MoveStyle::Variable(mv),
                ..
            } if initial => move_::update_vars(mv, world, vars)?,
            _ => {}
        }
        Ok(())
    }

    /// Whether [`Fix::update_vars`] has anything to do (a fix with `v_` arguments).
    pub fn has_vars(&self) -> bool {
        match &self.kind {
            FixKind::SetForce { vars, .. } | FixKind::AveForce { vars, .. } => {
                vars.iter().any(Option::is_some)
            }
            FixKind::Gravity { spec, .. } => spec.is_some(),
            FixKind::Move { style, .. } => matches!(style, MoveStyle::Variable(_)),
            _ => false,
        }
    }

    /// Per-run init: re-derive local-order data.
    pub fn init(&mut self, world: &World) -> Result<(), Diagnostic> {
        match &mut self.kind {
            FixKind::WallGran(w) => w.init(world),
            FixKind::WallGranRegion(w) => w.init(world)?,
            FixKind::NveSphere { .. } => nve_sphere::init(world, self.group_bit)?,
            FixKind::Move { x0_by_tag, x0, .. } => move_::init(x0_by_tag, x0, world),
            _ => {}
        }
        Ok(())
    }

    /// Atoms were appended to `atoms` (fix pour): extend local-order data with what
    /// LAMMPS's `create_attribute` gives a new atom (zero wall history, x as xoriginal).
    pub fn atoms_added(&mut self, atoms: &Atoms) {
        match &mut self.kind {
            FixKind::WallGran(w) => w.atoms_added(&atoms.tag),
            FixKind::LiggghtsWall(w) => w.atoms_added(&atoms.tag),
            FixKind::Move { x0, .. } if x0.len() <= atoms.len() => {
                let from = x0.len();
                x0.extend_from_slice(&atoms.x[from..]);
            }
            _ => {}
        }
    }

    /// Reorder local-order data after atoms were permuted (new k = old `perm[k]`).
    pub fn permute(&mut self, perm: &[usize]) {
        if let FixKind::WallGran(w) = &mut self.kind {
            w.permute(perm);
        }
        if let FixKind::LiggghtsWall(w) = &mut self.kind {
            w.permute(perm);
        }
        if let FixKind::WallGranRegion(w) = &mut self.kind {
            w.permute(perm);
        }
        if let FixKind::Move { x0, .. } = &mut self.kind {
            let old = std::mem::take(x0);
            x0.extend(
                perm.iter()
                    .map(|&i| old.get(i).copied().unwrap_or([0.0; 3])),
            );
        }
    }

    pub fn initial_integrate(
        &mut self,
        atoms: &mut Atoms,
        ntimestep: i64,
        dt: f64,
        ftm2v: f64,
        domain: Option<&Domain>,
    ) {
        let dtv = dt;
        let dtf = 0.5 * dt * ftm2v;
        let bit = self.group_bit;
        let n = atoms.len();
        match &self.kind {
            FixKind::NveSphere { inertia } => {
                nve_sphere::initial_integrate(inertia, atoms, bit, dtv, dtf)
            }
            FixKind::Nve => nve::initial_integrate(atoms, bit, n, dtv, dtf),
            FixKind::Move {
                style,
                time_origin,
                x0,
                ..
            } => move_::initial_integrate(
                style,
                *time_origin,
                x0,
                atoms,
                ntimestep,
                (dt, dtv, dtf),
                bit,
                domain,
            ),
            _ => {}
        }
    }

    /// post_force (also run by the setup of each run, `setup` = true: no history
    /// increments).
    pub fn post_force(
        &mut self,
        atoms: &mut Atoms,
        ntimestep: i64,
        setup: bool,
    ) -> Result<(), Diagnostic> {
        let bit = self.group_bit;
        let n = atoms.len();
        match &mut self.kind {
            FixKind::WallGran(w) => w.post_force(atoms, bit, ntimestep, setup),
            FixKind::WallGranRegion(w) => w.post_force(atoms, bit, ntimestep, setup)?,
            FixKind::LiggghtsWall(w) => w.post_force(atoms, bit, setup),
            FixKind::Enforce2d => enforce2d::post_force(atoms, bit),
            FixKind::SetForce {
                value,
                vars,
                foriginal,
            } => setforce::post_force(value, vars, foriginal, atoms, bit, n),
            FixKind::Freeze { foriginal } => freeze::post_force(foriginal, atoms, bit, n),
            FixKind::AveForce { value, vars, fsum } => {
                aveforce::post_force(value, vars, fsum, atoms, bit, n)
            }
            FixKind::Gravity { acc, egrav, .. } => gravity::post_force(acc, egrav, atoms, bit, n),
            FixKind::Viscous { gamma } => viscous::post_force(gamma, atoms, bit, n),
            _ => {}
        }
        Ok(())
    }

    /// Whether this fix has a setup() that re-runs post_force.
    pub fn post_force_in_setup(&self) -> bool {
        matches!(
            self.kind,
            FixKind::Enforce2d
                | FixKind::SetForce { .. }
                | FixKind::Freeze { .. }
                | FixKind::Viscous { .. }
                | FixKind::Gravity { .. }
                | FixKind::AveForce { .. }
                | FixKind::WallGran(_)
                | FixKind::WallGranRegion(_)
                | FixKind::LiggghtsWall(_)
        )
    }

    pub fn final_integrate(&mut self, atoms: &mut Atoms, dt: f64, ftm2v: f64) {
        let dtf = 0.5 * dt * ftm2v;
        let bit = self.group_bit;
        let n = atoms.len();
        match &self.kind {
            FixKind::NveSphere { inertia } => nve_sphere::final_integrate(inertia, atoms, bit, dtf),
            FixKind::Nve => nve::final_integrate(atoms, bit, n, dtf),
            FixKind::Move { style, .. } => move_::final_integrate(style, atoms, bit, n, dtf),
            _ => {}
        }
    }

    /// Global scalar of the fix (`f_ID`), where LAMMPS defines one.
    pub fn scalar(&self) -> Option<f64> {
        match &self.kind {
            FixKind::Gravity { egrav, .. } => Some(*egrav),
            FixKind::Balance { .. } => Some(0.0),
            _ => None,
        }
    }

    /// Global vector of the fix (`f_ID[i]`, 1-based), where LAMMPS defines one.
    pub fn vector(&self, i: usize) -> Option<f64> {
        match &self.kind {
            FixKind::SetForce { foriginal, .. }
            | FixKind::Freeze { foriginal }
            | FixKind::AveForce {
                fsum: foriginal, ..
            } => foriginal.get(i.checked_sub(1)?).copied(),
            _ => None,
        }
    }

    /// The equal-style variables this fix needs each step (dynamic regions).
    pub fn step_variables(&self) -> Vec<String> {
        match &self.kind {
            FixKind::WallGranRegion(w) => w.variables(),
            _ => Vec::new(),
        }
    }

    /// New atom IDs in the current local order (delete_atoms compress).
    pub fn retag(&mut self, tags: &[i64]) {
        match &mut self.kind {
            FixKind::WallGran(w) => w.retag(tags),
            FixKind::WallGranRegion(w) => w.retag(tags),
            _ => {}
        }
    }

    /// Values of [`Fix::step_variables`] for the step about to be computed.
    pub fn set_step_variables(&mut self, values: &[(String, f64)]) {
        if let FixKind::WallGranRegion(w) = &mut self.kind {
            w.set_values(values);
        }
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
