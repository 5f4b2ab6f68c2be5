//! Every fixture deck in `lammps_decks/frontend/` is run through Debian's `lmp` (29 Sep
//! 2021) and through the lmp-rs interpreter (with no simulation behind it); every line
//! they print must be identical. A deck's `# lmp-args: -var NAME v1 v2 ...` line gives
//! command-line variables to both. Without `lmp` installed these tests fail: the real
//! binary is the judge, and CI installs it.

use lmp_rs::io::log_streams::Output;
use lmp_rs::script::command::{Env, NoSimulation};
use lmp_rs::script::vars::variables::Variables;
use lmp_rs::script::{InterpOptions, Interpreter};
use std::path::Path;
use std::process::Command;

use crate::support::LMP;
const DECK_DIR: &str = "lammps_decks/frontend";

/// `-var` groups from a deck's `# lmp-args:` line.
fn deck_vars(text: &str) -> Vec<(String, Vec<String>)> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("# lmp-args:") else {
            continue;
        };
        let words: Vec<&str> = rest.split_whitespace().collect();
        let mut i = 0;
        while i < words.len() {
            if words[i] == "-var" && i + 1 < words.len() {
                let name = words[i + 1].to_string();
                let mut vals = Vec::new();
                i += 2;
                while i < words.len() && !words[i].starts_with('-') {
                    vals.push(words[i].to_string());
                    i += 1;
                }
                out.push((name, vals));
            } else {
                i += 1;
            }
        }
    }
    out
}

fn test_env() {
    // Read by `variable ... getenv` in in.variables; the same value for lmp and lmp-rs.
    std::env::set_var("LMP_RS_FE_VAR", "hello");
}

/// The lines `lmp` prints for a deck, without its banner and timing lines.
fn lmp_lines(deck: &str, vars: &[(String, Vec<String>)], echo: &str) -> Vec<String> {
    assert!(
        Path::new(LMP).exists(),
        "{LMP} is not installed: install Debian's lammps package (tools/test does) to run \
         the front-end comparison tests"
    );
    let mut cmd = Command::new(LMP);
    // `# lmp-cwd: temp`: run lmp in a fresh directory (for decks whose lmp side effects,
    // like the universe-variable lock file, would collide between concurrent runs).
    let text = std::fs::read_to_string(deck).unwrap_or_default();
    let tmp = tempfile::tempdir().expect("tempdir");
    if text.lines().any(|l| l.trim() == "# lmp-cwd: temp") {
        let abs = std::fs::canonicalize(deck).expect("deck path");
        cmd.current_dir(tmp.path()).arg("-in").arg(abs);
    } else {
        cmd.args(["-in", deck]);
    }
    cmd.args(["-log", "none", "-echo", echo]);
    for (name, vals) in vars {
        cmd.arg("-var").arg(name).args(vals);
    }
    cmd.env("OMP_NUM_THREADS", "1")
        .env("LMP_RS_FE_VAR", "hello");
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {LMP}: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "lmp failed on {deck}:\n{stdout}");
    stdout
        .lines()
        .filter(|l| {
            !(l.starts_with("LAMMPS (")
                || l.contains("OMP_NUM_THREADS environment is not set")
                || l.starts_with("  using 1 OpenMP thread(s)")
                || l.starts_with("Total wall time:"))
        })
        .map(str::to_string)
        .collect()
}

/// The lines lmp-rs's interpreter prints for a deck.
fn lmp_rs_lines(deck: &str, vars: &[(String, Vec<String>)], echo: bool) -> Vec<String> {
    let (out, screen) = Output::capture();
    let env = Env {
        vars: Variables::default(),
        out,
    };
    let opts = InterpOptions {
        echo_screen: echo,
        echo_log: false,
        ..InterpOptions::default()
    };
    let mut interp = Interpreter::new(env, opts);
    for (name, vals) in vars {
        interp
            .set_cli_variable(name, vals.clone())
            .expect("cli variable");
    }
    let r = interp.run_file(deck, &mut NoSimulation);
    if let Err(d) = r {
        panic!("lmp-rs failed on {deck}:\n{}", interp.sources().render(&d));
    }
    let bytes = screen.lock().map(|b| b.clone()).unwrap_or_default();
    String::from_utf8_lossy(&bytes)
        .lines()
        .map(str::to_string)
        .collect()
}

/// Compare printed lines; with `echo`, also every echoed input line and substitution step
/// (`-echo screen`).
fn compare(name: &str, echo: bool) {
    test_env();
    let deck = format!("{DECK_DIR}/{name}");
    let text = std::fs::read_to_string(&deck).expect("deck");
    let vars = deck_vars(&text);
    let want = lmp_lines(&deck, &vars, if echo { "screen" } else { "none" });
    let got = lmp_rs_lines(&deck, &vars, echo);
    assert!(!want.is_empty(), "lmp printed nothing for {deck}");
    for (k, (w, g)) in want.iter().zip(&got).enumerate() {
        assert_eq!(
            g,
            w,
            "{deck}: printed line {} differs (left lmp-rs, right lmp)",
            k + 1
        );
    }
    assert_eq!(
        got.len(),
        want.len(),
        "{deck}: number of printed lines\nlmp-rs: {got:#?}\nlmp: {want:#?}"
    );
}

macro_rules! decks {
    ($($test:ident => $file:literal),* $(,)?) => {
        mod printed {
            $( #[test] fn $test() { super::compare($file, false); } )*
        }
        mod echoed {
            $( #[test] fn $test() { super::compare($file, true); } )*
        }
        const LISTED: &[&str] = &[$($file),*];
    };
}

decks! {
    deck_variables => "in.variables",
    deck_expressions => "in.expressions",
    deck_immediate => "in.immediate",
    deck_loops => "in.loops",
    deck_if => "in.if",
    deck_include => "in.include",
    deck_print => "in.print",
    deck_format => "in.format",
    deck_utf8 => "in.utf8",
    deck_edge => "in.edge",
    deck_universe => "in.universe",
    deck_partition => "in.partition",
}

#[test]
fn every_deck_is_listed() {
    for entry in std::fs::read_dir(DECK_DIR).expect("deck dir") {
        let name = entry
            .expect("entry")
            .file_name()
            .to_string_lossy()
            .to_string();
        if name.starts_with("in.") {
            assert!(
                LISTED.contains(&name.as_str()),
                "{name} is not run by tests/frontend_lmp.rs"
            );
        }
    }
}
