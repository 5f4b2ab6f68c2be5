//! `fix ID group insert/pack seed S distributiontemplate D keyword values ...`
//! (LIGGGHTS-PUBLIC 3.8.0, fix_insert_pack.cpp): every `insert_every` steps (or `once`)
//! tops a region up to `particles_in_region` N, `volumefraction_region` φ or
//! `mass_in_region` M with spheres from a particle distribution, without overlapping the
//! atoms near it (`overlapcheck yes`) and, with `all_in yes`, entirely inside it.
//!
//! Draws come from three Park–Miller generators in LIGGGHTS's order: the insert's own
//! (counts, velocities, orientations), the distribution's (the split between templates)
//! and the region's, reset to the insert's seed + 12 at the first run setup (the
//! Monte-Carlo region volume, then every candidate position).
//!
//! The region must be a static side-in block or cylinder (insert_region.rs). In periodic boxes the overlap check sees the images of the atoms where
//! they are now; LIGGGHTS's ghost images are a step older (one process).

use super::distribution_discrete::Distribution;
use super::insert::{InsertBase, Placed};
use super::insert_region::InsRegion;
use super::template_sphere::{atof, atol, fix_error};
use super::{fix_style_any, Fix, FixStyle};
use crate::diag::Diagnostic;
use crate::engine::geometry::region::Region;
use crate::engine::setup::random_park::RanPark;
use crate::engine::state::system::{Atoms, Domain, Face};
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

use std::f64::consts::PI;

/// Support rows of the styles this file implements.
pub(crate) const REGISTRY: &[Entry] = &[e(
    "insert/pack",
    Fix,
    Partial,
    "LIGGGHTS (its Park-Miller draws and log lines): static block or cylinder region; particles_in_region, volumefraction_region, mass_in_region, insert_every, overlapcheck, all_in, vel constant/uniform/gaussian, omega constant, orientation, ntry_mc, maxattempt, random_distribute, start, verbose, warn_region, check_dist_from_subdomain_border",
)];

/// LIGGGHTS's region tolerance (region.cpp SMALL) and the domain's (SMALL_DMBRDR).
const SMALL: f64 = 1e-8;
const SMALL_DMBRDR: f64 = 1.0e-8;
/// insert/pack's own keywords (insert/rate/region reads them too).
const PACK_KEYWORDS: &[&str] = &[
    "region",
    "volumefraction_region",
    "particles_in_region",
    "mass_in_region",
    "ntry_mc",
    "warn_region",
    "check_dist_from_subdomain_border",
];
/// Give up on a region that has no room for a candidate (LIGGGHTS would loop forever).
const MAX_DRAWS: u64 = 100_000_000;

#[derive(Clone, Debug)]
pub struct InsertPack {
    pub base: InsertBase,
    /// `insert/rate/region` (insert_rate_region.rs): FixInsert's rate-driven count.
    pub(super) rate: bool,
    pub(super) lo: [f64; 3],
    pub(super) hi: [f64; 3],
    pub(super) dynamic: bool,
    shape: InsRegion,
    pub(super) ntry_mc: i64,
    volumefraction: f64,
    ntotal_region: i64,
    masstotal_region: f64,
    warn_region: bool,
    check_border: bool,
    pub(super) region_rng: RanPark,
    pub(super) region_volume: f64,
    pub(super) region_volume_local: f64,
    insertion_ratio: f64,
    /// Lines the run setup prints before the memory line, taken by the run.
    pub setup_note: Option<String>,
    /// The style word of the command: run-time errors point at it.
    at: Word,
}

/// Atoms and log lines of one pre_exchange.
#[derive(Debug, Default)]
pub struct Inserted {
    pub atoms: usize,
    pub messages: Vec<String>,
}

