//! fix wall/gran and wall/gran/region under LAMMPS 22 Jul 2025 (issue #16): `lmp-rs -lammps
//! 2025` against the 2025 binary, live, bit for bit (every thermo value to the last bit,
//! every dump byte for byte), on lammps_decks/physics/wall_2025/in.walls (27 spheres
//! bouncing, sliding and spinning in a closed container of walls) and in.touch (a sphere
//! exactly touching a floor). The classic keywords are the sub-models of the one contact
//! law in 2025 (golden/lammps-2025/README.md §2), so these runs also show that the 2021
//! arithmetic no longer fits: lmp-rs's 2021 semantics part from the 2025 binary.

use crate::support::live_deck::{
    compare, repo_file, run_lmp, run_lmp_2025, run_lmp_2025_any, run_rs, run_rs_2025, Outcome,
    EXACT,
};

const WALLS: &str = "lammps_decks/physics/wall_2025/in.walls";
const TOUCH: &str = "lammps_decks/physics/wall_2025/in.touch";

/// The classic wall keywords (hooke with and without tangential damping).
const CLASSIC: &[&str] = &[
    "hooke 2000.0 NULL 50.0 NULL 0.5 1",
    "hooke 2000.0 NULL 50.0 NULL 0.5 0",
    "hooke/history 2000.0 NULL 50.0 NULL 0.5 1",
    "hertz/history 2000.0 NULL 50.0 NULL 0.5 1",
];

const GEOMETRIES: &[&str] = &[
    "planes",
    "zcylinder",
    "region_block",
    "region_cylinder",
    "region_sphere",
];

/// `granular` walls with rolling and twisting resistance.
const GRANULAR: &[&str] = &[
    "granular hertz/material 1e5 0.6 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji \
     rolling sds 500 20 0.1 twisting marshall",
    "granular hooke 2000 30 tangential linear_history 600 0.5 0.4 rolling sds 500 20 0.1 \
     twisting marshall",
    "granular hertz 2000 30 tangential mindlin 600 0.5 0.4 rolling sds 500 20 0.1 \
     twisting sds 200 10 0.2",
    // JKR: E* as mixed, 2π itself, the 2025 pull-off reach (README §1.17)
    "granular jkr 1e4 0.5 0.3 20 damping viscoelastic tangential mindlin NULL 1.0 0.5",
    "granular jkr 1e5 0.5 0.3 0.5 damping mass_velocity tangential linear_history 600 0.5 \
     0.4 rolling sds 500 20 0.1 twisting marshall",
];

/// Thermo and dumps equal as numbers (the shared comparison) and the dumps equal as text.
fn same(reference: &Outcome, rs: &Outcome) -> Result<(), String> {
    compare(reference, rs, EXACT)?;
    for ((na, ta), (_, tb)) in rs.dumps.iter().zip(&reference.dumps) {
        if ta != tb {
            return Err(format!("{na}: not byte for byte"));
        }
    }
    Ok(())
}

/// Run `deck` with `vars` under the 2025 binary and lmp-rs -lammps 2025.
fn against_2025(deck: &str, vars: &[(&str, &str)]) -> Result<(Outcome, Outcome), String> {
    let files = [repo_file(deck)];
    let name = &files[0].0;
    let lmp = run_lmp_2025(&files, name, vars);
    let rs = run_rs_2025(&files, name, vars);
    same(&lmp, &rs).map_err(|e| format!("{deck} {vars:?}:\n{e}"))?;
    Ok((lmp, rs))
}

