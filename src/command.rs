//! The contract between the script front end and whatever executes commands.
//!
//! The interpreter (`script`) owns lexing, substitution, variables and control flow
//! (`variable`, `next`, `print`, `if`, `label`, `jump`, `include`, `log`, `echo`, `quit`,
//! `shell`). Every other command is handed, fully substituted, to an [`Executor`]. The
//! executor in turn evaluates equal/atom-style variables through
//! [`crate::variables::Variables`], passing itself as the [`EvalContext`] that resolves
//! thermo keywords, `c_`/`f_` references and per-atom vectors.

use crate::diag::{Diagnostic, Span};
use crate::output::Output;
use crate::variables::Variables;

/// One word of a command after substitution, with the span of the source text it came
/// from (for a word produced by `${x}`, the span of the reference).
#[derive(Clone, Debug, PartialEq)]
pub struct Word {
    pub text: String,
    pub span: Span,
    /// The word was quoted in the source ('...', "..." or """...""").
    pub quoted: bool,
}

/// One logical input line, split into words, after substitution.
#[derive(Clone, Debug, PartialEq)]
pub struct Command {
    pub name: Word,
    pub args: Vec<Word>,
    /// Span of the whole logical line (its first physical line).
    pub span: Span,
    /// The line as LAMMPS would echo it, after substitution.
    pub text: String,
}

impl Command {
    /// Argument `i`, or an error at the end of the line naming what was expected.
    pub fn arg(&self, i: usize, what: &str) -> Result<&Word, Diagnostic> {
        self.args.get(i).ok_or_else(|| {
            let end = self.args.last().unwrap_or(&self.name).span;
            Diagnostic::error_at(
                Span {
                    col: end.col + end.len,
                    len: 1,
                    ..end
                },
                format!("Illegal {} command: missing {}", self.name.text, what),
            )
        })
    }
}

/// What the interpreter should do after a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    Continue,
    /// `quit`, or a fatal condition after which the deck must stop.
    Stop,
}

/// Shared state the executor may use: variables and the screen/log streams.
pub struct Env {
    pub vars: Variables,
    pub out: Output,
}

/// Runs (or, for `check`, validates) the commands the interpreter does not handle itself.
pub trait Executor: EvalContext {
    fn execute(&mut self, cmd: &Command, env: &mut Env) -> Result<Flow, Diagnostic>;

    /// Sees each command the interpreter handles itself (`variable`, `print`, `next`,
    /// `jump`, ...), after substitution and before it runs. The emitter records them.
    fn observe(&mut self, _cmd: &Command) -> Result<(), Diagnostic> {
        Ok(())
    }

    /// A new top-level input line is about to be substituted and run (not called for the
    /// commands an `if` runs, which belong to the `if`'s line).
    fn line_start(&mut self) {}

    /// `clear`: forget the system, keep variables.
    fn clear(&mut self) {}

    /// Called once at the end of the input (flush dumps, write the closing log lines).
    fn finish(&mut self, _env: &mut Env) {}
}

/// Resolves the names an expression can refer to. The default methods say there is no
/// simulation box, which is what LAMMPS says before `create_box`.
pub trait EvalContext {
    /// Whether the simulation box exists (`create_box`/`read_data` ran). Before it, LAMMPS
    /// answers every compute, fix, atom or thermo reference in a formula with "Variable
    /// evaluation before simulation box is defined".
    fn box_exists(&self) -> bool {
        false
    }

    /// A thermo keyword (`step`, `time`, `dt`, `atoms`, `vol`, `lx`, `ke`, `press`, `pxx`,
    /// ...). `None` when `name` is not a thermo keyword at all.
    fn thermo_keyword(&mut self, name: &str) -> Option<Result<f64, String>> {
        let _ = name;
        None
    }

    /// `c_ID` (i = 0), `c_ID[i]`, `c_ID[i][j]` as a global value.
    fn compute_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, String> {
        let _ = (i, j);
        Err(format!("Invalid compute ID '{id}' in variable formula"))
    }

    /// `f_ID`, `f_ID[i]`, `f_ID[i][j]` as a global value.
    fn fix_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, String> {
        let _ = (i, j);
        Err(format!("Invalid fix ID '{id}' in variable formula"))
    }

    /// An indexed atom value such as `x[12]` (name `x`, atom id 12).
    fn atom_value(&mut self, name: &str, id: i64) -> Result<f64, String> {
        let _ = (name, id);
        Err("Variable evaluation before simulation box is defined".into())
    }

    /// A per-atom vector in local atom order for atom-style formulas: atom vectors
    /// (`x`, `vx`, `fx`, `mass`, `type`, `id`, ...) and per-atom `c_ID`, `c_ID[i]`,
    /// `f_ID`, `f_ID[i]`, and the masks `gmask(GROUP)`, `rmask(REGION)`,
    /// `grmask(GROUP,REGION)` (1 or 0 per atom). `None` when `name` is not a per-atom
    /// quantity.
    fn per_atom(&mut self, name: &str) -> Option<Result<Vec<f64>, String>> {
        let _ = name;
        None
    }

    /// Number of atoms in local order (the length of every `per_atom` vector).
    fn nlocal(&self) -> usize {
        0
    }

    /// Group functions: `count(g)`, `mass(g)`, `xcm(g,x)`, `vcm(g,x)`, `fcm(g,x)`,
    /// `bound(g,xmin)`, ... `args` are the words after the group name.
    fn group_function(&mut self, func: &str, group: &str, args: &[&str]) -> Result<f64, String> {
        let _ = (group, args);
        Err(format!(
            "Group function {func}() in variable formula before simulation box is defined"
        ))
    }

    /// Special functions other than `is_file()` and `is_defined(variable,...)`:
    /// `sum(c_ID)`, `min()`, `max()`, `ave()`, `trap()`, `slope()`, `is_active()`,
    /// `is_defined()`, `is_available()`, ... `args` are the trimmed arguments.
    fn special_function(&mut self, func: &str, args: &[&str]) -> Result<f64, String> {
        let _ = args;
        Err(format!(
            "Special function {func}() in variable formula is not available here"
        ))
    }

    /// During a run: (first step of the run, last step, timestep size), for `ramp()`,
    /// `vdisplace()`, `swiggle()`, `cwiggle()`. `None` between runs.
    fn run_window(&mut self) -> Option<(i64, i64, f64)> {
        None
    }
}

/// An executor that knows no commands: the interpreter alone (used by front-end tests).
#[derive(Default)]
pub struct NoSimulation;

impl EvalContext for NoSimulation {}

impl Executor for NoSimulation {
    fn execute(&mut self, cmd: &Command, _env: &mut Env) -> Result<Flow, Diagnostic> {
        Err(Diagnostic::error_at(
            cmd.name.span,
            format!("Unknown command: {}", cmd.text),
        ))
    }
}
