//! Shared by tests/golden.rs (Debian's `lmp`) and tests/liggghts_golden.rs (Debian's
//! `liggghts`): the golden cases tools/make-golden recorded, with each recorded command
//! turned into an lmp-rs command line.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// One golden case: golden/NAME/ and the recorded argv without the program name.
pub struct Case {
    pub name: String,
    pub dir: PathBuf,
    pub argv: Vec<String>,
}

/// Every golden whose recorded command runs `program` (`lmp` or `liggghts`), sorted by
/// name. The deck path is made absolute; a `-log` file named `rename_log.0` becomes
/// `rename_log.1` (lmp-rs writes its own log next to the golden's name).
pub fn cases(program: &str, rename_log: Option<(&str, &str)>) -> Vec<Case> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(repo().join("golden")) else {
        return out;
    };
    for e in entries.flatten() {
        let meta = e.path().join("meta.json");
        let Ok(text) = std::fs::read_to_string(&meta) else {
            continue;
        };
        let v: serde_json::Value = serde_json::from_str(&text).expect("meta.json is JSON");
        let cmd = v["command"].as_str().expect("meta.json has a command");
        let mut argv: Vec<String> = cmd.split_whitespace().map(str::to_string).collect();
        assert!(
            argv[0] == "lmp" || argv[0] == "liggghts",
            "{}: command starts with neither lmp nor liggghts",
            meta.display()
        );
        if argv[0] != program {
            continue;
        }
        argv.remove(0);
        for a in argv.iter_mut() {
            if a.starts_with("lammps_decks/") {
                *a = repo().join(&*a).to_string_lossy().into_owned();
            }
            if let Some((from, to)) = rename_log {
                if a == from {
                    *a = to.into();
                }
            }
        }
        out.push(Case {
            name: e.file_name().to_string_lossy().into_owned(),
            dir: e.path(),
            argv,
        });
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// Run lmp-rs on a case in a fresh scratch directory (kept alive by the returned guard).
pub fn run_lmp_rs(case: &Case) -> Result<tempfile::TempDir, String> {
    let tmp = tempfile::tempdir().map_err(|e| e.to_string())?;
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(&case.argv)
        .current_dir(tmp.path())
        .output()
        .map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(format!(
            "lmp-rs exited with {}:\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(tmp)
}

/// A file as text (lossy: LIGGGHTS logs may hold non-UTF-8 bytes).
pub fn read(p: &Path) -> Result<String, String> {
    let bytes = std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Every output file golden/NAME/ holds is byte for byte what tools/make-golden recorded
/// (its sha256 in meta.json), and `log` is among them. Returns the number of files checked.
pub fn check_recorded_outputs(cases: &[Case], log: &str) -> usize {
    let mut checked = 0;
    for c in cases {
        let meta: serde_json::Value =
            serde_json::from_str(&read(&c.dir.join("meta.json")).unwrap()).unwrap();
        let outputs = meta["outputs_sha256"].as_object().expect("outputs_sha256");
        assert!(outputs.contains_key(log), "{}: no log recorded", c.name);
        for (file, sha) in outputs {
            let path = c.dir.join(file);
            let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let out = std::process::Command::new("sha256sum")
                .arg(&path)
                .output()
                .unwrap();
            let got = String::from_utf8_lossy(&out.stdout);
            assert!(!bytes.is_empty());
            assert_eq!(
                got.split_whitespace().next(),
                sha.as_str(),
                "{} changed",
                path.display()
            );
            checked += 1;
        }
    }
    checked
}
