//! `lmp-rs verify`: run lmp-rs and real LAMMPS on the same deck, each in its own scratch
//! directory, and compare their logs and every dump file both wrote.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::compare::{DiffReport, Tolerance};
use super::VerifyError;
use crate::engine::version::LammpsVersion;

/// How to run the two programs.
#[derive(Clone, Debug)]
pub struct VerifyOptions {
    pub deck: PathBuf,
    /// `-var` pairs, passed to both programs.
    pub vars: Vec<(String, Vec<String>)>,
    pub lmp: String,
    /// MPI ranks for LAMMPS (`mpirun -np N lmp` when N > 1).
    pub np: usize,
    pub tolerance: Tolerance,
    /// The release whose semantics lmp-rs follows (`-lammps`, else the binary's banner).
    pub lammps: LammpsVersion,
}

/// The release of the LAMMPS binary `lmp`, from the banner its `-h` prints
/// ("Large-scale Atomic/Molecular Massively Parallel Simulator - 22 Jul 2025 - Update 4")
/// or a run prints ("LAMMPS (22 Jul 2025 - Update 4)").
pub fn lammps_release(lmp: &str) -> Result<LammpsVersion, VerifyError> {
    let out = Command::new(lmp)
        .arg("-h")
        .env("OMP_NUM_THREADS", "1")
        .output()
        .map_err(|e| VerifyError::Run(format!("cannot start {lmp}: {e}")))?;
    let text = String::from_utf8_lossy(&out.stdout);
    release_in_banner(&text).ok_or_else(|| {
        let first = text
            .lines()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("(nothing)");
        let known: Vec<String> = LammpsVersion::ALL
            .iter()
            .map(|v| format!("{} ({})", v.name(), v.banner_date()))
            .collect();
        VerifyError::Content(format!(
            "{lmp} -h names no LAMMPS release lmp-rs knows (its first line: {first:?}); \
             known: {}; give -lammps 2021|2025 to choose the semantics",
            known.join(", ")
        ))
    })
}

/// The release a LAMMPS banner or help text names, or lmp-rs's own first log line
/// ("lmp-rs 0.1.0 (LAMMPS 22 Jul 2025 - Update 4 semantics)"), if lmp-rs knows it.
pub fn release_in_banner(text: &str) -> Option<LammpsVersion> {
    text.lines().find_map(|l| {
        let l = l.trim();
        let date = if let Some(rest) = l.strip_prefix("LAMMPS (") {
            rest.strip_suffix(')')?
        } else if l.starts_with("lmp-rs ") {
            l.split_once("(LAMMPS ")?.1.strip_suffix(" semantics)")?
        } else {
            l.split_once("Parallel Simulator - ")?.1
        };
        LammpsVersion::ALL
            .iter()
            .copied()
            .find(|v| v.banner_date() == date.trim())
    })
}

/// One compared file.
pub struct FileReport {
    pub file: String,
    pub report: DiffReport,
}

/// `-var NAME V...` arguments for both programs.
pub(super) fn var_args(vars: &[(String, Vec<String>)]) -> Vec<String> {
    let mut a = Vec::new();
    for (n, v) in vars {
        a.push("-var".to_string());
        a.push(n.clone());
        a.extend(v.iter().cloned());
    }
    a
}

fn run(mut cmd: Command, dir: &Path, what: &str) -> Result<(), VerifyError> {
    let out = cmd
        .current_dir(dir)
        .output()
        .map_err(|e| VerifyError::Run(format!("cannot start {what}: {e}")))?;
    if out.status.success() {
        return Ok(());
    }
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    let tail: Vec<&str> = log.lines().rev().take(8).collect();
    Err(VerifyError::Run(format!(
        "{what} failed ({}):\n{}{}",
        out.status,
        String::from_utf8_lossy(&out.stderr),
        tail.into_iter().rev().collect::<Vec<_>>().join("\n")
    )))
}

/// Run both programs and compare. Relative paths inside the deck resolve against each
/// scratch directory.
pub fn verify(opts: &VerifyOptions) -> Result<Vec<FileReport>, VerifyError> {
    let deck = std::fs::canonicalize(&opts.deck).map_err(|e| {
        VerifyError::Io(format!(
            "cannot open input script {}: {e}",
            opts.deck.display()
        ))
    })?;
    let ours_dir = tempfile::Builder::new()
        .prefix("lmp-rs-verify-ours-")
        .tempdir()
        .map_err(|e| VerifyError::Io(e.to_string()))?;
    let theirs_dir = tempfile::Builder::new()
        .prefix("lmp-rs-verify-lmp-")
        .tempdir()
        .map_err(|e| VerifyError::Io(e.to_string()))?;
    let common: Vec<String> = ["-in".to_string(), deck.to_string_lossy().into_owned()]
        .into_iter()
        .chain(var_args(&opts.vars))
        .chain(["-log", "log.lammps", "-screen", "none"].map(String::from))
        .collect();

    let me = std::env::current_exe().map_err(|e| VerifyError::Run(e.to_string()))?;
    let mut ours = Command::new(me);
    ours.args(&common).args(["-lammps", opts.lammps.name()]);
    run(ours, ours_dir.path(), "lmp-rs")?;

    let mut theirs = if opts.np > 1 {
        let mut c = Command::new("mpirun");
        // Debian's Open MPI refuses root without this; harmless otherwise.
        c.args([
            "--allow-run-as-root",
            "-np",
            &opts.np.to_string(),
            &opts.lmp,
        ]);
        c
    } else {
        Command::new(&opts.lmp)
    };
    theirs.args(&common).env("OMP_NUM_THREADS", "1");
    run(theirs, theirs_dir.path(), "LAMMPS")?;

    let mut reports = Vec::new();
    let read = |p: PathBuf| {
        std::fs::read_to_string(&p).map_err(|e| VerifyError::Io(format!("{}: {e}", p.display())))
    };
    let mut names: Vec<String> = std::fs::read_dir(ours_dir.path())
        .map_err(|e| VerifyError::Io(e.to_string()))?
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    for name in names {
        let a = ours_dir.path().join(&name);
        let b = theirs_dir.path().join(&name);
        if !b.exists() {
            continue;
        }
        let ta = read(a)?;
        let report = if name == "log.lammps" {
            super::compare::diff_logs(
                &crate::io::read_log::thermo_blocks(&ta),
                &crate::io::read_log::thermo_blocks(&read(b)?),
                opts.tolerance,
                None,
            )
        } else if ta.starts_with("ITEM: TIMESTEP") {
            let fa = crate::io::read_dump::frames(&ta)
                .map_err(|e| VerifyError::Content(format!("lmp-rs {name}: {e}")))?;
            let fb = crate::io::read_dump::frames(&read(b)?)
                .map_err(|e| VerifyError::Content(format!("LAMMPS {name}: {e}")))?;
            super::compare::diff_dumps(&fa, &fb, opts.tolerance, None)
        } else {
            continue;
        };
        reports.push(FileReport { file: name, report });
    }
    Ok(reports)
}
