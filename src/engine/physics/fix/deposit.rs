//! `fix ID group deposit N type M seed keyword values ...`: one atom every M steps, N in
//! all, at a random point of a region (LAMMPS 2021's fix_deposit.cpp: RanPark(seed) warmed
//! up 30 times; per attempt three uniform draws for x, y, z until the point is in the
//! region, then `global`/`local` one more for the height above the highest atom, then,
//! when no atom is nearer than `near`, three for vx, vy, vz). The new atom is a sphere of
//! LAMMPS's defaults (diameter 1, density 1) in the group `all` plus the fix's.

use super::pour::{max_tag, minimum_image, Inserted};
use super::{args, Fix};
use crate::diag::Diagnostic;
use crate::engine::geometry::region::Region;
use crate::engine::setup::random_park::RanPark;
use crate::engine::state::system::{Atoms, Domain};
use crate::engine::state::world::World;
use crate::io::printf::fmt_shortest;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

pub(super) const REGISTRY: &[Entry] = &[e(
    "deposit",
    Fix,
    Partial,
    "atoms (LAMMPS RanPark: same seed, same atoms); region, id max|next, global, local, near, \
     attempt, rate, vx vy vz, target, gaussian, units, its state in restart files; \
     mol/rigid/shake/orient refused",
)];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Height {
    Region,
    Global { lo: f64, hi: f64 },
    Local { lo: f64, hi: f64, deltasq: f64 },
}

#[derive(Clone, Debug)]
pub struct Deposit {
    ninsert: i64,
    ntype: usize,
    nfreq: i64,
    region: Option<Region>,
    lo: [f64; 3],
    hi: [f64; 3],
    idnext: bool,
    height: Height,
    nearsq: f64,
    maxattempt: i64,
    rate: Option<f64>,
    v: [(f64, f64); 3],
    target: Option<[f64; 3]>,
    /// `gaussian xmid ymid zmid sigma`.
    gaussian: Option<([f64; 3], f64)>,
    rng: RanPark,
    maxtag_all: i64,
    nfirst: i64,
    next_reneighbor: i64,
    ninserted: i64,
    /// 2025 warns once that some depositions failed (2025 §13).
    warned: bool,
}

fn illegal(w: &Word) -> Diagnostic {
    Diagnostic::error_at(w.span, "Illegal fix deposit command")
}

