//! Parsing `region ID style args... [keywords]`: the style table, the keywords, the
//! shape parameters (scaled by the lattice unless `units box`).

use super::{Motion, Region, Rotation, Shape, BIG};
use crate::command::{Command, Word};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal, parse_f64};
use crate::engine::state::system::Domain;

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
        let nshape = match style.text.as_str() {
            "block" => 6,
            "sphere" => 4,
            "cylinder" => 6,
            "plane" => 6,
            "union" | "intersect" => {
                let nw = cmd.arg(2, "number of sub-regions")?;
                let n = crate::engine::setup::args::parse_i64(nw)?;
                if n < 2 {
                    return Err(illegal(cmd, nw, "needs at least 2 sub-regions"));
                }
                for k in 0..n as usize {
                    let w = cmd.arg(3 + k, "sub-region ID")?;
                    let r = existing.iter().find(|r| r.id == w.text).ok_or_else(|| {
                        err_at(w, format!("Region {} region ID does not exist", style.text))
                    })?;
                    if r.motion.is_some() {
                        return Err(err_at(
                            w,
                            format!(
                                "Region {} with a moving or rotating sub-region is not supported by lmp-rs yet",
                                style.text
                            ),
                        ));
                    }
                    subs.push(r.clone());
                }
                1 + n as usize
            }
            "none" => return Err(err_at(style, "Unrecognized region style 'none'")),
            "cone" | "prism" | "ellipsoid" => {
                return Err(err_at(
                    style,
                    format!("Region style {} is not supported by lmp-rs yet", style.text),
                ))
            }
            other => {
                return Err(err_at(
                    style,
                    format!("Unrecognized region style '{other}'"),
                ))
            }
        };
        for k in 0..nshape {
            cmd.arg(2 + k, "region parameters")?;
        }
        // options come first in LAMMPS because the scale they set applies to the shape
        let mut interior = true;
        let mut lattice_units = true;
        let mut moving = false;
        let mut vars: [Option<String>; 3] = [None, None, None];
        let mut rotation: Option<(String, [f64; 3], [f64; 3], &Word)> = None;
        let mut open = [false; 6];
        let mut i = 2 + nshape;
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
                    lattice_units = match v.text.as_str() {
                        "box" => false,
                        "lattice" => true,
                        _ => return Err(illegal(cmd, v, "units must be box or lattice")),
                    };
                    i += 2;
                }
                "side" => {
                    let v = cmd.arg(i + 1, "side value")?;
                    interior = match v.text.as_str() {
                        "in" => true,
                        "out" => false,
                        _ => return Err(illegal(cmd, v, "side must be in or out")),
                    };
                    i += 2;
                }
                "move" => {
                    for (d, slot) in vars.iter_mut().enumerate() {
                        let w = cmd.arg(i + 1 + d, "move variable (v_name or NULL)")?;
                        if w.text != "NULL" {
                            *slot = Some(var_name(w)?);
                        }
                    }
                    moving = true;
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
                    rotation = Some((var, p, a, kw));
                    i += 8;
                }
                "open" => {
                    let v = cmd.arg(i + 1, "face index (1-6)")?;
                    let f = crate::engine::setup::args::parse_i64(v)?;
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
                    open[f as usize - 1] = true;
                    i += 2;
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
        }
        if (moving || rotation.is_some()) && matches!(style.text.as_str(), "union" | "intersect") {
            return Err(err_at(style, "Region union or intersect cannot be dynamic"));
        }
        let scale = if lattice_units { spacing } else { [1.0; 3] };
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
        let motion = (moving || rotation.is_some()).then(|| {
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
        });
        let a = |k: usize| &cmd.args[2 + k];
        let shape = match style.text.as_str() {
            "union" => Shape::Union(subs),
            "intersect" => Shape::Intersect(subs),
            "block" => {
                let mut lo = [0.0; 3];
                let mut hi = [0.0; 3];
                for d in 0..3 {
                    lo[d] = bound(a(2 * d), scale[d], domain, d, false)?;
                    hi[d] = bound(a(2 * d + 1), scale[d], domain, d, true)?;
                }
                if lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2] {
                    return Err(illegal(cmd, style, "lower bound above upper bound"));
                }
                Shape::Block { lo, hi }
            }
            "sphere" => {
                let c = [
                    scale[0] * number(a(0))?,
                    scale[1] * number(a(1))?,
                    scale[2] * number(a(2))?,
                ];
                let r = scale[0] * number(a(3))?;
                if r < 0.0 {
                    return Err(illegal(cmd, a(3), "radius must be >= 0"));
                }
                Shape::Sphere { c, r }
            }
            "plane" => {
                let p = [
                    scale[0] * number(a(0))?,
                    scale[1] * number(a(1))?,
                    scale[2] * number(a(2))?,
                ];
                let mut n = [
                    scale[0] * number(a(3))?,
                    scale[1] * number(a(4))?,
                    scale[2] * number(a(5))?,
                ];
                let rsq = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
                if rsq == 0.0 {
                    return Err(illegal(cmd, a(3), "the plane normal has zero length"));
                }
                for c in &mut n {
                    *c /= rsq.sqrt();
                }
                Shape::Plane { p, n }
            }
            _ => {
                let axis = match a(0).text.as_str() {
                    "x" => 0,
                    "y" => 1,
                    "z" => 2,
                    _ => return Err(illegal(cmd, a(0), "axis must be x, y or z")),
                };
                let (d1, d2) = match axis {
                    0 => (1, 2),
                    1 => (0, 2),
                    _ => (0, 1),
                };
                let c1 = scale[d1] * number(a(1))?;
                let c2 = scale[d2] * number(a(2))?;
                let rscale = if axis == 0 { scale[1] } else { scale[0] };
                let r = number(a(3))? * rscale;
                let lo = bound(a(4), scale[axis], domain, axis, false)?;
                let hi = bound(a(5), scale[axis], domain, axis, true)?;
                if r <= 0.0 {
                    return Err(illegal(cmd, a(3), "radius must be > 0"));
                }
                Shape::Cylinder {
                    axis,
                    c1,
                    c2,
                    r,
                    lo,
                    hi,
                }
            }
        };
        Ok(Region {
            id: id.text.clone(),
            style: style.text.clone(),
            shape,
            interior,
            motion,
            open,
        })
    }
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
