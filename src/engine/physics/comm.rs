//! Ghost atoms of the single-process "brick" communication (`CommBrick::setup/borders`)
//! and the forward and reverse communication over them. The order in which borders
//! creates ghosts decides the order in which forces are summed.

use super::neighbor::Collections;
use super::neighbor::NeighborError;
use super::particles::{ForceAccum, Particles};
use crate::engine::state::system::Domain;

/// One border swap: which atoms were sent (`sendlist`, indices into the particle arrays),
/// the shift applied, and where the images start.
#[derive(Clone, Debug, Default)]
struct Swap {
    sendlist: Vec<usize>,
    shift: [f64; 3],
    firstrecv: usize,
    /// The dimension crossed and its direction (LAMMPS's pbc flags: ±1 there).
    dim: usize,
    sign: f64,
}

/// `fix deform ... remap v` (LAMMPS's deform_vremap): an atom of the fix's group that
/// crosses a periodic face, or is imaged across one as a ghost, gains the box edge's
/// velocity `h_rate` in that dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VRemap {
    pub h_rate: [f64; 3],
    pub group_bit: u32,
}

impl VRemap {
    /// The velocity offset of an image `sign` periods away in `dim` (pack_comm_vel's
    /// dv = pbc·h_rate, the tilt terms zero on an orthogonal box).
    fn offset(&self, dim: usize, sign: f64) -> [f64; 3] {
        let pbc = |d: usize| if d == dim { sign } else { 0.0 };
        [
            pbc(0) * self.h_rate[0] + 0.0 + 0.0,
            pbc(1) * self.h_rate[1] + 0.0,
            pbc(2) * self.h_rate[2],
        ]
    }
}

/// Ghost bookkeeping of the single-process "brick" communication.
#[derive(Clone, Debug, Default)]
pub struct Comm {
    swaps: Vec<Swap>,
    pub cutghost: f64,
    /// Set while a fix deform remaps velocities.
    pub vremap: Option<VRemap>,
    /// `comm_style tiled`: one swap per direction, the send boxes of
    /// `CommTiled::setup` on one process (half-open, bounds from the box's far face).
    pub tiled: bool,
}

/// `comm_modify mode multi`: each collection's ghost cutoff (`cutghostmulti`), which
/// bounds the slab its atoms are sent from; `cutghost` still sets how many swaps.
#[derive(Clone, Debug, PartialEq)]
pub struct MultiGhost {
    pub collections: Collections,
    pub cut: Vec<f64>,
}

impl Comm {
    /// `CommBrick::setup` + `borders`: create ghost images of owned (and earlier ghost)
    /// atoms within `cutghost` of periodic faces, dimension by dimension.
    pub fn borders(
        &mut self,
        p: &mut Particles,
        domain: &Domain,
        dimension: usize,
        cutghost: f64,
    ) -> Result<(), NeighborError> {
        self.borders_multi(p, domain, dimension, cutghost, None)
    }

