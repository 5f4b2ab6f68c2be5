//! Parsing `region ID style args... [keywords]`: the style table, the keywords, the
//! shape parameters (scaled by the lattice unless `units box`).
//!
//! Order of checks, as LAMMPS: the style and its parameter count, then the keywords (the
//! scale they set applies to the shape), then the motion, then the shape's numbers.

use super::{Motion, Region, Rotation, Shape, BIG};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal, parse_f64, parse_i64};
use crate::engine::state::system::Domain;
use crate::script::command::{Command, Word};

/// What a shape parser sees: the command, its style word, the lattice scale, the box.
pub(super) struct ShapeArgs<'a> {
    cmd: &'a Command,
    style: &'a Word,
    pub(super) scale: [f64; 3],
    pub(super) domain: Option<&'a Domain>,
}

impl ShapeArgs<'_> {
    /// Shape parameter `k` (argument 2 + k).
    pub(super) fn a(&self, k: usize) -> &Word {
        &self.cmd.args[2 + k]
    }
}

type ShapeParser = fn(&ShapeArgs) -> Result<Shape, Diagnostic>;

/// The region styles with a fixed parameter count, paired with their parsers (the rows
/// are [`super::REGISTRY`]; union and intersect, with a count, are parsed apart).
const STYLES: &[(&str, usize, ShapeParser)] = &[
    ("block", 6, block),
    ("sphere", 4, sphere),
    ("cylinder", 6, cylinder),
    ("cone", 7, super::cone::parse),
    ("plane", 6, plane),
];

/// The keywords after the shape parameters.
struct Options<'a> {
    interior: bool,
    lattice_units: bool,
    moving: bool,
    vars: [Option<String>; 3],
    rotation: Option<(String, [f64; 3], [f64; 3], &'a Word)>,
    open: [bool; 6],
}

impl Region {
    /// Parse `region ID style args... [units box|lattice] [side in|out] [move ...]
    /// [rotate ...]`.
    pub fn from_command(
        cmd: &Command,
        spacing: [f64; 3],
        domain: Option<&Domain>,
        existing: &[Region],
    ) -> Result<Self, Diagnostic> {
        let id = cmd.arg(0, "region ID")?;
        let style = cmd.arg(1, "region style")?;
        let mut subs: Vec<Region> = Vec::new();
        let fixed = STYLES.iter().find(|(name, _, _)| *name == style.text);
        let nshape = match (fixed, style.text.as_str()) {
            (Some(&(_, n, _)), _) => n,
            (None, "union" | "intersect") => {
                subs = sub_regions(cmd, style, existing)?;
                1 + subs.len()
            }
            (None, "none") => return Err(err_at(style, "Unrecognized region style 'none'")),
            (None, "prism" | "ellipsoid") => {
                return Err(err_at(
                    style,
                    format!("Region style {} is not supported by lmp-rs yet", style.text),
                ))
            }
            (None, other) => {
                return Err(crate::registry::names::style_diagnostic(
                    style.span,
                    crate::registry::Kind::Region,
                    other,
                    format!("Region style {other} is not supported by lmp-rs yet"),
                ))
            }
        };
        for k in 0..nshape {
            cmd.arg(2 + k, "region parameters")?;
        }
        let o = options(cmd, style, 2 + nshape)?;
        if (o.moving || o.rotation.is_some())
            && matches!(style.text.as_str(), "union" | "intersect")
        {
            return Err(err_at(style, "Region union or intersect cannot be dynamic"));
        }
        let scale = if o.lattice_units { spacing } else { [1.0; 3] };
        let motion = motion(o.moving, o.vars, o.rotation, scale)?;
        let shape = match fixed {
            Some(&(_, _, parse)) => parse(&ShapeArgs {
                cmd,
                style,
                scale,
                domain,
            })?,
            None if style.text == "union" => Shape::Union(subs),
            None => Shape::Intersect(subs),
        };
        Ok(Region {
            id: id.text.clone(),
            style: style.text.clone(),
            shape,
            interior: o.interior,
            motion,
            open: o.open,
        })
    }
}

