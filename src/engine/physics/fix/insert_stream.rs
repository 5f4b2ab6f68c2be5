//! `fix ID group insert/stream seed S distributiontemplate D nparticles N|mass M
//! particlerate R|massrate Q insertion_face MESH extrude_length L|insert_every K ...`
//! (LIGGGHTS-PUBLIC 3.8.0, fix_insert_stream.cpp): spheres placed at random in the planar
//! face `MESH` (a `fix mesh/surface` or `mesh/surface/planar`) extruded by L against the
//! insertion velocity's normal component. They travel with that normal velocity, without
//! forces, until they reach the face (their release step), then get the `vel` velocity.
//!
//! Draws: the face's own Park–Miller generator (LIGGGHTS's mesh seed 179424799) picks
//! the triangle by area and the barycentric point; the insert's generator draws the
//! extrusion depth, the counts and the velocities. The share of the extruded volume in
//! the box is measured once with `ntry_mc` such points.

use std::collections::BTreeMap;

use super::distribution_discrete::Distribution;
use super::insert::{InsertBase, Placed};
use super::insert_pack::Inserted;
use super::template_sphere::{atof, atol, fix_error};
use super::{fix_style_any, Fix, FixStyle};
use crate::diag::Diagnostic;
use crate::engine::physics::mesh::{cross, dot, mag, Tri, TriMesh};
use crate::engine::setup::random_park::RanPark;
use crate::engine::state::system::{Atoms, Domain};
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

/// Support rows of the styles this file implements.
pub(crate) const REGISTRY: &[Entry] = &[e(
    "insert/stream",
    Fix,
    Partial,
    "LIGGGHTS (its Park-Miller draws and log lines): planar static insertion_face, extrude_length or insert_every (+ duration), nparticles|mass, particlerate|massrate, overlapcheck, parallel, ntry_mc, vel constant/uniform/gaussian, omega; all_in yes is not supported yet",
)];

/// FIX_INSERT_STREAM_TINY.
const TINY: f64 = 1e-14;
/// TriMesh's tolerance of isInElement (SMALL_TRIMESH).
const SMALL_TRIMESH: f64 = 1.0e-10;
/// The seed of every LIGGGHTS mesh's own generator (MultiNodeMesh::random_).
const MESH_SEED: i32 = 179424799;
/// Domain::is_in_subdomain's padding (SMALL_DMBRDR).
const SMALL_DMBRDR: f64 = 1.0e-8;

/// The release data LIGGGHTS keeps per atom (property/atom release_fix_insert_stream).
#[derive(Clone, Copy, Debug)]
struct Release {
    x0: [f64; 3],
    i_step: i64,
    r_step: i64,
    v_int: [f64; 3],
    v: [f64; 3],
    omega: [f64; 3],
}

#[derive(Clone, Debug)]
pub struct InsertStream {
    pub base: InsertBase,
    face_id: String,
    face: Vec<Tri>,
    area_acc: Vec<f64>,
    area: f64,
    mesh_rng: RanPark,
    normal: [f64; 3],
    v_normal: [f64; 3],
    p_ref: [f64; 3],
    extrude_length: f64,
    ext_min: f64,
    ext_max: f64,
    duration: i64,
    parallel: bool,
    ntry_mc: i64,
    ins_fraction: f64,
    fraction_due: bool,
    vol_lo: [f64; 3],
    vol_hi: [f64; 3],
    /// By atom tag (tags are never reused by insertion).
    release: BTreeMap<i64, Release>,
    pub setup_note: Option<String>,
    at: Word,
}

