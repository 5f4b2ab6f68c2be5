//! Every input deck shipped in Debian's lammps-examples (/usr/share/lammps/examples) goes
//! through the lmp-rs front end (check mode, with an executor that accepts every command
//! and answers every formula reference with 1). lmp runs all of these decks, so none may
//! produce a syntax-level error: quoting, continuation, substitution syntax, formula
//! syntax, or an interpreter command's arguments. (Semantic errors that come from the
//! fake answers, such as a division by a fake 0, are allowed.)
//!
//! A binary of its own: it changes the working directory, which every other test binary
//! relies on.

use lmp_rs::diag::Diagnostic;
use lmp_rs::io::log_streams::Output;
use lmp_rs::script::command::{Command, Env, Executor, Flow};
use lmp_rs::script::vars::context::EvalContext;
use lmp_rs::script::vars::variables::Variables;
use lmp_rs::script::vars::EvalError;
use lmp_rs::script::{InterpOptions, Interpreter};
use std::path::{Path, PathBuf};

const EXAMPLES: &str = "/usr/share/lammps/examples";

/// Messages that mean the front end misread the deck.
const SYNTAX_ERRORS: &[&str] = &[
    "Unbalanced quotes",
    "quote not followed by white-space",
    "Invalid variable name",
    "Invalid immediate variable",
    "Invalid syntax in variable formula",
    "Invalid Boolean syntax",
    "Incorrect conversion",
    "Illegal",
    "Unknown command",
    "Label wasn't found",
    "Cannot open input script",
    "nested too deeply",
];

struct AcceptAll;

impl EvalContext for AcceptAll {
    fn box_exists(&self) -> bool {
        true
    }
    fn thermo_keyword(&mut self, _name: &str) -> Option<Result<f64, EvalError>> {
        Some(Ok(1.0))
    }
    fn compute_global(&mut self, _id: &str, _i: usize, _j: usize) -> Result<f64, EvalError> {
        Ok(1.0)
    }
    fn fix_global(&mut self, _id: &str, _i: usize, _j: usize) -> Result<f64, EvalError> {
        Ok(1.0)
    }
    fn atom_value(&mut self, _name: &str, _id: i64) -> Result<f64, EvalError> {
        Ok(1.0)
    }
    fn group_function(&mut self, _f: &str, _g: &str, _a: &[&str]) -> Result<f64, EvalError> {
        Ok(1.0)
    }
    fn special_function(&mut self, _f: &str, _a: &[&str]) -> Result<f64, EvalError> {
        Ok(1.0)
    }
    fn run_window(&mut self) -> Option<(i64, i64, f64)> {
        Some((0, 100, 0.001))
    }
}

impl Executor for AcceptAll {
    fn execute(&mut self, _cmd: &Command, _env: &mut Env) -> Result<Flow, Diagnostic> {
        Ok(Flow::Continue)
    }
}

fn decks(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            decks(&p, out);
        } else if p.file_name().is_some_and(|n| {
            let n = n.to_string_lossy();
            n.starts_with("in.") && !n.ends_with(".gz")
        }) {
            out.push(p);
        }
    }
}

#[test]
fn lammps_example_decks_parse() {
    assert!(
        Path::new(EXAMPLES).is_dir(),
        "{EXAMPLES} is missing: install Debian's lammps-examples package (tools/test does)"
    );
    let mut all = Vec::new();
    decks(Path::new(EXAMPLES), &mut all);
    all.sort();
    assert!(all.len() > 100, "only {} decks found", all.len());
    let mut bad = Vec::new();
    for deck in &all {
        // LAMMPS resolves include/jump paths against the working directory, and the
        // examples are run from their own directory. This test binary has one test, so
        // changing the directory affects nothing else.
        let (Some(dir), Some(name)) = (deck.parent(), deck.file_name()) else {
            continue;
        };
        std::env::set_current_dir(dir).expect("cd");
        let (out, _screen) = Output::capture();
        let env = Env {
            vars: Variables::default(),
            out,
        };
        let opts = InterpOptions {
            check: true,
            echo_log: false,
            max_idle_jumps: 10_000,
            max_lines: 200_000,
            ..InterpOptions::default()
        };
        let mut interp = Interpreter::new(env, opts);
        let _ = interp.run_file(&name.to_string_lossy(), &mut AcceptAll);
        for d in interp.diagnostics() {
            if SYNTAX_ERRORS.iter().any(|s| d.message.contains(s)) {
                bad.push(format!(
                    "{}: {}",
                    deck.display(),
                    interp.sources().render(d)
                ));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "{} syntax errors:\n{}",
        bad.len(),
        bad.join("\n")
    );
}
