//! The binary as users call it: exit codes, rendered errors, and emit/verify against the
//! real LAMMPS binary (Debian's `lmp`, which CI installs; these tests fail if it is absent).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::{LIGGGHTS, LMP, MPIRUN};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
}

fn deck(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("lammps_decks/cli")
        .join(name)
}

fn run_in(dir: &Path, cmd: &mut Command) -> Output {
    cmd.current_dir(dir).output().expect("program starts")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn require_lmp() {
    // From a scratch directory: LAMMPS-family binaries open a log where they start.
    let tmp = tempfile::tempdir().unwrap();
    let ok = Command::new(LMP)
        .arg("-h")
        .current_dir(tmp.path())
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(ok, "Debian's lmp is required (apt-get install lammps)");
}

#[test]
fn unknown_command_names_file_line_column_and_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.bad"), "units si\npair_stlye granular\n").unwrap();
    for args in [
        vec!["-in", "in.bad", "-log", "none"],
        vec!["check", "-in", "in.bad"],
    ] {
        let out = run_in(dir.path(), bin().args(&args));
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = text(&out.stderr);
        assert!(err.contains("--> in.bad:2:1"), "{err}");
        assert!(err.contains("pair_stlye"), "{err}");
        assert!(err.contains("^^^^^^^^^^"), "{err}");
        assert!(err.contains("pair_style"), "no suggestion in: {err}");
    }
}

#[test]
fn check_accepts_a_valid_deck_without_running_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_in(
        dir.path(),
        bin().args(["check", "-in"]).arg(deck("in.loop_pack")),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // Nothing was run, so no log was written.
    assert!(!dir.path().join("log.lammps").exists());
}

#[test]
fn bad_command_line_flags_exit_2() {
    let out = bin().args(["-inn", "x"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("did you mean -in"));
}

/// Every subcommand answers `--help` with its usage and exit 0 (check used to read standard
/// input instead; emit, verify and diff-versions printed an error); plot and render exit 2 on
/// bad input, as every other error does (1 means "differ").
#[test]
fn help_exits_0_and_plot_render_errors_exit_2() {
    for sub in [
        "check",
        "emit",
        "verify",
        "diff",
        "diff-versions",
        "plot",
        "render",
        "styles",
    ] {
        let out = bin()
            .args([sub, "--help"])
            .stdin(std::process::Stdio::null())
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{sub} --help: {}",
            text(&out.stderr)
        );
        let all = text(&out.stdout) + &text(&out.stderr);
        assert!(
            all.to_lowercase().contains("usage"),
            "{sub} --help printed:\n{all}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    for args in [
        [
            "plot", "no.log", "--x", "Step", "--y", "KinEng", "-o", "x.png",
        ]
        .as_slice(),
        ["render", "no.dump", "--color", "type", "-o", "x.png"].as_slice(),
    ] {
        let out = run_in(dir.path(), bin().args(args));
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            text(&out.stderr)
        );
    }
}

fn lmp_rs_log(dir: &Path) -> PathBuf {
    let out = run_in(
        dir,
        bin()
            .arg("-in")
            .arg(deck("in.loop_pack"))
            .args(["-log", "log.ours", "-screen", "none"]),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    dir.join("log.ours")
}

/// `lmp -in in.lammps` in the emit directory must give lmp-rs's thermo on the original deck.
fn emitted_deck_runs_the_same_in_lmp(data: bool) {
    require_lmp();
    let dir = tempfile::tempdir().unwrap();
    let ours = lmp_rs_log(dir.path());
    let mut emit = bin();
    emit.args(["emit", "-in"])
        .arg(deck("in.loop_pack"))
        .args(["-o", "out"]);
    if data {
        emit.arg("--data");
    }
    let out = run_in(dir.path(), &mut emit);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let out_dir = dir.path().join("out");
    assert_eq!(out_dir.join("data.lammps").exists(), data);
    let lmp = run_in(
        &out_dir,
        Command::new(LMP).args(["-in", "in.lammps", "-log", "log.lmp", "-screen", "none"]),
    );
    assert!(lmp.status.success(), "lmp failed on the emitted deck");
    let diff = bin()
        .arg("diff")
        .arg(out_dir.join("log.lmp"))
        .arg(&ours)
        .output()
        .unwrap();
    assert_eq!(diff.status.code(), Some(0), "{}", text(&diff.stdout));
}

#[test]
fn emitted_deck_matches_in_lmp() {
    emitted_deck_runs_the_same_in_lmp(false);
}

#[test]
fn emitted_deck_with_data_file_matches_in_lmp() {
    emitted_deck_runs_the_same_in_lmp(true);
}

#[test]
fn emit_is_a_fixed_point() {
    let dir = tempfile::tempdir().unwrap();
    let first = run_in(
        dir.path(),
        bin()
            .args(["emit", "-in"])
            .arg(deck("in.loop_pack"))
            .args(["-o", "a"]),
    );
    assert!(first.status.success(), "{}", text(&first.stderr));
    let second = run_in(
        dir.path(),
        bin().args(["emit", "-in", "a/in.lammps", "-o", "b"]),
    );
    assert!(second.status.success(), "{}", text(&second.stderr));
    let body = |p: &str| -> String {
        std::fs::read_to_string(dir.path().join(p))
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('#'))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body("a/in.lammps"), body("b/in.lammps"));
}

