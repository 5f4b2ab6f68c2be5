//! `dump ID group image N file color diameter [keywords]`: a picture of the atoms at each
//! snapshot, drawn by lmp-rs's own renderer (`io::raster`). The scene is LAMMPS's: its
//! camera (view θ φ, up, zoom and centre, the image spanning twice the longest box edge
//! at zoom 1), its default colours and diameters per type, a blue-to-red map for an
//! attribute, the box as yellow lines on black. The shading is lmp-rs's own, so the
//! pixels are not LAMMPS's. `dump movie` (dump_movie.rs) draws the same pictures.

use super::dump::DumpColumn;
use super::dump_movie::MovieSettings;
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal, parse_f64, parse_i64, parse_yes_no};
use crate::engine::Engine;
use crate::io::raster::{ImageFormat, Raster};
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Env, Word};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "image",
    Dump,
    Partial,
    "colour and diameter by type or attribute; size, view, zoom, center, up, box, shiny; \
         dump_modify acolor, adiam, backcolor, boxcolor, pad; PNG, JPEG, PPM; lmp-rs's own \
         shading (the same scene, not LAMMPS's pixels); bonds, axes, persp, ssao refused",
)];

/// What colours or sizes the atoms: their type's setting or a per-atom attribute.
#[derive(Clone, Debug, PartialEq)]
pub enum ByWhat {
    Type,
    Attribute(DumpColumn),
}

/// The picture settings of one `dump image`.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageSpec {
    pub color: ByWhat,
    pub diameter: ByWhat,
    /// `adiam D`: one diameter for every atom.
    pub adiam: Option<f64>,
    pub atoms: bool,
    pub width: usize,
    pub height: usize,
    /// View direction, radians: θ from +z, φ about z from +x.
    pub theta: f64,
    pub phi: f64,
    /// The point looked at, as fractions of the box.
    pub center: [f64; 3],
    pub up: [f64; 3],
    pub zoom: f64,
    /// `box yes D`: box lines of D times the shortest box edge.
    pub box_diam: Option<f64>,
    pub shiny: f64,
    /// Per type (index 0 unused).
    pub type_color: Vec<[f64; 3]>,
    pub type_diam: Vec<f64>,
    pub background: [f64; 3],
    pub box_color: [f64; 3],
    pub format: ImageFormat,
    /// `dump movie`: the frames go to ffmpeg.
    pub movie: Option<MovieSettings>,
}

/// LAMMPS's colour names that granular decks use (a subset of its X11 table).
fn color_by_name(name: &str) -> Option<[f64; 3]> {
    let rgb = |r: u8, g: u8, b: u8| Some([r as f64 / 255.0, g as f64 / 255.0, b as f64 / 255.0]);
    match name {
        "white" => rgb(255, 255, 255),
        "black" => rgb(0, 0, 0),
        "red" => rgb(255, 0, 0),
        "green" => rgb(0, 128, 0),
        "lime" => rgb(0, 255, 0),
        "blue" => rgb(0, 0, 255),
        "navy" => rgb(0, 0, 128),
        "yellow" => rgb(255, 255, 0),
        "gold" => rgb(255, 215, 0),
        "orange" => rgb(255, 165, 0),
        "aqua" | "cyan" => rgb(0, 255, 255),
        "magenta" | "fuchsia" => rgb(255, 0, 255),
        "purple" => rgb(128, 0, 128),
        "brown" => rgb(165, 42, 42),
        "pink" => rgb(255, 192, 203),
        "gray" | "grey" => rgb(128, 128, 128),
        "silver" => rgb(192, 192, 192),
        "maroon" => rgb(128, 0, 0),
        "olive" => rgb(128, 128, 0),
        "teal" => rgb(0, 128, 128),
        _ => None,
    }
}

/// LAMMPS's default colour of type `t`: red, green, blue, yellow, aqua, cyan, repeating.
fn default_type_color(t: usize) -> [f64; 3] {
    const ORDER: [&str; 6] = ["cyan", "red", "green", "blue", "yellow", "aqua"];
    color_by_name(ORDER[t % 6]).unwrap_or([1.0; 3])
}