impl InsertPack {
    pub fn parse(
        cmd: &Command,
        world: &World,
        regions: &[Region],
        fixes: &[Fix],
        group_bit: u32,
    ) -> Result<InsertPack, Diagnostic> {
        let style_w = cmd.args.get(2).map_or("", |w| w.text.as_str());
        let rate = style_w == "insert/rate/region";
        let style: &str = if rate {
            "insert/rate/region"
        } else {
            "insert/pack"
        };
        let dt = Some(world.dt);
        let (mut base, mut k) = InsertBase::parse(cmd, fixes, group_bit, world.ntimestep, dt)?;
        base.maxrad = (1..=world.ntypes)
            .map(|t| base.max_rad(t))
            .fold(0.0, f64::max);
        let id = base.id.clone();
        let a = &cmd.args;
        let err = |w: &Word, why: &str| fix_error(style, &id, w, why);
        let ill = |w: &Word| super::insert::illegal(style, &id, w);
        let mut region: Option<&Region> = None;
        let mut p = InsertPack {
            base,
            rate,
            lo: [0.0; 3],
            hi: [0.0; 3],
            dynamic: false,
            shape: InsRegion::Block {
                lo: [0.0; 3],
                hi: [-1.0; 3],
            },
            ntry_mc: 100000,
            volumefraction: 0.0,
            ntotal_region: 0,
            masstotal_region: 0.0,
            warn_region: true,
            check_border: true,
            region_rng: RanPark::new(1),
            region_volume: 0.0,
            region_volume_local: 0.0,
            insertion_ratio: 0.0,
            setup_note: None,
            at: a.get(2).cloned().unwrap_or_else(|| cmd.name.clone()),
        };
        while k < a.len() {
            let w = &a[k];
            let Some(v) = a.get(k + 1) else {
                return Err(if rate && !PACK_KEYWORDS.contains(&w.text.as_str()) {
                    err(w, "unknown keyword or wrong keyword order")
                } else {
                    ill(w)
                });
            };
            let yes_no = |why: &str| match v.text.as_str() {
                "yes" => Ok(true),
                "no" => Ok(false),
                _ => Err(err(v, why)),
            };
            match w.text.as_str() {
                "region" => {
                    let Some(r) = regions.iter().find(|r| r.id == v.text) else {
                        return Err(err(v, "region ID does not exist"));
                    };
                    region = Some(r);
                }
                "volumefraction_region" => {
                    p.volumefraction = atof(&v.text);
                    if !(0.0..=1.0).contains(&p.volumefraction) {
                        return Err(err(v, "Invalid volumefraction"));
                    }
                }
                "particles_in_region" => {
                    p.ntotal_region = atol(&v.text);
                    if p.ntotal_region <= 0 {
                        return Err(err(v, "'ntotal_region' > 0 required"));
                    }
                }
                "mass_in_region" => {
                    p.masstotal_region = atof(&v.text);
                    if p.masstotal_region <= 0.0 {
                        return Err(err(v, "'masstotal_region' > 0 required"));
                    }
                }
                "ntry_mc" => {
                    p.ntry_mc = atol(&v.text);
                    if p.ntry_mc < 1000 {
                        return Err(err(v, "ntry_mc must be > 1000"));
                    }
                }
                "warn_region" => {
                    p.warn_region = yes_no("expecting 'yes' or 'no' after 'warn_region'")?
                }
                "check_dist_from_subdomain_border" => {
                    p.check_border =
                        yes_no("expecting 'yes' or 'no' after 'check_dist_from_subdomain_border'")?
                }
                _ if rate => return Err(err(w, "unknown keyword or wrong keyword order")),
                _ => return Err(err(w, "unknown keyword")),
            }
            k += 2;
        }
        if let Some(r) = region {
            p.shape = InsRegion::from_region(r).map_err(|why| {
                Diagnostic::error_at(cmd.name.span, format!("fix {style}: {why}"))
            })?;
            let (lo, hi) = p.shape.extent();
            (p.lo, p.hi) = (lo, hi);
            p.dynamic = r.motion.is_some();
        } else {
            p.hi = [-1.0; 3];
        }
        // insert/pack has no total (FixInsertPack's constructor)
        if !rate {
            p.base.ninsert_exists = false;
        }
        Ok(p)
    }

    /// Whether the region was given (LIGGGHTS checks it at the first setup).
    fn has_region(&self) -> bool {
        self.hi[0] >= self.lo[0]
    }

