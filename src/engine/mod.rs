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

pub mod compute;
mod eval;
pub mod geometry;
pub mod guards;
pub mod output;
pub mod physics;
pub mod run;
pub mod setup;
pub mod state;
pub mod version;

use std::time::Instant;

use self::compute::{Compute, ComputeStyle, Pe, Pressure, Temp};
use self::geometry::region::Region;
use self::output::dump::Dump;
use self::output::thermo::Thermo;
use self::physics::Physics;
use self::setup::args::{err_at, illegal};
use self::setup::lattice::Lattice;
use self::state::system::Face;
use self::state::world::World;
use crate::diag::Diagnostic;
use crate::script::command::{Command, Env, Executor, Flow};

/// The engine: world state, physics, and the output machinery.
pub struct Engine {
    pub world: World,
    pub physics: Physics,
    pub(crate) dry_run: bool,
    /// `atom_style` given (only `sphere` is accepted).
    pub(crate) atom_style: Option<String>,
    /// Where `atom_style granular` (LIGGGHTS's name) was given, for the run's dialect check.
    pub(crate) granular_atom_style_at: Option<crate::diag::Span>,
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
    /// compute msd references read by read_restart, for computes defined after it.
    pub(crate) restart_msd: Vec<compute::msd::MsdState>,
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
    pub(crate) neigh_printed: output::run_summary::NeighSignature,
    /// `restart N file [file2]` (restart.rs).
    pub(crate) restart_schedule: Option<output::restart::Schedule>,
    /// Critical-timestep and NaN guards (robust.rs).
    pub(crate) guards: guards::Guards,
    /// A fix's variable is being evaluated inside a step (physics moved out, fixvars.rs).
    pub(crate) in_fix_vars: bool,
    /// `group ID dynamic ...`: LAMMPS's internal fixes GROUP_ID (group.rs).
    pub(crate) dynamic_groups: Vec<setup::group::Dynamic>,
    /// `fix ave/time`: fixes that only observe, run at the end of a step (ave_time.rs).
    pub(crate) ave_times: Vec<output::ave_time::AveTime>,
    /// `fix ave/chunk` (ave_chunk.rs) and `fix ave/atom` (ave_atom.rs), the same kind.
    pub(crate) ave_chunks: Vec<output::ave_chunk::AveChunk>,
    pub(crate) ave_atoms: Vec<output::ave_atom::AveAtom>,
    /// Counts the observing fixes defined, which run at the end of a step in that order.
    pub(crate) observer_serial: u64,
}

impl Engine {
    pub fn new(dry_run: bool) -> Self {
        let mut e = Engine {
            world: World::new(),
            physics: Physics::new(),
            dry_run,
            atom_style: None,
            granular_atom_style_at: None,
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
            restart_msd: Vec::new(),
            lost_warned: false,
            dt_default: true,
            thermo_modified: false,
            thermo_temp_id: "thermo_temp".to_string(),
            pair_instance: 0,
            compute_serial: 0,
            neigh_printed: output::run_summary::NeighSignature::default(),
            restart_schedule: None,
            guards: guards::Guards::default(),
            in_fix_vars: false,
            dynamic_groups: Vec::new(),
            ave_times: Vec::new(),
            ave_chunks: Vec::new(),
            ave_atoms: Vec::new(),
            observer_serial: 0,
        };
        e.add_thermo_computes();
        e
    }

