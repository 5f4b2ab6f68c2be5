//! The golden cases tools/make-golden recorded (golden/NAME/meta.json), each recorded
//! command turned into an lmp-rs command line: read by the lammps binary (Debian's `lmp`)
//! and the liggghts binary (Debian's `liggghts`). Also the dislocation-deck run that the
//! kernel equality tests (physics_threads, physics_kernel2d) compare, and the synthetic
//! runs directories of the `lmp-rs plot` tests (plot_accuracy, plot_sweep).

use std::path::{Path, PathBuf};

pub use super::repo;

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
    cases_in(&repo().join("golden"), program, rename_log)
}

/// The cases of one golden tree: golden/ (LAMMPS 2021 and LIGGGHTS) or golden/lammps-2025/
/// (LAMMPS 22 Jul 2025, `tools/make-golden --lammps 2025`).
pub fn cases_in(root: &Path, program: &str, rename_log: Option<(&str, &str)>) -> Vec<Case> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(root) else {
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

/// Run `check` on every case whose name `filter` selects, printing the line it returns
/// for a pass; then fail with `none` if no case was selected, or with every failure
/// report `check` returned.
pub fn check_cases(
    cases: &[Case],
    filter: impl Fn(&str) -> bool,
    none: &str,
    check: impl Fn(&Case) -> Result<String, String>,
) {
    let mut failures = Vec::new();
    let mut ran = 0;
    for c in cases.iter().filter(|c| filter(&c.name)) {
        ran += 1;
        match check(c) {
            Ok(line) => eprintln!("{line}"),
            Err(e) => failures.push(e),
        }
    }
    assert!(ran > 0, "{none}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// (file name, path) of every file golden/NAME/ holds, in directory order.
pub fn golden_files(case: &Case) -> Result<Vec<(String, PathBuf)>, String> {
    Ok(std::fs::read_dir(&case.dir)
        .map_err(|e| e.to_string())?
        .flatten()
        .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
        .collect())
}

/// The frames of dump file `p`; errors are prefixed with its golden file name `fname`.
pub fn read_frames(p: &Path, fname: &str) -> Result<Vec<lmp_rs::io::read_dump::Frame>, String> {
    lmp_rs::io::read_dump::frames(&read(p)?).map_err(|e| format!("{fname}: {e}"))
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

/// Run lammps_decks/in.dislocation with lmp-rs in a fresh scratch directory: `-var K V`
/// for each of `vars`, `-threads threads`, the environment variable `env` (a kernel
/// switch) set to 1 if given, and the input `post` run after the deck if given (then the
/// deck runs from a copy in the scratch directory that includes post.in at its end).
/// Returns (the thermo rows of the log, the text of the dump file `dump`).
pub fn run_dislocation(
    vars: &[(&str, &str)],
    threads: &str,
    env: Option<&str>,
    post: Option<&str>,
    dump: &str,
) -> (String, String) {
    run_dislocation_as("2021", vars, threads, env, post, dump)
}

/// [`run_dislocation`] with `-lammps release`.
pub fn run_dislocation_as(
    release: &str,
    vars: &[(&str, &str)],
    threads: &str,
    env: Option<&str>,
    post: Option<&str>,
    dump: &str,
) -> (String, String) {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut deck = repo().join("lammps_decks/in.dislocation");
    if let Some(post) = post {
        std::fs::write(dir.path().join("post.in"), post).expect("write post.in");
        let input = std::fs::read_to_string(&deck).expect("deck") + "\ninclude post.in\n";
        deck = dir.path().join("in.t");
        std::fs::write(&deck, input).expect("write deck");
    }
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"));
    cmd.current_dir(dir.path())
        .args(["-log", "log.t", "-screen", "none", "-threads", threads])
        .args(["-lammps", release]);
    for (k, v) in vars {
        cmd.args(["-var", k, v]);
    }
    if let Some(e) = env {
        cmd.env(e, "1");
    }
    cmd.args(["-in", deck.to_str().expect("utf-8 path")]);
    let out = cmd.output().expect("run lmp-rs");
    assert!(
        out.status.success(),
        "lmp-rs failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = std::fs::read_to_string(dir.path().join("log.t")).expect("log");
    let thermo: String = log
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<i64>().is_ok())
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let dump = std::fs::read_to_string(dir.path().join(dump)).expect(dump);
    (thermo, dump)
}

/// RUNS/NAME/ (created) with a log.lammps as the dislocation deck prints it for 18 atoms:
/// a relax run of 1000 steps whose thermo rows are `relax_rows`, then a shear run of
/// `shear_steps` steps with one row per (step, sigma_xy, gamma) of `shear`.
pub fn write_run_log(
    runs: &Path,
    name: &str,
    relax_rows: &str,
    shear: &[(u64, f64, f64)],
    shear_steps: u64,
) -> PathBuf {
    use std::fmt::Write as _;
    let dir = runs.join(name);
    std::fs::create_dir(&dir).unwrap();
    let mut t = String::from("LAMMPS (29 Sep 2021 - Update 2)\n");
    t += "Per MPI rank memory allocation (min/avg/max) = 1 | 1 | 1 Mbytes\n";
    t += "Step Atoms v_sxx v_syy v_sxy v_gamma c_zbar \n";
    t += relax_rows;
    t += "Loop time of 1 on 1 procs for 1000 steps with 18 atoms\n\n";
    t += "Per MPI rank memory allocation (min/avg/max) = 1 | 1 | 1 Mbytes\n";
    t += "Step Atoms v_sxx v_syy v_sxy v_gamma c_zbar \n";
    for (step, s, g) in shear {
        let _ = writeln!(t, "{step} 18 -11000 -9000 {s} {g} 5.9 ");
    }
    let _ = writeln!(
        t,
        "Loop time of 1 on 1 procs for {shear_steps} steps with 18 atoms"
    );
    std::fs::write(dir.join("log.lammps"), t).unwrap();
    dir
}

/// `lmp-rs plot MODE RUNS -o OUT` arguments (MODE: --sweep, --accuracy).
pub fn plot_args(mode: &str, runs: &Path, out: &Path) -> Vec<String> {
    vec![
        mode.into(),
        runs.to_string_lossy().into_owned(),
        "-o".into(),
        out.to_string_lossy().into_owned(),
    ]
}

/// The data rows (header skipped) of a CSV file `plot` wrote, split at commas.
pub fn csv_rows(path: &Path) -> Vec<Vec<String>> {
    let csv = std::fs::read_to_string(path).unwrap();
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// The file is a PNG image.
pub fn assert_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[1..4], b"PNG", "{}", path.display());
}