    /// FixInsert::setup of the first run: calc_insertion_properties and the start line.
    pub fn setup(&mut self, domain: &Domain, dt: f64) -> Result<(), Diagnostic> {
        let at = &self.at.clone();
        if self.base.setup_done {
            return Ok(());
        }
        self.base.setup_done = true;
        let (style, id) = (self.base.style.clone(), self.base.id.clone());
        let err = |why: &str| fix_error(&style, &id, at, why);
        if !self.has_region() {
            return Err(err("must define an insertion region"));
        }
        self.region_rng = RanPark::new(self.base.seed + 12);
        self.volume_mc(domain, at)?;
        if self.rate {
            return self.rate_setup(dt, at);
        }
        let (v, vl) = (self.region_volume, self.region_volume_local);
        if v <= 0.0 || vl < 0.0 || (vl - v) / v > 1e-3 {
            return Err(Diagnostic::error_at(
                at.span,
                "Fix insert: Region volume calculation with MC failed",
            ));
        }
        if self.dynamic {
            return Err(err("dynamic regions are not allowed"));
        }
        if self.base.insert_every < 0 {
            return Err(err("must define 'insert_every'"));
        }
        if self.base.ninsert > 0 || self.base.massinsert > 0.0 {
            return Err(err("specifying 'nparticles' or 'mass' not allowed"));
        }
        if self.base.nflowrate > 0.0 || self.base.massflowrate > 0.0 {
            return Err(err("specifying 'nflowrate' or 'massflowrate' not allowed"));
        }
        let defined = usize::from(self.volumefraction > 0.0)
            + usize::from(self.ntotal_region > 0)
            + usize::from(self.masstotal_region > 0.0);
        if defined != 1 {
            return Err(err("must define exactly one keyword out of 'volumefraction_region', 'particles_in_region', and 'mass_in_region'"));
        }
        self.setup_note = Some(self.base.stats_start(-1));
        Ok(())
    }

    /// Region::volume_mc on one process: ntry_mc points in the bounding box.
    pub(super) fn volume_mc(&mut self, domain: &Domain, at: &Word) -> Result<(), Diagnostic> {
        let cut = self.base.dist.max_r_bound();
        let (lo, hi) = (self.lo, self.hi);
        let (mut n_global, mut n_local) = (0i64, 0i64);
        for _ in 0..self.ntry_mc {
            let mut pos = [0.0; 3];
            for d in 0..3 {
                pos[d] = lo[d] + self.region_rng.uniform() * (hi[d] - lo[d]);
            }
            if !in_domain(domain, pos) {
                continue;
            }
            if self.matches(pos) {
                n_global += 1;
                if in_subdomain(domain, pos) && !(self.base.all_in && self.near_surface(pos, cut)) {
                    n_local += 1;
                }
            }
        }
        if n_global == 0 {
            return Err(Diagnostic::error_at(at.span, "Unable to calculate region volume. Possible sources of error: \n   (a) region volume is too small or out of domain (you may want to increase the 'volume_limit' in the input script)\n   (b) particles for insertion are too large when using all_in yes\n   (c) region is 2d, but should be 3d"));
        }
        let vol_bbox = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
        let n = self.ntry_mc as f64;
        self.region_volume = n_global as f64 / n * vol_bbox;
        let vol_local = n_local as f64 / n * vol_bbox;
        if vol_local < 1.0e-10 {
            return Err(Diagnostic::error_at(at.span, "Unable to calculate region volume. Possible sources of error: \n   (a) region volume is too small or out of domain (you may want to decrease the 'volume_limit' in the input script)\n   (b) particles for insertion are too large when using all_in yes\n   (c) region is 2d, but should be 3d\n"));
        }
        self.region_volume_local = vol_local * (self.region_volume / vol_local);
        Ok(())
    }

    fn matches(&self, x: [f64; 3]) -> bool {
        self.shape.matches(x)
    }

    fn near_surface(&self, x: [f64; 3], cut: f64) -> bool {
        self.shape.near_surface(x, cut)
    }

    fn matches_expanded(&self, x: [f64; 3], cut: f64) -> bool {
        self.shape.matches_expanded(x, cut)
    }

    /// The largest radius this fix inserts of type `itype`.
    pub fn max_rad(&self, itype: usize) -> f64 {
        self.base.max_rad(itype)
    }

