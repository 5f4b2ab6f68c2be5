//! LIGGGHTS decks that Debian's liggghts 3.8.0 refuses are refused by lmp-rs with the same
//! message (each expected text below was copied from the binary's `ERROR:` line, for the
//! deck lammps_decks/liggghts/in.collide3d with the one-line edit shown), and LIGGGHTS
//! syntax lmp-rs lacks is refused by name rather than misread.

use std::path::PathBuf;

fn run_edited(from: &str, to: &str) -> (bool, String) {
    let deck = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("lammps_decks/liggghts/in.collide3d");
    let text = std::fs::read_to_string(&deck).expect("deck");
    assert!(text.contains(from), "edit anchor {from:?} not in the deck");
    let tmp = tempfile::tempdir().expect("tempdir");
    let path = tmp.path().join("in.edited");
    std::fs::write(&path, text.replacen(from, to, 1)).expect("write deck");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args([
            "-in",
            path.to_str().expect("utf-8 path"),
            "-var",
            "steps",
            "10",
        ])
        .args(["-screen", "none", "-log", "none"])
        .current_dir(tmp.path())
        .output()
        .expect("run lmp-rs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn refused(from: &str, to: &str, message: &str) {
    let (ok, stderr) = run_edited(from, to);
    assert!(!ok, "lmp-rs accepted the deck edited {from:?} -> {to:?}");
    assert!(
        stderr.contains(message),
        "expected {message:?} in:\n{stderr}"
    );
}

#[test]
fn unedited_deck_runs() {
    let (ok, stderr) = run_edited("run ${steps}", "run ${steps}");
    assert!(ok, "{stderr}");
}

#[test]
fn history_needs_newton_off() {
    refused(
        "newton ${newton}",
        "newton on",
        "Pair granular with shear history requires newton pair off",
    );
}

#[test]
fn missing_friction_property() {
    refused(
        "fix m4 all property/global coefficientFriction peratomtypepair 1 ${mu}",
        "",
        "Could not locate a fix/property storing value(s) for coefficientFriction",
    );
}

#[test]
fn soft_particles_refused() {
    refused(
        "youngsModulus peratomtype 1e7",
        "youngsModulus peratomtype 1e6",
        "youngsModulus >= 5e6 required for SI units",
    );
}

#[test]
fn asymmetric_pair_matrix_refused() {
    refused(
        "coefficientRestitution peratomtypepair 1 ${e}",
        "coefficientRestitution peratomtypepair 2 0.8 0.7 0.6 0.8",
        "per-atomtype property matrix must be symmetric",
    );
}

#[test]
fn liggghts_mesh_wall_without_its_mesh_refused() {
    // mesh walls are supported since #19 (tests/liggghts/liggghts_mesh.rs); without the
    // fix mesh/surface they name, liggghts stops at the wall's line with these words
    refused(
        "fix 1 all nve/sphere",
        "fix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes cad\nfix 1 all nve/sphere",
        "Fix wall/gran (id w): could not find fix mesh id you provided",
    );
}

#[test]
fn missing_rolling_friction_property() {
    refused(
        "tangential ${tang}",
        "tangential ${tang} rolling_friction cdt",
        "Could not locate a fix/property storing value(s) for coefficientRollingFriction as requested by rolling_model cdt.",
    );
}

#[test]
fn missing_cohesion_property() {
    refused(
        "tangential ${tang}",
        "tangential ${tang} cohesion sjkr",
        "Could not locate a fix/property storing value(s) for cohesionEnergyDensity as requested by cohesion_model sjkr.",
    );
}

#[test]
fn torsion_torque_without_rolling_model_refused() {
    // liggghts: "Unknown argument or wrong keyword order: 'torsionTorque' (./src/pair_gran_base.h:129)"
    refused(
        "tangential ${tang}",
        "tangential ${tang} torsionTorque off",
        "Unknown argument or wrong keyword order: 'torsionTorque'",
    );
}

#[test]
fn liggghts_wall_settings_before_primitive_refused() {
    // liggghts: "Fix wall/gran (id w): Unknown argument or wrong keyword order: 'primitive'"
    refused(
        "fix 1 all nve/sphere",
        "fix w all wall/gran model hertz tangential history limitForce on primitive type 1 zplane -0.04\nfix 1 all nve/sphere",
        "Unknown argument or wrong keyword order: 'primitive'",
    );
}

#[test]
fn unsupported_rolling_friction_refused_by_name() {
    refused(
        "tangential ${tang}",
        "tangential ${tang} rolling_friction luding",
        "LIGGGHTS rolling_friction model luding is not supported by lmp-rs yet",
    );
}

use crate::support::engine as engine_util;

const LIGGGHTS_DECK: &str = "units si
atom_style granular
boundary p p p
newton off
communicate single vel yes
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05 units box
create_box 1 box
create_atoms 1 single 0 0 0 units box
set type 1 diameter 0.01 density 2500
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.8
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
";

#[test]
fn emit_liggghts_accepts_gran_and_refuses_lammps_granular() {
    use lmp_rs::engine::physics::pair::liggghts::check_emit_liggghts;
    let gran = format!(
        "{LIGGGHTS_DECK}pair_style gran model hertz tangential history\npair_coeff * *\n\
         fix w all wall/gran model hertz tangential history primitive type 1 zplane -0.04\n"
    );
    let ours = engine_util::run_ours(&gran, true);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    assert!(check_emit_liggghts(&ours.engine.physics).is_ok());

    let lammps = format!(
        "{LIGGGHTS_DECK}pair_style granular\npair_coeff * * hertz/material 1e7 0.8 0.3 tangential linear_history 1e3 0 0.5\n"
    );
    let ours = engine_util::run_ours(&lammps, true);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    let e = check_emit_liggghts(&ours.engine.physics).expect_err("pair granular must be refused");
    assert!(
        e.message
            .contains("pair_style granular has no LIGGGHTS equivalent"),
        "{}",
        e.message
    );
}

#[test]
fn two_d_liggghts_physics_needs_atom_style_granular() {
    // with atom_style sphere lmp-rs would give LAMMPS's sphere masses, not LIGGGHTS's discs
    let deck = format!(
        "dimension 2\n{}pair_style gran model hertz tangential history\npair_coeff * *\nrun 0\n",
        LIGGGHTS_DECK
            .replace("-0.05 0.05 units box", "-0.001 0.001 units box")
            .replace("atom_style granular", "atom_style sphere")
    );
    let ours = engine_util::run_ours(&deck, false);
    let e = ours
        .error
        .expect("2-d LIGGGHTS physics with atom_style sphere must be refused");
    assert!(
        e.message
            .contains("2-d LIGGGHTS decks need atom_style granular"),
        "{}",
        e.message
    );
}

/// `lmp-rs emit --dialect liggghts` of decks with rolling friction, cohesion, a cylinder
/// wall and 2-d: liggghts run on the emitted deck writes the golden's dump byte for byte.
#[test]
fn emitted_rolling_cohesion_cylinder_decks_run_the_same_in_liggghts() {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    for (case, dump) in [
        ("liggghts_silo_xcyl", "dump.silo"),
        ("liggghts_silo_epsd_nohist", "dump.silo"),
        ("liggghts_pack2d_epsd_sjkr", "dump.pack2d"),
    ] {
        let meta: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(repo.join("golden").join(case).join("meta.json")).unwrap(),
        )
        .unwrap();
        let words: Vec<String> = meta["command"]
            .as_str()
            .unwrap()
            .split_whitespace()
            .map(str::to_string)
            .collect();
        // liggghts -in DECK -var ... -log log.liggghts -screen none
        let deck = repo.join(&words[2]);
        let vars: Vec<&String> = words[3..]
            .iter()
            .take_while(|w| w.as_str() != "-log")
            .collect();
        let tmp = tempfile::tempdir().unwrap();
        let emit = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
            .args(["emit", "--dialect", "liggghts", "-in"])
            .arg(&deck)
            .args(&vars)
            .args(["-o", "out"])
            .current_dir(tmp.path())
            .output()
            .unwrap();
        assert!(
            emit.status.success(),
            "{case}: {}",
            String::from_utf8_lossy(&emit.stderr)
        );
        let out = tmp.path().join("out");
        let lig = std::process::Command::new(crate::support::LIGGGHTS)
            .args(["-in", "in.liggghts", "-log", "none", "-screen", "none"])
            .current_dir(&out)
            .output()
            .expect("Debian's liggghts is required (apt-get install liggghts)");
        assert!(
            lig.status.success(),
            "{case}: liggghts failed on the emitted deck"
        );
        let ours = std::fs::read(out.join(dump)).unwrap();
        let gold = std::fs::read(repo.join("golden").join(case).join(dump)).unwrap();
        assert!(!gold.is_empty());
        assert!(ours == gold, "{case}: dump differs from the golden");
    }
}

