//! LAMMPS's `Region::surface`: the contacts of a sphere with a region's surfaces (what
//! fix wall/gran/region uses), for each shape inside and outside, and compounds.

use super::{Contact, Region, Shape, BIG};

impl Region {
    /// LAMMPS `cmax`: the most contacts the region's own surface code can report.
    pub(super) fn cmax(&self) -> usize {
        match &self.shape {
            Shape::Block { .. } => 6,
            Shape::Cylinder { .. } | Shape::Cone(_) => 3,
            Shape::Union(s) | Shape::Intersect(s) => s.iter().map(|r| r.cmax()).sum(),
            _ => 1,
        }
    }

    /// RegUnion/RegIntersect surface_interior and surface_exterior: the sub-regions'
    /// contacts whose surface point is not inside (union) / inside (intersect) the others.
    /// Exterior contacts are numbered by sub-region; interior ones offset by `cmax`.
    /// LAMMPS 2021's union exterior stores the curvature flag in the distance (its `r` is
    /// overwritten with `varflag`: 1 on curved sphere/cylinder surfaces, else 0); that is
    /// reproduced.
    pub(super) fn compound_surface(
        &self,
        subs: &[Region],
        union: bool,
        x: [f64; 3],
        cutoff: f64,
        interior: bool,
        out: &mut Vec<Contact>,
    ) {
        let mut sub_contacts = Vec::new();
        let mut walloffset = 0;
        for (i, ri) in subs.iter().enumerate() {
            let side_i = if interior { ri.interior } else { !ri.interior };
            ri.surface_side(x, cutoff, side_i, &mut sub_contacts);
            for c in &sub_contacts {
                let xs = [x[0] - c.del[0], x[1] - c.del[1], x[2] - c.del[2]];
                let keep = subs
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != i)
                    .all(|(_, rj)| match (union, interior) {
                        (true, true) => !rj.matches_side(xs, rj.interior) || rj.openflag(),
                        (true, false) => rj.matches_side(xs, !rj.interior),
                        (false, true) => rj.matches_side(xs, rj.interior),
                        (false, false) => !rj.matches_side(xs, !rj.interior),
                    });
                if !keep {
                    continue;
                }
                let mut k = *c;
                if interior {
                    k.iwall = c.iwall + walloffset;
                } else {
                    k.iwall = i;
                    if union {
                        k.r = if ri.curved_contact(c) { 1.0 } else { 0.0 };
                    }
                }
                out.push(k);
            }
            walloffset += ri.cmax();
        }
    }

    /// LAMMPS's `varflag` of a contact: on the curved surface of a sphere or cylinder.
    pub(super) fn curved_contact(&self, c: &Contact) -> bool {
        match &self.shape {
            Shape::Sphere { .. } => true,
            Shape::Cylinder { .. } | Shape::Cone(_) => c.radius != 0.0,
            _ => false,
        }
    }

    /// How many contacts one particle can have with this region (LAMMPS `tmax`).
    pub fn tmax(&self) -> usize {
        match &self.shape {
            Shape::Block { .. } if self.interior => 3,
            Shape::Cylinder { .. } | Shape::Cone(_) if self.interior => 2,
            Shape::Union(s) | Shape::Intersect(s) => {
                if self.interior {
                    s.iter().map(|r| r.tmax()).sum()
                } else {
                    s.len()
                }
            }
            _ => 1,
        }
    }

    /// LAMMPS `Region::surface`: the contacts of a sphere at x with this region's surface
    /// closer than `cutoff`, into `out` (cleared first). Only block, sphere, cylinder and
    /// plane regions have surfaces here.
    pub fn surface(&self, x: [f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
        self.surface_side(x, cutoff, self.interior, out);
    }

    /// [`Region::surface`] with the side given (union/intersect flip their sub-regions'
    /// sides while they look for exterior contacts, as LAMMPS does).
    pub(super) fn surface_side(
        &self,
        x: [f64; 3],
        cutoff: f64,
        interior: bool,
        out: &mut Vec<Contact>,
    ) {
        out.clear();
        let xnear = self.inverse_transform(x);
        if self.openflag() {
            // LAMMPS adds both (one of them is empty)
            self.surface_exterior(xnear, cutoff, out);
            if out.is_empty() {
                self.surface_interior(xnear, cutoff, out);
            }
        } else if interior {
            self.surface_interior(xnear, cutoff, out);
        } else {
            self.surface_exterior(xnear, cutoff, out);
        }
        let rotating = self.motion.as_ref().is_some_and(|m| m.rotation.is_some());
        if rotating {
            for c in out.iter_mut() {
                let xs = [
                    xnear[0] - c.del[0],
                    xnear[1] - c.del[1],
                    xnear[2] - c.del[2],
                ];
                let xs = self.forward_transform(xs);
                c.del = [x[0] - xs[0], x[1] - xs[1], x[2] - xs[2]];
            }
        }
    }

    /// Whether [`Region::surface`] is implemented for this region.
    pub fn has_surface(&self) -> bool {
        true
    }

    pub(super) fn surface_interior(&self, x: [f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
        let flat = |r: f64, d: usize, sign: f64, iwall: usize| {
            let mut del = [0.0; 3];
            del[d] = sign * r;
            Contact {
                r,
                del,
                radius: 0.0,
                iwall,
            }
        };
        match &self.shape {
            Shape::Block { lo, hi } => {
                if (0..3).any(|d| x[d] < lo[d] || x[d] > hi[d]) {
                    return;
                }
                for d in 0..3 {
                    let delta = x[d] - lo[d];
                    if delta < cutoff && !self.open[2 * d] {
                        out.push(flat(delta, d, 1.0, 2 * d));
                    }
                    let delta = hi[d] - x[d];
                    if delta < cutoff && !self.open[2 * d + 1] {
                        out.push(flat(delta, d, -1.0, 2 * d + 1));
                    }
                }
            }
            Shape::Cylinder {
                axis,
                c1,
                c2,
                r: radius,
                lo,
                hi,
            } => {
                let (a1, a2) = match axis {
                    0 => (1, 2),
                    1 => (0, 2),
                    _ => (0, 1),
                };
                let del1 = x[a1] - c1;
                let del2 = x[a2] - c2;
                let r = (del1 * del1 + del2 * del2).sqrt();
                if r > *radius || x[*axis] < *lo || x[*axis] > *hi {
                    return;
                }
                let delta = radius - r;
                if delta < cutoff && r > 0.0 && !self.open[2] {
                    let mut del = [0.0; 3];
                    del[a1] = del1 * (1.0 - radius / r);
                    del[a2] = del2 * (1.0 - radius / r);
                    out.push(Contact {
                        r: delta,
                        del,
                        radius: -2.0 * radius,
                        iwall: 2,
                    });
                }
                let delta = x[*axis] - lo;
                if delta < cutoff && !self.open[0] {
                    out.push(flat(delta, *axis, 1.0, 0));
                }
                let delta = hi - x[*axis];
                if delta < cutoff && !self.open[1] {
                    out.push(flat(delta, *axis, -1.0, 1));
                }
            }
            Shape::Sphere { c, r: radius } => {
                let del = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
                let r = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
                if r > *radius || r == 0.0 {
                    return;
                }
                let delta = radius - r;
                if delta < cutoff {
                    let f = 1.0 - radius / r;
                    out.push(Contact {
                        r: delta,
                        del: [del[0] * f, del[1] * f, del[2] * f],
                        radius: -radius,
                        iwall: 0,
                    });
                }
            }
            Shape::Plane { p, n } => {
                let dot = (x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2];
                if dot < cutoff && dot >= 0.0 {
                    out.push(Contact {
                        r: dot,
                        del: [dot * n[0], dot * n[1], dot * n[2]],
                        radius: 0.0,
                        iwall: 0,
                    });
                }
            }
            Shape::Cone(cone) => cone.surface_interior(x, cutoff, &self.open, out),
            Shape::Union(subs) => self.compound_surface(subs, true, x, cutoff, true, out),
            Shape::Intersect(subs) => self.compound_surface(subs, false, x, cutoff, true, out),
        }
    }

    pub(super) fn surface_exterior(&self, x: [f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
        // LAMMPS add_contact: one contact to the nearest surface point
        let mut add = |xp: [f64; 3], radius: f64| {
            let del = [x[0] - xp[0], x[1] - xp[1], x[2] - xp[2]];
            let r = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
            if r < cutoff {
                out.push(Contact {
                    r,
                    del,
                    radius,
                    iwall: 0,
                });
            }
        };
        match &self.shape {
            Shape::Block { lo, hi } => {
                if let Some(xp) = self.block_exterior_point(lo, hi, x, cutoff) {
                    add(xp, 0.0);
                }
            }
            Shape::Cylinder {
                axis,
                c1,
                c2,
                r: radius,
                lo,
                hi,
            } => {
                if let Some((xp, crad)) =
                    self.cylinder_exterior_point(*axis, c1, c2, radius, lo, hi, x, cutoff)
                {
                    add(xp, crad);
                }
            }
            Shape::Sphere { c, r: radius } => {
                let del = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
                let r = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
                if r < *radius {
                    return;
                }
                let delta = r - radius;
                if delta < cutoff {
                    let f = 1.0 - radius / r;
                    out.push(Contact {
                        r: delta,
                        del: [del[0] * f, del[1] * f, del[2] * f],
                        radius: *radius,
                        iwall: 0,
                    });
                }
            }
            Shape::Plane { p, n } => {
                let dot = -((x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2]);
                if dot < cutoff && dot >= 0.0 {
                    out.push(Contact {
                        r: dot,
                        del: [-dot * n[0], -dot * n[1], -dot * n[2]],
                        radius: 0.0,
                        iwall: 0,
                    });
                }
            }
            Shape::Cone(cone) => {
                if let Some((xp, crad)) = cone.exterior_point(x, cutoff, &self.open) {
                    add(xp, crad);
                }
            }
            Shape::Union(subs) => self.compound_surface(subs, true, x, cutoff, false, out),
            Shape::Intersect(subs) => self.compound_surface(subs, false, x, cutoff, false, out),
        }
    }

    /// The nearest point of a block's closed faces to x outside it (None: too far, or
    /// inside).
    fn block_exterior_point(
        &self,
        lo: &[f64; 3],
        hi: &[f64; 3],
        x: [f64; 3],
        cutoff: f64,
    ) -> Option<[f64; 3]> {
        if (0..3).any(|d| x[d] <= lo[d] - cutoff || x[d] >= hi[d] + cutoff) {
            return None;
        }
        if (0..3).all(|d| x[d] > lo[d] && x[d] < hi[d]) {
            return None;
        }
        let mut xp = [0.0; 3];
        if !self.openflag() {
            for d in 0..3 {
                xp[d] = if x[d] < lo[d] {
                    lo[d]
                } else if x[d] > hi[d] {
                    hi[d]
                } else {
                    x[d]
                };
            }
        } else {
            let faces = (0..6).filter(|&face| !self.open[face]);
            xp = nearest(faces.map(|face| block_closest_point(*lo, *hi, face, x))).1;
        }
        Some(xp)
    }

    /// The nearest point of a cylinder's closed surfaces to x outside it, and the
    /// curvature radius of the contact (None: too far, or inside).
    fn cylinder_exterior_point(
        &self,
        axis: usize,
        c1: &f64,
        c2: &f64,
        radius: &f64,
        lo: &f64,
        hi: &f64,
        x: [f64; 3],
        cutoff: f64,
    ) -> Option<([f64; 3], f64)> {
        let (a1, a2) = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let ax = axis;
        let del1 = x[a1] - c1;
        let del2 = x[a2] - c2;
        let r = (del1 * del1 + del2 * del2).sqrt();
        if r >= radius + cutoff || x[ax] <= lo - cutoff || x[ax] >= hi + cutoff {
            return None;
        }
        if r < *radius && x[ax] > *lo && x[ax] < *hi {
            return None;
        }
        let mut xp = [0.0; 3];
        let mut crad = 0.0;
        if !self.openflag() {
            if r > *radius {
                xp[a1] = c1 + del1 * radius / r;
                xp[a2] = c2 + del2 * radius / r;
                crad = 2.0 * radius;
            } else {
                xp[a1] = x[a1];
                xp[a2] = x[a2];
            }
            xp[ax] = if x[ax] < *lo {
                *lo
            } else if x[ax] > *hi {
                *hi
            } else {
                x[ax]
            };
        } else {
            // nearest of the closed surfaces; no curvature in this branch (as
            // LAMMPS). LAMMPS leaves the radial coordinates unset when the
            // curved side is open and a cap is nearest from outside the radius;
            // the particle's own are used here.
            xp[a1] = x[a1];
            xp[a2] = x[a2];
            let dr = r - radius;
            let dr2 = dr * dr;
            let mut d2prev = BIG;
            if !self.open[2] {
                xp[a1] = c1 + del1 * radius / r;
                xp[a2] = c2 + del2 * radius / r;
                let dx;
                if x[ax] < *lo {
                    dx = lo - x[ax];
                    xp[ax] = *lo;
                } else if x[ax] > *hi {
                    dx = x[ax] - hi;
                    xp[ax] = *hi;
                } else {
                    dx = 0.0;
                    xp[ax] = x[ax];
                }
                d2prev = dr2 + dx * dx;
            }
            for (face, cap) in [(0, *lo), (1, *hi)] {
                if self.open[face] {
                    continue;
                }
                let dx = cap - x[ax];
                let d2 = if r < *radius { dx * dx } else { dr2 + dx * dx };
                if d2 < d2prev {
                    xp[ax] = cap;
                    if r < *radius {
                        xp[a1] = x[a1];
                        xp[a2] = x[a2];
                    }
                    // LAMMPS does not update the best distance after the top cap
                    if face == 0 {
                        d2prev = d2;
                    }
                }
            }
        }
        Some((xp, crad))
    }
}

/// RegBlock::find_closest_point: squared distance from x to face `face` of the block
/// and the nearest point (on the face, or else on one of its four edges).
fn block_closest_point(lo: [f64; 3], hi: [f64; 3], face: usize, x: [f64; 3]) -> (f64, [f64; 3]) {
    let (l, h) = (lo, hi);
    let corners: [[f64; 3]; 4] = match face {
        0 => [
            [l[0], l[1], l[2]],
            [l[0], l[1], h[2]],
            [l[0], h[1], h[2]],
            [l[0], h[1], l[2]],
        ],
        1 => [
            [h[0], l[1], l[2]],
            [h[0], l[1], h[2]],
            [h[0], h[1], h[2]],
            [h[0], h[1], l[2]],
        ],
        2 => [
            [l[0], l[1], l[2]],
            [h[0], l[1], l[2]],
            [h[0], l[1], h[2]],
            [l[0], l[1], h[2]],
        ],
        3 => [
            [l[0], h[1], l[2]],
            [l[0], h[1], h[2]],
            [h[0], h[1], h[2]],
            [h[0], h[1], l[2]],
        ],
        4 => [
            [l[0], l[1], l[2]],
            [l[0], h[1], l[2]],
            [h[0], h[1], l[2]],
            [h[0], l[1], l[2]],
        ],
        _ => [
            [l[0], l[1], h[2]],
            [h[0], l[1], h[2]],
            [h[0], h[1], h[2]],
            [l[0], h[1], h[2]],
        ],
    };
    let mut n = [0.0; 3];
    n[face / 2] = if face.is_multiple_of(2) { -1.0 } else { 1.0 };
    let c0 = corners[0];
    let xr = [x[0] - c0[0], x[1] - c0[1], x[2] - c0[2]];
    let dot = n[0] * xr[0] + n[1] * xr[1] + n[2] * xr[2];
    let xproj = [xr[0] - dot * n[0], xr[1] - dot * n[1], xr[2] - dot * n[2]];
    // inside_face: strictly within the face's extent along its two in-plane axes
    let (u, w) = match face / 2 {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let inside =
        xproj[u] > 0.0 && xproj[u] < h[u] - l[u] && xproj[w] > 0.0 && xproj[w] < h[w] - l[w];
    if inside {
        return (
            dot * dot,
            [xproj[0] + c0[0], xproj[1] + c0[1], xproj[2] + c0[2]],
        );
    }
    nearest((0..4).map(|k| {
        let p = point_on_line_segment(corners[k], corners[(k + 1) % 4], x);
        let d2 = (p[0] - x[0]) * (p[0] - x[0])
            + (p[1] - x[1]) * (p[1] - x[1])
            + (p[2] - x[2]) * (p[2] - x[2]);
        (d2, p)
    }))
}

/// The nearest of the candidates (distance, point): LAMMPS's search loops, starting at
/// (BIG, origin) and taking a candidate only when strictly nearer, so the first of equal
/// ones wins. The cylinder's search (cylinder_exterior_point) is not one of these: LAMMPS
/// stops updating its best distance after the top cap, which that loop keeps.
fn nearest(candidates: impl Iterator<Item = (f64, [f64; 3])>) -> (f64, [f64; 3]) {
    candidates.fold(
        (BIG, [0.0; 3]),
        |best, c| if c.0 < best.0 { c } else { best },
    )
}

/// Region::point_on_line_segment: the point of segment a-b nearest to c.
pub(super) fn point_on_line_segment(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let ba = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ca = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let t = (ca[0] * ba[0] + ca[1] * ba[1] + ca[2] * ba[2])
        / (ba[0] * ba[0] + ba[1] * ba[1] + ba[2] * ba[2]);
    if t <= 0.0 {
        a
    } else if t >= 1.0 {
        b
    } else {
        [a[0] + t * ba[0], a[1] + t * ba[1], a[2] + t * ba[2]]
    }
}
