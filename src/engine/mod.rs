//! The native DEM engine: executes the commands of a deck with LAMMPS's semantics.
//!
//! The setup and output side lives here (units, box, lattice, regions, atoms, groups,
//! `set`, `velocity`, computes, thermo, dumps, `run`); forces, neighbour lists, fixes
//! and the Verlet step are in [`physics`], driven through its small API.
//!
//! Use: `let mut e = Engine::new(dry_run)`, then hand every command the interpreter does
//! not handle itself to [`Executor::execute`]; `e` is also the [`EvalContext`] for
//! variables. `dry_run` (the `check` subcommand) validates everything and builds each
//! run's physics setup, but integrates nothing and writes no dump files.
//!
//! Per run (run.rs): physics `setup` (unless `pre no`), then dumps and the thermo header
//! and line at the first step, then `step` N times with [`physics::ForceFlags`] asking
//! for the global virial on output steps that evaluate a pressure compute and for the
//! per-atom virial on those that evaluate `stress/atom` (all of them at setup, as
//! LAMMPS's `addstep_compute_all`). Computes are evaluated at output time and cached
//! for the rest of that step (variables between runs reuse them, like LAMMPS).

pub mod args;
pub mod atomfield;
pub mod change_box;
pub mod compute;
pub mod create;
pub mod datafile;
pub use output::dump; // SHIM(#15): old path
pub mod edit;
pub mod fixvars;
pub mod group;
pub mod lattice;
pub mod output;
pub mod physics;
pub mod region;
pub use output::restart; // SHIM(#15): old path
pub mod guards;
pub use guards as robust; // SHIM(#15): old path
pub mod run;
pub mod set;
pub mod support;
pub mod system;
pub use output::thermo; // SHIM(#15): old path
pub mod world;

use std::time::Instant;

use self::args::{err_at, illegal, parse_f64, parse_i64};
use self::compute::{Compute, ComputeStyle};
use self::dump::Dump;
use self::lattice::Lattice;
use self::physics::Physics;
use self::region::Region;
use self::system::{Face, Units};
use self::thermo::Thermo;
use self::world::World;
use crate::command::{Command, Env, EvalContext, Executor, Flow};
use crate::diag::Diagnostic;

/// The engine: world state, physics, and the output machinery.
pub struct Engine {
    pub world: World,
    pub physics: Physics,
    pub(crate) dry_run: bool,
    /// `atom_style` given (only `sphere` is accepted).
    pub(crate) atom_style: Option<String>,
    pub(crate) boundary: [[Face; 2]; 3],
    pub lattice: Lattice,
    pub regions: Vec<Region>,
    pub computes: Vec<Compute>,
    pub dumps: Vec<Dump>,
    pub(crate) thermo: Thermo,
    pub(crate) thermo_every: i64,
    /// Elapsed simulated time up to `atimestep` (LAMMPS `update->atime`).
    pub(crate) atime: f64,
    pub(crate) atimestep: i64,
    pub(crate) firststep: i64,
    pub(crate) laststep: i64,
    pub(crate) beginstep: i64,
    pub(crate) endstep: i64,
    /// A run with setup has happened (so `run ... pre no` may skip it).
    pub(crate) first_run_done: bool,
    pub(crate) in_run: bool,
    pub(crate) in_setup_output: bool,
    pub(crate) virial_global_step: Option<i64>,
    pub(crate) virial_atom_step: Option<i64>,
    pub(crate) run_timer: Option<Instant>,
    pub(crate) started: Instant,
    pub(crate) newton_bond: bool,
    /// LAMMPS `atom->natoms`: the count thermo's lost-atom check compares against.
    pub(crate) natoms_ref: usize,
    pub(crate) lost_warned: bool,
    /// The timestep is the unit style's default (no `timestep` since `units`).
    pub(crate) dt_default: bool,
    /// A `thermo_modify` since the last `thermo_style` (LAMMPS warns when it is lost).
    pub(crate) thermo_modified: bool,
    /// Temperature compute of thermo's temp/ke/etotal (`thermo_modify temp`).
    pub(crate) thermo_temp_id: String,
    /// Counts `pair_style` commands: each makes a new pair object, whose neighbour
    /// request LAMMPS sees as new (it reprints "Neighbor list info").
    pub(crate) pair_instance: u64,
    /// Serial number of the last compute defined (same purpose, for computes).
    pub(crate) compute_serial: u64,
    /// The neighbour requests of the last "Neighbor list info" block.
    pub(crate) neigh_printed: run::NeighSignature,
    /// `restart N file [file2]` (restart.rs).
    pub(crate) restart_schedule: Option<restart::Schedule>,
    /// Critical-timestep and NaN guards (robust.rs).
    pub(crate) guards: robust::Guards,
    /// A fix's variable is being evaluated inside a step (physics moved out, fixvars.rs).
    pub(crate) in_fix_vars: bool,
    /// `group ID dynamic ...`: LAMMPS's internal fixes GROUP_ID (group.rs).
    pub(crate) dynamic_groups: Vec<group::Dynamic>,
}

