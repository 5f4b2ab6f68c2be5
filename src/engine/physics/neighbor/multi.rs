//! `neighbor ... multi` as LAMMPS 2021 builds it (`NBinMulti`, `NStencilHalfMulti2d/3d`,
//! `NStencilFullMulti2d/3d`, `NPairHalfSizeMulti{Newton,Newtoff}`): one bin grid per
//! collection, sized by that collection's own cutoff, and a stencil per pair of
//! collections. The order of the candidates (collection by collection, the own bin
//! first where the two collections have equal cutoffs, then the stencil bins) is the
//! order of the list, and so of the force sums.

use super::collections::Collections;
use super::NeighborError;
use crate::engine::physics::particles::Particles;
use crate::engine::state::system::Domain;

const SMALL: f64 = 1.0e-6;
const CUT2BIN_RATIO: f64 = 100.0;

/// One collection's bin grid (global bin numbering as the standard bins).
#[derive(Clone, Debug, Default)]
struct Grid {
    nbin: [i32; 3],
    mbinlo: [i32; 3],
    mbin: [i32; 3],
    binsize: [f64; 3],
    bininv: [f64; 3],
    /// Where this grid's bins start in [`Multi::binhead`].
    offset: usize,
    nbins: usize,
}

/// The multi bins, stencils and per-atom collections of one setup.
#[derive(Clone, Debug)]
pub(super) struct Multi {
    coll: Collections,
    grids: Vec<Grid>,
    bboxlo: [f64; 3],
    bboxhi: [f64; 3],
    /// stencil[ic*n + jc]: offsets into jc's grid around i's bin there.
    stencils: Vec<Vec<i32>>,
    /// Newton on: cut(ic,ic) == cut(jc,jc), where the own bin is scanned (half stencil).
    same_size: Vec<bool>,
    newton: bool,
    binhead: Vec<i32>,
    /// The heads the last binning set (the others are still -1): clearing only these
    /// keeps a rebuild from sweeping the small collections' many empty bins.
    touched: Vec<u32>,
    /// The collection of every atom of the last binning (owned and ghost).
    pub(super) collection: Vec<u32>,
}

impl Multi {
    /// `NBinMulti::setup_bins` + `NStencil::create_setup` / `create` for the multi styles.
    pub(super) fn setup(
        coll: Collections,
        domain: &Domain,
        dimension: usize,
        cutghost: f64,
        binsize_user: f64,
        newton: bool,
    ) -> Result<Self, NeighborError> {
        let n = coll.len();
        let bboxlo = domain.lo;
        let bboxhi = domain.hi;
        let bbox = [0, 1, 2].map(|d| bboxhi[d] - bboxlo[d]);
        // the smallest collection (the first of equals) takes the user's bin size
        let mut cmin = 0;
        for c in 0..n {
            if coll.cutsq(c, c) < coll.cutsq(cmin, cmin) {
                cmin = c;
            }
        }
        let mut grids = Vec::with_capacity(n);
        let mut total = 0usize;
        for c in 0..n {
            let mut opt = if c == cmin && binsize_user > 0.0 {
                binsize_user
            } else {
                0.5 * coll.cutsq(c, c).sqrt()
            };
            if opt == 0.0 {
                opt = bbox[0];
            }
            let mut g = grid(domain, dimension, bbox, opt, cutghost)?;
            g.offset = total;
            total += g.nbins;
            grids.push(g);
        }
        if total > 50_000_000 {
            return Err(format!(
                "Too many neighbor bins ({total:.3e} over {n} collections; lmp-rs stops at 5e7 \
                 to bound its memory: check the units and the box)"
            )
            .into());
        }
        let mut stencils = vec![Vec::new(); n * n];
        let mut same_size = vec![false; n * n];
        for ic in 0..n {
            for jc in 0..n {
                let (ci, cj) = (coll.cutsq(ic, ic), coll.cutsq(jc, jc));
                // newton on: larger to smaller collections need no stencil (the smaller
                // side lists the pair); equal ones a half stencil on i's grid; smaller to
                // larger a full stencil on j's grid. Newton off: full, j's grid.
                let (half, bc) = if newton {
                    if ci > cj {
                        continue;
                    }
                    same_size[ic * n + jc] = ci == cj;
                    if ci == cj {
                        (true, ic)
                    } else {
                        (false, jc)
                    }
                } else {
                    (false, jc)
                };
                stencils[ic * n + jc] = stencil(&grids[bc], coll.cutsq(ic, jc), dimension, half);
            }
        }
        Ok(Multi {
            coll,
            grids,
            bboxlo,
            bboxhi,
            stencils,
            same_size,
            newton,
            binhead: vec![-1; total],
            touched: Vec::new(),
            collection: Vec::new(),
        })
    }