#[test]
fn verify_against_lmp_on_two_mpi_ranks() {
    require_lmp();
    crate::support::require(MPIRUN, "verify --np 2 runs lmp under Debian's mpirun");
    // The paper's scene, small and short: two MPI ranks sum forces in another order, so
    // agreement is to the tolerance, judged on each column's scale.
    let dislocation = Path::new(env!("CARGO_MANIFEST_DIR")).join("lammps_decks/in.dislocation");
    let out = bin()
        .args(["verify", "--np", "2", "--column-scaled", "-in"])
        .arg(dislocation)
        .args(["-var", "Nx", "16", "-var", "Ny", "8", "-var", "rate", "0.5"])
        .args([
            "-var",
            "relax_steps",
            "1000",
            "-var",
            "shear_steps",
            "2000",
            "-var",
            "mu",
            "0.1",
        ])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    assert!(text(&out.stdout).contains("PASS"));
}

#[test]
fn diff_exit_codes_say_agree_differ_error() {
    let dir = tempfile::tempdir().unwrap();
    let log = lmp_rs_log(dir.path());
    let same = bin().arg("diff").arg(&log).arg(&log).output().unwrap();
    assert_eq!(same.status.code(), Some(0));
    // One atom count changed in one thermo row must be reported as a difference.
    let t = std::fs::read_to_string(&log).unwrap();
    let changed = t.replacen("      50       36 ", "      50       37 ", 1);
    assert_ne!(changed, t, "test must perturb a value");
    let other = dir.path().join("log.other");
    std::fs::write(&other, changed).unwrap();
    let differ = bin().arg("diff").arg(&log).arg(&other).output().unwrap();
    assert_eq!(differ.status.code(), Some(1), "{}", text(&differ.stdout));
    let missing = bin()
        .arg("diff")
        .arg(&log)
        .arg(dir.path().join("nope"))
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
}

#[test]
fn styles_lists_the_registry() {
    let out = bin().arg("styles").output().unwrap();
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(s.contains("variable"), "{s}");
}

#[test]
fn sigint_finishes_the_step_keeps_the_log_and_saves_the_atoms() {
    let dir = tempfile::tempdir().unwrap();
    let dislocation = Path::new(env!("CARGO_MANIFEST_DIR")).join("lammps_decks/in.dislocation");
    // The embedded default runs for about a minute: long enough to be interrupted.
    let child = bin()
        .arg("-in")
        .arg(dislocation)
        .args(["-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the shear run has printed thermo, then interrupt.
    let log = dir.path().join("log.lammps");
    let started = std::time::Instant::now();
    while !std::fs::read_to_string(&log).is_ok_and(|t| t.matches("Loop time").count() >= 1) {
        assert!(
            started.elapsed().as_secs() < 60,
            "relax phase did not finish in time"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(err.contains("interrupted by signal 2"), "{err}");
    let saved: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .filter(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            n.starts_with("interrupted.") && n.ends_with(".data")
        })
        .collect();
    assert_eq!(saved.len(), 1, "one data file expected");
    let data =
        lmp_rs::io::data_file::parse(&std::fs::read_to_string(saved[0].path()).unwrap()).unwrap();
    assert_eq!(data.atoms.len(), 585);
    // Every thermo line written before the signal is in the log.
    let blocks = lmp_rs::io::read_log::thermo_blocks(&std::fs::read_to_string(&log).unwrap());
    assert_eq!(blocks.len(), 2);
    assert!(!blocks[1].rows.is_empty());
}

#[test]
fn emitted_liggghts_deck_runs_the_same_in_liggghts() {
    // From a scratch directory: LAMMPS-family binaries open a log where they start.
    let tmp = tempfile::tempdir().unwrap();
    let ok = Command::new(LIGGGHTS)
        .arg("-h")
        .current_dir(tmp.path())
        .output()
        .is_ok_and(|o| !o.stdout.is_empty());
    assert!(
        ok,
        "Debian's liggghts is required (apt-get install liggghts)"
    );
    let dir = tempfile::tempdir().unwrap();
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("lammps_decks/liggghts/in.wall");
    let short = ["-var", "steps", "2000", "-var", "every", "500"];
    let ours = run_in(
        dir.path(),
        bin()
            .arg("-in")
            .arg(&deck)
            .args(short)
            .args(["-log", "none", "-screen", "none"]),
    );
    assert!(ours.status.success(), "{}", text(&ours.stderr));
    let emit = run_in(
        dir.path(),
        bin()
            .args(["emit", "--dialect", "liggghts", "-in"])
            .arg(&deck)
            .args(short)
            .args(["-o", "out"]),
    );
    assert!(emit.status.success(), "{}", text(&emit.stderr));
    let out = dir.path().join("out");
    let lig = run_in(
        &out,
        Command::new(LIGGGHTS).args(["-in", "in.liggghts", "-log", "none", "-screen", "none"]),
    );
    assert!(lig.status.success(), "liggghts failed on the emitted deck");
    let mut compared = 0;
    for e in std::fs::read_dir(&out).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with("dump") {
            let d = bin()
                .arg("diff")
                .arg(e.path())
                .arg(dir.path().join(&name))
                .args(["--rtol", "0"])
                .output()
                .unwrap();
            assert_eq!(d.status.code(), Some(0), "{}", text(&d.stdout));
            compared += 1;
        }
    }
    assert!(compared > 0, "no dump to compare");
    // A LAMMPS pair_style granular deck has no LIGGGHTS equivalent with the same numbers.
    let refused = run_in(
        dir.path(),
        bin()
            .args(["emit", "--dialect", "liggghts", "-in"])
            .arg(deck_path("lammps_decks/in.collide3d"))
            .args(["-o", "no"]),
    );
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        text(&refused.stderr).contains("no LIGGGHTS equivalent"),
        "{}",
        text(&refused.stderr)
    );
}

fn deck_path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}