    /// [`Comm::borders`], under `comm_modify mode multi` when `multi` is given: an atom
    /// is sent when within its collection's cutoff of the face.
    pub fn borders_multi(
        &mut self,
        p: &mut Particles,
        domain: &Domain,
        dimension: usize,
        cutghost: f64,
        multi: Option<&MultiGhost>,
    ) -> Result<(), NeighborError> {
        self.cutghost = cutghost;
        self.swaps.clear();
        p.truncate(p.nlocal);
        if cutghost <= 0.0 {
            return Ok(());
        }
        // mode multi: the collection of each atom present (ghosts keep their source's)
        let mut coll: Vec<usize> = Vec::new();
        for dim in 0..3 {
            // One process: only periodic dimensions exchange with (images of) themselves.
            if !domain.periodic(dim) || (dimension == 2 && dim == 2) {
                continue;
            }
            let prd = domain.len(dim);
            // LAMMPS would stack this many periodic images; beyond a few it is a mistake.
            if prd.is_nan() || prd <= 0.0 || cutghost / prd > 100.0 {
                return Err(format!(
                    "Periodic box length {prd} is far smaller than the ghost cutoff {cutghost}"
                )
                .into());
            }
            if self.tiled && cutghost > prd {
                return Err(
                    "Communication cutoff for comm_style tiled cannot exceed periodic box length"
                        .into(),
                );
            }
            let maxneed = (cutghost / prd) as usize + 1;
            let sublo = domain.lo[dim];
            let subhi = domain.hi[dim];
            let mid = 0.5 * (sublo + subhi);
            let mut nfirst = 0;
            let mut nlast = 0;
            for ineed in 0..2 * maxneed {
                // Even swaps send atoms near the lower face to the image above (+prd), odd
                // swaps those near the upper face to the image below (-prd). Both swaps of
                // a pair examine the atoms present when the pair started; later pairs only
                // the ghosts the previous pair created.
                if ineed % 2 == 0 {
                    nfirst = nlast;
                    nlast = p.nall();
                }
                let (lo, hi, sign) = if ineed % 2 == 0 {
                    let lo = if ineed < 2 { f64::NEG_INFINITY } else { mid };
                    (lo, sublo + cutghost, 1.0)
                } else {
                    let hi = if ineed < 2 { f64::INFINITY } else { mid };
                    (subhi - cutghost, hi, -1.0)
                };
                let mut shift = [0.0; 3];
                shift[dim] = sign * prd;
                let mut sendlist = Vec::new();
                if self.tiled {
                    self.tiled_sends(
                        p,
                        domain,
                        dim,
                        ineed,
                        nlast,
                        multi,
                        &mut coll,
                        &mut sendlist,
                    )?;
                } else if let Some(m) = multi {
                    for i in coll.len()..p.nall() {
                        coll.push(m.collections.of(p.type_[i], p.radius[i])?);
                    }
                    for i in nfirst..nlast {
                        let c = p.x[i][dim];
                        let cut = m.cut[coll[i]];
                        let (lo, hi) = if ineed % 2 == 0 {
                            (lo, sublo + cut)
                        } else {
                            (subhi - cut, hi)
                        };
                        if c >= lo && c <= hi {
                            sendlist.push(i);
                        }
                    }
                } else {
                    for i in nfirst..nlast {
                        let c = p.x[i][dim];
                        if c >= lo && c <= hi {
                            sendlist.push(i);
                        }
                    }
                }
                let firstrecv = p.nall();
                for &s in &sendlist {
                    p.push_image(s, shift);
                }
                if let Some(vr) = self.vremap {
                    let dv = vr.offset(dim, sign);
                    Self::add_vremap(p, &sendlist, firstrecv, dv, vr.group_bit);
                }
                self.swaps.push(Swap {
                    sendlist,
                    shift,
                    firstrecv,
                    dim,
                    sign,
                });
            }
        }
        Ok(())
    }

    /// `CommTiled::borders`' send list of swap `ineed` (0: lower face, sent to the
    /// image above; 1: upper face) in dimension `dim` on one process: the atoms (owned,
    /// and ghosts of earlier dimensions) in the half-open send box, whose faces LAMMPS
    /// derives from the far face of the box and the period.
    #[allow(clippy::too_many_arguments)]
    fn tiled_sends(
        &self,
        p: &Particles,
        domain: &Domain,
        dim: usize,
        ineed: usize,
        nlast: usize,
        multi: Option<&MultiGhost>,
        coll: &mut Vec<usize>,
        sendlist: &mut Vec<usize>,
    ) -> Result<(), NeighborError> {
        let (lo, hi, prd) = (domain.lo, domain.hi, domain.len(dim));
        if let Some(m) = multi {
            for i in coll.len()..p.nall() {
                coll.push(m.collections.of(p.type_[i], p.radius[i])?);
            }
        }
        for i in 0..nlast {
            let cut = multi.map_or(self.cutghost, |m| m.cut[coll[i]]);
            let x = p.x[i];
            let (a, b) = if ineed == 0 {
                (lo[dim], (hi[dim] - prd + cut).min(hi[dim]))
            } else {
                ((lo[dim] + prd - cut).max(lo[dim]), hi[dim])
            };
            if !(x[dim] >= a && x[dim] < b) {
                continue;
            }
            // earlier dimensions: the box widened by the cutoff on both sides
            let inside = (0..dim).all(|d| x[d] >= lo[d] - cut && x[d] < hi[d] + cut);
            // later dimensions: the box itself
            let inside = inside && (dim + 1..3).all(|d| x[d] >= lo[d] && x[d] < hi[d]);
            if inside {
                sendlist.push(i);
            }
        }
        Ok(())
    }

