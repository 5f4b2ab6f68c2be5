//! The one support module of every test binary (each `main.rs` includes it with
//! `#[path = "../support/mod.rs"] mod support;`): where the reference programs live, a deck
//! runner that splits decks with the crate's own lexer, and thermo and dump reading through
//! the crate's own readers (`lmp_rs::io::read_log`, `lmp_rs::io::read_dump`).
//!
//! Area helpers are submodules: `engine` (driving `Engine` directly, Debian's lmp in a
//! scratch directory), `physics` (one system as a hand-built World and as a LAMMPS deck),
//! `closed_form` (two-sphere collisions), `golden` (the recorded golden cases), `live_deck`
//! (one deck under lmp and lmp-rs).

// Every binary includes all of it and uses only a part.
#![allow(dead_code)]

pub mod closed_form;
pub mod engine;
pub mod golden;
pub mod live_deck;
pub mod physics;

use std::path::{Path, PathBuf};

use lmp_rs::diag::Span;
use lmp_rs::io::{read_dump, read_log};
use lmp_rs::script::command::Command;
use lmp_rs::script::syntax::{
    ascii_substitute, read_logical, split_words, strip_comment, to_string, Lines,
};

/// Debian's LAMMPS 2021 (apt-get install lammps), the reference of most live tests.
pub const LMP: &str = "/usr/bin/lmp";
/// Debian's LIGGGHTS 3.8.0 (apt-get install liggghts).
pub const LIGGGHTS: &str = "/usr/bin/liggghts";
/// The MPI launcher `lmp-rs verify --np N` runs lmp under (Debian's openmpi-bin).
pub const MPIRUN: &str = "/usr/bin/mpirun";
/// LAMMPS 22 Jul 2025 - Update 4 from PyPI: the wrapper tools/lammps-2025 installs (under
/// target/, or under $LMP_RS_LAMMPS_2025_DIR when set); tools/test runs it first.
pub fn lmp_2025() -> PathBuf {
    match std::env::var_os("LMP_RS_LAMMPS_2025_DIR") {
        Some(dir) => PathBuf::from(dir).join("lmp"),
        None => repo().join("target/lammps-2025/lmp"),
    }
}

/// The lmp-rs binary cargo built for these tests.
pub const LMP_RS: &str = env!("CARGO_BIN_EXE_lmp-rs");

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Fail with `why` when `program` (one of the paths above) is not installed.
pub fn require(program: &str, why: &str) {
    assert!(Path::new(program).exists(), "{program} is missing: {why}");
}

/// The commands of a deck as the interpreter's lexer splits them (logical lines with `&`
/// continuations, `#` comments, '...', "..." and """...""" quotes, spans of file 0), without
/// substitution: these tests hand the commands to an executor directly. A deck that does not
/// split (unbalanced quotes) is a test bug, so it panics.
pub fn commands(text: &str) -> Vec<Command> {
    let src = Lines::new(0, text);
    let mut pos = 0;
    let mut out = Vec::new();
    while let Some(mut line) = read_logical(&src, &mut pos) {
        let lspan = line_span(&line);
        strip_comment(&mut line);
        ascii_substitute(&mut line);
        let words = split_words(&line, lspan)
            .unwrap_or_else(|d| panic!("test deck does not split: {}", d.message));
        let Some((name, args)) = words.split_first() else {
            continue;
        };
        out.push(Command {
            name: name.to_word(lspan),
            args: args.iter().map(|w| w.to_word(lspan)).collect(),
            span: lspan,
            text: to_string(&line).trim().to_string(),
        });
    }
    out
}

/// One command line (the first command of `line`).
pub fn command(line: &str) -> Command {
    commands(line)
        .into_iter()
        .next()
        .unwrap_or_else(|| panic!("no command in {line:?}"))
}

/// The span of a logical line's first physical line, as the interpreter gives a command.
fn line_span(t: &[lmp_rs::script::syntax::Ch]) -> Span {
    let Some(first) = t.first() else {
        return Span::default();
    };
    let n = t
        .iter()
        .take_while(|c| c.o.line == first.o.line && c.o.file == first.o.file)
        .count();
    Span {
        file: first.o.file,
        line: first.o.line,
        col: first.o.col,
        len: n.max(1) as u32,
    }
}

/// Every thermo table of a log, read by `lmp_rs::io::read_log`. A run with `pre no` prints
/// its `Step` header without the memory line the reader starts a table at, so such a header
/// gets one first.
pub fn thermo(text: &str) -> Vec<read_log::ThermoBlock> {
    let mut fixed = String::with_capacity(text.len());
    let mut after_memory = false;
    for l in text.lines() {
        let memory = l.starts_with("Per MPI rank memory allocation")
            || l.starts_with("Memory usage per processor");
        if l.starts_with("Step ") && !after_memory {
            fixed.push_str("Per MPI rank memory allocation (run pre no)\n");
        }
        after_memory = memory;
        fixed.push_str(l);
        fixed.push('\n');
    }
    read_log::thermo_blocks(&fixed)
}

/// Every frame of a dump file, read by `lmp_rs::io::read_dump`; a dump it cannot read fails.
pub fn frames(text: &str) -> Vec<read_dump::Frame> {
    read_dump::frames(text).unwrap_or_else(|e| panic!("unreadable dump: {e}"))
}

/// The value of column `name` in row `row` of a frame.
pub fn col(f: &read_dump::Frame, row: usize, name: &str) -> f64 {
    let j = f.column(name).unwrap_or_else(|| panic!("no column {name}"));
    f.rows[row][j]
}
