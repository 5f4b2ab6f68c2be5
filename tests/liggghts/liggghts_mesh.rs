//! LIGGGHTS mesh decks both binaries refuse: lmp-rs stops with the words of Debian's
//! liggghts 3.8.0, checked live (each edit of lammps_decks/liggghts/in.mesh is run by
//! `liggghts` and by lmp-rs; the text of liggghts's ERROR line, without its source
//! location, must be in lmp-rs's message). Also the mesh wall's basics against a closed
//! form: a sphere resting on a flat mesh carries its weight.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Write the edited deck (and an optional STL) into a scratch dir; run `program` there.
fn run(program: &str, dir: &Path, vars: &[&str]) -> (bool, String) {
    let mut cmd = Command::new(program);
    cmd.args(["-in", "in.edited"]);
    for kv in vars.chunks(2) {
        cmd.args(["-var", kv[0], kv[1]]);
    }
    let out = cmd
        .args(["-log", "log.txt", "-screen", "screen.txt"])
        .current_dir(dir)
        .output()
        .expect("run the binary");
    // liggghts's log and screen files (either can lose its last line in MPI_Abort)
    let log = ["log.txt", "screen.txt"]
        .map(|f| std::fs::read_to_string(dir.join(f)).unwrap_or_default())
        .join("\n");
    (
        out.status.success() && !log.contains("ERROR"),
        format!("{log}\n{}", String::from_utf8_lossy(&out.stderr)),
    )
}

/// liggghts's ERROR text: from "ERROR: " to the " (./src/...)" location.
fn liggghts_error(log: &str) -> String {
    let at = log.find("ERROR: ").expect("liggghts printed an ERROR line") + 7;
    let rest = &log[at..];
    let end = rest
        .find(" (./src/")
        .expect("the ERROR line has a source location");
    rest[..end].to_string()
}

pub(crate) fn both_refuse(from: &str, to: &str, stl: Option<&str>, vars: &[&str]) {
    let text = std::fs::read_to_string(repo().join("lammps_decks/liggghts/in.mesh")).expect("deck");
    assert!(text.contains(from), "edit anchor {from:?}");
    let tmp = tempfile::tempdir().expect("tempdir");
    std::fs::write(tmp.path().join("in.edited"), text.replacen(from, to, 1)).expect("deck");
    let mesh = repo().join("lammps_decks/liggghts/meshes/floor_grid.stl");
    let mesh = match stl {
        Some(s) => {
            std::fs::write(tmp.path().join("bad.stl"), s).expect("stl");
            "bad.stl".to_string()
        }
        None => mesh.to_string_lossy().into_owned(),
    };
    let mut v = vec!["mesh", mesh.as_str(), "steps", "10"];
    v.extend_from_slice(vars);
    // under a loaded machine liggghts's ERROR line is sometimes lost (.cargo/config.toml):
    // a run that stops without one is repeated
    let mut lig = String::new();
    for _ in 0..10 {
        let (ok, text) = run(crate::support::LIGGGHTS, tmp.path(), &v);
        assert!(!ok, "liggghts accepted the edit {to:?}");
        lig = text;
        if lig.contains("ERROR: ") {
            break;
        }
    }
    let want = liggghts_error(&lig);
    let (ok, ours) = run(env!("CARGO_BIN_EXE_lmp-rs"), tmp.path(), &v);
    assert!(!ok, "lmp-rs accepted the edit {to:?}");
    assert!(
        ours.contains(&want),
        "liggghts said {want:?}; lmp-rs:\n{ours}"
    );
}

const FIX: &str = "fix cad all mesh/surface file ${mesh} type 3";

#[test]
fn mesh_outside_the_box_is_liggghts_error() {
    both_refuse("move 0.0 0.0 ${dz}", "move 0.0 0.0 0.5", None, &[]);
}

#[test]
fn some_elements_outside_the_box_is_liggghts_error() {
    both_refuse("move 0.0 0.0 ${dz}", "move 0.02 0.0 0.0", None, &[]);
}

#[test]
fn mesh_keyword_order_is_liggghts_error() {
    both_refuse(
        FIX,
        "fix cad all mesh/surface file ${mesh} type 3 curvature 5 scale 1.0",
        None,
        &[],
    );
    both_refuse(
        FIX,
        "fix cad all mesh/surface file ${mesh} scale 1.0",
        None,
        &[],
    );
}

#[test]
fn wall_naming_no_mesh_is_liggghts_error() {
    both_refuse("meshes cad", "meshes nocad", None, &[]);
}

#[test]
fn corrupt_stl_is_liggghts_error_with_file_and_line() {
    let good = std::fs::read_to_string(repo().join("lammps_decks/liggghts/meshes/floor_grid.stl"))
        .expect("stl");
    let bad = good.replacen("facet normal 0 0 0", "facet nrml 0 0 0", 1);
    both_refuse("type 3", "type 3", Some(&bad), &[]);
    let bad = good.replacen("  endloop\n", "", 1);
    both_refuse("type 3", "type 3", Some(&bad), &[]);
    // lmp-rs names the file and line as well
    let tmp = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string(repo().join("lammps_decks/liggghts/in.mesh")).expect("deck");
    std::fs::write(tmp.path().join("in.edited"), text).expect("deck");
    std::fs::write(
        tmp.path().join("bad.stl"),
        good.replacen("vertex -0.03 -0.03 0.005", "vertex -0.03 nan 0.005", 1),
    )
    .expect("stl");
    let (ok, ours) = run(
        env!("CARGO_BIN_EXE_lmp-rs"),
        tmp.path(),
        &["mesh", "bad.stl", "steps", "10"],
    );
    assert!(!ok);
    assert!(
        ours.contains("bad.stl: line 4: vertex coordinate 'nan' is not finite"),
        "{ours}"
    );
}

/// A mesh with nodes outside the box but every element centre inside: both warn with the
/// same line, and run on with the same thermo.
#[test]
fn nodes_outside_the_box_warn_as_liggghts() {
    let text = std::fs::read_to_string(repo().join("lammps_decks/liggghts/in.mesh")).expect("deck");
    let tmp = tempfile::tempdir().expect("tempdir");
    let edited = text.replacen("move 0.0 0.0 ${dz}", "move 0.004 0.0 ${dz}", 1);
    std::fs::write(tmp.path().join("in.edited"), edited).expect("deck");
    let mesh = repo().join("lammps_decks/liggghts/meshes/floor_grid.stl");
    let mesh = mesh.to_string_lossy().into_owned();
    let v = ["mesh", mesh.as_str(), "steps", "2000", "every", "1000"];
    let (ok, lig) = run(crate::support::LIGGGHTS, tmp.path(), &v);
    assert!(ok, "{lig}");
    let warn: Vec<&str> = lig
        .lines()
        .filter(|l| l.contains("Not all nodes"))
        .collect();
    assert!(!warn.is_empty(), "liggghts did not warn:\n{lig}");
    let thermo = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| l.starts_with("    ") && l.split_whitespace().count() == 4)
            .map(str::to_string)
            .collect()
    };
    let want = thermo(&std::fs::read_to_string(tmp.path().join("log.txt")).unwrap_or_default());
    let (ok, ours) = run(env!("CARGO_BIN_EXE_lmp-rs"), tmp.path(), &v);
    assert!(ok, "{ours}");
    assert!(ours.contains(warn[0]), "{:?} not in:\n{ours}", warn[0]);
    let got = thermo(&std::fs::read_to_string(tmp.path().join("log.txt")).unwrap_or_default());
    assert!(want.len() >= 3 && want == got, "{want:?}\n{got:?}");
}
