//! lmp-rs against the goldens made by Debian's LIGGGHTS-PUBLIC 3.8.0 (golden/liggghts_*/,
//! written by tools/make-golden, which records the liggghts version and command line in
//! meta.json).
//!
//! Each case re-runs the recorded deck with lmp-rs in a scratch directory. Every dump
//! value (x, v, ω, f, τ of every atom in every frame, printed with %.17g) must be
//! **bit-identical** to LIGGGHTS's, and so must every thermo value as printed (%.17g):
//! for a LIGGGHTS deck KinEng is LIGGGHTS's compute ke, summed in its order (LAMMPS
//! 2021's temperature-based KinEng differed from it by ~1e-16).
//! LIGGGHTS prints `c_ID` columns without the `c_` prefix, so columns are matched by
//! position after checking the names agree up to that prefix.

use crate::support::golden as common;

use common::{read, Case};
use lmp_rs::io::read_log;

fn cases() -> Vec<Case> {
    common::cases("liggghts", Some(("log.liggghts", "log.lmp-rs")))
}

/// Compare one case; returns (dump values compared, thermo values compared) or a report.
fn compare(case: &Case) -> Result<(usize, usize), String> {
    let tmp = common::run_lmp_rs(case)?;
    let mut ndump = 0;
    let mut nthermo = 0;
    for (fname, path) in common::golden_files(case)? {
        if fname == "log.liggghts" {
            let gold = read_log::thermo_blocks(&read(&path)?);
            let ours = read_log::thermo_blocks(&read(&tmp.path().join("log.lmp-rs"))?);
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
                        if a != b {
                            return Err(format!(
                                "thermo {} at step {}: liggghts {a:e}, lmp-rs {b:e} (rel {rel:e})",
                                g.columns[c], gr[0]
                            ));
                        }
                        nthermo += 1;
                    }
                }
            }
        } else if fname.ends_with(".vtk") {
            // VTK files (dump custom/vtk, dump mesh/vtk): byte for byte
            let ours =
                std::fs::read(tmp.path().join(&fname)).map_err(|e| format!("{fname}: {e}"))?;
            let gold = std::fs::read(&path).map_err(|e| format!("{fname}: {e}"))?;
            if ours != gold {
                return Err(format!("{fname}: not byte-identical"));
            }
        } else if fname.starts_with("dump.") {
            let gold = common::read_frames(&path, &fname)?;
            let ours = common::read_frames(&tmp.path().join(&fname), &fname)?;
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
    common::check_cases(&cases(), filter, "no liggghts golden matched", |c| {
        let (d, t) = compare(c).map_err(|e| format!("{} FAILED: {e}", c.name))?;
        assert!(d > 0, "{}: no dump values compared", c.name);
        Ok(format!(
            "{}: {d} dump values bit-identical, {t} thermo values",
            c.name
        ))
    });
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

/// `model hooke/hysteresis`: loading on k_n, unloading on k_2(δ_max), the k2max limit
/// past the plasticity depth and the adhesive branch, with deltaMax as contact history
/// (lammps_decks/liggghts/in.hysteresis).
#[test]
fn liggghts_hysteresis_bit_identical() {
    run(|n| n.starts_with("liggghts_hysteresis"));
}

/// `fix heat/gran`: every particle's temperature and heat flux and the total Σ c m T,
/// with overlap, projection and constant contact areas (lammps_decks/liggghts/in.heat).
#[test]
fn liggghts_heat_conduction_bit_identical() {
    run(|n| n.starts_with("liggghts_heat"));
}

/// `fix adapt ... atom diameter`: sizes, masses and the motion of growing particles,
/// with LIGGGHTS's radius-aware neighbour check (lammps_decks/liggghts/in.adapt).
#[test]
fn liggghts_adapt_diameter_bit_identical() {
    run(|n| n.starts_with("liggghts_adapt"));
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

/// Triangle-mesh walls (fix mesh/surface + fix wall/gran ... mesh): 300 spheres settling
/// on a flat 32-triangle floor and on a faceted valley, ASCII and binary STL, moved,
/// scaled and rotated, hertz and hooke, history and no_history.
#[test]
fn liggghts_mesh_walls_bit_identical() {
    run(|n| {
        n.starts_with("liggghts_mesh")
            && !n.starts_with("liggghts_mesh_move")
            && !n.starts_with("liggghts_mesh_stress")
            && n != "liggghts_mesh_surface_vel"
    });
}

/// Moving meshes (fix move/mesh: linear, linear/variable, wiggle, rotate,
/// rotate/variable, riggle; two superposed; unfixed and replaced): the floor's node
/// velocities drag the spheres through the wall contact
/// (lammps_decks/liggghts/in.mesh_move).
#[test]
fn liggghts_moving_mesh_bit_identical() {
    run(|n| n.starts_with("liggghts_mesh_move"));
}

/// `fix mesh/surface ... surface_vel` (a conveyor): the floor stays, its surface
/// velocity drags the spheres.
#[test]
fn liggghts_mesh_surface_vel_bit_identical() {
    run(|n| n == "liggghts_mesh_surface_vel");
}

/// fix mesh/surface/stress: the force and torque on the floor (f_cad[1..6]) and its
/// reference point (f_cad[7..9], which moves with a moving mesh) as thermo columns,
/// every value bit-identical.
#[test]
fn liggghts_mesh_stress_bit_identical() {
    run(|n| n.starts_with("liggghts_mesh_stress"));
}

/// Shrink-wrapped boxes (boundary m m m) that LIGGGHTS enlarges to the nodes of its
/// meshes: a floor reaching past the box and below it, an insertion face
/// (lammps_decks/liggghts/in.mesh_shrink; the box volume is a thermo column).
#[test]
fn liggghts_mesh_shrink_wrapped_bit_identical() {
    run(|n| n.starts_with("liggghts_mesh_shrink"));
}

/// Every LIGGGHTS golden file is byte for byte what tools/make-golden recorded from
/// `liggghts` (its sha256 is in meta.json).
#[test]
fn golden_files_are_the_recorded_liggghts_outputs() {
    assert!(common::check_recorded_outputs(&cases(), "log.liggghts") > 0);
}

/// A run's part of a LIGGGHTS-layout log (from "Setting up run at" on) with what differs
/// between two identical runs masked: dates, memory, loop time, the section timings
/// (which lmp-rs does not print), and each thermo number (compared numerically above).
/// lmp-rs's own line saying how many threads a run uses is left out.
fn run_layout(log: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_table = false;
    let mut started = false;
    for line in log.lines() {
        if line.starts_with("Setting up run at ") {
            started = true;
            out.push("Setting up run at DATE".into());
            continue;
        }
        if !started || line.contains(" time (%) = ") || line.starts_with("lmp-rs: this run uses ") {
            continue;
        }
        if line.starts_with("Memory usage per processor = ") {
            out.push("Memory usage per processor = M Mbytes".into());
            in_table = true;
            out.push(String::new()); // the header follows: keep it as is
            continue;
        }
        if let Some(rest) = line.strip_prefix("Loop time of ") {
            in_table = false;
            let (_, tail) = rest.split_once(" on ").unwrap_or(("", rest));
            let (head, _) = tail.split_once(", finish time ").unwrap_or((tail, ""));
            out.push(format!("Loop time of T on {head}, finish time DATE"));
            continue;
        }
        if in_table && out.last().is_some_and(|l| l.is_empty()) {
            *out.last_mut().unwrap() = line.to_string(); // the header line
            continue;
        }
        if in_table {
            let masked: String = line
                .split(' ')
                .map(|t| if t.is_empty() { "" } else { "N" })
                .collect::<Vec<_>>()
                .join(" ");
            out.push(masked);
            continue;
        }
        // lmp-rs counts ghosts by LAMMPS 2021's rule; LIGGGHTS images fewer atoms on
        // periodic decks (liggghts_pack_hertz: 226, lmp-rs 232), so the count is masked
        if line.starts_with("Nghost:") {
            out.push("Nghost: N".into());
            continue;
        }
        out.push(line.to_string());
    }
    // the blank line that opened the timing lines LIGGGHTS prints and lmp-rs does not
    let mut dedup: Vec<String> = Vec::new();
    for l in out {
        if l.is_empty() && dedup.len() >= 2 && dedup[dedup.len() - 1].is_empty() {
            let before = &dedup[dedup.len() - 2];
            if before.starts_with("Loop time of") {
                continue;
            }
        }
        dedup.push(l);
    }
    dedup
}

/// lmp-rs prints LIGGGHTS's log layout for LIGGGHTS decks: every line of every run's
/// part of the log (setup lines, thermo header, row layout, Loop time line, statistics)
/// is LIGGGHTS's, up to timings, dates and memory.
#[test]
fn liggghts_log_layout_matches() {
    let all = cases();
    assert!(!all.is_empty());
    for c in &all {
        let tmp = common::run_lmp_rs(c).unwrap_or_else(|e| panic!("{}: {e}", c.name));
        let gold = run_layout(&read(&c.dir.join("log.liggghts")).unwrap());
        let ours = run_layout(&read(&tmp.path().join("log.lmp-rs")).unwrap());
        assert!(gold.len() > 10, "{}: no run in the golden log", c.name);
        assert_eq!(ours, gold, "{}: log layout differs", c.name);
    }
}

#[test]
fn liggghts_2d_bit_identical() {
    run(|n| n.starts_with("liggghts_pack2d"));
}

/// LIGGGHTS's own insertion: fix particletemplate/sphere, particledistribution/discrete,
/// insert/pack and insert/rate/region draw the same spheres at the same places
/// (lammps_decks/liggghts/in.insert_pack, in.insert_rate; the cases are listed in
/// tools/make-golden).
#[test]
fn liggghts_insertion_bit_identical() {
    run(|n| n.starts_with("liggghts_insert_"));
}

/// fix insert/stream through a planar face (fix mesh/surface and mesh/surface/planar):
/// the face's and the insert's draws, the stream carried along the extrusion until each
/// sphere's release step (lammps_decks/liggghts/in.insert_stream; extrude_length,
/// insert_every + duration, overlapcheck no, mass/massrate with parallel yes, a tilted
/// velocity).
#[test]
fn liggghts_insert_stream_bit_identical() {
    run(|n| n.starts_with("liggghts_stream"));
}

/// The insertion's log lines (the start line of the run setup, each step's "inserted"
/// pair of lines, the distribution's warning) and fix check/timestep/gran's warnings are
/// LIGGGHTS's, in the same place among the thermo rows.
#[test]
fn liggghts_insertion_log_lines_match() {
    let keep = |text: &str| -> Vec<String> {
        text.lines()
            .filter(|l| {
                l.starts_with("INFO: Particle insertion")
                    || l.starts_with(" - a total of")
                    || l.starts_with("      ")
                    || l.starts_with("WARNING: Particle insertion")
                    || l.starts_with("WARNING: particledistribution")
                    || l.starts_with("WARNING: time")
                    || l.starts_with("Memory usage")
                    || l.trim_start().starts_with("Step")
                    || l.split_whitespace()
                        .next()
                        .is_some_and(|w| w.parse::<i64>().is_ok())
            })
            .map(|l| {
                // thermo rows: the step and atom count only (values are checked above)
                let w: Vec<&str> = l.split_whitespace().collect();
                match w.first().map(|s| s.parse::<i64>()) {
                    Some(Ok(_)) if w.len() > 1 => format!("{} {}", w[0], w[1]),
                    _ if l.starts_with("Memory usage") => "Memory usage".into(),
                    _ => l.trim_end().to_string(),
                }
            })
            .collect()
    };
    common::check_cases(
        &cases(),
        |n| n.starts_with("liggghts_insert_") || n.starts_with("liggghts_stream"),
        "no liggghts insertion golden",
        |c| {
            let tmp = common::run_lmp_rs(c)?;
            let gold = keep(&read(&c.dir.join("log.liggghts"))?);
            let ours = keep(&read(&tmp.path().join("log.lmp-rs"))?);
            if gold.iter().filter(|l| l.starts_with("INFO")).count() < 2 {
                return Err(format!("{}: golden has no insertion lines", c.name));
            }
            if gold != ours {
                let k = gold.iter().zip(&ours).take_while(|(a, b)| a == b).count();
                return Err(format!(
                    "{}: log differs at kept line {k}: liggghts {:?}, lmp-rs {:?}",
                    c.name,
                    gold.get(k),
                    ours.get(k)
                ));
            }
            Ok(format!(
                "{}: {} insertion/thermo lines as liggghts",
                c.name,
                gold.len()
            ))
        },
    );
}