    /// The box changed between borders (fix deform): the ghosts' shifts are the flags
    /// times the current box lengths, as `pack_comm` computes them from `domain->prd`.
    pub fn set_box(&mut self, domain: &Domain) {
        for s in &mut self.swaps {
            s.shift[s.dim] = s.sign * domain.len(s.dim);
        }
    }

    /// [`Comm::forward`] of what changes every step (x, v, ω; LAMMPS's `pack_comm_vel`
    /// without `radvary`), when the sources' radius and rmass are unchanged.
    pub fn forward_moving(&self, p: &mut Particles) {
        for s in &self.swaps {
            for (k, &src) in s.sendlist.iter().enumerate() {
                let g = s.firstrecv + k;
                let x = p.x[src];
                p.x[g] = [x[0] + s.shift[0], x[1] + s.shift[1], x[2] + s.shift[2]];
                p.v[g] = p.v[src];
                p.omega[g] = p.omega[src];
            }
            if let Some(vr) = self.vremap {
                let dv = vr.offset(s.dim, s.sign);
                Self::add_vremap(p, &s.sendlist, s.firstrecv, dv, vr.group_bit);
            }
        }
    }

    /// A deforming box's velocity offset on a swap's ghosts: LAMMPS tests the mask of
    /// the k-th owned atom for the k-th ghost (its pack loops index `mask` by the list
    /// position, not the source), so the same test here.
    fn add_vremap(p: &mut Particles, sendlist: &[usize], firstrecv: usize, dv: [f64; 3], bit: u32) {
        for k in 0..sendlist.len() {
            if p.mask[k] & bit != 0 {
                let g = firstrecv + k;
                for c in 0..3 {
                    p.v[g][c] += dv[c];
                }
            }
        }
    }

    /// `forward_comm`: refresh ghost positions and velocities from their sources, and their
    /// radius and mass (a second pass in the same swap order, so a ghost that is a later
    /// swap's source is already refreshed).
    pub fn forward(&self, p: &mut Particles) {
        self.forward_moving(p);
        for s in &self.swaps {
            for (k, &src) in s.sendlist.iter().enumerate() {
                let g = s.firstrecv + k;
                p.radius[g] = p.radius[src];
                p.rmass[g] = p.rmass[src];
            }
        }
    }

    /// `reverse_comm` of forces and torques (newton on): ghost contributions are added
    /// to their sources, last swap first.
    pub fn reverse(&self, acc: &mut ForceAccum) {
        for s in self.swaps.iter().rev() {
            for (k, &dst) in s.sendlist.iter().enumerate() {
                let g = s.firstrecv + k;
                let (fg, tg) = (acc.f[g], acc.torque[g]);
                for c in 0..3 {
                    acc.f[dst][c] += fg[c];
                }
                for c in 0..3 {
                    acc.torque[dst][c] += tg[c];
                }
            }
        }
    }

    /// Reverse communication of the per-atom virial (`compute stress/atom`, newton on).
    pub fn reverse_vatom(&self, vatom: &mut [[f64; 6]]) {
        for s in self.swaps.iter().rev() {
            for (k, &dst) in s.sendlist.iter().enumerate() {
                let vg = vatom[s.firstrecv + k];
                for c in 0..6 {
                    vatom[dst][c] += vg[c];
                }
            }
        }
    }

    /// Reverse communication of a per-atom count.
    pub fn reverse_counts(&self, counts: &mut [f64]) {
        for s in self.swaps.iter().rev() {
            for (k, &dst) in s.sendlist.iter().enumerate() {
                counts[dst] += counts[s.firstrecv + k];
            }
        }
    }

    /// Owner (local index) of every particle, following ghost chains.
    pub fn owners(&self, p: &Particles) -> Vec<usize> {
        let mut own: Vec<usize> = (0..p.nall()).collect();
        for s in &self.swaps {
            for (k, &src) in s.sendlist.iter().enumerate() {
                own[s.firstrecv + k] = own[src];
            }
        }
        own
    }
}
