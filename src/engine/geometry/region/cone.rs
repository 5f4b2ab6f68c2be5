//! `region ID cone dim c1 c2 radlo radhi lo hi [keywords]` with LAMMPS 29 Sep 2021's
//! semantics (region_cone.cpp): the inside test, the bounding box, and the surface
//! contacts fix wall/gran/region uses, open faces 1-3 (lo cap, hi cap, side) included.
//!
//! LAMMPS 2021's quirks, reproduced because they decide the numbers:
//! * `hi` takes the box edge whenever `lo` is EDGE (it tests the wrong argument), and
//!   for a y-axis cone `hi INF` is the box edge too;
//! * a y-axis cone's interior end-cap contacts point along z, not y;
//! * a point exactly on the axis has no interior contact with the side.

use super::parse::ShapeArgs;
use super::surface::point_on_line_segment;
use super::{Contact, Shape, BIG};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, parse_f64};

/// The row of `region cone` (joined in registry.rs beside the region command's).
pub(crate) const REGISTRY: &[crate::registry::Entry] = &[crate::registry::e(
    "cone",
    crate::registry::Kind::Region,
    crate::registry::Support::Full,
    "open 1-3; LAMMPS 2021's EDGE/INF and y-axis cap quirks",
)];

#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    /// 0, 1, 2 for x, y, z.
    pub axis: usize,
    pub c1: f64,
    pub c2: f64,
    pub radiuslo: f64,
    pub radiushi: f64,
    pub lo: f64,
    pub hi: f64,
    pub maxradius: f64,
}