impl InsertStream {
    pub fn parse(
        cmd: &Command,
        world: &World,
        fixes: &[Fix],
        group_bit: u32,
    ) -> Result<InsertStream, Diagnostic> {
        let (mut base, mut k) =
            InsertBase::parse(cmd, fixes, group_bit, world.ntimestep, Some(world.dt))?;
        base.maxrad = (1..=world.ntypes)
            .map(|t| base.max_rad(t))
            .fold(0.0, f64::max);
        let id = base.id.clone();
        let style = "insert/stream";
        let a = &cmd.args;
        let err = |w: &Word, why: &str| fix_error(style, &id, w, why);
        let mut s = InsertStream {
            base,
            face_id: String::new(),
            face: Vec::new(),
            area_acc: Vec::new(),
            area: 0.0,
            mesh_rng: RanPark::new(MESH_SEED),
            normal: [0.0; 3],
            v_normal: [0.0; 3],
            p_ref: [0.0; 3],
            extrude_length: 0.0,
            ext_min: 0.0,
            ext_max: 0.0,
            duration: 0,
            parallel: false,
            ntry_mc: 100000,
            ins_fraction: 0.0,
            fraction_due: true,
            vol_lo: [0.0; 3],
            vol_hi: [0.0; 3],
            release: BTreeMap::new(),
            setup_note: None,
            at: a.get(2).cloned().unwrap_or_else(|| cmd.name.clone()),
        };
        while k < a.len() {
            let w = &a[k];
            let Some(v) = a.get(k + 1) else {
                return Err(if is_own_keyword(&w.text) {
                    err(w, "not enough arguments")
                } else {
                    err(w, "unknown keyword or wrong keyword order")
                });
            };
            let yes_no = |why: &str| match v.text.as_str() {
                "yes" => Ok(true),
                "no" => Ok(false),
                _ => Err(err(v, why)),
            };
            match w.text.as_str() {
                "insertion_face" => {
                    let Some(f) = fixes.iter().find(|f| f.id == v.text) else {
                        return Err(err(v, "Could not find fix mesh/surface id you provided"));
                    };
                    if !f.style.starts_with("mesh") {
                        return Err(err(
                            v,
                            "The fix belonging to the id you provided is not of type mesh",
                        ));
                    }
                    s.face_id = v.text.clone();
                }
                "extrude_length" => {
                    s.extrude_length = atof(&v.text);
                    if s.extrude_length < 0.0 {
                        return Err(err(v, "invalid extrude_length"));
                    }
                }
                "duration" | "duration_time" => {
                    s.duration = if w.text == "duration_time" {
                        (atof(&v.text) / world.dt) as i32 as i64
                    } else {
                        atol(&v.text) as i32 as i64
                    };
                    if s.duration < 1 {
                        return Err(err(v, "'duration' can not be < 1"));
                    }
                }
                "parallel" => s.parallel = yes_no("expecting 'yes' or 'no' for 'parallel'")?,
                "ntry_mc" => {
                    s.ntry_mc = atol(&v.text) as i32 as i64;
                    if s.ntry_mc < 1000 {
                        return Err(err(v, "ntry_mc must be > 1000"));
                    }
                }
                "save_template" => {
                    if yes_no("expecting 'yes' or 'no' for 'save_template'")? {
                        return Err(Diagnostic::error_at(
                            v.span,
                            "fix insert/stream: save_template yes is not supported by lmp-rs yet",
                        ));
                    }
                }
                _ => return Err(err(w, "unknown keyword or wrong keyword order")),
            }
            k += 2;
        }
        Ok(s)
    }

