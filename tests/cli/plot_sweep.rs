//! `lmp-rs plot --sweep` end to end on a synthetic runs directory whose yield points,
//! fit and Orowan period are known by construction.

use crate::support::golden as common;

use lmp_rs::plot::plot_main;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const DT: f64 = 8.9e-6;
const RATE: f64 = 0.05;
const NX: usize = 4;
const NY: usize = 2;

fn a() -> f64 {
    0.95e-3
}
fn row_h() -> f64 {
    3f64.sqrt() / 2.0 * a()
}
fn height() -> f64 {
    (NY as f64 + 1.0) * row_h()
}

/// sigma_xy (Pa) rising linearly to `peak` at gamma 2e-3, then dropping to 80 % and
/// oscillating below the peak.
fn sxy(gamma: f64, peak: f64) -> f64 {
    if gamma <= 2e-3 {
        -0.05 * peak + 1.05 * peak * gamma / 2e-3
    } else {
        peak * (0.85 + 0.1 * (std::f64::consts::TAU * (gamma - 2e-3) / 3e-3).cos()) - 0.05 * peak
    }
}

/// RUNS/NAME/log.lammps with the shear run's sigma_xy (Pa) from [`sxy`].
fn write_log(runs: &Path, name: &str, peak: f64) -> PathBuf {
    let shear: Vec<(u64, f64, f64)> = (0..=2500u64)
        .map(|k| {
            let g = (100 * k) as f64 * DT * RATE;
            (1000 + 100 * k, sxy(g, peak), g)
        })
        .collect();
    let relax = "0 18 -1 -1 0 -0.00445 6 \n1000 18 -1 -1 0 0 6 \n";
    common::write_run_log(runs, name, relax, &shear, 250000)
}

/// Core (the one Z = 5 atom of the upper interface row) at x = L t / period, t = gamma H / a.
/// With `spread`, every other atom of the row also has Z = 4 (a broken interface).
fn write_dump(dir: &Path, period: f64, spread: bool) {
    let l = NX as f64 * a();
    let mut t = String::new();
    for step in (1000..=251000).step_by(1000) {
        let tt = (step - 1000) as f64 * DT * RATE * height() / a();
        let core = (l * tt / period).rem_euclid(l);
        let _ = write!(
            t,
            "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n7\nITEM: BOX BOUNDS pp ff pp\n0 {l}\n-0.001 {}\n-0.0005 0.0005\nITEM: ATOMS id type x y c_zc\n",
            height() + 0.001
        );
        // a bottom-wall atom and a lower-bulk atom, which must not be taken as interface
        let _ = writeln!(t, "1 2 {} 0 4", 0.5 * a());
        let _ = writeln!(t, "2 1 {} {} 5", 0.5 * a(), row_h());
        let up = l / (NX as f64 + 1.0);
        for i in 0..NX + 1 {
            let x = (i as f64 + 0.5) * up;
            let d = (x - core).rem_euclid(l).min((core - x).rem_euclid(l));
            let z = if d < 0.5 * up {
                5
            } else if spread && i % 2 == 0 {
                4
            } else {
                6
            };
            let _ = writeln!(t, "{} 1 {x} {} {z}", 3 + i, 2.0 * row_h());
        }
    }
    std::fs::write(dir.join("dump.dislocation"), t).unwrap();
}

#[test]
fn sweep_finds_the_constructed_yield_points_fit_and_orowan_period() {
    let runs = tempfile::tempdir().unwrap();
    let out = runs.path().join("out");
    let mut index = String::from("dir\tkind\tcrystal\tmu\trate\tnx\tny\twall_s\n");
    for (name, mu, peak) in [("d0", 0.0, 5.0), ("d1", 0.1, 100.0)] {
        write_log(runs.path(), name, peak);
        let _ = writeln!(
            index,
            "{name}\tsweep\tdislocation\t{mu}\t{RATE}\t{NX}\t{NY}\t1.5"
        );
    }
    write_dump(&runs.path().join("d0"), 0.1, false);
    // a run whose interface has Z != 6 atoms all along it: no single core, no period
    let broken = write_log(runs.path(), "d3", 3000.0);
    write_dump(&broken, 0.1, true);
    let _ = writeln!(
        index,
        "d3\tsweep\tdislocation\t0.3\t{RATE}\t{NX}\t{NY}\t1.5"
    );
    std::fs::write(runs.path().join("runs.tsv"), index).unwrap();
    let args = common::plot_args("--sweep", runs.path(), &out);
    assert_eq!(plot_main(&args), 0);
    let rows = common::csv_rows(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[2][0], "0.3");
    assert_eq!(rows[2][10], "nan", "broken interface: {:?}", rows[2]);
    let num = |s: &str| s.parse::<f64>().unwrap();
    // sigma_Y / E with E = 1e6 Pa: the last row before the kink at gamma 2e-3 (rows are
    // 4.45e-5 apart in gamma, so none falls on the kink)
    let dg = 100.0 * DT * RATE;
    let g_peak = (2e-3 / dg).floor() * dg;
    assert!((num(&rows[0][3]) - g_peak).abs() < 1e-9, "{:?}", rows[0]);
    assert!(
        (num(&rows[0][2]) - sxy(g_peak, 5.0) / 1e6).abs() < 1e-12,
        "{:?}",
        rows[0]
    );
    assert!(
        (num(&rows[1][2]) - sxy(g_peak, 100.0) / 1e6).abs() < 1e-11,
        "{:?}",
        rows[1]
    );
    assert_eq!(rows[0][8], "1", "intact");
    // Orowan period from the core: 0.1 by construction (5 sites, so a staircase)
    let p = num(&rows[0][10]);
    assert!((p - 0.1).abs() < 0.003, "period {p}");
    assert_eq!(rows[1][10], "nan", "no dump, no core period");
    // from sigma_xy: N_x oscillations (period 3e-3 in gamma) per pass
    let p_sxy = num(&rows[0][11]);
    let expect = NX as f64 * 3e-3 * height() / a();
    assert!(
        (p_sxy - expect).abs() < 0.01 * expect,
        "sxy period {p_sxy} vs {expect}"
    );
    // fit through the two points: a = sigma_Y(0), b = (sigma_Y(0.1) - sigma_Y(0)) / 0.1
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    let (y0, y1) = (sxy(g_peak, 5.0) / 1e6, sxy(g_peak, 100.0) / 1e6);
    assert!(
        summary.contains(&format!("sigma_Y/E = {y0:.3e}")),
        "{summary}"
    );
    assert!(
        summary.contains(&format!("+ {:.3e}", (y1 - y0) / 0.1)),
        "{summary}"
    );
    for f in [
        "fig2a_snapshots.png",
        "fig2b_trajectories.png",
        "fig2c_zbar.png",
        "fig3a_sxy.png",
        "fig3b_syy_sxx.png",
        "fig4_yield.png",
    ] {
        common::assert_png(&out.join(f));
    }
    // a broken index is an error, not a panic
    std::fs::write(runs.path().join("runs.tsv"), "header\nd0\tsweep\n").unwrap();
    assert_eq!(plot_main(&args), 2);
}
