//! `fix pour` (LAMMPS 29 Sep 2021, GRANULAR/fix_pour.cpp), atom mode: every `nfreq`
//! steps up to `nper` spheres are dropped into a block or z-cylinder region without
//! overlapping the atoms already near it, drawn from LAMMPS's Park–Miller generator in
//! LAMMPS's order, so the same seed inserts the same particles (tags, positions,
//! diameters, densities, velocities) on the same steps.
//!
//! The insertion runs in `pre_exchange` of a step whose neighbour rebuild the fix forces
//! (`Neighbor::decide` returns early, before `ago` is advanced). Molecule mode (`mol`,
//! `rigid`, `shake`, `molfrac`) is refused.

use super::{args, Fix};
use crate::diag::Diagnostic;
use crate::engine::geometry::region::{Region, Shape};
use crate::engine::setup::random_park::RanPark;
use crate::engine::state::system::{Atoms, Domain};
use crate::engine::state::world::World;
use crate::engine::version::LogLayout;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

use std::f64::consts::PI;

mod keywords;

use self::keywords::{parse_keywords, Keywords};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[
    e("pour", Fix, Partial, "atoms (LAMMPS RanPark: same seed, same particles); block or z-cylinder region; diam one/range/poly, dens, vol, rate, vel, id, ignore; mol/rigid/shake refused"),
];

/// Tolerance of the gravity direction test (fix_pour.cpp EPSILON).
const EPSILON: f64 = 0.001;
/// Tolerance of the `diam poly` fraction sum.
const SMALL: f64 = 1.0e-10;

#[derive(Clone, Debug)]
enum Insertion {
    Block {
        lo: [f64; 3],
        hi: [f64; 3],
    },
    /// z-axis cylinder: centre (xc, yc), radius, z extent.
    Cylinder {
        xc: f64,
        yc: f64,
        rc: f64,
        zlo: f64,
        zhi: f64,
    },
}

#[derive(Clone, Debug)]
enum Diameter {
    One(f64),
    Range(f64, f64),
    /// (radius, fraction) pairs.
    Poly(Vec<(f64, f64)>),
}

#[derive(Clone, Debug)]
pub struct Pour {
    ninsert: i64,
    ntype: usize,
    region: Insertion,
    diam: Diameter,
    radius_max: f64,
    density: (f64, f64),
    maxattempt: i64,
    rate: f64,
    vx: (f64, f64),
    vy: (f64, f64),
    /// vz in 3-d, vy in 2-d (the velocity along gravity at the top of the region).
    vfall: f64,
    idnext: bool,
    rng: RanPark,
    /// −magnitude·ftm2v of the fix gravity found at creation.
    grav: f64,
    pub nfreq: i64,
    pub nper: i64,
    nfirst: i64,
    /// Fall time through the region; 2025 derives nfreq from it at the first init
    /// (2025 §4), until then `nfreq_pending`.
    t_fall: f64,
    nfreq_pending: bool,
    /// The warning of an insertion event that placed fewer spheres than asked (its text
    /// and source line are the release's: 2025 §4).
    fewer_warning: &'static str,
    ninserted: i64,
    /// Step of the next insertion (0: none).
    pub next_reneighbor: i64,
    maxtag_all: i64,
}

/// What one pre_exchange did: atoms added to the count and warnings to print.
#[derive(Debug, Default)]
pub struct Inserted {
    pub atoms: usize,
    pub messages: Vec<String>,
}

/// "Particle insertion: ..." with the last insertion step counted from `ntimestep`.
fn insertion_line(nper: i64, nfreq: i64, ninsert: i64, ntimestep: i64) -> String {
    let nfinal = ntimestep + 1 + (ninsert - 1) / nper * nfreq;
    format!("Particle insertion: {nper} every {nfreq} steps, {ninsert} by step {nfinal}")
}

fn illegal(w: &Word, why: &str) -> Diagnostic {
    Diagnostic::error_at(w.span, format!("Illegal fix pour command: {why}"))
}

/// `(x_acc, y_acc, z_acc)` of the first fix gravity (LAMMPS `find_fix_by_style("^gravity")`).
fn gravity(fixes: &[Fix]) -> Option<[f64; 3]> {
    fixes
        .iter()
        .find_map(|f| f.get::<super::Gravity>().map(|g| g.acc))
}

