//! The `region` command: block, sphere, cylinder, cone, plane, union and intersect with
//! `units box|lattice` (LAMMPS's default is lattice), `side in|out`, `INF`/`EDGE` bounds
//! and the time-dependent `move v_x v_y v_z` / `rotate v_theta Px Py Pz Rx Ry Rz`
//! keywords. Inside tests are inclusive, as in region_block.cpp & co.
//!
//! Files: this one holds the types, the inside tests and the `region` command; parse.rs
//! the style table and keywords; surface.rs the contacts; motion.rs the dynamic regions.
//!
//! Also LAMMPS's `Region::surface` (the contact points fix wall/gran/region uses) and the
//! motion bookkeeping of dynamic regions (`prematch`, `set_velocity`,
//! `velocity_contact`), with LAMMPS 29 Sep 2021's quirks:
//! * the angular velocity is dθ/dt times the rotation vector as given, not its unit vector;
//! * the first step after a region is defined differences against a zero displacement;
//! * move displacements are not scaled by the lattice (only the rotation point is).

pub(crate) mod cone;
mod motion;
mod parse;
mod surface;

use crate::diag::Diagnostic;
use crate::engine::setup::args::err_at;
use crate::registry::{e, Entry, Kind, Support::*};
use crate::script::command::Command;

/// The `region` command's row, then its styles' rows (dispatched by `parse::STYLES`).
pub(crate) const REGISTRY: &[Entry] = &[
    e("region", Kind::Command, Partial, "block, sphere, cylinder, cone, plane, union, intersect; units, side, move, rotate (equal-style v_), open, delete; variable shape parameters refused"),
    e("block", Kind::Region, Full, ""),
    e("sphere", Kind::Region, Full, ""),
    e("cylinder", Kind::Region, Full, ""),
    e("prism", Kind::Region, No, ""),
    e("plane", Kind::Region, Full, ""),
    e("union", Kind::Region, Full, "sub-regions copied at definition; moving/rotating ones move as walls (zero wall velocity, as LAMMPS)"),
    e("intersect", Kind::Region, Full, "sub-regions copied at definition; moving/rotating ones move as walls (zero wall velocity, as LAMMPS)"),
];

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
    /// Point on the plane and unit normal; inside is the normal side.
    Plane {
        p: [f64; 3],
        n: [f64; 3],
    },
    /// `cone` (cone.rs).
    Cone(cone::Cone),
    /// Copies of the sub-regions as they were when this region was defined.
    Union(Vec<Region>),
    Intersect(Vec<Region>),
}

/// One contact of a sphere with a region surface (LAMMPS `Region::Contact`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// Distance from the particle centre to the surface point.
    pub r: f64,
    /// Vector from the surface point to the particle centre.
    pub del: [f64; 3],
    /// Curvature radius for granular walls (0 flat, negative concave).
    pub radius: f64,
    /// Which surface of the region (history is kept per surface).
    pub iwall: usize,
}

/// `rotate v_theta Px Py Pz Rx Ry Rz`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rotation {
    pub var: String,
    pub point: [f64; 3],
    pub axis: [f64; 3],
    pub runit: [f64; 3],
}

/// Motion keywords of a dynamic region and its current state.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// `move` variables (None: NULL); `moving` is set by the keyword even if all NULL.
    pub moving: bool,
    pub vars: [Option<String>; 3],
    pub rotation: Option<Rotation>,
    pub disp: [f64; 3],
    pub theta: f64,
    /// dx, dy, dz, θ at the previous velocity update (LAMMPS `prev`).
    prev: [f64; 4],
    v: [f64; 3],
    omega: [f64; 3],
    rpoint: [f64; 3],
    vel_timestep: i64,
}