impl Engine {
    /// `dump ... image|movie ...` (the common arguments are checked by `cmd_dump`).
    pub(super) fn parse_dump_image(
        &self,
        cmd: &Command,
        env: &Env,
    ) -> Result<ImageSpec, Diagnostic> {
        let style = cmd.arg(2, "dump style")?;
        let file = cmd.arg(4, "dump file name")?;
        let color_w = cmd.arg(5, "atom color setting (type or an attribute)")?;
        let diam_w = cmd.arg(6, "atom diameter setting (type or an attribute)")?;
        let by = |w: &Word| -> Result<ByWhat, Diagnostic> {
            if w.text == "type" {
                Ok(ByWhat::Type)
            } else if w.text == "element" {
                Err(err_at(
                    w,
                    "dump image element is not supported by lmp-rs yet",
                ))
            } else {
                Ok(ByWhat::Attribute(self.parse_dump_column(w, &env.vars)?))
            }
        };
        let ntypes = self.world.ntypes;
        let two_d = self.world.dimension == 2;
        let mut spec = ImageSpec {
            color: by(color_w)?,
            diameter: by(diam_w)?,
            adiam: None,
            atoms: true,
            width: 512,
            height: 512,
            theta: if two_d { 0.0 } else { 60f64.to_radians() },
            phi: if two_d { 0.0 } else { 30f64.to_radians() },
            center: [0.5; 3],
            up: if two_d {
                [0.0, 1.0, 0.0]
            } else {
                [0.0, 0.0, 1.0]
            },
            zoom: 1.0,
            box_diam: Some(0.02),
            shiny: 1.0,
            type_color: (0..=ntypes).map(default_type_color).collect(),
            type_diam: vec![1.0; ntypes + 1],
            background: [0.0; 3],
            box_color: [1.0, 1.0, 0.0],
            format: ImageFormat::from_name(&file.text),
            movie: None,
        };
        if style.text == "movie" {
            // ffmpeg reads PPM frames whatever the movie's suffix
            spec.format = ImageFormat::Ppm;
            spec.movie = Some(MovieSettings::default());
        }
        self.image_keywords(cmd, 7, &mut spec)?;
        Ok(spec)
    }

