//! `lmp-rs diff` on logs Debian's lmp writes: wall-clock timing columns are left out
//! unless named, `--common-steps` pairs only the steps both logs print, and a failing
//! report names the first step and column that differ besides the worst.

use std::path::Path;
use std::process::Command;

use crate::support::{repo, LMP, LMP_RS};

/// The colliding gas with `tail` (thermo and run commands) after it, run by lmp in `dir`;
/// the log's path.
fn lmp_log(dir: &Path, name: &str, tail: &str) -> String {
    let gas =
        std::fs::read_to_string(repo().join("lammps_decks/physics/in.classic_gas_hooke_history"))
            .expect("gas deck");
    let deck: String = gas
        .lines()
        .filter(|l| !["dump", "thermo", "run"].iter().any(|p| l.starts_with(p)))
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        + tail;
    let input = dir.join(format!("in.{name}"));
    std::fs::write(&input, deck).expect("deck");
    let log = dir.join(format!("log.{name}"));
    let out = Command::new(LMP)
        .arg("-in")
        .arg(&input)
        .arg("-log")
        .arg(&log)
        .args(["-screen", "none"])
        .current_dir(dir)
        .output()
        .expect("run lmp");
    assert!(out.status.success(), "lmp failed on {name}");
    log.to_string_lossy().into_owned()
}

fn diff(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(LMP_RS)
        .arg("diff")
        .args(args)
        .output()
        .expect("run lmp-rs diff");
    let s =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    (out.status.code(), s)
}

#[test]
fn timing_columns_are_compared_only_when_named() {
    let dir = tempfile::tempdir().expect("tempdir");
    let tail = "thermo_style custom step ke cpu tpcpu spcpu cpuremain\nthermo 100\nrun 600\n";
    let a = lmp_log(dir.path(), "a", tail);
    let b = lmp_log(dir.path(), "b", tail);
    let (code, out) = diff(&[&a, &b]);
    assert_eq!(code, Some(0), "{out}");
    assert!(
        out.contains("timing columns CPU, T/CPU, S/CPU, CPULeft not compared"),
        "{out}"
    );
    assert!(!out.contains("\nCPU "), "CPU listed as compared:\n{out}");
    // named, they are compared: a changed CPU value is a difference
    let text = std::fs::read_to_string(&b).expect("log");
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("300 "))
        .expect("step 300 row");
    let mut words: Vec<String> = row.split_whitespace().map(String::from).collect();
    words[2] = "12345".into();
    let changed = dir.path().join("log.changed");
    std::fs::write(&changed, text.replacen(row, &words.join(" "), 1)).expect("write");
    let changed = changed.to_string_lossy().into_owned();
    assert_eq!(diff(&[&a, &changed]).0, Some(0));
    let (code, out) = diff(&["--cols", "Step,KinEng,CPU", &a, &changed]);
    assert_eq!(code, Some(1), "{out}");
    // the real timings differ too, so the first difference is at 300 or earlier
    assert!(
        out.contains("first differs at run 1 step ") && out.contains(" in CPU: "),
        "{out}"
    );
}

#[test]
fn common_steps_compares_the_rows_both_logs_print() {
    let dir = tempfile::tempdir().expect("tempdir");
    let style = "thermo_style custom step atoms ke c_p[1]\nthermo_modify format float %.17g\n";
    let whole = lmp_log(
        dir.path(),
        "whole",
        &format!("compute p all pressure thermo_temp\n{style}thermo 100\nrun 1000\n"),
    );
    // another output interval, and a `run 0` after: steps 0 250 500 750 1000 | 1000
    let split = lmp_log(
        dir.path(),
        "split",
        &format!("compute p all pressure thermo_temp\n{style}thermo 250\nrun 1000\nrun 0\n"),
    );
    let (code, out) = diff(&["--rtol", "0", &whole, &split]);
    assert_eq!(code, Some(1), "row-by-row the logs differ:\n{out}");
    let (code, out) = diff(&["--rtol", "0", "--common-steps", &whole, &split]);
    assert_eq!(code, Some(0), "{out}");
    assert!(
        out.contains("compared the 3 steps both logs have (11 rows against 6)"),
        "{out}"
    );
    // a changed value at a shared step fails, and is named
    let text = std::fs::read_to_string(&split).expect("log");
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("750 "))
        .expect("row 750");
    let changed = dir.path().join("log.changed");
    let mut words: Vec<&str> = row.split_whitespace().collect();
    words[2] = "1";
    std::fs::write(&changed, text.replacen(row, &words.join(" "), 1)).expect("write");
    let (code, out) = diff(&["--common-steps", &whole, changed.to_str().expect("path")]);
    // 750 is not a step of the whole log's output, so nothing shared changed
    assert_eq!(code, Some(0), "{out}");
    // the first 1000 row (the run's last; the `run 0` row is the step's second printing)
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("1000 "))
        .expect("row 1000");
    let mut words: Vec<&str> = row.split_whitespace().collect();
    words[2] = "1";
    std::fs::write(&changed, text.replacen(row, &words.join(" "), 1)).expect("write");
    let (code, out) = diff(&["--common-steps", &whole, changed.to_str().expect("path")]);
    assert_eq!(code, Some(1), "{out}");
    assert!(
        out.contains("first differs at step 1000 in KinEng"),
        "{out}"
    );
}

#[test]
fn the_report_names_the_first_difference_and_the_worst() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = lmp_log(
        dir.path(),
        "a",
        "thermo_style custom step ke\nthermo_modify format float %.17g\nthermo 100\nrun 800\n",
    );
    let text = std::fs::read_to_string(&a).expect("log");
    let bump = |text: &str, step: &str, factor: f64| -> String {
        let row = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(step))
            .expect("row");
        let mut w: Vec<String> = row.split_whitespace().map(String::from).collect();
        let v: f64 = w[1].parse().expect("number");
        w[1] = format!("{:.17e}", v * factor);
        text.replacen(row, &w.join(" "), 1)
    };
    // a small difference at step 300, a larger one at step 700
    let changed = bump(&bump(&text, "300", 1.0 + 1e-5), "700", 1.01);
    let b = dir.path().join("log.b");
    std::fs::write(&b, changed).expect("write");
    let (code, out) = diff(&[&a, b.to_str().expect("path")]);
    assert_eq!(code, Some(1), "{out}");
    assert!(
        out.contains("first differs at run 1 step 300 in KinEng"),
        "{out}"
    );
    let row = out
        .lines()
        .find(|l| l.starts_with("KinEng"))
        .expect("KinEng row");
    assert!(row.ends_with("run 1 step 700"), "{row}");
    let (_, json) = diff(&["--json", &a, b.to_str().expect("path")]);
    assert!(json.contains("\"first_failure\""), "{json}");
}
