//! 2-D atom snapshots: one disc per atom, coloured by a per-atom value.

use super::chart::{colormap, FONT};
use super::PlotError;
use crate::io::read_dump::Frame;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Colour of atoms whose value equals the discrete target (the paper's Z = 6).
pub const MATCH_COLOR: RGBColor = RGBColor(255, 236, 139);
/// Colour of every other atom (Z != 6).
pub const OTHER_COLOR: RGBColor = RGBColor(214, 39, 40);
const OUTLINE: RGBColor = RGBColor(90, 90, 90);

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Coloring {
    /// Light yellow where the value equals `target` (to within 0.5), red elsewhere.
    Discrete { target: f64 },
    /// A colour ramp from `lo` to `hi`.
    Continuous { lo: f64, hi: f64 },
}

/// Atom positions, sizes and colour values of one frame, with its box (x, y bounds).
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub diameter: Vec<f64>,
    pub value: Vec<f64>,
    pub xbounds: [f64; 2],
    pub ybounds: [f64; 2],
}

impl Snapshot {
    /// Take x, y, the colour column and the size (a `diameter` or `radius` column if the
    /// dump has one, else `diameter`) from a dump frame.
    pub fn from_frame(
        frame: &Frame,
        color_col: &str,
        diameter: Option<f64>,
    ) -> Result<Snapshot, PlotError> {
        let col = |name: &str| {
            frame.column(name).ok_or_else(|| {
                format!(
                    "dump frame {} has no column {name:?} (has {})",
                    frame.timestep,
                    frame.columns.join(" ")
                )
            })
        };
        let (ix, iy, ic) = (col("x")?, col("y")?, col(color_col)?);
        // diameter from a column (index, factor) or the given constant
        let size_col = match (frame.column("diameter"), frame.column("radius")) {
            (Some(i), _) => Some((i, 1.0)),
            (None, Some(i)) => Some((i, 2.0)),
            (None, None) => None,
        };
        if size_col.is_none() && diameter.is_none() {
            return Err("the dump has no diameter or radius column: give --diameter".into());
        }
        let size = |r: &[f64]| match size_col {
            Some((i, f)) => f * r[i],
            None => diameter.unwrap_or(f64::NAN),
        };
        let (Some(bx), Some(by)) = (frame.bounds.first(), frame.bounds.get(1)) else {
            return Err(format!("dump frame {} has no x/y box bounds", frame.timestep).into());
        };
        let extent = |b: &[f64; 2]| b[1] - b[0];
        if !(extent(bx) > 0.0
            && extent(by) > 0.0
            && extent(bx).is_finite()
            && extent(by).is_finite())
        {
            return Err(format!(
                "dump frame {} has an empty or non-finite x/y box",
                frame.timestep
            )
            .into());
        }
        let mut s = Snapshot {
            x: Vec::new(),
            y: Vec::new(),
            diameter: Vec::new(),
            value: Vec::new(),
            xbounds: *bx,
            ybounds: *by,
        };
        for r in &frame.rows {
            // rows were checked against the column count by the dump reader
            s.x.push(r[ix]);
            s.y.push(r[iy]);
            s.value.push(r[ic]);
            s.diameter.push(size(r));
        }
        Ok(s)
    }

    fn value_range(&self) -> (f64, f64) {
        let f = self.value.iter().copied().filter(|v| v.is_finite());
        let lo = f.clone().fold(f64::INFINITY, f64::min);
        let hi = f.fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }

    /// The default continuous colouring over the frame's value range.
    pub fn auto_coloring(&self) -> Coloring {
        let (lo, hi) = self.value_range();
        Coloring::Continuous { lo, hi }
    }
}

/// Pixel layout of a snapshot on an area: box corner, scale (pixels per length unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    pub left: f64,
    pub top: f64,
    pub scale: f64,
    pub title_h: u32,
}

