//! `fix deform` on orthogonal boxes (issue #20), live against Debian's `lmp` and the
//! LAMMPS 2025 binary, bit for bit (every thermo value, every `%.17g` dump byte): a 2-D
//! granular pack (lammps_decks/physics/deform/in.deform2d, two consecutive runs) under
//! each box style (erate, trate, vel, final, delta, scale, wiggle, volume), remap x, v
//! and none, units lattice and every N steps; and a 3-D bidisperse pack (in.deform3d, runs with start and
//! stop) with gran/hooke/history and granular. The pack is compressed far enough that
//! contacts form, atoms cross the moving periodic faces and the lists are rebuilt for
//! the shrinking box. Refused and erroneous settings exit with code 2.

use crate::support::live_deck::{
    compare, repo_file, run_lmp, run_lmp_2025, run_lmp_any, run_rs, run_rs_2025, tail, Outcome,
    EXACT,
};

const D2: &str = "lammps_decks/physics/deform/in.deform2d";
const D3: &str = "lammps_decks/physics/deform/in.deform3d";

/// Thermo and dumps equal as numbers and the dumps equal as text.
fn same(reference: &Outcome, rs: &Outcome) -> Result<(), String> {
    compare(reference, rs, EXACT)?;
    if rs.dumps.is_empty() {
        return Err("no dump written".into());
    }
    for ((na, ta), (_, tb)) in rs.dumps.iter().zip(&reference.dumps) {
        if ta != tb {
            return Err(format!("{na}: not byte for byte"));
        }
    }
    Ok(())
}

