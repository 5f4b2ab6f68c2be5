//! `dump mesh/stl` against Debian's liggghts 3.8.0: the STL files lmp-rs writes for the
//! goldens golden/liggghts_mesh_stl* (deck lammps_decks/liggghts/in.mesh_stl: every mesh,
//! one by name, a region's triangles, binary, a `.bin` name, ghost; two runs) are byte
//! for byte liggghts's, with the same names; and the decks liggghts refuses, lmp-rs
//! refuses with its words (checked live).

use crate::support::golden as common;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The STL snapshots in `dir` (`mesh_*.stl`, `mesh_*.bin`): (name, bytes), sorted.
fn stl_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("mesh_") && (n.ends_with(".stl") || n.ends_with(".bin")))
        .map(|n| {
            let b = std::fs::read(dir.join(&n)).expect("read stl");
            (n, b)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn liggghts_mesh_stl_files_byte_identical() {
    let cases = common::cases("liggghts", Some(("log.liggghts", "log.lmp-rs")));
    common::check_cases(
        &cases,
        |n| n.starts_with("liggghts_mesh_stl"),
        "no liggghts mesh/stl golden",
        |c| {
            let tmp = common::run_lmp_rs(c)?;
            let gold = stl_files(&c.dir);
            let ours = stl_files(tmp.path());
            // 6 dumps x 6 snapshots, one of them binary, one with no triangles
            if gold.len() != 36 {
                return Err(format!("{}: golden has {} stl files", c.name, gold.len()));
            }
            let names = |v: &[(String, Vec<u8>)]| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
            if names(&gold) != names(&ours) {
                return Err(format!(
                    "{}: files {:?} vs {:?}",
                    c.name,
                    names(&gold),
                    names(&ours)
                ));
            }
            let mut facets = 0;
            for ((n, g), (_, o)) in gold.iter().zip(&ours) {
                if g != o {
                    let at = g.iter().zip(o).position(|(a, b)| a != b).unwrap_or(0);
                    return Err(format!("{}: {n} differs at byte {at}", c.name));
                }
                facets += g.windows(12).filter(|w| w == b"facet normal").count();
            }
            let binary = gold
                .iter()
                .filter(|f| f.0.starts_with("mesh_binary_"))
                .count();
            Ok(format!(
                "{}: {} stl files byte-identical ({facets} ASCII facets, {binary} binary files)",
                c.name,
                gold.len()
            ))
        },
    );
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Run `program` on in.edited in `dir`; (ok, log + screen + stderr).
fn run(program: &str, dir: &Path) -> (bool, String) {
    let meshes = repo().join("lammps_decks/liggghts/meshes");
    let m = |f: &str| meshes.join(f).to_string_lossy().into_owned();
    let out = Command::new(program)
        .args(["-in", "in.edited", "-var", "steps", "10", "-var", "mesh"])
        .arg(m("floor_grid.stl"))
        .args(["-var", "mesh2"])
        .arg(m("valley.stl"))
        .args(["-log", "log.txt", "-screen", "screen.txt"])
        .current_dir(dir)
        .output()
        .expect("run the binary");
    let log = ["log.txt", "screen.txt"]
        .map(|f| std::fs::read_to_string(dir.join(f)).unwrap_or_default())
        .join("\n");
    (
        out.status.success() && !log.contains("ERROR"),
        format!("{log}\n{}", String::from_utf8_lossy(&out.stderr)),
    )
}

/// Both binaries refuse in.mesh_stl with `from` replaced by `to`; liggghts's ERROR text
/// (and each WARNING it printed for the dump) is in lmp-rs's output.
fn both_refuse(from: &str, to: &str) {
    let text =
        std::fs::read_to_string(repo().join("lammps_decks/liggghts/in.mesh_stl")).expect("deck");
    assert!(text.contains(from), "edit anchor {from:?}");
    let tmp = tempfile::tempdir().expect("tempdir");
    std::fs::write(tmp.path().join("in.edited"), text.replacen(from, to, 1)).expect("deck");
    // under a loaded machine liggghts's ERROR line is sometimes lost: such a run is repeated
    let mut lig = String::new();
    for _ in 0..10 {
        let (ok, text) = run(crate::support::LIGGGHTS, tmp.path());
        assert!(!ok, "liggghts accepted the edit {to:?}");
        lig = text;
        if lig.contains("ERROR: ") {
            break;
        }
    }
    let at = lig.find("ERROR: ").expect("liggghts printed an ERROR line") + 7;
    let rest = &lig[at..];
    let want = &rest[..rest.find(" (./src/").expect("a source location")];
    let (ok, ours) = run(env!("CARGO_BIN_EXE_lmp-rs"), tmp.path());
    assert!(!ok, "lmp-rs accepted the edit {to:?}");
    assert!(
        ours.contains(want),
        "liggghts said {want:?}; lmp-rs:\n{ours}"
    );
    for w in lig
        .lines()
        .filter(|l| l.starts_with("WARNING: dump_modify"))
    {
        assert!(ours.contains(w), "liggghts warned {w:?}; lmp-rs:\n{ours}");
    }
}

const S1: &str = "mesh_all_*.stl";
const S6: &str = "mesh_ghost_*.stl ghost";

#[test]
fn mesh_stl_refusals_are_liggghts_errors() {
    // one file for every snapshot (refused at the run's init)
    both_refuse(S1, "mesh_all.stl");
    both_refuse(S6, "mesh_ghost_*.stl ghost nosuch");
    both_refuse(S6, "mesh_ghost_*.stl region nosuch");
    both_refuse(S6, "mesh_ghost_*.stl region");
    // a region that is not a mesh/tet's surface
    both_refuse(S6, "mesh_ghost_*.stl box");
    both_refuse(S6, &format!("{S6}\ndump_modify s6 nosuch 1"));
    both_refuse(S6, &format!("{S6}\nunfix val"));
}

/// The style's warning when there is no mesh to dump, and a dump of no mesh.
#[test]
fn mesh_stl_without_meshes_warns_as_liggghts() {
    let text =
        std::fs::read_to_string(repo().join("lammps_decks/liggghts/in.mesh_stl")).expect("deck");
    // the dumps move before the meshes
    let (head, tail) = text.split_once("fix cad all").expect("mesh line");
    let dump = "dump s0 all mesh/stl 500 mesh_none_*.stl\n";
    let tmp = tempfile::tempdir().expect("tempdir");
    std::fs::write(
        tmp.path().join("in.edited"),
        format!("{head}{dump}fix cad all{tail}"),
    )
    .expect("deck");
    let mut files = Vec::new();
    for program in [crate::support::LIGGGHTS, env!("CARGO_BIN_EXE_lmp-rs")] {
        let (ok, out) = run(program, tmp.path());
        assert!(ok, "{program}:\n{out}");
        let w = "WARNING: Dump mesh/stl cannot find any fix of type 'mesh/surface' to dump";
        assert!(out.contains(w), "{program}:\n{out}");
        files.push(std::fs::read(tmp.path().join("mesh_none_0.stl")).expect("stl"));
    }
    assert_eq!(files[0], files[1]);
    assert_eq!(
        files[0],
        b"solid LIGGGHTS_STL_EXPORT\nendsolid LIGGGHTS_STL_EXPORT\n"
    );
}

/// `emit --dialect liggghts` writes the mesh/stl dumps back, and liggghts run on the
/// emitted in.mesh_stl writes the golden's 36 STL files byte for byte.
#[test]
fn emitted_mesh_stl_deck_runs_the_same_in_liggghts() {
    let meshes = repo().join("lammps_decks/liggghts/meshes");
    let tmp = tempfile::tempdir().expect("tempdir");
    let emit = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["emit", "--dialect", "liggghts", "-in"])
        .arg(repo().join("lammps_decks/liggghts/in.mesh_stl"))
        .args(["-var", "mesh"])
        .arg(meshes.join("floor_grid.stl"))
        .args(["-var", "mesh2"])
        .arg(meshes.join("valley.stl"))
        .arg("-o")
        .arg(tmp.path())
        .output()
        .expect("lmp-rs emit");
    assert!(
        emit.status.success(),
        "{}",
        String::from_utf8_lossy(&emit.stderr)
    );
    let deck = std::fs::read_to_string(tmp.path().join("in.liggghts")).expect("deck");
    assert_eq!(deck.matches(" mesh/stl ").count(), 6, "{deck}");
    let out = Command::new(crate::support::LIGGGHTS)
        .args([
            "-in",
            "in.liggghts",
            "-log",
            "log.txt",
            "-screen",
            "/dev/null",
        ])
        .current_dir(tmp.path())
        .output()
        .expect("liggghts");
    assert!(out.status.success(), "liggghts failed on the emitted deck");
    let gold = stl_files(&repo().join("golden/liggghts_mesh_stl"));
    assert_eq!(gold.len(), 36);
    assert_eq!(stl_files(tmp.path()), gold);
}
