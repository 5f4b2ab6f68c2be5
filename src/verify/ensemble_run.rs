//! `lmp-rs verify --ensemble K`: K lmp-rs replicas of a deck, each perturbed at the
//! rounding level (`-perturb i`), and one or more reference runs (LAMMPS, or lmp-rs with
//! other arguments), run side by side on `jobs` cores; then [`super::ensemble::compare`].

use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::Instant;

use super::ensemble::{self, EnsembleOptions, EnsembleReport};
use super::run::var_args;
use super::VerifyError;

/// What the ensemble is compared with.
#[derive(Clone, Debug)]
pub enum Reference {
    /// Real LAMMPS: `lmp` (under `mpirun -np N` when N > 1), run `runs` times; more than
    /// once only with [`EnsembleRun::vary`] (LAMMPS itself cannot be perturbed).
    Lammps { lmp: String, np: usize, runs: usize },
    /// lmp-rs with these extra arguments (another setting, another `-var`), run `runs`
    /// times, perturbed with seeds other than the replicas'.
    LmpRs { args: Vec<String>, runs: usize },
}

#[derive(Clone, Debug)]
pub struct EnsembleRun {
    pub deck: PathBuf,
    pub vars: Vec<(String, Vec<String>)>,
    pub replicas: usize,
    /// Processes at a time (each lmp-rs runs one thread).
    pub jobs: usize,
    pub reference: Reference,
    pub options: EnsembleOptions,
    /// `--vary VAR`: the replicas differ by the deck's own random seed, `-var VAR v` (each
    /// run its own v), so the ensemble spans initial states rather than roundings, and the
    /// reference runs take other values of VAR.
    pub vary: Option<String>,
    /// `-lammps`: the release the replicas (and lmp-rs references) follow. Unlike plain
    /// verify, an ensemble does not take it from the reference binary's banner, so that
    /// 2021 replicas can be judged against LAMMPS 2025 (README, statistical verification).
    pub lammps: Option<crate::engine::version::LammpsVersion>,
}

/// Values of a `--vary` variable: replicas 100001.., references 200001.. (positive, as
/// LAMMPS's random seeds must be).
const VARY_REPLICA: u64 = 100_000;
const VARY_REFERENCE: u64 = 200_000;

/// Seeds of reference lmp-rs runs start here, far from the replicas' 1..=K.
const REFERENCE_SEED: u64 = 1_000_001;

struct Job {
    label: String,
    cmd: Command,
    dir: tempfile::TempDir,
}

fn scratch(prefix: &str) -> Result<tempfile::TempDir, VerifyError> {
    tempfile::Builder::new()
        .prefix(prefix)
        .tempdir()
        .map_err(|e| VerifyError::Io(e.to_string()))
}

fn failure(label: &str, dir: &Path, status: std::process::ExitStatus) -> VerifyError {
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    let tail: Vec<&str> = log.lines().rev().take(8).collect();
    VerifyError::Run(format!(
        "{label} failed ({status}):\n{}",
        tail.into_iter().rev().collect::<Vec<_>>().join("\n")
    ))
}

/// Run every job, `jobs` at a time, printing progress on stderr; keep each scratch dir.
fn run_all(
    jobs: Vec<Job>,
    parallel: usize,
) -> Result<Vec<(String, tempfile::TempDir)>, VerifyError> {
    let total = jobs.len();
    let start = Instant::now();
    let mut queue = jobs.into_iter();
    let mut running: Vec<(String, Child, tempfile::TempDir)> = Vec::new();
    let mut done = Vec::new();
    loop {
        while running.len() < parallel.max(1) {
            let Some(mut job) = queue.next() else { break };
            let child = job
                .cmd
                .current_dir(job.dir.path())
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .spawn()
                .map_err(|e| VerifyError::Run(format!("cannot start {}: {e}", job.label)))?;
            running.push((job.label, child, job.dir));
        }
        if running.is_empty() {
            break;
        }
        let mut finished = None;
        for (i, (_, child, _)) in running.iter_mut().enumerate() {
            if let Some(status) = child
                .try_wait()
                .map_err(|e| VerifyError::Run(e.to_string()))?
            {
                finished = Some((i, status));
                break;
            }
        }
        match finished {
            Some((i, status)) => {
                let (label, _, dir) = running.swap_remove(i);
                if !status.success() {
                    return Err(failure(&label, dir.path(), status));
                }
                eprintln!(
                    "[ensemble] {label} done ({} of {total}, {:.1} s)",
                    done.len() + 1,
                    start.elapsed().as_secs_f64()
                );
                done.push((label, dir));
            }
            None => std::thread::sleep(std::time::Duration::from_millis(50)),
        }
    }
    Ok(done)
}

