//! insert/stream's insertion step (FixInsert::pre_exchange with the stream's placement
//! and finalize_insertion) and its end_of_step, which carries the unreleased spheres
//! along the extrusion.

use super::*;

const EXCEEDED: &str = "WARNING: INFO: Particle insertion: Number of particles to insert was slightly exceeded by random process";

impl InsertStream {
    /// `FixInsert::pre_exchange`: insert this step's spheres. `dist` is the distribution
    /// fix (its generator splits the count between the templates).
    pub fn pre_exchange(
        &mut self,
        atoms: &mut Atoms,
        domain: &Domain,
        ntimestep: i64,
        dt: f64,
        dist: &mut Distribution,
    ) -> Result<Inserted, Diagnostic> {
        let at = self.at.clone();
        let mut out = Inserted::default();
        if self.base.next_reneighbor != ntimestep || self.base.most_recent_ins_step == ntimestep {
            return Ok(out);
        }
        self.base.most_recent_ins_step = ntimestep;
        if !in_domain(domain, self.vol_lo) || !in_domain(domain, self.vol_hi) {
            out.messages.push("WARNING: Fix insert/stream: Extruded insertion face extends outside domain, may not insert all particles correctly (./src/fix_insert_stream.cpp:561)".into());
        }
        let mut n = self.base.ninsert_this(&at)?;
        let b = &mut self.base;
        if b.ninsert_exists && b.ninserted + n >= b.ninsert {
            n = (b.ninsert - b.ninserted).max(0);
            b.exact_number = true;
        }
        let n = self.distribute(n, domain)?;
        let list = dist.randomize_list(n, self.base.exact_number);
        let b = &mut self.base;
        if list.is_empty() {
            if b.nflowrate > 0.0 || b.massflowrate > 0.0 {
                out.messages.push("WARNING: Particle insertion: Inserting no particle - check particle insertion settings (./src/fix_insert.cpp:703)".into());
            }
            if b.insert_every != 0 && (!b.ninsert_exists || b.ninserted < b.ninsert) {
                b.next_reneighbor += b.insert_every;
            } else if b.insert_every == 0 {
                b.next_reneighbor = -1;
            }
            return Ok(out);
        }
        let exceeded = b.ninsert_exists && b.ninserted + list.len() as i64 > b.ninsert;
        let rbound = b.dist.max_r_bound();
        let min_extent = (0..3).map(|d| domain.len(d)).fold(f64::INFINITY, f64::min);
        if min_extent < 2.2 * rbound {
            let dim = (0..3).find(|&d| domain.len(d) == min_extent).unwrap_or(0);
            out.messages.push(format!("WARNING: Particle insertion on proc 0: sub-domain is smaller than the bounding radius of insert particles to insert: \nMax. bounding sphere diameter is {:.6}, sub-domain extent in {} direction is only {:.6}  (./src/fix_insert.cpp:729)", 2.0 * rbound, ["x", "y", "z"][dim], min_extent));
        }
        if exceeded {
            out.messages
                .push(format!("{EXCEEDED} (./src/fix_insert.cpp:736)"));
        }
        let mut near = if self.base.check_ol {
            self.load_near(atoms, domain)
        } else {
            Vec::new()
        };
        let placed = self.place(&list, &mut near, domain)?;
        if exceeded {
            out.messages
                .push(format!("{EXCEEDED} (./src/fix_insert.cpp:767)"));
        }
        let first = atoms.len();
        let mass = self.base.create(atoms, &placed);
        self.finalize(atoms, first, ntimestep, dt);
        self.base.ninserted += placed.len() as i64;
        self.base.massinserted += mass;
        if let Some(line) = self.base.stats_during(placed.len() as i64, mass, ntimestep) {
            out.messages.push(line);
        }
        if placed.len() < list.len() {
            out.messages.push(
                "WARNING: Particle insertion: Less insertions than requested (./src/fix_insert.cpp:814)".into(),
            );
        }
        out.atoms = placed.len();
        let b = &self.base;
        self.base.next_reneighbor =
            if b.insert_every != 0 && (!b.ninsert_exists || b.ninserted < b.ninsert) {
                b.next_reneighbor + b.insert_every
            } else {
                0
            };
        Ok(out)
    }

