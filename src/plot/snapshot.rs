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

/// Which plane of a 3-D dump a snapshot shows, and which slab of the third axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The horizontal and vertical axes (0 x, 1 y, 2 z) of the picture.
    pub axes: [usize; 2],
    /// Only atoms whose coordinate along the third axis lies in `[lo, hi]`.
    pub slab: Option<[f64; 2]>,
}

impl View {
    /// The x-y plane, every atom: a 2-D deck's picture.
    pub const TOP: View = View {
        axes: [0, 1],
        slab: None,
    };

    /// `--plane xy|xz|yz` and `--slab lo:hi`.
    pub fn parse(plane: Option<&str>, slab: Option<&str>) -> Result<View, PlotError> {
        let axes = match plane.unwrap_or("xy") {
            "xy" => [0, 1],
            "xz" => [0, 2],
            "yz" => [1, 2],
            p => return Err(format!("--plane wants xy, xz or yz, got {p:?}").into()),
        };
        let slab = match slab {
            None => None,
            Some(s) => {
                let bad = || format!("--slab wants lo:hi (two numbers, lo < hi), got {s:?}");
                let (lo, hi) = s.split_once(':').ok_or_else(bad)?;
                let (lo, hi): (f64, f64) = (
                    lo.trim().parse().map_err(|_| bad())?,
                    hi.trim().parse().map_err(|_| bad())?,
                );
                if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
                    return Err(bad().into());
                }
                Some([lo, hi])
            }
        };
        Ok(View { axes, slab })
    }

    /// The axis across the picture, which the slab selects on.
    fn depth(&self) -> usize {
        3 - self.axes[0] - self.axes[1]
    }
}

/// Atom positions, sizes and colour values of one frame in the picture's plane, with
/// its box (horizontal and vertical bounds) and which of the two axes are periodic.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub diameter: Vec<f64>,
    pub value: Vec<f64>,
    pub xbounds: [f64; 2],
    pub ybounds: [f64; 2],
    pub periodic: [bool; 2],
}

