//! `lmp-rs plot --accuracy RUNS -o OUT`: the speed-versus-accuracy table of a
//! tools/accuracy-sweep run.
//!
//! RUNS/accuracy.tsv lists one run per line: directory, knob (rate | dt | size | skin),
//! knob value, N_x, N_y, mu_p, rate, dt, skin, steps, CPU seconds, wall seconds. A run
//! may appear in several series (the base setting is in all of them). sigma_Y is picked
//! from each log with the paper sweep's rule ([`super::analysis::pick_yield`], window
//! [`super::sweep::yield_window`]); each series' reference is its most accurate setting
//! ([`reference_of`]) and the error of a run is sigma_Y / sigma_Y(reference) - 1.

use super::analysis::{pick_yield, YieldRule};
use super::sweep::{fmt_opt, read_curves, save_chart, write, yield_window};
use super::tsv;
use crate::plot::chart::{ramp, Chart, Mark, Series};
use crate::plot::PlotError;
use crate::plot::{read_text, Args};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Relative errors below this are drawn at this value on the log axis.
pub const ERROR_FLOOR: f64 = 1e-6;

#[derive(Clone, Debug, PartialEq)]
pub struct AccuracyRun {
    pub dir: String,
    pub knob: String,
    pub value: f64,
    pub nx: usize,
    pub ny: usize,
    pub mu: f64,
    pub rate: f64,
    pub dt: f64,
    pub skin: f64,
    pub steps: u64,
    pub cpu_s: f64,
    pub wall_s: f64,
}

impl AccuracyRun {
    /// Atoms of the dislocation deck (walls included): (2 N_x + 1)(N_y / 2 + 1).
    pub fn atoms(&self) -> usize {
        (2 * self.nx + 1) * (self.ny / 2 + 1)
    }
}

/// Parse accuracy.tsv (header line first).
pub fn parse_index(text: &str, what: &str) -> Result<Vec<AccuracyRun>, PlotError> {
    let mut out = Vec::new();
    for row in tsv::rows(text, what, 12) {
        let row = row?;
        let f = &row.f;
        let num = |i: usize| {
            row.parse::<f64>(i)
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| row.bad())
        };
        let int = |i: usize| row.parse::<u64>(i);
        if !["rate", "dt", "size", "skin"].contains(&f[1]) {
            return Err(format!(
                "{}: unknown knob {:?} (rate, dt, size, skin)",
                row.at(),
                f[1]
            )
            .into());
        }
        out.push(AccuracyRun {
            dir: f[0].to_string(),
            knob: f[1].to_string(),
            value: num(2)?,
            nx: int(3)? as usize,
            ny: int(4)? as usize,
            mu: num(5)?,
            rate: num(6)?,
            dt: num(7)?,
            skin: num(8)?,
            steps: int(9)?,
            cpu_s: num(10)?,
            wall_s: num(11)?,
        });
    }
    Ok(out)
}

/// Index (into `runs`) of the most accurate setting of `knob`: the slowest rate, the
/// smallest timestep, the largest system. The skin has no accuracy order (with
/// `neigh_modify every 1 check yes` the lists are exact; the skin only changes the order
/// of the force sums), so its reference is the deck's 2e-4 m if present, else the largest.
pub fn reference_of(runs: &[AccuracyRun], knob: &str) -> Option<usize> {
    let idx: Vec<usize> = (0..runs.len()).filter(|&i| runs[i].knob == knob).collect();
    let by = |key: &dyn Fn(&AccuracyRun) -> f64| {
        idx.iter()
            .copied()
            .min_by(|&a, &b| key(&runs[a]).total_cmp(&key(&runs[b])))
    };
    match knob {
        "rate" | "dt" => by(&|r| r.value),
        "skin" => idx
            .iter()
            .copied()
            .find(|&i| (runs[i].value - 2e-4).abs() < 1e-12)
            .or_else(|| by(&|r| -r.value)),
        _ => by(&|r| -r.value),
    }
}

/// sigma_Y of each run and its error against its series' reference.
#[derive(Clone, Debug, PartialEq)]
pub struct AccuracyResult {
    pub run: AccuracyRun,
    /// (sigma_Y / E, gamma at sigma_Y)
    pub yield_pt: Option<(f64, f64)>,
    pub reference: Option<usize>,
    pub rel_error: Option<f64>,
}

