//! Dynamic regions (`move`, `rotate`): the displacement and angle from their variables
//! before each use, the wall velocity, and the transforms between the moved region and
//! its definition, with LAMMPS 29 Sep 2021's quirks (see the module docs).

use super::{Contact, Region, Rotation, Shape};

impl Region {
    /// The sub-regions of a union or intersect (their copies, which carry their motion).
    fn subs_mut(&mut self) -> &mut [Region] {
        match &mut self.shape {
            Shape::Union(s) | Shape::Intersect(s) => s,
            _ => &mut [],
        }
    }

    fn subs(&self) -> &[Region] {
        match &self.shape {
            Shape::Union(s) | Shape::Intersect(s) => s,
            _ => &[],
        }
    }

    /// LAMMPS `dynamic`: the region moves or rotates, or a sub-region of it does.
    pub fn is_dynamic(&self) -> bool {
        self.motion.is_some() || self.subs().iter().any(Region::is_dynamic)
    }

    /// The variables a dynamic region (and its sub-regions, in order) reads each step.
    pub fn variables(&self) -> Vec<String> {
        let mut out = self
            .motion
            .as_ref()
            .map(|m| m.variables())
            .unwrap_or_default();
        for r in self.subs() {
            for v in r.variables() {
                if !out.contains(&v) {
                    out.push(v);
                }
            }
        }
        out
    }

    /// LAMMPS `Region::prematch` → `pretransform`: read the motion variables, looked up
    /// by name in `value`; a union or intersect moves its sub-regions instead.
    pub fn prematch(&mut self, value: &dyn Fn(&str) -> f64) {
        for r in self.subs_mut() {
            r.prematch(value);
        }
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
        for r in self.subs_mut() {
            r.init_motion();
        }
        if let Some(m) = self.motion.as_mut() {
            m.vel_timestep = -1;
        }
    }

    /// LAMMPS `Region::set_velocity`: finite-difference velocities of the motion (a
    /// compound region sets its sub-regions'; its own wall velocity stays zero, as in
    /// LAMMPS 2021, whose union/intersect have no move or rotate of their own).
    pub fn set_velocity(&mut self, ntimestep: i64, dt: f64) {
        for r in self.subs_mut() {
            r.set_velocity(ntimestep, dt);
        }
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

    pub(super) fn inverse_transform(&self, mut x: [f64; 3]) -> [f64; 3] {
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

    pub(super) fn forward_transform(&self, mut x: [f64; 3]) -> [f64; 3] {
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