/// The two other axes of `axis`, in the order c1, c2 name them.
fn others(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// The cone's shape from its seven parameters (`units` already read into the scale).
pub(super) fn parse(s: &ShapeArgs) -> Result<Shape, Diagnostic> {
    let axis = match s.a(0).text.as_str() {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => return Err(err_at(s.a(0), "Illegal region cylinder command")),
    };
    let (d1, d2) = others(axis);
    let rscale = s.scale[if axis == 0 { 1 } else { 0 }];
    let c1 = s.scale[d1] * parse_f64(s.a(1))?;
    let c2 = s.scale[d2] * parse_f64(s.a(2))?;
    let radiuslo = rscale * parse_f64(s.a(3))?;
    let radiushi = rscale * parse_f64(s.a(4))?;
    let (wlo, whi) = (s.a(5), s.a(6));
    let edge = |w| {
        s.domain
            .ok_or_else(|| err_at(w, "Cannot use region INF or EDGE when box does not exist"))
    };
    let lo = if wlo.text == "INF" || wlo.text == "EDGE" {
        let d = edge(wlo)?;
        if wlo.text == "INF" {
            -BIG
        } else {
            d.lo[axis]
        }
    } else {
        s.scale[axis] * parse_f64(wlo)?
    };
    // LAMMPS 2021 tests lo's word for EDGE here
    let hi = if whi.text == "INF" || wlo.text == "EDGE" {
        let d = edge(whi)?;
        if whi.text == "INF" && axis != 1 {
            BIG
        } else {
            d.hi[axis]
        }
    } else {
        s.scale[axis] * parse_f64(whi)?
    };
    if radiuslo < 0.0 {
        return Err(err_at(s.a(3), "Illegal radius in region cone command"));
    }
    if radiushi < 0.0 {
        return Err(err_at(s.a(4), "Illegal radius in region cone command"));
    }
    if radiuslo == 0.0 && radiushi == 0.0 {
        return Err(err_at(s.a(3), "Illegal radius in region cone command"));
    }
    if hi == lo {
        return Err(err_at(whi, "Illegal cone length in region cone command"));
    }
    Ok(Shape::Cone(Cone {
        axis,
        c1,
        c2,
        radiuslo,
        radiushi,
        lo,
        hi,
        maxradius: if radiuslo > radiushi {
            radiuslo
        } else {
            radiushi
        },
    }))
}

/// LAMMPS `RegCone::closest`: `near` becomes `nearest` if nearer than `dsq`.
fn closest(x: [f64; 3], near: [f64; 3], nearest: &mut [f64; 3], dsq: f64) -> f64 {
    let d = [x[0] - near[0], x[1] - near[1], x[2] - near[2]];
    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if rsq >= dsq {
        return dsq;
    }
    *nearest = near;
    rsq
}

impl Cone {
    /// Radius of the cone at coordinate `t` along its axis.
    fn radius_at(&self, t: f64) -> f64 {
        self.radiuslo + (t - self.lo) * (self.radiushi - self.radiuslo) / (self.hi - self.lo)
    }

    /// (offset from the axis on c1, on c2, distance from the axis, coordinate along it).
    fn polar(&self, x: [f64; 3]) -> (f64, f64, f64, f64) {
        let (d1, d2) = others(self.axis);
        let del1 = x[d1] - self.c1;
        let del2 = x[d2] - self.c2;
        (del1, del2, (del1 * del1 + del2 * del2).sqrt(), x[self.axis])
    }

    /// A point at `t` along the axis, offset (o1, o2) from it.
    fn point(&self, t: f64, o1: f64, o2: f64) -> [f64; 3] {
        let (d1, d2) = others(self.axis);
        let mut p = [0.0; 3];
        p[self.axis] = t;
        p[d1] = o1;
        p[d2] = o2;
        p
    }

    pub(super) fn inside(&self, x: [f64; 3]) -> bool {
        let (_, _, dist, t) = self.polar(x);
        dist <= self.radius_at(t) && t >= self.lo && t <= self.hi
    }

    pub(super) fn extent(&self) -> ([f64; 3], [f64; 3]) {
        let m = self.maxradius;
        (
            self.point(self.lo, self.c1 - m, self.c2 - m),
            self.point(self.hi, self.c1 + m, self.c2 + m),
        )
    }

    /// RegCone::surface_interior: side (iwall 2), lo cap (0), hi cap (1), in that order.
    pub(super) fn surface_interior(
        &self,
        x: [f64; 3],
        cutoff: f64,
        open: &[bool; 6],
        out: &mut Vec<Contact>,
    ) {
        let (del1, del2, r, t) = self.polar(x);
        if r > self.radius_at(t) || t < self.lo || t > self.hi {
            return;
        }
        let (c1, c2, rlo, rhi) = (self.c1, self.c2, self.radiuslo, self.radiushi);
        if r > 0.0 && !open[2] {
            let surflo = self.point(self.lo, c1 + del1 * rlo / r, c2 + del2 * rlo / r);
            let surfhi = self.point(self.hi, c1 + del1 * rhi / r, c2 + del2 * rhi / r);
            let xs = point_on_line_segment(surflo, surfhi, x);
            let del = [x[0] - xs[0], x[1] - xs[1], x[2] - xs[2]];
            let dist = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
            if dist < cutoff {
                out.push(Contact {
                    r: dist,
                    del,
                    radius: -2.0 * self.radius_at(xs[self.axis]),
                    iwall: 2,
                });
            }
        }
        // the y-axis cone writes its cap offsets into z (LAMMPS 2021)
        let cap = if self.axis == 1 { 2 } else { self.axis };
        let mut capped = |delta: f64, sign: f64, iwall: usize| {
            let mut del = [0.0; 3];
            del[cap] = sign * delta;
            out.push(Contact {
                r: delta,
                del,
                radius: 0.0,
                iwall,
            });
        };
        let delta = t - self.lo;
        if delta < cutoff && !open[0] {
            capped(delta, 1.0, 0);
        }
        let delta = self.hi - t;
        if delta < cutoff && !open[1] {
            capped(delta, -1.0, 1);
        }
    }

    /// RegCone::surface_exterior: the nearest point of the closed faces of the half
    /// trapezoid through x, and its curvature (None: too far, inside, or every face open).
    pub(super) fn exterior_point(
        &self,
        x: [f64; 3],
        cutoff: f64,
        open: &[bool; 6],
    ) -> Option<([f64; 3], f64)> {
        let (del1, del2, r, t) = self.polar(x);
        if r >= self.maxradius + cutoff || t <= self.lo - cutoff || t >= self.hi + cutoff {
            return None;
        }
        if r < self.radius_at(t) && t > self.lo && t < self.hi {
            return None;
        }
        let (c1, c2, rlo, rhi) = (self.c1, self.c2, self.radiuslo, self.radiushi);
        let corner1 = self.point(self.lo, c1 + del1 * rlo / r, c2 + del2 * rlo / r);
        let corner2 = self.point(self.hi, c1 + del1 * rhi / r, c2 + del2 * rhi / r);
        let corner3 = self.point(self.lo, c1, c2);
        let corner4 = self.point(self.hi, c1, c2);
        let mut nearest = [0.0; 3];
        let mut distsq = BIG;
        let mut crad = 0.0;
        if !open[2] {
            let xp = point_on_line_segment(corner1, corner2, x);
            distsq = closest(x, xp, &mut nearest, distsq);
            crad = -2.0 * self.radius_at(nearest[self.axis]);
        }
        for (face, a, b) in [(0, corner1, corner3), (1, corner2, corner4)] {
            if !open[face] {
                let xp = point_on_line_segment(a, b, x);
                let prev = distsq;
                distsq = closest(x, xp, &mut nearest, distsq);
                if distsq < prev {
                    crad = 0.0;
                }
            }
        }
        // LAMMPS's x-axis code returns here; the y and z codes read an unset point
        if distsq == BIG {
            return None;
        }
        Some((nearest, crad))
    }
}