impl Engine {
    pub fn new(dry_run: bool) -> Self {
        let mut e = Engine {
            world: World::new(),
            physics: Physics::new(),
            dry_run,
            atom_style: None,
            boundary: [[Face::Periodic; 2]; 3],
            lattice: Lattice::none(1.0),
            regions: Vec::new(),
            computes: Vec::new(),
            dumps: Vec::new(),
            thermo: Thermo::one(),
            thermo_every: 0,
            atime: 0.0,
            atimestep: 0,
            firststep: 0,
            laststep: 0,
            beginstep: 0,
            endstep: 0,
            first_run_done: false,
            in_run: false,
            in_setup_output: false,
            virial_global_step: None,
            virial_atom_step: None,
            run_timer: None,
            started: Instant::now(),
            newton_bond: true,
            natoms_ref: 0,
            lost_warned: false,
            dt_default: true,
            thermo_modified: false,
            thermo_temp_id: "thermo_temp".to_string(),
            pair_instance: 0,
            compute_serial: 0,
            neigh_printed: run::NeighSignature::default(),
            restart_schedule: None,
            guards: robust::Guards::default(),
            in_fix_vars: false,
            dynamic_groups: Vec::new(),
        };
        e.add_thermo_computes();
        e
    }

    /// LAMMPS creates these at startup; decks may refer to them.
    fn add_thermo_computes(&mut self) {
        let mk = |id: &str, style| Compute {
            id: id.into(),
            group: "all".into(),
            style,
            invoked: None,
            cache: compute::ComputeCache::default(),
            extra_dof: None,
            dynamic_dof: false,
            dof_at_init: None,
            serial: 0,
        };
        self.computes.push(mk("thermo_temp", ComputeStyle::Temp));
        self.computes.push(mk(
            "thermo_press",
            ComputeStyle::Pressure {
                temp: Some("thermo_temp".into()),
                ke: true,
                virial: true,
            },
        ));
        self.computes.push(mk("thermo_pe", ComputeStyle::Pe));
    }

    /// Whether `check` mode (validate, no integration).
    pub fn is_dry_run(&self) -> bool {
        self.dry_run
    }

    pub(crate) fn require_atom_style(&self, at: &crate::command::Word) -> Result<(), Diagnostic> {
        match &self.atom_style {
            Some(_) => Ok(()),
            None => Err(err_at(
                at,
                "atom_style atomic (the LAMMPS default) is not supported by lmp-rs yet; add `atom_style sphere`",
            )),
        }
    }

    pub(crate) fn require_sphere(
        &self,
        at: &crate::command::Word,
        msg: &str,
    ) -> Result<(), Diagnostic> {
        if self.atom_style.as_deref() == Some("sphere") {
            Ok(())
        } else {
            Err(err_at(at, msg))
        }
    }

    fn box_exists(&self) -> bool {
        self.world.domain.is_some()
    }