/// Combine the runs with their yield points (`None`: no peak found).
pub fn relative_errors(runs: &[AccuracyRun], yields: &[Option<(f64, f64)>]) -> Vec<AccuracyResult> {
    runs.iter()
        .enumerate()
        .map(|(i, r)| {
            let reference = reference_of(runs, &r.knob);
            let rel_error = match (reference.and_then(|k| yields[k]), yields[i]) {
                (Some((s_ref, _)), Some((s, _))) => Some(s / s_ref - 1.0),
                _ => None,
            };
            AccuracyResult {
                run: r.clone(),
                yield_pt: yields[i],
                reference,
                rel_error,
            }
        })
        .collect()
}

fn knob_label(knob: &str) -> &'static str {
    match knob {
        "rate" => "shear rate (1/s)",
        "dt" => "timestep (s)",
        "size" => "system size (atoms)",
        _ => "neighbour skin (m)",
    }
}

fn short_value(r: &AccuracyRun) -> String {
    match r.knob.as_str() {
        "dt" => format!("{:.3}x", r.dt / 8.9e-6),
        "size" => format!("{}x{}", r.nx, r.ny),
        _ => format!("{}", r.value),
    }
}

pub(in crate::plot) fn accuracy_main(a: &Args) -> Result<(), PlotError> {
    a.check_known(&["--accuracy", "-o", "--modulus", "--gamma-skip"])?;
    let runs_dir = PathBuf::from(a.get("--accuracy").ok_or("--accuracy RUNS_DIR")?);
    let out = PathBuf::from(a.get("-o").ok_or("-o OUT_DIR is required")?);
    let modulus = a.number("--modulus")?.unwrap_or(1e6);
    let mut rule = YieldRule::default();
    if let Some(v) = a.number("--gamma-skip")? {
        rule.gamma_skip = v;
    }
    let p = runs_dir.join("accuracy.tsv");
    let text = read_text(&p)?;
    let runs = parse_index(&text, &p.to_string_lossy())?;
    if runs.is_empty() {
        return Err(format!("{}: no runs", p.display()).into());
    }
    let mut yields = Vec::new();
    let mut windows = Vec::new();
    for r in &runs {
        let c = read_curves(&runs_dir.join(&r.dir).join("log.lammps"), modulus)?;
        let w = yield_window(rule, r.nx, r.ny);
        windows.push(w);
        yields.push(
            pick_yield(&c.gamma, &c.sxy, YieldRule { window: w, ..rule })
                .map(|y| (y.sigma, y.gamma)),
        );
    }
    let res = relative_errors(&runs, &yields);
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    write_tables(&out, &runs, &res, rule, &windows)?;
    draw_figure(&out, &runs, &res)
}

/// accuracy.csv and summary.txt (also printed).
fn write_tables(
    out: &Path,
    runs: &[AccuracyRun],
    res: &[AccuracyResult],
    rule: YieldRule,
    windows: &[f64],
) -> Result<(), PlotError> {
    let mut csv = String::from(
        "knob,value,nx,ny,atoms,mu_p,rate,dt,skin,steps,sigma_Y_over_E,gamma_Y,reference_value,rel_error,cpu_s,wall_s,cpu_ns_per_atom_step\n",
    );
    let mut summary = String::new();
    let _ = writeln!(
        summary,
        "sigma_Y: first row with gamma >= {:e} and sigma_xy > 0 that is the strict maximum over gamma +- window, window min(1e-3, 0.4 alpha d / (H (N_x + 1))); error = sigma_Y / sigma_Y(reference) - 1, reference = the series' slowest rate, smallest dt, largest size, skin 2e-4 m",
        rule.gamma_skip
    );
    let _ = writeln!(
        summary,
        "\n| knob | value | atoms | steps | σY/E | γ at σY | error vs reference | CPU s | ns/atom-step |\n|---|---|---|---|---|---|---|---|---|"
    );
    for (i, r) in res.iter().enumerate() {
        let x = &r.run;
        let refv = r.reference.map(|k| runs[k].value);
        let nsps = x.cpu_s * 1e9 / (x.steps as f64 * x.atoms() as f64);
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{:e},{},{},{},{},{},{},{:.3},{:.3},{:.1}",
            x.knob,
            x.value,
            x.nx,
            x.ny,
            x.atoms(),
            x.mu,
            x.rate,
            x.dt,
            x.skin,
            x.steps,
            fmt_opt(r.yield_pt.map(|y| y.0)),
            fmt_opt(r.yield_pt.map(|y| y.1)),
            refv.map(|v| v.to_string()).unwrap_or_else(|| "nan".into()),
            fmt_opt(r.rel_error),
            x.cpu_s,
            x.wall_s,
            nsps
        );
        let err = match (r.rel_error, r.reference == Some(i)) {
            (_, true) => "reference".to_string(),
            (Some(e), _) => format!("{:+.2e}", e),
            (None, _) => "n/a".to_string(),
        };
        let _ = writeln!(
            summary,
            "| {} | {} | {} | {} | {} | {} | {} | {:.1} | {:.0} |",
            x.knob,
            short_value(x),
            x.atoms(),
            x.steps,
            r.yield_pt
                .map(|y| format!("{:.5e}", y.0))
                .unwrap_or_else(|| "no peak".into()),
            r.yield_pt
                .map(|y| format!("{:.4}", y.1))
                .unwrap_or_else(|| "-".into()),
            err,
            x.cpu_s,
            nsps
        );
    }
    let mut ws: Vec<String> = windows.iter().map(|w| format!("{w:.3e}")).collect();
    ws.sort();
    ws.dedup();
    let _ = writeln!(summary, "\nwindows: {}", ws.join(", "));
    write(&out.join("accuracy.csv"), &csv)?;
    write(&out.join("summary.txt"), &summary)?;
    print!("{summary}");

    Ok(())
}