    /// calc_ninsert_this: the spheres missing from the region.
    fn ninsert_this(
        &mut self,
        atoms: &Atoms,
        domain: &Domain,
        at: &Word,
    ) -> Result<i64, Diagnostic> {
        if self.rate {
            return self.rate_ninsert_this(domain, at);
        }
        if self.warn_region && self.bbox_outside(domain) {
            let fixed = domain.boundary.iter().flatten().any(|f| *f == Face::Fixed);
            if fixed {
                return Err(fix_error(&self.base.style, &self.base.id, at, "Insertion region extends outside simulation box and a fixed boundary is used.Please use non-fixed boundaries in this case only"));
            }
        }
        let (mut np, mut vol, mut mass) = (0i64, 0.0, 0.0);
        let c = 4. * PI / 3.;
        for i in 0..atoms.len() {
            if self.matches(atoms.x[i]) {
                np += 1;
                let r = atoms.radius[i];
                vol += c * r * r * r;
                mass += atoms.rmass[i];
            }
        }
        let n = if self.volumefraction > 0.0 {
            let target = self.volumefraction * self.region_volume;
            self.insertion_ratio = vol / target;
            ((target - vol) / self.base.dist.volexpect + self.base.rng.uniform()) as i32 as i64
        } else if self.ntotal_region > 0 {
            self.insertion_ratio = np as f64 / self.ntotal_region as f64;
            self.ntotal_region - np
        } else {
            self.insertion_ratio = mass / self.masstotal_region;
            ((self.masstotal_region - mass) / self.base.dist.massexpect + self.base.rng.uniform())
                as i32 as i64
        };
        if n < -200000 {
            return Err(fix_error(
                &self.base.style,
                &self.base.id,
                at,
                "overflow in particle number calculation: inserting too many particles in one step",
            ));
        }
        self.insertion_ratio = self.insertion_ratio.clamp(0.0, 1.0);
        Ok(n.max(0))
    }

    pub(super) fn bbox_outside(&self, domain: &Domain) -> bool {
        let min = [self.lo[0] + SMALL, self.lo[1] + SMALL, self.lo[2] + SMALL];
        let max = [self.hi[0] - SMALL, self.hi[1] - SMALL, self.hi[2] - SMALL];
        !in_domain(domain, min) || !in_domain(domain, max)
    }

    /// distribute_ninsert_this on one process.
    fn distribute(&mut self, n: i64, domain: &Domain, at: &Word) -> Result<i64, Diagnostic> {
        if domain.shrink_wrapped() {
            self.volume_mc(domain, at)?;
        }
        let fraction = self.region_volume_local / self.region_volume;
        if !self.base.exact_number {
            return Ok((fraction * n as f64 + self.base.rng.uniform()) as i32 as i64);
        }
        if fraction < 0.02 {
            return Err(Diagnostic::error_at(
                at.span,
                "Internal error distributing particles to processes",
            ));
        }
        // the one process's normalised fraction is x/x = 1 exactly: no remainder to draw
        Ok(n)
    }

