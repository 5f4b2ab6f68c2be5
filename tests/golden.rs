//! lmp-rs against the goldens made by Debian's LAMMPS (golden/<case>/, written by
//! tools/make-golden, which records the LAMMPS version and command line in meta.json).
//!
//! Each case re-runs the recorded command with lmp-rs in a scratch directory and
//! compares every thermo column of every run and every dump frame (atoms matched by id)
//! with the golden, to a relative 1e-6 of each value.

use std::path::{Path, PathBuf};

use lmp_rs::verify::compare::{diff_dumps, diff_logs, Tolerance};
use lmp_rs::verify::{dump, log};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

struct Case {
    name: String,
    dir: PathBuf,
    argv: Vec<String>,
}

/// The recorded command with `lmp` replaced by lmp-rs and the deck path made absolute.
fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(repo().join("golden")) else {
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
        if argv[0] == "liggghts" {
            continue; // LIGGGHTS goldens: tests/liggghts_golden.rs
        }
        assert_eq!(
            argv[0],
            "lmp",
            "{}: command does not start with lmp",
            meta.display()
        );
        argv.remove(0);
        for a in argv.iter_mut() {
            if a.starts_with("lammps_decks/") {
                *a = repo().join(&*a).to_string_lossy().into_owned();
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

fn compare_case(case: &Case, tol: Tolerance) -> Result<String, String> {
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
    let mut report = String::new();
    let mut failed = false;
    for entry in std::fs::read_dir(&case.dir)
        .map_err(|e| e.to_string())?
        .flatten()
    {
        let fname = entry.file_name().to_string_lossy().into_owned();
        let ours = tmp.path().join(&fname);
        let gold = entry.path();
        let r = if fname == "log.lammps" {
            let mut a = log::thermo_blocks(&read(&ours)?);
            let b = log::thermo_blocks(&read(&gold)?);
            excuse_lammps_bugs(&case.name, &mut a, &b)?;
            diff_logs(&a, &b, tol, None)
        } else if fname.starts_with("dump.") {
            let a = dump::frames(&read(&ours)?).map_err(|e| format!("{fname}: {e}"))?;
            let b = dump::frames(&read(&gold)?).map_err(|e| format!("{fname}: {e}"))?;
            diff_dumps(&a, &b, tol, None)
        } else {
            continue;
        };
        failed |= !r.passed();
        report.push_str(&format!("-- {fname}\n{}", r.render()));
    }
    if failed {
        Err(report)
    } else {
        Ok(report)
    }
}

/// Values where LAMMPS 2021 is wrong and lmp-rs does not copy the bug: (case, run,
/// column, step, why). For each, lmp-rs's value must differ from the golden (so the entry
/// is still needed) and is then taken as the golden's for the comparison.
const LAMMPS_BUGS: &[(&str, usize, &str, f64, &str)] = &[(
    "compress2d_sort1000",
    1,
    "c_zbar",
    4000.0,
    "compute contact/atom reuses a list built before the second run's setup re-sorted the atoms (golden/README.md)",
)];

fn excuse_lammps_bugs(
    case: &str,
    ours: &mut [log::ThermoBlock],
    gold: &[log::ThermoBlock],
) -> Result<(), String> {
    for &(c, run, col, step, why) in LAMMPS_BUGS.iter().filter(|b| b.0 == case) {
        let (Some(a), Some(b)) = (ours.get_mut(run), gold.get(run)) else {
            return Err(format!("{c}: run {run} missing"));
        };
        let (Some(ka), Some(kb), Some(sa), Some(sb)) = (
            a.column(col),
            b.column(col),
            a.column("Step"),
            b.column("Step"),
        ) else {
            return Err(format!("{c}: column {col} or Step missing"));
        };
        let rb = b
            .rows
            .iter()
            .find(|r| r[sb] == step)
            .ok_or(format!("{c}: no step {step}"))?;
        let ra = a
            .rows
            .iter_mut()
            .find(|r| r[sa] == step)
            .ok_or(format!("{c}: no step {step}"))?;
        if ra[ka] == rb[kb] {
            return Err(format!(
                "{c}: {col} at step {step} now equals LAMMPS's; drop the entry ({why})"
            ));
        }
        eprintln!(
            "{c}: {col} at step {step}: lmp-rs {} vs LAMMPS {} ({why})",
            ra[ka], rb[kb]
        );
        ra[ka] = rb[kb];
    }
    Ok(())
}

fn read(p: &Path) -> Result<String, String> {
    std::fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()))
}

fn run_cases(filter: impl Fn(&str) -> bool) {
    let all = cases();
    assert!(!all.is_empty(), "no goldens found under golden/");
    let tol = Tolerance {
        rtol: 1e-6,
        atol: 0.0,
        column_scaled: false,
    };
    let mut failures = Vec::new();
    let mut ran = 0;
    for c in all.iter().filter(|c| filter(&c.name)) {
        ran += 1;
        match compare_case(c, tol) {
            Ok(_) => eprintln!("golden {}: ok", c.name),
            Err(e) => failures.push(format!("golden {} FAILED\n{e}", c.name)),
        }
    }
    assert!(ran > 0, "filter matched no golden case");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn collisions_match_lammps() {
    run_cases(|n| n.starts_with("collide"));
}

#[test]
fn compressed_pack_matches_lammps() {
    run_cases(|n| n.starts_with("compress"));
}

#[test]
fn dislocation_scene_matches_lammps() {
    run_cases(|n| n.starts_with("dislocation") || n.starts_with("perfect"));
}

#[test]
fn region_walls_and_atom_edits_match_lammps() {
    // branch regions: wall/gran/region on moving and rotating regions, delete_atoms,
    // displace_atoms
    run_cases(|n| n.starts_with("region_"));
}

/// Every golden file is byte for byte what tools/make-golden recorded from `lmp` (its
/// sha256 is in meta.json), so none has been edited by hand or lost from the repository.
#[test]
fn golden_files_are_the_recorded_lmp_outputs() {
    let mut checked = 0;
    for c in cases() {
        let meta: serde_json::Value =
            serde_json::from_str(&read(&c.dir.join("meta.json")).unwrap()).unwrap();
        let outputs = meta["outputs_sha256"].as_object().expect("outputs_sha256");
        assert!(
            outputs.contains_key("log.lammps"),
            "{}: no log recorded",
            c.name
        );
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
    assert!(checked > 0);
}
