//! `emit --dialect lammps` of LIGGGHTS insertion decks (lammps_decks/liggghts/in.insert_pack,
//! in.insert_rate): the emitted deck runs in Debian's LAMMPS 2021 (live), and what it
//! inserts is measured against Debian's liggghts 3.8.0 running the original deck (live):
//! the count, the count per template, the total mass, and for a dense fill the share of
//! spheres in the settled bed and the bed's centre of mass. The closeness asserted here is
//! the one lammps_decks/liggghts/README.md states; what LAMMPS cannot express is refused or
//! said in the emitted deck.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The last frame of a `dump.insert` (id type radius mass x y z ...): per sphere (type,
/// mass, z).
fn last_frame(path: &Path) -> Vec<(i64, f64, f64)> {
    let text = std::fs::read_to_string(path).expect("dump.insert");
    let frames = lmp_rs::io::read_dump::frames(&text).expect("dump frames");
    let f = frames.last().expect("a frame");
    let col = |n: &str| f.column(n).expect("column");
    let (t, m, z) = (col("type"), col("mass"), col("z"));
    f.rows.iter().map(|r| (r[t] as i64, r[m], r[z])).collect()
}

/// What one run inserted: count, count of type 1, mass, share below 1 cm, centre of mass z.
#[derive(Debug)]
struct Inserted {
    n: usize,
    type1: usize,
    mass: f64,
    bed: f64,
    zc: f64,
}

fn inserted(path: &Path) -> Inserted {
    let rows = last_frame(path);
    let mass: f64 = rows.iter().map(|r| r.1).sum();
    Inserted {
        n: rows.len(),
        type1: rows.iter().filter(|r| r.0 == 1).count(),
        mass,
        bed: rows.iter().filter(|r| r.2 < 0.01).count() as f64 / rows.len().max(1) as f64,
        zc: rows.iter().map(|r| r.1 * r.2).sum::<f64>() / mass,
    }
}