    fn cmd_units(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "unit style")?;
        if self.box_exists() {
            return Err(err_at(
                &cmd.name,
                "Units command after simulation box is defined",
            ));
        }
        if let Some(extra) = cmd.args.get(1) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        let units = match w.text.as_str() {
            "si" => Units::si(),
            "lj" => Units::lj(),
            "real" | "metal" | "cgs" | "electron" | "micro" | "nano" => {
                return Err(err_at(
                    w,
                    format!("Units style {} is not supported by lmp-rs yet", w.text),
                ))
            }
            other => {
                return Err(err_at(
                    w,
                    format!("Illegal units command: unknown unit style '{other}'"),
                ))
            }
        };
        let dt_old = self.world.dt;
        self.world.units = units;
        self.world.dt = units.dt;
        if !self.dt_default {
            let g = |x: f64| {
                crate::format::c_format("%#.6g", &[crate::format::FmtArg::Float(x)])
                    .unwrap_or_default()
            };
            env.out.message(&format!(
                "WARNING: Changing timestep from {} to {} due to changing units to {}",
                g(dt_old),
                g(units.dt),
                units.name
            ));
        }
        self.dt_default = true;
        Ok(())
    }

    fn cmd_dimension(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "dimension")?;
        if self.box_exists() {
            return Err(err_at(
                &cmd.name,
                "Dimension command after simulation box is defined",
            ));
        }
        let d = parse_i64(w)?;
        if d != 2 && d != 3 {
            return Err(illegal(cmd, w, "dimension must be 2 or 3"));
        }
        if let Some(extra) = cmd.args.get(1) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        self.world.dimension = d as usize;
        Ok(())
    }

    fn cmd_boundary(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        if self.box_exists() {
            return Err(err_at(
                &cmd.name,
                "Boundary command after simulation box is defined",
            ));
        }
        if let Some(extra) = cmd.args.get(3) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        self.boundary = parse_boundary(cmd, 0)?;
        Ok(())
    }

    fn cmd_atom_style(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "atom style")?;
        if self.box_exists() {
            return Err(err_at(
                &cmd.name,
                "Atom_style command after simulation box is defined",
            ));
        }
        let known = [
            "atomic",
            "angle",
            "body",
            "bond",
            "bpm/sphere",
            "charge",
            "dielectric",
            "dipole",
            "dpd",
            "edpd",
            "electron",
            "ellipsoid",
            "full",
            "line",
            "mdpd",
            "molecular",
            "oxdna",
            "peri",
            "smd",
            "sph",
            "spin",
            "tdpd",
            "template",
            "tri",
            "wavepacket",
            "hybrid",
            "granular",
        ];
        match w.text.as_str() {
            // LIGGGHTS's `granular` is its sphere style (same columns and per-atom data)
            "sphere" | "granular" => {
                if let Some(flag) = cmd.args.get(1) {
                    match flag.text.as_str() {
                        "0" | "1" => {}
                        _ => return Err(illegal(cmd, flag, "atom_style sphere takes 0 or 1")),
                    }
                }
                self.atom_style = Some("sphere".into());
                self.world.liggghts_atoms = w.text == "granular";
                Ok(())
            }
            s if known.contains(&s) => Err(err_at(
                w,
                format!("Atom style {s} is not supported by lmp-rs yet"),
            )),
            s => Err(err_at(w, format!("Unrecognized atom style '{s}'"))),
        }
    }

    fn cmd_atom_modify(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        if cmd.args.is_empty() {
            return Err(illegal(cmd, &cmd.name, "no keywords"));
        }
        let mut i = 0;
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            match kw.text.as_str() {
                "map" => {
                    let v = cmd.arg(i + 1, "map style")?;
                    if self.box_exists() {
                        return Err(err_at(
                            kw,
                            "Atom_modify map command after simulation box is defined",
                        ));
                    }
                    match v.text.as_str() {
                        "array" | "hash" | "yes" => self.world.atom_map = true,
                        _ => return Err(illegal(cmd, v, "map must be array, hash or yes")),
                    }
                    i += 2;
                }
                "sort" => {
                    let n = parse_i64(cmd.arg(i + 1, "sort frequency")?)?;
                    let b = parse_f64(cmd.arg(i + 2, "sort bin size")?)?;
                    if n < 0 || b < 0.0 {
                        return Err(illegal(cmd, kw, "sort values must be >= 0"));
                    }
                    self.world.sort_every = n;
                    self.world.sort_binsize = b;
                    i += 3;
                }
                "id" => {
                    let v = cmd.arg(i + 1, "yes or no")?;
                    if self.box_exists() {
                        return Err(err_at(
                            kw,
                            "Atom_modify id command after simulation box is defined",
                        ));
                    }
                    if v.text != "yes" {
                        return Err(err_at(
                            v,
                            "atom_modify id no is not supported by lmp-rs yet",
                        ));
                    }
                    i += 2;
                }
                "first" => {
                    return Err(err_at(
                        kw,
                        "atom_modify first is not supported by lmp-rs yet",
                    ))
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
        }
        Ok(())
    }

    fn cmd_comm_modify(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        if cmd.args.is_empty() {
            return Err(illegal(cmd, &cmd.name, "no keywords"));
        }
        let mut i = 0;
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            let v = cmd.arg(i + 1, "keyword value")?;
            match kw.text.as_str() {
                "vel" => self.world.comm_vel = args::parse_yes_no(cmd, v)?,
                "cutoff" => {
                    let c = parse_f64(v)?;
                    if c < 0.0 {
                        return Err(illegal(cmd, v, "cutoff must be >= 0"));
                    }
                    self.world.comm_cutoff = c;
                }
                "mode" => {
                    if v.text != "single" {
                        return Err(err_at(
                            v,
                            "comm_modify mode multi is not supported by lmp-rs yet",
                        ));
                    }
                }
                "group" | "cutoff/multi" | "reduce/multi" => {
                    return Err(err_at(
                        kw,
                        format!("comm_modify {} is not supported by lmp-rs yet", kw.text),
                    ))
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
            i += 2;
        }
        Ok(())
    }

    fn cmd_newton(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "on or off")?;
        let onoff = |w: &crate::command::Word| match w.text.as_str() {
            "on" => Ok(true),
            "off" => Ok(false),
            _ => Err(illegal(cmd, w, "expected on or off")),
        };
        let pair = onoff(w)?;
        let bond = match cmd.args.get(1) {
            Some(b) => onoff(b)?,
            None => pair,
        };
        if let Some(extra) = cmd.args.get(2) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        // atom_style sphere has no bonds, so a newton bond change is harmless, but LAMMPS
        // still refuses it once the box exists
        if self.box_exists() && bond != self.newton_bond {
            return Err(err_at(
                &cmd.name,
                "Newton bond change after simulation box is defined",
            ));
        }
        self.newton_bond = bond;
        self.world.newton_pair = pair;
        Ok(())
    }

    /// `processors Px Py Pz`: lmp-rs is one process, so only `*` or 1 per axis.
    fn cmd_processors(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        for k in 0..3 {
            let w = cmd.arg(k, "processor count for each of x, y, z")?;
            if w.text != "*" {
                let n = parse_i64(w)?;
                if n <= 0 {
                    return Err(illegal(cmd, w, "processor counts must be > 0 or *"));
                }
                if n != 1 {
                    return Err(err_at(w, "Specified processors != physical processors"));
                }
            }
        }
        if let Some(extra) = cmd.args.get(3) {
            return Err(err_at(
                extra,
                format!(
                    "processors keyword {} is not supported by lmp-rs yet",
                    extra.text
                ),
            ));
        }
        Ok(())
    }

    fn cmd_timestep(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "timestep size")?;
        if let Some(extra) = cmd.args.get(1) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        self.world.dt = parse_f64(w)?;
        self.dt_default = false;
        Ok(())
    }

    fn cmd_lattice(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        let lat = Lattice::from_command(cmd, self.world.dimension, self.world.units.name)?;
        if lat.style != lattice::LatticeStyle::None {
            env.out.message(&format!(
                "Lattice spacing in x,y,z = {} {} {}",
                create::fmt8(lat.spacing[0]),
                create::fmt8(lat.spacing[1]),
                create::fmt8(lat.spacing[2])
            ));
        }
        self.world.lattice_spacing = lat.spacing;
        self.lattice = lat;
        Ok(())
    }

    fn cmd_region(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "region ID")?;
        if cmd.args.get(1).map(|w| w.text.as_str()) == Some("delete") {
            let idx = self
                .regions
                .iter()
                .position(|r| r.id == id.text)
                .ok_or_else(|| err_at(id, "Delete region ID does not exist"))?;
            self.regions.remove(idx);
            self.world.regions = self.regions.clone();
            return Ok(());
        }
        if self.regions.iter().any(|r| r.id == id.text) {
            return Err(err_at(id, "Reuse of region ID"));
        }
        if !id
            .text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(err_at(
                id,
                "Region ID must be alphanumeric or underscore characters",
            ));
        }
        let r = Region::from_command(
            cmd,
            self.lattice.spacing,
            self.world.domain.as_ref(),
            &self.regions,
        )?;
        self.regions.push(r);
        self.world.regions = self.regions.clone();
        Ok(())
    }

    fn cmd_reset_timestep(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "new timestep")?;
        if let Some(extra) = cmd.args.get(1) {
            return Err(err_at(
                extra,
                "reset_timestep keywords are not supported by lmp-rs yet",
            ));
        }
        let n = parse_i64(w)?;
        if n < 0 {
            return Err(err_at(w, "Timestep must be >= 0"));
        }
        self.world.ntimestep = n;
        self.atimestep = n;
        self.virial_global_step = None;
        self.virial_atom_step = None;
        for c in &mut self.computes {
            c.invoked = None;
            c.cache = compute::ComputeCache::default();
        }
        // dumps keep their last written step (Output::reset_timestep leaves it), so a
        // snapshot already written at this step number is not repeated at the next setup
        Ok(())
    }

    fn cmd_write_dump(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        // write_dump group style file cols... [modify ...]: build a temporary dump
        let group = cmd.arg(0, "group ID")?;
        let style = cmd.arg(1, "dump style")?;
        let file = cmd.arg(2, "file name")?;
        let mut cols_end = cmd.args.len();
        if let Some(p) = cmd.args.iter().position(|w| w.text == "modify") {
            cols_end = p;
        }
        let tmp_id = "WRITE_DUMP".to_string();
        let mut dump_args = vec![
            crate::command::Word {
                text: tmp_id.clone(),
                span: cmd.name.span,
                quoted: false,
            },
            group.clone(),
            style.clone(),
            crate::command::Word {
                text: "1".into(),
                span: style.span,
                quoted: false,
            },
            file.clone(),
        ];
        dump_args.extend(cmd.args[3..cols_end].iter().cloned());
        let dcmd = Command {
            name: crate::command::Word {
                text: "dump".into(),
                ..cmd.name.clone()
            },
            args: dump_args,
            span: cmd.span,
            text: cmd.text.clone(),
        };
        self.cmd_dump(&dcmd, env)?;
        let result = (|| -> Result<(), Diagnostic> {
            if cols_end < cmd.args.len() {
                let mut margs = vec![crate::command::Word {
                    text: tmp_id.clone(),
                    span: cmd.name.span,
                    quoted: false,
                }];
                margs.extend(cmd.args[cols_end + 1..].iter().cloned());
                let mcmd = Command {
                    name: crate::command::Word {
                        text: "dump_modify".into(),
                        ..cmd.name.clone()
                    },
                    args: margs,
                    span: cmd.span,
                    text: cmd.text.clone(),
                };
                self.cmd_dump_modify(&mcmd)?;
            }
            if !self.dry_run {
                let di = self.dumps.len() - 1;
                self.write_dump(di, &mut env.vars)
                    .map_err(|d| d.with_span(cmd.name.span))?;
            }
            Ok(())
        })();
        if let Some(p) = self.dumps.iter().position(|d| d.id == tmp_id) {
            self.dumps.remove(p);
        }
        result
    }

    fn unknown_command(&self, cmd: &Command) -> Diagnostic {
        let name = cmd.name.text.as_str();
        // physics commands the physics side declined: name the style it lacks
        match name {
            "fix" => {
                if let Some(style) = cmd.args.get(2) {
                    return err_at(
                        style,
                        format!("Fix style {} is not supported by lmp-rs yet", style.text),
                    );
                }
                return illegal(cmd, &cmd.name, "missing fix ID, group or style");
            }
            "pair_style" => {
                if let Some(style) = cmd.args.first() {
                    return err_at(
                        style,
                        format!("Pair style {} is not supported by lmp-rs yet", style.text),
                    );
                }
                return illegal(cmd, &cmd.name, "missing pair style");
            }
            "unfix" => {
                // the physics side removes the fixes it has; any other ID is unknown
                return match cmd.args.first() {
                    Some(id) if !self.physics.has_fix(&id.text) => {
                        err_at(id, "Could not find fix ID to delete")
                    }
                    Some(_) => err_at(
                        &cmd.name,
                        format!("Command {name} is not supported by lmp-rs yet"),
                    ),
                    None => illegal(cmd, &cmd.name, "missing fix ID"),
                };
            }
            "pair_coeff" | "neighbor" | "neigh_modify" => {
                return err_at(
                    &cmd.name,
                    format!("Command {name} is not supported by lmp-rs yet"),
                );
            }
            _ => {}
        }
        let known = crate::registry::find(crate::registry::Kind::Command, name);
        if known.is_some_and(|e| e.support == crate::registry::Support::No) {
            return err_at(
                &cmd.name,
                format!("Command {name} is not supported by lmp-rs yet"),
            );
        }
        let mut d = err_at(&cmd.name, format!("Unknown command: {}", cmd.text));
        let commands = crate::registry::entries()
            .into_iter()
            .filter(|e| {
                e.kind == crate::registry::Kind::Command
                    && e.support != crate::registry::Support::No
            })
            .map(|e| e.name);
        if let Some(s) = crate::diag::suggest(name, commands) {
            d = d.with_help(format!("did you mean `{s}`?"));
        }
        d
    }
}