/// accuracy.png: |error| and sigma_Y against CPU time, one series per knob.
fn draw_figure(out: &Path, runs: &[AccuracyRun], res: &[AccuracyResult]) -> Result<(), PlotError> {
    // ---- figure: |error| and sigma_Y vs CPU time, one series per knob ----
    let knobs: Vec<&str> = ["rate", "dt", "size", "skin"]
        .into_iter()
        .filter(|k| runs.iter().any(|r| r.knob == *k))
        .collect();
    let mut err_chart = Chart {
        title: format!(
            "σY error vs CPU time (one knob varied; |error| < {ERROR_FLOOR:.0e} drawn at {ERROR_FLOOR:.0e}; references left out)"
        ),
        xlabel: "CPU time of the run (s, user + sys)".into(),
        ylabel: "|σY / σY(reference) - 1|".into(),
        logx: true,
        logy: true,
        legend: Some(SeriesLabelPosition::UpperRight),
        ..Chart::default()
    };
    let mut val_chart = Chart {
        title: "σY / E vs CPU time (all runs, references included)".into(),
        xlabel: "CPU time of the run (s, user + sys)".into(),
        ylabel: "σY / E".into(),
        logx: true,
        legend: Some(SeriesLabelPosition::LowerRight),
        ..Chart::default()
    };
    for (k, knob) in knobs.iter().enumerate() {
        let color = ramp(k, knobs.len().max(2));
        let mut sel: Vec<(usize, &AccuracyResult)> = res
            .iter()
            .enumerate()
            .filter(|(_, r)| r.run.knob == *knob)
            .collect();
        sel.sort_by(|a, b| a.1.run.value.total_cmp(&b.1.run.value));
        let mut pts = Vec::new();
        for &(i, r) in &sel {
            if r.reference == Some(i) {
                continue;
            }
            if let Some(e) = r.rel_error {
                let p = (r.run.cpu_s, e.abs().max(ERROR_FLOOR));
                pts.push(p);
                err_chart.notes.push((p.0, p.1, short_value(&r.run)));
            }
        }
        let vpts: Vec<(f64, f64)> = sel
            .iter()
            .filter_map(|(_, r)| r.yield_pt.map(|y| (r.run.cpu_s, y.0)))
            .collect();
        for ((_, r), p) in sel.iter().filter(|(_, r)| r.yield_pt.is_some()).zip(&vpts) {
            val_chart.notes.push((p.0, p.1, short_value(&r.run)));
        }
        for (chart, pts) in [(&mut err_chart, pts), (&mut val_chart, vpts)] {
            let mut line = Series::line("", pts.clone(), color);
            line.mark = Mark::Line { width: 1 };
            let mut dots = Series::line(knob_label(knob), pts, color);
            dots.mark = Mark::Dots { radius: 5 };
            chart.series.push(line);
            chart.series.push(dots);
        }
    }
    // room on the right for the value labels (log axis: a factor, not a margin)
    let (lo, hi) = runs
        .iter()
        .map(|r| r.cpu_s)
        .filter(|c| *c > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(a, b), c| (a.min(c), b.max(c)));
    if lo.is_finite() && hi > 0.0 {
        err_chart.xrange = Some((lo / 1.3, hi * 2.0));
        val_chart.xrange = err_chart.xrange;
    }
    save_chart(
        &out.join("accuracy.png"),
        1100,
        1300,
        &[err_chart, val_chart],
        1,
    )
}
