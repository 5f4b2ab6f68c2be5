//! `lmp-rs plot --sweep RUNS -o OUT`: analysis and figures of a tools/paper-sweep run.
//!
//! RUNS/runs.tsv (written by tools/paper-sweep) lists one run per line: directory, kind
//! (sweep | rate), crystal, mu_p, rate, N_x, N_y, wall seconds. Each directory holds the
//! run's log.lammps and, for sweep runs, dump.dislocation (id type x y c_zc).

use super::analysis::{
    fit_line, orowan_period, oscillation_period, periodic_centre, periodic_concentration,
    pick_yield, LineFit, YieldRule,
};
use super::tsv;
use crate::io::{read_dump, read_log};
use crate::plot::chart::{draw_chart, ramp, Canvas, Chart, Mark, Series};
use crate::plot::snapshot::{draw_snapshot, Coloring, Snapshot, View, MATCH_COLOR, OTHER_COLOR};
use crate::plot::PlotError;
use crate::plot::{read_text, Args};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

mod figures;
mod report;

pub(super) use figures::save_chart;
use figures::{fig2a, fig2b, fig2c, fig3, fig4, fig_rate};
use report::{write_summary, write_tables};

/// The deck's timestep (s), diameter d (m) and density (kg/m^3).
const DT: f64 = 8.9e-6;
const D: f64 = 1e-3;
const RHO: f64 = 1000.0;
const ALPHA: f64 = 0.95;
/// The paper's fit (Fig. 4): sigma_Y / E = 9.8e-6 + 1.5e-2 mu_p.
const PAPER_A: f64 = 9.8e-6;
const PAPER_B: f64 = 1.5e-2;
/// Largest RMS deviation (in units of L) of the core from steady glide for its Orowan
/// period to be reported.
const GLIDE_RMS_MAX: f64 = 0.1;
/// Smallest concentration of the interface row's Z != 6 atoms for them to count as one core.
const CORE_CONCENTRATION_MIN: f64 = 0.6;

#[derive(Clone, Debug)]
struct RunInfo {
    dir: PathBuf,
    kind: String,
    crystal: String,
    mu: f64,
    rate: f64,
    nx: usize,
    ny: usize,
    wall_s: f64,
}

fn read_index(runs: &Path) -> Result<Vec<RunInfo>, PlotError> {
    let p = runs.join("runs.tsv");
    let text = read_text(&p)?;
    let what = p.display().to_string();
    let mut out = Vec::new();
    for row in tsv::rows(&text, &what, 8) {
        let row = row?;
        let f = &row.f;
        out.push(RunInfo {
            dir: runs.join(f[0]),
            kind: f[1].to_string(),
            crystal: f[2].to_string(),
            mu: row.parse(3)?,
            rate: row.parse(4)?,
            nx: row.parse(5)?,
            ny: row.parse(6)?,
            wall_s: row.parse(7)?,
        });
    }
    Ok(out)
}

/// The shear run's curves (the last thermo block), stresses divided by E.
#[derive(Clone, Debug, Default)]
pub(super) struct Curves {
    pub step: Vec<f64>,
    pub gamma: Vec<f64>,
    pub sxx: Vec<f64>,
    pub syy: Vec<f64>,
    pub sxy: Vec<f64>,
    pub zbar: Vec<f64>,
}

pub(super) fn read_curves(path: &Path, modulus: f64) -> Result<Curves, PlotError> {
    let text = read_text(path)?;
    let blocks = read_log::thermo_blocks(&text);
    let b = blocks
        .iter()
        .rev()
        .find(|b| b.column("v_gamma").is_some())
        .ok_or_else(|| format!("{}: no thermo run with v_gamma", path.display()))?;
    let col = |name: &str| {
        b.column(name)
            .ok_or_else(|| format!("{}: no column {name}", path.display()))
    };
    let (is, ig, ixx, iyy, ixy, iz) = (
        col("Step")?,
        col("v_gamma")?,
        col("v_sxx")?,
        col("v_syy")?,
        col("v_sxy")?,
        col("c_zbar")?,
    );
    let mut c = Curves::default();
    for r in &b.rows {
        c.step.push(r[is]);
        c.gamma.push(r[ig]);
        c.sxx.push(r[ixx] / modulus);
        c.syy.push(r[iyy] / modulus);
        c.sxy.push(r[ixy] / modulus);
        c.zbar.push(r[iz]);
    }
    if c.step.is_empty() {
        return Err(format!("{}: the shear run has no rows", path.display()).into());
    }
    Ok(c)
}

