//! `-lammps 2021|2025` on the subcommands (issue #16): verify reads the release from the
//! binary's banner, diff checks the logs' banners, emit writes decks for LAMMPS 2025 that
//! keep a 2021 deck's meaning (run live by the PyPI binary tools/lammps-2025 installs),
//! and diff-versions says where the two releases part.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::{lmp_2025, repo, require};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
}

fn deck(rel: &str) -> PathBuf {
    repo().join("lammps_decks").join(rel)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn run_in(dir: &Path, cmd: &mut Command) -> Output {
    cmd.current_dir(dir).output().expect("program starts")
}

fn require_2025() {
    require(
        lmp_2025().to_str().unwrap_or(""),
        "tools/lammps-2025 installs LAMMPS 22 Jul 2025 (tools/test runs it)",
    );
}

/// `PROGRAM -in DECK -log LOG -screen none` in `dir`, which must succeed.
fn run_deck(dir: &Path, exe: &Path, pre: &[&str], deck: &Path, log: &str) {
    let out = run_in(
        dir,
        Command::new(exe)
            .args(pre)
            .arg("-in")
            .arg(deck)
            .args(["-log", log, "-screen", "none"])
            .env("OMP_NUM_THREADS", "1"),
    );
    assert!(
        out.status.success(),
        "{} {pre:?} {}: {}{}",
        exe.display(),
        deck.display(),
        text(&out.stdout),
        text(&out.stderr)
    );
}

/// `lmp-rs diff A B --rtol 0`: the exit code and the report.
fn exact_diff(a: &Path, b: &Path) -> (Option<i32>, String) {
    let out = bin()
        .arg("diff")
        .arg(a)
        .arg(b)
        .args(["--rtol", "0"])
        .output()
        .unwrap();
    (out.status.code(), text(&out.stdout) + &text(&out.stderr))
}

fn lmp_rs() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_lmp-rs"))
}

/// verify takes the release from `--lmp`'s banner: against LAMMPS 2025, lmp-rs follows
/// 2025 and agrees to the last bit; `-lammps 2021` overrides it and then differs (the
/// collision's KinEng, README §1.1); a binary without a LAMMPS banner is an error.
#[test]
fn verify_follows_the_release_the_binary_names() {
    require_2025();
    let lmp = lmp_2025();
    let collide = deck("in.collide3d");
    let verify = |extra: &[&str]| {
        bin()
            .arg("verify")
            .arg("-in")
            .arg(&collide)
            .arg("--lmp")
            .arg(&lmp)
            .args(["--rtol", "0"])
            .args(extra)
            .output()
            .unwrap()
    };
    let by_banner = verify(&[]);
    assert_eq!(
        by_banner.status.code(),
        Some(0),
        "{}",
        text(&by_banner.stdout)
    );
    let forced = verify(&["-lammps", "2021"]);
    assert_eq!(forced.status.code(), Some(1), "{}", text(&forced.stdout));
    assert!(text(&forced.stderr).contains("asks for 29 Sep 2021"));
    let fake = bin()
        .arg("verify")
        .arg("-in")
        .arg(&collide)
        .args(["--lmp", "/bin/echo"])
        .output()
        .unwrap();
    assert_eq!(fake.status.code(), Some(2));
    let err = text(&fake.stderr);
    assert!(
        err.contains("names no LAMMPS release") && err.contains("-lammps"),
        "{err}"
    );
}

/// diff -lammps V refuses a log written under another release.
#[test]
fn diff_checks_the_logs_release() {
    let dir = tempfile::tempdir().unwrap();
    let collide = deck("in.collide3d");
    run_deck(
        dir.path(),
        &lmp_rs(),
        &["-lammps", "2021"],
        &collide,
        "log.21",
    );
    run_deck(
        dir.path(),
        &lmp_rs(),
        &["-lammps", "2025"],
        &collide,
        "log.25",
    );
    let diff =
        |v: &str, a: &str, b: &str| run_in(dir.path(), bin().args(["diff", "-lammps", v, a, b]));
    assert_eq!(diff("2025", "log.25", "log.25").status.code(), Some(0));
    let wrong = diff("2025", "log.21", "log.25");
    assert_eq!(wrong.status.code(), Some(2));
    assert!(text(&wrong.stderr).contains("log.21 was written under LAMMPS 29 Sep 2021"));
    assert_eq!(diff("2023", "log.25", "log.25").status.code(), Some(2));
}

