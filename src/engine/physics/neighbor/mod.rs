//! Ghost atoms, binning, half "size" neighbour lists and the atom sort, reproducing the
//! single-process paths of LAMMPS (`CommBrick::setup/borders/forward_comm/reverse_comm`,
//! `NBinStandard`, `NStencil{Half,Full}Bin{2d,3d}`, `NPairHalfSizeBin{Newton,Newtoff}`,
//! `Atom::sort`). The order in which these create ghosts and list neighbours decides the
//! order in which forces are summed, which is what makes long runs bit-identical.

use rayon::prelude::*;

use crate::engine::system::{Atoms, Domain};

// SHIM(#15): moved to `physics::parallel`.
pub use super::parallel::copy_par;
use super::parallel::in_pool;

/// Copies x, v, ω and returns the OR of (x_z XOR the first x_z) | v_z | ω_x | ω_y (bits)
/// over them, in one pass (in parallel inside a parallel step; an OR is the same for any
/// split).
type Moving<'a> = (&'a mut [[f64; 3]], &'a mut [[f64; 3]], &'a mut [[f64; 3]]);
type MovingSrc<'a> = (&'a [[f64; 3]], &'a [[f64; 3]], &'a [[f64; 3]]);
fn copy_moving(dst: Moving<'_>, src: MovingSrc<'_>) -> u64 {
    const CHUNK: usize = 4096;
    let z0 = src.0.first().map_or(0, |x| x[2].to_bits());
    let run = |(dx, dv, dw): Moving<'_>, (sx, sv, sw): MovingSrc<'_>| -> u64 {
        let mut o = 0u64;
        for (((((dx, dv), dw), x), v), w) in dx.iter_mut().zip(dv).zip(dw).zip(sx).zip(sv).zip(sw) {
            *dx = *x;
            *dv = *v;
            *dw = *w;
            o |= (x[2].to_bits() ^ z0) | v[2].to_bits() | w[0].to_bits() | w[1].to_bits();
        }
        o
    };
    let n = src.0.len();
    if in_pool() && n > CHUNK {
        dst.0
            .par_chunks_mut(CHUNK)
            .zip(dst.1.par_chunks_mut(CHUNK))
            .zip(dst.2.par_chunks_mut(CHUNK))
            .zip(src.0.par_chunks(CHUNK))
            .zip(src.1.par_chunks(CHUNK))
            .zip(src.2.par_chunks(CHUNK))
            .map(|(((((dx, dv), dw), sx), sv), sw)| run((dx, dv, dw), (sx, sv, sw)))
            .reduce(|| 0, |a, b| a | b)
    } else {
        run(dst, src)
    }
}

/// Owned atoms (indices `0..nlocal`, copied from `World::atoms`) followed by ghost images.
#[derive(Clone, Debug, Default)]
pub struct Particles {
    pub nlocal: usize,
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    pub omega: Vec<[f64; 3]>,
    pub radius: Vec<f64>,
    pub rmass: Vec<f64>,
    pub type_: Vec<usize>,
    pub mask: Vec<u32>,
    pub tag: Vec<i64>,
    /// The owned radius, rmass, type and tag equal the atoms' (set by a full load,
    /// cleared by [`Particles::invalidate_static`]): a step copies only what moves.
    static_ok: bool,
    /// Set by [`Particles::load_step`]: the OR over the owned atoms of
    /// (x_z XOR the first x_z) | v_z | ω_x | ω_y, as bits (the 2-D kernel's planarity
    /// test, done during the copy); `None` after any other load.
    owned_flat: Option<u64>,
}

impl Particles {
    pub fn nall(&self) -> usize {
        self.x.len()
    }

    /// Refresh the owned part from the atoms (ghost part is kept).
    pub fn load_local(&mut self, atoms: &Atoms) {
        let n = atoms.len();
        if self.nlocal != n || self.x.len() < n {
            // Atom count changed: ghosts are invalid until the next borders().
            self.nlocal = n;
            self.truncate(n);
        }
        // Whole-array copies (memcpy) instead of per-element indexing.
        copy_par(&mut self.x[..n], &atoms.x[..n]);
        copy_par(&mut self.v[..n], &atoms.v[..n]);
        copy_par(&mut self.omega[..n], &atoms.omega[..n]);
        self.radius[..n].copy_from_slice(&atoms.radius[..n]);
        self.rmass[..n].copy_from_slice(&atoms.rmass[..n]);
        self.type_[..n].copy_from_slice(&atoms.type_[..n]);
        self.mask[..n].copy_from_slice(&atoms.mask[..n]);
        self.tag[..n].copy_from_slice(&atoms.tag[..n]);
        self.static_ok = true;
        self.owned_flat = None;
    }

