//! The setup commands: settings (units, box, atom style...), lattice, atoms, groups,
//! `set`/`velocity`, editing commands, data files, and the one argument parser the setup
//! and physics commands share.
//!
//! Each command file holds its support rows (`REGISTRY`) and a `COMMANDS` table pairing
//! each command name with its handler; the engine's dispatch reads [`handler`].

pub mod args;
pub mod change_box;
pub mod comm;
pub mod create;
pub mod create_random;
pub mod datafile;
pub mod edit;
pub mod fixvars;
pub mod group;
pub mod lattice;
pub mod perturb;
pub mod random_park;
pub mod set;
pub mod settings;

use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::script::command::{Command, Env};

/// A setup command's handler.
pub(crate) type Handler = fn(&mut Engine, &Command, &mut Env) -> Result<(), Diagnostic>;

/// `lattice` and `region` keep their state in the engine (the current lattice, the
/// region list mirrored in the world): their handlers live here, their code in
/// lattice.rs and geometry/region.
const STATE_COMMANDS: &[(&str, Handler)] = &[
    ("lattice", |e, c, env| {
        e.lattice = lattice::command(c, &mut e.world, env)?;
        Ok(())
    }),
    ("region", |e, c, env| {
        let domain = e.world.domain.as_ref();
        crate::engine::geometry::region::command(c, &mut e.regions, e.lattice.spacing, domain)?;
        e.world.regions = e.regions.clone();
        region_variables_exist(e, c, env)
    }),
];

/// `Region::init`, which `Domain::add_region` calls at once: the move and rotate
/// variables of the region just defined must exist and be equal-style.
fn region_variables_exist(e: &Engine, c: &Command, env: &Env) -> Result<(), Diagnostic> {
    let Some(id) = c.args.first() else {
        return Ok(());
    };
    let Some(r) = e.regions.iter().find(|r| r.id == id.text) else {
        return Ok(());
    };
    for name in r.variables() {
        let at = c
            .args
            .iter()
            .find(|w| w.text.strip_prefix("v_") == Some(name.as_str()))
            .unwrap_or(&c.name);
        if !env.vars.exists(&name) {
            return Err(args::err_at(at, "Variable name for region does not exist"));
        }
        if !env.vars.is_equal_style(&name) {
            return Err(args::err_at(at, "Variable for region is not equal style"));
        }
    }
    Ok(())
}

/// Every setup command table.
const TABLES: &[&[(&str, Handler)]] = &[
    settings::COMMANDS,
    STATE_COMMANDS,
    change_box::COMMANDS,
    create::COMMANDS,
    set::COMMANDS,
    group::COMMANDS,
    datafile::COMMANDS,
    edit::COMMANDS,
];

/// The handler of setup command `name`, if it is one.
pub(crate) fn handler(name: &str) -> Option<Handler> {
    TABLES
        .iter()
        .flat_map(|t| t.iter())
        .find(|(n, _)| *n == name)
        .map(|&(_, h)| h)
}
