//! The insertion region of LIGGGHTS's insert fixes (insert_pack.rs): the bounding box,
//! inside test, and the surface tests LIGGGHTS's Region uses for `all_in`
//! (`surface_interior`, match_cut) and for the atoms near the region
//! (`surface_exterior`, match_expandby_cut), for side-in blocks and cylinders
//! (region_block.cpp, region_cylinder.cpp: the same tests as LAMMPS's).

use crate::engine::geometry::region::{Region, Shape};

#[derive(Clone, Debug)]
pub enum InsRegion {
    Block {
        lo: [f64; 3],
        hi: [f64; 3],
    },
    /// Axis 0/1/2, centre (c1, c2) on the other two axes in order, radius, extent.
    Cylinder {
        axis: usize,
        c1: f64,
        c2: f64,
        r: f64,
        lo: f64,
        hi: f64,
    },
}

/// (axial coordinate, the two others in order) of `x` for a cylinder along `axis`.
fn split(axis: usize, x: [f64; 3]) -> (f64, f64, f64) {
    match axis {
        0 => (x[0], x[1], x[2]),
        1 => (x[1], x[0], x[2]),
        _ => (x[2], x[0], x[1]),
    }
}

impl InsRegion {
    /// A static, closed, side-in block or cylinder; else the reason it is refused.
    pub fn from_region(r: &Region) -> Result<InsRegion, String> {
        if !r.interior || r.open.iter().any(|&o| o) {
            return Err("lmp-rs inserts into closed side-in regions only yet".into());
        }
        match r.shape {
            Shape::Block { lo, hi } => Ok(InsRegion::Block { lo, hi }),
            Shape::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            } => Ok(InsRegion::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            }),
            _ => Err(format!(
                "region {} is a {}; lmp-rs inserts into block and cylinder regions only yet",
                r.id, r.style
            )),
        }
    }

    /// extent_xlo ... extent_zhi.
    pub fn extent(&self) -> ([f64; 3], [f64; 3]) {
        match *self {
            InsRegion::Block { lo, hi } => (lo, hi),
            InsRegion::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            } => match axis {
                0 => ([lo, c1 - r, c2 - r], [hi, c1 + r, c2 + r]),
                1 => ([c1 - r, lo, c2 - r], [c1 + r, hi, c2 + r]),
                _ => ([c1 - r, c2 - r, lo], [c1 + r, c2 + r, hi]),
            },
        }
    }

    pub fn matches(&self, x: [f64; 3]) -> bool {
        match *self {
            InsRegion::Block { lo, hi } => (0..3).all(|d| x[d] >= lo[d] && x[d] <= hi[d]),
            InsRegion::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            } => {
                let (a, p, q) = split(axis, x);
                let (d1, d2) = (p - c1, q - c2);
                (d1 * d1 + d2 * d2).sqrt() <= r && a >= lo && a <= hi
            }
        }
    }

    /// surface_interior found a surface closer than `cut` (match_cut).
    pub fn near_surface(&self, x: [f64; 3], cut: f64) -> bool {
        match *self {
            InsRegion::Block { lo, hi } => {
                self.matches(x) && (0..3).any(|d| x[d] - lo[d] < cut || hi[d] - x[d] < cut)
            }
            InsRegion::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            } => {
                let (a, p, q) = split(axis, x);
                let (d1, d2) = (p - c1, q - c2);
                let rr = (d1 * d1 + d2 * d2).sqrt();
                if rr > r || a < lo || a > hi {
                    return false;
                }
                (r - rr < cut && rr > 0.0) || a - lo < cut || hi - a < cut
            }
        }
    }

    /// match_expandby_cut: inside, or outside within `cut` of the surface.
    pub fn matches_expanded(&self, x: [f64; 3], cut: f64) -> bool {
        if self.matches(x) {
            return true;
        }
        let closest = match *self {
            InsRegion::Block { lo, hi } => {
                if (0..3).any(|d| x[d] <= lo[d] - cut || x[d] >= hi[d] + cut) {
                    return false;
                }
                let mut p = [0.0; 3];
                for d in 0..3 {
                    p[d] = x[d].clamp(lo[d], hi[d]);
                }
                p
            }
            InsRegion::Cylinder {
                axis,
                c1,
                c2,
                r,
                lo,
                hi,
            } => {
                let (a, p, q) = split(axis, x);
                let (d1, d2) = (p - c1, q - c2);
                let rr = (d1 * d1 + d2 * d2).sqrt();
                if rr >= r + cut || a <= lo - cut || a >= hi + cut {
                    return false;
                }
                if rr < r && a > lo && a < hi {
                    return false;
                }
                let (pp, qp) = if rr > r {
                    (c1 + d1 * r / rr, c2 + d2 * r / rr)
                } else {
                    (p, q)
                };
                let ap = a.clamp(lo, hi);
                match axis {
                    0 => [ap, pp, qp],
                    1 => [pp, ap, qp],
                    _ => [pp, qp, ap],
                }
            }
        };
        let del = [x[0] - closest[0], x[1] - closest[1], x[2] - closest[2]];
        (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt() < cut
    }
}
