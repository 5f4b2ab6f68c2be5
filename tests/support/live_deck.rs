//! Run one deck (with its side files) under Debian's `lmp` and under lmp-rs, each in its
//! own scratch directory, and compare their thermo output and dumps.

use std::path::{Path, PathBuf};
use std::process::Command;

use lmp_rs::io::{read_dump, read_log};
use lmp_rs::verify::compare::{diff_dumps, diff_logs, Tolerance};

/// What one program left behind.
pub struct Outcome {
    pub code: Option<i32>,
    pub stderr: String,
    pub log: String,
    /// (file name, text) of every `dump.*` file.
    pub dumps: Vec<(String, String)>,
}

/// Run `program` on `deck` (a file name among `files`) in a fresh directory holding
/// `files` (name, text).
fn run(program: &str, files: &[(String, String)], deck: &str, vars: &[(&str, &str)]) -> Outcome {
    run_with(program, &[], files, deck, vars)
}

/// [`run`] with `pre` arguments before the deck's (lmp-rs's `-lammps 2025`).
fn run_with(
    program: &str,
    pre: &[&str],
    files: &[(String, String)],
    deck: &str,
    vars: &[(&str, &str)],
) -> Outcome {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let mut cmd = Command::new(program);
    cmd.args(pre)
        .args(["-in", deck, "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .env("OMP_NUM_THREADS", "1");
    for (k, v) in vars {
        cmd.args(["-var", k, v]);
    }
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run `{program}`: {e} (Debian's lmp is required)"));
    let log = std::fs::read_to_string(dir.path().join("log.lammps")).unwrap_or_default();
    let mut dumps = Vec::new();
    for e in std::fs::read_dir(dir.path()).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with("dump.") {
            dumps.push((name, std::fs::read_to_string(e.path()).unwrap()));
        }
    }
    dumps.sort();
    Outcome {
        code: out.status.code(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        log,
        dumps,
    }
}

pub fn run_lmp(files: &[(String, String)], deck: &str, vars: &[(&str, &str)]) -> Outcome {
    let o = run(super::LMP, files, deck, vars);
    assert_eq!(o.code, Some(0), "lmp failed on {deck}:\n{}", tail(&o.log));
    o
}

/// lmp, whatever its exit status (for decks that must fail).
pub fn run_lmp_any(files: &[(String, String)], deck: &str) -> Outcome {
    run(super::LMP, files, deck, &[])
}

pub fn run_rs(files: &[(String, String)], deck: &str, vars: &[(&str, &str)]) -> Outcome {
    run(super::LMP_RS, files, deck, vars)
}

/// LAMMPS 22 Jul 2025 (the PyPI build tools/lammps-2025 installs), which must succeed.
pub fn run_lmp_2025(files: &[(String, String)], deck: &str, vars: &[(&str, &str)]) -> Outcome {
    let lmp = super::lmp_2025();
    let lmp = lmp.to_str().unwrap_or("");
    super::require(lmp, "tools/lammps-2025 installs LAMMPS 22 Jul 2025");
    let o = run(lmp, files, deck, vars);
    assert_eq!(
        o.code,
        Some(0),
        "LAMMPS 2025 failed on {deck}:\n{}",
        tail(&o.log)
    );
    o
}

/// LAMMPS 22 Jul 2025, whatever its exit status (for decks that must fail).
pub fn run_lmp_2025_any(files: &[(String, String)], deck: &str, vars: &[(&str, &str)]) -> Outcome {
    let lmp = super::lmp_2025();
    let lmp = lmp.to_str().unwrap_or("");
    super::require(lmp, "tools/lammps-2025 installs LAMMPS 22 Jul 2025");
    run(lmp, files, deck, vars)
}

/// lmp-rs under LAMMPS 2025 semantics (`-lammps 2025`).
pub fn run_rs_2025(files: &[(String, String)], deck: &str, vars: &[(&str, &str)]) -> Outcome {
    run_with(super::LMP_RS, &["-lammps", "2025"], files, deck, vars)
}

pub fn tail(s: &str) -> String {
    let n = s.len().saturating_sub(3000);
    let mut k = n;
    while !s.is_char_boundary(k) {
        k += 1;
    }
    s[k..].to_string()
}

pub fn repo_file(rel: &str) -> (String, String) {
    let p: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    let name = p.file_name().unwrap().to_string_lossy().into_owned();
    (name, std::fs::read_to_string(&p).unwrap())
}

/// Lines of a log that start with one of `prefixes` (messages both programs print).
pub fn lines_with(log: &str, prefixes: &[&str]) -> Vec<String> {
    log.lines()
        .filter(|l| prefixes.iter().any(|p| l.starts_with(p)))
        .map(str::to_string)
        .collect()
}

/// Compare lmp-rs's thermo blocks and dumps with lmp's; Err holds the report.
pub fn compare(lmp: &Outcome, rs: &Outcome, tol: Tolerance) -> Result<(), String> {
    if rs.code != Some(0) {
        return Err(format!(
            "lmp-rs exited with {:?}:\n{}",
            rs.code,
            tail(&rs.stderr)
        ));
    }
    let a = read_log::thermo_blocks(&rs.log);
    let b = read_log::thermo_blocks(&lmp.log);
    let mut report = String::new();
    let r = diff_logs(&a, &b, tol, None);
    let mut ok = r.passed();
    report.push_str(&r.render());
    if rs.dumps.len() != lmp.dumps.len() {
        ok = false;
        report.push_str(&format!(
            "{} dump files against {}\n",
            rs.dumps.len(),
            lmp.dumps.len()
        ));
    }
    for ((na, ta), (nb, tb)) in rs.dumps.iter().zip(&lmp.dumps) {
        let fa = read_dump::frames(ta).map_err(|e| format!("{na}: {e}"))?;
        let fb = read_dump::frames(tb).map_err(|e| format!("{nb}: {e}"))?;
        let r = diff_dumps(&fa, &fb, tol, None);
        ok &= r.passed() && na == nb;
        report.push_str(&format!("-- {na}\n{}", r.render()));
    }
    if ok {
        Ok(())
    } else {
        Err(report)
    }
}

/// Bit-for-bit.
pub const EXACT: Tolerance = Tolerance {
    rtol: 0.0,
    atol: 0.0,
    column_scaled: false,
};