/// `union|intersect N reg1 reg2 ...`: copies of the (static) sub-regions.
fn sub_regions(
    cmd: &Command,
    style: &Word,
    existing: &[Region],
) -> Result<Vec<Region>, Diagnostic> {
    let nw = cmd.arg(2, "number of sub-regions")?;
    let n = parse_i64(nw)?;
    if n < 2 {
        return Err(illegal(cmd, nw, "needs at least 2 sub-regions"));
    }
    let mut subs = Vec::with_capacity(n as usize);
    for k in 0..n as usize {
        let w = cmd.arg(3 + k, "sub-region ID")?;
        let r = existing
            .iter()
            .find(|r| r.id == w.text)
            .ok_or_else(|| err_at(w, format!("Region {} region ID does not exist", style.text)))?;
        // a dynamic sub-region's copy moves with it: the wall feeds its variables
        subs.push(r.clone());
    }
    Ok(subs)
}

/// The keywords from argument `first` on.
fn options<'a>(cmd: &'a Command, style: &Word, first: usize) -> Result<Options<'a>, Diagnostic> {
    let mut o = Options {
        interior: true,
        lattice_units: true,
        moving: false,
        vars: [None, None, None],
        rotation: None,
        open: [false; 6],
    };
    let mut i = first;
    let var_name = |w: &Word| -> Result<String, Diagnostic> {
        match w.text.strip_prefix("v_") {
            Some(n) => Ok(n.to_string()),
            None => Err(illegal(cmd, w, "motion values must be v_name")),
        }
    };
    while i < cmd.args.len() {
        let kw = &cmd.args[i];
        match kw.text.as_str() {
            "units" => {
                let v = cmd.arg(i + 1, "units value")?;
                o.lattice_units = match v.text.as_str() {
                    "box" => false,
                    "lattice" => true,
                    _ => return Err(illegal(cmd, v, "units must be box or lattice")),
                };
                i += 2;
            }
            "side" => {
                let v = cmd.arg(i + 1, "side value")?;
                o.interior = match v.text.as_str() {
                    "in" => true,
                    "out" => false,
                    _ => return Err(illegal(cmd, v, "side must be in or out")),
                };
                i += 2;
            }
            "move" => {
                for (d, slot) in o.vars.iter_mut().enumerate() {
                    let w = cmd.arg(i + 1 + d, "move variable (v_name or NULL)")?;
                    if w.text != "NULL" {
                        *slot = Some(var_name(w)?);
                    }
                }
                o.moving = true;
                i += 4;
            }
            "rotate" => {
                let w = cmd.arg(i + 1, "rotate variable")?;
                let var = var_name(w)?;
                let mut p = [0.0; 3];
                let mut a = [0.0; 3];
                for d in 0..3 {
                    p[d] = parse_f64(cmd.arg(i + 2 + d, "rotation point")?)?;
                }
                for d in 0..3 {
                    a[d] = parse_f64(cmd.arg(i + 5 + d, "rotation axis")?)?;
                }
                o.rotation = Some((var, p, a, kw));
                i += 8;
            }
            "open" => {
                let v = cmd.arg(i + 1, "face index (1-6)")?;
                let f = parse_i64(v)?;
                if !(1..=6).contains(&f) {
                    return Err(illegal(cmd, v, "face index must be 1-6"));
                }
                if matches!(style.text.as_str(), "union" | "intersect") {
                    return Err(err_at(
                        kw,
                        "Region keyword 'open' on union/intersect is not supported by lmp-rs yet",
                    ));
                }
                if style.text == "cylinder" && f > 3 {
                    return Err(err_at(v, "Invalid region cylinder open setting"));
                }
                if style.text == "cone" && f > 3 {
                    return Err(err_at(v, "Invalid region cone open setting"));
                }
                o.open[f as usize - 1] = true;
                i += 2;
            }
            _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
        }
    }
    Ok(o)
}

