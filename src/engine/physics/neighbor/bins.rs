//! Bin geometry (`NBinStandard::setup_bins`) and the binning of the particles.

use super::collections::Collections;
use super::multi::Multi;
use super::stencil::stencil;
use super::NeighborError;
use crate::engine::physics::particles::Particles;
use crate::engine::state::system::Domain;

/// Bin geometry (`NBinStandard::setup_bins`) and stencil (`NStencil::create_setup`).
#[derive(Clone, Debug, Default)]
pub struct Bins {
    pub(super) nbin: [i32; 3],
    pub(super) mbinlo: [i32; 3],
    pub(super) mbin: [i32; 3],
    pub(super) bininv: [f64; 3],
    pub(super) bboxlo: [f64; 3],
    pub(super) bboxhi: [f64; 3],
    pub(super) stencil: Vec<i32>,
    pub(super) half_stencil: bool,
    pub(super) binhead: Vec<i32>,
    pub(super) next: Vec<i32>,
    pub(super) atom2bin: Vec<i32>,
    /// `neighbor ... multi`: the per-collection grids and stencils, which then replace
    /// the standard ones above (`next` and `atom2bin` are shared).
    pub(super) multi: Option<Box<Multi>>,
}

const SMALL: f64 = 1.0e-6;
const CUT2BIN_RATIO: f64 = 100.0;

impl Bins {
    /// `binsize_user`: 0 for the default half of the neighbour cutoff.
    pub fn setup(
        domain: &Domain,
        dimension: usize,
        cutneighmax: f64,
        cutghost: f64,
        binsize_user: f64,
        newton: bool,
    ) -> Result<Self, NeighborError> {
        let bboxlo = domain.lo;
        let bboxhi = domain.hi;
        let bbox = [
            bboxhi[0] - bboxlo[0],
            bboxhi[1] - bboxlo[1],
            bboxhi[2] - bboxlo[2],
        ];
        let mut binsize_optimal = if binsize_user > 0.0 {
            binsize_user
        } else {
            0.5 * cutneighmax
        };
        if binsize_optimal == 0.0 {
            binsize_optimal = bbox[0];
        }
        let binsizeinv = 1.0 / binsize_optimal;
        // LAMMPS tests z too in 2-d (a huge z extent is refused even there)
        if bbox.iter().any(|&b| b * binsizeinv > i32::MAX as f64) {
            return Err("Domain too large for neighbor bins".into());
        }
        let mut nbin = [1i32; 3];
        for d in 0..3 {
            if d == 2 && dimension == 2 {
                continue;
            }
            nbin[d] = ((bbox[d] * binsizeinv) as i32).max(1);
        }
        let mut binsize = [0.0; 3];
        let mut bininv = [0.0; 3];
        for d in 0..3 {
            binsize[d] = bbox[d] / nbin[d] as f64;
            bininv[d] = 1.0 / binsize[d];
            if binsize_optimal * bininv[d] > CUT2BIN_RATIO {
                return Err("Cannot use neighbor bins - box size << cutoff".into());
            }
        }
        let mut mbinlo = [0i32; 3];
        let mut mbin = [1i32; 3];
        for d in 0..3 {
            if d == 2 && dimension == 2 {
                mbinlo[2] = 0;
                mbin[2] = 1;
                continue;
            }
            let lo = domain.lo[d] - cutghost;
            let hi = domain.hi[d] + cutghost;
            // in i64, so that a ghost cutoff of 1e30 (a huge particle) ends in "Too many
            // neighbor bins" below instead of an overflow
            let coord = lo - SMALL * bbox[d];
            let mut mlo = ((coord - bboxlo[d]) * bininv[d]) as i32 as i64;
            if coord < bboxlo[d] {
                mlo -= 1;
            }
            let coord = hi + SMALL * bbox[d];
            let mhi = ((coord - bboxlo[d]) * bininv[d]) as i32 as i64;
            let mlo = mlo - 1;
            let mhi = mhi + 1;
            let (Ok(lo32), Ok(n32)) = (i32::try_from(mlo), i32::try_from(mhi - mlo + 1)) else {
                return Err("Too many neighbor bins".into());
            };
            mbinlo[d] = lo32;
            mbin[d] = n32;
        }
        let total = mbin[0] as f64 * mbin[1] as f64 * mbin[2] as f64 + 1.0;
        if total > i32::MAX as f64 {
            return Err("Too many neighbor bins".into());
        }
        if total > 50_000_000.0 {
            return Err(format!(
                "Too many neighbor bins ({total:.3e}; LAMMPS accepts up to 2^31, lmp-rs stops \
                 at 5e7 to bound its memory: check the units and the box)"
            )
            .into());
        }

        let stencil = stencil(cutneighmax, binsize, bininv, mbin, dimension, newton);
        Ok(Bins {
            nbin,
            mbinlo,
            mbin,
            bininv,
            bboxlo,
            bboxhi,
            stencil,
            half_stencil: newton,
            binhead: Vec::new(),
            next: Vec::new(),
            atom2bin: Vec::new(),
            multi: None,
        })
    }

