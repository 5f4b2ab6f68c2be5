//! write_restart / read_restart / restart N: a run interrupted and resumed in a new
//! process prints the same thermo, bit for bit, as the run done in one go; SIGINT and
//! SIGTERM leave a restart file that resumes the same way.

use std::path::Path;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
}

/// A 2-d granular gas under gravity on a frictional wall with contact history (pair and
/// wall), a wiggling wall row moved by fix move, viscous drag and atom sorting: every
/// piece of state a restart has to carry.
const SETUP: &str = "units si
dimension 2
atom_style sphere
boundary p f p
comm_modify vel yes
atom_modify sort 150 0.0
region box block 0 0.06 0 0.06 -0.001 0.001 units box
create_box 2 box
lattice hex 0.0062
region bulk block 0 0.06 0.004 0.04 -0.001 0.001 units box
create_atoms 1 region bulk
region row block 0 0.06 0.045 0.05 -0.001 0.001 units box
create_atoms 2 region row
set type 1 diameter 0.0055 density 2500
set type 2 diameter 0.005 density 2500
group gas type 1
group row type 2
velocity gas create 1e-12 4242 dist gaussian
velocity gas set 0.05 -0.3 0 sum yes
";

/// Defined again after read_restart (a restart holds no fixes, computes or pair style).
const DECK: &str = "pair_style granular
pair_coeff * * hertz/material 1e6 0.5 0.3 damping viscoelastic tangential mindlin NULL 1.0 0.4 rolling sds 1e3 1e2 0.1 twisting marshall
neighbor 0.0008 bin
neigh_modify delay 0 every 1 check yes
fix 1 gas nve/sphere disc
fix m row move wiggle 0 0.002 0 0.01
fix g gas gravity 9.81 vector 0 -1 0
fix v gas viscous 1e-5
fix w gas wall/gran granular hertz/material 1e6 0.5 0.3 tangential mindlin NULL 1.0 0.4 yplane 0 NULL
fix 2 all enforce2d
timestep 1e-5
compute k all ke
compute c all contact/atom
compute cs all reduce sum c_c
compute p all pressure NULL virial
thermo_style custom step ke c_k c_cs c_p[1] c_p[2] c_p[4] f_g
thermo_modify format float %.17g lost error
thermo 100
";

fn run_in(dir: &Path, deck: &str) -> Output {
    std::fs::write(dir.join("in.deck"), deck).unwrap();
    bin()
        .args(["-in", "in.deck", "-log", "none"])
        .current_dir(dir)
        .output()
        .unwrap()
}

/// (step, whole line) of every thermo row.
fn rows(out: &Output) -> Vec<(i64, String)> {
    let s = String::from_utf8_lossy(&out.stdout);
    let mut v = Vec::new();
    let mut in_block = false;
    for l in s.lines() {
        if l.trim_start().starts_with("Step") {
            in_block = true;
            continue;
        }
        if l.starts_with("Loop time") {
            in_block = false;
        }
        if in_block {
            if let Some(step) = l.split_whitespace().next().and_then(|w| w.parse().ok()) {
                v.push((step, l.trim().to_string()));
            }
        }
    }
    v
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The rows of `resumed` must equal the uninterrupted rows of the same steps, and there
/// must be some past the restart step.
fn same_rows(whole: &[(i64, String)], resumed: &[(i64, String)], from: i64) {
    let mut compared = 0;
    for (step, line) in resumed.iter().filter(|r| r.0 > from) {
        let w = whole
            .iter()
            .find(|r| r.0 == *step)
            .unwrap_or_else(|| panic!("step {step} not in the uninterrupted run"));
        assert_eq!(&w.1, line, "step {step}");
        compared += 1;
    }
    assert!(compared >= 5, "only {compared} rows compared");
}

#[test]
fn resumed_run_matches_the_uninterrupted_one_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let whole = run_in(dir.path(), &format!("{SETUP}{DECK}run 3000\n"));
    ok(&whole);
    let whole = rows(&whole);
    assert_eq!(whole.len(), 31);
    // stop between thermo steps and between neighbour builds
    let first = run_in(
        dir.path(),
        &format!("{SETUP}{DECK}run 1730\nwrite_restart r.*.restart\n"),
    );
    ok(&first);
    assert!(dir.path().join("r.1730.restart").exists());
    let second = run_in(
        dir.path(),
        &format!("units si\natom_style sphere\nread_restart r.1730.restart\n{DECK}run 1270\n"),
    );
    ok(&second);
    let text = String::from_utf8_lossy(&second.stdout);
    assert!(
        text.contains("Resetting fix info from restart file"),
        "{text}"
    );
    let resumed = rows(&second);
    assert_eq!(resumed.first().map(|r| r.0), Some(1730));
    assert_eq!(resumed.last().map(|r| r.0), Some(3000));
    same_rows(&whole, &resumed, 1730);
    // the per-step contact history was really in use: contacts exist at the end
    let cs: f64 = whole[30]
        .1
        .split_whitespace()
        .nth(3)
        .unwrap()
        .parse()
        .unwrap();
    assert!(cs > 10.0, "{}", whole[30].1);
}