impl Snapshot {
    /// Take the view's two coordinates, the colour column and the size (a `diameter` or
    /// `radius` column if the dump has one, else `diameter`) from a dump frame. Periodic
    /// coordinates are wrapped into the box.
    pub fn from_frame(
        frame: &Frame,
        color_col: &str,
        diameter: Option<f64>,
        view: View,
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
        const NAMES: [&str; 3] = ["x", "y", "z"];
        let [ha, va] = view.axes;
        let (ix, iy, ic) = (col(NAMES[ha])?, col(NAMES[va])?, col(color_col)?);
        let depth = match view.slab {
            Some(_) => Some(col(NAMES[view.depth()])?),
            None => None,
        };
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
        let (Some(bx), Some(by)) = (frame.bounds.get(ha), frame.bounds.get(va)) else {
            return Err(format!(
                "dump frame {} has no {}/{} box bounds",
                frame.timestep, NAMES[ha], NAMES[va]
            )
            .into());
        };
        let extent = |b: &[f64; 2]| b[1] - b[0];
        if !(extent(bx) > 0.0
            && extent(by) > 0.0
            && extent(bx).is_finite()
            && extent(by).is_finite())
        {
            return Err(format!(
                "dump frame {} has an empty or non-finite {}/{} box",
                frame.timestep, NAMES[ha], NAMES[va]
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
            periodic: [ha, va].map(|a| frame.periodic.get(a).copied().unwrap_or(false)),
        };
        let wrap = |v: f64, b: &[f64; 2], periodic: bool| {
            if periodic && v.is_finite() {
                b[0] + (v - b[0]).rem_euclid(b[1] - b[0])
            } else {
                v
            }
        };
        for r in &frame.rows {
            // rows were checked against the column count by the dump reader
            if let (Some(k), Some([lo, hi])) = (depth, view.slab) {
                if !(lo..=hi).contains(&r[k]) {
                    continue;
                }
            }
            s.x.push(wrap(r[ix], bx, s.periodic[0]));
            s.y.push(wrap(r[iy], by, s.periodic[1]));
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
/// A disc that crosses a periodic face is drawn on both sides and cut at the faces.
pub fn draw_snapshot<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Snapshot,
    coloring: Coloring,
    title: &str,
) -> Result<Layout, PlotError> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (w, h) = area.dim_in_pixel();
    let lay = Layout::fit(s, w, h, !title.is_empty());
    let len = [s.xbounds[1] - s.xbounds[0], s.ybounds[1] - s.ybounds[0]];
    for i in 0..s.x.len() {
        let (x, y, d) = (s.x[i], s.y[i], s.diameter[i]);
        if !(x.is_finite() && y.is_finite() && d.is_finite()) {
            continue;
        }
        let r = (0.5 * d * lay.scale).round().max(1.0) as u32;
        let color = atom_color(s.value[i], coloring);
        // the periodic images that overlap the box: shifts of -1, 0 or +1 box lengths
        let shifts = |v: f64, b: &[f64; 2], axis: usize| {
            let mut k = vec![0.0];
            if s.periodic[axis] {
                if v - 0.5 * d < b[0] {
                    k.push(len[axis]);
                }
                if v + 0.5 * d > b[1] {
                    k.push(-len[axis]);
                }
            }
            k
        };
        for dx in shifts(x, &s.xbounds, 0) {
            for dy in shifts(y, &s.ybounds, 1) {
                let c = lay.to_pixel(s, x + dx, y + dy);
                area.draw(&Circle::new(c, r, color.filled())).map_err(err)?;
                if r >= 4 {
                    area.draw(&Circle::new(c, r, OUTLINE.stroke_width(1)))
                        .map_err(err)?;
                }
            }
        }
    }
    let (x0, y1) = lay.to_pixel(s, s.xbounds[0], s.ybounds[0]);
    let (x1, y0) = lay.to_pixel(s, s.xbounds[1], s.ybounds[1]);
    // cut what sticks out of a periodic face (its image is drawn inside the other face)
    let (wi, hi) = (w as i32, h as i32);
    let mut cuts = Vec::new();
    if s.periodic[0] {
        cuts.push([(0, 0), (x0 - 1, hi)]);
        cuts.push([(x1 + 1, 0), (wi, hi)]);
    }
    if s.periodic[1] {
        cuts.push([(0, 0), (wi, y0 - 1)]);
        cuts.push([(0, y1 + 1), (wi, hi)]);
    }
    for c in cuts {
        area.draw(&Rectangle::new(c, WHITE.filled())).map_err(err)?;
    }
    area.draw(&Rectangle::new(
        [(x0, y0), (x1, y1)],
        RGBColor(160, 160, 160).stroke_width(1),
    ))
    .map_err(err)?;
    if !title.is_empty() {
        draw_title(area, title, lay.title_h, w)?;
    }
    Ok(lay)
}

/// The title in the band above the box, its size lowered until it fits the width.
fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    band: u32,
    width: u32,
) -> Result<(), PlotError> {
    super::chart::register_font();
    let mut size = (band as f64 * 0.75).max(8.0);
    let fits = |size: f64| {
        area.estimate_text_size(title, &(FONT, size).into_text_style(area))
            // the estimate runs short of the drawn width by up to ~10 %
            .map_or(true, |(tw, th)| {
                tw + tw / 6 + 12 <= width && th + 2 <= band.max(10)
            })
    };
    while size > 6.0 && !fits(size) {
        size -= 1.0;
    }
    let th = area
        .estimate_text_size(title, &(FONT, size).into_text_style(area))
        .map_or(size as u32, |(_, th)| th);
    let top = (band.saturating_sub(th) / 2) as i32;
    area.draw(&Text::new(
        title.to_string(),
        (6, top),
        (FONT, size).into_font().color(&BLACK),
    ))
    .map_err(|e| e.to_string())?;
    Ok(())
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
