//! The emitted LAMMPS deck of every top-level deck in lammps_decks/, as insta snapshots:
//! the fully expanded command list (variables, loops, conditionals resolved; defaults
//! written out). A change in what the front end resolves shows up here for review.

use std::process::Command;

fn emit(deck: &str) -> String {
    let root = env!("CARGO_MANIFEST_DIR");
    let out_dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["emit", "-in", deck, "-o"])
        .arg(out_dir.path())
        .current_dir(root)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "emit {deck} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read_to_string(out_dir.path().join("in.lammps")).unwrap()
}

#[test]
fn emitted_decks() {
    let mut settings = insta::Settings::clone_current();
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for deck in DECKS {
            let name = deck.trim_start_matches("lammps_decks/").replace('/', "_");
            insta::assert_snapshot!(format!("emit_{name}"), emit(deck));
        }
    });
}

const DECKS: &[&str] = &[
    "lammps_decks/in.dislocation",
    "lammps_decks/in.compress2d",
    "lammps_decks/in.collide2d",
    "lammps_decks/in.collide3d",
    "lammps_decks/cli/in.loop_pack",
];
