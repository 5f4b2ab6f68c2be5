//! `lmp-rs emit`: write an equivalent LAMMPS deck (and optionally a data file) that real
//! LAMMPS runs with the same results, on one core or under MPI.
//!
//! The deck is run through the interpreter with a dry-run engine, and every command that
//! reaches the engine (plus `variable` and `print`) is recorded with all substitution,
//! loops, conditionals and includes resolved. Defaults that a reader could take
//! differently are written out (`units lattice` where LAMMPS assumes it, the neighbour
//! settings). A value that depends on simulation results (a substitution that reads a
//! thermo keyword or compute after a `run`) cannot be resolved without running: for a
//! `print` the line is kept as a comment with a warning; for anything else emit fails,
//! naming the line, rather than write a deck that would silently differ.

mod lammps;
mod lammps2025;
mod liggghts;
mod liggghts_lammps;
mod liggghts_pour;

use crate::diag::{Diagnostic, Span};
use crate::engine::version::LammpsVersion;
use crate::engine::Engine;
use crate::io::data_file::DataFile;
use crate::script::command::{Command, Env, Executor, Flow};
use crate::script::vars::context::EvalContext;
use crate::script::vars::EvalError;

/// What to write.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EmitOptions {
    /// Replace the atom set-up before the first `run` by `read_data data.lammps`.
    pub data: bool,
    /// The LAMMPS release the deck is written for (`-lammps`); the deck keeps the
    /// meaning it has under 2021 ([`lammps2025`]).
    pub target: LammpsVersion,
}

/// Which program the emitted deck is written for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Dialect {
    #[default]
    Lammps,
    Liggghts,
}

impl Dialect {
    /// The deck's file name in the output directory.
    pub fn deck_name(self) -> &'static str {
        match self {
            Dialect::Lammps => "in.lammps",
            Dialect::Liggghts => "in.liggghts",
        }
    }

    /// The header line naming the syntax written.
    pub fn header_note(self, target: LammpsVersion) -> &'static str {
        match (self, target) {
            (Dialect::Lammps, LammpsVersion::Lammps2021) => lammps::HEADER_NOTE,
            (Dialect::Lammps, LammpsVersion::Lammps2025) => lammps2025::HEADER_NOTE,
            (Dialect::Liggghts, _) => liggghts::HEADER_NOTE,
        }
    }

    /// Whether the recorded deck can be written in this dialect as recorded.
    pub fn check(self, rec: &Recorder) -> Result<(), Diagnostic> {
        match self {
            Dialect::Lammps => Ok(()),
            Dialect::Liggghts => liggghts::check(rec.engine),
        }
    }
}

/// One recorded line of the emitted deck.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Line {
    pub(crate) text: String,
    pub(crate) name: String,
    pub(crate) span: Span,
    /// Before the first `run` (candidates for replacement by the data file).
    pub(crate) before_first_run: bool,
    /// The command's arguments as resolved (for the LIGGGHTS → LAMMPS translation).
    pub(crate) words: Vec<String>,
}

/// An executor that runs the dry-run engine and records what it executes.
pub struct Recorder<'a> {
    pub engine: &'a mut Engine,
    opts: EmitOptions,
    lines: Vec<Line>,
    runs: usize,
    /// Simulation state was read while the current line was substituted.
    read_state: bool,
    data: Option<DataFile>,
    pub warnings: Vec<Diagnostic>,
    to_2025: lammps2025::Translate,
}

/// Commands that build or change the atoms before the first run; with `--data` their
/// effect is carried by the data file.
pub(crate) const ATOM_SETUP_COMMANDS: &[&str] = &[
    "create_box",
    "create_atoms",
    "read_data",
    "set",
    "velocity",
    "displace_atoms",
    "delete_atoms",
];

impl<'a> Recorder<'a> {
    pub fn new(engine: &'a mut Engine, opts: EmitOptions) -> Self {
        Recorder {
            engine,
            opts,
            lines: Vec::new(),
            runs: 0,
            read_state: false,
            data: None,
            warnings: Vec::new(),
            to_2025: Default::default(),
        }
    }

    fn note_read(&mut self) {
        if self.runs > 0 {
            self.read_state = true;
        }
    }

