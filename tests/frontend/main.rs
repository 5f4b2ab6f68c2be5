//! Front-end tests: the lexer, expressions, variables and control flow against lmp, the
//! rendered error decks (insta snapshots in snapshots/), printf formatting against glibc and
//! lmp, property tests and the fuzz corpus. One binary (one link of the crate); cargo runs
//! its tests on parallel threads.

#[path = "../support/mod.rs"]
mod support;

mod difftest;
mod format_glibc;
mod format_shortest_lmp;
mod frontend_errors;
mod frontend_lmp;
mod frontend_props;
mod fuzz_corpus;
