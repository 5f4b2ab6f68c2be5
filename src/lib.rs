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

// Old paths, kept until every importer uses the new ones.
pub use io::data_file as data; // SHIM(#15): old path crate::data
pub use io::log_streams as output; // SHIM(#15): old path crate::output
pub use io::printf as format; // SHIM(#15): old path crate::format
pub use io::signal; // SHIM(#15): old path crate::signal
pub use script::command; // SHIM(#15): old path crate::command
pub use script::vars::expr; // SHIM(#15): old path crate::expr
pub use script::vars::variables; // SHIM(#15): old path crate::variables