/// Magnitude and unit direction of fix gravity's acceleration. fix gravity keeps only
/// magnitude·direction; for the directions fix pour accepts (−z, −y within 1e-3) the
/// norm gives the magnitude back exactly when the direction is an axis (vector 0 0 -1,
/// spherical 0 -180: the off-axis parts are ~1e-16 and vanish in the square root).
fn magnitude_direction(acc: [f64; 3]) -> (f64, [f64; 3]) {
    let m = (acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]).sqrt();
    (m, [acc[0] / m, acc[1] / m, acc[2] / m])
}

impl Pour {
    /// `fix ID group pour N type seed keyword values ...`; returns the fix and the
    /// "Particle insertion: ..." line LAMMPS prints there (2021; 2025 prints it at the
    /// first init, [`Pour::first_init`]).
    pub fn parse(
        cmd: &Command,
        world: &World,
        regions: &[Region],
        fixes: &[Fix],
    ) -> Result<(Pour, Option<String>), Diagnostic> {
        let a = &cmd.args;
        let rest = &a[3.min(a.len())..];
        if rest.len() < 3 {
            return Err(args::missing(cmd, "fix pour N, type and seed"));
        }
        let domain = world.domain_or_err(cmd, "Fix")?;
        let ninsert = args::int(&rest[0], "fix pour N")?;
        let ntype = args::int(&rest[1], "fix pour type")?;
        let seed = args::int(&rest[2], "fix pour seed")?;
        if seed <= 0 || seed > i64::from(i32::MAX) {
            return Err(illegal(&rest[2], "seed must be a positive 32-bit integer"));
        }
        let dim = world.dimension;
        let Keywords {
            region,
            idnext,
            diam,
            radius_max,
            density,
            volfrac,
            maxattempt,
            rate,
            vx,
            vy,
            vfall,
        } = parse_keywords(cmd, regions, dim)?;
        if ntype <= 0 || ntype as usize > world.ntypes {
            return Err(Diagnostic::error_at(
                rest[1].span,
                "Invalid atom type in fix pour command",
            ));
        }
        let Some(region) = region else {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Must specify a region in fix pour",
            ));
        };
        let (ins, lo, hi) = insertion(cmd, region, domain, dim)?;
        let maxtag_all = if idnext { max_tag(&world.atoms) } else { 0 };
        // warmed up 30 times, as LAMMPS does against correlated consecutive seeds
        let mut rng = RanPark::new(seed as i32);
        for _ in 0..30 {
            rng.uniform();
        }
        let Some(acc) = gravity(fixes) else {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "No fix gravity defined for fix pour",
            ));
        };
        let (magnitude, _) = magnitude_direction(acc);
        if magnitude == 0.0 {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "fix pour: fix gravity has zero magnitude (or is disabled); not supported",
            ));
        }
        let grav = -magnitude * world.units.ftm2v;
        // nfreq: steps for a particle to fall from the top of the region to its bottom
        // while the region moves at `rate`
        let (v_relative, delta) = if dim == 3 {
            (vfall - rate, hi[2] - lo[2])
        } else {
            (vfall - rate, hi[1] - lo[1])
        };
        let t = (-v_relative - (v_relative * v_relative - 2.0 * grav * delta).sqrt()) / grav;
        let nfreq = (t / world.dt + 0.5) as i32 as i64;
        let nfirst = world.ntimestep + 1;

        let volume_one_of = |r: f64| {
            if dim == 3 {
                4.0 / 3.0 * PI * r * r * r
            } else {
                PI * r * r
            }
        };
        let volume = match ins {
            Insertion::Block { lo, hi } if dim == 3 => {
                let dy = f64::max(hi[1] - lo[1], 1.0);
                (hi[0] - lo[0]) * dy * (hi[2] - lo[2])
            }
            Insertion::Block { lo, hi } => (hi[0] - lo[0]) * (hi[1] - lo[1]),
            Insertion::Cylinder { rc, zlo, zhi, .. } => PI * rc * rc * (zhi - zlo),
        };
        let volume_one = match &diam {
            Diameter::One(_) | Diameter::Range(..) => volume_one_of(radius_max),
            Diameter::Poly(list) => {
                let mut v = 0.0;
                for &(r, f) in list {
                    v += volume_one_of(r) * f;
                }
                v
            }
        };
        let nper = (volfrac * volume / volume_one) as i32 as i64;
        if nper == 0 {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Fix pour insertion count per timestep is 0",
            ));
        }
        let sem = world.lammps.semantics();
        let message = (!sem.pour_nfreq_at_init)
            .then(|| insertion_line(nper, nfreq, ninsert, world.ntimestep));
        let fewer_warning = match sem.log_layout {
            LogLayout::Lammps2021 => {
                "WARNING: Less insertions than requested (src/GRANULAR/fix_pour.cpp:706)"
            }
            LogLayout::Lammps2025 => {
                "WARNING: Fewer insertions than requested (src/src/GRANULAR/fix_pour.cpp:691)"
            }
        };
        Ok((
            Pour {
                ninsert,
                ntype: ntype as usize,
                region: ins,
                diam,
                radius_max,
                density,
                maxattempt,
                rate,
                vx,
                vy,
                vfall,
                idnext,
                rng,
                grav,
                nfreq,
                nper,
                nfirst,
                t_fall: t,
                nfreq_pending: sem.pour_nfreq_at_init,
                fewer_warning,
                ninserted: 0,
                next_reneighbor: nfirst,
                maxtag_all,
            },
            message,
        ))
    }

    /// `FixPour::init`: gravity must still exist, point along −z (3-d) or −y (2-d),
    /// and be unchanged.
    pub fn init(&self, world: &World, fixes: &[Fix]) -> Result<(), Diagnostic> {
        let Some(acc) = gravity(fixes) else {
            return Err(Diagnostic::error("No fix gravity defined for fix pour"));
        };
        let (m, g) = magnitude_direction(acc);
        let want = if world.dimension == 3 {
            [0.0, 0.0, -1.0]
        } else {
            [0.0, -1.0, 0.0]
        };
        if (0..3).any(|d| (g[d] - want[d]).abs() > EPSILON) {
            return Err(Diagnostic::error(if world.dimension == 3 {
                "Gravity must point in -z to use with fix pour in 3d"
            } else {
                "Gravity must point in -y to use with fix pour in 2d"
            }));
        }
        if -m * world.units.ftm2v != self.grav {
            return Err(Diagnostic::error(
                "Gravity changed since fix pour was created",
            ));
        }
        Ok(())
    }

    /// LAMMPS 2025's first `FixPour::init` (2025 §4): nfreq = lround(t/dt) with the dt of
    /// the first run, and the first insertion on the next step. Returns the "Particle
    /// insertion" line 2025 prints there.
    pub fn first_init(&mut self, dt: f64, ntimestep: i64) -> Option<String> {
        if !self.nfreq_pending {
            return None;
        }
        self.nfreq_pending = false;
        self.nfreq = (self.t_fall / dt).round() as i64;
        self.nfirst = ntimestep + 1;
        self.next_reneighbor = self.nfirst;
        Some(insertion_line(
            self.nper,
            self.nfreq,
            self.ninsert,
            ntimestep,
        ))
    }

    /// `setup_pre_exchange`: each run inserts on its first step while particles remain.
    pub fn setup_pre_exchange(&mut self, ntimestep: i64) {
        self.next_reneighbor = if self.ninserted < self.ninsert {
            ntimestep + 1
        } else {
            0
        };
    }

    /// `extract("radius", itype)`: the largest radius this fix will insert of type
    /// `itype` (pair styles size their cutoffs with it before any such atom exists).
    pub fn radius_of_type(&self, itype: usize) -> f64 {
        if itype == self.ntype {
            self.radius_max
        } else {
            0.0
        }
    }

    fn radius_sample(&mut self) -> f64 {
        match &self.diam {
            Diameter::One(r) => *r,
            Diameter::Range(lo, hi) => lo + self.rng.uniform() * (hi - lo),
            Diameter::Poly(list) => {
                let value = self.rng.uniform();
                let mut i = 0;
                let mut sum = 0.0;
                while sum < value && i < list.len() {
                    sum += list[i].1;
                    i += 1;
                }
                list[i.max(1) - 1].0
            }
        }
    }

    /// A random point in the region at height `h` (z in 3-d, y in 2-d).
    fn xyz_random(&mut self, h: f64, dim: usize) -> [f64; 3] {
        match self.region {
            Insertion::Block { lo, hi } => {
                if dim == 3 {
                    let x = lo[0] + self.rng.uniform() * (hi[0] - lo[0]);
                    let y = lo[1] + self.rng.uniform() * (hi[1] - lo[1]);
                    [x, y, h]
                } else {
                    [lo[0] + self.rng.uniform() * (hi[0] - lo[0]), h, 0.0]
                }
            }
            Insertion::Cylinder { xc, yc, rc, .. } => loop {
                let r1 = self.rng.uniform() - 0.5;
                let r2 = self.rng.uniform() - 0.5;
                if r1 * r1 + r2 * r2 < 0.25 {
                    break [xc + 2.0 * r1 * rc, yc + 2.0 * r2 * rc, h];
                }
            },
        }
    }

    /// `FixPour::pre_exchange`: insert this step's particles (appended to `atoms` with
    /// tags after the current maximum). Returns the atoms added and any warning.
    pub fn pre_exchange(
        &mut self,
        atoms: &mut Atoms,
        domain: &Domain,
        dim: usize,
        ntimestep: i64,
        dt: f64,
        group_bit: u32,
    ) -> Inserted {
        let mut out = Inserted::default();
        if self.next_reneighbor != ntimestep {
            return out;
        }
        if !self.idnext {
            self.maxtag_all = max_tag(atoms);
        }
        let nnew = (self.ninsert - self.ninserted).min(self.nper);
        let (zlo, zhi) = match self.region {
            Insertion::Block { lo, hi } if dim == 3 => (lo[2], hi[2]),
            Insertion::Block { lo, hi } => (lo[1], hi[1]),
            Insertion::Cylinder { zlo, zhi, .. } => (zlo, zhi),
        };
        let shift = (ntimestep - self.nfirst) as f64 * dt * self.rate;
        let lo_current = zlo + shift;
        let hi_current = zhi + shift;

        // atoms that could overlap a new particle: (x, radius)
        let mut near: Vec<([f64; 3], f64)> = (0..atoms.len())
            .filter(|&i| {
                self.overlap(
                    atoms.x[i],
                    atoms.radius[i],
                    domain,
                    dim,
                    lo_current,
                    hi_current,
                )
            })
            .map(|i| (atoms.x[i], atoms.radius[i]))
            .collect();
        let nprevious = near.len();

        let maxiter = nnew * self.maxattempt;
        let mut attempt = 0;
        let mut nsuccess = 0;
        while nsuccess < nnew {
            let rn = self.rng.uniform();
            let h = hi_current - rn * rn * (hi_current - lo_current);
            let radtmp = self.radius_sample();
            let mut placed = None;
            while attempt < maxiter {
                attempt += 1;
                let c = self.xyz_random(h, dim);
                let clash = near.iter().any(|&(xn, rn)| {
                    let d = minimum_image(domain, [c[0] - xn[0], c[1] - xn[1], c[2] - xn[2]]);
                    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    let radsum = radtmp + rn;
                    rsq <= radsum * radsum
                });
                if !clash {
                    placed = Some(c);
                    break;
                }
            }
            let Some(coord) = placed else {
                break;
            };
            nsuccess += 1;
            near.push((coord, radtmp));
            // the fall velocity a particle would have reached from the region's top
            let vnew = if dim == 3 {
                let vx = self.vx.0 + self.rng.uniform() * (self.vx.1 - self.vx.0);
                let vy = self.vy.0 + self.rng.uniform() * (self.vy.1 - self.vy.0);
                let vz =
                    -(self.vfall * self.vfall + 2.0 * self.grav * (coord[2] - hi_current)).sqrt();
                [vx, vy, vz]
            } else {
                let vx = self.vx.0 + self.rng.uniform() * (self.vx.1 - self.vx.0);
                let vy =
                    -(self.vfall * self.vfall + 2.0 * self.grav * (coord[1] - hi_current)).sqrt();
                [vx, vy, 0.0]
            };
            let denstmp = self.density.0 + self.rng.uniform() * (self.density.1 - self.density.0);
            // one process owns the whole box, and the part above its top
            let inside = |d: usize| coord[d] >= domain.lo[d] && coord[d] < domain.hi[d];
            let up = dim - 1;
            let mine = (0..3).all(inside) || (coord[up] >= domain.hi[up] && (0..up).all(inside));
            if mine {
                let n = atoms.len();
                atoms.push_default(self.maxtag_all + 1, self.ntype, coord);
                atoms.mask[n] = 1 | group_bit;
                atoms.v[n] = vnew;
                atoms.radius[n] = radtmp;
                atoms.rmass[n] = 4.0 * PI / 3.0 * radtmp * radtmp * radtmp * denstmp;
            }
            self.maxtag_all += 1;
        }
        let ninserted_atoms = near.len() - nprevious;
        self.ninserted += ninserted_atoms as i64;
        if (ninserted_atoms as i64) < nnew {
            out.messages.push(self.fewer_warning.into());
        }
        out.atoms = ninserted_atoms;
        self.next_reneighbor = if self.ninserted < self.ninsert {
            self.next_reneighbor + self.nfreq
        } else {
            0
        };
        out
    }

    /// Could an atom at `x` with `radius` touch a particle inserted this step?
    fn overlap(
        &self,
        x: [f64; 3],
        radius: f64,
        domain: &Domain,
        dim: usize,
        lo_c: f64,
        hi_c: f64,
    ) -> bool {
        let delta = radius + self.radius_max;
        let out = |d: usize, lo: f64, hi: f64| outside(domain, d, x[d], lo - delta, hi + delta);
        match self.region {
            Insertion::Block { lo, hi } => {
                if dim == 3 {
                    !(out(0, lo[0], hi[0]) || out(1, lo[1], hi[1]) || out(2, lo_c, hi_c))
                } else {
                    !(out(0, lo[0], hi[0]) || out(1, lo_c, hi_c))
                }
            }
            Insertion::Cylinder { xc, yc, rc, .. } => {
                let d = minimum_image(domain, [x[0] - xc, x[1] - yc, 0.0]);
                let rsq = d[0] * d[0] + d[1] * d[1];
                let r = rc + delta;
                !(rsq > r * r || out(2, lo_c, hi_c))
            }
        }
    }
}

