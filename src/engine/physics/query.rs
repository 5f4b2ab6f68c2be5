//! What the compute styles ask of the run's particles and lists between steps:
//! `compute contact/atom`, `coord/atom` and `pair/local`.

use super::comm::Comm;
use super::neighbor::{Bins, NeighList};
use super::particles::Particles;
use super::Physics;
use crate::diag::Diagnostic;
use crate::engine::state::system::Domain;
use crate::engine::state::world::World;

/// One row of `compute pair/local` (see [`Physics::pair_local`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PairLocalRow {
    pub itag: i64,
    pub jtag: i64,
    /// `dist`
    pub dist: f64,
    /// `force` (= F_ntot, the signed normal force including damping)
    pub force: f64,
    /// `fx fy fz` (normal part only: del·F_ntot/r)
    pub fxyz: [f64; 3],
    /// `p1 .. p12`: tangential force (3), |fs|, rolling force (3), |fr|, twisting torque,
    /// del (3).
    pub p: [f64; 12],
}

impl Physics {
    /// Whether the run's particles are the current atoms' with their ghosts as a fresh
    /// `borders` would make them: same box, ghost cutoff and owned x, radius and mask
    /// (bits), which a step's forward communication keeps the ghosts in line with.
    pub(super) fn run_particles_current(
        &self,
        world: &World,
        domain: &Domain,
        cutghost: f64,
    ) -> bool {
        let rs = &self.run;
        let a = &world.atoms;
        let n = a.len();
        let p = &rs.p;
        let bits = |u: &[[f64; 3]], v: &[[f64; 3]]| {
            u.iter()
                .zip(v)
                .all(|(x, y)| (0..3).all(|c| x[c].to_bits() == y[c].to_bits()))
        };
        rs.ready
            && rs.borders_domain.as_ref() == Some(domain)
            && rs.comm.cutghost.to_bits() == cutghost.to_bits()
            && p.nlocal == n
            && p.x.len() >= n
            && p.radius.len() >= n
            && p.mask.len() >= n
            && p.x.len() == p.radius.len()
            && bits(&p.x[..n], &a.x)
            && p.radius[..n]
                .iter()
                .zip(&a.radius)
                .all(|(x, y)| x.to_bits() == y.to_bits())
            && p.mask[..n] == a.mask[..]
    }

    /// `compute contact/atom`: for each local atom, the number of atoms j with
    /// r_ij ≤ r_i + r_j, counted for pairs whose i is in `group_bit` (both i and j are
    /// incremented), from a fresh half list of the current positions.
    pub fn contact_counts(&self, world: &World, group_bit: u32) -> Vec<f64> {
        let n = world.atoms.len();
        let mut counts = vec![0.0; n];
        let Some(domain) = &world.domain else {
            return counts;
        };
        let (cutneighmax, skin) = if self.run.ready {
            (self.run.cutneighmax, self.run.skin)
        } else {
            let skin = self.skin(world);
            match &self.pair {
                Some(p) => {
                    let mut p = p.clone();
                    match Self::init_pair(
                        &mut p,
                        &self.liggghts_props,
                        world,
                        &self.fixes,
                        self.freeze_bit(),
                        skin,
                    ) {
                        Ok((c, _, _, _)) => (c, skin),
                        Err(_) => return counts,
                    }
                }
                None => return counts,
            }
        };
        let cutghost = cutneighmax.max(world.comm_cutoff);
        // The run's owned and ghost particles when they are those of the current atoms
        // (as LAMMPS's occasional list uses the ghosts it has); otherwise fresh ones.
        let (mut fresh_p, mut fresh_comm) = (Particles::default(), Comm::default());
        let (p, comm) = if self.run_particles_current(world, domain, cutghost) {
            (&self.run.p, &self.run.comm)
        } else {
            fresh_p.load_local(&world.atoms);
            if fresh_comm
                .borders(&mut fresh_p, domain, world.dimension, cutghost)
                .is_err()
            {
                return counts;
            }
            (&fresh_p, &fresh_comm)
        };
        let newton = world.newton_pair;
        let Ok(mut bins) = Bins::setup(
            domain,
            world.dimension,
            cutneighmax,
            cutghost,
            self.neigh.binsize_user,
            newton,
        ) else {
            return counts;
        };
        // Counted as the pairs are found: the list itself is not needed.
        let mut all = vec![0.0; p.nall()];
        let counted = bins.each_listed_pair(p, skin, |i, j, rsq, radsum| {
            if p.mask[i] & group_bit != 0 && rsq <= radsum * radsum {
                all[i] += 1.0;
                all[j] += 1.0;
            }
        });
        if counted.is_err() {
            return counts;
        }
        if newton {
            comm.reverse_counts(&mut all);
        }
        counts.copy_from_slice(&all[..n]);
        counts
    }