impl Engine {
    /// Computes and fix values are out of reach of a variable a fix evaluates mid-step
    /// (the physics is moved out then): an error rather than stale or empty values.
    fn no_fix_vars_reference(&self, kind: &str, id: &str) -> Result<(), String> {
        if self.in_fix_vars {
            return Err(format!(
                "A variable evaluated by a fix during a run cannot read {kind} {id} in lmp-rs yet"
            ));
        }
        Ok(())
    }

    /// `gmask(g)`, `rmask(r)`, `grmask(g,r)`: 1 for atoms in the group / region.
    fn mask_vector(&self, func: &str, inner: &str) -> Result<Vec<f64>, String> {
        let parts: Vec<&str> = inner.split(',').map(str::trim).collect();
        let group_of = |g: &str| {
            self.world
                .group_bit(g)
                .ok_or_else(|| format!("Group ID '{g}' in variable formula does not exist"))
        };
        let region_of = |r: &str| {
            self.regions
                .iter()
                .find(|x| x.id == r)
                .ok_or_else(|| format!("Region ID '{r}' in variable formula does not exist"))
        };
        let a = &self.world.atoms;
        let n = a.len();
        let bad = || format!("Invalid special function {}) in variable formula", func);
        Ok(match (func, parts.as_slice()) {
            ("gmask(", [g]) => {
                let bit = group_of(g)?;
                (0..n)
                    .map(|i| if a.mask[i] & bit != 0 { 1.0 } else { 0.0 })
                    .collect()
            }
            ("rmask(", [r]) => {
                let reg = region_of(r)?;
                (0..n)
                    .map(|i| if reg.matches(a.x[i]) { 1.0 } else { 0.0 })
                    .collect()
            }
            ("grmask(", [g, r]) => {
                let bit = group_of(g)?;
                let reg = region_of(r)?;
                (0..n)
                    .map(|i| {
                        if a.mask[i] & bit != 0 && reg.matches(a.x[i]) {
                            1.0
                        } else {
                            0.0
                        }
                    })
                    .collect()
            }
            _ => return Err(bad()),
        })
    }
}