    /// The optional keywords of `dump image` from word `i` on.
    fn image_keywords(
        &self,
        cmd: &Command,
        mut i: usize,
        spec: &mut ImageSpec,
    ) -> Result<(), Diagnostic> {
        let bad = |w: &Word| illegal(cmd, w, "");
        let num = |k: usize| -> Result<f64, Diagnostic> {
            let w = cmd.arg(k, "dump image keyword value")?;
            if w.text.starts_with("v_") {
                return Err(err_at(
                    w,
                    "dump image settings from variables are not supported by lmp-rs yet",
                ));
            }
            parse_f64(w)
        };
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            match kw.text.as_str() {
                "atom" => {
                    spec.atoms = parse_yes_no(cmd, cmd.arg(i + 1, "atom value")?)?;
                    i += 2;
                }
                "adiam" => {
                    let d = num(i + 1)?;
                    if d <= 0.0 {
                        return Err(bad(&cmd.args[i + 1]));
                    }
                    spec.adiam = Some(d);
                    i += 2;
                }
                "size" => {
                    let (w, h) = (
                        parse_i64(cmd.arg(i + 1, "width")?)?,
                        parse_i64(cmd.arg(i + 2, "height")?)?,
                    );
                    // 65535: the largest JPEG, and far beyond any screen
                    if !(1..=65535).contains(&w) || !(1..=65535).contains(&h) {
                        return Err(bad(kw));
                    }
                    (spec.width, spec.height) = (w as usize, h as usize);
                    i += 3;
                }
                "view" => {
                    let theta = num(i + 1)?;
                    if !(0.0..=180.0).contains(&theta) {
                        return Err(err_at(&cmd.args[i + 1], "Invalid dump image theta value"));
                    }
                    spec.theta = theta.to_radians();
                    spec.phi = num(i + 2)?.to_radians();
                    i += 3;
                }
                "center" => {
                    let how = cmd.arg(i + 1, "center s or d")?;
                    if how.text != "s" && how.text != "d" {
                        return Err(bad(how));
                    }
                    spec.center = [num(i + 2)?, num(i + 3)?, num(i + 4)?];
                    i += 5;
                }
                "up" => {
                    spec.up = [num(i + 1)?, num(i + 2)?, num(i + 3)?];
                    i += 4;
                }
                "zoom" => {
                    let z = num(i + 1)?;
                    if z <= 0.0 {
                        return Err(bad(&cmd.args[i + 1]));
                    }
                    spec.zoom = z;
                    i += 2;
                }
                "box" => {
                    let on = parse_yes_no(cmd, cmd.arg(i + 1, "box yes or no")?)?;
                    let d = num(i + 2)?;
                    if d < 0.0 {
                        return Err(bad(&cmd.args[i + 2]));
                    }
                    spec.box_diam = on.then_some(d);
                    i += 3;
                }
                "shiny" => {
                    let s = num(i + 1)?;
                    if !(0.0..=1.0).contains(&s) {
                        return Err(bad(&cmd.args[i + 1]));
                    }
                    spec.shiny = s;
                    i += 2;
                }
                "bond" | "line" | "tri" | "body" | "fix" | "axes" | "subbox" | "ssao" | "persp" => {
                    return Err(err_at(
                        kw,
                        format!(
                            "dump image keyword {} is not supported by lmp-rs yet",
                            kw.text
                        ),
                    ))
                }
                _ => return Err(bad(kw)),
            }
        }
        Ok(())
    }

    /// `dump_modify` keywords of an image dump at word `i`: acolor, adiam, backcolor,
    /// boxcolor (and a movie's framerate, bitrate). Returns the words used, or None when `i` is none of them.
    pub(super) fn dump_modify_image(
        &mut self,
        di: usize,
        cmd: &Command,
        i: usize,
    ) -> Result<Option<usize>, Diagnostic> {
        let ntypes = self.world.ntypes;
        let Some(spec) = self.dumps.get_mut(di).and_then(|d| d.image.as_deref_mut()) else {
            return Ok(None);
        };
        let color = |w: &Word| {
            color_by_name(&w.text).ok_or_else(|| {
                err_at(
                    w,
                    format!("Invalid color {} in dump_modify command", w.text),
                )
            })
        };
        if let Some(movie) = spec.movie.as_mut() {
            if let Some(n) = super::dump_movie::modify(movie, cmd, i)? {
                return Ok(Some(n));
            }
        }
        let kw = &cmd.args[i];
        match kw.text.as_str() {
            "backcolor" => spec.background = color(cmd.arg(i + 1, "color")?)?,
            "boxcolor" => spec.box_color = color(cmd.arg(i + 1, "color")?)?,
            "acolor" | "adiam" => {
                let range = cmd.arg(i + 1, "atom types")?;
                let (lo, hi) = crate::engine::setup::args::type_range(range, ntypes)?;
                let v = cmd.arg(i + 2, "value")?;
                for t in lo..=hi {
                    if kw.text == "acolor" {
                        spec.type_color[t] = color(v)?;
                    } else {
                        let d = parse_f64(v)?;
                        if d <= 0.0 {
                            return Err(illegal(cmd, v, ""));
                        }
                        spec.type_diam[t] = d;
                    }
                }
                return Ok(Some(3));
            }
            _ => return Ok(None),
        }
        Ok(Some(2))
    }

    /// Draw image dump `di` for the current step and write it.
    pub(super) fn write_dump_image(
        &mut self,
        di: usize,
        vars: &mut Variables,
    ) -> Result<(), Diagnostic> {
        let raster = self.draw_image(di, vars)?;
        let step = self.world.ntimestep;
        let d = self
            .dumps
            .get_mut(di)
            .ok_or_else(|| Diagnostic::error("invalid dump"))?;
        d.last_dump = Some(step);
        if self.dry_run {
            return Ok(());
        }
        let format = d.image.as_ref().map_or(ImageFormat::Ppm, |s| s.format);
        let bytes = raster
            .encode(format)
            .map_err(|e| Diagnostic::error(format!("Cannot write dump image: {e}")))?;
        let Some(movie) = d.image.as_ref().and_then(|s| s.movie.as_ref()) else {
            return d.write_snapshot(step, &bytes);
        };
        if d.file.is_none() {
            d.file = Some(super::dump_movie::open_pipeline(&d.path, movie)?);
        }
        d.write_snapshot(step, &bytes).map_err(|e| {
            e.with_help("ffmpeg stopped reading the frames: its own message is printed above")
        })
    }

    /// The picture of image dump `di` now.
    fn draw_image(&mut self, di: usize, vars: &mut Variables) -> Result<Raster, Diagnostic> {
        let (spec, group) = {
            let d = self
                .dumps
                .get(di)
                .ok_or_else(|| Diagnostic::error("invalid dump"))?;
            let spec = d
                .image
                .as_deref()
                .cloned()
                .ok_or_else(|| Diagnostic::error("not an image dump"))?;
            (spec, d.group.clone())
        };
        let (domain, chosen) = self.dump_selection(&group, false)?;
        let attribute = |b: &ByWhat| match b {
            ByWhat::Attribute(c) => Some(c.clone()),
            ByWhat::Type => None,
        };
        let columns: Vec<DumpColumn> = [attribute(&spec.color), attribute(&spec.diameter)]
            .into_iter()
            .flatten()
            .collect();
        let inputs = self.column_inputs(&columns, vars)?;
        let value = |k: usize, i: usize| match &columns[k] {
            DumpColumn::Atom(f) => f.value(&self.world, i),
            DumpColumn::Scaled(a) => (self.world.atoms.x[i][*a] - domain.lo[*a]) / domain.len(*a),
            _ => inputs[k]
                .as_ref()
                .and_then(|v| v.get(i))
                .copied()
                .unwrap_or(0.0),
        };
        let a = &self.world.atoms;
        let color_col = matches!(spec.color, ByWhat::Attribute(_)).then_some(0);
        let diam_col = matches!(spec.diameter, ByWhat::Attribute(_)).then(|| columns.len() - 1);
        // the attribute's range over the drawn atoms: blue at its minimum, red at its maximum
        let (lo, hi) = color_col.map_or((0.0, 1.0), |k| {
            chosen
                .iter()
                .map(|&i| value(k, i))
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                })
        });
        let cam = Camera::new(&spec, &domain)?;
        let mut raster = Raster::new(spec.width, spec.height, spec.background);
        raster.shiny = spec.shiny;
        if spec.atoms {
            for &i in &chosen {
                let t = a.type_[i].min(spec.type_color.len().saturating_sub(1));
                let color = match color_col {
                    Some(k) => {
                        let f = if hi > lo {
                            (value(k, i) - lo) / (hi - lo)
                        } else {
                            0.0
                        };
                        let f = f.clamp(0.0, 1.0);
                        [f, 0.0, 1.0 - f]
                    }
                    None => spec.type_color[t],
                };
                let d = match (spec.adiam, diam_col) {
                    (Some(d), _) => d,
                    (None, Some(k)) => value(k, i),
                    (None, None) => spec.type_diam[t],
                };
                cam.sphere(&mut raster, a.x[i], d, color, true);
            }
        }
        if let Some(frac) = spec.box_diam {
            let dims = if self.world.dimension == 2 { 2 } else { 3 };
            let shortest = (0..dims)
                .map(|k| domain.len(k))
                .fold(f64::INFINITY, f64::min);
            cam.box_lines(
                &mut raster,
                domain.lo,
                domain.hi,
                frac * shortest,
                spec.box_color,
            );
        }
        Ok(raster)
    }
}