/// LIGGGHTS 3.8.0 knows none of LAMMPS's classic granular pair styles (the syntax of the
/// LIGGGHTS 2.x tutorials, `pair_style gran/hertz/history kn kt γn γt μ flag` and `fix
/// wall/gran kn kt ... zplane`): liggghts stops at the pair style with "Invalid pair
/// style", and so does lmp-rs in a deck with `atom_style granular` (checked live).
#[test]
fn classic_gran_pair_styles_are_invalid_in_liggghts_decks() {
    for style in ["gran/hertz/history", "gran/hooke/history", "gran/hooke"] {
        let deck = format!(
            "{LIGGGHTS_DECK}pair_style {style} 266000.0 NULL 500.0 NULL 0.5 1\npair_coeff * *\n\
             fix zwalls all wall/gran 266000.0 NULL 500.0 NULL 0.5 1 zplane -0.04 0.04\n\
             fix 1 all nve/sphere\nrun 10\n"
        );
        let tmp = tempfile::tempdir().expect("tempdir");
        std::fs::write(tmp.path().join("in.old"), &deck).expect("deck");
        let mut said = Vec::new();
        for program in [crate::support::LIGGGHTS, env!("CARGO_BIN_EXE_lmp-rs")] {
            // under a loaded machine liggghts's ERROR line is sometimes lost: such a run is
            // repeated
            for _ in 0..10 {
                let out = std::process::Command::new(program)
                    .args(["-in", "in.old", "-log", "log.txt", "-screen", "none"])
                    .current_dir(tmp.path())
                    .output()
                    .expect("run");
                let log = std::fs::read_to_string(tmp.path().join("log.txt")).unwrap_or_default();
                let text = format!("{log}{}", String::from_utf8_lossy(&out.stderr));
                assert!(
                    !out.status.success() || text.contains("ERROR"),
                    "{program} ran {style}"
                );
                if text.contains("Invalid pair style") {
                    said.push(text);
                    break;
                }
                if program != crate::support::LIGGGHTS {
                    said.push(text);
                    break;
                }
            }
        }
        assert_eq!(said.len(), 2, "liggghts printed no ERROR line in 10 runs");
        assert!(
            said[0].contains("ERROR: Invalid pair style (./src/force.cpp"),
            "liggghts: {}",
            said[0]
        );
        assert!(
            said[1].contains("Invalid pair style"),
            "lmp-rs: {}",
            said[1]
        );
    }
}
