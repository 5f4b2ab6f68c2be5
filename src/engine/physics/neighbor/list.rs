//! Half "size" neighbour lists (`NPairHalfSizeBin{Newton,Newtoff}`) from the bins, and
//! the occasional counts of compute coord/atom.

use super::bins::Bins;
use super::NeighborError;
use crate::engine::physics::particles::Particles;

impl Bins {
    /// Build the half size list (LAMMPS `half/size/bin/newton` or `.../newtoff`).
    /// A pair is listed when rsq ≤ (ri+rj+skin)²; `touch_bit` marks rsq < (ri+rj)².
    pub fn build(
        &mut self,
        p: &Particles,
        skin: f64,
        one: usize,
        list: &mut NeighList,
    ) -> Result<(), NeighborError> {
        self.bin_atoms(p)?;
        self.build_from_bins(p, skin, one, list)
    }

    /// The list from the bins of the last `build` (LAMMPS's occasional lists reuse the
    /// binning of the last rebuild) with distances from the current positions.
    pub fn build_from_bins(
        &self,
        p: &Particles,
        skin: f64,
        one: usize,
        list: &mut NeighList,
    ) -> Result<(), NeighborError> {
        if self.atom2bin.len() != p.nall() {
            return Err("neighbor bins are out of date".into());
        }
        let nlocal = p.nlocal;
        list.generation = next_generation();
        list.first.clear();
        list.j.clear();
        list.touch_bit.clear();
        list.first.push(0);
        for i in 0..nlocal {
            let start = list.j.len();
            self.listed(p, i, skin, |j, rsq, radsum| {
                list.j.push(j as u32);
                list.touch_bit.push(rsq < radsum * radsum);
            });
            if list.j.len() - start > one {
                return Err("Neighbor list overflow, boost neigh_modify one".into());
            }
            list.first.push(list.j.len());
        }
        Ok(())
    }

    /// The pairs a fresh [`Bins::build`] would list, in its order, as (i, j, rsq, ri+rj),
    /// without storing the list.
    pub fn each_listed_pair(
        &mut self,
        p: &Particles,
        skin: f64,
        mut f: impl FnMut(usize, usize, f64, f64),
    ) -> Result<(), NeighborError> {
        self.bin_atoms(p)?;
        for i in 0..p.nlocal {
            self.listed(p, i, skin, |j, rsq, radsum| f(i, j, rsq, radsum));
        }
        Ok(())
    }

    /// Owned atom i's list entries in the list's order: each candidate j within
    /// ri + rj + skin, with rsq and ri + rj (LAMMPS's `NPairHalfSize*` test).
    #[inline(always)]
    fn listed(&self, p: &Particles, i: usize, skin: f64, mut f: impl FnMut(usize, f64, f64)) {
        let xi = p.x[i];
        let radi = p.radius[i];
        self.candidates(p, i, |j| {
            let dx = xi[0] - p.x[j][0];
            let dy = xi[1] - p.x[j][1];
            let dz = xi[2] - p.x[j][2];
            let rsq = dx * dx + dy * dy + dz * dz;
            let radsum = radi + p.radius[j];
            let cutsq = (radsum + skin) * (radsum + skin);
            if rsq <= cutsq {
                f(j, rsq, radsum);
            }
        });
    }

    /// Owned atom i's candidate neighbours j in the list's order (its own bin's later
    /// atoms, or the half stencil's rule for ghosts there, then the stencil bins).
    #[inline(always)]
    fn candidates(&self, p: &Particles, i: usize, mut consider: impl FnMut(usize)) {
        if let Some(m) = &self.multi {
            return m.candidates(p, &self.next, &self.atom2bin, i, consider);
        }
        let nlocal = p.nlocal;
        let nb = self.binhead.len() as i32;
        let xi = p.x[i];
        let ibin = self.atom2bin[i];
        if self.half_stencil {
            let mut j = self.next[i];
            while j >= 0 {
                let ju = j as usize;
                let keep = if ju >= nlocal {
                    let xj = p.x[ju];
                    !(xj[2] < xi[2]
                        || (xj[2] == xi[2] && (xj[1] < xi[1] || (xj[1] == xi[1] && xj[0] < xi[0]))))
                } else {
                    true
                };
                if keep {
                    consider(ju);
                }
                j = self.next[ju];
            }
            for &s in &self.stencil {
                let b = ibin + s;
                if b < 0 || b >= nb {
                    continue;
                }
                let mut j = self.binhead[b as usize];
                while j >= 0 {
                    consider(j as usize);
                    j = self.next[j as usize];
                }
            }
        } else {
            for &s in &self.stencil {
                let b = ibin + s;
                if b < 0 || b >= nb {
                    continue;
                }
                let mut j = self.binhead[b as usize];
                while j >= 0 {
                    if j as usize > i {
                        consider(j as usize);
                    }
                    j = self.next[j as usize];
                }
            }
        }
    }
}