impl Executor for Engine {
    fn execute(&mut self, cmd: &Command, env: &mut Env) -> Result<Flow, Diagnostic> {
        let name = cmd.name.text.as_str();
        match name {
            "units" => self.cmd_units(cmd, env)?,
            "dimension" => self.cmd_dimension(cmd)?,
            "boundary" => self.cmd_boundary(cmd)?,
            "atom_style" => self.cmd_atom_style(cmd)?,
            "atom_modify" => self.cmd_atom_modify(cmd)?,
            "comm_modify" => self.cmd_comm_modify(cmd)?,
            "communicate" => physics::liggghts::communicate(cmd, &mut self.world.comm_vel)?,
            "newton" => self.cmd_newton(cmd)?,
            "timestep" => self.cmd_timestep(cmd)?,
            "lattice" => self.cmd_lattice(cmd, env)?,
            "region" => self.cmd_region(cmd)?,
            "create_box" => self.cmd_create_box(cmd, env)?,
            "change_box" => self.cmd_change_box(cmd, env)?,
            "create_atoms" => self.cmd_create_atoms(cmd, env)?,
            "set" => self.cmd_set(cmd, env)?,
            "group" => self.cmd_group(cmd, env)?,
            "velocity" => self.cmd_velocity(cmd, env)?,
            "reset_timestep" => self.cmd_reset_timestep(cmd)?,
            "thermo" => self.cmd_thermo(cmd)?,
            "thermo_style" => self.cmd_thermo_style(cmd, env)?,
            "thermo_modify" => self.cmd_thermo_modify(cmd, env)?,
            "compute" => self.cmd_compute(cmd)?,
            "uncompute" => self.cmd_uncompute(cmd)?,
            "compute_modify" => self.cmd_compute_modify(cmd)?,
            "processors" => self.cmd_processors(cmd)?,
            "dump" => self.cmd_dump(cmd, env)?,
            "dump_modify" => self.cmd_dump_modify(cmd)?,
            "undump" => self.cmd_undump(cmd)?,
            "write_dump" => self.cmd_write_dump(cmd, env)?,
            "read_data" => self.cmd_read_data(cmd, env)?,
            "write_data" => self.cmd_write_data(cmd, env)?,
            "write_restart" => self.cmd_write_restart(cmd, env)?,
            "read_restart" => self.cmd_read_restart(cmd, env)?,
            "restart" => self.cmd_restart(cmd)?,
            "run" => self.cmd_run(cmd, env)?,
            "fix" if cmd.args.get(2).is_some_and(|w| w.text == "pour") => {
                let msg = self.physics.fix_pour(cmd, &self.world, &self.regions)?;
                env.out.message(&msg);
            }
            "delete_atoms" => self.cmd_delete_atoms(cmd, env)?,
            "displace_atoms" => self.cmd_displace_atoms(cmd, env)?,
            "balance" => self.cmd_balance(cmd, env)?,
            _ => {
                let handled = self.physics.command(cmd, &mut self.world)?;
                if !handled {
                    return Err(self.unknown_command(cmd));
                }
                if name == "fix"
                    && self.world.wall_law == world::WallLaw::Corrected
                    && physics::is_granular_wall(cmd)
                {
                    // The log must say which law produced the numbers.
                    env.out.message(&format!(
                        "fix {}: corrected wall law (-wall-law corrected): E* = E/(2(1-nu^2)), \
                         Mindlin NULL kt = 8G*, Tsuji conversion once, torque arm R - delta/2, \
                         JKR pull-off as pair granular",
                        cmd.args.first().map_or("", |w| w.text.as_str())
                    ));
                }
                self.pair_instance += u64::from(name == "pair_style");
            }
        }
        Ok(Flow::Continue)
    }