    /// See the field `owned_flat`.
    pub fn owned_flat(&self) -> Option<u64> {
        self.owned_flat
    }

    /// The per-step refresh between neighbour builds: x, v, ω and the mask (dynamic
    /// groups change it during a run); radius, rmass, type and tag change only between
    /// runs (`set`, `group`, fix pour's insertions force a rebuild), so they are copied
    /// only when [`Particles::invalidate_static`] was called or the count changed.
    /// Returns whether everything was reloaded (the ghosts then need
    /// [`Comm::forward`], otherwise [`Comm::forward_moving`] suffices).
    pub fn load_step(&mut self, atoms: &Atoms) -> bool {
        let n = atoms.len();
        if !self.static_ok || self.nlocal != n || self.x.len() < n {
            self.load_local(atoms);
            return true;
        }
        self.owned_flat = Some(copy_moving(
            (&mut self.x[..n], &mut self.v[..n], &mut self.omega[..n]),
            (&atoms.x[..n], &atoms.v[..n], &atoms.omega[..n]),
        ));
        self.mask[..n].copy_from_slice(&atoms.mask[..n]);
        false
    }

    /// The atoms' static properties may have been edited (a run without setup).
    pub fn invalidate_static(&mut self) {
        self.static_ok = false;
    }

    fn truncate(&mut self, n: usize) {
        let grow = n.saturating_sub(self.x.len());
        if grow > 0 {
            // exact sizes: growing by doubling leaves the copies it outgrew behind
            self.x.reserve_exact(grow);
            self.v.reserve_exact(grow);
            self.omega.reserve_exact(grow);
            self.radius.reserve_exact(grow);
            self.rmass.reserve_exact(grow);
            self.type_.reserve_exact(grow);
            self.mask.reserve_exact(grow);
            self.tag.reserve_exact(grow);
        }
        self.x.truncate(n);
        self.v.truncate(n);
        self.omega.truncate(n);
        self.radius.truncate(n);
        self.rmass.truncate(n);
        self.type_.truncate(n);
        self.mask.truncate(n);
        self.tag.truncate(n);
        for _ in 0..grow {
            self.push_zero();
        }
    }

    fn push_zero(&mut self) {
        self.x.push([0.0; 3]);
        self.v.push([0.0; 3]);
        self.omega.push([0.0; 3]);
        self.radius.push(0.0);
        self.rmass.push(0.0);
        self.type_.push(0);
        self.mask.push(0);
        self.tag.push(0);
    }

    fn push_image(&mut self, src: usize, shift: [f64; 3]) {
        let x = self.x[src];
        self.x
            .push([x[0] + shift[0], x[1] + shift[1], x[2] + shift[2]]);
        self.v.push(self.v[src]);
        self.omega.push(self.omega[src]);
        self.radius.push(self.radius[src]);
        self.rmass.push(self.rmass[src]);
        self.type_.push(self.type_[src]);
        self.mask.push(self.mask[src]);
        self.tag.push(self.tag[src]);
    }
}

/// Forces, torques and virial of one force evaluation, over owned + ghost atoms.
#[derive(Clone, Debug, Default)]
pub struct ForceAccum {
    pub f: Vec<[f64; 3]>,
    pub torque: Vec<[f64; 3]>,
    pub virial_global: bool,
    pub virial_atom: bool,
    pub virial: [f64; 6],
    pub vatom: Vec<[f64; 6]>,
}

impl ForceAccum {
    /// `Verlet::force_clear` plus `ev_setup`: zero everything for `nall` atoms.
    pub fn clear(&mut self, nall: usize, virial_global: bool, virial_atom: bool) {
        self.prepare(nall, virial_global, virial_atom);
        self.f.fill([0.0; 3]);
        self.torque.fill([0.0; 3]);
    }

    /// Like [`ForceAccum::clear`] but leaves f and torque unzeroed, for a kernel that
    /// overwrites every entry.
    pub fn prepare(&mut self, nall: usize, virial_global: bool, virial_atom: bool) {
        self.f.resize(nall, [0.0; 3]);
        self.torque.resize(nall, [0.0; 3]);
        self.virial_global = virial_global;
        self.virial_atom = virial_atom;
        self.virial = [0.0; 6];
        self.vatom.clear();
        if virial_atom {
            self.vatom.resize(nall, [0.0; 6]);
        }
    }