    /// LAMMPS creates these at startup; decks may refer to them.
    fn add_thermo_computes(&mut self) {
        let mk = |id: &str, style: Box<dyn ComputeStyle>| Compute {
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
        self.computes.push(mk("thermo_temp", Box::new(Temp)));
        self.computes.push(mk(
            "thermo_press",
            Box::new(Pressure {
                temp: Some("thermo_temp".into()),
                ke: true,
                virial: true,
            }),
        ));
        self.computes.push(mk("thermo_pe", Box::new(Pe)));
    }

    /// Whether `check` mode (validate, no integration).
    pub fn is_dry_run(&self) -> bool {
        self.dry_run
    }

    pub(crate) fn require_atom_style(
        &self,
        at: &crate::script::command::Word,
    ) -> Result<(), Diagnostic> {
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
        at: &crate::script::command::Word,
        msg: &str,
    ) -> Result<(), Diagnostic> {
        if self.atom_style.as_deref() == Some("sphere") {
            Ok(())
        } else {
            Err(err_at(at, msg))
        }
    }

    pub(crate) fn box_exists(&self) -> bool {
        self.world.domain.is_some()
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
            crate::script::command::Word {
                text: tmp_id.clone(),
                span: cmd.name.span,
                quoted: false,
            },
            group.clone(),
            style.clone(),
            crate::script::command::Word {
                text: "1".into(),
                span: style.span,
                quoted: false,
            },
            file.clone(),
        ];
        dump_args.extend(cmd.args[3..cols_end].iter().cloned());
        let dcmd = Command {
            name: crate::script::command::Word {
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
                let mut margs = vec![crate::script::command::Word {
                    text: tmp_id.clone(),
                    span: cmd.name.span,
                    quoted: false,
                }];
                margs.extend(cmd.args[cols_end + 1..].iter().cloned());
                let mcmd = Command {
                    name: crate::script::command::Word {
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
                    return crate::registry::names::style_diagnostic(
                        style.span,
                        crate::registry::Kind::Fix,
                        &style.text,
                        format!("Fix style {} is not supported by lmp-rs yet", style.text),
                    );
                }
                return illegal(cmd, &cmd.name, "missing fix ID, group or style");
            }
            "pair_style" => {
                if let Some(style) = cmd.args.first() {
                    return crate::registry::names::style_diagnostic(
                        style.span,
                        crate::registry::Kind::PairStyle,
                        &style.text,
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

impl Executor for Engine {
    fn execute(&mut self, cmd: &Command, env: &mut Env) -> Result<Flow, Diagnostic> {
        let name = cmd.name.text.as_str();
        // setup commands: the tables beside their support rows (setup/*.rs)
        if let Some(handler) = setup::handler(name) {
            handler(self, cmd, env)?;
            return Ok(Flow::Continue);
        }
        self.check_unfix_dumped_mesh(cmd)?;
        physics::pair::liggghts::check_pair_style_in_liggghts_deck(
            cmd,
            self.granular_atom_style_at.is_some(),
        )?;
        match name {
            "communicate" => physics::pair::liggghts::communicate(cmd, &mut self.world.comm_vel)?,
            "thermo" => self.cmd_thermo(cmd)?,
            "thermo_style" => self.cmd_thermo_style(cmd, env)?,
            "thermo_modify" => self.cmd_thermo_modify(cmd, env)?,
            "compute" => self.cmd_compute(cmd, &env.vars)?,
            "uncompute" => self.cmd_uncompute(cmd)?,
            "compute_modify" => self.cmd_compute_modify(cmd)?,
            "dump" => self.cmd_dump(cmd, env)?,
            "dump_modify" if self.is_stl_dump_modify(cmd) => self.cmd_dump_modify_stl(cmd, env)?,
            "dump_modify" => self.cmd_dump_modify(cmd)?,
            "undump" => self.cmd_undump(cmd)?,
            "write_dump" => self.cmd_write_dump(cmd, env)?,
            "write_restart" => self.cmd_write_restart(cmd, env)?,
            "read_restart" => self.cmd_read_restart(cmd, env)?,
            "restart" => self.cmd_restart(cmd)?,
            "run" => self.cmd_run(cmd, env)?,
            "fix" if cmd.args.get(2).is_some_and(|w| w.text == "ave/time") => {
                self.cmd_fix_ave_time(cmd, &env.vars)?
            }
            "fix" if cmd.args.get(2).is_some_and(|w| w.text == "ave/chunk") => {
                self.cmd_fix_ave_chunk(cmd, &env.vars)?
            }
            "fix" if cmd.args.get(2).is_some_and(|w| w.text == "ave/atom") => {
                self.cmd_fix_ave_atom(cmd, &env.vars)?
            }
            "unfix"
                if cmd
                    .args
                    .first()
                    .is_some_and(|w| self.observer_exists(&w.text)) =>
            {
                let id = &cmd.args[0].text;
                let _ =
                    self.unfix_ave_time(id) || self.unfix_ave_chunk(id) || self.unfix_ave_atom(id);
            }
            "fix" if physics::liggghts_insert::is_insertion_fix(cmd) => {
                for msg in self
                    .physics
                    .fix_liggghts_insertion(cmd, &self.world, &self.regions)?
                {
                    env.out.message(&msg);
                }
            }
            "fix" if physics::is_move_mesh_fix(cmd) => {
                for line in self.physics.fix_move_mesh(cmd, &self.world)? {
                    env.out.message(&line);
                }
            }
            "fix" if physics::is_mesh_fix(cmd) => {
                for line in self.physics.fix_mesh_surface(cmd, &self.world)? {
                    env.out.screen_line(&line);
                }
            }
            "fix" if cmd.args.get(2).is_some_and(|w| w.text == "deposit") => {
                self.physics.fix_deposit(cmd, &self.world, &self.regions)?
            }
            "fix" if cmd.args.get(2).is_some_and(|w| w.text == "pour") => {
                if let Some(msg) = self.physics.fix_pour(cmd, &self.world, &self.regions)? {
                    env.out.message(&msg);
                }
            }
            _ => {
                let handled = self.physics.command(cmd, &mut self.world)?;
                if !handled {
                    return Err(self.unknown_command(cmd));
                }
                if name == "fix" && cmd.args.get(2).is_some_and(|w| w.text == "deform") {
                    // its end_of_step comes after the observing fixes defined before it
                    self.physics.deform_after_observers(self.observer_serial);
                }
                if name == "fix"
                    && self.world.wall_law == state::world::WallLaw::Corrected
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
        let perturb = self.world.perturb;
        let lammps = self.world.lammps;
        *self = Engine::new(dry);
        self.started = started;
        // Command-line settings, not deck state: `clear` keeps them.
        self.world.wall_law = wall_law;
        self.world.perturb = perturb;
        self.world.lammps = lammps;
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