    /// distribute_ninsert_this on one process, with the stream's insertion fraction.
    fn distribute(&mut self, n: i64, domain: &Domain) -> Result<i64, Diagnostic> {
        if self.fraction_due || domain.shrink_wrapped() {
            self.calc_fraction(domain)?;
        }
        let fraction = self.ins_fraction;
        if !self.base.exact_number {
            return Ok((fraction * n as f64 + self.base.rng.uniform()) as i32 as i64);
        }
        if fraction < 0.02 {
            return Err(Diagnostic::error_at(
                self.at.span,
                "Internal error distributing particles to processes",
            ));
        }
        // the one process's normalised fraction is x/x = 1 exactly: no remainder to draw
        Ok(n)
    }

    /// is_nearby: within the extrusion's slab and over the face. LIGGGHTS projects with
    /// x + d·n (not x − d·n), which this keeps.
    fn is_nearby(&self, x: [f64; 3]) -> bool {
        let maxrad = self.base.maxrad;
        let rel = sub3(x, self.p_ref);
        let d = dot(&rel, &self.normal);
        if d > maxrad || d < -(self.extrude_length + 3. * maxrad) {
            return false;
        }
        let n = self.normal;
        let t = [n[0] * d, n[1] * d, n[2] * d];
        let p = [x[0] + t[0], x[1] + t[1], x[2] + t[2]];
        self.face.iter().any(|tri| in_element(tri, p))
    }

    /// load_xnear: the atoms near the extruded face, within getBoundingBox's box.
    fn load_near(&self, atoms: &Atoms, domain: &Domain) -> Vec<([f64; 3], f64)> {
        let maxrad = self.base.maxrad;
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for t in &self.face {
            for p in &t.node {
                for d in 0..3 {
                    lo[d] = lo[d].min(p[d]);
                    hi[d] = hi[d].max(p[d]);
                }
            }
        }
        let cut = 3. * maxrad;
        let delta = -(self.extrude_length + 2. * cut);
        let extend = 3. * maxrad + 2. * self.base.dist.max_r_bound();
        for d in 0..3 {
            let step = delta * self.normal[d];
            (lo[d], hi[d]) = (lo[d].min(lo[d] + step), hi[d].max(hi[d] + step));
            lo[d] = lo[d].max(domain.lo[d]);
            hi[d] = hi[d].min(domain.hi[d]);
            lo[d] -= extend;
            hi[d] += extend;
        }
        if (0..3).any(|d| hi[d] - lo[d] <= 0.0) {
            return Vec::new();
        }
        let in_bb = |x: [f64; 3]| (0..3).all(|d| x[d] >= lo[d] && x[d] <= hi[d]);
        (0..atoms.len())
            .filter(|&i| self.is_nearby(atoms.x[i]) && in_bb(atoms.x[i]))
            .map(|i| (atoms.x[i], atoms.radius[i]))
            .collect()
    }