    /// FixInsert::setup of the first run: calc_insertion_properties and the start line.
    /// `face` is the insertion mesh after its own first setup (topology built).
    pub fn setup(&mut self, face: Option<&TriMesh>, dt: f64) -> Result<(), Diagnostic> {
        if self.base.setup_done {
            return Ok(());
        }
        self.base.setup_done = true;
        let at = self.at.clone();
        let (style, id) = (self.base.style.clone(), self.base.id.clone());
        let err = |why: &str| fix_error(&style, &id, &at, why);
        let Some(mesh) = face.filter(|_| !self.face_id.is_empty()) else {
            return Err(err("must define an insertion face"));
        };
        if !mesh.is_planar() {
            return Err(err("command requires a planar face for insertion"));
        }
        if self.base.all_in {
            return Err(Diagnostic::error_at(
                at.span,
                "fix insert/stream: all_in yes is not supported by lmp-rs yet",
            ));
        }
        self.face = mesh.tris.clone();
        self.area_acc.clear();
        let mut acc = 0.0;
        let mut owned = 0.0;
        for (i, t) in self.face.iter().enumerate() {
            let c = cross(&t.edge_vec[0], &t.edge_vec[1]);
            let a = 0.5 * mag(&c) * t.edge_len[0] * t.edge_len[1];
            acc = if i == 0 { a } else { a + acc };
            self.area_acc.push(acc);
            owned += a;
        }
        self.area = owned + 0.0;
        let v_insert = self.base.v_insert;
        let mut n = self.face[0].surface_norm;
        if dot(&v_insert, &n) < 0.0 {
            n = [-n[0], -n[1], -n[2]];
        }
        self.normal = n;
        let d = dot(&v_insert, &n);
        self.v_normal = [n[0] * d, n[1] * d, n[2] * d];
        if mag(&self.v_normal) < 1.0e-3 {
            return Err(err("insertion velocity projected on face normal is < 1e-3"));
        }
        self.p_ref = self.face[0].node[0];
        if mag(&v_insert) < 1e-5 {
            return Err(err("insertion velocity too low"));
        }
        self.extrusion(dt, &err)?;
        self.counts(dt, &err)?;
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for t in &self.face {
            for p in &t.node {
                for d in 0..3 {
                    lo[d] = lo[d].min(p[d]);
                    hi[d] = hi[d].max(p[d]);
                }
            }
        }
        let ext = [
            self.normal[0] * -self.extrude_length,
            self.normal[1] * -self.extrude_length,
            self.normal[2] * -self.extrude_length,
        ];
        for d in 0..3 {
            let (a, b) = (lo[d] + ext[d], hi[d] + ext[d]);
            self.vol_lo[d] = lo[d].min(a);
            self.vol_hi[d] = hi[d].max(b);
        }
        self.ext_min = 0.0;
        self.ext_max = self.extrude_length;
        let final_step = self.base.final_ins_step();
        if self.base.ninsert_exists && final_step < 0 {
            return Err(err("Particle insertion: Overflow - need too long for particle insertion. Please decrease # particles to insert or increase insertion rate"));
        }
        self.setup_note = Some(self.base.stats_start(final_step));
        Ok(())
    }

    /// insert_every from extrude_length, or extrude_length from insert_every (and
    /// duration), with LIGGGHTS's checks.
    fn extrusion(&mut self, dt: f64, err: &dyn Fn(&str) -> Diagnostic) -> Result<(), Diagnostic> {
        let b = &mut self.base;
        if b.insert_every == -1 && self.extrude_length == 0.0 {
            return Err(err("must define either 'insert_every' or 'extrude_length'"));
        }
        if b.insert_every > -1 && self.extrude_length > 0.0 {
            return Err(err(
                "must not provide both 'insert_every' and 'extrude_length'",
            ));
        }
        if self.extrude_length > 0.0 && self.duration > 0 {
            return Err(err("must not provide both 'extrude_length' and 'duration'"));
        }
        let rbound = b.dist.max_r_bound();
        let vn = mag(&self.v_normal);
        if b.insert_every == -1 {
            if self.extrude_length < 3. * rbound && (b.all_in || b.check_ol) {
                return Err(err("'extrude_length' is too small"));
            }
            b.insert_every = ((self.extrude_length + TINY) / (dt * vn)) as i32 as i64;
            if b.insert_every == 0 {
                return Err(err("insertion velocity too high or extrude_length too low"));
            }
        } else {
            if b.insert_every < 1 {
                return Err(err("'insert_every' must be > 0"));
            }
            if self.duration == 0 {
                self.duration = b.insert_every;
            } else if self.duration > b.insert_every {
                return Err(err("'duration' > 'insert_every' not allowed"));
            }
            self.extrude_length = self.duration as f64 * dt * vn;
            if self.extrude_length < 2. * rbound {
                return Err(err("'insert_every' or 'vel' is too small, or (bounding) radius of inserted particles too large"));
            }
        }
        Ok(())
    }