impl Layout {
    /// Fit the box into w x h pixels with a margin that keeps edge discs inside.
    pub fn fit(s: &Snapshot, w: u32, h: u32, title: bool) -> Layout {
        let lx = (s.xbounds[1] - s.xbounds[0]).abs().max(f64::MIN_POSITIVE);
        let ly = (s.ybounds[1] - s.ybounds[0]).abs().max(f64::MIN_POSITIVE);
        let dmax = s
            .diameter
            .iter()
            .copied()
            .filter(|d| d.is_finite())
            .fold(0.0, f64::max);
        let title_h = if title { (w / 24).clamp(14, 30) } else { 0 };
        // margin of half a diameter plus 4 px, in a scale that depends on the margin
        let avail_w = w as f64 - 8.0;
        let avail_h = (h as f64 - title_h as f64 - 8.0).max(1.0);
        let scale = (avail_w / (lx + dmax)).min(avail_h / (ly + dmax)).max(0.0);
        let m = 4.0 + 0.5 * dmax * scale;
        let left = m + 0.5 * (avail_w - (lx + dmax) * scale);
        let top = title_h as f64 + m;
        Layout {
            left,
            top,
            scale,
            title_h,
        }
    }

    pub fn to_pixel(&self, s: &Snapshot, x: f64, y: f64) -> (i32, i32) {
        let px = self.left + (x - s.xbounds[0]) * self.scale;
        let py = self.top + (s.ybounds[1] - y) * self.scale;
        (px.round() as i32, py.round() as i32)
    }
}

pub fn atom_color(v: f64, c: Coloring) -> RGBColor {
    match c {
        Coloring::Discrete { target } => {
            if (v - target).abs() < 0.5 {
                MATCH_COLOR
            } else {
                OTHER_COLOR
            }
        }
        Coloring::Continuous { lo, hi } => {
            let f = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
            colormap(f)
        }
    }
}

/// Draw the snapshot on `area` (pixel coordinates), box outline and optional title.
pub fn draw_snapshot<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Snapshot,
    coloring: Coloring,
    title: &str,
) -> Result<Layout, PlotError> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (w, h) = area.dim_in_pixel();
    let lay = Layout::fit(s, w, h, !title.is_empty());
    if !title.is_empty() {
        super::chart::register_font();
        let size = (lay.title_h as f64 * 0.75).max(10.0);
        area.draw(&Text::new(
            title.to_string(),
            (6, 2),
            (FONT, size).into_font().color(&BLACK),
        ))
        .map_err(err)?;
    }
    let (x0, y1) = lay.to_pixel(s, s.xbounds[0], s.ybounds[0]);
    let (x1, y0) = lay.to_pixel(s, s.xbounds[1], s.ybounds[1]);
    area.draw(&Rectangle::new(
        [(x0, y0), (x1, y1)],
        RGBColor(160, 160, 160).stroke_width(1),
    ))
    .map_err(err)?;
    for i in 0..s.x.len() {
        let (x, y, d) = (s.x[i], s.y[i], s.diameter[i]);
        if !(x.is_finite() && y.is_finite() && d.is_finite()) {
            continue;
        }
        let c = lay.to_pixel(s, x, y);
        let r = (0.5 * d * lay.scale).round().max(1.0) as u32;
        area.draw(&Circle::new(
            c,
            r,
            atom_color(s.value[i], coloring).filled(),
        ))
        .map_err(err)?;
        if r >= 4 {
            area.draw(&Circle::new(c, r, OUTLINE.stroke_width(1)))
                .map_err(err)?;
        }
    }
    Ok(lay)
}

/// Pick a frame: "last", "first", or a timestep (the frame with exactly that step).
pub fn select_frame<'a>(frames: &'a [Frame], which: &str) -> Result<&'a Frame, PlotError> {
    match which {
        "last" => frames.last().ok_or_else(|| "the dump has no frames".into()),
        "first" => frames
            .first()
            .ok_or_else(|| "the dump has no frames".into()),
        s => {
            let step: i64 = s
                .parse()
                .map_err(|_| format!("--frame wants a timestep, 'first' or 'last', got {s:?}"))?;
            frames.iter().find(|f| f.timestep == step).ok_or_else(|| {
                let steps: Vec<String> = frames
                    .iter()
                    .take(8)
                    .map(|f| f.timestep.to_string())
                    .collect();
                format!(
                    "no frame at timestep {step} (frames at {} ...)",
                    steps.join(", ")
                )
                .into()
            })
        }
    }
}