#[test]
fn periodic_restart_files_toggle_and_resume() {
    let dir = tempfile::tempdir().unwrap();
    let whole = run_in(dir.path(), &format!("{SETUP}{DECK}run 1000\n"));
    ok(&whole);
    let first = run_in(
        dir.path(),
        &format!("{SETUP}{DECK}restart 250 a.restart b.restart\nrestart 300 s.*\nrestart 250 a.restart b.restart\nrun 800\n"),
    );
    ok(&first);
    // 250 → a, 500 → b, 750 → a
    let step_of = |f: &str| -> i64 {
        let t = std::fs::read_to_string(dir.path().join(f)).unwrap();
        let v: serde_json::Value = serde_json::from_str(&t).unwrap();
        assert_eq!(v["format"], "lmp-rs restart");
        assert_eq!(v["version"], 1);
        v["ntimestep"].as_i64().unwrap()
    };
    assert_eq!(step_of("a.restart"), 750);
    assert_eq!(step_of("b.restart"), 500);
    assert!(!dir.path().join("s.300").exists());
    let second = run_in(
        dir.path(),
        &format!("units si\natom_style sphere\nread_restart b.restart\n{DECK}run 500\n"),
    );
    ok(&second);
    same_rows(&rows(&whole), &rows(&second), 500);
}

#[test]
fn bad_restart_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("missing.restart", None, "Cannot open restart file"),
        (
            "data.restart",
            Some("LAMMPS data file\n"),
            "not an lmp-rs restart file",
        ),
        (
            "new.restart",
            Some(r#"{"format":"lmp-rs restart","version":99}"#),
            "version 99 is newer",
        ),
        ("bin.restart", Some("\u{0}\u{ff}"), "Invalid restart file"),
    ];
    for (name, text, want) in cases {
        if let Some(t) = text {
            std::fs::write(dir.path().join(name), t).unwrap();
        }
        let out = run_in(
            dir.path(),
            &format!("atom_style sphere\nread_restart {name}\n"),
        );
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{name}: {err}");
        assert!(err.contains("in.deck:2:"), "{name}: {err}");
    }
}

#[cfg(unix)]
fn interrupt_and_resume(signal: &str, code: i32) {
    let dir = tempfile::tempdir().unwrap();
    let steps = 400_000;
    std::fs::write(
        dir.path().join("in.deck"),
        format!("{SETUP}{DECK}run {steps}\n"),
    )
    .unwrap();
    let child = bin()
        .args(["-in", "in.deck", "-log", "log.lammps"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let log = dir.path().join("log.lammps");
    let t0 = std::time::Instant::now();
    // wait for a few thermo rows past the setup line
    let rows_in_log = |t: String| {
        t.lines()
            .skip_while(|l| !l.trim_start().starts_with("Step"))
            .count()
    };
    while !std::fs::read_to_string(&log).is_ok_and(|t| rows_in_log(t) > 7) {
        assert!(t0.elapsed().as_secs() < 120, "run did not start");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(code));
    let err = String::from_utf8_lossy(&out.stderr);
    let name = err
        .split_whitespace()
        .find(|w| w.starts_with("interrupted.") && w.ends_with(".restart"))
        .unwrap_or_else(|| panic!("no restart named: {err}"))
        .to_string();
    let step: i64 = name.split('.').nth(1).unwrap().parse().unwrap();
    assert!(step > 500 && step < steps, "{err}");
    assert!(dir.path().join(&name).exists());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("Restart file written on signal"),
        "{stdout}"
    );
    // resume to the next thermo steps; compare with an uninterrupted run to that point
    let end = (step / 100 + 6) * 100;
    let resumed = run_in(
        dir.path(),
        &format!(
            "units si\natom_style sphere\nread_restart {name}\n{DECK}run {}\n",
            end - step
        ),
    );
    ok(&resumed);
    let whole = run_in(dir.path(), &format!("{SETUP}{DECK}run {end}\n"));
    ok(&whole);
    same_rows(&rows(&whole), &rows(&resumed), step);
}

#[cfg(unix)]
#[test]
fn sigint_writes_a_restart_that_resumes_exactly() {
    interrupt_and_resume("-INT", 130);
}

#[cfg(unix)]
#[test]
fn sigterm_writes_a_restart_that_resumes_exactly() {
    interrupt_and_resume("-TERM", 143);
}
