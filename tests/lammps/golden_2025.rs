//! The LAMMPS 22 Jul 2025 goldens (golden/lammps-2025/<case>/, `tools/make-golden --lammps
//! 2025`): they are what that binary writes, on this machine and today. The 2025 binary is
//! the PyPI build tools/lammps-2025 installs; these tests fail when it is missing, since
//! tools/test installs it.
//!
//! lmp-rs's own agreement with these goldens comes with `-lammps 2025` (issue #16).

use std::path::Path;

use crate::support::golden::{self as common, read, Case};
use crate::support::{lmp_2025, repo, require};
use lmp_rs::io::read_log;
use lmp_rs::verify::compare::{diff_dumps, diff_logs, Tolerance};

fn cases() -> Vec<Case> {
    common::cases_in(&repo().join("golden/lammps-2025"), "lmp", None)
}

/// Run the 2025 binary on the recorded command in a scratch directory, with one OpenMP
/// thread as tools/make-golden did.
fn run_2025(case: &Case) -> Result<tempfile::TempDir, String> {
    let tmp = tempfile::tempdir().map_err(|e| e.to_string())?;
    let out = std::process::Command::new(lmp_2025())
        .args(&case.argv)
        .env("OMP_NUM_THREADS", "1")
        .current_dir(tmp.path())
        .output()
        .map_err(|e| format!("{}: {e}", case.name))?;
    if !out.status.success() {
        return Err(format!(
            "{}: LAMMPS 2025 exited with {}:\n{}",
            case.name,
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(tmp)
}

/// Every thermo value equal to the last bit, every dump byte for byte.
fn reproduce(case: &Case) -> Result<String, String> {
    let tmp = run_2025(case)?;
    let exact = Tolerance {
        rtol: 0.0,
        atol: 0.0,
        column_scaled: false,
    };
    let mut files = 0;
    for (fname, gold) in common::golden_files(case)? {
        let fresh = tmp.path().join(&fname);
        if fname == "log.lammps" {
            let a = read_log::thermo_blocks(&read(&fresh)?);
            let b = read_log::thermo_blocks(&read(&gold)?);
            if b.is_empty() {
                return Err(format!("{}: no thermo in the golden log", case.name));
            }
            let r = diff_logs(&a, &b, exact, None);
            if !r.passed() {
                return Err(format!("{}: log.lammps\n{}", case.name, r.render()));
            }
        } else if fname.starts_with("dump.") {
            if read(&fresh)? != read(&gold)? {
                return Err(format!("{}: {fname} differs", case.name));
            }
        } else {
            continue;
        }
        files += 1;
    }
    Ok(format!("{}: {files} files reproduced", case.name))
}

fn run_cases(filter: impl Fn(&str) -> bool) {
    require(
        lmp_2025().to_str().unwrap_or(""),
        "tools/lammps-2025 installs LAMMPS 22 Jul 2025 (tools/test runs it)",
    );
    common::check_cases(
        &cases(),
        filter,
        "no LAMMPS 2025 golden selected",
        reproduce,
    );
}

#[test]
fn lammps_2025_reproduces_its_collision_and_pack_goldens() {
    run_cases(|n| n.starts_with("collide") || n.starts_with("compress"));
}

#[test]
fn lammps_2025_reproduces_its_dislocation_goldens() {
    run_cases(|n| n.starts_with("dislocation") || n.starts_with("perfect"));
}

#[test]
fn lammps_2025_reproduces_its_pour_and_region_goldens() {
    run_cases(|n| n.starts_with("pour") || n.starts_with("region"));
}

#[test]
fn lammps_2025_reproduces_its_settling_goldens() {
    run_cases(|n| n.starts_with("settle"));
}

/// The 2025 tree holds a golden for every LAMMPS golden of 2021, each recorded by the 2025
/// binary (banner and version in meta.json), with its files as recorded (sha256).
#[test]
fn lammps_2025_goldens_cover_every_lammps_case_as_recorded() {
    let new = cases();
    let old: Vec<String> = common::cases("lmp", None)
        .into_iter()
        .map(|c| c.name)
        .collect();
    let names: Vec<&str> = new.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names, old,
        "golden/lammps-2025 and golden/ hold different LAMMPS cases"
    );
    for c in &new {
        let meta = read(&c.dir.join("meta.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&meta).unwrap();
        assert_eq!(
            v["lammps_banner"], "LAMMPS (22 Jul 2025 - Update 4)",
            "{}",
            c.name
        );
        assert_eq!(v["lammps_version"], "2025", "{}", c.name);
        assert!(Path::new(&c.dir).join("log.lammps").exists());
    }
    assert!(common::check_recorded_outputs(&new, "log.lammps") > 0);
}

// ---- lmp-rs -lammps 2025 against the 2025 goldens (issue #16) ----

/// 2025 goldens that `lmp-rs -lammps 2025` does not reproduce yet, with why (the items of
/// golden/lammps-2025/README.md still to build). Each must still differ from its golden,
/// so an entry is dropped as soon as it is no longer needed.
const NOT_YET_2025: &[(&str, &str)] = &[];

/// Run lmp-rs with `-lammps 2025` on the recorded command, in a scratch directory.
fn run_lmp_rs_2025(case: &Case) -> Result<tempfile::TempDir, String> {
    let tmp = tempfile::tempdir().map_err(|e| e.to_string())?;
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-lammps", "2025"])
        .args(&case.argv)
        .current_dir(tmp.path())
        .output()
        .map_err(|e| format!("{}: {e}", case.name))?;
    if !out.status.success() {
        return Err(format!(
            "{}: lmp-rs -lammps 2025 exited with {}:\n{}",
            case.name,
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(tmp)
}

/// lmp-rs's thermo values and dump values equal the 2025 golden's to the last bit.
fn lmp_rs_reproduces(case: &Case) -> Result<String, String> {
    let tmp = run_lmp_rs_2025(case)?;
    let exact = Tolerance {
        rtol: 0.0,
        atol: 0.0,
        column_scaled: false,
    };
    let mut files = 0;
    let mut report = String::new();
    for (fname, gold) in common::golden_files(case)? {
        let ours = tmp.path().join(&fname);
        let r = if fname == "log.lammps" {
            let a = read_log::thermo_blocks(&read(&ours)?);
            let b = read_log::thermo_blocks(&read(&gold)?);
            if b.is_empty() {
                return Err(format!("{}: no thermo in the golden log", case.name));
            }
            diff_logs(&a, &b, exact, None)
        } else if fname.starts_with("dump.") {
            let a = common::read_frames(&ours, &fname)?;
            let b = common::read_frames(&gold, &fname)?;
            diff_dumps(&a, &b, exact, None)
        } else {
            continue;
        };
        if !r.passed() {
            report.push_str(&format!("-- {fname}\n{}", r.render()));
        }
        files += 1;
    }
    if report.is_empty() {
        Ok(format!("{}: {files} files reproduced by lmp-rs", case.name))
    } else {
        Err(format!(
            "{}: lmp-rs -lammps 2025 differs\n{report}",
            case.name
        ))
    }
}

/// Each selected case is reproduced exactly, or is listed in [`NOT_YET_2025`] and still
/// differs.
fn run_lmp_rs_cases(filter: impl Fn(&str) -> bool) {
    common::check_cases(
        &cases(),
        filter,
        "no LAMMPS 2025 golden selected",
        |c| match NOT_YET_2025.iter().find(|(n, _)| *n == c.name) {
            None => lmp_rs_reproduces(c),
            Some((_, why)) => match lmp_rs_reproduces(c) {
                Ok(_) => Err(format!(
                    "{}: now reproduced exactly; drop it from NOT_YET_2025 ({why})",
                    c.name
                )),
                Err(e) if e.contains("differs") => {
                    Ok(format!("{}: differs as expected ({why})", c.name))
                }
                Err(e) => Err(e),
            },
        },
    );
}

#[test]
fn lmp_rs_2025_reproduces_the_collision_and_pack_goldens() {
    run_lmp_rs_cases(|n| n.starts_with("collide") || n.starts_with("compress"));
}

#[test]
fn lmp_rs_2025_reproduces_the_dislocation_goldens() {
    run_lmp_rs_cases(|n| n.starts_with("dislocation") || n.starts_with("perfect"));
}

#[test]
fn lmp_rs_2025_reproduces_the_pour_and_region_goldens() {
    run_lmp_rs_cases(|n| n.starts_with("pour") || n.starts_with("region"));
}

#[test]
fn lmp_rs_2025_reproduces_the_settling_goldens() {
    run_lmp_rs_cases(|n| n.starts_with("settle"));
}

/// Every entry of [`NOT_YET_2025`] names a 2025 golden.
#[test]
fn lmp_rs_2025_not_yet_list_names_goldens() {
    let names: Vec<String> = cases().into_iter().map(|c| c.name).collect();
    for (n, _) in NOT_YET_2025 {
        assert!(names.iter().any(|m| m == n), "{n}: no such 2025 golden");
    }
}