    /// `neighbor ... multi`: the standard geometry (kept for what reads it, such as the
    /// sort) plus one grid per collection and the collection-pair stencils.
    pub fn setup_multi(
        coll: Collections,
        domain: &Domain,
        dimension: usize,
        cutneighmax: f64,
        cutghost: f64,
        binsize_user: f64,
        newton: bool,
    ) -> Result<Self, NeighborError> {
        let multi = Multi::setup(coll, domain, dimension, cutghost, binsize_user, newton)?;
        let mut bins = Bins::setup(
            domain,
            dimension,
            cutneighmax,
            cutghost,
            binsize_user,
            newton,
        )
        .unwrap_or_default();
        bins.stencil.clear();
        bins.half_stencil = newton;
        bins.multi = Some(Box::new(multi));
        Ok(bins)
    }

    /// The collection of each atom of the last binning, under `neighbor ... multi`.
    pub fn collections_of_atoms(&self) -> Option<&[u32]> {
        self.multi.as_ref().map(|m| m.collection.as_slice())
    }

    pub(super) fn coord2bin(&self, x: &[f64; 3]) -> Result<i32, NeighborError> {
        if !(x[0].is_finite() && x[1].is_finite() && x[2].is_finite()) {
            return Err("Non-numeric positions - simulation unstable".into());
        }
        let mut idx = [0i32; 3];
        for d in 0..3 {
            idx[d] = if x[d] >= self.bboxhi[d] {
                ((x[d] - self.bboxhi[d]) * self.bininv[d]) as i32 + self.nbin[d]
            } else if x[d] >= self.bboxlo[d] {
                (((x[d] - self.bboxlo[d]) * self.bininv[d]) as i32).min(self.nbin[d] - 1)
            } else {
                ((x[d] - self.bboxlo[d]) * self.bininv[d]) as i32 - 1
            };
        }
        let b = (idx[2] - self.mbinlo[2]) * self.mbin[1] * self.mbin[0]
            + (idx[1] - self.mbinlo[1]) * self.mbin[0]
            + (idx[0] - self.mbinlo[0]);
        let nb = self.mbin[0] * self.mbin[1] * self.mbin[2];
        if b < 0 || b >= nb {
            return Err(
                "Atom is outside the neighbor bins (moved too far between rebuilds)".into(),
            );
        }
        Ok(b)
    }

    /// The order LIGGGHTS's mesh neighbour lists visit atom `i` in (FixNeighlistMesh
    /// loops bins x-, then y-, then z-major; ascending index within a bin): its bin's
    /// (x, y, z) indices, from the last binning.
    pub fn visit_key(&self, i: usize) -> (i32, i32, i32) {
        let b = self.atom2bin.get(i).copied().unwrap_or(0);
        let (mx, my) = (self.mbin[0].max(1), self.mbin[1].max(1));
        (b % mx, (b / mx) % my, b / (mx * my))
    }

    /// `bin_atoms`: linked lists per bin, ascending index within a bin.
    pub(super) fn bin_atoms(&mut self, p: &Particles) -> Result<(), NeighborError> {
        let nall = p.nall();
        self.next.clear();
        self.next.resize(nall, -1);
        self.atom2bin.clear();
        self.atom2bin.resize(nall, 0);
        if let Some(m) = &mut self.multi {
            return m.bin_atoms(p, &mut self.next, &mut self.atom2bin);
        }
        let nb = (self.mbin[0] * self.mbin[1] * self.mbin[2]) as usize;
        self.binhead.clear();
        self.binhead.resize(nb, -1);
        for i in (0..nall).rev() {
            let b = self.coord2bin(&p.x[i])?;
            self.atom2bin[i] = b;
            self.next[i] = self.binhead[b as usize];
            self.binhead[b as usize] = i as i32;
        }
        Ok(())
    }
}
