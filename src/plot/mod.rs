//! `lmp-rs plot` (thermo columns of a log as a PNG chart), `lmp-rs render` (a 2-D dump
//! frame as discs coloured by a column) and `lmp-rs plot --sweep` (the analysis and
//! figures of the paper reproduction; see tools/paper-sweep and golden/paper/README.md).

pub mod chart;
pub mod error;
pub mod paper;
pub mod snapshot;

pub use error::PlotError;

use crate::io::{read_dump, read_log};
use chart::{draw_chart, ramp, Canvas, Chart, Series};
use snapshot::{draw_snapshot, select_frame, Coloring, Snapshot};
use std::path::Path;

const PLOT_USAGE: &str =
    "usage: lmp-rs plot LOG [LOG...] --x COL --y COL[,COL...] [--logy] [--run K] \
[--xscale F] [--yscale F] [--title T] [--xlabel T] [--ylabel T] [--size WxH] -o OUT.png\n       \
lmp-rs plot --sweep RUNS_DIR -o OUT_DIR [--modulus E]\n       \
lmp-rs plot --accuracy RUNS_DIR -o OUT_DIR [--modulus E] [--gamma-skip G]";
const RENDER_USAGE: &str = "usage: lmp-rs render DUMP [--frame STEP|first|last] --color COL \
[--discrete V] [--diameter D] [--plane xy|xz|yz] [--slab LO:HI] [--title T] [--width W] -o OUT.png\n       \
3-D dumps: --plane picks the view (default xy, a top view), --slab keeps the atoms whose third \
coordinate is in LO..HI; periodic coordinates are wrapped and discs crossing a periodic face are \
drawn on both sides.";

/// Parsed `--flag value` / `--switch` arguments plus positionals.
struct Args {
    positional: Vec<String>,
    flags: Vec<(String, Option<String>)>,
}

impl Args {
    /// `switches` take no value; every other `-x`/`--x` takes the next word.
    fn parse(args: &[String], switches: &[&str]) -> Result<Args, PlotError> {
        let mut out = Args {
            positional: Vec::new(),
            flags: Vec::new(),
        };
        let mut it = args.iter();
        while let Some(a) = it.next() {
            if a.starts_with('-') && a.len() > 1 && a.parse::<f64>().is_err() {
                if switches.contains(&a.as_str()) {
                    out.flags.push((a.clone(), None));
                } else {
                    let v = it.next().ok_or_else(|| format!("{a} needs a value"))?;
                    out.flags.push((a.clone(), Some(v.clone())));
                }
            } else {
                out.positional.push(a.clone());
            }
        }
        Ok(out)
    }

    fn get(&self, name: &str) -> Option<&str> {
        self.flags
            .iter()
            .rev()
            .find(|(k, _)| k == name)
            .and_then(|(_, v)| v.as_deref())
    }

    fn has(&self, name: &str) -> bool {
        self.flags.iter().any(|(k, _)| k == name)
    }

    fn check_known(&self, known: &[&str]) -> Result<(), PlotError> {
        match self
            .flags
            .iter()
            .find(|(k, _)| !known.contains(&k.as_str()))
        {
            Some((k, _)) => Err(format!("unknown option {k}").into()),
            None => Ok(()),
        }
    }

    fn number(&self, name: &str) -> Result<Option<f64>, PlotError> {
        self.get(name)
            .map(|v| {
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| format!("{name} wants a number, got {v:?}").into())
            })
            .transpose()
    }
}

/// A file's text, or "cannot read PATH: why" (every input of the plots is read so).
fn read_text(path: &Path) -> Result<String, PlotError> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()).into())
}

fn parse_size(s: &str) -> Result<(u32, u32), PlotError> {
    let bad = || format!("--size wants WxH (e.g. 900x600), got {s:?}");
    let (w, h) = s.split_once('x').ok_or_else(bad)?;
    let w: u32 = w.parse().map_err(|_| bad())?;
    let h: u32 = h.parse().map_err(|_| bad())?;
    if !(16..=8000).contains(&w) || !(16..=8000).contains(&h) {
        return Err(bad().into());
    }
    Ok((w, h))
}