    /// The bin of position x in collection c's grid (`NPair::coord2bin(x, ic)`).
    #[inline(always)]
    fn coord2bin(&self, x: &[f64; 3], c: usize) -> i32 {
        let g = &self.grids[c];
        let mut idx = [0i32; 3];
        for d in 0..3 {
            idx[d] = if x[d] >= self.bboxhi[d] {
                ((x[d] - self.bboxhi[d]) * g.bininv[d]) as i32 + g.nbin[d]
            } else if x[d] >= self.bboxlo[d] {
                (((x[d] - self.bboxlo[d]) * g.bininv[d]) as i32).min(g.nbin[d] - 1)
            } else {
                ((x[d] - self.bboxlo[d]) * g.bininv[d]) as i32 - 1
            };
        }
        (idx[2] - g.mbinlo[2]) * g.mbin[1] * g.mbin[0]
            + (idx[1] - g.mbinlo[1]) * g.mbin[0]
            + (idx[0] - g.mbinlo[0])
    }

    /// `Neighbor::build_collection` + `NBinMulti::bin_atoms`: every atom into its
    /// collection's grid, linked lists in ascending index (binned in reverse).
    pub(super) fn bin_atoms(
        &mut self,
        p: &Particles,
        next: &mut [i32],
        atom2bin: &mut [i32],
    ) -> Result<(), NeighborError> {
        for &t in &self.touched {
            self.binhead[t as usize] = -1;
        }
        self.touched.clear();
        let nall = p.nall();
        self.collection.clear();
        self.collection.reserve(nall);
        for i in 0..nall {
            self.collection
                .push(self.coll.of(p.type_[i], p.radius[i])? as u32);
        }
        for i in (0..nall).rev() {
            let x = &p.x[i];
            if !(x[0].is_finite() && x[1].is_finite() && x[2].is_finite()) {
                return Err("Non-numeric positions - simulation unstable".into());
            }
            let c = self.collection[i] as usize;
            let b = self.coord2bin(x, c);
            let g = &self.grids[c];
            if b < 0 || b as usize >= g.nbins {
                return Err(
                    "Atom is outside the neighbor bins (moved too far between rebuilds)".into(),
                );
            }
            atom2bin[i] = b;
            let k = g.offset + b as usize;
            let h = &mut self.binhead[k];
            if *h < 0 {
                self.touched.push(k as u32);
            }
            next[i] = *h;
            *h = i as i32;
        }
        Ok(())
    }

    /// Owned atom i's candidate neighbours j in the order of LAMMPS's multi half size
    /// builds (newton on or off).
    #[inline(always)]
    pub(super) fn candidates(
        &self,
        p: &Particles,
        next: &[i32],
        atom2bin: &[i32],
        i: usize,
        mut consider: impl FnMut(usize),
    ) {
        let n = self.coll.len();
        let nlocal = p.nlocal;
        let xi = p.x[i];
        let ic = self.collection[i] as usize;
        for jc in 0..n {
            let g = &self.grids[jc];
            let jbin = if ic == jc {
                atom2bin[i]
            } else {
                self.coord2bin(&xi, jc)
            };
            let heads = &self.binhead[g.offset..g.offset + g.nbins];
            let stencil = &self.stencils[ic * n + jc];
            if !self.newton {
                for &s in stencil {
                    let b = jbin + s;
                    if b < 0 || b as usize >= g.nbins {
                        continue;
                    }
                    let mut j = heads[b as usize];
                    while j >= 0 {
                        if j as usize > i {
                            consider(j as usize);
                        }
                        j = next[j as usize];
                    }
                }
                continue;
            }
            if self.same_size[ic * n + jc] {
                // the own bin: later atoms of i's collection, atoms of an equal-sized
                // collection beyond i; ghosts only "above and to the right" of i
                let mut j = if ic == jc {
                    next[i]
                } else if jbin >= 0 && (jbin as usize) < g.nbins {
                    heads[jbin as usize]
                } else {
                    -1
                };
                while j >= 0 {
                    let ju = j as usize;
                    j = next[ju];
                    if ic != jc && ju < i {
                        continue;
                    }
                    if ju >= nlocal {
                        let xj = p.x[ju];
                        if xj[2] < xi[2]
                            || (xj[2] == xi[2]
                                && (xj[1] < xi[1] || (xj[1] == xi[1] && xj[0] < xi[0])))
                        {
                            continue;
                        }
                    }
                    consider(ju);
                }
            }
            for &s in stencil {
                let b = jbin + s;
                if b < 0 || b as usize >= g.nbins {
                    continue;
                }
                let mut j = heads[b as usize];
                while j >= 0 {
                    consider(j as usize);
                    j = next[j as usize];
                }
            }
        }
    }
}