/// LAMMPS's orthographic camera: the picture plane's axes, its centre and the length of
/// one pixel.
struct Camera {
    /// Unit vector towards the viewer.
    dir: [f64; 3],
    right: [f64; 3],
    up: [f64; 3],
    center: [f64; 3],
    pixel: f64,
    half: [f64; 2],
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(v, v).sqrt();
    (n > 0.0 && n.is_finite()).then(|| [v[0] / n, v[1] / n, v[2] / n])
}

impl Camera {
    fn new(
        spec: &ImageSpec,
        domain: &crate::engine::state::system::Domain,
    ) -> Result<Camera, Diagnostic> {
        let up = unit(spec.up).ok_or_else(|| Diagnostic::error("Invalid image up vector"))?;
        let at = |theta: f64| {
            [
                theta.sin() * spec.phi.cos(),
                theta.sin() * spec.phi.sin(),
                theta.cos(),
            ]
        };
        let mut dir = at(spec.theta);
        // looking along the up vector: tilt the view a little, as LAMMPS does
        if dot(up, dir).abs() > 1.0 - 1e-6 {
            let eps = 1e-6;
            dir = at(if spec.theta >= std::f64::consts::PI {
                spec.theta - eps
            } else {
                spec.theta + eps
            });
        }
        let right =
            unit(cross(up, dir)).ok_or_else(|| Diagnostic::error("Invalid image up vector"))?;
        let cam_up =
            unit(cross(dir, right)).ok_or_else(|| Diagnostic::error("Invalid image up vector"))?;
        let center = [0, 1, 2].map(|k| domain.lo[k] + spec.center[k] * domain.len(k));
        // the picture's height spans twice the longest box edge at zoom 1
        let longest = (0..3).map(|k| 2.0 * domain.len(k)).fold(0.0, f64::max);
        let pixel = longest / spec.height as f64 / spec.zoom;
        Ok(Camera {
            dir,
            right,
            up: cam_up,
            center,
            pixel,
            half: [spec.width as f64 / 2.0, spec.height as f64 / 2.0],
        })
    }