    /// ninsert, the flow rates, ninsert_per and massinsert.
    fn counts(&mut self, dt: f64, err: &dyn Fn(&str) -> Diagnostic) -> Result<(), Diagnostic> {
        let b = &mut self.base;
        let mass_expect = b.dist.massexpect;
        if b.ninsert == 0 && b.ninsert_exists {
            if b.massinsert / mass_expect > 2.0e9 {
                return Err(err("you are attempting to insert more than 2e9 particles. Reduce the mass to be inserted or increase the particle diameter"));
            }
            if b.massinsert > 0.0 {
                b.ninsert = ((b.massinsert + TINY) / mass_expect) as i32 as i64;
            } else {
                return Err(err("must define either 'nparticles' or 'mass'"));
            }
        }
        if b.nflowrate == 0.0 {
            if b.massflowrate == 0.0 {
                return Err(err("must define either 'massrate' or 'particlerate'"));
            }
            b.nflowrate = b.massflowrate / mass_expect;
        } else {
            b.massflowrate = b.nflowrate * mass_expect;
        }
        b.ninsert_per = b.nflowrate * (b.insert_every as f64 * dt);
        if b.ninsert_exists {
            b.massinsert = b.ninsert as f64 * mass_expect;
        }
        Ok(())
    }

    /// The `fix mesh/surface` ID of the insertion face.
    pub fn face_id(&self) -> &str {
        &self.face_id
    }

    /// The largest radius this fix inserts of type `itype`.
    pub fn max_rad(&self, itype: usize) -> f64 {
        self.base.max_rad(itype)
    }

    /// TriMesh::generateRandomOwnedGhost: a triangle by area, then a barycentric point.
    fn random_on_face(&mut self) -> Result<[f64; 3], Diagnostic> {
        let r = self.mesh_rng.uniform() * self.area;
        let n = self.face.len();
        let chosen = search_area(&self.area_acc, r, 0, n - 1);
        if chosen >= n {
            return Err(Diagnostic::error_at(
                self.at.span,
                "TriMesh::generate_random error",
            ));
        }
        let (mut u, mut v);
        loop {
            u = self.mesh_rng.uniform();
            v = self.mesh_rng.uniform();
            if u + v <= 1.0 {
                break;
            }
        }
        let (b0, b1, b2) = (1. - u - v, v, u);
        let nd = &self.face[chosen].node;
        let mut pos = [0.0; 3];
        for d in 0..3 {
            pos[d] = b0 * nd[0][d] + b1 * nd[1][d] + b2 * nd[2][d];
        }
        Ok(pos)
    }

    /// generate_random: a point on the face pushed back by a random depth.
    fn candidate(&mut self, rad: f64) -> Result<[f64; 3], Diagnostic> {
        let pos = self.random_on_face()?;
        let u = self.base.rng.uniform();
        let r = if self.base.check_ol {
            -(u * self.ext_max + rad + self.ext_min)
        } else {
            -(u * (self.ext_max - 2. * rad) + rad + self.ext_min)
        };
        Ok(self.push(pos, r))
    }

    fn push(&self, pos: [f64; 3], r: f64) -> [f64; 3] {
        let n = self.normal;
        let ext = [n[0] * r, n[1] * r, n[2] * r];
        [pos[0] + ext[0], pos[1] + ext[1], pos[2] + ext[2]]
    }

    /// calc_ins_fraction: the share of ntry_mc points of the extruded face in the box.
    fn calc_fraction(&mut self, domain: &Domain) -> Result<(), Diagnostic> {
        self.fraction_due = false;
        let mut n_in = 0i64;
        for _ in 0..self.ntry_mc {
            let pos = self.random_on_face()?;
            let r = -(self.base.rng.uniform() * self.extrude_length);
            if in_subdomain(domain, self.push(pos, r)) {
                n_in += 1;
            }
        }
        self.ins_fraction = n_in as f64 / self.ntry_mc as f64;
        if self.parallel {
            self.parallel_extent(domain);
        }
        if self.ins_fraction < 0.9 || self.ins_fraction > 1.1 {
            return Err(fix_error(&self.base.style, &self.base.id, &self.at, "insertion volume could not be distributed properly in parallel. Bad decomposition or insertion face extrusion is too small or outside domain"));
        }
        Ok(())
    }

