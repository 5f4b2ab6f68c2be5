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
use crate::plot::snapshot::{draw_snapshot, Coloring, Snapshot, MATCH_COLOR, OTHER_COLOR};
use crate::plot::PlotError;
use crate::plot::{read_text, Args};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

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

pub(super) fn save_chart(
    path: &Path,
    w: u32,
    h: u32,
    panels: &[Chart],
    cols: usize,
) -> Result<(), PlotError> {
    let mut canvas = Canvas::new(w, h);
    let rows = panels.len().div_ceil(cols.max(1));
    canvas.draw(|root| {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let areas = root.split_evenly((rows, cols));
        for (a, c) in areas.iter().zip(panels) {
            draw_chart(a, c)?;
        }
        Ok(())
    })?;
    canvas.save(&path.to_string_lossy())
}

fn mu_label(mu: f64) -> String {
    format!("μp = {mu}")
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

/// sweep.csv (one row per sweep run) and rate.csv (one per rate run).
fn write_tables(
    out: &Path,
    disl: &[&RunResult],
    perf: &[&RunResult],
    rate_runs: &[&RunResult],
    modulus: f64,
) -> Result<(), PlotError> {
    let mut csv = String::from(
        "mu_p,crystal,sigma_Y_over_E,gamma_Y,sigma_xx_over_E_end,sigma_yy_over_E_end,zbar_end,gamma_end,intact,wall_s,orowan_period_core,orowan_period_sxy\n",
    );
    for r in disl.iter().chain(perf) {
        let gend = r.curves.gamma.last().copied().unwrap_or(f64::NAN);
        let _ = writeln!(
            csv,
            "{},{},{},{},{:.6e},{:.6e},{:.6},{:.5},{},{:.1},{},{}",
            r.info.mu,
            r.info.crystal,
            fmt_opt(r.yield_pt.map(|y| y.0)),
            fmt_opt(r.yield_pt.map(|y| y.1)),
            r.end.0,
            r.end.1,
            r.end.2,
            gend,
            u8::from(r.intact),
            r.info.wall_s,
            fmt_opt(r.orowan_dump),
            fmt_opt(r.orowan_sxy),
        );
    }
    write(&out.join("sweep.csv"), &csv)?;
    let mut rcsv = String::from("rate,mu_p,inertia_number,sigma_Y_over_E,gamma_Y,wall_s\n");
    for r in rate_runs {
        let inertia = r.info.rate * D / (r.end.1.abs() * modulus / RHO).sqrt();
        let _ = writeln!(
            rcsv,
            "{},{},{:.3e},{},{},{:.1}",
            r.info.rate,
            r.info.mu,
            inertia,
            fmt_opt(r.yield_pt.map(|y| y.0)),
            fmt_opt(r.yield_pt.map(|y| y.1)),
            r.info.wall_s
        );
    }
    write(&out.join("rate.csv"), &rcsv)?;

    Ok(())
}

/// The line fit over mu_p <= 0.1 (dislocation) and summary.txt (also printed); returns
/// the fit for Fig. 4.
fn write_summary(
    out: &Path,
    results: &[RunResult],
    disl: &[&RunResult],
    perf: &[&RunResult],
    rate_runs: &[&RunResult],
    rule: YieldRule,
    windows: &[String],
) -> Result<Option<LineFit>, PlotError> {
    let (fx, fy): (Vec<f64>, Vec<f64>) = disl
        .iter()
        .filter(|r| r.info.mu <= 0.1 + 1e-12)
        .filter_map(|r| r.yield_pt.map(|y| (r.info.mu, y.0)))
        .unzip();
    let fit = fit_line(&fx, &fy);
    let mut summary = String::new();
    let geo = disl
        .first()
        .or(perf.first())
        .map(|r| (r.info.nx, r.info.ny, r.info.rate));
    if let Some((nx, ny, rate)) = geo {
        let _ = writeln!(
            summary,
            "size N_x {nx}, N_y {ny}, rate {rate} /s (paper: N_x 150, N_y 60, rate 1e-3 /s)"
        );
    }
    let _ = writeln!(
        summary,
        "sigma_Y rule: first row with gamma >= {:e} and sigma_xy > 0 that is the strict maximum of sigma_xy over gamma +- window, window = {} (min(1e-3, 0.4 alpha d / (H (N_x + 1))) unless --window)",
        rule.gamma_skip,
        windows.join(", ")
    );
    match fit {
        Some(f) => {
            let _ = writeln!(
                summary,
                "fit (dislocation, mu_p <= 0.1, {} points): sigma_Y/E = {:.3e} (+- {:.1e}) + {:.3e} (+- {:.1e}) mu_p",
                f.n, f.a, f.se_a, f.b, f.se_b
            );
        }
        None => {
            let _ = writeln!(summary, "fit: not enough yield points with mu_p <= 0.1");
        }
    }
    let _ = writeln!(
        summary,
        "paper: sigma_Y/E = {PAPER_A:.1e} + {PAPER_B:.1e} mu_p"
    );
    for r in disl {
        if r.orowan_dump.is_some() || r.orowan_sxy.is_some() {
            let nx = r.info.nx as f64;
            let _ = writeln!(
                summary,
                "Orowan period gamma H/(alpha d), mu_p {}: core position {}, sigma_xy oscillation {} (expected N_x/(N_x+1) = {:.4}; paper's Eq. 6: 1)",
                r.info.mu,
                r.orowan_dump.map(|v| format!("{v:.4}")).unwrap_or("n/a".into()),
                r.orowan_sxy.map(|v| format!("{v:.4}")).unwrap_or("n/a".into()),
                nx / (nx + 1.0)
            );
        }
    }
    for r in rate_runs {
        let _ = writeln!(
            summary,
            "rate {} /s, mu_p {}: sigma_Y/E = {} at gamma {}",
            r.info.rate,
            r.info.mu,
            fmt_opt(r.yield_pt.map(|y| y.0)),
            fmt_opt(r.yield_pt.map(|y| y.1))
        );
    }
    let total: f64 = results.iter().map(|r| r.info.wall_s).sum();
    let _ = writeln!(
        summary,
        "simulation time (sum of wall times of all runs): {total:.0} s"
    );
    write(&out.join("summary.txt"), &summary)?;
    print!("{summary}");

    Ok(fit)
}

/// The values `ys` of a run against its gamma (negated with `neg`).
fn gamma_series(r: &RunResult, ys: &[f64], neg: bool) -> Vec<(f64, f64)> {
    r.curves
        .gamma
        .iter()
        .zip(ys)
        .map(|(&g, &y)| (g, if neg { -y } else { y }))
        .collect()
}

/// Fig. 3(a) (sigma_xy, log y) and Fig. 3(b) (-sigma_yy with -sigma_xx as inset).
fn fig3(out: &Path, disl: &[&RunResult], perf: &[&RunResult]) -> Result<(), PlotError> {
    let n = disl.len();
    // Fig. 3(a): sigma_xy / E vs gamma, log y
    let mut f3a = Chart {
        title: "Fig. 3(a): shear stress (with dislocation; black: perfect, μp = 0)".into(),
        xlabel: "γ".into(),
        ylabel: "σxy / E".into(),
        logy: true,
        ..Chart::default()
    };
    for (i, r) in disl.iter().enumerate() {
        f3a.series.push(Series::line(
            &mu_label(r.info.mu),
            gamma_series(r, &r.curves.sxy, false),
            ramp(i, n),
        ));
    }
    if let Some(p0) = perf.first() {
        let mut s = Series::line(
            "perfect, μp = 0",
            gamma_series(p0, &p0.curves.sxy, false),
            BLACK,
        );
        s.mark = Mark::Dashed { width: 2 };
        f3a.series.push(s);
    }
    save_chart(&out.join("fig3a_sxy.png"), 1000, 700, &[f3a], 1)?;
    // Fig. 3(b): -sigma_yy / E and -sigma_xx / E
    let mut f3b = Chart {
        title: "Fig. 3(b): -σyy / E (with dislocation)".into(),
        xlabel: "γ".into(),
        ylabel: "-σyy / E".into(),
        ..Chart::default()
    };
    let mut f3bi = Chart {
        title: "Fig. 3(b) inset: -σxx / E".into(),
        xlabel: "γ".into(),
        ylabel: "-σxx / E".into(),
        ..Chart::default()
    };
    for (i, r) in disl.iter().enumerate() {
        f3b.series.push(Series::line(
            &mu_label(r.info.mu),
            gamma_series(r, &r.curves.syy, true),
            ramp(i, n),
        ));
        f3bi.series.push(Series::line(
            "",
            gamma_series(r, &r.curves.sxx, true),
            ramp(i, n),
        ));
    }
    save_chart(&out.join("fig3b_syy_sxx.png"), 1400, 600, &[f3b, f3bi], 2)?;
    Ok(())
}

/// Fig. 2(c): the bulk's mean contact number against gamma.
fn fig2c(out: &Path, disl: &[&RunResult]) -> Result<(), PlotError> {
    let n = disl.len();
    // Fig. 2(c): Zbar vs gamma
    let mut f2c = Chart {
        title: "Fig. 2(c): mean contact number of the bulk (with dislocation)".into(),
        xlabel: "γ".into(),
        ylabel: "mean contact number Z".into(),
        ..Chart::default()
    };
    for (i, r) in disl.iter().enumerate() {
        f2c.series.push(Series::line(
            &mu_label(r.info.mu),
            gamma_series(r, &r.curves.zbar, false),
            ramp(i, n),
        ));
    }
    save_chart(&out.join("fig2c_zbar.png"), 1000, 650, &[f2c], 1)
}

/// The rate dependence of sigma_Y: one panel per mu_p of the rate series.
fn fig_rate(out: &Path, rate_runs: &[&RunResult]) -> Result<(), PlotError> {
    let mut rate_mus: Vec<f64> = rate_runs.iter().map(|r| r.info.mu).collect();
    rate_mus.sort_by(f64::total_cmp);
    rate_mus.dedup();
    let mut panels = Vec::new();
    for &mu in &rate_mus {
        let pts: Vec<(f64, f64)> = rate_runs
            .iter()
            .filter(|r| r.info.mu == mu)
            .filter_map(|r| r.yield_pt.map(|y| (r.info.rate, y.0)))
            .collect();
        let mut s = Series::line("", pts.clone(), RED);
        s.mark = Mark::Line { width: 1 };
        let mut d = Series::line("with dislocation: first peak", pts, RED);
        d.mark = Mark::Dots { radius: 5 };
        let mut paper = Series::line(
            "paper's fit at this μp (rate 1e-3 /s)",
            vec![
                (1e-3, PAPER_A + PAPER_B * mu),
                (1.0, PAPER_A + PAPER_B * mu),
            ],
            RGBColor(120, 120, 120),
        );
        paper.mark = Mark::Dashed { width: 2 };
        panels.push(Chart {
            title: format!("Rate dependence of σY, μp = {mu}"),
            xlabel: "shear rate (1/s)".into(),
            ylabel: "σY / E".into(),
            logx: true,
            logy: true,
            series: vec![s, d, paper],
            legend: Some(SeriesLabelPosition::LowerRight),
            ..Chart::default()
        });
    }
    if !panels.is_empty() {
        let w = 700 * panels.len() as u32;
        save_chart(&out.join("fig_rate.png"), w, 550, &panels, panels.len())?;
    }
    Ok(())
}

fn fig4(
    out: &Path,
    disl: &[&RunResult],
    perf: &[&RunResult],
    fit: Option<LineFit>,
) -> Result<(), PlotError> {
    let pts = |v: &[&RunResult]| -> Vec<(f64, f64)> {
        v.iter()
            .filter_map(|r| r.yield_pt.map(|y| (r.info.mu, y.0)))
            .collect()
    };
    let dots = |label: &str, p: Vec<(f64, f64)>, c: RGBColor| {
        let mut s = Series::line(label, p, c);
        s.mark = Mark::Dots { radius: 5 };
        s
    };
    let xs: Vec<f64> = (0..=100).map(|i| i as f64 * 0.01).collect();
    let mut paper = Series::line(
        "paper: 9.8e-6 + 1.5e-2 μp",
        xs.iter().map(|&m| (m, PAPER_A + PAPER_B * m)).collect(),
        RGBColor(120, 120, 120),
    );
    paper.mark = Mark::Dashed { width: 2 };
    let fit_series = |upto: f64| {
        fit.map(|f| {
            Series::line(
                &format!("fit μp ≤ 0.1: {:.2e} + {:.2e} μp", f.a, f.b),
                xs.iter()
                    .filter(|&&m| m <= upto)
                    .map(|&m| (m, f.a + f.b * m))
                    .collect(),
                RGBColor(200, 0, 0),
            )
        })
    };
    let mut left = Chart {
        title: "Fig. 4: yield stress vs friction".into(),
        xlabel: "μp".into(),
        ylabel: "σY / E".into(),
        logy: true,
        series: vec![
            dots("with dislocation", pts(disl), RGBColor(214, 39, 40)),
            dots("perfect crystal", pts(perf), RGBColor(31, 119, 180)),
            paper.clone(),
        ],
        legend: Some(SeriesLabelPosition::LowerRight),
        ..Chart::default()
    };
    if let Some(s) = fit_series(1.0) {
        left.series.push(s);
    }
    let small: Vec<&RunResult> = disl
        .iter()
        .copied()
        .filter(|r| r.info.mu <= 0.2 + 1e-12)
        .collect();
    let mut p2 = paper;
    p2.points.retain(|p| p.0 <= 0.2 + 1e-12);
    let mut right = Chart {
        title: "with dislocation, μp ≤ 0.2 (linear axes)".into(),
        xlabel: "μp".into(),
        ylabel: "σY / E".into(),
        series: vec![
            dots("with dislocation", pts(&small), RGBColor(214, 39, 40)),
            p2,
        ],
        ..Chart::default()
    };
    if let Some(s) = fit_series(0.2 + 1e-12) {
        right.series.push(s);
    }
    save_chart(&out.join("fig4_yield.png"), 1400, 600, &[left, right], 2)
}

fn fig2a(out: &Path, disl: &[&RunResult]) -> Result<(), PlotError> {
    let snaps: Vec<(String, Snapshot)> = disl
        .iter()
        .filter_map(|r| {
            let f = r.last_frame.as_ref()?;
            let g = geometry(&r.info);
            let gamma = (f.timestep as f64 - r.curves.step[0]) * DT * r.info.rate;
            let s = Snapshot::from_frame(f, "c_zc", Some(D)).ok()?;
            Some((
                format!(
                    "μp = {}, γ = {:.3} (γH/αd = {:.2})",
                    r.info.mu,
                    gamma,
                    gamma * g.h / g.a
                ),
                s,
            ))
        })
        .collect();
    if snaps.is_empty() {
        return Ok(());
    }
    let cols = 3;
    let rows = snaps.len().div_ceil(cols);
    let pw = 500u32;
    let ph = crate::plot::snapshot_height(&snaps[0].1, pw, true);
    let mut canvas = Canvas::new(pw * cols as u32, ph * rows as u32 + 30);
    canvas.draw(|root| {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (head, body) = root.split_vertically(30);
        crate::plot::chart::register_font();
        head.draw(&Text::new(
            "Fig. 2(a): last dumped frame; yellow Z = 6, red Z ≠ 6",
            (8, 6),
            (crate::plot::chart::FONT, 18.0).into_font().color(&BLACK),
        ))
        .map_err(|e| e.to_string())?;
        for (a, (t, s)) in body.split_evenly((rows, cols)).iter().zip(&snaps) {
            draw_snapshot(a, s, Coloring::Discrete { target: 6.0 }, t)?;
        }
        Ok(())
    })?;
    canvas.save(&out.join("fig2a_snapshots.png").to_string_lossy())
}

fn fig2b(out: &Path, disl: &[&RunResult]) -> Result<(), PlotError> {
    let mut panels = Vec::new();
    for r in disl {
        let Some(iface) = &r.interface else { continue };
        let nx = r.info.nx as f64;
        let pts: Vec<(f64, f64)> = iface.points.iter().map(|p| (p.0, p.1)).collect();
        let colors: Vec<RGBColor> = iface
            .points
            .iter()
            .map(|p| if p.2 == 6.0 { MATCH_COLOR } else { OTHER_COLOR })
            .collect();
        let mut s = Series::line("", pts, OTHER_COLOR);
        s.mark = Mark::Dots { radius: 2 };
        s.colors = Some(colors);
        panels.push(Chart {
            title: format!("μp = {} ({} interface atoms)", r.info.mu, iface.natoms),
            xlabel: "x / αd".into(),
            ylabel: "γH / αd".into(),
            xrange: Some((0.0, nx)),
            series: vec![s],
            ..Chart::default()
        });
    }
    if panels.is_empty() {
        return Ok(());
    }
    let cols = 4;
    let rows = panels.len().div_ceil(cols);
    save_chart(
        &out.join("fig2b_trajectories.png"),
        1600,
        420 * rows as u32,
        &panels,
        cols,
    )
}

pub(super) fn write(path: &Path, text: &str) -> Result<(), PlotError> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}
