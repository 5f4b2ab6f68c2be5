//! Helpers for the engine tests: a driver for `Engine` that feeds it the commands of a deck
//! as the lexer splits them (no interpreter: no substitution, no control flow), and a runner
//! for Debian's `lmp`. The engine test files use it as `util`.

use std::path::{Path, PathBuf};
use std::process::Command as Proc;

use lmp_rs::diag::Diagnostic;
use lmp_rs::engine::Engine;
use lmp_rs::io::log_streams::Output;
use lmp_rs::script::command::{Env, Executor};
use lmp_rs::script::vars::variables::Variables;

// The engine tests `use util::*`; binaries that use only a part would call the rest unused.
#[allow(unused_imports)]
pub use super::{col, commands, frames as parse_dump, LMP};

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

/// One dump snapshot, as `lmp_rs::io::read_dump` reads it.
pub type Snapshot = lmp_rs::io::read_dump::Frame;

/// Thermo blocks of a log as text: from each header (the memory line or, after `run ...
/// pre no`, the `Step` header) to `Loop time`, warnings left out. Text, not numbers: the
/// tests compare the layout byte for byte (column widths, `%g` forms), which the numeric
/// reader `support::thermo` cannot see.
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