/// Run the replicas and the reference, then compare their logs.
pub fn run(spec: &EnsembleRun) -> Result<EnsembleReport, VerifyError> {
    let deck = std::fs::canonicalize(&spec.deck).map_err(|e| {
        VerifyError::Io(format!(
            "cannot open input script {}: {e}",
            spec.deck.display()
        ))
    })?;
    let common: Vec<String> = ["-in".to_string(), deck.to_string_lossy().into_owned()]
        .into_iter()
        .chain(var_args(&spec.vars))
        .chain(["-log", "log.lammps", "-screen", "none"].map(String::from))
        .collect();
    let me = std::env::current_exe().map_err(|e| VerifyError::Run(e.to_string()))?;
    if let Some(v) = &spec.vary {
        if spec.vars.iter().any(|(n, _)| n == v) {
            return Err(VerifyError::Run(format!(
                "--vary {v}: -var {v} is also given; the ensemble sets it per run"
            )));
        }
    }
    let vary = |base: u64, i: usize| -> Vec<String> {
        match &spec.vary {
            Some(v) => vec!["-var".into(), v.clone(), (base + i as u64).to_string()],
            None => Vec::new(),
        }
    };
    let lmp_rs = |seed: u64, extra: &[String]| {
        let mut c = Command::new(&me);
        c.args(&common);
        // before `extra`, so that a reference's own `-lammps` (--ref-lmp-rs) wins
        if let Some(v) = spec.lammps {
            c.args(["-lammps", v.name()]);
        }
        c.args(["-threads", "1", "-perturb", &seed.to_string()])
            .args(extra);
        c
    };
    let mut jobs = Vec::new();
    for i in 1..=spec.replicas {
        jobs.push(Job {
            label: format!("replica {i}"),
            cmd: lmp_rs(i as u64, &vary(VARY_REPLICA, i)),
            dir: scratch("lmp-rs-ensemble-")?,
        });
    }
    match &spec.reference {
        Reference::Lammps { lmp, np, runs } => {
            for j in 1..=*runs {
                let mut c = if *np > 1 {
                    let mut c = Command::new("mpirun");
                    // Debian's Open MPI refuses root without this; harmless otherwise.
                    c.args(["--allow-run-as-root", "-np", &np.to_string(), lmp]);
                    c
                } else {
                    Command::new(lmp)
                };
                c.args(&common)
                    .args(vary(VARY_REFERENCE, j))
                    .env("OMP_NUM_THREADS", "1");
                jobs.push(Job {
                    label: format!("reference {j} ({lmp}, {np} rank(s))"),
                    cmd: c,
                    dir: scratch("lmp-rs-ensemble-lmp-")?,
                });
            }
        }
        Reference::LmpRs { args, runs } => {
            for j in 1..=*runs {
                let mut extra = args.clone();
                extra.extend(vary(VARY_REFERENCE, j));
                jobs.push(Job {
                    label: format!("reference {j} (lmp-rs {})", args.join(" ")),
                    cmd: lmp_rs(REFERENCE_SEED + j as u64, &extra),
                    dir: scratch("lmp-rs-ensemble-ref-")?,
                });
            }
        }
    }
    let done = run_all(jobs, spec.jobs)?;
    let mut replicas = Vec::new();
    let mut references = Vec::new();
    for (label, dir) in &done {
        let path = dir.path().join("log.lammps");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| VerifyError::Io(format!("{label}: {}: {e}", path.display())))?;
        let blocks = crate::io::read_log::thermo_blocks(&text);
        if blocks.is_empty() {
            return Err(VerifyError::Content(format!("{label}: no thermo output")));
        }
        if label.starts_with("replica") {
            replicas.push(blocks);
        } else {
            references.push(blocks);
        }
    }
    ensemble::compare(&replicas, &references, spec.options)
}