    fn clear(&mut self) {
        self.flush_dumps();
        let dry = self.dry_run;
        let started = self.started;
        let wall_law = self.world.wall_law;
        *self = Engine::new(dry);
        self.started = started;
        // A command-line setting, not deck state: `clear` keeps it.
        self.world.wall_law = wall_law;
    }

    fn finish(&mut self, env: &mut Env) {
        self.flush_dumps();
        if self.thermo.liggghts {
            return; // LIGGGHTS 3.8 prints no total wall time
        }
        let secs = self.started.elapsed().as_secs();
        env.out.message(&format!(
            "Total wall time: {}:{:02}:{:02}",
            secs / 3600,
            (secs / 60) % 60,
            secs % 60
        ));
    }
}

/// The three per-axis words `p`, `f`, `s`, `m` (or two letters, lo and hi face) of
/// `boundary` and `change_box ... boundary`, starting at argument `first`.
pub(crate) fn parse_boundary(cmd: &Command, first: usize) -> Result<[[Face; 2]; 3], Diagnostic> {
    let mut b = [[Face::Periodic; 2]; 3];
    for axis in 0..3 {
        let w = cmd.arg(first + axis, "boundary style for each of x, y, z")?;
        let chars: Vec<char> = w.text.chars().collect();
        if chars.is_empty() || chars.len() > 2 {
            return Err(illegal(cmd, w, "each boundary is 1 or 2 of p, f, s, m"));
        }
        for side in 0..2 {
            let c = chars.get(side).copied().unwrap_or(chars[0]);
            b[axis][side] = match c {
                'p' => Face::Periodic,
                'f' => Face::Fixed,
                's' => Face::Shrink,
                'm' => Face::ShrinkMin,
                _ => return Err(illegal(cmd, w, &format!("unknown boundary style '{c}'"))),
            };
        }
        if (b[axis][0] == Face::Periodic) != (b[axis][1] == Face::Periodic) {
            return Err(err_at(w, "Both sides of boundary must be periodic"));
        }
    }
    Ok(b)
}

impl EvalContext for Engine {
    fn box_exists(&self) -> bool {
        self.world.domain.is_some()
    }

    fn run_window(&mut self) -> Option<(i64, i64, f64)> {
        // LAMMPS's ramp(), vdisplace(), swiggle() and cwiggle() count from beginstep to
        // endstep (the run's start/stop), and exist only during a run
        self.in_run
            .then_some((self.beginstep, self.endstep, self.world.dt))
    }

    fn special_function(&mut self, func: &str, args: &[&str]) -> Result<f64, String> {
        match func {
            "is_defined" => {
                let (category, name) = match args {
                    [c, n] => (*c, *n),
                    _ => return Err("Invalid is_defined() function in variable formula".into()),
                };
                let yes = match category {
                    "compute" => self.find_compute(name).is_some(),
                    "dump" => self.dumps.iter().any(|d| d.id == name),
                    "fix" => self.physics.has_fix(name),
                    "group" => self.group_index(name).is_some(),
                    "region" => self.regions.iter().any(|r| r.id == name),
                    _ => {
                        return Err(format!(
                            "Unknown category for info is_defined(): {category}"
                        ))
                    }
                };
                Ok(if yes { 1.0 } else { 0.0 })
            }
            "sum" | "min" | "max" | "ave" | "trap" | "slope" => {
                let arg = match args {
                    [a] => *a,
                    _ => return Err("Invalid special function in variable formula".into()),
                };
                let Some((kind, id, idx)) = args::split_reference(arg) else {
                    return Err("Invalid special function in variable formula".into());
                };
                match kind {
                    'c' => {}
                    'f' => {
                        return Err(if self.physics.has_fix(id) {
                            format!("Special function {func}() of fix values is not supported by lmp-rs yet")
                        } else {
                            format!("Invalid fix ID '{id}' in variable formula")
                        })
                    }
                    _ => return Err(format!("Special function {func}() of vector-style variables is not supported by lmp-rs yet")),
                }
                let ci = self
                    .find_compute(id)
                    .ok_or_else(|| format!("Invalid compute ID '{id}' in variable formula"))?;
                let nvec = self.computes[ci].vector_len();
                if idx != Ok(0) || nvec == 0 {
                    return Err("Mismatched compute in variable formula".into());
                }
                if !self.in_run
                    && !self.dry_run
                    && self.computes[ci].invoked != Some(self.world.ntimestep)
                {
                    return Err("Compute used in variable between runs is not current".into());
                }
                let mut vec = Vec::with_capacity(nvec);
                for k in 1..=nvec {
                    vec.push(self.compute_vector(ci, k, None).map_err(|d| d.message)?);
                }
                let big = 1.0e20;
                let mut value: f64 = match func {
                    "min" => big,
                    "max" => -big,
                    _ => 0.0,
                };
                let (mut sx, mut sy, mut sxx, mut sxy) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
                for (i, &v) in vec.iter().enumerate() {
                    match func {
                        "min" => value = value.min(v),
                        "max" => value = value.max(v),
                        "slope" => {
                            let x = i as f64;
                            sx += x;
                            sy += v;
                            sxx += x * x;
                            sxy += x * v;
                        }
                        _ => value += v,
                    }
                }
                let n = nvec as f64;
                Ok(match func {
                    "trap" => value - (0.5 * vec[0] + 0.5 * vec[nvec - 1]),
                    "ave" => value / n,
                    "slope" => {
                        let den = n * sxx - sx * sx;
                        if den != 0.0 {
                            (n * sxy - sx * sy) / den
                        } else {
                            big
                        }
                    }
                    _ => value,
                })
            }
            _ => Err(format!(
                "Special function {func}() is not supported by lmp-rs yet"
            )),
        }
    }