/// Rows of the thermo blocks of `text`: block `run` (1-based) or, without it, every block
/// that has all of `cols`, concatenated (a row repeated at a run boundary is kept once).
pub fn thermo_columns(
    text: &str,
    cols: &[&str],
    run: Option<usize>,
) -> Result<Vec<Vec<f64>>, PlotError> {
    let blocks = read_log::thermo_blocks(text);
    if blocks.is_empty() {
        return Err("no thermo output found".into());
    }
    let chosen: Vec<&read_log::ThermoBlock> = match run {
        Some(k) => {
            let b = k
                .checked_sub(1)
                .and_then(|i| blocks.get(i))
                .ok_or_else(|| format!("--run {k}: the log has {} runs", blocks.len()))?;
            vec![b]
        }
        None => blocks
            .iter()
            .filter(|b| cols.iter().all(|c| b.column(c).is_some()))
            .collect(),
    };
    let mut out: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
    let mut found = false;
    for b in chosen {
        let idx: Option<Vec<usize>> = cols.iter().map(|c| b.column(c)).collect();
        let Some(idx) = idx else {
            let missing: Vec<&str> = cols
                .iter()
                .copied()
                .filter(|c| b.column(c).is_none())
                .collect();
            return Err(format!(
                "run at log line {} has no column {} (has {})",
                b.line,
                missing.join(", "),
                b.columns.join(" ")
            )
            .into());
        };
        found = true;
        for (r_i, row) in b.rows.iter().enumerate() {
            // a new run repeats the previous run's last thermo line: keep it once
            let dup = r_i == 0
                && out[0].last().is_some()
                && idx
                    .iter()
                    .enumerate()
                    .all(|(k, &c)| out[k].last() == Some(&row[c]));
            if dup {
                continue;
            }
            for (k, &c) in idx.iter().enumerate() {
                out[k].push(row[c]);
            }
        }
    }
    if !found {
        let mut have: Vec<&str> = Vec::new();
        for b in &blocks {
            for c in &b.columns {
                if !have.contains(&c.as_str()) {
                    have.push(c);
                }
            }
        }
        return Err(format!(
            "no run has all of the columns {} (the log's runs have {})",
            cols.join(", "),
            have.join(" ")
        )
        .into());
    }
    Ok(out)
}

fn plot_logs(a: &Args) -> Result<(), PlotError> {
    a.check_known(&[
        "--x", "--y", "--logy", "--run", "-o", "--xscale", "--yscale", "--title", "--xlabel",
        "--ylabel", "--size",
    ])?;
    if a.positional.is_empty() {
        return Err("no log file given".into());
    }
    let out = a.get("-o").ok_or("-o OUT.png is required")?;
    let xcol = a.get("--x").ok_or("--x COL is required")?;
    let ycols: Vec<&str> = a
        .get("--y")
        .ok_or("--y COL[,COL...] is required")?
        .split(',')
        .filter(|c| !c.is_empty())
        .collect();
    if ycols.is_empty() {
        return Err("--y names no column".into());
    }
    let run = a
        .get("--run")
        .map(|v| {
            v.parse::<usize>()
                .map_err(|_| format!("--run wants a run number (1, 2, ...), got {v:?}"))
        })
        .transpose()?;
    let xs = a.number("--xscale")?.unwrap_or(1.0);
    let ys = a.number("--yscale")?.unwrap_or(1.0);
    let (w, h) = parse_size(a.get("--size").unwrap_or("900x600"))?;
    let logy = a.has("--logy");
    let nseries = a.positional.len() * ycols.len();
    let mut chart = Chart {
        title: a.get("--title").unwrap_or("").to_string(),
        xlabel: a.get("--xlabel").unwrap_or(xcol).to_string(),
        ylabel: a.get("--ylabel").unwrap_or(&ycols.join(", ")).to_string(),
        logy,
        ..Chart::default()
    };
    let mut dropped = 0usize;
    for (fi, path) in a.positional.iter().enumerate() {
        let text = read_text(Path::new(path))?;
        let mut cols = vec![xcol];
        cols.extend(&ycols);
        let data = thermo_columns(&text, &cols, run).map_err(|e| format!("{path}: {e}"))?;
        for (k, yc) in ycols.iter().enumerate() {
            let pts: Vec<(f64, f64)> = data[0]
                .iter()
                .zip(&data[k + 1])
                .map(|(&x, &y)| (x * xs, y * ys))
                .collect();
            if logy {
                dropped += pts.iter().filter(|p| p.1 <= 0.0).count();
            }
            let label = match (a.positional.len(), ycols.len()) {
                (1, _) => yc.to_string(),
                (_, 1) => path.clone(),
                _ => format!("{path}: {yc}"),
            };
            let label = if nseries > 1 { label } else { String::new() };
            chart.series.push(Series::line(
                &label,
                pts,
                ramp(fi * ycols.len() + k, nseries),
            ));
        }
    }
    if dropped > 0 {
        eprintln!("plot: --logy: {dropped} points with y <= 0 left out");
    }
    let mut canvas = Canvas::new(w, h);
    canvas.draw(|area| {
        area.fill(&plotters::style::WHITE)
            .map_err(|e| e.to_string())?;
        draw_chart(area, &chart)
    })?;
    canvas.save(out)
}