/// emit -lammps 2025 on a pair granular deck: LAMMPS 2025 runs the emitted deck with
/// lmp-rs -lammps 2025's numbers, to the last bit.
#[test]
fn emitted_2025_deck_runs_with_lmp_rs_numbers_in_lammps_2025() {
    require_2025();
    let dir = tempfile::tempdir().unwrap();
    let collide = deck("in.collide3d");
    run_deck(
        dir.path(),
        &lmp_rs(),
        &["-lammps", "2025"],
        &collide,
        "log.ours",
    );
    let emit = run_in(
        dir.path(),
        bin()
            .args(["emit", "-lammps", "2025", "-in"])
            .arg(&collide)
            .args(["-o", "out"]),
    );
    assert!(emit.status.success(), "{}", text(&emit.stderr));
    let out = dir.path().join("out");
    let emitted = std::fs::read_to_string(out.join("in.lammps")).unwrap();
    assert!(emitted.contains("LAMMPS 22 Jul 2025 syntax"), "{emitted}");
    run_deck(&out, &lmp_2025(), &[], Path::new("in.lammps"), "log.2025");
    let (code, report) = exact_diff(&out.join("log.2025"), &dir.path().join("log.ours"));
    assert_eq!(code, Some(0), "{report}");
}

/// A neigh_modify without delay means delay 10 in 2021 and 0 in 2025 (README §8): emit
/// writes 2021's out, and LAMMPS 2025 then rebuilds (and moves) exactly as lmp-rs under
/// 2021 does (the classic pair style's arithmetic is unchanged, §3), while the deck as
/// given makes 2025 rebuild at other steps.
#[test]
fn emit_writes_2021s_neighbour_delay_for_lammps_2025() {
    require_2025();
    let dir = tempfile::tempdir().unwrap();
    let gas = deck("cli/in.gas_default_delay");
    run_deck(
        dir.path(),
        &lmp_rs(),
        &["-lammps", "2021"],
        &gas,
        "log.ours",
    );
    run_deck(dir.path(), &lmp_2025(), &[], &gas, "log.asis");
    let emit = run_in(
        dir.path(),
        bin()
            .args(["emit", "-lammps", "2025", "-in"])
            .arg(&gas)
            .args(["-o", "out"]),
    );
    assert!(emit.status.success(), "{}", text(&emit.stderr));
    let out = dir.path().join("out");
    let emitted = std::fs::read_to_string(out.join("in.lammps")).unwrap();
    assert!(
        emitted.contains("neigh_modify every 1 check yes delay 10"),
        "{emitted}"
    );
    run_deck(&out, &lmp_2025(), &[], Path::new("in.lammps"), "log.2025");
    let (code, report) = exact_diff(&out.join("log.2025"), &dir.path().join("log.ours"));
    assert_eq!(code, Some(0), "{report}");
    let builds = |p: &Path| {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .find(|l| l.starts_with("Neighbor list builds"))
            .map(String::from)
    };
    let ours = builds(&dir.path().join("log.ours"));
    assert!(ours.is_some());
    assert_eq!(builds(&out.join("log.2025")), ours);
    assert_ne!(builds(&dir.path().join("log.asis")), ours);
    let (code, _) = exact_diff(&dir.path().join("log.asis"), &dir.path().join("log.ours"));
    assert_eq!(
        code,
        Some(1),
        "the deck as given means something else in 2025"
    );
}

