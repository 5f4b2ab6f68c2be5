//! The contract between the script front end and whatever executes commands.
//!
//! The interpreter (`script`) owns lexing, substitution, variables and control flow
//! (`variable`, `next`, `print`, `if`, `label`, `jump`, `include`, `log`, `echo`, `quit`,
//! `shell`). Every other command is handed, fully substituted, to an [`Executor`]. The
//! executor in turn evaluates equal/atom-style variables through
//! [`Variables`], passing itself as the [`EvalContext`] that resolves
//! thermo keywords, `c_`/`f_` references and per-atom vectors.

use super::vars::context::EvalContext;
use super::vars::variables::Variables;
use crate::diag::{Diagnostic, Span};
use crate::io::log_streams::Output;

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

/// A command from one line of text, through the real word lexer (quotes included), for
/// unit tests that need a `Command` without running the interpreter.
#[cfg(test)]
pub(crate) fn command_from_line(line: &str) -> Command {
    use crate::script::syntax::{split_words, text_at, Origin};
    let origin = Origin {
        file: crate::diag::FileId::default(),
        line: 1,
        col: 1,
        len: 1,
    };
    let words = split_words(&text_at(line, origin), Span::default()).expect("a valid line");
    let mut words = words.iter().map(|w| w.to_word(Span::default()));
    let name = words.next().expect("a command name");
    Command {
        name,
        args: words.collect(),
        span: Span::default(),
        text: line.into(),
    }
}
