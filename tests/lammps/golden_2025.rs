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
fn lammps_2025_reproduces_its_hybrid_goldens() {
    run_cases(|n| n.starts_with("hybrid") || n.starts_with("create_random"));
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

/// The lines of each run's thermo block: after "Per MPI rank memory ..." up to "Loop time"
/// (the header, the rows and any warning printed between them).
fn thermo_text(log: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut inside = false;
    for l in log.lines() {
        if l.starts_with("Per MPI rank memory") {
            inside = true;
        } else if l.starts_with("Loop time of") {
            inside = false;
        } else if inside {
            out.push(l);
        }
    }
    out
}

/// The first line where lmp-rs's thermo text and the golden's part, if any.
fn layout_difference(ours: &str, gold: &str) -> Option<String> {
    let (a, b) = (thermo_text(ours), thermo_text(gold));
    if b.is_empty() {
        return Some("no thermo block in the golden log".into());
    }
    let n = a.len().max(b.len());
    (0..n).find(|&i| a.get(i) != b.get(i)).map(|i| {
        format!(
            "thermo line {}: lmp-rs {:?}\n  golden {:?}",
            i + 1,
            a.get(i).copied().unwrap_or("(none)"),
            b.get(i).copied().unwrap_or("(none)")
        )
    })
}

/// lmp-rs's thermo values and dump values equal the 2025 golden's to the last bit, and
/// its log's thermo blocks (2025's layout, README §7) and its dump files equal the
/// golden's byte for byte.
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
        } else if fname == "log.lammps" {
            if let Some(d) = layout_difference(&read(&ours)?, &read(&gold)?) {
                report.push_str(&format!("-- {fname}: the 2025 layout differs at {d}\n"));
            }
        } else if read(&ours)? != read(&gold)? {
            report.push_str(&format!("-- {fname}: same values, other bytes\n"));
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

/// Issue #20: pair_style hybrid/hybrid/overlay with granular sub-styles, create_atoms
/// random.
#[test]
fn lmp_rs_2025_reproduces_the_hybrid_goldens() {
    run_lmp_rs_cases(|n| n.starts_with("hybrid") || n.starts_with("create_random"));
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

/// The layout check fails on 2021's layout of the same thermo block.
#[test]
fn the_2025_layout_check_tells_2021s_layout() {
    let gold = "Per MPI rank memory allocation (min/avg/max) = 10.64 | 10.64 | 10.64 Mbytes\n   Step        Atoms        KinEng     \n         0           2  1.4726215563702154e-09\nLoop time of 0.00142831 on 1 procs\n";
    let old = "Per MPI rank memory allocation (min/avg/max) = 11.89 | 11.89 | 11.89 Mbytes\nStep Atoms KinEng \n       0        2 1.4726215563702154e-09 \nLoop time of 0.000868032 on 1 procs\n";
    assert_eq!(layout_difference(gold, gold), None);
    let d = layout_difference(old, gold).expect("2021's header is not 2025's");
    assert!(d.starts_with("thermo line 1"), "{d}");
}

/// Live: every thermo_style / thermo_modify variant of lammps_decks/log_layout/ (integer
/// and float columns in every order, negative and huge values, style one, user float,
/// int, column and line formats, `format none`) prints as LAMMPS 2025 prints it, line for
/// line, and differently from 2021's layout.
#[test]
fn lmp_rs_2025_prints_thermo_as_lammps_2025_does() {
    require(
        lmp_2025().to_str().unwrap_or(""),
        "tools/lammps-2025 installs LAMMPS 22 Jul 2025 (tools/test runs it)",
    );
    let deck = repo().join("lammps_decks/log_layout/in.thermo_styles");
    let run = |exe: &Path, pre: &[&str]| -> String {
        let tmp = tempfile::tempdir().unwrap();
        let out = std::process::Command::new(exe)
            .args(pre)
            .arg("-in")
            .arg(&deck)
            .args(["-log", "log.lammps", "-screen", "none"])
            .env("OMP_NUM_THREADS", "1")
            .current_dir(tmp.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}: {}",
            exe.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        read(&tmp.path().join("log.lammps")).unwrap()
    };
    let lmp_rs = Path::new(env!("CARGO_BIN_EXE_lmp-rs"));
    let theirs = run(&lmp_2025(), &[]);
    let ours = run(lmp_rs, &["-lammps", "2025"]);
    let blocks = theirs.matches("Loop time of").count();
    assert_eq!(blocks, 12, "the deck's runs");
    assert_eq!(thermo_text(&ours).len(), thermo_text(&theirs).len());
    assert_eq!(layout_difference(&ours, &theirs), None);
    let old = run(lmp_rs, &["-lammps", "2021"]);
    assert!(layout_difference(&old, &theirs).is_some());
}
