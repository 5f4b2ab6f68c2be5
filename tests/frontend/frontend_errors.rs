//! Invalid decks in `lammps_decks/frontend/errors/`: each names, on its first line
//! (`# expect: ...`), a substring of the error lmp-rs must report. The rendered
//! diagnostic (source line, caret under the offending word, help) is snapshot-tested, and
//! Debian's `lmp` must stop on the same deck with exactly the same error message, unless
//! the deck says `# lmp-differs: <why>`.

use lmp_rs::io::log_streams::Output;
use lmp_rs::script::command::{Env, NoSimulation};
use lmp_rs::script::vars::variables::Variables;
use lmp_rs::script::{InterpOptions, Interpreter};
use std::path::Path;
use std::process::Command;

use crate::support::LMP;

fn header(text: &str, key: &str) -> Option<String> {
    text.lines()
        .take_while(|l| l.starts_with('#'))
        .find_map(|l| l.strip_prefix(key).map(|r| r.trim().to_string()))
}

fn lmp_error(deck: &str) -> String {
    assert!(
        Path::new(LMP).exists(),
        "{LMP} is not installed: install Debian's lammps package (tools/test does)"
    );
    let out = Command::new(LMP)
        .args(["-in", deck, "-log", "none", "-echo", "none"])
        .env("OMP_NUM_THREADS", "1")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {LMP}: {e}"));
    let all = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let line = all.lines().find(|l| l.starts_with("ERROR")).unwrap_or("");
    // "ERROR: msg (src/file.cpp:123)" or "ERROR on proc 0: msg (src/...)": keep msg.
    let msg = line.split_once(": ").map_or("", |(_, m)| m);
    match msg.rfind(" (src/") {
        Some(k) => msg[..k].to_string(),
        None => msg.to_string(),
    }
}

/// lmp's error for every deck, run a few at a time (each lmp start takes a while).
fn lmp_errors(root: &str) -> std::collections::HashMap<String, String> {
    let dir = Path::new(root).join("lammps_decks/frontend/errors");
    let mut decks: Vec<String> = std::fs::read_dir(dir)
        .expect("errors dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.starts_with("in."))
        .map(|n| format!("lammps_decks/frontend/errors/{n}"))
        .filter(|p| {
            let text = std::fs::read_to_string(p).unwrap_or_default();
            header(&text, "# lmp-differs:").is_none()
        })
        .collect();
    decks.sort();
    let per_thread = decks.len().div_ceil(4).max(1);
    std::thread::scope(|s| {
        let handles: Vec<_> = decks
            .chunks(per_thread)
            .map(|c| {
                s.spawn(move || {
                    c.iter()
                        .map(|d| (d.clone(), lmp_error(d)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("lmp thread"))
            .collect()
    })
}

#[test]
fn error_decks() {
    let root = env!("CARGO_MANIFEST_DIR");
    let lmp = lmp_errors(root);
    insta::glob!("../../lammps_decks/frontend/errors", "in.*", |path| {
        let rel = path
            .strip_prefix(root)
            .map(|p| p.to_string_lossy().to_string())
            .unwrap_or_else(|_| path.to_string_lossy().to_string());
        let text = std::fs::read_to_string(path).expect("deck");
        let expect = header(&text, "# expect:").expect("first line: # expect: <message>");
        let (out, _screen) = Output::capture();
        let env = Env {
            vars: Variables::default(),
            out,
        };
        // `# max-idle-jumps: N` shortens the infinite-loop deck (the default is a million).
        let mut opts = InterpOptions::default();
        if let Some(n) = header(&text, "# max-idle-jumps:") {
            opts.max_idle_jumps = n.parse().expect("max-idle-jumps");
        }
        let mut interp = Interpreter::new(env, opts);
        let err = interp
            .run_file(&rel, &mut NoSimulation)
            .expect_err("the deck must fail");
        assert!(
            err.message.contains(&expect),
            "{rel}: expected an error containing {expect:?}, got {:?}",
            err.message
        );
        assert!(err.span.is_some(), "{rel}: the error has no span");
        insta::assert_snapshot!(interp.sources().render(&err));
        if header(&text, "# lmp-differs:").is_none() {
            // The whole message, word for word.
            let want = lmp.get(&rel).cloned().unwrap_or_default();
            assert_eq!(
                err.message, want,
                "{rel}: lmp-rs and lmp disagree on the error"
            );
        }
    });
}
