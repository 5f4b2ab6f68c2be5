//! Shared helpers for the engine tests: a tiny command splitter (so these tests do not
//! depend on the interpreter), a driver for `Engine`, and a runner for Debian's `lmp`.
//! Included by the engine test files with `#[path]`; compiled alone it has no tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command as Proc;

use lmp_rs::command::{Command, Env, Executor, Word};
use lmp_rs::diag::{Diagnostic, Span};
use lmp_rs::engine::Engine;
use lmp_rs::output::Output;
use lmp_rs::variables::Variables;

pub const LMP: &str = "/usr/bin/lmp";

/// Split a deck into commands: whitespace words, "double" and 'single' quotes, `#`
/// comments. No substitution, no continuation lines (test decks avoid them).
pub fn commands(text: &str) -> Vec<Command> {
    let mut out = Vec::new();
    for (lineno, raw) in text.lines().enumerate() {
        let mut words: Vec<Word> = Vec::new();
        let chars: Vec<char> = raw.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            let c = chars[i];
            if c.is_whitespace() {
                i += 1;
                continue;
            }
            if c == '#' {
                break;
            }
            let start = i;
            let (text, quoted) = if c == '"' || c == '\'' {
                let mut j = i + 1;
                while j < chars.len() && chars[j] != c {
                    j += 1;
                }
                let t: String = chars[i + 1..j.min(chars.len())].iter().collect();
                i = (j + 1).min(chars.len());
                (t, true)
            } else {
                let mut j = i;
                while j < chars.len() && !chars[j].is_whitespace() {
                    j += 1;
                }
                let t: String = chars[i..j].iter().collect();
                i = j;
                (t, false)
            };
            words.push(Word {
                text,
                span: Span {
                    file: 0,
                    line: lineno as u32 + 1,
                    col: start as u32 + 1,
                    len: (i - start) as u32,
                },
                quoted,
            });
        }
        if words.is_empty() {
            continue;
        }
        let name = words.remove(0);
        out.push(Command {
            span: Span {
                len: raw.len() as u32,
                ..name.span
            },
            name,
            args: words,
            text: raw.trim().to_string(),
        });
    }
    out
}

/// Our side of a comparison: the engine after the deck, what it printed, and the first
/// error (execution stops there).
pub struct Ours {
    pub engine: Engine,
    pub screen: String,
    pub error: Option<Diagnostic>,
}

pub fn run_ours(deck: &str, dry_run: bool) -> Ours {
    let (out, buf) = Output::capture();
    let mut env = Env {
        vars: Variables::default(),
        out,
    };
    let mut engine = Engine::new(dry_run);
    let mut error = None;
    for cmd in commands(deck) {
        // `clear` belongs to the interpreter, which calls Executor::clear
        if cmd.name.text == "clear" {
            engine.clear();
            continue;
        }
        if let Err(e) = engine.execute(&cmd, &mut env) {
            error = Some(e);
            break;
        }
    }
    engine.finish(&mut env);
    let screen =
        String::from_utf8_lossy(&buf.lock().map(|b| b.clone()).unwrap_or_default()).into_owned();
    Ours {
        engine,
        screen,
        error,
    }
}

/// Run `deck` with Debian's lmp in `dir`; returns the log text. Fails loudly when lmp
/// is missing or fails.
pub fn run_lmp(dir: &Path, deck: &str) -> String {
    assert!(
        Path::new(LMP).exists(),
        "{LMP} is missing: these tests compare with Debian's LAMMPS (apt install lammps)"
    );
    let input = dir.join("in.deck");
    std::fs::write(&input, deck).expect("write deck");
    let st = Proc::new(LMP)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir)
        .env("OMP_NUM_THREADS", "1")
        .status()
        .expect("run lmp");
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    assert!(st.success(), "lmp failed on deck:\n{deck}\nlog:\n{log}");
    log
}

pub fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("tempdir")
}

pub fn path_str(p: &Path, name: &str) -> String {
    let full: PathBuf = p.join(name);
    full.to_string_lossy().into_owned()
}

/// One dump snapshot as text.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub step: i64,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

pub fn parse_dump(text: &str) -> Vec<Snapshot> {
    let lines: Vec<&str> = text.lines().collect();
    let mut snaps = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i] != "ITEM: TIMESTEP" {
            i += 1;
            continue;
        }
        let step: i64 = lines[i + 1].trim().parse().expect("step");
        let n: usize = lines[i + 3].trim().parse().expect("natoms");
        let columns: Vec<String> = lines[i + 8]
            .trim_start_matches("ITEM: ATOMS")
            .split_whitespace()
            .map(String::from)
            .collect();
        let rows = lines[i + 9..i + 9 + n]
            .iter()
            .map(|l| l.split_whitespace().map(String::from).collect())
            .collect();
        snaps.push(Snapshot {
            step,
            columns,
            rows,
        });
        i += 9 + n;
    }
    snaps
}

/// The value of column `col` of a snapshot row as f64.
pub fn col(s: &Snapshot, row: usize, col: &str) -> f64 {
    let j = s
        .columns
        .iter()
        .position(|c| c == col)
        .unwrap_or_else(|| panic!("no column {col}"));
    s.rows[row][j]
        .parse()
        .unwrap_or_else(|_| panic!("bad number {}", s.rows[row][j]))
}

/// Thermo blocks of a log: from each header (the memory line or, after `run ... pre
/// no`, the `Step` header) to `Loop time`, warnings left out.
pub fn thermo_block(log: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for l in log.lines() {
        if l.starts_with("Per MPI rank memory") {
            inside = true;
            continue;
        }
        if l.starts_with("Step ") {
            inside = true;
        }
        if l.starts_with("Loop time") {
            inside = false;
            out.push("<loop>".to_string());
            continue;
        }
        if inside && !l.starts_with("WARNING") {
            out.push(l.to_string());
        }
    }
    out
}

/// Like [`run_ours`] but keeps going after errors (as the interpreter's check mode
/// does); returns the number of failing commands.
pub fn run_ours_all(deck: &str, dry_run: bool) -> usize {
    let (out, _buf) = Output::capture();
    let mut env = Env {
        vars: Variables::default(),
        out,
    };
    let mut engine = Engine::new(dry_run);
    let mut errors = 0;
    for cmd in commands(deck) {
        if engine.execute(&cmd, &mut env).is_err() {
            errors += 1;
        }
    }
    engine.finish(&mut env);
    errors
}
