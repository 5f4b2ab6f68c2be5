//! `lmp-rs plot --accuracy` on a synthetic runs directory whose yield points are known by
//! construction: the per-series references, relative errors, CSV, summary and PNG.

use crate::support::golden as common;

use lmp_rs::plot::paper::accuracy::{parse_index, reference_of, relative_errors};
use lmp_rs::plot::plot_main;
use std::fmt::Write as _;
use std::path::Path;

/// RUNS/NAME/log.lammps: sigma_xy (Pa) rising linearly to `peak` at gamma 2e-3, then
/// dropping to ~80 % and oscillating below the peak; thermo rows every 1e-4 in gamma up
/// to 0.01.
fn write_log(runs: &Path, name: &str, peak: f64) {
    let shear: Vec<(u64, f64, f64)> = (0..=100u64)
        .map(|k| {
            let g = k as f64 * 1e-4;
            let s = if g <= 2e-3 + 1e-12 {
                peak * g / 2e-3
            } else {
                peak * (0.8 + 0.1 * (std::f64::consts::TAU * (g - 2e-3) / 3e-3).cos())
            };
            (1000 + 10 * k, s, g)
        })
        .collect();
    common::write_run_log(runs, name, "0 18 -1 -1 0 -0.001 6 \n", &shear, 1000);
}

const HEADER: &str = "dir\tknob\tvalue\tnx\tny\tmu\trate\tdt\tskin\tsteps\tcpu_s\twall_s\n";

#[test]
fn references_are_the_most_accurate_setting_of_each_series() {
    let mut idx = String::from(HEADER);
    // rate 0.05 is also the base of the dt, size and skin series
    for (dir, knob, value, nx, ny, rate, dt, skin) in [
        ("a", "rate", 0.05, 4, 2, 0.05, 8.9e-6, 2e-4),
        ("b", "rate", 0.001, 4, 2, 0.001, 8.9e-6, 2e-4),
        ("c", "rate", 1.0, 4, 2, 1.0, 8.9e-6, 2e-4),
        ("d", "dt", 2.225e-6, 4, 2, 0.05, 2.225e-6, 2e-4),
        ("a", "dt", 8.9e-6, 4, 2, 0.05, 8.9e-6, 2e-4),
        ("e", "size", 18.0, 4, 2, 0.05, 8.9e-6, 2e-4),
        ("f", "size", 45.0, 8, 4, 0.05, 8.9e-6, 2e-4),
        ("g", "skin", 5e-4, 4, 2, 0.05, 8.9e-6, 5e-4),
        ("a", "skin", 2e-4, 4, 2, 0.05, 8.9e-6, 2e-4),
    ] {
        let _ = writeln!(
            idx,
            "{dir}\t{knob}\t{value}\t{nx}\t{ny}\t0.1\t{rate}\t{dt}\t{skin}\t1000\t2.5\t3.0"
        );
    }
    let runs = parse_index(&idx, "accuracy.tsv").unwrap();
    assert_eq!(runs.len(), 9);
    assert_eq!(runs[5].atoms(), 18);
    assert_eq!(runs[6].atoms(), 51);
    assert_eq!(reference_of(&runs, "rate"), Some(1));
    assert_eq!(reference_of(&runs, "dt"), Some(3));
    assert_eq!(reference_of(&runs, "size"), Some(6));
    assert_eq!(reference_of(&runs, "skin"), Some(8), "the deck's skin");
    let y = |s: f64| Some((s, 2e-3));
    let yields = [
        y(1.1),
        y(1.0),
        y(2.0),
        y(1.0),
        y(1.1),
        y(1.0),
        y(1.0),
        None,
        y(1.1),
    ];
    let res = relative_errors(&runs, &yields);
    let e: Vec<Option<f64>> = res.iter().map(|r| r.rel_error).collect();
    assert!((e[0].unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(e[1], Some(0.0));
    assert!((e[2].unwrap() - 1.0).abs() < 1e-12);
    assert!((e[4].unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(e[7], None, "no yield point, no error");
    // malformed rows are errors with the line number
    let bad = format!("{HEADER}a\tspeed\t1\t4\t2\t0.1\t1\t1\t1\t1\t1\t1\n");
    let err = parse_index(&bad, "x.tsv").unwrap_err().to_string();
    assert!(err.contains("x.tsv:2") && err.contains("speed"), "{err}");
    assert!(parse_index(&format!("{HEADER}a\trate\t1\n"), "x.tsv").is_err());
}

#[test]
fn accuracy_writes_the_table_and_the_figure() {
    let runs = tempfile::tempdir().unwrap();
    let out = runs.path().join("out");
    let mut idx = String::from(HEADER);
    for (dir, knob, rate, peak, cpu) in [
        ("r1", "rate", 1.0, 1500.0, 1.0),
        ("r2", "rate", 0.05, 1420.0, 10.0),
        ("r3", "rate", 0.001, 1400.0, 100.0),
    ] {
        write_log(runs.path(), dir, peak);
        let _ = writeln!(
            idx,
            "{dir}\t{knob}\t{rate}\t4\t2\t0.1\t{rate}\t8.9e-6\t2e-4\t10000\t{cpu}\t{cpu}"
        );
    }
    std::fs::write(runs.path().join("accuracy.tsv"), idx).unwrap();
    let args = common::plot_args("--accuracy", runs.path(), &out);
    assert_eq!(plot_main(&args), 0);
    let rows = common::csv_rows(&out.join("accuracy.csv"));
    assert_eq!(rows.len(), 3);
    let num = |s: &str| s.parse::<f64>().unwrap();
    // sigma_Y / E = peak / 1e6 at gamma 2e-3; error against the slowest rate
    assert!((num(&rows[0][10]) - 1.5e-3).abs() < 1e-12, "{:?}", rows[0]);
    assert!((num(&rows[0][11]) - 2e-3).abs() < 1e-9, "{:?}", rows[0]);
    assert!((num(&rows[0][13]) - (1500.0 / 1400.0 - 1.0)).abs() < 1e-6);
    assert!((num(&rows[2][13])).abs() < 1e-12);
    assert_eq!(rows[0][12], "0.001", "reference value");
    // CPU ns per atom-step: 1 s / (10000 steps * 18 atoms)
    assert!((num(&rows[0][16]) - 5555.6).abs() < 0.1, "{:?}", rows[0]);
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(summary.contains("| rate | 0.001 |") && summary.contains("reference"));
    common::assert_png(&out.join("accuracy.png"));
    // a missing log is an error, not a panic
    std::fs::remove_file(runs.path().join("r2").join("log.lammps")).unwrap();
    assert_eq!(plot_main(&args), 2);
}