    /// `compute ID g coord/atom cutoff rc [group g2]`: for each local atom in `group_bit`,
    /// the number of atoms in `jgroup_bit` (ghost images included) closer than `rc`;
    /// 0 for atoms outside the group. Uses the current positions and the cutoffs of the
    /// last run setup. Errors as LAMMPS: no pair style, or rc longer than the pair cutoff.
    /// Also returns the size of LAMMPS's occasional full list, which LAMMPS's run summary
    /// uses: "Total # of neighbors" = max(pair list size, this) when coord/atom ran last.
    pub fn coord_counts(
        &self,
        world: &World,
        rc: f64,
        group_bit: u32,
        jgroup_bit: u32,
    ) -> Result<(Vec<f64>, usize), Diagnostic> {
        let ranges = [(1, world.ntypes)];
        let (mut cols, full) =
            self.coord_counts_by_type(world, rc, group_bit, Some(jgroup_bit), &ranges)?;
        Ok((cols.pop().unwrap_or_default(), full))
    }

    /// ComputeCoordAtom::init's checks, after a run setup: a pair style, and a cutoff
    /// within its force cutoff.
    pub fn coord_cutoff_check(&self, rc: f64) -> Result<(), Diagnostic> {
        if self.pair.is_none() {
            return Err(Diagnostic::error(
                "Compute coord/atom requires a pair style be defined",
            ));
        }
        if !self.run.ready {
            return Err(Diagnostic::error(
                "compute coord/atom is available after the first run setup",
            ));
        }
        if rc > self.run.cutforce {
            return Err(Diagnostic::error(format!(
                "Compute coord/atom cutoff is longer than pairwise cutoff ({} > {})",
                rc, self.run.cutforce
            )));
        }
        Ok(())
    }

    /// [`Physics::coord_counts`] split into columns by ranges of neighbour types
    /// (`jgroup_bit` None: every neighbour, as LAMMPS's multi-column form counts).
    pub fn coord_counts_by_type(
        &self,
        world: &World,
        rc: f64,
        group_bit: u32,
        jgroup_bit: Option<u32>,
        ranges: &[(usize, usize)],
    ) -> Result<(Vec<Vec<f64>>, usize), Diagnostic> {
        self.coord_cutoff_check(rc)?;
        let Some(domain) = &world.domain else {
            return Err(Diagnostic::error(
                "compute coord/atom before the box exists",
            ));
        };
        let mut p = Particles::default();
        p.load_local(&world.atoms);
        let mut comm = Comm::default();
        comm.borders(&mut p, domain, world.dimension, self.run.cutghost)
            .map_err(Diagnostic::from)?;
        let mut bins = Bins::setup(
            domain,
            world.dimension,
            self.run.cutneighmax,
            self.run.cutghost,
            self.neigh.binsize_user,
            false,
        )
        .map_err(Diagnostic::from)?;
        bins.count_within_types(
            &p,
            rc,
            group_bit,
            jgroup_bit,
            ranges,
            &self.run.cutneighsq,
            world.ntypes,
        )
        .map_err(Diagnostic::from)
    }