    fn record(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        if self.engine.world.wall_law == crate::engine::state::world::WallLaw::Corrected
            && crate::engine::physics::is_granular_wall(cmd)
            && self.opts.target == LammpsVersion::Lammps2021
        {
            // No LAMMPS 2021 input gives the corrected law: its wall code fixes the torque
            // arm, the JKR reach and the Tsuji re-conversion whatever the coefficients.
            return Err(Diagnostic::error_at(
                cmd.span,
                "emit cannot write this wall for LAMMPS 2021: -wall-law corrected has no equivalent there (its fix wall/gran granular always applies the 2021 law)",
            )
            .with_help("emit without -wall-law corrected (the deck then runs the 2021 law, as lmp does), or model the wall as a frozen particle of huge radius under pair granular (lammps_decks/physics/wall_law/in.wall_impact_pair)"));
        }
        let name = cmd.name.text.clone();
        let dynamic = std::mem::take(&mut self.read_state);
        if dynamic {
            if name == "print" {
                self.warnings.push(
                    Diagnostic::warning(
                        "print depends on simulation results; emitted as a comment",
                    )
                    .with_span(cmd.span),
                );
                self.lines.push(Line {
                    text: format!(
                        "# print at line {} omitted: its text depends on run results",
                        cmd.span.line
                    ),
                    name: "#".into(),
                    span: cmd.span,
                    before_first_run: self.runs == 0,
                    words: Vec::new(),
                });
                return Ok(());
            }
            return Err(Diagnostic::error_at(
                cmd.span,
                format!(
                    "emit cannot resolve this `{name}` command: its substituted values come from simulation results"
                ),
            )
            .with_help("run the deck with lmp-rs or lmp instead, or make the value a variable the deck defines"));
        }
        let mut text = lammps::normalize(cmd);
        if self.opts.target == LammpsVersion::Lammps2025 {
            text = self.to_2025.line(cmd, text, self.engine, self.runs)?;
        }
        self.lines.push(Line {
            text,
            name,
            span: cmd.span,
            before_first_run: self.runs == 0,
            words: cmd.args.iter().map(|w| w.text.clone()).collect(),
        });
        Ok(())
    }

    /// Snapshot the atoms for the data file (at the first `run`).
    fn capture_data(&mut self) {
        let w = &self.engine.world;
        self.data = w
            .domain
            .as_ref()
            .map(|d| crate::engine::setup::datafile::snapshot(w, d));
    }

    /// The emitted input deck and, with `--data`, the data file. A LIGGGHTS deck
    /// written for LAMMPS (`dialect` Lammps) is translated (liggghts_lammps.rs).
    pub fn finish(
        self,
        header: &str,
        dialect: Dialect,
    ) -> Result<(String, Option<String>), Diagnostic> {
        let n = self.engine.physics.neigh_settings();
        let neigh = lammps::Neigh {
            skin: n.skin.unwrap_or(self.engine.world.units.skin),
            every: n.every,
            delay: n.delay_in(self.engine.world.lammps.semantics()),
            check: n.check,
        };
        let liggghts = dialect == Dialect::Lammps
            && crate::engine::physics::pair::liggghts::is_liggghts_deck(&self.engine.physics);
        let lines = if !liggghts {
            self.lines
        } else if self.opts.target == LammpsVersion::Lammps2021 {
            liggghts_lammps::translate(&self.lines)?
        } else {
            return Err(Diagnostic::error(
                "emit -lammps 2025 of a LIGGGHTS deck is not supported by lmp-rs yet (emit it for 2021)",
            ));
        };
        let out = lammps::write_deck(header, &lines, self.opts.data, &neigh);
        let data = if self.opts.data {
            self.data.as_ref().map(crate::io::data_file::write)
        } else {
            None
        };
        Ok((out, data))
    }
}

impl EvalContext for Recorder<'_> {
    fn box_exists(&self) -> bool {
        self.engine.box_exists()
    }
    fn thermo_keyword(&mut self, name: &str) -> Option<Result<f64, EvalError>> {
        let r = self.engine.thermo_keyword(name);
        if r.is_some() {
            self.note_read();
        }
        r
    }
    fn compute_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        self.note_read();
        self.engine.compute_global(id, i, j)
    }
    fn fix_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        self.note_read();
        self.engine.fix_global(id, i, j)
    }
    fn atom_value(&mut self, name: &str, id: i64) -> Result<f64, EvalError> {
        self.note_read();
        self.engine.atom_value(name, id)
    }
    fn per_atom(&mut self, name: &str) -> Option<Result<Vec<f64>, EvalError>> {
        let r = self.engine.per_atom(name);
        if r.is_some() {
            self.note_read();
        }
        r
    }
    fn nlocal(&self) -> usize {
        self.engine.nlocal()
    }
    fn group_function(&mut self, func: &str, group: &str, args: &[&str]) -> Result<f64, EvalError> {
        self.note_read();
        self.engine.group_function(func, group, args)
    }
    fn special_function(&mut self, func: &str, args: &[&str]) -> Result<f64, EvalError> {
        self.note_read();
        self.engine.special_function(func, args)
    }
    fn run_window(&mut self) -> Option<(i64, i64, f64)> {
        self.engine.run_window()
    }
}

impl Executor for Recorder<'_> {
    fn execute(&mut self, cmd: &Command, env: &mut Env) -> Result<Flow, Diagnostic> {
        if cmd.name.text == "run" && self.runs == 0 && self.opts.data {
            self.capture_data();
        }
        let flow = self.engine.execute(cmd, env)?;
        self.record(cmd)?;
        if cmd.name.text == "run" {
            self.runs += 1;
        }
        Ok(flow)
    }

    fn observe(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        match cmd.name.text.as_str() {
            "variable" | "print" => self.record(cmd),
            _ => Ok(()),
        }
    }

    fn line_start(&mut self) {
        self.read_state = false;
    }

    fn clear(&mut self) {
        self.engine.clear();
        self.lines.push(Line {
            text: "clear".into(),
            name: "clear".into(),
            span: Span::default(),
            before_first_run: self.runs == 0,
            words: Vec::new(),
        });
    }

    fn finish(&mut self, env: &mut Env) {
        self.engine.finish(env);
    }
}