    /// `FixInsert::pre_exchange` of insert/pack: insert this step's spheres. `dist_rng`
    /// is the distribution fix's generator.
    pub fn pre_exchange(
        &mut self,
        atoms: &mut Atoms,
        domain: &Domain,
        ntimestep: i64,
        dist: &mut Distribution,
    ) -> Result<Inserted, Diagnostic> {
        let at = &self.at.clone();
        let mut out = Inserted::default();
        if self.base.next_reneighbor != ntimestep || self.base.most_recent_ins_step == ntimestep {
            return Ok(out);
        }
        self.base.most_recent_ins_step = ntimestep;
        let mut n = self.ninsert_this(atoms, domain, at)?;
        let b = &mut self.base;
        // the last insertion of a total splits its count exactly, from then on
        if b.ninsert_exists && b.ninserted + n >= b.ninsert {
            n = (b.ninsert - b.ninserted).max(0);
            b.exact_number = true;
        }
        let n = self.distribute(n, domain, at)?;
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
        let rbound = self.base.dist.max_r_bound();
        let min_extent = (0..3).map(|d| domain.len(d)).fold(f64::INFINITY, f64::min);
        if min_extent < 2.2 * rbound {
            let dim = (0..3).find(|&d| domain.len(d) == min_extent).unwrap_or(0);
            out.messages.push(format!("WARNING: Particle insertion on proc 0: sub-domain is smaller than the bounding radius of insert particles to insert: \nMax. bounding sphere diameter is {:.6}, sub-domain extent in {} direction is only {:.6}  (./src/fix_insert.cpp:729)", 2.0 * rbound, ["x", "y", "z"][dim], min_extent));
        }
        const EXCEEDED: &str = "WARNING: INFO: Particle insertion: Number of particles to insert was slightly exceeded by random process";
        if exceeded {
            out.messages
                .push(format!("{EXCEEDED} (./src/fix_insert.cpp:736)"));
        }
        let mut near = if self.base.check_ol {
            self.load_near(atoms, domain)
        } else {
            Vec::new()
        };
        let placed = self.place(&list, &mut near, domain, at)?;
        if exceeded {
            out.messages
                .push(format!("{EXCEEDED} (./src/fix_insert.cpp:767)"));
        }
        let mass = self.base.create(atoms, &placed);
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

    /// load_xnear: the atoms (and periodic images) near the region, as (x, radius).
    fn load_near(&self, atoms: &Atoms, domain: &Domain) -> Vec<([f64; 3], f64)> {
        let maxrad = self.base.maxrad;
        let extend = 2.0 * maxrad;
        let mut blo = [0.0; 3];
        let mut bhi = [0.0; 3];
        for d in 0..3 {
            blo[d] = self.lo[d].max(domain.lo[d]) - extend;
            bhi[d] = self.hi[d].min(domain.hi[d]) + extend;
            if bhi[d] - blo[d] <= 0.0 {
                return Vec::new();
            }
        }
        let in_bb = |x: [f64; 3]| (0..3).all(|d| x[d] >= blo[d] && x[d] <= bhi[d]);
        let mut near = Vec::new();
        let shifts = |d: usize| -> Vec<f64> {
            if domain.periodic(d) {
                vec![0.0, domain.len(d), -domain.len(d)]
            } else {
                vec![0.0]
            }
        };
        let (sx, sy, sz) = (shifts(0), shifts(1), shifts(2));
        for i in 0..atoms.len() {
            let r = atoms.radius[i];
            let cut = if self.base.all_in { maxrad } else { r + maxrad };
            for &dx in &sx {
                for &dy in &sy {
                    for &dz in &sz {
                        let x = atoms.x[i];
                        let x = [x[0] + dx, x[1] + dy, x[2] + dz];
                        if self.matches_expanded(x, cut) && in_bb(x) {
                            near.push((x, r));
                        }
                    }
                }
            }
        }
        near
    }

    /// One candidate position: generate_random (or _shrinkby_cut with all_in).
    fn candidate(
        &mut self,
        domain: &Domain,
        rbound: f64,
        at: &Word,
    ) -> Result<[f64; 3], Diagnostic> {
        let mut lo = [0.0; 3];
        let mut diff = [0.0; 3];
        for d in 0..3 {
            lo[d] = self.lo[d].max(domain.lo[d]);
            let hi = self.hi[d].min(domain.hi[d]);
            if lo[d] >= hi {
                return Err(Diagnostic::error_at(
                    at.span,
                    "Impossible to generate random points on wrong sub-domain",
                ));
            }
            diff[d] = hi - lo[d];
        }
        if self.base.all_in && (0..3).any(|d| self.hi[d] - self.lo[d] < 2. * rbound) {
            return Err(Diagnostic::error_at(at.span, "Impossible to generate random points within region - region too small (smaller than twice the particle cutoff)"));
        }
        for _ in 0..MAX_DRAWS {
            let mut pos = [0.0; 3];
            for d in 0..3 {
                pos[d] = lo[d] + self.region_rng.uniform() * diff[d];
            }
            let ok = self.matches(pos) && !(self.base.all_in && self.near_surface(pos, rbound));
            if ok {
                return Ok(pos);
            }
        }
        Err(Diagnostic::error_at(
            at.span,
            "fix insert/pack: no random point found in the insertion region",
        ))
    }

    /// x_v_omega: place the spheres of `list` in order.
    fn place(
        &mut self,
        list: &[usize],
        near: &mut Vec<([f64; 3], f64)>,
        domain: &Domain,
        at: &Word,
    ) -> Result<Vec<Placed>, Diagnostic> {
        let n = list.len() as i64;
        let mut placed = Vec::new();
        if !self.base.check_ol {
            for &t in list {
                let rbound = self.base.dist.templates[t].radius;
                let x = self.candidate(domain, rbound, at)?;
                let v = self.base.velocity();
                self.base.orientation_draws();
                placed.push(Placed { template: t, x, v });
            }
            return Ok(placed);
        }
        let attempts = (n as i32).wrapping_mul(self.base.maxattempt as i32);
        let maxtry = if self.rate || self.insertion_ratio >= 1.0 {
            i64::from(attempts)
        } else {
            (f64::from(attempts) / (1. - self.insertion_ratio)) as i32 as i64
        };
        let mut ntry = 0;
        while ntry < maxtry && (placed.len() as i64) < n {
            let t = list[placed.len()];
            let r = self.base.dist.templates[t].radius;
            let mut done = false;
            while !done && ntry < maxtry {
                let mut x;
                loop {
                    x = self.candidate(domain, r, at)?;
                    ntry += 1;
                    let retry =
                        self.check_border && ntry < maxtry && border_distance(domain, x) < r;
                    if !retry {
                        break;
                    }
                }
                if ntry == maxtry {
                    break;
                }
                let v = self.base.velocity();
                self.base.orientation_draws();
                let clash = near.iter().any(|&(xn, rn)| {
                    let d = [x[0] - xn[0], x[1] - xn[1], x[2] - xn[2]];
                    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    let radsum = r + rn;
                    rsq <= radsum * radsum
                });
                if !clash {
                    near.push((x, r));
                    placed.push(Placed { template: t, x, v });
                    done = true;
                }
            }
        }
        Ok(placed)
    }
}

fn in_domain(domain: &Domain, p: [f64; 3]) -> bool {
    (0..3).all(|d| p[d] >= domain.lo[d] && p[d] <= domain.hi[d])
}

/// Domain::is_in_subdomain of the one process (the box, padded at its faces).
fn in_subdomain(domain: &Domain, p: [f64; 3]) -> bool {
    (0..3).all(|d| p[d] >= domain.lo[d] - SMALL_DMBRDR && p[d] < domain.hi[d] + SMALL_DMBRDR)
}

/// Domain::dist_subbox_borders: the distance to the nearest face of the box.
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

impl FixStyle for InsertPack {
    fn forces_reneighbor(&self, ntimestep: i64) -> bool {
        self.base.next_reneighbor == ntimestep
    }