    /// `compute ID g pair/local ... [cutoff type|radius]` for pair granular: one row per
    /// pair with both atoms in `group_bit`, in LAMMPS's row order (a half size list built
    /// from the current positions), with its newton-off de-duplication of own-ghost pairs;
    /// contact history comes from the pair's own list. `cutoff_radius` selects
    /// `cutoff radius` (r < ri+rj) instead of the default `cutoff type`. Like LAMMPS, the
    /// values use the current owned velocities but the ghost velocities of the last
    /// force computation.
    pub fn pair_local(
        &self,
        world: &World,
        group_bit: u32,
        cutoff_radius: bool,
    ) -> Result<Vec<PairLocalRow>, Diagnostic> {
        let Some(pair) = self.pair.as_ref().and_then(|p| p.granular()) else {
            return Err(Diagnostic::error(
                "compute pair/local is implemented for pair_style granular only",
            ));
        };
        let rs = &self.run;
        if !rs.ready || rs.list.first.len() != rs.p.nlocal + 1 {
            return Err(Diagnostic::error(
                "compute pair/local is available after a run setup",
            ));
        }
        let p = &rs.p;
        let a = &world.atoms;
        let nlocal = p.nlocal;
        if a.len() != nlocal {
            return Err(Diagnostic::error(
                "atoms changed since the last force computation",
            ));
        }
        let n1 = world.ntypes + 1;
        let dnum = rs.dnum;
        // LAMMPS builds this occasional list at output time: bins of the last rebuild,
        // distances of the current (ghost: last communicated) positions.
        let Some(bins) = &rs.bins else {
            return Err(Diagnostic::error(
                "compute pair/local is available after a run setup",
            ));
        };
        let mut list = NeighList::default();
        bins.build_from_bins(p, rs.skin, usize::MAX, &mut list)
            .map_err(Diagnostic::from)?;
        let vel = |k: usize| -> ([f64; 3], [f64; 3]) {
            if k < nlocal {
                (a.v[k], a.omega[k])
            } else {
                (p.v[k], p.omega[k])
            }
        };
        let mut rows = Vec::new();
        for i in 0..nlocal {
            if p.mask[i] & group_bit == 0 {
                continue;
            }
            let (xi, itag, itype) = (p.x[i], p.tag[i], p.type_[i]);
            for slot in list.first[i]..list.first[i + 1] {
                let j = list.j[slot] as usize;
                if p.mask[j] & group_bit == 0 {
                    continue;
                }
                if !rs.newton && j >= nlocal {
                    let jtag = p.tag[j];
                    let xj = p.x[j];
                    let skip = if itag > jtag {
                        (itag + jtag) % 2 == 0
                    } else if itag < jtag {
                        (itag + jtag) % 2 == 1
                    } else {
                        xj[2] < xi[2]
                            || (xj[2] == xi[2]
                                && (xj[1] < xi[1] || (xj[1] == xi[1] && xj[0] < xi[0])))
                    };
                    if skip {
                        continue;
                    }
                }
                let delx = xi[0] - p.x[j][0];
                let dely = xi[1] - p.x[j][1];
                let delz = xi[2] - p.x[j][2];
                let rsq = delx * delx + dely * dely + delz * delz;
                let jtype = p.type_[j];
                if cutoff_radius {
                    let radsum = p.radius[i] + p.radius[j];
                    if rsq >= radsum * radsum {
                        continue;
                    }
                } else if rsq >= rs.cutsq.get(itype * n1 + jtype).copied().unwrap_or(0.0) {
                    continue;
                }
                let (vi, wi) = vel(i);
                let (vj, wj) = vel(j);
                // The pair's history slot for (i, j) (LAMMPS searches i's pair list).
                let (s0, s1) = (rs.list.first[i], rs.list.first[i + 1]);
                let pslot = (s0..s1).find(|&k| rs.list.j[k] as usize == j);
                let hist = pslot
                    .and_then(|k| rs.hist.get(k * dnum..k * dnum + dnum))
                    .unwrap_or(&[]);
                let touched = pslot.is_some_and(|k| rs.touch.get(k).copied().unwrap_or(false));
                let s = pair.single(
                    xi,
                    p.x[j],
                    vi,
                    vj,
                    wi,
                    wj,
                    p.radius[i],
                    p.radius[j],
                    p.rmass[i],
                    p.rmass[j],
                    itype,
                    jtype,
                    p.mask[i] & rs.freeze_bit != 0,
                    p.mask[j] & rs.freeze_bit != 0,
                    hist,
                    touched,
                );
                let r = rsq.sqrt();
                rows.push(PairLocalRow {
                    itag,
                    jtag: p.tag[j],
                    dist: r,
                    force: r * s.fforce,
                    fxyz: [delx * s.fforce, dely * s.fforce, delz * s.fforce],
                    p: s.svector,
                });
            }
        }
        Ok(rows)
    }
}