/// Geometry of a run: lattice spacing a = alpha d, box length L, height H (wall centres).
#[derive(Clone, Copy, Debug)]
struct Geometry {
    a: f64,
    l: f64,
    h: f64,
    row_h: f64,
}

fn geometry(r: &RunInfo) -> Geometry {
    let a = ALPHA * D;
    let row_h = 3f64.sqrt() / 2.0 * a;
    Geometry {
        a,
        l: r.nx as f64 * a,
        h: (r.ny as f64 + 1.0) * row_h,
        row_h,
    }
}

/// The yield rule's window for an N_x x N_y box: `rule.window`, narrowed to
/// 0.4 alpha d / (H (N_x + 1)) (under half the Peierls oscillation period of sigma_xy in
/// gamma, which shrinks with the box).
pub(super) fn yield_window(rule: YieldRule, nx: usize, ny: usize) -> f64 {
    let a = ALPHA * D;
    let row_h = 3f64.sqrt() / 2.0 * a;
    let h = (ny as f64 + 1.0) * row_h;
    rule.window.min(0.4 * a / (h * (nx as f64 + 1.0)))
}

/// What the dumps say about the upper interface row.
#[derive(Clone, Debug, Default)]
struct Interface {
    /// (x / a, gamma H / a, Z) of each interface atom in each frame.
    points: Vec<(f64, f64, f64)>,
    /// gamma H / a and dislocation-core x (wrapped, NaN if no Z != 6 atom) per frame.
    t: Vec<f64>,
    core_x: Vec<f64>,
    natoms: usize,
}

fn read_interface(
    r: &RunInfo,
    g: Geometry,
    shear_start: i64,
) -> Result<(Interface, Vec<read_dump::Frame>), PlotError> {
    let p = r.dir.join("dump.dislocation");
    let text = read_text(&p)?;
    let frames = read_dump::frames(&text).map_err(|e| format!("{}: {e}", p.display()))?;
    let start = frames
        .iter()
        .min_by_key(|f| (f.timestep - shear_start).abs())
        .ok_or_else(|| format!("{}: no frames", p.display()))?;
    let col = |f: &read_dump::Frame, n: &str| {
        f.column(n)
            .ok_or_else(|| format!("{}: no column {n}", p.display()))
    };
    let (iid, ity, ix, iy, iz) = (
        col(start, "id")?,
        col(start, "type")?,
        col(start, "x")?,
        col(start, "y")?,
        col(start, "c_zc")?,
    );
    // the first upper-crystal row is row N_y/2 + 1 (row 0 = bottom wall)
    let row = (r.ny / 2 + 1) as f64;
    let ids: std::collections::BTreeSet<i64> = start
        .rows
        .iter()
        .filter(|a| a[ity] == 1.0 && (a[iy] / g.row_h - row).abs() < 0.5)
        .map(|a| a[iid] as i64)
        .collect();
    let mut out = Interface {
        natoms: ids.len(),
        ..Interface::default()
    };
    for f in frames.iter().filter(|f| f.timestep >= start.timestep) {
        if f.columns != start.columns {
            return Err(format!("{}: columns change between frames", p.display()).into());
        }
        let t = (f.timestep - shear_start) as f64 * DT * r.rate * g.h / g.a;
        let mut defect_x = Vec::new();
        for a in f.rows.iter().filter(|a| ids.contains(&(a[iid] as i64))) {
            out.points.push((a[ix] / g.a, t, a[iz]));
            if a[iz] != 6.0 {
                defect_x.push(a[ix]);
            }
        }
        out.t.push(t);
        // one compact core: the Z != 6 atoms of the row span less than ~55 % of the box
        // (concentration sin(pi f)/(pi f) >= 0.6); a stalled or broken interface has
        // Z != 6 atoms spread over most of it
        let core = if periodic_concentration(&defect_x, g.l) >= CORE_CONCENTRATION_MIN {
            periodic_centre(&defect_x, g.l)
        } else {
            None
        };
        out.core_x.push(core.unwrap_or(f64::NAN));
    }
    Ok((out, frames))
}