    fn thermo_keyword(&mut self, name: &str) -> Option<Result<f64, String>> {
        self.thermo_keyword_value(name)
            .map(|r| r.map_err(|d| d.message))
    }

    fn compute_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, String> {
        self.no_fix_vars_reference("compute", id)?;
        if self.world.domain.is_none() {
            return Err("Variable evaluation before simulation box is defined".into());
        }
        let ci = self
            .find_compute(id)
            .ok_or_else(|| format!("Invalid compute ID '{id}' in variable formula"))?;
        let c = &self.computes[ci];
        let stale = !self.in_run && c.invoked != Some(self.world.ntimestep) && !self.dry_run;
        // c_ID[i] of a per-atom vector and c_ID[i][j] of a per-atom array name atom i
        let peratom = match (c.vector_len(), c.peratom_cols(), i, j) {
            (0, Some(0), i, 0) if i > 0 => Some(0),
            (_, Some(n), i, j) if n > 0 && i > 0 && j > 0 => {
                if j > n {
                    return Err("Variable formula compute array is accessed out-of-range".into());
                }
                Some(j)
            }
            _ => None,
        };
        if stale {
            return Err("Compute used in variable between runs is not current".into());
        }
        if let Some(col) = peratom {
            if !self.world.atom_map {
                return Err("Indexed per-atom vector in variable formula without atom map".into());
            }
            let maxtag = self.world.atoms.tag.iter().copied().max().unwrap_or(0);
            if i as i64 > maxtag {
                return Err("Variable atom ID is too large".into());
            }
            let values = self.compute_peratom(ci, col, None).map_err(|d| d.message)?;
            let local = self.world.atoms.tag.iter().position(|&t| t == i as i64);
            return Ok(local.and_then(|k| values.get(k).copied()).unwrap_or(0.0));
        }
        if j != 0 {
            return Err(format!(
                "Mismatched compute in variable formula: {id} has no global array"
            ));
        }
        if i == 0 {
            if !self.computes[ci].has_scalar() {
                return Err(format!(
                    "Mismatched compute in variable formula: {id} has no scalar"
                ));
            }
            self.compute_scalar(ci, None).map_err(|d| d.message)
        } else {
            if self.computes[ci].vector_len() == 0 {
                return Err(format!(
                    "Mismatched compute in variable formula: {id} has no vector"
                ));
            }
            self.compute_vector(ci, i, None).map_err(|d| d.message)
        }
    }

    fn fix_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, String> {
        self.no_fix_vars_reference("fix", id)?;
        // LAMMPS variable.cpp's f_ID rules; every fix here has global_freq 1, so values
        // are current at any step, and between runs they are those of the last step
        if self.world.domain.is_none() {
            return Err("Variable evaluation before simulation box is defined".into());
        }
        if !self.physics.has_fix(id) {
            return Err(format!("Invalid fix ID '{id}' in variable formula"));
        }
        let nvec = self.fix_vector_len(id);
        match (i, j) {
            (0, 0) if self.physics.fix_scalar(id).is_some() => {
                self.fix_value(id, 0).map_err(|d| d.message)
            }
            (0, 0) if nvec > 0 => Err("Fix global vector in equal-style variable formula".into()),
            (i, 0) if i > 0 && nvec > 0 => {
                if i > nvec {
                    return Err("Variable formula fix vector is accessed out-of-range".into());
                }
                self.fix_value(id, i).map_err(|d| d.message)
            }
            _ => Err("Mismatched fix in variable formula".into()),
        }
    }

    fn atom_value(&mut self, name: &str, id: i64) -> Result<f64, String> {
        if self.world.domain.is_none() {
            return Err("Variable evaluation before simulation box is defined".into());
        }
        if !self.world.atom_map {
            return Err(format!(
                "Indexed per-atom vector {name} in variable formula without atom map"
            ));
        }
        let field = atomfield::AtomField::parse(name)
            .filter(|f| {
                !matches!(
                    f,
                    atomfield::AtomField::Radius
                        | atomfield::AtomField::Diameter
                        | atomfield::AtomField::Xu(_)
                        | atomfield::AtomField::Image(_)
                        | atomfield::AtomField::Omega(_)
                        | atomfield::AtomField::Torque(_)
                )
            })
            .ok_or_else(|| format!("Invalid atom vector {name} in variable formula"))?;
        let i = self
            .world
            .atoms
            .tag
            .iter()
            .position(|&t| t == id)
            .ok_or_else(|| format!("Variable atom ID {id} is out of range"))?;
        Ok(field.value(&self.world, i))
    }