/// `lmp-rs plot ...`; returns the exit code.
pub fn plot_main(args: &[String]) -> i32 {
    if args.iter().any(|a| a == "-h" || a == "--help") {
        println!("{PLOT_USAGE}");
        return 0;
    }
    let result = Args::parse(args, &["--logy"]).and_then(|a| {
        if a.has("--accuracy") {
            paper::accuracy::accuracy_main(&a)
        } else if a.has("--sweep") {
            paper::sweep::sweep_main(&a)
        } else {
            plot_logs(&a)
        }
    });
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("lmp-rs plot: error: {e}\n{PLOT_USAGE}");
            crate::diag::EXIT_ERROR
        }
    }
}

fn render(a: &Args) -> Result<(), PlotError> {
    a.check_known(&[
        "--frame",
        "--color",
        "--discrete",
        "--diameter",
        "--title",
        "--width",
        "--plane",
        "--slab",
        "-o",
    ])?;
    let [path] = a.positional.as_slice() else {
        return Err("give exactly one dump file".into());
    };
    let out = a.get("-o").ok_or("-o OUT.png is required")?;
    let color = a.get("--color").ok_or("--color COL is required")?;
    let diameter = a.number("--diameter")?;
    if diameter.is_some_and(|d| d <= 0.0) {
        return Err("--diameter must be positive".into());
    }
    let width: u32 = match a.get("--width") {
        Some(v) => v
            .parse()
            .ok()
            .filter(|w| (16..=8000).contains(w))
            .ok_or_else(|| format!("--width wants 16..8000 pixels, got {v:?}"))?,
        None => 1200,
    };
    let text = read_text(Path::new(path))?;
    let frames = read_dump::frames(&text).map_err(|e| format!("{path}: {e}"))?;
    let frame = select_frame(&frames, a.get("--frame").unwrap_or("last"))?;
    let view = snapshot::View::parse(a.get("--plane"), a.get("--slab"))?;
    let snap = Snapshot::from_frame(frame, color, diameter, view)?;
    let coloring = match a.number("--discrete")? {
        Some(t) => Coloring::Discrete { target: t },
        None => snap.auto_coloring(),
    };
    let title = a.get("--title").map(str::to_string).unwrap_or_else(|| {
        let what = match coloring {
            Coloring::Discrete { target } => format!("yellow: {color} = {target}, red: other"),
            Coloring::Continuous { lo, hi } => {
                format!("{color} from {lo:.4} (blue) to {hi:.4} (yellow)")
            }
        };
        format!("step {}, {what}", frame.timestep)
    });
    let height = snapshot_height(&snap, width, !title.is_empty());
    let mut canvas = Canvas::new(width, height);
    canvas.draw(|area| {
        area.fill(&plotters::style::WHITE)
            .map_err(|e| e.to_string())?;
        draw_snapshot(area, &snap, coloring, &title).map(|_| ())
    })?;
    canvas.save(out)
}

/// Image height that fits the box at `width` (aspect kept), clamped to 16..8000.
pub fn snapshot_height(s: &Snapshot, width: u32, title: bool) -> u32 {
    let lx = (s.xbounds[1] - s.xbounds[0]).abs();
    let ly = (s.ybounds[1] - s.ybounds[0]).abs();
    let dmax = s
        .diameter
        .iter()
        .copied()
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    let title_h = if title {
        (width / 24).clamp(14, 30) as f64
    } else {
        0.0
    };
    let scale = (width as f64 - 8.0) / (lx + dmax).max(f64::MIN_POSITIVE);
    let h = title_h + 8.0 + (ly + dmax) * scale + 2.0;
    (h.ceil() as u32).clamp(16, 8000)
}

/// `lmp-rs render ...`; returns the exit code.
pub fn render_main(args: &[String]) -> i32 {
    if args.iter().any(|a| a == "-h" || a == "--help") {
        println!("{RENDER_USAGE}");
        return 0;
    }
    match Args::parse(args, &[]).and_then(|a| render(&a)) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("lmp-rs render: error: {e}\n{RENDER_USAGE}");
            crate::diag::EXIT_ERROR
        }
    }
}