/// The insertion region (a block or a z-axis cylinder inside the box) and its bounds.
fn insertion(
    cmd: &Command,
    region: &Region,
    domain: &Domain,
    dim: usize,
) -> Result<(Insertion, [f64; 3], [f64; 3]), Diagnostic> {
    let outside =
        |lo: [f64; 3], hi: [f64; 3]| (0..3).any(|d| lo[d] < domain.lo[d] || hi[d] > domain.hi[d]);
    let ins = match &region.shape {
        Shape::Block { lo, hi } => Insertion::Block { lo: *lo, hi: *hi },
        Shape::Cylinder {
            axis,
            c1,
            c2,
            r,
            lo,
            hi,
        } => {
            if *axis != 2 {
                return Err(Diagnostic::error_at(
                    cmd.name.span,
                    "Must use a z-axis cylinder region with fix pour",
                ));
            }
            Insertion::Cylinder {
                xc: *c1,
                yc: *c2,
                rc: *r,
                zlo: *lo,
                zhi: *hi,
            }
        }
        _ => {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Must use a block or cylinder region with fix pour",
            ))
        }
    };
    let (lo, hi) = match ins {
        Insertion::Block { lo, hi } => (lo, hi),
        Insertion::Cylinder {
            xc,
            yc,
            rc,
            zlo,
            zhi,
        } => ([xc - rc, yc - rc, zlo], [xc + rc, yc + rc, zhi]),
    };
    if outside(lo, hi) {
        return Err(Diagnostic::error_at(
            cmd.name.span,
            "Insertion region extends outside simulation box",
        ));
    }
    if matches!(ins, Insertion::Cylinder { .. }) && dim == 2 {
        return Err(Diagnostic::error_at(
            cmd.name.span,
            "Must use a block region with fix pour for 2d simulations",
        ));
    }
    Ok((ins, lo, hi))
}

