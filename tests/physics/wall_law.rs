//! `-wall-law corrected`: the `fix wall/gran granular` law without LAMMPS 2021's wall bugs.
//! Checked three ways, each able to fail:
//! * against pair granular: the same sphere striking a frozen sphere of radius 1e4 m (the
//!   limit of a wall of the same material: R_eff → R, m_eff = m under fix freeze) rebounds
//!   with the same velocity, spin and position to ~1e-8 of their scales, for Hertz, DMT,
//!   JKR and Hooke laws with Mindlin/linear friction, rolling and twisting; under the 2021
//!   law it does not (lammps_decks/physics/wall_law/in.wall_impact{,_pair});
//! * against the Hertz closed form (maximum overlap and contact time of an elastic impact);
//! * Tsuji damping keeps its restitution on a second `run` (2021 converts again).

use std::path::{Path, PathBuf};
use std::process::Command;

const EXE: &str = env!("CARGO_BIN_EXE_lmp-rs");
const R: f64 = 0.005;

fn deck(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("lammps_decks/physics/wall_law")
        .join(name)
}

struct Run {
    ok: bool,
    stderr: String,
    log: String,
    dump: String,
}

/// Run `deck` in a fresh directory with `-wall-law law` (None: the default) and -var pairs.
fn run(deck_name: &str, law: Option<&str>, vars: &[(&str, &str)]) -> Run {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut cmd = Command::new(EXE);
    cmd.arg("-in").arg(deck(deck_name));
    if let Some(l) = law {
        cmd.args(["-wall-law", l]);
    }
    for (k, v) in vars {
        cmd.args(["-var", k, v]);
    }
    cmd.args(["-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path());
    let out = cmd.output().expect("run lmp-rs");
    let read = |f: &str| std::fs::read_to_string(dir.path().join(f)).unwrap_or_default();
    Run {
        ok: out.status.success(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        log: read("log.lammps"),
        dump: read("dump.impact"),
    }
}

fn run_ok(deck_name: &str, law: Option<&str>, vars: &[(&str, &str)]) -> Run {
    let r = run(deck_name, law, vars);
    assert!(
        r.ok,
        "{deck_name} {law:?} {vars:?} failed:\n{}\n{}",
        r.stderr, r.log
    );
    r
}

/// x y z vx vy vz ωx ωy ωz of atom 1 in the last dump frame.
fn final_state(dump: &str) -> [f64; 9] {
    let frames = crate::support::frames(dump);
    let frame = frames.last().expect("a dump frame");
    let row = frame
        .rows
        .iter()
        .find(|r| r[0] == 1.0)
        .expect("atom 1 in the last frame");
    row[1..].try_into().expect("nine columns")
}

/// The thermo rows of every run in a log.
fn thermo_rows(log: &str) -> Vec<Vec<f64>> {
    crate::support::thermo(log)
        .into_iter()
        .flat_map(|b| b.rows)
        .collect()
}

/// Largest difference of two final states, each component over its scale (R for
/// positions, 0.5 m/s for velocities, 40 rad/s for spins: the initial magnitudes).
fn scaled_difference(a: &[f64; 9], b: &[f64; 9]) -> f64 {
    let scale = [R, R, R, 0.5, 0.5, 0.5, 40.0, 40.0, 40.0];
    (0..9)
        .map(|k| (a[k] - b[k]).abs() / scale[k])
        .fold(0.0, f64::max)
}

/// (granular model words, wall geometry) of the equivalence cases. Twisting `sds` is left
/// out: its stick-slip spring decides on a threshold at every step, so the 1e-7 difference
/// between a wall and a 1e4 m sphere can flip the final spin's sign.
const MODELS: &[(&str, &str)] = &[
    (
        "hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.4",
        "zplane",
    ),
    (
        "hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.4",
        "region",
    ),
    (
        "dmt 1e7 0.5 0.3 0.05 damping viscoelastic tangential mindlin_rescale NULL 1.0 0.5 \
         rolling sds 500 20 0.3 twisting marshall",
        "zplane",
    ),
    (
        "jkr 1e7 0.3 0.3 0.2 damping mass_velocity tangential linear_history 5e5 1.0 0.3 \
         rolling sds 1000 30 0.4",
        "zplane",
    ),
    (
        "hooke 1e4 0.5 tangential linear_history 3e3 1.0 0.4",
        "zplane",
    ),
];

const SPIN: &[(&str, &str)] = &[("wx", "20"), ("wy", "30"), ("wz", "40")];

fn vars<'a>(model: &'a str, wall: &'a str, dt: &'a str, steps: &'a str) -> Vec<(&'a str, &'a str)> {
    let mut v = vec![
        ("model", model),
        ("wall", wall),
        ("dt", dt),
        ("steps", steps),
    ];
    v.extend_from_slice(SPIN);
    v
}

#[test]
fn corrected_wall_is_pair_granular_against_a_huge_frozen_sphere() {
    for (model, wall) in MODELS {
        for (dt, steps) in [("1e-7", "25000"), ("5e-7", "5000")] {
            let v = vars(model, wall, dt, steps);
            let pair = final_state(&run_ok("in.wall_impact_pair", None, &v).dump);
            let corrected = final_state(&run_ok("in.wall_impact", Some("corrected"), &v).dump);
            // It rebounded: moving up, clear of the wall.
            assert!(pair[5] > 0.1 && pair[2] > R, "{model}: no rebound {pair:?}");
            let d = scaled_difference(&corrected, &pair);
            eprintln!("{model} ({wall}, dt {dt}): corrected vs pair {d:.2e}");
            assert!(
                d < 1e-6,
                "{model} ({wall}, dt {dt}): corrected wall {corrected:?} vs pair {pair:?} ({d:.2e})"
            );
            let lammps = run("in.wall_impact", None, &v);
            if model.starts_with("jkr") {
                // 2021's JKR wall keeps the contact past its end, where the JKR contact
                // radius turns NaN (Debian's lmp prints nan for this impact too).
                assert!(
                    !lammps.ok && lammps.stderr.contains("Non-finite"),
                    "{model}: the 2021 JKR wall was expected to blow up: {}",
                    lammps.stderr
                );
                continue;
            }
            assert!(lammps.ok, "{model}: {}", lammps.stderr);
            let d21 = scaled_difference(&final_state(&lammps.dump), &pair);
            eprintln!("{model} ({wall}, dt {dt}): 2021 law vs pair {d21:.2e}");
            // Hooke differs only by the torque arm R vs R - δ/2 (δ/R ≈ 1e-2 here).
            assert!(
                d21 > 1e-4,
                "{model} ({wall}): the 2021 law should differ from pair granular ({d21:.2e})"
            );
        }
    }
}

/// δmax and contact time of an elastic Hertz impact F = kn √R δ^{3/2} on a rigid plane:
/// δmax = (5 m v² / (4 kn √R))^{2/5}, t_c = 2.9432 δmax / v.
fn hertz_plane(kn: f64, m: f64, v: f64) -> (f64, f64) {
    let dmax = (5.0 * m * v * v / (4.0 * kn * R.sqrt())).powf(0.4);
    (dmax, 2.943_2 * dmax / v)
}

#[test]
fn elastic_impact_matches_hertz_with_each_law_stiffness() {
    let (e, nu, v) = (1e7, 0.3, 0.5);
    let m = 4.0 / 3.0 * std::f64::consts::PI * R * R * R * 2500.0;
    let model = format!(
        "hertz/material {e} 0.0 {nu} damping viscoelastic tangential linear_nohistory 0.0 0.0"
    );
    // kn = (4/3) E*: E* = E/(2(1−ν²)) corrected, E/(2(1−ν)) in LAMMPS 2021.
    let cases = [
        (Some("corrected"), 4.0 / 3.0 * e / (2.0 * (1.0 - nu * nu))),
        (None, 4.0 / 3.0 * e / (2.0 * (1.0 - nu))),
    ];
    let mut overlaps = Vec::new();
    for (law, kn) in cases {
        let run = run_ok(
            "in.wall_impact",
            law,
            &[
                ("model", &model),
                ("vx", "0"),
                ("wy", "0"),
                ("dt", "1e-7"),
                ("steps", "25000"),
                ("every", "1"),
            ],
        );
        let rows = thermo_rows(&run.log);
        assert!(rows.len() > 20000, "{} thermo rows", rows.len());
        let zmin = rows.iter().map(|r| r[1]).fold(f64::INFINITY, f64::min);
        let steps_in_contact = rows.iter().filter(|r| r[1] < R).count();
        let (dmax, tc) = hertz_plane(kn, m, v);
        let (overlap, time) = (R - zmin, steps_in_contact as f64 * 1e-7);
        eprintln!("{law:?}: overlap {overlap:e} vs {dmax:e}, contact {time:e} vs {tc:e}");
        assert!((overlap - dmax).abs() / dmax < 2e-3, "{law:?}: overlap");
        assert!((time - tc).abs() / tc < 2e-3, "{law:?}: contact time");
        let vz_after = rows.last().map(|r| r[2]).unwrap_or(0.0);
        assert!(
            (vz_after / v - 1.0).abs() < 1e-6,
            "{law:?}: elastic rebound {vz_after}"
        );
        overlaps.push(overlap);
    }
    // The 2021 wall is (1 + ν) times stiffer: (1.3)^(-2/5) = 0.90 of the overlap.
    let ratio = overlaps[1] / overlaps[0];
    assert!(
        (ratio - 1.3f64.powf(-0.4)).abs() < 2e-3,
        "overlap ratio {ratio}"
    );
}

/// (restitution of the first bounce, of the second) in in.wall_two_runs.
fn two_bounces(law: Option<&str>) -> (f64, f64) {
    let run = run_ok("in.wall_two_runs", law, &[]);
    let rows = thermo_rows(&run.log);
    // Rows: run 1 steps 0..3000, run 2 steps 3000..28000 (every 1000).
    let vz = |step: f64| {
        rows.iter()
            .rev()
            .find(|r| r[0] == step)
            .map(|r| r[1])
            .expect("thermo row")
    };
    let (v0, v1, v2) = (vz(0.0), vz(3000.0), vz(28000.0));
    assert!(
        v1 > 0.0 && v2 < 0.0,
        "bounced off floor and ceiling: {v0} {v1} {v2}"
    );
    (-v1 / v0, -v2 / v1)
}

#[test]
fn tsuji_restitution_survives_a_second_run_only_under_the_corrected_law() {
    // tests/physics_closed_form.rs: the 2021 polynomial gives e = 0.85338 for e_in = 0.8
    // in any Hertz contact (it depends on α alone), a wall included.
    let (e1, e2) = two_bounces(Some("corrected"));
    assert!(
        (e1 - 0.85338).abs() < 2e-4,
        "corrected first bounce e = {e1}"
    );
    assert!(
        (e2 - e1).abs() < 2e-4,
        "corrected second bounce e = {e2} vs {e1}"
    );
    let (l1, l2) = two_bounces(None);
    assert!((l1 - 0.85338).abs() < 2e-4, "2021 first bounce e = {l1}");
    // α(α(0.8)) = 0.9036: the second bounce loses most of its speed.
    assert!(l2 < 0.3, "2021 second bounce e = {l2}");
}

#[test]
fn the_log_names_the_corrected_law_and_bad_values_are_refused() {
    let r = run_ok(
        "in.wall_impact",
        Some("corrected"),
        &[("steps", "10"), ("every", "10")],
    );
    assert!(
        r.log.contains("corrected wall law (-wall-law corrected)"),
        "{}",
        r.log
    );
    let r = run_ok("in.wall_impact", None, &[("steps", "10"), ("every", "10")]);
    assert!(!r.log.contains("corrected wall law"));
    // A command-line setting: `clear` does not reset it.
    let dir = tempfile::tempdir().expect("temp dir");
    let wrapper = dir.path().join("in.clear");
    std::fs::write(
        &wrapper,
        format!("clear\ninclude {}\n", deck("in.wall_impact").display()),
    )
    .expect("write deck");
    let out = Command::new(EXE)
        .args(["-wall-law", "corrected", "-var", "steps", "10", "-in"])
        .arg(&wrapper)
        .args(["-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .output()
        .expect("run");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = std::fs::read_to_string(dir.path().join("log.lammps")).unwrap_or_default();
    assert!(log.contains("corrected wall law"), "{log}");
    let bad = Command::new(EXE)
        .args(["-wall-law", "2022", "-in", "none", "-log", "none"])
        .output()
        .expect("run");
    assert_eq!(bad.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&bad.stderr);
    assert!(msg.contains("-wall-law 2022"), "{msg}");
    let verify = Command::new(EXE)
        .args(["verify", "-wall-law", "corrected", "-in"])
        .arg(deck("in.wall_impact"))
        .output()
        .expect("run");
    assert_eq!(verify.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&verify.stderr).contains("no lmp counterpart"));
}

/// lmp-rs's final line `ours` is one that Debian's lmp writes for `deck` and `vars`.
/// LAMMPS 2021 is not deterministic on every model: with dmt + rolling sds + twisting
/// marshall, 5 of 40 runs of in.wall_impact_pair (same binary, same input,
/// OMP_NUM_THREADS=1) ended elsewhere (x = -6.89e-5 instead of 3.30e-4), so when `first`
/// differs lmp runs again, up to 10 times, before the test fails (a miss rate of 0.125^10).
fn assert_lmp_gives(ours: &str, first: String, deck: &str, vars: &[(&str, &str)], model: &str) {
    let mut seen = vec![first];
    while !seen.iter().any(|l| l == ours) && seen.len() < 10 {
        seen.push(lmp_final_line(deck, vars));
    }
    assert!(
        seen.iter().any(|l| l == ours),
        "{model} ({deck}): lmp-rs gave\n{ours}\nlmp gave, in {} runs:\n{}",
        seen.len(),
        seen.join("\n")
    );
}

/// Run `deck` in Debian's `lmp` with -var pairs; the final state of atom 1 as text (NaN
/// printed as nan/-nan).
fn lmp_final_line(deck_name: &str, vars: &[(&str, &str)]) -> String {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut cmd = Command::new(crate::support::LMP);
    cmd.arg("-in").arg(deck(deck_name));
    for (k, v) in vars {
        cmd.args(["-var", k, v]);
    }
    let out = cmd
        .args(["-log", "none", "-screen", "none"])
        .current_dir(dir.path())
        .env("OMP_NUM_THREADS", "1")
        .output()
        .expect("run lmp (apt-get install lammps)");
    assert!(out.status.success(), "lmp failed on {deck_name} {vars:?}");
    let dump = std::fs::read_to_string(dir.path().join("dump.impact")).unwrap_or_default();
    dump.lines().last().unwrap_or_default().to_string()
}

fn lmp_rs_final_line(r: &Run) -> String {
    r.dump.lines().last().unwrap_or_default().to_string()
}

#[test]
fn default_law_and_the_pair_equivalent_match_lmp_bit_for_bit() {
    for (model, wall) in MODELS {
        let v = vars(model, wall, "5e-7", "5000");
        let lmp_wall = lmp_final_line("in.wall_impact", &v);
        if model.starts_with("jkr") {
            // The same blow-up as lmp-rs's "Non-finite" error above.
            assert!(lmp_wall.contains("nan"), "{model}: lmp gave {lmp_wall}");
        } else {
            let ours = run_ok("in.wall_impact", None, &v);
            assert_lmp_gives(
                &lmp_rs_final_line(&ours),
                lmp_wall,
                "in.wall_impact",
                &v,
                model,
            );
        }
        let ours = run_ok("in.wall_impact_pair", None, &v);
        let first = lmp_final_line("in.wall_impact_pair", &v);
        assert_lmp_gives(
            &lmp_rs_final_line(&ours),
            first,
            "in.wall_impact_pair",
            &v,
            model,
        );
    }
}

#[test]
fn emit_refuses_a_corrected_wall_and_writes_the_2021_one() {
    let dir = tempfile::tempdir().expect("temp dir");
    let emit = |law: Option<&str>| {
        let mut cmd = Command::new(EXE);
        cmd.arg("emit").arg("-in").arg(deck("in.wall_impact"));
        if let Some(l) = law {
            cmd.args(["-wall-law", l]);
        }
        cmd.arg("-o")
            .arg(dir.path().join("out"))
            .output()
            .expect("run emit")
    };
    let refused = emit(Some("corrected"));
    assert_eq!(refused.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&refused.stderr);
    assert!(
        msg.contains("no equivalent there") && msg.contains("in.wall_impact:"),
        "{msg}"
    );
    let written = emit(None);
    assert!(
        written.status.success(),
        "{}",
        String::from_utf8_lossy(&written.stderr)
    );
    let deck = std::fs::read_to_string(dir.path().join("out/in.lammps")).expect("emitted deck");
    assert!(
        deck.contains("wall/gran granular hertz/material 1e7 0.8 0.3"),
        "{deck}"
    );
}