/// What no 2025 input can mean is refused at its line (file:line:col, the word, exit 2):
/// fix pour defined under another timestep than the first run's (README §4), and 2021's
/// wall/gran granular law (§2.4), which `-wall-law corrected` turns into 2025's: that
/// deck LAMMPS 2025 then runs with lmp-rs's numbers.
#[test]
fn emit_for_2025_refuses_what_2025_means_otherwise() {
    let dir = tempfile::tempdir().unwrap();
    let emit = |deck: &Path, extra: &[&str]| {
        run_in(
            dir.path(),
            bin()
                .args(["emit", "-lammps", "2025", "-o", "out", "-in"])
                .arg(deck)
                .args(extra),
        )
    };
    // (its wall/gran granular takes -wall-law corrected, below)
    let pour = deck("physics/in.pour_cyl");
    let out = emit(&pour, &["-wall-law", "corrected"]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    let fix_line = std::fs::read_to_string(&pour)
        .unwrap()
        .lines()
        .position(|l| l.starts_with("fix") && l.contains(" pour "))
        .unwrap()
        + 1;
    assert!(err.contains(&format!("in.pour_cyl:{fix_line}:1")), "{err}");
    assert!(err.contains("fix pour") && err.contains("§4"), "{err}");
    // the same deck for 2021 is fine
    let ok = run_in(
        dir.path(),
        bin().args(["emit", "-o", "out21", "-in"]).arg(&pour),
    );
    assert!(ok.status.success(), "{}", text(&ok.stderr));

    let wall = deck("physics/wall_law/in.wall_impact");
    let out = emit(&wall, &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("in.wall_impact:") && err.contains("granular"),
        "{err}"
    );
    assert!(err.contains("-wall-law corrected"), "{err}");
    let out = emit(&wall, &["-wall-law", "corrected"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // live: LAMMPS 2025 runs the corrected-law wall as lmp-rs -lammps 2025 does, and as
    // the deck means it (-wall-law corrected under 2021) to rounding
    require_2025();
    let d = dir.path();
    run_deck(d, &lmp_2025(), &[], Path::new("out/in.lammps"), "log.2025");
    run_deck(d, &lmp_rs(), &["-lammps", "2025"], &wall, "log.ours25");
    run_deck(
        d,
        &lmp_rs(),
        &["-wall-law", "corrected"],
        &wall,
        "log.corrected",
    );
    let (code, report) = exact_diff(&d.join("log.2025"), &d.join("log.ours25"));
    assert_eq!(code, Some(0), "{report}");
    let close = bin()
        .arg("diff")
        .arg(d.join("log.2025"))
        .arg(d.join("log.corrected"))
        .args(["--rtol", "1e-12"])
        .output()
        .unwrap();
    assert_eq!(close.status.code(), Some(0), "{}", text(&close.stdout));
}

/// diff-versions on three decks: a gas of gran/hooke/history discs, whose runs agree bit
/// for bit under both releases (exit 0: the classic pair styles did not change, README §3),
/// pour_2d, whose gran/hooke/history walls go through 2025's shared model (§2), and
/// compress2d, which parts at step 800 on the pair law (§1.1–1.3 and the Coulomb cap of its
/// mindlin contacts, §1.6).
#[test]
fn diff_versions_says_where_2021_and_2025_part() {
    let dir = tempfile::tempdir().unwrap();
    let same = run_in(
        dir.path(),
        bin()
            .args(["diff-versions", "-in"])
            .arg(deck("physics/in.classic_gas_hooke_history")),
    );
    let report = text(&same.stdout);
    assert_eq!(
        same.status.code(),
        Some(0),
        "{report}{}",
        text(&same.stderr)
    );
    assert!(report.contains("log.lammps: identical"), "{report}");
    assert!(report.contains("dump.out: identical"), "{report}");
    assert!(
        report.contains("uses none of the 2021/2025 differences"),
        "{report}"
    );

    let walls = run_in(
        dir.path(),
        bin()
            .args(["diff-versions", "-in"])
            .arg(deck("physics/in.pour_2d"))
            .args(["-var", "steps", "10000", "-var", "every", "5000"]),
    );
    let report = text(&walls.stdout);
    assert_eq!(walls.status.code(), Some(1), "{report}");
    assert!(report.contains("§2.1-2.2 wall_classic_model"), "{report}");

    let differ = run_in(
        dir.path(),
        bin()
            .args(["diff-versions", "--json", "-in"])
            .arg(deck("in.compress2d"))
            .args(["-var", "dump_every", "2000"]),
    );
    assert_eq!(differ.status.code(), Some(1), "{}", text(&differ.stderr));
    let v: serde_json::Value = serde_json::from_slice(&differ.stdout).unwrap();
    let log = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["file"] == "log.lammps")
        .unwrap();
    assert_eq!(log["first"]["at"], "run 1 step 800", "{log}");
    assert_ne!(log["first"]["a"], log["first"]["b"]);
    let causes: Vec<&str> = v["causes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert!(causes.contains(&"elastic_order"), "{causes:?}");
    assert!(causes.contains(&"coulomb_cap"), "{causes:?}");
    assert!(!causes.contains(&"pour_nfreq_at_init"), "{causes:?}");

    let bad = run_in(
        dir.path(),
        bin().args(["diff-versions", "-in", "no_such_deck"]),
    );
    assert_eq!(bad.status.code(), Some(2));
    std::fs::write(dir.path().join("in.bad"), "units si\npair_stlye granular\n").unwrap();
    let bad = run_in(dir.path(), bin().args(["diff-versions", "-in", "in.bad"]));
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        text(&bad.stderr).contains("in.bad:2:1"),
        "{}",
        text(&bad.stderr)
    );
}

/// A timestep change after a run while a fix pour exists is an error in LAMMPS 2025 (live)
/// and in lmp-rs -lammps 2025, so emit refuses it at the `timestep`; twisting marshall with mindlin means another
/// torque in 2025 (README §1.11): refused at `marshall`.
#[test]
fn emit_for_2025_refuses_a_pour_timestep_change_and_marshall_with_mindlin() {
    require_2025();
    let dir = tempfile::tempdir().unwrap();
    let pour = std::fs::read_to_string(deck("physics/in.pour_2d")).unwrap();
    let n = pour.lines().count();
    std::fs::write(
        dir.path().join("in.pour_dt"),
        format!("{pour}timestep 0.0005\nrun 10\n"),
    )
    .unwrap();
    let vars = ["-var", "steps", "100", "-var", "every", "100"];
    let out = run_in(
        dir.path(),
        bin()
            .args(["emit", "-lammps", "2025", "-o", "out", "-in", "in.pour_dt"])
            .args(vars),
    );
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains(&format!("in.pour_dt:{}:1", n + 1)), "{err}");
    assert!(
        err.contains("Cannot change timestep with fix pour"),
        "{err}"
    );
    let lmp = run_in(
        dir.path(),
        Command::new(lmp_2025())
            .args(["-in", "in.pour_dt", "-log", "none"])
            .args(vars)
            .env("OMP_NUM_THREADS", "1"),
    );
    assert!(!lmp.status.success());
    assert!(text(&lmp.stdout).contains("ERROR: Cannot change timestep with fix pour"));
    // lmp-rs follows each release: the same error under 2025, none under 2021
    let ours = |v: &str| {
        run_in(
            dir.path(),
            bin()
                .args([
                    "-lammps",
                    v,
                    "-in",
                    "in.pour_dt",
                    "-log",
                    "none",
                    "-screen",
                    "none",
                ])
                .args(vars),
        )
    };
    let e25 = ours("2025");
    assert_eq!(e25.status.code(), Some(2));
    let err = text(&e25.stderr);
    assert!(
        err.contains("Cannot change timestep with fix pour"),
        "{err}"
    );
    assert!(err.contains(&format!("in.pour_dt:{}:1", n + 1)), "{err}");
    assert!(ours("2021").status.success());

    let marshall = deck("physics/in.zoo_twist_marshall");
    let out = run_in(
        dir.path(),
        bin()
            .args(["emit", "-lammps", "2025", "-o", "out2", "-in"])
            .arg(&marshall),
    );
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("in.zoo_twist_marshall:19:98") && err.contains("§1.11"),
        "{err}"
    );
}
