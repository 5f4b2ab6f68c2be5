//! lmp-rs against the goldens made by Debian's LIGGGHTS-PUBLIC 3.8.0 (golden/liggghts_*/,
//! written by tools/make-golden, which records the liggghts version and command line in
//! meta.json).
//!
//! Each case re-runs the recorded deck with lmp-rs in a scratch directory. Every dump
//! value (x, v, ω, f, τ of every atom in every frame, printed with %.17g) must be
//! **bit-identical** to LIGGGHTS's. Every thermo column of every row must agree to a
//! relative 1e-12: LIGGGHTS sums the kinetic energy in another order than LAMMPS 2021
//! (whose summation lmp-rs's thermo reproduces), which moves KinEng by ~1e-16.
//! LIGGGHTS prints `c_ID` columns without the `c_` prefix, so columns are matched by
//! position after checking the names agree up to that prefix.

mod common;

use common::{read, Case};
use lmp_rs::verify::{dump, log};

fn cases() -> Vec<Case> {
    common::cases("liggghts", Some(("log.liggghts", "log.lmp-rs")))
}

/// Compare one case; returns (dump values compared, thermo values compared) or a report.
fn compare(case: &Case) -> Result<(usize, usize), String> {
    let tmp = common::run_lmp_rs(case)?;
    let mut ndump = 0;
    let mut nthermo = 0;
    for entry in std::fs::read_dir(&case.dir)
        .map_err(|e| e.to_string())?
        .flatten()
    {
        let fname = entry.file_name().to_string_lossy().into_owned();
        if fname == "log.liggghts" {
            let gold = log::thermo_blocks(&read(&entry.path())?);
            let ours = log::thermo_blocks(&read(&tmp.path().join("log.lmp-rs"))?);
            if gold.is_empty() || gold.len() != ours.len() {
                return Err(format!(
                    "thermo blocks: golden {} ours {}",
                    gold.len(),
                    ours.len()
                ));
            }
            for (g, o) in gold.iter().zip(&ours) {
                if g.columns.len() != o.columns.len() {
                    return Err(format!("thermo columns {:?} vs {:?}", g.columns, o.columns));
                }
                for (gc, oc) in g.columns.iter().zip(&o.columns) {
                    if gc != oc && oc.strip_prefix("c_") != Some(gc.as_str()) {
                        return Err(format!("thermo column {gc} vs {oc}"));
                    }
                }
                if g.rows.len() != o.rows.len() {
                    return Err(format!("thermo rows {} vs {}", g.rows.len(), o.rows.len()));
                }
                for (gr, or) in g.rows.iter().zip(&o.rows) {
                    for (c, (a, b)) in gr.iter().zip(or).enumerate() {
                        let rel = (a - b).abs() / a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
                        if !(a == b || rel <= 1e-12) {
                            return Err(format!(
                                "thermo {} at step {}: liggghts {a:e}, lmp-rs {b:e} (rel {rel:e})",
                                g.columns[c], gr[0]
                            ));
                        }
                        nthermo += 1;
                    }
                }
            }
        } else if fname.starts_with("dump.") {
            let gold = dump::frames(&read(&entry.path())?).map_err(|e| format!("{fname}: {e}"))?;
            let ours = dump::frames(&read(&tmp.path().join(&fname))?)
                .map_err(|e| format!("{fname}: {e}"))?;
            if gold.len() != ours.len() || gold.is_empty() {
                return Err(format!("{fname}: {} frames vs {}", gold.len(), ours.len()));
            }
            for (g, o) in gold.iter().zip(&ours) {
                if g.timestep != o.timestep
                    || g.columns != o.columns
                    || g.rows.len() != o.rows.len()
                {
                    return Err(format!(
                        "{fname}: frame layout differs at step {}",
                        g.timestep
                    ));
                }
                for (gr, or) in g.rows.iter().zip(&o.rows) {
                    for (c, (a, b)) in gr.iter().zip(or).enumerate() {
                        if a.to_bits() != b.to_bits() {
                            return Err(format!(
                                "{fname}: step {} atom {} {}: liggghts {a:e}, lmp-rs {b:e}",
                                g.timestep, gr[0], g.columns[c]
                            ));
                        }
                        ndump += 1;
                    }
                }
            }
        }
    }
    Ok((ndump, nthermo))
}

fn run(filter: impl Fn(&str) -> bool) {
    let all = cases();
    let mut ran = 0;
    let mut failures = Vec::new();
    for c in all.iter().filter(|c| filter(&c.name)) {
        ran += 1;
        match compare(c) {
            Ok((d, t)) => {
                assert!(d > 0, "{}: no dump values compared", c.name);
                eprintln!(
                    "{}: {d} dump values bit-identical, {t} thermo values",
                    c.name
                );
            }
            Err(e) => failures.push(format!("{} FAILED: {e}", c.name)),
        }
    }
    assert!(ran > 0, "no liggghts golden matched");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn liggghts_collisions_bit_identical() {
    run(|n| n.starts_with("liggghts_collide"));
}

#[test]
fn liggghts_pack_bit_identical() {
    run(|n| n.starts_with("liggghts_pack"));
}

#[test]
fn liggghts_walls_bit_identical() {
    run(|n| n.starts_with("liggghts_wall"));
}

#[test]
fn liggghts_shear_survives_separation_until_rebuild() {
    run(|n| n == "liggghts_rebounce");
}

#[test]
fn liggghts_rolling_friction_bit_identical() {
    run(|n| {
        n.starts_with("liggghts_silo_cdt")
            || n.starts_with("liggghts_silo_epsd")
            || n == "liggghts_silo_sjkr_reduce"
    });
}

#[test]
fn liggghts_cohesion_bit_identical() {
    run(|n| n.starts_with("liggghts_silo_sjkr") || n == "liggghts_silo_epsd_nohist");
}

#[test]
fn liggghts_cylinder_walls_bit_identical() {
    run(|n| {
        matches!(
            n,
            "liggghts_silo_hertz" | "liggghts_silo_xcyl" | "liggghts_silo_ycyl"
        )
    });
}

/// Every LIGGGHTS golden file is byte for byte what tools/make-golden recorded from
/// `liggghts` (its sha256 is in meta.json).
#[test]
fn golden_files_are_the_recorded_liggghts_outputs() {
    assert!(common::check_recorded_outputs(&cases(), "log.liggghts") > 0);
}