#[derive(Clone, Debug)]
struct RunResult {
    info: RunInfo,
    curves: Curves,
    yield_pt: Option<(f64, f64)>,
    end: (f64, f64, f64),
    /// Orowan period in gamma H / (alpha d) from the core position, and from sigma_xy.
    orowan_dump: Option<f64>,
    orowan_sxy: Option<f64>,
    /// Crystal order kept: mean Zbar over the last tenth of the run >= Zbar(0) - 3 / N_bulk.
    intact: bool,
    interface: Option<Interface>,
    last_frame: Option<read_dump::Frame>,
}

pub(super) fn fmt_opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.6e}"))
        .unwrap_or_else(|| "nan".into())
}

fn analyse(r: &RunInfo, modulus: f64, rule: YieldRule) -> Result<RunResult, PlotError> {
    let curves = read_curves(&r.dir.join("log.lammps"), modulus)?;
    let g = geometry(r);
    let yp = pick_yield(&curves.gamma, &curves.sxy, rule).map(|y| (y.sigma, y.gamma));
    let n = curves.step.len() - 1;
    let end = (curves.sxx[n], curves.syy[n], curves.zbar[n]);
    let nbulk = if r.crystal == "perfect" {
        r.nx * r.ny
    } else {
        (2 * r.nx + 1) * r.ny / 2
    };
    // judged on the last tenth of the run: a core widening for a moment or a slip event
    // in the perfect crystal dips Zbar briefly without breaking the order
    let tail = &curves.zbar[curves.zbar.len() - curves.zbar.len().div_ceil(10)..];
    let zend = tail.iter().sum::<f64>() / tail.len() as f64;
    let intact = zend >= curves.zbar[0] - 3.0 / nbulk.max(1) as f64;
    let mut res = RunResult {
        info: r.clone(),
        yield_pt: yp,
        end,
        orowan_dump: None,
        orowan_sxy: None,
        intact,
        interface: None,
        last_frame: None,
        curves,
    };
    if r.kind == "sweep" && r.crystal == "dislocation" {
        // sigma_xy oscillates once per lower-lattice site the core glides (N_x per pass);
        // use the curve after the first peak, detrended
        let t: Vec<f64> = res.curves.gamma.iter().map(|x| x * g.h / g.a).collect();
        let from = yp
            .and_then(|(_, gy)| res.curves.gamma.iter().position(|&x| x >= gy))
            .unwrap_or(0);
        let (ts, ys) = (&t[from..], &res.curves.sxy[from..]);
        // an irregular (stick-slip, broken-crystal) signal is rejected by the estimator
        if let Some(fit) = fit_line(ts, ys) {
            let det: Vec<f64> = ts
                .iter()
                .zip(ys)
                .map(|(x, y)| y - fit.a - fit.b * x)
                .collect();
            let sd = (det.iter().map(|v| v * v).sum::<f64>() / det.len().max(1) as f64).sqrt();
            res.orowan_sxy = oscillation_period(ts, &det, 0.5 * sd).map(|p| p * r.nx as f64);
        }
        let shear_start = res.curves.step[0] as i64;
        if r.dir.join("dump.dislocation").exists() {
            let (iface, frames) = read_interface(r, g, shear_start)?;
            // the core starts gliding at the yield point: fit its motion after it
            let t_yield = yp.map(|y| y.1 * g.h / g.a).unwrap_or(0.0);
            let after: Vec<usize> = (0..iface.t.len())
                .filter(|&i| iface.t[i] >= t_yield)
                .collect();
            let ok: Vec<usize> = after
                .iter()
                .copied()
                .filter(|&i| iface.core_x[i].is_finite())
                .collect();
            // steady glide: one compact core in 90 % of the frames, staying within
            // 10 % of L of a straight line (a core that sticks and jumps does not)
            if ok.len() >= 3 && ok.len() * 10 >= after.len() * 9 {
                let t: Vec<f64> = ok.iter().map(|&i| iface.t[i]).collect();
                let x: Vec<f64> = ok.iter().map(|&i| iface.core_x[i]).collect();
                // and it must glide at least half the box over the fitted frames
                let span = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
                res.orowan_dump = orowan_period(&t, &x, g.l)
                    .filter(|f| f.rms < GLIDE_RMS_MAX && span >= 0.5 * f.period)
                    .map(|f| f.period);
            }
            res.interface = Some(iface);
            res.last_frame = frames.into_iter().last();
        }
    }
    Ok(res)
}