    /// LAMMPS `Pair::virial_fdotr_compute`: Σ over owned + ghost atoms of x_a·f_b.
    pub fn virial_fdotr(&mut self, p: &Particles) {
        for i in 0..p.nall() {
            let (f, x) = (self.f[i], p.x[i]);
            self.virial[0] += f[0] * x[0];
            self.virial[1] += f[1] * x[1];
            self.virial[2] += f[2] * x[2];
            self.virial[3] += f[1] * x[0];
            self.virial[4] += f[2] * x[0];
            self.virial[5] += f[2] * x[1];
        }
    }

    /// LAMMPS `Pair::ev_tally_xyz` with zero energy.
    #[inline]
    pub fn tally(
        &mut self,
        i: usize,
        j: usize,
        nlocal: usize,
        newton: bool,
        f: [f64; 3],
        d: [f64; 3],
    ) {
        if !(self.virial_global || self.virial_atom) {
            return;
        }
        let v = [
            d[0] * f[0],
            d[1] * f[1],
            d[2] * f[2],
            d[0] * f[1],
            d[0] * f[2],
            d[1] * f[2],
        ];
        if self.virial_global {
            if newton {
                for k in 0..6 {
                    self.virial[k] += v[k];
                }
            } else {
                if i < nlocal {
                    for k in 0..6 {
                        self.virial[k] += 0.5 * v[k];
                    }
                }
                if j < nlocal {
                    for k in 0..6 {
                        self.virial[k] += 0.5 * v[k];
                    }
                }
            }
        }
        if self.virial_atom {
            if newton || i < nlocal {
                for k in 0..6 {
                    self.vatom[i][k] += 0.5 * v[k];
                }
            }
            if newton || j < nlocal {
                for k in 0..6 {
                    self.vatom[j][k] += 0.5 * v[k];
                }
            }
        }
    }
}

/// One border swap: which atoms were sent (`sendlist`, indices into the particle arrays),
/// the shift applied, and where the images start.
#[derive(Clone, Debug, Default)]
struct Swap {
    sendlist: Vec<usize>,
    shift: [f64; 3],
    firstrecv: usize,
}

/// Ghost bookkeeping of the single-process "brick" communication.
#[derive(Clone, Debug, Default)]
pub struct Comm {
    swaps: Vec<Swap>,
    pub cutghost: f64,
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
    ) -> Result<(), String> {
        self.cutghost = cutghost;
        self.swaps.clear();
        p.truncate(p.nlocal);
        if cutghost <= 0.0 {
            return Ok(());
        }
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
                ));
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
                for i in nfirst..nlast {
                    let c = p.x[i][dim];
                    if c >= lo && c <= hi {
                        sendlist.push(i);
                    }
                }
                let firstrecv = p.nall();
                for &s in &sendlist {
                    p.push_image(s, shift);
                }
                self.swaps.push(Swap {
                    sendlist,
                    shift,
                    firstrecv,
                });
            }
        }
        Ok(())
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

