//! fix insert/stream decks both binaries refuse: lmp-rs stops with the words of Debian's
//! liggghts 3.8.0, checked live (each edit of lammps_decks/liggghts/in.insert_stream is
//! run by `liggghts` and by lmp-rs; the text of liggghts's ERROR line, without its source
//! location, must be in lmp-rs's message).

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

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

/// Both binaries refuse the deck with `from` replaced by `to` (and the variables), with
/// liggghts's words.
fn both_refuse(from: &str, to: &str, vars: &[&str]) {
    let deck = repo().join("lammps_decks/liggghts/in.insert_stream");
    let text = std::fs::read_to_string(deck).expect("deck");
    assert!(text.contains(from), "edit anchor {from:?}");
    let tmp = tempfile::tempdir().expect("tempdir");
    std::fs::write(tmp.path().join("in.edited"), text.replacen(from, to, 1)).expect("deck");
    let meshes = repo().join("lammps_decks/liggghts/meshes");
    let face = meshes
        .join("inface_grid.stl")
        .to_string_lossy()
        .into_owned();
    let valley = meshes.join("valley.stl").to_string_lossy().into_owned();
    // an index variable keeps its first -var value: the face is given once
    let face = if vars.contains(&"VALLEY") {
        &valley
    } else {
        &face
    };
    let mut v = vec!["face", face.as_str(), "steps", "10"];
    for kv in vars.chunks(2).filter(|kv| kv[0] != "face") {
        v.extend_from_slice(kv);
    }
    // under a loaded machine liggghts's ERROR line is sometimes lost: such a run is repeated
    let mut lig = String::new();
    for _ in 0..10 {
        let (ok, text) = run(crate::support::LIGGGHTS, tmp.path(), &v);
        assert!(!ok, "liggghts accepted the edit {to:?} {vars:?}");
        lig = text;
        if lig.contains("ERROR: ") {
            break;
        }
    }
    let want = liggghts_error(&lig);
    let (ok, ours) = run(env!("CARGO_BIN_EXE_lmp-rs"), tmp.path(), &v);
    assert!(!ok, "lmp-rs accepted the edit {to:?} {vars:?}");
    assert!(
        ours.contains(&want),
        "liggghts said {want:?}; lmp-rs:\n{ours}"
    );
}

const FACE: &str = "insertion_face inface";

#[test]
fn stream_without_face_or_extrusion_is_liggghts_error() {
    both_refuse(FACE, "ntry_mc 100000", &[]);
    both_refuse(
        "${extr} ${extrv} insertion_face",
        "insertion_face",
        &["opt", "ntry_mc"],
    );
}

#[test]
fn stream_extrusion_checks_are_liggghts_errors() {
    // too short for the spheres, insert_every with extrude_length, duration > insert_every
    both_refuse(FACE, FACE, &["extrv", "0.005"]);
    both_refuse(FACE, "insert_every 1000 insertion_face inface", &[]);
    both_refuse(FACE, FACE, &["extr", "insert_every", "extrv", "400"]);
    both_refuse(
        FACE,
        FACE,
        &[
            "extr",
            "insert_every",
            "extrv",
            "1000",
            "opt",
            "duration",
            "optv",
            "1200",
        ],
    );
    both_refuse(FACE, FACE, &["opt", "duration", "optv", "500"]);
}

#[test]
fn stream_keyword_words_are_liggghts_errors() {
    both_refuse(FACE, "insertion_face nosuchfix", &[]);
    both_refuse(FACE, "insertion_face grav", &[]);
    both_refuse(FACE, FACE, &["opt", "overlapcheck", "optv", "yes"]);
    both_refuse(FACE, FACE, &["opt", "parallel", "optv", "maybe"]);
    both_refuse(FACE, FACE, &["opt", "ntry_mc", "optv", "999"]);
    both_refuse(FACE, FACE, &["vx", "0.0", "vy", "1.0", "vz", "0.0"]);
    both_refuse(FACE, FACE, &["rkey", "ntry_mc"]);
}

#[test]
fn non_planar_faces_are_liggghts_errors() {
    // a faceted valley as the face of insert/stream, and as a mesh/surface/planar
    both_refuse(FACE, FACE, &["face", "VALLEY"]);
    both_refuse(
        FACE,
        FACE,
        &["face", "VALLEY", "fstyle", "mesh/surface/planar"],
    );
}