impl Bins {
    /// `compute coord/atom cutoff rc [group g2] [types...]`: for each owned atom in
    /// `igroup`, the number of other atoms (ghost images included) with r < rc, one
    /// column per range of neighbour types; also the size of LAMMPS's occasional full list
    /// (pairs with rsq ≤ `cutneighsq` of the two types, table index ti*(ntypes+1)+tj).
    /// Needs bins with the full (newton off) stencil.
    /// `jgroup` None: every neighbour counts, as
    /// LAMMPS's array form ignores `group` (it tests the group only with one column).
    #[allow(clippy::too_many_arguments)]
    pub fn count_within_types(
        &mut self,
        p: &Particles,
        rc: f64,
        igroup: u32,
        jgroup: Option<u32>,
        ranges: &[(usize, usize)],
        cutneighsq: &[f64],
        ntypes: usize,
    ) -> Result<(Vec<Vec<f64>>, usize), NeighborError> {
        if self.half_stencil || self.multi.is_some() {
            return Err("count_within needs a full standard stencil".into());
        }
        self.bin_atoms(p)?;
        let cutsq = rc * rc;
        let nb = self.binhead.len() as i32;
        let mut out = vec![vec![0.0; p.nlocal]; ranges.len()];
        let mut full = 0usize;
        let mut n = vec![0u64; ranges.len()];
        for i in 0..p.nlocal {
            let xi = p.x[i];
            let ti = p.type_[i];
            let in_group = p.mask[i] & igroup != 0;
            n.iter_mut().for_each(|c| *c = 0);
            for &s in &self.stencil {
                let b = self.atom2bin[i] + s;
                if b < 0 || b >= nb {
                    continue;
                }
                let mut j = self.binhead[b as usize];
                while j >= 0 {
                    let ju = j as usize;
                    if ju != i {
                        let dx = xi[0] - p.x[ju][0];
                        let dy = xi[1] - p.x[ju][1];
                        let dz = xi[2] - p.x[ju][2];
                        let rsq = dx * dx + dy * dy + dz * dz;
                        let tj = p.type_[ju];
                        let cn = cutneighsq
                            .get(ti * (ntypes + 1) + tj)
                            .copied()
                            .unwrap_or(0.0);
                        if rsq <= cn {
                            full += 1;
                        }
                        let j_ok = jgroup.is_none_or(|g| p.mask[ju] & g != 0);
                        if in_group && j_ok && rsq < cutsq {
                            for (c, &(lo, hi)) in n.iter_mut().zip(ranges) {
                                if tj >= lo && tj <= hi {
                                    *c += 1;
                                }
                            }
                        }
                    }
                    j = self.next[ju];
                }
            }
            for (col, c) in out.iter_mut().zip(&n) {
                col[i] = *c as f64;
            }
        }
        Ok((out, full))
    }
}

/// Half neighbour list: the neighbours of owned atom i are `j[first[i]..first[i+1]]`.
#[derive(Clone, Debug, Default)]
pub struct NeighList {
    pub first: Vec<usize>,
    pub j: Vec<u32>,
    /// rsq < (ri+rj)² when the list was built (LAMMPS's history bit).
    pub touch_bit: Vec<bool>,
    /// A number no other build of any list has had (0: never built), so lists derived
    /// from this one (pair hybrid's skip lists) know when to derive again.
    pub generation: u64,
}

/// The next [`NeighList::generation`].
fn next_generation() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}