/// Bin geometry (`NBinStandard::setup_bins`) and stencil (`NStencil::create_setup`).
#[derive(Clone, Debug, Default)]
pub struct Bins {
    nbin: [i32; 3],
    mbinlo: [i32; 3],
    mbin: [i32; 3],
    bininv: [f64; 3],
    bboxlo: [f64; 3],
    bboxhi: [f64; 3],
    stencil: Vec<i32>,
    half_stencil: bool,
    binhead: Vec<i32>,
    next: Vec<i32>,
    atom2bin: Vec<i32>,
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
    ) -> Result<Self, String> {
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
        let mut nbin = [1i32; 3];
        for d in 0..3 {
            if d == 2 && dimension == 2 {
                continue;
            }
            let v = bbox[d] * binsizeinv;
            if v > i32::MAX as f64 {
                return Err("Domain too large for neighbor bins".into());
            }
            nbin[d] = (v as i32).max(1);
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
            let coord = lo - SMALL * bbox[d];
            let mut mlo = ((coord - bboxlo[d]) * bininv[d]) as i32;
            if coord < bboxlo[d] {
                mlo -= 1;
            }
            let coord = hi + SMALL * bbox[d];
            let mhi = ((coord - bboxlo[d]) * bininv[d]) as i32;
            let mlo = mlo - 1;
            let mhi = mhi + 1;
            mbinlo[d] = mlo;
            mbin[d] = mhi - mlo + 1;
        }
        let total = mbin[0] as i64 * mbin[1] as i64 * mbin[2] as i64 + 1;
        if total > i32::MAX as i64 || total > 50_000_000 {
            return Err("Too many neighbor bins".into());
        }

        // Stencil extent and cells.
        let mut s = [0i32; 3];
        for d in 0..3 {
            s[d] = (cutneighmax * bininv[d]) as i32;
            if (s[d] as f64) * binsize[d] < cutneighmax {
                s[d] += 1;
            }
        }
        if dimension == 2 {
            s[2] = 0;
        }
        let cutsq = cutneighmax * cutneighmax;
        let bin_distance = |i: i32, j: i32, k: i32| -> f64 {
            let f = |n: i32, b: f64| -> f64 {
                if n > 0 {
                    (n - 1) as f64 * b
                } else if n == 0 {
                    0.0
                } else {
                    (n + 1) as f64 * b
                }
            };
            let (dx, dy, dz) = (f(i, binsize[0]), f(j, binsize[1]), f(k, binsize[2]));
            dx * dx + dy * dy + dz * dz
        };
        let (mx, my) = (mbin[0], mbin[1]);
        let mut stencil = Vec::new();
        if newton {
            // Half stencil: upper half plane/space only, self bin handled separately.
            if dimension == 2 {
                for j in 0..=s[1] {
                    for i in -s[0]..=s[0] {
                        if (j > 0 || (j == 0 && i > 0)) && bin_distance(i, j, 0) < cutsq {
                            stencil.push(j * mx + i);
                        }
                    }
                }
            } else {
                for k in 0..=s[2] {
                    for j in -s[1]..=s[1] {
                        for i in -s[0]..=s[0] {
                            if (k > 0 || j > 0 || (j == 0 && i > 0))
                                && bin_distance(i, j, k) < cutsq
                            {
                                stencil.push(k * my * mx + j * mx + i);
                            }
                        }
                    }
                }
            }
        } else if dimension == 2 {
            for j in -s[1]..=s[1] {
                for i in -s[0]..=s[0] {
                    if bin_distance(i, j, 0) < cutsq {
                        stencil.push(j * mx + i);
                    }
                }
            }
        } else {
            for k in -s[2]..=s[2] {
                for j in -s[1]..=s[1] {
                    for i in -s[0]..=s[0] {
                        if bin_distance(i, j, k) < cutsq {
                            stencil.push(k * my * mx + j * mx + i);
                        }
                    }
                }
            }
        }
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
        })
    }

    fn coord2bin(&self, x: &[f64; 3]) -> Result<i32, String> {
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

    /// `bin_atoms`: linked lists per bin, ascending index within a bin.
    fn bin_atoms(&mut self, p: &Particles) -> Result<(), String> {
        let nb = (self.mbin[0] * self.mbin[1] * self.mbin[2]) as usize;
        self.binhead.clear();
        self.binhead.resize(nb, -1);
        let nall = p.nall();
        self.next.clear();
        self.next.resize(nall, -1);
        self.atom2bin.clear();
        self.atom2bin.resize(nall, 0);
        for i in (0..nall).rev() {
            let b = self.coord2bin(&p.x[i])?;
            self.atom2bin[i] = b;
            self.next[i] = self.binhead[b as usize];
            self.binhead[b as usize] = i as i32;
        }
        Ok(())
    }

    /// Build the half size list (LAMMPS `half/size/bin/newton` or `.../newtoff`).
    /// A pair is listed when rsq ≤ (ri+rj+skin)²; `touch_bit` marks rsq < (ri+rj)².
    pub fn build(
        &mut self,
        p: &Particles,
        skin: f64,
        one: usize,
        list: &mut NeighList,
    ) -> Result<(), String> {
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
    ) -> Result<(), String> {
        if self.atom2bin.len() != p.nall() {
            return Err("neighbor bins are out of date".into());
        }
        let nlocal = p.nlocal;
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
    ) -> Result<(), String> {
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
    /// `compute coord/atom cutoff rc group g2`: for each owned atom in `igroup`, the
    /// number of other atoms (ghost images included) in `jgroup` with r < rc; also the
    /// size of LAMMPS's occasional full list (pairs with rsq ≤ `cutneighsq` of the two
    /// types, table index ti*(ntypes+1)+tj). Needs bins with the full (newton off) stencil.
    pub fn count_within(
        &mut self,
        p: &Particles,
        rc: f64,
        igroup: u32,
        jgroup: u32,
        cutneighsq: &[f64],
        ntypes: usize,
    ) -> Result<(Vec<f64>, usize), String> {
        if self.half_stencil {
            return Err("count_within needs a full stencil".into());
        }
        self.bin_atoms(p)?;
        let cutsq = rc * rc;
        let nb = self.binhead.len() as i32;
        let mut out = vec![0.0; p.nlocal];
        let mut full = 0usize;
        for (i, o) in out.iter_mut().enumerate() {
            let xi = p.x[i];
            let ti = p.type_[i];
            let in_group = p.mask[i] & igroup != 0;
            let mut n = 0u64;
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
                        let cn = cutneighsq
                            .get(ti * (ntypes + 1) + p.type_[ju])
                            .copied()
                            .unwrap_or(0.0);
                        if rsq <= cn {
                            full += 1;
                        }
                        if in_group && p.mask[ju] & jgroup != 0 && rsq < cutsq {
                            n += 1;
                        }
                    }
                    j = self.next[ju];
                }
            }
            *o = n as f64;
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
}