pub(in crate::plot) fn sweep_main(a: &Args) -> Result<(), PlotError> {
    a.check_known(&["--sweep", "-o", "--modulus", "--gamma-skip", "--window"])?;
    let runs = PathBuf::from(a.get("--sweep").ok_or("--sweep RUNS_DIR")?);
    let out = PathBuf::from(a.get("-o").ok_or("-o OUT_DIR is required")?);
    let modulus = a.number("--modulus")?.unwrap_or(1e6);
    let mut rule = YieldRule::default();
    if let Some(v) = a.number("--gamma-skip")? {
        rule.gamma_skip = v;
    }
    let window = a.number("--window")?;
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let (results, windows) = analyse_all(&runs, modulus, rule, window)?;
    let sweep = |crystal: &str| -> Vec<&RunResult> {
        let mut v: Vec<&RunResult> = results
            .iter()
            .filter(|r| r.info.kind == "sweep" && r.info.crystal == crystal)
            .collect();
        v.sort_by(|a, b| a.info.mu.total_cmp(&b.info.mu));
        v
    };
    let disl = sweep("dislocation");
    let perf = sweep("perfect");
    let mut rate_runs: Vec<&RunResult> = results.iter().filter(|r| r.info.kind == "rate").collect();
    rate_runs.sort_by(|a, b| {
        (a.info.mu, a.info.rate)
            .partial_cmp(&(b.info.mu, b.info.rate))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    write_tables(&out, &disl, &perf, &rate_runs, modulus)?;
    let fit = write_summary(&out, &results, &disl, &perf, &rate_runs, rule, &windows)?;
    fig3(&out, &disl, &perf)?;
    fig2c(&out, &disl)?;
    fig4(&out, &disl, &perf, fit)?;
    fig_rate(&out, &rate_runs)?;
    fig2a(&out, &disl)?;
    fig2b(&out, &disl)?;
    Ok(())
}

/// Analyse every run of RUNS/runs.tsv; also the yield windows used (sorted, distinct,
/// formatted for the summary).
fn analyse_all(
    runs: &Path,
    modulus: f64,
    rule: YieldRule,
    window: Option<f64>,
) -> Result<(Vec<RunResult>, Vec<String>), PlotError> {
    let index = read_index(runs)?;
    let mut results = Vec::new();
    let mut windows = Vec::new();
    for r in &index {
        // the window must stay under half the Peierls oscillation period of sigma_xy,
        // alpha d / (H (N_x + 1)) in gamma, which shrinks with the box
        let w = window.unwrap_or_else(|| yield_window(rule, r.nx, r.ny));
        windows.push(w);
        results.push(analyse(r, modulus, YieldRule { window: w, ..rule })?);
    }
    windows.sort_by(f64::total_cmp);
    windows.dedup();
    let windows: Vec<String> = windows.iter().map(|w| format!("{w:.3e}")).collect();
    Ok((results, windows))
}

pub(super) fn write(path: &Path, text: &str) -> Result<(), PlotError> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}