    /// `parallel yes`: the depths of the box corners along the extrusion bound it.
    fn parallel_extent(&mut self, domain: &Domain) {
        let l = self.extrude_length;
        let (mut emin, mut emax) = (l, 0.0f64);
        for ix in 0..2 {
            for iy in 0..2 {
                for iz in 0..2 {
                    let c = [
                        if ix == 0 { domain.lo[0] } else { domain.hi[0] },
                        if iy == 0 { domain.lo[1] } else { domain.hi[1] },
                        if iz == 0 { domain.lo[2] } else { domain.hi[2] },
                    ];
                    let e = [
                        c[0] - self.p_ref[0],
                        c[1] - self.p_ref[1],
                        c[2] - self.p_ref[2],
                    ];
                    let d = -dot(&e, &self.normal);
                    if d > 0.0 && d < l {
                        emax = emax.max(d);
                        emin = emin.min(d);
                    } else if d < 0.0 {
                        emin = 0.0;
                    } else if d >= l {
                        emax = l;
                    }
                }
            }
        }
        if emin == l {
            emin = 0.0;
        }
        if emax == 0.0 {
            emax = l;
        }
        (self.ext_min, self.ext_max) = (emin, emax);
    }
}

fn is_own_keyword(w: &str) -> bool {
    matches!(
        w,
        "insertion_face"
            | "extrude_length"
            | "duration"
            | "duration_time"
            | "parallel"
            | "ntry_mc"
            | "save_template"
    )
}

/// searchElementByAreaAcc: LIGGGHTS's bisection over the accumulated areas.
fn search_area(acc: &[f64], area: f64, lo: usize, hi: usize) -> usize {
    let hit = |i: usize| (i < 1 || area > acc[i - 1]) && area <= acc[i];
    if hit(lo) {
        return lo;
    }
    if hit(hi) {
        return hi;
    }
    if hi <= lo + 1 && lo == hi {
        return usize::MAX;
    }
    let mid = (lo + hi) / 2;
    if mid == lo && hi == lo + 1 {
        // LIGGGHTS would recurse on (lo, hi) forever: no element holds `area`
        return usize::MAX;
    }
    if area > acc[mid] {
        search_area(acc, area, mid, hi)
    } else {
        search_area(acc, area, lo, mid)
    }
}

/// TriMesh::isInElement.
fn in_element(t: &Tri, pos: [f64; 3]) -> bool {
    let nd = &t.node;
    let v0 = sub3(nd[2], nd[0]);
    let v1 = sub3(nd[1], nd[0]);
    let v2 = sub3(pos, nd[0]);
    let d00 = dot(&v0, &v0);
    let d01 = dot(&v0, &v1);
    let d02 = dot(&v0, &v2);
    let d11 = dot(&v1, &v1);
    let d12 = dot(&v1, &v2);
    let inv = 1. / (d00 * d11 - d01 * d01);
    let u = (d11 * d02 - d01 * d12) * inv;
    let v = (d00 * d12 - d01 * d02) * inv;
    u > -SMALL_TRIMESH && v > -SMALL_TRIMESH && u + v < 1. + SMALL_TRIMESH
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn in_domain(domain: &Domain, p: [f64; 3]) -> bool {
    (0..3).all(|d| p[d] >= domain.lo[d] && p[d] <= domain.hi[d])
}

fn in_subdomain(domain: &Domain, p: [f64; 3]) -> bool {
    (0..3).all(|d| p[d] >= domain.lo[d] - SMALL_DMBRDR && p[d] < domain.hi[d] + SMALL_DMBRDR)
}

/// Domain::dist_subbox_borders.
fn border_distance(domain: &Domain, p: [f64; 3]) -> f64 {
    let mut dlo = f64::INFINITY;
    let mut dhi = f64::INFINITY;
    for d in 0..3 {
        dlo = dlo.min((domain.lo[d] - p[d]).abs());
        dhi = dhi.min((domain.hi[d] - p[d]).abs());
    }
    if dlo < dhi {
        dlo
    } else {
        dhi
    }
}

#[path = "insert_stream_step.rs"]
mod step;

impl FixStyle for InsertStream {
    fn forces_reneighbor(&self, ntimestep: i64) -> bool {
        self.base.next_reneighbor == ntimestep
    }

    fix_style_any!();
}

#[cfg(test)]
mod tests {
    use super::search_area;

    #[test]
    fn area_search_finds_the_element() {
        let acc = [1.0, 3.0, 6.0, 10.0];
        assert_eq!(search_area(&acc, 0.5, 0, 3), 0);
        assert_eq!(search_area(&acc, 3.0, 0, 3), 1);
        assert_eq!(search_area(&acc, 3.5, 0, 3), 2);
        assert_eq!(search_area(&acc, 9.9, 0, 3), 3);
    }
}
