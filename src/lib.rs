//! lmp-rs: a LAMMPS/LIGGGHTS-compatible input reader, native granular DEM engine,
//! emitter and verifier.
//!
//! Pipeline: `script` (lexing, substitution, variables, control flow) turns a deck into
//! [`command::Command`]s; every command the interpreter does not handle itself goes to an
//! [`command::Executor`] (the [`engine`] runs it, the checker only validates it).

// Library code propagates errors or states why a value must exist (`expect`); tests may unwrap.
#![cfg_attr(not(test), deny(clippy::unwrap_used))]

pub mod cli;
pub mod diag;
pub mod emit;
pub mod engine;
pub mod io;
pub mod plot;
pub mod registry;
pub mod script;
pub mod verify;