impl Deposit {
    /// `fix ID group deposit N type M seed ...` (FixDeposit's constructor and options()).
    pub fn parse(cmd: &Command, world: &World, regions: &[Region]) -> Result<Deposit, Diagnostic> {
        let a = &cmd.args;
        if a.len() < 7 {
            return Err(illegal(&cmd.name));
        }
        let domain = world.domain_or_err(cmd, "Fix")?;
        let ninsert = args::int(&a[3], "fix deposit N")?;
        let ntype = args::int(&a[4], "fix deposit type")?;
        let nfreq = args::int(&a[5], "fix deposit M")?;
        let seed = args::int(&a[6], "fix deposit seed")?;
        if seed <= 0 || seed > i64::from(i32::MAX) {
            return Err(illegal(&a[6]));
        }
        let mut d = Deposit {
            ninsert,
            ntype: ntype.max(0) as usize,
            nfreq,
            region: None,
            lo: [0.0; 3],
            hi: [0.0; 3],
            idnext: false,
            height: Height::Region,
            nearsq: 0.0,
            maxattempt: 10,
            rate: None,
            v: [(0.0, 0.0); 3],
            target: None,
            gaussian: None,
            rng: RanPark::new(seed as i32),
            maxtag_all: 0,
            nfirst: 0,
            next_reneighbor: 0,
            ninserted: 0,
            warned: false,
        };
        let (region, lattice) = d.options(cmd, regions)?;
        if ntype <= 0 || ntype as usize > world.ntypes {
            return Err(Diagnostic::error_at(
                a[4].span,
                "Invalid atom type in fix deposit command",
            ));
        }
        let Some(region) = region else {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Must specify a region in fix deposit",
            ));
        };
        let Some((lo, hi)) = region.extent() else {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Fix deposit region does not support a bounding box",
            ));
        };
        if region.is_dynamic() {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Fix deposit region cannot be dynamic",
            ));
        }
        if (0..3).any(|k| lo[k] < domain.lo[k] || hi[k] > domain.hi[k]) {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Deposition region extends outside simulation box",
            ));
        }
        d.region = Some(region.clone());
        d.lo = lo;
        d.hi = hi;
        d.scale(world, lattice);
        if d.idnext {
            d.maxtag_all = max_tag(&world.atoms);
        }
        // warmed up 30 times, as LAMMPS does against correlated consecutive seeds
        for _ in 0..30 {
            d.rng.uniform();
        }
        d.next_reneighbor = world.ntimestep + 1;
        d.nfirst = d.next_reneighbor - d.nfreq;
        Ok(d)
    }

    /// The keywords; returns the region and whether distances are in lattice units.
    fn options<'r>(
        &mut self,
        cmd: &Command,
        regions: &'r [Region],
    ) -> Result<(Option<&'r Region>, bool), Diagnostic> {
        let a = &cmd.args;
        let mut region = None;
        let mut lattice = true;
        let mut k = 7;
        while k < a.len() {
            let kw = &a[k];
            let w = |n: usize| a.get(k + n).ok_or_else(|| illegal(kw));
            let num = |n: usize| -> Result<f64, Diagnostic> {
                args::float(w(n)?, &format!("fix deposit {}", kw.text))
            };
            let step = match kw.text.as_str() {
                "region" => {
                    let r = w(1)?;
                    region = Some(regions.iter().find(|x| x.id == r.text).ok_or_else(|| {
                        Diagnostic::error_at(r.span, "Region ID for fix deposit does not exist")
                    })?);
                    2
                }
                "id" => {
                    self.idnext = match w(1)?.text.as_str() {
                        "max" => false,
                        "next" => true,
                        _ => return Err(illegal(w(1)?)),
                    };
                    2
                }
                "global" => {
                    self.height = Height::Global {
                        lo: num(1)?,
                        hi: num(2)?,
                    };
                    3
                }
                "local" => {
                    let delta = num(3)?;
                    self.height = Height::Local {
                        lo: num(1)?,
                        hi: num(2)?,
                        deltasq: delta * delta,
                    };
                    4
                }
                "near" => {
                    let r = num(1)?;
                    self.nearsq = r * r;
                    2
                }
                "attempt" => {
                    self.maxattempt = args::int(w(1)?, "fix deposit attempt")?;
                    2
                }
                "rate" => {
                    self.rate = Some(num(1)?);
                    2
                }
                t @ ("vx" | "vy" | "vz") => {
                    let d = usize::from(t.as_bytes()[1] - b'x');
                    self.v[d] = (num(1)?, num(2)?);
                    3
                }
                "target" => {
                    self.target = Some([num(1)?, num(2)?, num(3)?]);
                    4
                }
                "gaussian" => {
                    self.gaussian = Some(([num(1)?, num(2)?, num(3)?], num(4)?));
                    5
                }
                "units" => {
                    lattice = match w(1)?.text.as_str() {
                        "box" => false,
                        "lattice" => true,
                        _ => return Err(illegal(w(1)?)),
                    };
                    2
                }
                "mol" | "molfrac" | "rigid" | "shake" | "orient" => {
                    return Err(Diagnostic::error_at(
                        kw.span,
                        format!(
                            "fix deposit {}: molecule insertion is not supported by lmp-rs yet",
                            kw.text
                        ),
                    ))
                }
                _ => return Err(illegal(kw)),
            };
            k += step;
        }
        Ok((region, lattice))
    }

    /// `units lattice` (the default): heights and the rate along the vertical axis,
    /// distances by x, velocities and the target per axis.
    fn scale(&mut self, world: &World, lattice: bool) {
        let s = if lattice {
            world.lattice_spacing
        } else {
            [1.0; 3]
        };
        let up = if world.dimension == 2 { s[1] } else { s[2] };
        self.height = match self.height {
            Height::Region => Height::Region,
            Height::Global { lo, hi } => Height::Global {
                lo: lo * up,
                hi: hi * up,
            },
            Height::Local { lo, hi, deltasq } => Height::Local {
                lo: lo * up,
                hi: hi * up,
                deltasq: deltasq * (s[0] * s[0]),
            },
        };
        self.rate = self.rate.map(|r| r * up);
        self.nearsq *= s[0] * s[0];
        for (d, v) in self.v.iter_mut().enumerate() {
            *v = (v.0 * s[d], v.1 * s[d]);
        }
        if let Some((mid, sigma)) = &mut self.gaussian {
            for d in 0..3 {
                mid[d] *= s[d];
            }
            *sigma *= s[0];
        }
        if let Some(t) = &mut self.target {
            for d in 0..3 {
                t[d] *= s[d];
            }
        }
    }

    /// FixDeposit::init's warning for spheres: `near` below the separation of two
    /// particles that may touch (every deposited atom has radius 0.5).
    pub fn init_warning(&self, atoms: &Atoms, lammps_2025: bool) -> Option<String> {
        let maxrad = atoms.radius.iter().fold(0.0f64, |m, &r| m.max(r));
        let separation = (2.0f64 * 0.5).max(maxrad + 0.5);
        if self.nearsq.sqrt() >= separation {
            return None;
        }
        let at = if lammps_2025 {
            "src/src/fix_deposit.cpp:295"
        } else {
            "src/fix_deposit.cpp:291"
        };
        Some(format!(
            "WARNING: Fix deposit near setting < possible overlap separation {} ({at})",
            fmt_shortest(separation)
        ))
    }

    /// The radius pair styles reserve for this fix's future atoms of type `itype`.
    pub fn radius_of_type(&self, itype: usize) -> f64 {
        if itype == self.ntype {
            0.5
        } else {
            0.0
        }
    }

    /// `setup_pre_exchange`: the next multiple of M after nfirst, while atoms remain.
    pub fn setup_pre_exchange(&mut self, ntimestep: i64) {
        self.next_reneighbor = if self.ninserted < self.ninsert {
            self.nfirst + ((ntimestep - self.nfirst) / self.nfreq) * self.nfreq + self.nfreq
        } else {
            0
        };
    }

    /// A random point of the region (uniform in its box, or gaussian), drawn until the
    /// region holds it.
    fn point(&mut self) -> [f64; 3] {
        loop {
            let c = match self.gaussian {
                None => std::array::from_fn(|d| {
                    self.lo[d] + self.rng.uniform() * (self.hi[d] - self.lo[d])
                }),
                Some((mid, sigma)) => std::array::from_fn(|d| mid[d] + self.rng.gaussian() * sigma),
            };
            if self.region.as_ref().is_none_or(|r| r.matches(c)) {
                return c;
            }
        }
    }

    /// `FixDeposit::pre_exchange`: one deposition attempt series on its step.
    #[allow(clippy::too_many_arguments)]
    pub fn pre_exchange(
        &mut self,
        atoms: &mut Atoms,
        domain: &Domain,
        dim: usize,
        ntimestep: i64,
        dt: f64,
        group_bit: u32,
        lammps_2025: bool,
    ) -> Inserted {
        let mut out = Inserted::default();
        if self.next_reneighbor != ntimestep {
            return out;
        }
        let offset = match self.rate {
            Some(rate) => (ntimestep - self.nfirst) as f64 * dt * rate,
            None => 0.0,
        };
        if !self.idnext {
            self.maxtag_all = max_tag(atoms);
        }
        let up = if dim == 2 { 1 } else { 2 };
        let mut success = false;
        for _ in 0..self.maxattempt {
            let mut coord = self.point();
            coord[up] += offset;
            if let Height::Global { lo, hi } | Height::Local { lo, hi, .. } = self.height {
                let mut max = domain.lo[up];
                for i in 0..atoms.len() {
                    if let Height::Local { deltasq, .. } = self.height {
                        let d = minimum_image(
                            domain,
                            [coord[0] - atoms.x[i][0], coord[1] - atoms.x[i][1], 0.0],
                        );
                        let rsq = if dim == 2 {
                            d[0] * d[0]
                        } else {
                            d[0] * d[0] + d[1] * d[1]
                        };
                        if rsq > deltasq {
                            continue;
                        }
                    }
                    if atoms.x[i][up] > max {
                        max = atoms.x[i][up];
                    }
                }
                coord[up] = max + lo + self.rng.uniform() * (hi - lo);
            }
            let near = (0..atoms.len()).any(|i| {
                let x = atoms.x[i];
                let d = minimum_image(domain, [coord[0] - x[0], coord[1] - x[1], coord[2] - x[2]]);
                d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < self.nearsq
            });
            if near {
                continue;
            }
            let mut vnew: [f64; 3] = std::array::from_fn(|d| {
                self.v[d].0 + self.rng.uniform() * (self.v[d].1 - self.v[d].0)
            });
            if let Some(t) = self.target {
                let vel = (vnew[0] * vnew[0] + vnew[1] * vnew[1] + vnew[2] * vnew[2]).sqrt();
                let del = [t[0] - coord[0], t[1] - coord[1], t[2] - coord[2]];
                let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
                if rsq > 0.0 {
                    let rinv = (1.0 / rsq).sqrt();
                    vnew = std::array::from_fn(|d| del[d] * rinv * vel);
                }
            }
            // one process owns the whole box, and the part above its top
            let inside = |d: usize| coord[d] >= domain.lo[d] && coord[d] < domain.hi[d];
            let mine = (0..3).all(inside) || (coord[up] >= domain.hi[up] && (0..up).all(inside));
            if mine {
                let n = atoms.len();
                atoms.push_default(self.maxtag_all + 1, self.ntype, coord);
                atoms.mask[n] = 1 | group_bit;
                atoms.v[n] = vnew;
            }
            success = true;
            break;
        }
        if success {
            // LAMMPS books the atom in natoms even when no process took it
            out.atoms = 1;
            self.maxtag_all += 1;
            self.ninserted += 1;
        } else if !lammps_2025 {
            out.messages.push(
                "WARNING: Particle deposition was unsuccessful (src/fix_deposit.cpp:590)".into(),
            );
        } else if !self.warned {
            self.warned = true;
            out.messages.push(
                "WARNING: One or more particle depositions were unsuccessful \
                 (src/src/fix_deposit.cpp:598)"
                    .into(),
            );
        }
        self.next_reneighbor = if self.ninserted < self.ninsert {
            self.next_reneighbor + self.nfreq
        } else {
            0
        };
        out
    }
}