    fn per_atom(&mut self, name: &str) -> Option<Result<Vec<f64>, String>> {
        if let Some(inner) = ["gmask(", "rmask(", "grmask("].iter().find_map(|p| {
            name.strip_prefix(p)
                .and_then(|r| r.strip_suffix(')'))
                .map(|r| (*p, r))
        }) {
            return Some(self.mask_vector(inner.0, inner.1));
        }
        if let Some(f) = atomfield::AtomField::parse(name) {
            let allowed = matches!(
                f,
                atomfield::AtomField::Id
                    | atomfield::AtomField::Type
                    | atomfield::AtomField::Mass
                    | atomfield::AtomField::X(_)
                    | atomfield::AtomField::V(_)
                    | atomfield::AtomField::F(_)
            );
            if !allowed {
                return None;
            }
            let n = self.world.atoms.len();
            return Some(Ok((0..n).map(|i| f.value(&self.world, i)).collect()));
        }
        match args::split_reference(name) {
            Some(('c', id, idx)) => {
                // property/atom reads only the atoms, so it is in reach mid-step (a dynamic
                // group's variable); uncached, as the atoms change later in the step
                let pure = self.find_compute(id).is_some_and(|ci| {
                    matches!(
                        self.computes[ci].style,
                        compute::ComputeStyle::PropertyAtom(_)
                    )
                });
                if !pure {
                    if let Err(e) = self.no_fix_vars_reference("compute", id) {
                        return Some(Err(e));
                    }
                }
                let ci = self.find_compute(id)?;
                self.computes[ci].peratom_cols()?;
                let idx = match idx {
                    Ok(v) => v,
                    Err(()) => {
                        return Some(Err(format!("Invalid reference {name} in variable formula")))
                    }
                };
                if self.in_fix_vars {
                    return Some(
                        self.compute_peratom_raw(ci, idx, None)
                            .map_err(|d| d.message),
                    );
                }
                Some(self.compute_peratom(ci, idx, None).map_err(|d| d.message))
            }
            Some(('f', id, _)) => {
                if self.physics.has_fix(id) {
                    Some(Err(format!(
                        "Per-atom fix {id} values in variables are not supported by lmp-rs yet"
                    )))
                } else {
                    None
                }
            }
            _ => None,
        }
    }

    fn nlocal(&self) -> usize {
        self.world.atoms.len()
    }

    fn group_function(&mut self, func: &str, group: &str, args: &[&str]) -> Result<f64, String> {
        if self.world.domain.is_none() {
            return Err(format!(
                "Group function {func}() in variable formula before simulation box is defined"
            ));
        }
        let bit = self
            .world
            .group_bit(group)
            .ok_or_else(|| format!("Group ID {group} in variable formula does not exist"))?;
        let a = &self.world.atoms;
        let members: Vec<usize> = (0..a.len()).filter(|&i| a.mask[i] & bit != 0).collect();
        let masstotal: f64 = {
            let mut m = 0.0;
            for &i in &members {
                m += a.rmass[i];
            }
            m
        };
        let axis = |s: &str| match s {
            "x" => Ok(0),
            "y" => Ok(1),
            "z" => Ok(2),
            _ => Err(format!(
                "Invalid group function {func}() argument '{s}' in variable formula"
            )),
        };
        match func {
            "count" => Ok(members.len() as f64),
            "mass" => Ok(masstotal),
            "xcm" | "vcm" | "fcm" => {
                let k = axis(args.first().copied().unwrap_or(""))?;
                let mut s = 0.0;
                match func {
                    "xcm" => {
                        // group->xcm unwraps positions with image flags
                        let d = self.world.domain.as_ref().ok_or("no box")?;
                        for &i in &members {
                            let x = a.x[i][k] + a.image[i][k] as f64 * d.len(k);
                            s += x * a.rmass[i];
                        }
                        if masstotal > 0.0 {
                            s /= masstotal;
                        }
                    }
                    "vcm" => {
                        for &i in &members {
                            s += a.v[i][k] * a.rmass[i];
                        }
                        if masstotal > 0.0 {
                            s /= masstotal;
                        }
                    }
                    _ => {
                        for &i in &members {
                            s += a.f[i][k];
                        }
                    }
                }
                Ok(s)
            }
            "bound" => {
                let which = args.first().copied().unwrap_or("");
                let (k, lo) = match which {
                    "xmin" => (0, true),
                    "xmax" => (0, false),
                    "ymin" => (1, true),
                    "ymax" => (1, false),
                    "zmin" => (2, true),
                    "zmax" => (2, false),
                    _ => return Err(format!("Invalid group function bound() argument '{which}'")),
                };
                // group->bounds starts from ±BIG (1e20)
                let mut v: f64 = if lo { 1.0e20 } else { -1.0e20 };
                for &i in &members {
                    let x = a.x[i][k];
                    if lo {
                        v = v.min(x);
                    } else {
                        v = v.max(x);
                    }
                }
                Ok(v)
            }
            _ => Err(format!(
                "Group function {func}() is not supported by lmp-rs yet"
            )),
        }
    }
}