    fn sphere(
        &self,
        raster: &mut Raster,
        x: [f64; 3],
        diameter: f64,
        color: [f64; 3],
        gloss: bool,
    ) {
        let rel = [0, 1, 2].map(|k| x[k] - self.center[k]);
        let px = dot(self.right, rel) / self.pixel + self.half[0];
        let py = dot(self.up, rel) / self.pixel + self.half[1];
        let depth = -dot(self.dir, rel);
        raster.sphere(
            px,
            py,
            0.5 * diameter / self.pixel,
            depth,
            0.5 * diameter,
            color,
            gloss,
        );
    }

    /// The box's twelve edges as rows of spheres of `diameter`, close enough to read as
    /// rods.
    fn box_lines(
        &self,
        raster: &mut Raster,
        lo: [f64; 3],
        hi: [f64; 3],
        diameter: f64,
        color: [f64; 3],
    ) {
        let corner = |m: usize| [0, 1, 2].map(|k| if m >> k & 1 == 1 { hi[k] } else { lo[k] });
        let step = (0.2 * diameter).max(0.25 * self.pixel);
        for m in 0..8usize {
            for k in 0..3 {
                if m >> k & 1 == 1 {
                    continue;
                }
                let (a, b) = (corner(m), corner(m | 1 << k));
                let len = b[k] - a[k];
                // at most ~4 samples per pixel of the edge and never an unbounded loop
                let n = ((len / step).ceil() as usize).clamp(1, 100_000);
                for s in 0..=n {
                    let mut p = a;
                    p[k] += len * s as f64 / n as f64;
                    self.sphere(raster, p, diameter, color, false);
                }
            }
        }
    }
}