/// `Atom::setup_sort_bins` + `Atom::sort`: the permutation that orders owned atoms by
/// spatial bin (bin index z·ny·nx + y·nx + x, stable within a bin). `None` when sorting is
/// a no-op (a single bin).
pub fn sort_permutation(
    atoms: &Atoms,
    domain: &Domain,
    dimension: usize,
    binsize: f64,
) -> Option<Vec<usize>> {
    if binsize <= 0.0 {
        return None;
    }
    let bininv = 1.0 / binsize;
    let lo = domain.lo;
    let hi = domain.hi;
    let mut nbin = [0i64; 3];
    for d in 0..3 {
        nbin[d] = (((hi[d] - lo[d]) * bininv) as i64).max(1);
    }
    if dimension == 2 {
        nbin[2] = 1;
    }
    let mut inv = [0.0; 3];
    for d in 0..3 {
        inv[d] = nbin[d] as f64 / (hi[d] - lo[d]);
    }
    let nbins = nbin[0] * nbin[1] * nbin[2];
    if nbins == 1 || nbins > i32::MAX as i64 {
        return None;
    }
    let n = atoms.len();
    let mut keyed: Vec<(i64, usize)> = Vec::with_capacity(n);
    for i in 0..n {
        let x = atoms.x[i];
        let mut ix = [0i64; 3];
        for d in 0..3 {
            // C's static_cast<int> truncates toward zero; then clamp into the bin range.
            let v = ((x[d] - lo[d]) * inv[d]) as i64;
            ix[d] = v.max(0).min(nbin[d] - 1);
        }
        keyed.push((ix[2] * nbin[1] * nbin[0] + ix[1] * nbin[0] + ix[0], i));
    }
    // Stable by bin; within a bin the old order (the linked lists are built in forward order).
    keyed.sort_by_key(|&(b, i)| (b, i));
    Some(keyed.into_iter().map(|(_, i)| i).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `load_step` copies x, v, ω exactly and reports a non-zero planarity OR exactly
    /// when some owned atom has another x_z than the first (including −0 against +0) or a
    /// non-+0 v_z, ω_x or ω_y.
    #[test]
    fn load_step_copies_and_tests_planarity() {
        let mut atoms = Atoms::default();
        for k in 0..10 {
            atoms.push_default(k + 1, 1, [k as f64, 0.5 * k as f64, 0.25]);
            atoms.v[k as usize] = [0.1 * k as f64, -0.2, 0.0];
            atoms.omega[k as usize] = [0.0, 0.0, 3.0 - k as f64];
        }
        let mut p = Particles::default();
        p.load_local(&atoms);
        assert_eq!(p.owned_flat(), None);
        let cases: [fn(&mut Atoms); 6] = [
            |_| {},
            |a| a.x[4][2] = 0.5,
            |a| a.v[9][2] = -0.0,
            |a| a.omega[0][0] = 1e-300,
            |a| a.omega[3][1] = 2.0,
            |a| {
                for x in &mut a.x {
                    x[2] = -0.0;
                }
                a.x[6][2] = 0.0;
            },
        ];
        for (c, edit) in cases.iter().enumerate() {
            let mut a = atoms.clone();
            edit(&mut a);
            for x in &mut a.x {
                x[0] += 0.125;
            }
            assert!(
                !p.load_step(&a),
                "case {c}: statics unchanged, no full reload"
            );
            assert_eq!(p.x, a.x);
            assert_eq!(p.v, a.v);
            assert_eq!(p.omega, a.omega);
            assert_eq!(p.owned_flat() == Some(0), c == 0, "case {c}");
        }
        p.invalidate_static();
        assert!(p.load_step(&atoms));
        assert_eq!(p.owned_flat(), None);
    }
}
