//! `verify --ensemble` and `diff --ensemble` on a chaotic deck (lammps_decks/stats/in.settle2d,
//! made small here): rounding-level replicas of lmp-rs against another rounding of the same
//! physics (lmp-rs with other seeds, LAMMPS on 1 and 2 MPI ranks) must agree; against
//! changed physics (μ 0.5 → 0.1) they must not, and the verdict names the columns.

use std::process::Command;

use crate::support::{repo, require, LMP, LMP_RS, MPIRUN};

/// 120 discs settling for 8000 steps: the replicas decorrelate by step ~3000.
const SMALL: &[&str] = &[
    "-var", "nx", "12", "-var", "ny", "10", "-var", "steps", "6000",
];

fn deck() -> String {
    repo()
        .join("lammps_decks/stats/in.settle2d")
        .to_string_lossy()
        .into_owned()
}

fn verify(extra: &[&str]) -> (i32, String) {
    let out = Command::new(LMP_RS)
        .args(["verify", "-in", &deck(), "--ensemble", "6", "--jobs", "2"])
        .args(SMALL)
        .args(extra)
        .output()
        .expect("run lmp-rs verify");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("[ensemble] replica"),
        "progress is shown: {stderr}"
    );
    (out.status.code().unwrap_or(-1), stdout)
}

#[test]
fn ensemble_agrees_with_other_roundings_of_the_same_physics() {
    let (code, report) = verify(&["--ref-lmp-rs", "-var seed 4127", "--references", "2"]);
    assert_eq!(code, 0, "{report}");
    assert!(report.contains("AGREE"), "{report}");
    // the replicas did decorrelate: KinEng is judged statistically, Atoms exactly
    assert!(report.contains("same (deterministic)"), "{report}");
    assert!(
        report
            .lines()
            .any(|l| l.starts_with("KinEng") && l.contains("window")),
        "{report}"
    );
}

#[test]
fn ensemble_detects_a_change_of_friction() {
    let (code, report) = verify(&["--ref-lmp-rs", "-var mu 0.1"]);
    assert_eq!(code, 1, "{report}");
    let differ = report
        .lines()
        .find(|l| l.starts_with("DIFFER: "))
        .unwrap_or_else(|| panic!("{report}"));
    assert!(
        differ.contains("c_zbar") || differ.contains("v_ymean"),
        "{differ}"
    );
}

#[test]
fn ensemble_agrees_with_lammps_on_one_and_two_ranks() {
    require(LMP, "apt-get install lammps");
    require(MPIRUN, "apt-get install openmpi-bin");
    for np in ["1", "2"] {
        let (code, report) = verify(&["--lmp", LMP, "--np", np]);
        assert_eq!(code, 0, "np {np}:\n{report}");
    }
}

#[test]
fn diff_ensemble_judges_logs_on_disk() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, seed: &str, extra: &[&str]| {
        let st = Command::new(LMP_RS)
            .current_dir(dir.path())
            .args(["-in", &deck(), "-screen", "none", "-threads", "1"])
            .args(SMALL)
            .args(["-perturb", seed, "-log", name])
            .args(extra)
            .status()
            .unwrap();
        assert!(st.success());
        name.to_string()
    };
    let replicas: Vec<String> = (1..=5)
        .map(|i| run(&format!("r{i}"), &i.to_string(), &[]))
        .collect();
    let same = run("same", "99", &[]);
    let slippery = run("slippery", "99", &["-var", "mu", "0.1"]);
    let diff = |reference: &str| {
        let out = Command::new(LMP_RS)
            .current_dir(dir.path())
            .args(["diff", "--ensemble", &replicas.join(","), reference])
            .output()
            .unwrap();
        (
            out.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&out.stdout).into_owned(),
        )
    };
    let (code, report) = diff(&same);
    assert_eq!(code, 0, "{report}");
    let (code, report) = diff(&slippery);
    assert_eq!(code, 1, "{report}");
    // one replica is no ensemble
    let out = Command::new(LMP_RS)
        .current_dir(dir.path())
        .args(["diff", "--ensemble", "r1", &same])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("at least 2 replicas"));
}

#[test]
fn perturb_changes_the_run_only_at_the_rounding_level_first() {
    // two seeds start one ulp apart: step 0 agrees to ~1e-15, the end does not
    let dir = tempfile::tempdir().unwrap();
    for seed in ["1", "2"] {
        let st = Command::new(LMP_RS)
            .current_dir(dir.path())
            .args(["-in", &deck(), "-screen", "none", "-threads", "1"])
            .args(SMALL)
            .args(["-perturb", seed, "-log", &format!("log.{seed}")])
            .status()
            .unwrap();
        assert!(st.success());
    }
    let read = |s: &str| {
        crate::support::thermo(
            &std::fs::read_to_string(dir.path().join(format!("log.{s}"))).unwrap(),
        )
    };
    let (a, b) = (read("1"), read("2"));
    let ke = a[0].column("KinEng").unwrap();
    let (first_a, first_b) = (a[0].rows[0][ke], b[0].rows[0][ke]);
    assert_eq!(first_a, first_b, "velocities are not perturbed");
    let y = a[0].column("v_ymean").unwrap();
    let (y0a, y0b) = (a[0].rows[0][y], b[0].rows[0][y]);
    assert!((y0a - y0b).abs() <= 1e-14 * y0a.abs(), "{y0a} {y0b}");
    let last = a[0].rows.len() - 1;
    assert_ne!(
        a[0].rows[last][ke], b[0].rows[last][ke],
        "the replicas decorrelated"
    );
}

/// Atoms that fix pour inserts during the run are perturbed too, at the end of the step
/// that made them: a pour deck starts empty, so before this its replicas were identical.
/// Now two seeds decorrelate, one seed twice gives the same run, and the first rows (no
/// atoms yet) agree.
#[test]
fn perturb_reaches_atoms_inserted_during_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let deck = repo().join("lammps_decks/physics/in.pour_2d");
    let run = |seed: &str, log: &str| {
        let st = Command::new(LMP_RS)
            .current_dir(dir.path())
            .arg("-in")
            .arg(&deck)
            .args(["-var", "steps", "10000", "-var", "every", "10000"])
            .args(["-screen", "none", "-perturb", seed, "-log", log])
            .status()
            .unwrap();
        assert!(st.success());
        crate::support::thermo(&std::fs::read_to_string(dir.path().join(log)).unwrap())
    };
    let (a, again, b) = (run("1", "log.1"), run("1", "log.1b"), run("2", "log.2"));
    let ke = a[0].column("KinEng").unwrap();
    let last = a[0].rows.len() - 1;
    assert_eq!(a[0].rows[0], b[0].rows[0], "step 0: no atoms yet");
    assert_eq!(
        a[0].rows[last], again[0].rows[last],
        "a seed is one replica"
    );
    assert_ne!(
        a[0].rows[last][ke], b[0].rows[last][ke],
        "two seeds decorrelate"
    );
}