/// The first fix deposit (pair styles reserve radius for its future atoms).
pub fn first(fixes: &[Fix]) -> Option<&Deposit> {
    fixes.iter().find_map(|f| f.get::<Deposit>())
}

/// Fix deposit's hooks are called by the physics side itself (insertion between steps);
/// the run loop only asks it for its next_reneighbor.
impl super::FixStyle for Deposit {
    fn forces_reneighbor(&self, ntimestep: i64) -> bool {
        self.next_reneighbor == ntimestep
    }

    /// FixDeposit::write_restart: the generator's state, the count and the schedule.
    fn save_restart(&self, s: &mut crate::engine::physics::restart::FixState) {
        s.values = vec![
            f64::from(self.rng.state()),
            self.ninserted as f64,
            self.nfirst as f64,
            self.next_reneighbor as f64,
        ];
    }

    /// FixDeposit::restart: the generator reset to the saved seed (its Gaussian spare
    /// dropped, as RanPark::reset does), the count and the schedule's origin; setup then
    /// schedules the next deposition from them.
    fn load_restart(&mut self, s: &crate::engine::physics::restart::FixState) {
        let &[seed, ninserted, nfirst, next] = s.values.as_slice() else {
            return;
        };
        self.rng = RanPark::new(seed as i32);
        self.ninserted = ninserted as i64;
        self.nfirst = nfirst as i64;
        self.next_reneighbor = next as i64;
    }

    super::fix_style_any!();
}
