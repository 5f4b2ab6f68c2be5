//! lmp-rs against the goldens made by Debian's LAMMPS (golden/<case>/, written by
//! tools/make-golden, which records the LAMMPS version and command line in meta.json).
//!
//! Each case re-runs the recorded command with lmp-rs in a scratch directory and
//! compares every thermo column of every run and every dump frame (atoms matched by id)
//! with the golden, to a relative 1e-6 of each value.

use crate::support::golden as common;

use common::{read, Case};
use lmp_rs::io::read_log;
use lmp_rs::verify::compare::{diff_dumps, diff_logs, Tolerance};

/// The recorded `lmp` commands with `lmp` replaced by lmp-rs and the deck path made
/// absolute (LIGGGHTS goldens: tests/liggghts_golden.rs).
fn cases() -> Vec<Case> {
    common::cases("lmp", None)
}

fn compare_case(case: &Case, tol: Tolerance) -> Result<String, String> {
    let tmp = common::run_lmp_rs(case)?;
    let mut report = String::new();
    let mut failed = false;
    for (fname, gold) in common::golden_files(case)? {
        let ours = tmp.path().join(&fname);
        let r = if fname == "log.lammps" {
            let mut a = read_log::thermo_blocks(&read(&ours)?);
            let b = read_log::thermo_blocks(&read(&gold)?);
            excuse_lammps_bugs(&case.name, &mut a, &b)?;
            diff_logs(&a, &b, tol, None)
        } else if fname.starts_with("dump.") {
            let a = common::read_frames(&ours, &fname)?;
            let b = common::read_frames(&gold, &fname)?;
            diff_dumps(&a, &b, tol, None)
        } else {
            continue;
        };
        failed |= !r.passed();
        report.push_str(&format!("-- {fname}\n{}", r.render()));
    }
    if failed {
        Err(report)
    } else {
        Ok(report)
    }
}

/// Values where LAMMPS 2021 is wrong and lmp-rs does not copy the bug: (case, run,
/// column, step, why). For each, lmp-rs's value must differ from the golden (so the entry
/// is still needed) and is then taken as the golden's for the comparison.
const LAMMPS_BUGS: &[(&str, usize, &str, f64, &str)] = &[(
    "compress2d_sort1000",
    1,
    "c_zbar",
    4000.0,
    "compute contact/atom reuses a list built before the second run's setup re-sorted the atoms (golden/README.md)",
)];

fn excuse_lammps_bugs(
    case: &str,
    ours: &mut [read_log::ThermoBlock],
    gold: &[read_log::ThermoBlock],
) -> Result<(), String> {
    for &(c, run, col, step, why) in LAMMPS_BUGS.iter().filter(|b| b.0 == case) {
        let (Some(a), Some(b)) = (ours.get_mut(run), gold.get(run)) else {
            return Err(format!("{c}: run {run} missing"));
        };
        let (Some(ka), Some(kb), Some(sa), Some(sb)) = (
            a.column(col),
            b.column(col),
            a.column("Step"),
            b.column("Step"),
        ) else {
            return Err(format!("{c}: column {col} or Step missing"));
        };
        let rb = b
            .rows
            .iter()
            .find(|r| r[sb] == step)
            .ok_or(format!("{c}: no step {step}"))?;
        let ra = a
            .rows
            .iter_mut()
            .find(|r| r[sa] == step)
            .ok_or(format!("{c}: no step {step}"))?;
        if ra[ka] == rb[kb] {
            return Err(format!(
                "{c}: {col} at step {step} now equals LAMMPS's; drop the entry ({why})"
            ));
        }
        eprintln!(
            "{c}: {col} at step {step}: lmp-rs {} vs LAMMPS {} ({why})",
            ra[ka], rb[kb]
        );
        ra[ka] = rb[kb];
    }
    Ok(())
}

fn run_cases(filter: impl Fn(&str) -> bool) {
    run_cases_to(filter, 1e-6)
}

/// [`run_cases`] with every value equal to the last bit.
fn run_cases_exact(filter: impl Fn(&str) -> bool) {
    run_cases_to(filter, 0.0)
}

fn run_cases_to(filter: impl Fn(&str) -> bool, rtol: f64) {
    let all = cases();
    assert!(!all.is_empty(), "no goldens found under golden/");
    let tol = Tolerance {
        rtol,
        atol: 0.0,
        column_scaled: false,
    };
    common::check_cases(&all, filter, "filter matched no golden case", |c| {
        compare_case(c, tol)
            .map(|_| format!("golden {}: ok", c.name))
            .map_err(|e| format!("golden {} FAILED\n{e}", c.name))
    });
}

#[test]
fn collisions_match_lammps() {
    run_cases(|n| n.starts_with("collide"));
}

#[test]
fn compressed_pack_matches_lammps() {
    run_cases(|n| n.starts_with("compress"));
}

#[test]
fn dislocation_scene_matches_lammps() {
    run_cases(|n| n.starts_with("dislocation") || n.starts_with("perfect"));
}

/// fix pour (branch pour): insertion, settling, two runs.
#[test]
fn pour_matches_lammps() {
    run_cases(|n| n.starts_with("pour"));
}

/// A 3-d pack settling onto a floor, each fix wall/gran style (tools/make-golden settle3d_*).
#[test]
fn settling_pack_each_wall_style_matches_lammps() {
    run_cases(|n| n.starts_with("settle3d"));
}

#[test]
fn region_walls_and_atom_edits_match_lammps() {
    // branch regions: wall/gran/region on moving and rotating regions, delete_atoms,
    // displace_atoms
    run_cases(|n| n.starts_with("region_"));
}

/// Issue #20: pair_style hybrid and hybrid/overlay over granular sub-styles (skip lists,
/// a mixed pair, two history layouts, one style twice, a pair none), velocity loop geom;
/// bit for bit.
#[test]
fn hybrid_pair_styles_match_lammps_bit_for_bit() {
    run_cases_exact(|n| n.starts_with("hybrid_"));
}

/// Issue #20: region cone as a granular wall (inside, outside, open faces 1-3, each
/// axis, lattice units) and as create_atoms's region; bit for bit.
#[test]
fn cone_regions_match_lammps_bit_for_bit() {
    run_cases_exact(|n| n.starts_with("region_cone"));
}

/// Issue #20: union and intersect regions with moving and rotating sub-regions as
/// walls (granregion.mixer's drum); bit for bit.
#[test]
fn compound_regions_with_moving_parts_match_lammps_bit_for_bit() {
    run_cases_exact(|n| n.starts_with("region_mixer"));
}

/// Issue #20: create_atoms random (box and region, 3-d and 2-d); bit for bit.
#[test]
fn create_atoms_random_matches_lammps_bit_for_bit() {
    run_cases_exact(|n| n.starts_with("create_random"));
}

/// Every golden file is byte for byte what tools/make-golden recorded from `lmp` (its
/// sha256 is in meta.json), so none has been edited by hand or lost from the repository.
#[test]
fn golden_files_are_the_recorded_lmp_outputs() {
    assert!(common::check_recorded_outputs(&cases(), "log.lammps") > 0);
}