impl Motion {
    /// Variable names in the order `prematch` evaluates them.
    pub fn variables(&self) -> Vec<String> {
        let mut out: Vec<String> = self.vars.iter().flatten().cloned().collect();
        if let Some(r) = &self.rotation {
            out.push(r.var.clone());
        }
        out
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub id: String,
    pub style: String,
    pub shape: Shape,
    pub interior: bool,
    pub motion: Option<Box<Motion>>,
    /// `open N` faces (block: 1-6 = xlo xhi ylo yhi zlo zhi; cylinder: 1-3 = lo cap,
    /// hi cap, curved side), 0-based here.
    pub open: [bool; 6],
}

impl Region {
    fn openflag(&self) -> bool {
        self.open.iter().any(|&o| o)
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
            Shape::Plane { p, n } => {
                (x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2] >= 0.0
            }
            Shape::Cone(c) => c.inside(x),
        }
    }

    /// LAMMPS `Region::match`: inside XOR side out, in the region's own frame.
    pub fn matches(&self, x: [f64; 3]) -> bool {
        self.matches_side(x, self.interior)
    }

    fn matches_side(&self, x: [f64; 3], interior: bool) -> bool {
        // LAMMPS: every point matches a region with open faces
        if self.openflag() {
            return true;
        }
        let x = self.inverse_transform(x);
        self.inside(x) == interior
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
            Shape::Plane { .. } => return None,
            Shape::Cone(c) => c.extent(),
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

/// `region ID delete` or `region ID style ...`: edits the defined regions in order.
pub(crate) fn command(
    cmd: &Command,
    regions: &mut Vec<Region>,
    spacing: [f64; 3],
    domain: Option<&crate::engine::state::system::Domain>,
) -> Result<(), Diagnostic> {
    let id = cmd.arg(0, "region ID")?;
    if cmd.args.get(1).map(|w| w.text.as_str()) == Some("delete") {
        let idx = regions
            .iter()
            .position(|r| r.id == id.text)
            .ok_or_else(|| err_at(id, "Delete region ID does not exist"))?;
        regions.remove(idx);
        return Ok(());
    }
    if regions.iter().any(|r| r.id == id.text) {
        return Err(err_at(id, "Reuse of region ID"));
    }
    if !id
        .text
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '_')
    {
        return Err(err_at(
            id,
            "Region ID must be alphanumeric or underscore characters",
        ));
    }
    let r = Region::from_command(cmd, spacing, domain, regions)?;
    regions.push(r);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmd(line: &str) -> Command {
        crate::script::command::command_from_line(line)
    }

    fn region(line: &str) -> Region {
        Region::from_command(&cmd(line), [1.0; 3], None, &[]).unwrap()
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12)
    }

    #[test]
    fn block_interior_corner_has_three_contacts_in_face_order() {
        let r = region("region r block 0 10 0 10 0 10 units box");
        let mut c = Vec::new();
        r.surface([0.3, 9.8, 0.4], 0.5, &mut c);
        let walls: Vec<usize> = c.iter().map(|c| c.iwall).collect();
        assert_eq!(walls, vec![0, 3, 4]);
        assert!(close(c[0].del, [0.3, 0.0, 0.0]));
        assert!((c[1].r - 0.2).abs() < 1e-12 && c[1].del[1] < 0.0);
        assert_eq!(r.tmax(), 3);
    }

    #[test]
    fn cylinder_inside_and_outside_contacts() {
        let r = region("region r cylinder z 0 0 2 0 5 units box");
        let mut c = Vec::new();
        r.surface([1.7, 0.0, 2.5], 0.5, &mut c);
        assert_eq!(c.len(), 1);
        assert!((c[0].r - 0.3).abs() < 1e-12);
        assert!(close(c[0].del, [-0.3, 0.0, 0.0]));
        assert_eq!(c[0].radius, -4.0);
        let out = region("region r cylinder z 0 0 2 0 5 side out units box");
        out.surface([0.0, 2.4, 2.5], 0.5, &mut c);
        assert_eq!(c.len(), 1);
        assert!(close(c[0].del, [0.0, 0.4, 0.0]));
        assert_eq!(c[0].radius, 4.0);
        // beyond the cap edge: nearest point is on the rim
        out.surface([0.0, 2.3, 5.4], 0.6, &mut c);
        assert!(close(c[0].del, [0.0, 0.3, 0.4]));
        assert!((c[0].r - 0.5).abs() < 1e-12);
    }

