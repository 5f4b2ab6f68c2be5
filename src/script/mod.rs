//! The script front end: a deck's text becomes substituted [`command::Command`]s.
//!
//! * [`syntax`]: logical lines, comments, quotes and words, each character with its origin;
//! * [`subst`]: `$x`, `${name}` and `$(formula)` substitution;
//! * [`vars`]: variables and the formula evaluator (with [`vars::EvalContext`], the
//!   interface through which formulas ask the simulation for values);
//! * [`interp`]: the interpreter, running the commands LAMMPS's Input class runs itself
//!   and handing the rest to a [`command::Executor`];
//! * [`command`]: the contract between the interpreter and the executor.

pub mod command;
pub mod interp;
pub mod subst;
pub mod syntax;
pub mod vars;

pub use interp::{InterpOptions, Interpreter, INTERPRETER_COMMANDS};