fn emit(deck: &str, vars: &[&str], out: &Path) -> (bool, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lmp-rs"));
    cmd.args(["emit", "-in"])
        .arg(repo().join("lammps_decks/liggghts").join(deck));
    for kv in vars.chunks(2) {
        cmd.args(["-var", kv[0], kv[1]]);
    }
    let o = cmd.arg("-o").arg(out).output().expect("lmp-rs emit");
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// (liggghts on the deck, lmp on its emitted LAMMPS deck, the emitted deck).
fn both(deck: &str, vars: &[&str]) -> (Inserted, Inserted, String) {
    let lig = tempfile::tempdir().expect("tempdir");
    let mut cmd = Command::new(crate::support::LIGGGHTS);
    cmd.arg("-in")
        .arg(repo().join("lammps_decks/liggghts").join(deck));
    for kv in vars.chunks(2) {
        cmd.args(["-var", kv[0], kv[1]]);
    }
    let o = cmd
        .args(["-log", "log.liggghts", "-screen", "/dev/null"])
        .current_dir(lig.path())
        .output()
        .expect("liggghts");
    assert!(o.status.success(), "liggghts failed on {deck} {vars:?}");
    let lmp = tempfile::tempdir().expect("tempdir");
    let (ok, err) = emit(deck, vars, lmp.path());
    assert!(ok, "emit failed: {err}");
    let text = std::fs::read_to_string(lmp.path().join("in.lammps")).expect("in.lammps");
    let o = Command::new(crate::support::LMP)
        .args(["-in", "in.lammps", "-log", "log.lammps", "-screen", "none"])
        .current_dir(lmp.path())
        .output()
        .expect("lmp");
    let log = std::fs::read_to_string(lmp.path().join("log.lammps")).unwrap_or_default();
    assert!(
        o.status.success(),
        "lmp failed on the emitted deck:\n{text}\n{log}"
    );
    (
        inserted(&lig.path().join("dump.insert")),
        inserted(&lmp.path().join("dump.insert")),
        text,
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

/// insert/pack once of 40 spheres (particles_in_region) and insert/rate/region of 60:
/// the same count, the template split within one sphere, the mass within 5 %.
#[test]
fn emitted_insertion_inserts_the_same_spheres_in_lammps() {
    for (deck, vars) in [
        ("in.insert_pack", &["every", "once"][..]),
        ("in.insert_rate", &[][..]),
    ] {
        let (a, b, text) = both(deck, vars);
        assert!(text.contains("pour"), "{deck}: no fix pour in\n{text}");
        assert_eq!(a.n, b.n, "{deck}: liggghts {a:?}, lmp {b:?}");
        assert!(a.type1.abs_diff(b.type1) <= 1, "{deck}: {a:?} vs {b:?}");
        assert!(rel(a.mass, b.mass) < 0.05, "{deck}: {a:?} vs {b:?}");
    }
}

/// insert/pack's top-ups to 40 in the region every 2500 steps (LIGGGHTS: 40 + 14 + 21):
/// the emitted deck splits the run and pours the deficit each time; how many are still in
/// the region when it counts depends on the dynamics, so the total is within 10 %, and
/// the mass too.
#[test]
fn emitted_top_ups_refill_the_region_in_lammps() {
    let (a, b, text) = both("in.insert_pack", &[]);
    assert_eq!(text.matches("count(all,ins)").count(), 2, "{text}");
    assert!(a.n > 60 && b.n > 40, "{a:?} vs {b:?}");
    assert!(rel(a.n as f64, b.n as f64) < 0.1, "{a:?} vs {b:?}");
    assert!(rel(a.mass, b.mass) < 0.1, "{a:?} vs {b:?}");
}

/// A dense fill (volumefraction_region 0.12, 392 spheres) settled for 0.3 s: the count
/// within one (LIGGGHTS rounds its count with a draw), the mass within 1 %, every sphere
/// in the bed (below 1 cm) in both, and the bed's centre of mass within 2 %.
#[test]
fn emitted_dense_fill_settles_as_in_liggghts() {
    let vars = [
        "every",
        "once",
        "target",
        "volumefraction_region",
        "amount",
        "0.12",
        "steps",
        "30000",
        "dumpevery",
        "30000",
    ];
    let (a, b, _) = both("in.insert_pack", &vars);
    assert!(a.n > 300 && a.n.abs_diff(b.n) <= 1, "{a:?} vs {b:?}");
    assert!(rel(a.mass, b.mass) < 0.01, "{a:?} vs {b:?}");
    assert!(a.bed == 1.0 && b.bed == 1.0, "{a:?} vs {b:?}");
    assert!(rel(a.zc, b.zc) < 0.02, "{a:?} vs {b:?}");
}

/// What pour cannot do is said in the emitted deck; what LAMMPS 2021 cannot run is
/// refused by emit.
#[test]
fn emitted_deck_says_what_lammps_cannot_express() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let (ok, err) = emit("in.insert_pack", &[], tmp.path());
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(tmp.path().join("in.lammps")).expect("deck");
    for want in [
        "the top-ups to the target every 2500 steps: the runs are split",
        "variable ins_need equal 40-count(all,ins)",
        "not expressible: omega",
        "atom_style sphere",
        "pair_style granular",
        "fix ins_0 all pour",
        "compute_modify thermo_temp dynamic/dof yes",
    ] {
        assert!(text.contains(want), "{want:?} missing from\n{text}");
    }
    assert!(!text.contains("particletemplate/sphere 1") || text.contains("# fix pts1"));
    let (ok, err) = emit("in.insert_rate", &[], tmp.path());
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(tmp.path().join("in.lammps")).expect("deck");
    assert!(
        text.contains("not expressible: the particle rate"),
        "{text}"
    );
    assert!(
        !text.contains("f_ts["),
        "check/timestep/gran columns kept:\n{text}"
    );
    // two templates into a z cylinder: Debian's lmp aborts in the second pour
    let (ok, err) = emit("in.insert_pack", &["shape", "zcyl"], tmp.path());
    assert!(!ok && err.contains("z cylinder"), "{err}");
    // a y cylinder is no region fix pour takes
    let (ok, err) = emit("in.insert_pack", &["shape", "ycyl"], tmp.path());
    assert!(!ok && err.contains("block or a z cylinder"), "{err}");
}