    #[test]
    fn plane_and_sphere_contacts() {
        let p = region("region p plane 0 0 1 0 0 2 units box");
        assert!(matches!(p.shape, Shape::Plane { n, .. } if close(n, [0.0, 0.0, 1.0])));
        let mut c = Vec::new();
        p.surface([3.0, 4.0, 1.25], 0.5, &mut c);
        assert!(close(c[0].del, [0.0, 0.0, 0.25]));
        assert!(p.matches([0.0, 0.0, 1.0]) && !p.matches([0.0, 0.0, 0.999]));
        assert_eq!(p.extent(), None);
        let s = region("region s sphere 1 1 1 2 side out units box");
        s.surface([1.0, 1.0, 3.5], 1.0, &mut c);
        assert!((c[0].r - 0.5).abs() < 1e-12 && c[0].radius == 2.0);
    }

    #[test]
    fn rotating_region_moves_its_surface_and_has_a_wall_velocity() {
        // a plane x = 1 rotated by 90° about z through the origin becomes y = 1
        let mut r = region("region p plane 1 0 0 -1 0 0 units box rotate v_t 0 0 0 0 0 2");
        assert_eq!(r.variables(), vec!["t".to_string()]);
        r.prematch(&|_| 0.0);
        r.set_velocity(0, 0.1);
        r.prematch(&|_| std::f64::consts::FRAC_PI_2);
        r.set_velocity(1, 0.1);
        assert!(r.matches([0.0, 0.5, 0.0]) && !r.matches([0.0, 1.5, 0.0]));
        let mut c = Vec::new();
        r.surface([0.3, 0.8, 0.0], 0.5, &mut c);
        assert_eq!(c.len(), 1);
        assert!(close(c[0].del, [0.0, -0.2, 0.0]));
        // LAMMPS's ω is dθ/dt times the rotation vector as given (length 2 here)
        let w = std::f64::consts::FRAC_PI_2 / 0.1 * 2.0;
        let v = r.velocity_contact([0.3, 0.8, 0.0], &c[0]);
        assert!(close(v, [-w * 1.0, w * 0.3, 0.0]), "{v:?}");
    }

    #[test]
    fn moving_region_velocity_is_a_finite_difference_from_zero() {
        let mut r = region("region b block 0 1 0 1 0 1 units box move v_x NULL NULL");
        r.prematch(&|_| 0.5);
        r.set_velocity(3, 0.25);
        let c = Contact::default();
        // the first update after definition differences against displacement 0
        assert!(close(r.velocity_contact([0.0; 3], &c), [2.0, 0.0, 0.0]));
        assert!(r.matches([1.4, 0.5, 0.5]) && !r.matches([0.4, 0.5, 0.5]));
        r.set_velocity(3, 0.25);
        assert!(close(r.velocity_contact([0.0; 3], &c), [2.0, 0.0, 0.0]));
    }

    #[test]
    fn dynamic_sub_regions_are_taken_dynamic_union_and_bad_rotation_refused() {
        let e = Region::from_command(
            &cmd("region p plane 0 0 0 0 0 1 rotate v_t 0 0 0 0 0 0"),
            [1.0; 3],
            None,
            &[],
        );
        assert!(e.unwrap_err().message.contains("0 length rotation vector"));
        // a moving sub-region is taken (issue #20), a moving union is not
        let a = region("region a sphere 0 0 0 1 move v_x NULL NULL");
        let u = Region::from_command(
            &cmd("region u union 2 a a"),
            [1.0; 3],
            None,
            std::slice::from_ref(&a),
        );
        assert!(u.unwrap().is_dynamic());
        let e = Region::from_command(
            &cmd("region u union 2 a a move v_x NULL NULL"),
            [1.0; 3],
            None,
            &[a],
        );
        assert!(e.unwrap_err().message.contains("cannot be dynamic"));
    }
}