    /// x_v_omega: place the spheres of `list` in order, with the face-normal velocity.
    fn place(
        &mut self,
        list: &[usize],
        near: &mut Vec<([f64; 3], f64)>,
        domain: &Domain,
    ) -> Result<Vec<Placed>, Diagnostic> {
        let n = list.len();
        let maxtry = i64::from((n as i32).wrapping_mul(self.base.maxattempt as i32));
        let v = self.v_normal;
        let mut placed: Vec<Placed> = Vec::new();
        let mut ntry = 0i64;
        if !self.base.check_ol {
            for _ in 0..n {
                let t = list[placed.len()];
                let rad = self.base.dist.templates[t].radius;
                let mut x;
                loop {
                    x = self.candidate(rad)?;
                    ntry += 1;
                    if ntry >= maxtry || in_subdomain(domain, x) {
                        break;
                    }
                }
                if ntry < maxtry {
                    self.base.orientation_draws();
                    placed.push(Placed { template: t, x, v });
                }
            }
            return Ok(placed);
        }
        while ntry < maxtry && placed.len() < n {
            let t = list[placed.len()];
            let rad = self.base.dist.templates[t].radius;
            let mut done = false;
            while !done && ntry < maxtry {
                let mut x;
                loop {
                    x = self.candidate(rad)?;
                    ntry += 1;
                    let retry = ntry < maxtry
                        && (!in_subdomain(domain, x) || border_distance(domain, x) < rad);
                    if !retry {
                        break;
                    }
                }
                if ntry < maxtry {
                    self.base.orientation_draws();
                    let clash = near.iter().any(|&(xn, rn)| {
                        let d = sub3(x, xn);
                        let radsum = rad + rn;
                        dot(&d, &d) <= radsum * radsum
                    });
                    if !clash {
                        near.push((x, rad));
                        placed.push(Placed { template: t, x, v });
                        done = true;
                    }
                }
            }
        }
        Ok(placed)
    }

    /// finalize_insertion: the new atoms start without spin; their release step is when
    /// they reach the face, the velocity they get then is drawn now.
    fn finalize(&mut self, atoms: &mut Atoms, first: usize, step: i64, dt: f64) {
        let vn = mag(&self.v_normal);
        for i in first..atoms.len() {
            atoms.omega[i] = [0.0; 3];
            let rel = sub3(self.p_ref, atoms.x[i]);
            let dist = dot(&rel, &self.normal);
            let n_steps = ((dist + TINY) / (vn * dt)) as i32 as i64;
            let v = self.base.velocity();
            self.release.insert(
                atoms.tag[i],
                Release {
                    x0: atoms.x[i],
                    i_step: step,
                    r_step: step + n_steps,
                    v_int: self.v_normal,
                    v,
                    omega: self.base.omega,
                },
            );
        }
    }

    /// end_of_step: spheres before their release step move with the normal velocity
    /// from where they were inserted, without force, torque or spin; at it they get
    /// their velocity and spin.
    pub fn end_of_step(&mut self, atoms: &mut Atoms, group_bit: u32, step: i64, dt: f64) {
        for i in 0..atoms.len() {
            if atoms.mask[i] & group_bit == 0 {
                continue;
            }
            let Some(r) = self.release.get(&atoms.tag[i]) else {
                continue;
            };
            if step > r.r_step {
                continue;
            }
            let t = (step - r.i_step) as f64 * dt;
            let dx = [r.v_int[0] * t, r.v_int[1] * t, r.v_int[2] * t];
            atoms.x[i] = [r.x0[0] + dx[0], r.x0[1] + dx[1], r.x0[2] + dx[2]];
            atoms.f[i] = [0.0; 3];
            atoms.torque[i] = [0.0; 3];
            if step == r.r_step {
                atoms.v[i] = r.v;
                atoms.omega[i] = r.omega;
            } else {
                atoms.v[i] = r.v_int;
                atoms.omega[i] = [0.0; 3];
            }
        }
        self.release.retain(|_, r| r.r_step >= step);
    }

    /// FixInsert::reset_timestep and reset_releasedata: the schedule and the release
    /// steps move with the step; the start positions become the current ones.
    pub fn reset_timestep(&mut self, atoms: &Atoms, newstep: i64, oldstep: i64) {
        self.base.next_reneighbor += newstep - oldstep;
        for i in 0..atoms.len() {
            if let Some(r) = self.release.get_mut(&atoms.tag[i]) {
                r.x0 = atoms.x[i];
                r.i_step -= oldstep - newstep;
                r.r_step -= oldstep - newstep;
            }
        }
    }
}