/// Is `value` outside [lo, hi] along `dim`, counting the periodic images of the range?
fn outside(domain: &Domain, dim: usize, value: f64, lo: f64, hi: f64) -> bool {
    let (boxlo, boxhi) = (domain.lo[dim], domain.hi[dim]);
    let outside_range = value < lo || value > hi;
    if !outside_range || !domain.periodic(dim) {
        return outside_range;
    }
    let prd = domain.len(dim);
    if (lo < boxlo && hi > boxhi) || (hi - lo) > prd {
        false
    } else if lo < boxlo {
        value > hi && value < lo + prd
    } else if hi > boxhi {
        value < lo && value > hi - prd
    } else {
        true
    }
}

/// `Domain::minimum_image` of an orthogonal box.
pub(super) fn minimum_image(domain: &Domain, mut d: [f64; 3]) -> [f64; 3] {
    for (k, dk) in d.iter_mut().enumerate() {
        if domain.periodic(k) {
            let prd = domain.len(k);
            let half = 0.5 * prd;
            while dk.abs() > half {
                if *dk < 0.0 {
                    *dk += prd;
                } else {
                    *dk -= prd;
                }
            }
        }
    }
    d
}

pub(super) fn max_tag(atoms: &Atoms) -> i64 {
    atoms.tag.iter().copied().max().unwrap_or(0).max(0)
}

/// Fix pour's hooks are called by the physics side itself (insertion between steps);
/// the run loop only asks it for its next_reneighbor.
impl super::FixStyle for Pour {
    fn forces_reneighbor(&self, ntimestep: i64) -> bool {
        self.next_reneighbor == ntimestep
    }

    super::fix_style_any!();
}
