//! Line/scatter charts and atom snapshots drawn with plotters into an RGB buffer, written
//! as PNG with the `png` crate. Text uses the bundled DejaVu Sans subset (ASCII, Greek,
//! a few math signs), registered with plotters' ab_glyph font table on first use.

use super::PlotError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::Once;

const FONT_BYTES: &[u8] = include_bytes!("DejaVuSans-subset.ttf");
pub const FONT: &str = "sans-serif";

static FONT_INIT: Once = Once::new();

pub fn register_font() {
    FONT_INIT.call_once(|| {
        // The bundled file is known-good; a failure would only lose the text.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// How one series is drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum Mark {
    Line { width: u32 },
    Dashed { width: u32 },
    Dots { radius: u32 },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: Option<String>,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    /// Per-point colours (scatter coloured by a value); overrides `color` for the marks.
    pub colors: Option<Vec<RGBColor>>,
    pub mark: Mark,
}

impl Series {
    pub fn line(label: &str, points: Vec<(f64, f64)>, color: RGBColor) -> Series {
        Series {
            label: (!label.is_empty()).then(|| label.to_string()),
            points,
            color,
            colors: None,
            mark: Mark::Line { width: 2 },
        }
    }
}

/// One chart panel.
#[derive(Clone, Default)]
pub struct Chart {
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    /// Plot log10(y) and label the axis in powers of ten; points with y <= 0 are dropped.
    pub logy: bool,
    pub logx: bool,
    pub series: Vec<Series>,
    /// Fixed ranges (else from the data, with 4% padding).
    pub xrange: Option<(f64, f64)>,
    pub yrange: Option<(f64, f64)>,
    /// Where the legend goes (default upper left).
    pub legend: Option<SeriesLabelPosition>,
    /// Text labels at data points (x, y, text), drawn just right of the point.
    pub notes: Vec<(f64, f64, String)>,
}

fn padded(lo: f64, hi: f64, log: bool) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi <= lo {
        let d = if lo == 0.0 || log {
            1.0
        } else {
            lo.abs() * 0.1
        };
        return (lo - d, hi + d);
    }
    let d = 0.04 * (hi - lo);
    (lo - d, hi + d)
}

/// A tick's text. `span` is the axis length: a tick within 1e-9 of it from zero is zero
/// (plotters' steps accumulate rounding, which printed 8.7e-19 for the first tick).
fn tick_label(v: f64, log: bool, span: f64) -> String {
    let v = if !log && v.abs() <= 1e-9 * span.abs() {
        0.0
    } else {
        v
    };
    if log {
        if (v - v.round()).abs() < 1e-9 {
            return format!("1e{}", v.round() as i64);
        }
        return format!("{:.2e}", 10f64.powf(v));
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        format!("{v:.1e}")
    } else {
        // enough decimals for the tick spacing plotters picks (at least 3 significant)
        let dec = (2.0 - a.log10().floor()).clamp(0.0, 6.0) as usize;
        let s = format!("{v:.dec$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

fn to_plot(p: (f64, f64), c: &Chart) -> Option<(f64, f64)> {
    let x = if c.logx {
        (p.0 > 0.0).then(|| p.0.log10())?
    } else {
        p.0
    };
    let y = if c.logy {
        (p.1 > 0.0).then(|| p.1.log10())?
    } else {
        p.1
    };
    (x.is_finite() && y.is_finite()).then_some((x, y))
}

/// The corner whose legend box (about a third of the width, a line per label) covers
/// the fewest data points, so that the legend does not hide the curves.
fn emptiest_corner(
    pts: &[Vec<(f64, f64)>],
    xr: [f64; 2],
    yr: [f64; 2],
    labels: usize,
) -> SeriesLabelPosition {
    let (w, h) = (xr[1] - xr[0], yr[1] - yr[0]);
    let box_w = 0.38 * w;
    let box_h = (0.08 * labels as f64 + 0.04).min(0.9) * h;
    let corners = [
        (SeriesLabelPosition::UpperLeft, xr[0], yr[1] - box_h),
        (
            SeriesLabelPosition::UpperRight,
            xr[1] - box_w,
            yr[1] - box_h,
        ),
        (SeriesLabelPosition::LowerLeft, xr[0], yr[0]),
        (SeriesLabelPosition::LowerRight, xr[1] - box_w, yr[0]),
    ];
    let covered = |bx: f64, by: f64| {
        pts.iter()
            .flatten()
            .filter(|(x, y)| (bx..=bx + box_w).contains(x) && (by..=by + box_h).contains(y))
            .count()
    };
    // the first corner with the fewest points (upper left on a tie, as before)
    let mut best = (usize::MAX, SeriesLabelPosition::UpperLeft);
    for (pos, bx, by) in corners {
        let n = covered(bx, by);
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

/// Draw `chart` on `area`. Errors are plotters' drawing errors as text.
pub fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<(), PlotError> {
    register_font();
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let pts: Vec<Vec<(f64, f64)>> = chart
        .series
        .iter()
        .map(|s| s.points.iter().filter_map(|&p| to_plot(p, chart)).collect())
        .collect();
    let all = pts.iter().flatten();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let tr = |v: f64, log: bool| if log { v.max(1e-300).log10() } else { v };
    let (x0, x1) = match chart.xrange {
        Some((a, b)) => (tr(a, chart.logx), tr(b, chart.logx)),
        None => padded(x0, x1, chart.logx),
    };
    let (y0, y1) = match chart.yrange {
        Some((a, b)) => (tr(a, chart.logy), tr(b, chart.logy)),
        None => padded(y0, y1, chart.logy),
    };
    let (w, h) = area.dim_in_pixel();
    let font = (h / 28).clamp(11, 20);
    let mut cc = ChartBuilder::on(area)
        .caption(&chart.title, (FONT, font + 2))
        .margin(8)
        .x_label_area_size(font * 3)
        .y_label_area_size((w / 9).clamp(40, font * 5))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let (logx, logy) = (chart.logx, chart.logy);
    let xf = move |v: &f64| tick_label(*v, logx, x1 - x0);
    let yf = move |v: &f64| tick_label(*v, logy, y1 - y0);
    cc.configure_mesh()
        .x_desc(chart.xlabel.as_str())
        .y_desc(chart.ylabel.as_str())
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style((FONT, font))
        .axis_desc_style((FONT, font + 1))
        .light_line_style(WHITE)
        .x_labels(6)
        .y_labels(6)
        .draw()
        .map_err(err)?;
    for (x, y, text) in &chart.notes {
        if let Some(q) = to_plot((*x, *y), chart) {
            let style = (FONT, font - 2).into_font().color(&BLACK);
            cc.draw_series(std::iter::once(
                EmptyElement::at(q) + Text::new(text.clone(), (7, -6), style),
            ))
            .map_err(err)?;
        }
    }
    let mut any_label = false;
    for (s, p) in chart.series.iter().zip(&pts) {
        let color = s.color;
        let anno = match &s.mark {
            Mark::Line { width } => cc
                .draw_series(LineSeries::new(p.clone(), color.stroke_width(*width)))
                .map_err(err)?,
            Mark::Dashed { width } => cc
                .draw_series(DashedLineSeries::new(
                    p.clone(),
                    8,
                    5,
                    color.stroke_width(*width),
                ))
                .map_err(err)?,
            Mark::Dots { radius } => {
                let r = *radius;
                let colors: Vec<RGBColor> = match &s.colors {
                    // keep colours aligned with the points that survived to_plot
                    Some(c) => s
                        .points
                        .iter()
                        .zip(c)
                        .filter(|(q, _)| to_plot(**q, chart).is_some())
                        .map(|(_, c)| *c)
                        .collect(),
                    None => vec![color; p.len()],
                };
                cc.draw_series(
                    p.iter()
                        .zip(colors)
                        .map(|(&q, c)| Circle::new(q, r, c.filled())),
                )
                .map_err(err)?
            }
        };
        if let Some(l) = &s.label {
            any_label = true;
            anno.label(l.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3))
            });
        }
    }
    if any_label {
        cc.configure_series_labels()
            .label_font((FONT, font))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(chart.legend.clone().unwrap_or_else(|| {
                let labelled = chart.series.iter().filter(|s| s.label.is_some()).count();
                emptiest_corner(&pts, [x0, x1], [y0, y1], labelled)
            }))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// An RGB image being drawn; `save` writes it as PNG.
pub struct Canvas {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

impl Canvas {
    pub fn new(width: u32, height: u32) -> Canvas {
        Canvas {
            width,
            height,
            rgb: vec![255; width as usize * height as usize * 3],
        }
    }

    /// Run `f` on a white drawing area covering the canvas.
    pub fn draw(
        &mut self,
        f: impl FnOnce(&DrawingArea<BitMapBackend, Shift>) -> Result<(), PlotError>,
    ) -> Result<(), PlotError> {
        let (w, h) = (self.width, self.height);
        let root = BitMapBackend::with_buffer(&mut self.rgb, (w, h)).into_drawing_area();
        f(&root)?;
        root.present().map_err(|e| e.to_string().into())
    }

    pub fn save(&self, path: &str) -> Result<(), PlotError> {
        write_png(path, self.width, self.height, &self.rgb)
    }
}

pub fn write_png(path: &str, width: u32, height: u32, rgb: &[u8]) -> Result<(), PlotError> {
    let file = std::fs::File::create(path).map_err(|e| format!("cannot create {path}: {e}"))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    // figures are committed: small files matter more than encoding time
    enc.set_compression(png::Compression::Best);
    enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut w = enc.write_header().map_err(|e| format!("{path}: {e}"))?;
    w.write_image_data(rgb)
        .map_err(|e| format!("{path}: {e}"))?;
    w.finish().map_err(|e| format!("{path}: {e}").into())
}

/// Colour of the i-th of n series: a blue-to-red ramp (HSL hue 240 -> 0).
pub fn ramp(i: usize, n: usize) -> RGBColor {
    let f = if n > 1 {
        i as f64 / (n - 1) as f64
    } else {
        0.0
    };
    hsl_to_rgb(240.0 * (1.0 - f), 0.85, 0.45)
}

fn hsl_to_rgb(h: f64, s: f64, l: f64) -> RGBColor {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = h / 60.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let u = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    RGBColor(u(r), u(g), u(b))
}

/// Continuous colour map for a value in [0, 1] (dark blue -> yellow, viridis-like ends).
pub fn colormap(f: f64) -> RGBColor {
    let f = if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let stops = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let p = f * (stops.len() - 1) as f64;
    let i = (p.floor() as usize).min(stops.len() - 2);
    let t = p - i as f64;
    let (a, b) = (stops[i], stops[i + 1]);
    let mix = |x: f64, y: f64| (x + t * (y - x)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tick_at_rounding_distance_from_zero_reads_0() {
        assert_eq!(tick_label(8.7e-19, false, 0.5), "0");
        assert_eq!(tick_label(0.1, false, 0.5), "0.1");
        // a tick that is small but not small against the axis stays
        assert_eq!(tick_label(1e-12, false, 1e-11), "1.0e-12");
    }

    #[test]
    fn the_legend_goes_to_the_corner_without_data() {
        // a rising line: upper left and lower right are empty, upper left wins the tie
        let rising: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64, i as f64)).collect();
        let at = |pts: Vec<(f64, f64)>| emptiest_corner(&[pts], [0.0, 100.0], [0.0, 100.0], 1);
        assert_eq!(at(rising.clone()), SeriesLabelPosition::UpperLeft);
        // a falling line: the upper left is full, the upper right empty
        let falling: Vec<(f64, f64)> = rising.iter().map(|&(x, y)| (x, 100.0 - y)).collect();
        assert_eq!(at(falling), SeriesLabelPosition::UpperRight);
        // a curve near the top everywhere: a lower corner
        let high: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64, 95.0)).collect();
        assert_eq!(at(high), SeriesLabelPosition::LowerLeft);
    }
}
