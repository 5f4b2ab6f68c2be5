//! Shrink-wrapped boundaries (`s`, `m`), `change_box` and variable-driven fixes (gravity,
//! setforce, aveforce, move variable) against
//! Debian's lmp: each deck of `lammps_decks/physics/domain/` runs live in `lmp` and in the
//! lmp-rs binary (each in its own temporary directory); the thermo rows (printed with
//! `%.17g`, so equal text is equal bits), the box messages, `print` lines and dump files
//! must be identical.

use crate::support::engine as util;

use std::path::Path;

use util::*;

fn deck_path(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("lammps_decks/physics/domain")
        .join(name)
}

fn run_in(dir: &Path, exe: &str, deck: &Path) -> String {
    let st = std::process::Command::new(exe)
        .arg("-in")
        .arg(deck)
        .args(["-log", "log.lammps", "-screen", "none"])
        .current_dir(dir)
        .env("OMP_NUM_THREADS", "1")
        .status()
        .unwrap_or_else(|e| panic!("run {exe}: {e}"));
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    assert!(st.success(), "{exe} failed on {}:\n{log}", deck.display());
    log
}

/// Lines that must agree besides the thermo block: box messages, prints, warnings we
/// reproduce (LAMMPS's source locations cut off).
fn messages(log: &str) -> Vec<String> {
    log.lines()
        .filter(|l| {
            l.starts_with("Changing box")
                || l.contains("orthogonal box =")
                || l.starts_with("X")
                || l.starts_with("WARNING: Resetting image")
                || l.contains("bins =")
        })
        .map(|l| match l.rfind(" (src/") {
            Some(p) => l[..p].to_string(),
            None => l.to_string(),
        })
        .collect()
}

fn compare(name: &str, dumps: &[&str]) {
    assert!(Path::new(LMP).exists(), "{LMP} is missing");
    let deck = deck_path(name);
    let theirs = tempdir();
    let mine = tempdir();
    let lmp_log = run_in(theirs.path(), LMP, &deck);
    let our_log = run_in(mine.path(), env!("CARGO_BIN_EXE_lmp-rs"), &deck);
    let t = thermo_block(&lmp_log);
    let o = thermo_block(&our_log);
    assert!(t.len() > 3, "no thermo output from lmp:\n{lmp_log}");
    for (k, (a, b)) in t.iter().zip(&o).enumerate() {
        assert_eq!(b, a, "{name}: thermo line {k} differs");
    }
    assert_eq!(o.len(), t.len(), "{name}: thermo line count");
    assert_eq!(messages(&our_log), messages(&lmp_log), "{name}: messages");
    for d in dumps {
        let a = std::fs::read_to_string(theirs.path().join(d)).expect("lmp dump");
        let b = std::fs::read_to_string(mine.path().join(d)).expect("our dump");
        assert!(a == b, "{name}: dump {d} differs");
    }
}

#[test]
fn shrink_wrapped_top_with_minimum_follows_bouncing_pack() {
    compare("in.shrink_fm_settle", &[]);
}

#[test]
fn shrink_wrapped_y_and_z_follow_a_falling_pack() {
    compare("in.shrink_ss_3d", &["box.dump"]);
}

#[test]
fn shrink_wrapped_2d_gas_with_sorting() {
    compare("in.shrink_sm_2d", &["box.dump"]);
}

#[test]
fn change_box_boundary_resize_remap_between_runs() {
    compare("in.change_box_run", &[]);
}

#[test]
fn variables_drive_gravity_setforce_and_aveforce() {
    compare("in.var_force_fixes", &[]);
}

#[test]
fn fix_move_variable_displacement_and_velocity_rules() {
    compare("in.var_move", &[]);
}

#[test]
fn dynamic_groups_by_region_and_variable_then_static() {
    compare("in.group_dynamic", &[]);
}

#[test]
fn write_data_shrink_wraps_first() {
    compare("in.shrink_write_data", &["d.data"]);
}

/// A compute in a variable a fix evaluates mid-step is refused (lmp-rs cannot reach the
/// computes then) with a message, exit 2, never a silent zero.
#[test]
fn compute_in_a_fix_variable_is_an_error() {
    let deck = std::fs::read_to_string(deck_path("in.var_force_fixes")).expect("deck");
    let deck = deck.replace(
        "variable fx equal 0.01*sin(2*PI*elapsed/200)",
        "compute k all ke\nvariable fx equal 0.001*c_k",
    );
    assert!(deck.contains("c_k"));
    let dir = tempdir();
    std::fs::write(dir.path().join("in.deck"), deck).expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-in", "in.deck", "-log", "none", "-screen", "none"])
        .current_dir(dir.path())
        .output()
        .expect("run lmp-rs");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot read compute k"), "{err}");
}
