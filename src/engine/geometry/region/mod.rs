//! The `region` command: block, sphere, cylinder, plane, union and intersect with
//! `units box|lattice` (LAMMPS's default is lattice), `side in|out`, `INF`/`EDGE` bounds
//! and the time-dependent `move v_x v_y v_z` / `rotate v_theta Px Py Pz Rx Ry Rz`
//! keywords. Inside tests are inclusive, as in region_block.cpp & co.
//!
//! Also LAMMPS's `Region::surface` (the contact points fix wall/gran/region uses) and the
//! motion bookkeeping of dynamic regions (`prematch`, `set_velocity`,
//! `velocity_contact`), with LAMMPS 29 Sep 2021's quirks:
//! * the angular velocity is dθ/dt times the rotation vector as given, not its unit vector;
//! * the first step after a region is defined differences against a zero displacement;
//! * move displacements are not scaled by the lattice (only the rotation point is).

use crate::command::{Command, Word};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal, parse_f64};
use crate::engine::state::system::Domain;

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

    /// LAMMPS `cmax`: the most contacts the region's own surface code can report.
    fn cmax(&self) -> usize {
        match &self.shape {
            Shape::Block { .. } => 6,
            Shape::Cylinder { .. } => 3,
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
    fn compound_surface(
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
    fn curved_contact(&self, c: &Contact) -> bool {
        match &self.shape {
            Shape::Sphere { .. } => true,
            Shape::Cylinder { .. } => c.radius != 0.0,
            _ => false,
        }
    }

    /// How many contacts one particle can have with this region (LAMMPS `tmax`).
    pub fn tmax(&self) -> usize {
        match &self.shape {
            Shape::Block { .. } if self.interior => 3,
            Shape::Cylinder { .. } if self.interior => 2,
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

    /// The variables a dynamic region reads each step.
    pub fn variables(&self) -> Vec<String> {
        self.motion
            .as_ref()
            .map(|m| m.variables())
            .unwrap_or_default()
    }

    /// LAMMPS `Region::prematch` → `pretransform`: read the motion variables, looked up
    /// by name in `value`.
    pub fn prematch(&mut self, value: &dyn Fn(&str) -> f64) {
        let Some(m) = self.motion.as_mut() else {
            return;
        };
        if m.moving {
            for d in 0..3 {
                if let Some(v) = &m.vars[d] {
                    m.disp[d] = value(v);
                }
            }
        }
        if let Some(r) = &m.rotation {
            m.theta = value(&r.var);
        }
    }

    /// LAMMPS `Region::init` part that matters here: the velocity is recomputed once
    /// per step, starting afresh at each run.
    pub fn init_motion(&mut self) {
        if let Some(m) = self.motion.as_mut() {
            m.vel_timestep = -1;
        }
    }

    /// LAMMPS `Region::set_velocity`: finite-difference velocities of the motion.
    pub fn set_velocity(&mut self, ntimestep: i64, dt: f64) {
        let Some(m) = self.motion.as_mut() else {
            return;
        };
        if m.vel_timestep == ntimestep {
            return;
        }
        m.vel_timestep = ntimestep;
        if m.moving {
            for d in 0..3 {
                m.v[d] = if ntimestep > 0 {
                    (m.disp[d] - m.prev[d]) / dt
                } else {
                    0.0
                };
                m.prev[d] = m.disp[d];
            }
        }
        if let Some(r) = &m.rotation {
            for d in 0..3 {
                m.rpoint[d] = r.point[d] + m.disp[d];
            }
            if ntimestep > 0 {
                let angvel = (m.theta - m.prev[3]) / dt;
                for d in 0..3 {
                    m.omega[d] = angvel * r.axis[d];
                }
            } else {
                m.omega = [0.0; 3];
            }
            m.prev[3] = m.theta;
        }
    }

    /// LAMMPS `Region::velocity_contact`: the wall velocity at a contact of a particle at x.
    pub fn velocity_contact(&self, x: [f64; 3], c: &Contact) -> [f64; 3] {
        let mut vw = [0.0; 3];
        let Some(m) = self.motion.as_ref() else {
            return vw;
        };
        if m.moving {
            vw = m.v;
        }
        if m.rotation.is_some() {
            let xc = [x[0] - c.del[0], x[1] - c.del[1], x[2] - c.del[2]];
            let (o, rp) = (m.omega, m.rpoint);
            vw[0] += o[1] * (xc[2] - rp[2]) - o[2] * (xc[1] - rp[1]);
            vw[1] += o[2] * (xc[0] - rp[0]) - o[0] * (xc[2] - rp[2]);
            vw[2] += o[0] * (xc[1] - rp[1]) - o[1] * (xc[0] - rp[0]);
        }
        vw
    }

    fn inverse_transform(&self, mut x: [f64; 3]) -> [f64; 3] {
        let Some(m) = self.motion.as_ref() else {
            return x;
        };
        if m.moving {
            for d in 0..3 {
                x[d] -= m.disp[d];
            }
        }
        if let Some(r) = &m.rotation {
            x = rotate(r, x, -m.theta);
        }
        x
    }

    fn forward_transform(&self, mut x: [f64; 3]) -> [f64; 3] {
        let Some(m) = self.motion.as_ref() else {
            return x;
        };
        if let Some(r) = &m.rotation {
            x = rotate(r, x, m.theta);
        }
        if m.moving {
            for d in 0..3 {
                x[d] += m.disp[d];
            }
        }
        x
    }

    /// LAMMPS `Region::surface`: the contacts of a sphere at x with this region's surface
    /// closer than `cutoff`, into `out` (cleared first). Only block, sphere, cylinder and
    /// plane regions have surfaces here.
    pub fn surface(&self, x: [f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
        self.surface_side(x, cutoff, self.interior, out);
    }

    /// [`Region::surface`] with the side given (union/intersect flip their sub-regions'
    /// sides while they look for exterior contacts, as LAMMPS does).
    fn surface_side(&self, x: [f64; 3], cutoff: f64, interior: bool, out: &mut Vec<Contact>) {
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

    fn surface_interior(&self, x: [f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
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
            Shape::Union(subs) => self.compound_surface(subs, true, x, cutoff, true, out),
            Shape::Intersect(subs) => self.compound_surface(subs, false, x, cutoff, true, out),
        }
    }

    fn surface_exterior(&self, x: [f64; 3], cutoff: f64, out: &mut Vec<Contact>) {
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
                if (0..3).any(|d| x[d] <= lo[d] - cutoff || x[d] >= hi[d] + cutoff) {
                    return;
                }
                if (0..3).all(|d| x[d] > lo[d] && x[d] < hi[d]) {
                    return;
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
                    let mut mindist = BIG;
                    for face in 0..6 {
                        if self.open[face] {
                            continue;
                        }
                        let (dist, xc) = block_closest_point(*lo, *hi, face, x);
                        if dist < mindist {
                            xp = xc;
                            mindist = dist;
                        }
                    }
                }
                add(xp, 0.0);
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
                let ax = *axis;
                let del1 = x[a1] - c1;
                let del2 = x[a2] - c2;
                let r = (del1 * del1 + del2 * del2).sqrt();
                if r >= radius + cutoff || x[ax] <= lo - cutoff || x[ax] >= hi + cutoff {
                    return;
                }
                if r < *radius && x[ax] > *lo && x[ax] < *hi {
                    return;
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
                add(xp, crad);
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
            Shape::Union(subs) => self.compound_surface(subs, true, x, cutoff, false, out),
            Shape::Intersect(subs) => self.compound_surface(subs, false, x, cutoff, false, out),
        }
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
    let mut d2min = BIG;
    let mut best = [0.0; 3];
    for k in 0..4 {
        let p = point_on_line_segment(corners[k], corners[(k + 1) % 4], x);
        let d2 = (p[0] - x[0]) * (p[0] - x[0])
            + (p[1] - x[1]) * (p[1] - x[1])
            + (p[2] - x[2]) * (p[2] - x[2]);
        if d2 < d2min {
            d2min = d2;
            best = p;
        }
    }
    (d2min, best)
}

/// Region::point_on_line_segment: the point of segment a-b nearest to c.
fn point_on_line_segment(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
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

/// LAMMPS `Region::rotate`: right-hand rotation of x by `angle` about the line through
/// the rotation point along the unit axis.
fn rotate(r: &Rotation, x: [f64; 3], angle: f64) -> [f64; 3] {
    let (sine, cosine) = (angle.sin(), angle.cos());
    let u = r.runit;
    let d = [x[0] - r.point[0], x[1] - r.point[1], x[2] - r.point[2]];
    let x0dotr = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
    let c = [x0dotr * u[0], x0dotr * u[1], x0dotr * u[2]];
    let a = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
    let b = [
        u[1] * a[2] - u[2] * a[1],
        u[2] * a[0] - u[0] * a[2],
        u[0] * a[1] - u[1] * a[0],
    ];
    let mut out = [0.0; 3];
    for k in 0..3 {
        let disp = a[k] * cosine + b[k] * sine;
        out[k] = r.point[k] + c[k] + disp;
    }
    out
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diag::Span;

    fn cmd(line: &str) -> Command {
        let w = |t: &str| Word {
            text: t.into(),
            span: Span::default(),
            quoted: false,
        };
        let mut it = line.split_whitespace().map(w);
        let name = it.next().unwrap();
        Command {
            name,
            args: it.collect(),
            span: Span::default(),
            text: line.into(),
        }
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
    fn dynamic_union_and_bad_rotation_are_refused() {
        let e = Region::from_command(
            &cmd("region p plane 0 0 0 0 0 1 rotate v_t 0 0 0 0 0 0"),
            [1.0; 3],
            None,
            &[],
        );
        assert!(e.unwrap_err().message.contains("0 length rotation vector"));
        let a = region("region a sphere 0 0 0 1 move v_x NULL NULL");
        let e = Region::from_command(&cmd("region u union 2 a a"), [1.0; 3], None, &[a]);
        assert!(e.is_err());
    }
}