    /// FixInsert::write_restart: the generator's state, the counts and the schedule.
    fn save_restart(&self, s: &mut crate::engine::physics::restart::FixState) {
        let b = &self.base;
        s.values = vec![
            f64::from(b.rng.state()),
            b.ninserted as f64,
            b.first_ins_step as f64,
            b.next_reneighbor as f64,
            b.massinserted,
        ];
    }

    /// FixInsert::restart: the generator reset to the saved state (its Gaussian spare
    /// dropped, as RanPark::reset does); the schedule kept unless the fix had finished.
    /// A restarted run is not bit-identical with liggghts's: liggghts's own restart
    /// changes the last bits (its atom order), but it inserts the same spheres.
    fn load_restart(&mut self, s: &crate::engine::physics::restart::FixState) {
        let &[seed, ninserted, first, next, mass] = s.values.as_slice() else {
            return;
        };
        let b = &mut self.base;
        // LIGGGHTS overwrites its `seed` too: the region's generator restarts from the
        // saved state + 12 at the next setup
        b.seed = seed as i32;
        b.rng = RanPark::new(seed as i32);
        b.ninserted = ninserted as i64;
        b.first_ins_step = first as i64;
        if next != 0.0 {
            b.next_reneighbor = next as i64;
        }
        b.massinserted = mass;
    }

    fix_style_any!();
}