fn check_2021(deck: &str, cases: &[&[(&str, &str)]]) {
    let files = [repo_file(deck)];
    let name = files[0].0.clone();
    let mut failures = Vec::new();
    for vars in cases {
        let lmp = run_lmp(&files, &name, vars);
        let rs = run_rs(&files, &name, vars);
        if let Err(e) = same(&lmp, &rs) {
            failures.push(format!("{vars:?}: {e}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn check_2025(deck: &str, cases: &[&[(&str, &str)]]) {
    let files = [repo_file(deck)];
    let name = files[0].0.clone();
    let mut failures = Vec::new();
    for vars in cases {
        let lmp = run_lmp_2025(&files, &name, vars);
        let rs = run_rs_2025(&files, &name, vars);
        if let Err(e) = same(&lmp, &rs) {
            failures.push(format!("{vars:?}: {e}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn deform_2d_styles_remap_x() {
    check_2021(
        D2,
        &[
            &[],
            &[("dx", "final 0.5 11.5"), ("dy", "final -0.3 12.0")],
            &[("dx", "delta 0.5 -0.5"), ("dy", "delta -0.3 0.2")],
            &[("dx", "scale 0.9"), ("dy", "scale 1.05")],
            &[("dx", "vel -1.0"), ("dy", "vel 0.5")],
            &[("dx", "trate -0.1"), ("dy", "trate 0.05")],
            &[
                ("dx", "final 0.5 11.5"),
                ("dy", "final -0.3 12.0"),
                ("units", "lattice"),
            ],
            &[("nev", "7")],
            &[("dx", "wiggle 0.8 0.7"), ("dy", "erate -0.05")],
            &[("dx", "erate -0.1"), ("dy", "volume")],
        ],
    );
}

#[test]
fn deform_2d_remap_v_and_none() {
    check_2021(
        D2,
        &[
            &[("rmp", "v")],
            &[("rmp", "none")],
            &[("rmp", "v"), ("dx", "trate -0.1"), ("dy", "trate 0.05")],
            &[("rmp", "v"), ("dx", "vel -1.0"), ("dy", "vel 0.5")],
            &[
                ("rmp", "v"),
                ("dx", "wiggle 0.8 0.7"),
                ("dy", "wiggle -0.5 1.3"),
            ],
        ],
    );
}

#[test]
fn deform_3d_pack() {
    check_2021(
        D3,
        &[
            &[],
            &[("rmp", "v")],
            &[("rmp", "none"), ("dx", "vel -0.5")],
            // volume from one dimension with the third fixed, and two from one
            &[("dz", "volume")],
            &[("dy", "volume"), ("dz", "volume"), ("rmp", "v")],
            &[
                ("pair", "granular"),
                (
                    "coeff",
                    "hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji",
                ),
            ],
        ],
    );
}

#[test]
fn deform_against_lammps_2025() {
    // volume dimensions have an edge rate in 2025 only (Semantics::deform_volume_rate)
    check_2025(
        D3,
        &[
            &[],
            &[("rmp", "v")],
            &[("dy", "volume"), ("dz", "volume")],
            &[("dy", "volume"), ("dz", "volume"), ("rmp", "v")],
            &[("dy", "trate 0.1"), ("dz", "volume"), ("rmp", "v")],
        ],
    );
    check_2025(
        D2,
        &[
            &[("rmp", "v"), ("dx", "trate -0.1"), ("dy", "scale 1.05")],
            &[("rmp", "v"), ("dx", "wiggle 0.8 0.7"), ("dy", "volume")],
        ],
    );
}

/// lmp-rs's exit code and first error line for the 2-D deck with `vars`.
fn rs_error(deck: &str, vars: &[(&str, &str)]) -> (Option<i32>, String) {
    let files = [repo_file(deck)];
    let rs = run_rs(&files, &files[0].0, vars);
    let first = rs.stderr.lines().next().unwrap_or("").to_string();
    (rs.code, first)
}

#[test]
fn deform_refusals_and_errors() {
    let (code, line) = rs_error(D2, &[("dx", "erate 0.1 xy erate 0.1")]);
    assert_eq!(code, Some(2), "{line}");
    assert!(
        line.contains("triclinic") && line.contains("not supported by lmp-rs yet"),
        "{line}"
    );
    let (code, line) = rs_error(D2, &[("dx", "variable v_a v_b")]);
    assert_eq!(code, Some(2), "{line}");
    assert!(line.contains("not supported by lmp-rs yet"), "{line}");
    // the same errors as lmp: a shrink-wrapped deformed dimension, a box shrunk below 0
    let text = repo_file(D2).1;
    let cases = [
        (
            text.replace("boundary p p p", "boundary s p p"),
            "Cannot use fix deform on a shrink-wrapped boundary",
        ),
        (
            text.replace("index \"erate -0.1\"", "index \"erate -2.0\""),
            "Final box dimension due to fix deform is < 0.0",
        ),
        (
            text.replace("index \"erate -0.1\"", "index volume"),
            "Fix deform volume setting is invalid",
        ),
    ];
    for (deck, msg) in cases {
        let files = [("in.bad".to_string(), deck)];
        let lmp = run_lmp_any(&files, "in.bad");
        assert!(
            lmp.log.contains(&format!("ERROR: {msg}")),
            "{}",
            tail(&lmp.log)
        );
        let rs = run_rs(&files, "in.bad", &[]);
        assert_eq!(rs.code, Some(2), "{}", rs.stderr);
        assert!(
            rs.stderr.contains(&format!("error: {msg}")),
            "{}",
            rs.stderr
        );
    }
}

/// Modify::end_of_step runs the fixes in their order: a fix ave/time of the box length
/// defined before fix deform samples the box before the step's change, one defined after
/// it the changed box.
#[test]
fn deform_between_observing_fixes() {
    let text = repo_file(D2).1;
    let observe = "variable lxv equal lx\nfix av all ave/time 1 1 1 v_lxv\n";
    let thermo = "thermo_style custom step atoms ke vol press lx ly xlo xhi";
    let before = text.replace("fix 3 all deform", &format!("{observe}fix 3 all deform"));
    let after = text.replace(thermo, &format!("{observe}{thermo}"));
    let mut failures = Vec::new();
    for deck in [before, after] {
        let deck = deck.replace(thermo, "thermo_style custom step lx f_av");
        assert!(deck.contains("f_av") && deck.contains("ave/time"));
        let files = [("in.av".to_string(), deck)];
        let lmp = run_lmp(&files, "in.av", &[]);
        let rs = run_rs(&files, "in.av", &[]);
        if let Err(e) = same(&lmp, &rs) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
