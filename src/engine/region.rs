//! The `region` command: block, sphere and cylinder with `units box|lattice` (LAMMPS's
//! default is lattice), `side in|out`, and `INF`/`EDGE` bounds. Inside tests are
//! inclusive, as in region_block.cpp & co.

use super::args::{err_at, illegal, parse_f64};
use super::system::Domain;
use crate::command::{Command, Word};
use crate::diag::Diagnostic;

/// LAMMPS's "infinite" region bound.
const BIG: f64 = 1.0e20;

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Block {
        lo: [f64; 3],
        hi: [f64; 3],
    },
    Sphere {
        c: [f64; 3],
        r: f64,
    },
    /// Axis 0/1/2; c1, c2 are the centre coordinates on the two other axes in order.
    Cylinder {
        axis: usize,
        c1: f64,
        c2: f64,
        r: f64,
        lo: f64,
        hi: f64,
    },
    /// Copies of the sub-regions as they were when this region was defined.
    Union(Vec<Region>),
    Intersect(Vec<Region>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub id: String,
    pub shape: Shape,
    pub interior: bool,
}

impl Region {
    /// Parse `region ID style args... [units box|lattice] [side in|out]`.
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
            "union" | "intersect" => {
                let nw = cmd.arg(2, "number of sub-regions")?;
                let n = super::args::parse_i64(nw)?;
                if n < 2 {
                    return Err(illegal(cmd, nw, "needs at least 2 sub-regions"));
                }
                for k in 0..n as usize {
                    let w = cmd.arg(3 + k, "sub-region ID")?;
                    let r = existing.iter().find(|r| r.id == w.text).ok_or_else(|| {
                        err_at(w, format!("Region {} region ID does not exist", style.text))
                    })?;
                    subs.push(r.clone());
                }
                1 + n as usize
            }
            "none" => return Err(err_at(style, "Unrecognized region style 'none'")),
            "cone" | "plane" | "prism" | "ellipsoid" => {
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
        let mut i = 2 + nshape;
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
                "move" | "rotate" | "open" => {
                    return Err(err_at(
                        kw,
                        format!(
                            "Region keyword '{}' is not supported by lmp-rs yet",
                            kw.text
                        ),
                    ))
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
        }
        let scale = if lattice_units { spacing } else { [1.0; 3] };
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
            shape,
            interior,
        })
    }

    fn inside(&self, x: [f64; 3]) -> bool {
        match &self.shape {
            Shape::Union(subs) => subs.iter().any(|r| r.matches(x)),
            Shape::Intersect(subs) => subs.iter().all(|r| r.matches(x)),
            Shape::Block { lo, hi } => {
                x[0] >= lo[0]
                    && x[0] <= hi[0]
                    && x[1] >= lo[1]
                    && x[1] <= hi[1]
                    && x[2] >= lo[2]
                    && x[2] <= hi[2]
            }
            Shape::Sphere { c, r } => {
                let (dx, dy, dz) = (x[0] - c[0], x[1] - c[1], x[2] - c[2]);
                (dx * dx + dy * dy + dz * dz).sqrt() <= *r
            }
            Shape::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            } => {
                let (a, b, along) = match axis {
                    0 => (x[1], x[2], x[0]),
                    1 => (x[0], x[2], x[1]),
                    _ => (x[0], x[1], x[2]),
                };
                let (d1, d2) = (a - c1, b - c2);
                (d1 * d1 + d2 * d2).sqrt() <= *r && along >= *lo && along <= *hi
            }
        }
    }

    /// LAMMPS `Region::match`: inside XOR side out.
    pub fn matches(&self, x: [f64; 3]) -> bool {
        self.inside(x) == self.interior
    }

    /// The bounding box of an interior region (`None` for `side out`), as
    /// `create_box` and `create_atoms` use it.
    pub fn extent(&self) -> Option<([f64; 3], [f64; 3])> {
        if !self.interior {
            return None;
        }
        Some(match &self.shape {
            Shape::Union(subs) => {
                // a bounding box only if every sub-region has one
                let mut lo = [BIG; 3];
                let mut hi = [-BIG; 3];
                for r in subs {
                    let (a, b) = r.extent()?;
                    for k in 0..3 {
                        lo[k] = lo[k].min(a[k]);
                        hi[k] = hi[k].max(b[k]);
                    }
                }
                (lo, hi)
            }
            Shape::Intersect(subs) => {
                // the overlap of the sub-regions that have a bounding box
                let mut acc: Option<([f64; 3], [f64; 3])> = None;
                for r in subs {
                    let Some((a, b)) = r.extent() else { continue };
                    acc = Some(match acc {
                        None => (a, b),
                        Some((lo, hi)) => (
                            [lo[0].max(a[0]), lo[1].max(a[1]), lo[2].max(a[2])],
                            [hi[0].min(b[0]), hi[1].min(b[1]), hi[2].min(b[2])],
                        ),
                    });
                }
                acc?
            }
            Shape::Block { lo, hi } => (*lo, *hi),
            Shape::Sphere { c, r } => (
                [c[0] - r, c[1] - r, c[2] - r],
                [c[0] + r, c[1] + r, c[2] + r],
            ),
            Shape::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            } => match axis {
                0 => ([*lo, c1 - r, c2 - r], [*hi, c1 + r, c2 + r]),
                1 => ([c1 - r, *lo, c2 - r], [c1 + r, *hi, c2 + r]),
                _ => ([c1 - r, c2 - r, *lo], [c1 + r, c2 + r, *hi]),
            },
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