/// Every case reproduced; the report names each one that is not.
fn all_reproduced(cases: &[Vec<(&str, &str)>]) {
    let failures: Vec<String> = cases
        .iter()
        .filter_map(|v| against_2025(WALLS, v).err())
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases differ from LAMMPS 2025:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

#[test]
fn classic_walls_reproduce_lammps_2025() {
    let mut cases = Vec::new();
    for model in CLASSIC {
        for wall in GEOMETRIES {
            cases.push(vec![("model", *model), ("wall", *wall)]);
        }
    }
    all_reproduced(&cases);
}

#[test]
fn moving_classic_walls_reproduce_lammps_2025() {
    let mut cases = Vec::new();
    for model in [
        "hooke 2000.0 NULL 50.0 NULL 0.5 1",
        "hooke/history 2000.0 NULL 50.0 NULL 0.5 1",
        "hertz/history 2000.0 NULL 50.0 NULL 0.5 1 limit_damping",
    ] {
        for wall in ["planes", "zcylinder"] {
            for motion in ["wiggle", "shear"] {
                cases.push(vec![("model", model), ("wall", wall), ("motion", motion)]);
            }
        }
    }
    all_reproduced(&cases);
}

#[test]
fn granular_walls_with_rolling_and_twisting_reproduce_lammps_2025() {
    let mut cases = Vec::new();
    for model in GRANULAR {
        for wall in ["planes", "zcylinder", "region_block", "region_sphere"] {
            cases.push(vec![("model", *model), ("wall", wall)]);
        }
    }
    all_reproduced(&cases);
}

/// The pair styles under 2025 beside a hertz/history wall: the classic gran/* styles
/// (unchanged in 2025, README §3) and pair granular sub-models (README §1).
#[test]
fn pair_styles_beside_walls_reproduce_lammps_2025() {
    let wall = "hertz/history 2000.0 NULL 50.0 NULL 0.5 1";
    let pairs = [
        ("gran/hooke 2000.0 NULL 50.0 NULL 0.5 1", "* *"),
        ("gran/hooke/history 2000.0 NULL 50.0 NULL 0.5 1", "* *"),
        ("gran/hertz/history 2000.0 NULL 50.0 NULL 0.5 1", "* *"),
        (
            "granular",
            "* * hooke 2000 30 tangential linear_nohistory 0.5 0.4",
        ),
        (
            "granular",
            "* * hertz/material 1e5 0.6 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji \
             rolling sds 500 20 0.1 twisting marshall",
        ),
        (
            "granular",
            "* * hooke 2000 30 tangential linear_history 600 0.5 0.4 rolling sds 500 20 0.1 \
             twisting sds 200 10 0.2",
        ),
        (
            "granular",
            "* * hertz 2000 0.5 damping velocity tangential mindlin/force 600 0.5 0.4 \
             limit_damping",
        ),
        (
            "granular",
            "* * hertz 2000 0.5 damping mass_velocity tangential mindlin_rescale/force 600 \
             0.5 0.4",
        ),
        // DMT's friction limit with its own surface energy (README §1.15)
        (
            "granular",
            "* * dmt 1e5 0.5 0.3 0.05 damping viscoelastic tangential mindlin_rescale NULL \
             1.0 0.5",
        ),
        (
            "granular",
            "* * dmt 1e5 0.5 0.3 0.05 damping velocity tangential linear_history 600 0.5 0.4 \
             rolling sds 500 20 0.1 twisting marshall",
        ),
        // JKR with strong adhesion: contacts held beyond touching (README §1.17)
        (
            "granular",
            "* * jkr 1e4 0.5 0.3 20 damping viscoelastic tangential mindlin NULL 1.0 0.5",
        ),
        (
            "granular",
            "* * jkr 1e5 0.5 0.3 0.5 damping mass_velocity tangential linear_history 600 0.5 \
             0.4 rolling sds 500 20 0.1 twisting marshall",
        ),
    ];
    let cases: Vec<Vec<(&str, &str)>> = pairs
        .iter()
        .map(|(p, c)| vec![("model", wall), ("pair", *p), ("coeff", *c)])
        .collect();
    all_reproduced(&cases);
}

/// The classic wall changed between the releases: the 2025 binary's run is not the 2021
/// one (which lmp-rs and Debian's lmp agree on), so the cases above can tell them apart.
#[test]
fn classic_walls_part_between_2021_and_2025() {
    let files = [repo_file(WALLS)];
    for model in CLASSIC {
        let v = [("model", *model), ("wall", "planes")];
        let (lmp25, _) = against_2025(WALLS, &v).unwrap_or_else(|e| panic!("{e}"));
        let lmp21 = run_lmp(&files, "in.walls", &v);
        let rs21 = run_rs(&files, "in.walls", &v);
        same(&lmp21, &rs21).unwrap_or_else(|e| panic!("2021, {model}:\n{e}"));
        assert!(
            same(&lmp25, &rs21).is_err(),
            "{model}: LAMMPS 2025 ran the 2021 wall law"
        );
    }
}

/// A sphere exactly touching a floor (rsq = R²) at setup: a contact in 2021, none in
/// 2025 (README §2.5); a region surface is touched in neither. Hooke walls only: at zero
/// overlap a Hertz wall's force is 0 either way.
#[test]
fn exact_touch_is_a_contact_only_in_2021() {
    let files = [repo_file(TOUCH)];
    let fz = |o: &Outcome| -> f64 {
        let text = &o.dumps.first().expect("dump.t").1;
        let frames = crate::support::frames(text);
        let row = &frames[0].rows[0];
        assert_eq!(row[0], 1.0, "atom 1 first");
        row[9]
    };
    for model in &CLASSIC[..3] {
        for wall in ["plane", "region"] {
            let v = [("model", *model), ("wall", wall)];
            let (lmp25, _) = against_2025(TOUCH, &v).unwrap_or_else(|e| panic!("{e}"));
            let lmp21 = run_lmp(&files, "in.touch", &v);
            let rs21 = run_rs(&files, "in.touch", &v);
            same(&lmp21, &rs21).unwrap_or_else(|e| panic!("2021, {model} {wall}:\n{e}"));
            assert_eq!(fz(&lmp25), 0.0, "{model} {wall}: 2025 touches");
            if wall == "plane" {
                assert!(fz(&lmp21) > 0.0, "{model}: 2021 does not touch");
            } else {
                assert_eq!(fz(&lmp21), 0.0, "{model}: 2021 touches a region");
            }
        }
    }
}

/// LAMMPS 2025 refuses Tsuji damping with a cohesive normal model, in pair_coeff and in a
/// granular wall (README §1.16); lmp-rs -lammps 2025 refuses the same lines with the same
/// message and exit code 2, and 2021 (lmp and lmp-rs) accepts the pair deck.
#[test]
fn tsuji_with_cohesion_is_refused_as_in_2025() {
    let files = [repo_file(WALLS)];
    let pair = [
        ("pair", "granular"),
        (
            "coeff",
            "* * dmt 1e5 0.5 0.3 0.05 damping tsuji tangential mindlin NULL 1.0 0.5",
        ),
        ("steps", "200"),
    ];
    let wall = [
        (
            "model",
            "granular jkr 1e5 0.5 0.3 0.05 damping tsuji tangential mindlin NULL 1.0 0.5",
        ),
        ("steps", "200"),
    ];
    for (v, normal) in [(&pair[..], "dmt"), (&wall[..], "jkr")] {
        let message = format!("Cannot use tsuji model with a cohesive normal model, {normal}");
        let lmp = run_lmp_2025_any(&files, "in.walls", v);
        assert!(
            lmp.code != Some(0) && lmp.log.contains(&format!("ERROR: {message}")),
            "{v:?}: LAMMPS 2025 accepted it:\n{}",
            lmp.log
        );
        let rs = run_rs_2025(&files, "in.walls", v);
        assert_eq!(rs.code, Some(2), "{v:?}: {}", rs.stderr);
        assert!(rs.stderr.contains(&message), "{v:?}: {}", rs.stderr);
    }
    // 2021's DMT friction limit reads an unset variable (README), so its run is only
    // required to be accepted, not compared.
    let lmp21 = run_lmp(&files, "in.walls", &pair);
    assert!(lmp21.log.contains("Loop time"), "{}", lmp21.log);
    let rs21 = run_rs(&files, "in.walls", &pair);
    assert_eq!(rs21.code, Some(0), "lmp-rs 2021 refused: {}", rs21.stderr);
}

/// compute pair/local and contact/atom on a JKR pair pulled apart past touching: 2025's
/// `PairGranular::single` runs the force loop's contact test with the pair's touch flag, so
/// the contact's force is reported out to the pull-off reach. lmp-rs matches the 2025
/// binary byte for byte, and 2021's binary under 2021 (which reports a different force).
#[test]
fn pair_local_of_a_jkr_contact_beyond_touching_reproduces_both_releases() {
    const DECK: &str = "lammps_decks/physics/wall_2025/in.jkr_local";
    let (lmp25, _) = against_2025(DECK, &[]).unwrap_or_else(|e| panic!("{e}"));
    let files = [repo_file(DECK)];
    let lmp21 = run_lmp(&files, "in.jkr_local", &[]);
    let rs21 = run_rs(&files, "in.jkr_local", &[]);
    same(&lmp21, &rs21).unwrap_or_else(|e| panic!("2021:\n{e}"));
    let local = |o: &Outcome| {
        o.dumps
            .iter()
            .find(|(n, _)| n == "dump.local")
            .map(|(_, t)| t.clone())
            .expect("dump.local")
    };
    assert_ne!(
        local(&lmp25),
        local(&lmp21),
        "the releases agree: the test shows nothing"
    );
}