/// The motion state of a `move` / `rotate` region (None if static).
fn motion(
    moving: bool,
    vars: [Option<String>; 3],
    rotation: Option<(String, [f64; 3], [f64; 3], &Word)>,
    scale: [f64; 3],
) -> Result<Option<Box<Motion>>, Diagnostic> {
    let rotation = match rotation {
        None => None,
        Some((var, p, axis, kw)) => {
            let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
            if len == 0.0 {
                return Err(err_at(kw, "Region cannot have 0 length rotation vector"));
            }
            Some(Rotation {
                var,
                point: [p[0] * scale[0], p[1] * scale[1], p[2] * scale[2]],
                axis,
                runit: [axis[0] / len, axis[1] / len, axis[2] / len],
            })
        }
    };
    Ok((moving || rotation.is_some()).then(|| {
        Box::new(Motion {
            moving,
            vars,
            rotation,
            disp: [0.0; 3],
            theta: 0.0,
            prev: [0.0; 4],
            v: [0.0; 3],
            omega: [0.0; 3],
            rpoint: [0.0; 3],
            vel_timestep: -1,
        })
    }))
}

fn block(s: &ShapeArgs) -> Result<Shape, Diagnostic> {
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for d in 0..3 {
        lo[d] = bound(s.a(2 * d), s.scale[d], s.domain, d, false)?;
        hi[d] = bound(s.a(2 * d + 1), s.scale[d], s.domain, d, true)?;
    }
    if lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2] {
        return Err(illegal(s.cmd, s.style, "lower bound above upper bound"));
    }
    Ok(Shape::Block { lo, hi })
}

fn sphere(s: &ShapeArgs) -> Result<Shape, Diagnostic> {
    let scale = s.scale;
    let c = [
        scale[0] * number(s.a(0))?,
        scale[1] * number(s.a(1))?,
        scale[2] * number(s.a(2))?,
    ];
    let r = scale[0] * number(s.a(3))?;
    if r < 0.0 {
        return Err(illegal(s.cmd, s.a(3), "radius must be >= 0"));
    }
    Ok(Shape::Sphere { c, r })
}

fn plane(s: &ShapeArgs) -> Result<Shape, Diagnostic> {
    let scale = s.scale;
    let p = [
        scale[0] * number(s.a(0))?,
        scale[1] * number(s.a(1))?,
        scale[2] * number(s.a(2))?,
    ];
    let mut n = [
        scale[0] * number(s.a(3))?,
        scale[1] * number(s.a(4))?,
        scale[2] * number(s.a(5))?,
    ];
    let rsq = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if rsq == 0.0 {
        return Err(illegal(s.cmd, s.a(3), "the plane normal has zero length"));
    }
    for c in &mut n {
        *c /= rsq.sqrt();
    }
    Ok(Shape::Plane { p, n })
}

fn cylinder(s: &ShapeArgs) -> Result<Shape, Diagnostic> {
    let scale = s.scale;
    let axis = match s.a(0).text.as_str() {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => return Err(illegal(s.cmd, s.a(0), "axis must be x, y or z")),
    };
    let (d1, d2) = match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let c1 = scale[d1] * number(s.a(1))?;
    let c2 = scale[d2] * number(s.a(2))?;
    let rscale = if axis == 0 { scale[1] } else { scale[0] };
    let r = number(s.a(3))? * rscale;
    let lo = bound(s.a(4), scale[axis], s.domain, axis, false)?;
    let hi = bound(s.a(5), scale[axis], s.domain, axis, true)?;
    if r <= 0.0 {
        return Err(illegal(s.cmd, s.a(3), "radius must be > 0"));
    }
    Ok(Shape::Cylinder {
        axis,
        c1,
        c2,
        r,
        lo,
        hi,
    })
}

fn number(w: &Word) -> Result<f64, Diagnostic> {
    if w.text.starts_with("v_") {
        return Err(err_at(
            w,
            "Variable region parameters are not supported by lmp-rs yet",
        ));
    }
    parse_f64(w)
}

/// A block/cylinder bound: INF, EDGE (both need a box, and are not scaled) or a number.
fn bound(
    w: &Word,
    scale: f64,
    domain: Option<&Domain>,
    axis: usize,
    upper: bool,
) -> Result<f64, Diagnostic> {
    match w.text.as_str() {
        "INF" | "EDGE" => {
            let d = domain.ok_or_else(|| {
                err_at(w, "Cannot use region INF or EDGE when box does not exist")
            })?;
            Ok(match (w.text.as_str(), upper) {
                ("INF", false) => -BIG,
                ("INF", true) => BIG,
                (_, false) => d.lo[axis],
                (_, true) => d.hi[axis],
            })
        }
        _ => Ok(scale * parse_f64(w)?),
    }
}