/// One collection's grid (`NBinMulti::setup_bins` for collection c, bin size `opt`).
fn grid(
    domain: &Domain,
    dimension: usize,
    bbox: [f64; 3],
    opt: f64,
    cutghost: f64,
) -> Result<Grid, NeighborError> {
    let inv = 1.0 / opt;
    if bbox.iter().any(|&b| b * inv > i32::MAX as f64) {
        return Err("Domain too large for neighbor bins".into());
    }
    let mut g = Grid::default();
    for d in 0..3 {
        g.nbin[d] = if d == 2 && dimension == 2 {
            1
        } else {
            ((bbox[d] * inv) as i32).max(1)
        };
        g.binsize[d] = bbox[d] / g.nbin[d] as f64;
        g.bininv[d] = 1.0 / g.binsize[d];
        if (d < 2 || dimension == 3) && opt * g.bininv[d] > CUT2BIN_RATIO {
            return Err("Cannot use neighbor bins - box size << cutoff".into());
        }
    }
    let mut nbins = 1.0f64;
    for d in 0..3 {
        if d == 2 && dimension == 2 {
            g.mbinlo[2] = 0;
            g.mbin[2] = 1;
            continue;
        }
        let lo = domain.lo[d] - cutghost - SMALL * bbox[d];
        let hi = domain.hi[d] + cutghost + SMALL * bbox[d];
        // in i64, so that a huge ghost cutoff ends in "Too many neighbor bins"
        let mut mlo = ((lo - domain.lo[d]) * g.bininv[d]) as i32 as i64;
        if lo < domain.lo[d] {
            mlo -= 1;
        }
        let mhi = ((hi - domain.lo[d]) * g.bininv[d]) as i32 as i64 + 1;
        let mlo = mlo - 1;
        let (Ok(lo32), Ok(n32)) = (i32::try_from(mlo), i32::try_from(mhi - mlo + 1)) else {
            return Err("Too many neighbor bins".into());
        };
        g.mbinlo[d] = lo32;
        g.mbin[d] = n32;
        nbins *= n32 as f64;
    }
    if nbins + 1.0 > i32::MAX as f64 || nbins > 50_000_000.0 {
        return Err("Too many neighbor bins".into());
    }
    g.nbins = nbins as usize;
    Ok(g)
}

/// The stencil of one collection pair on grid `g` (that of the collection LAMMPS's
/// `bin_collection_multi` names), cutoff² `cutsq`: half (upper half plane/space, the own
/// bin left to the list build) or full.
fn stencil(g: &Grid, cutsq: f64, dimension: usize, half: bool) -> Vec<i32> {
    let range = cutsq.sqrt();
    let mut s = [0i32; 3];
    for d in 0..3 {
        s[d] = (range * g.bininv[d]) as i32;
        if (s[d] as f64) * g.binsize[d] < range {
            s[d] += 1;
        }
    }
    if dimension == 2 {
        s[2] = 0;
    }
    let dist = |i: i32, j: i32, k: i32| -> f64 {
        let f = |n: i32, b: f64| -> f64 {
            if n > 0 {
                (n - 1) as f64 * b
            } else if n == 0 {
                0.0
            } else {
                (n + 1) as f64 * b
            }
        };
        let (dx, dy, dz) = (f(i, g.binsize[0]), f(j, g.binsize[1]), f(k, g.binsize[2]));
        dx * dx + dy * dy + dz * dz
    };
    let (mx, my) = (g.mbin[0], g.mbin[1]);
    let mut out = Vec::new();
    // (the half stencil's j < 0 rows in 2-d fail its test, as LAMMPS's loop from 0 skips)
    let klo = if half { 0 } else { -s[2] };
    for k in klo..=s[2] {
        for j in -s[1]..=s[1] {
            for i in -s[0]..=s[0] {
                if half && !(k > 0 || j > 0 || (j == 0 && i > 0)) {
                    continue;
                }
                if dist(i, j, k) < cutsq {
                    out.push(k * my * mx + j * mx + i);
                }
            }
        }
    }
    out
}
