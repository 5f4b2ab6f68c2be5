//! The contact kernel specialised to the model the granular decks use most
//! (`hertz` or `hertz/material`, `damping tsuji`, `tangential mindlin`, no rolling, no
//! twisting, no `limit_damping`), evaluated in parallel and summed deterministically.
//!
//! [`PairGranular::compute`](super::granular::PairGranular::compute) walks the half list
//! and adds each contact's force into f[i] and f[j] as it goes, which serialises the loop.
//! Here the work is split in two passes that give the same bits for any thread count:
//!
//! 1. **evaluate** every list slot independently (rayon over chunks of slots): the force,
//!    the two torque contributions and the updated contact history, into per-slot
//!    results. A slot's history belongs to that slot only, so there are no races.
//! 2. **gather** (rayon over atoms): each atom sums its per-slot contributions in
//!    increasing slot order, which is exactly the order in which LAMMPS's serial loop adds
//!    them to that atom. The incidence lists (which slots touch which atom) are built once
//!    per neighbour-list build.
//!
//! Outside a parallel step the two passes fuse: each block of slots is evaluated and
//! added into f and τ of its atoms at once, in increasing slot order (each atom again
//! gets its terms in LAMMPS's order), so no per-slot results or incidence lists are
//! stored (they were ~80 B per slot, most of the memory of a large run).
//!
//! The per-contact arithmetic repeats `PairGranular::compute` operation by operation for
//! this model (no fused multiply-adds, same association), so results stay bit-identical
//! with LAMMPS. The virial is tallied serially in slot order, only on steps that need it.

use rayon::prelude::*;

use super::neighbor::NeighList;
use super::pair::granular::{Damping, Normal, PairGranular, Roll, Tangential, Twist};
use super::particles::{ForceAccum, Particles};

mod twod;

/// One evaluation task: chunk index, its slot results, history and touch flags.
type SlotChunk<'a> = (usize, ((&'a mut [[f64; 3]], &'a mut [f64]), &'a mut [bool]));

/// One gather task: chunk index, its atoms' forces and torques.
type AtomChunk<'a> = (usize, (&'a mut [[f64; 3]], &'a mut [[f64; 3]]));

/// LAMMPS's EPSILON in the tangential frame-update test.
const EPSILON: f64 = 1e-10;

use super::parallel::{in_pool, task_len};

/// Coefficients of one type pair that the specialised kernel reads.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct HotCoeff {
    kn: f64,
    damp: f64,
    kt: f64,
    xgammat: f64,
    mu: f64,
}

/// The specialised model, when every type pair uses it (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct HotModel {
    n1: usize,
    /// Index itype*(ntypes+1)+jtype; `None` for pairs without coefficients (index 0).
    coeffs: Vec<Option<HotCoeff>>,
    /// Every type pair has these coefficients (no per-slot type lookup).
    uniform: Option<HotCoeff>,
    /// The coefficients allow the 2-D kernel (see `twod`).
    twod_ok: bool,
}

impl HotModel {
    /// The kernel applies when the pair's history is exactly the three Mindlin shear
    /// displacements and every set type pair is hertz(/material) + tsuji + mindlin.
    pub fn detect(pair: &PairGranular) -> Option<HotModel> {
        let l = pair.layout;
        if l.size != 3 || l.rescale || l.beyond_contact || !pair.tangential_history {
            return None;
        }
        if pair.roll_history || pair.twist_history {
            return None;
        }
        let n1 = pair.ntypes + 1;
        let mut coeffs = vec![None; n1 * n1];
        for i in 1..n1 {
            for j in 1..n1 {
                let Some(c) = pair.coeffs.get(i * n1 + j).copied().flatten() else {
                    continue;
                };
                let ok = matches!(c.normal, Normal::Hertz | Normal::HertzMaterial)
                    && c.damping == Damping::Tsuji
                    && c.tangential == Tangential::Mindlin
                    && c.roll == Roll::None
                    && c.twist == Twist::None
                    && !c.limit_damping;
                if !ok {
                    return None;
                }
                coeffs[i * n1 + j] = Some(HotCoeff {
                    kn: c.kn,
                    damp: c.damp,
                    kt: c.kt,
                    xgammat: c.xgammat,
                    mu: c.mu,
                });
            }
        }
        let set: Vec<HotCoeff> = (1..n1)
            .flat_map(|i| (1..n1).map(move |j| i * n1 + j))
            .filter_map(|k| coeffs[k])
            .collect();
        let uniform = match set.first() {
            Some(&c) if set.len() == (n1 - 1) * (n1 - 1) && set.iter().all(|&d| d == c) => Some(c),
            _ => None,
        };
        let twod_ok = set.iter().all(twod::coeffs_ok);
        Some(HotModel {
            n1,
            coeffs,
            uniform,
            twod_ok,
        })
    }
}

/// The slots' (reff, meff), or one pair for all when every slot has the same bits (one
/// radius and mass, no freeze group: 16 B per slot less to store and to stream
/// through memory every step).
#[derive(Clone, Debug, Default)]
struct PairConst {
    per_slot: Vec<[f64; 2]>,
    uniform: Option<[[f64; 2]; BLOCK]>,
}

impl PairConst {
    /// Slots `s0..s0 + n` (n ≤ BLOCK).
    #[inline]
    fn get(&self, s0: usize, n: usize) -> &[[f64; 2]] {
        match &self.uniform {
            Some(b) => &b[..n],
            None => &self.per_slot[s0..s0 + n],
        }
    }

    /// How many slots it covers.
    fn len(&self) -> usize {
        if self.uniform.is_some() {
            usize::MAX
        } else {
            self.per_slot.len()
        }
    }
}

/// Per-list scratch of the specialised kernel.
#[derive(Clone, Debug, Default)]
pub struct HotState {
    /// False after a neighbour-list build: the incidence lists must be rebuilt.
    valid: bool,
    newton: bool,
    nall: usize,
    /// Owner atom i of each slot.
    slot_i: Vec<u32>,
    /// Per slot (reff, meff): they depend only on radii, masses and the freeze group,
    /// which do not change between neighbour builds, so their two divisions are done
    /// once per build instead of every step.
    pair_const: PairConst,
    /// Per-slot results of a parallel 3-D evaluation: three rows per slot (force on i,
    /// j gets its negative; the torque terms LAMMPS subtracts from τ_i and τ_j).
    rows: Vec<[f64; 3]>,
    /// Per-slot results of a parallel 2-D evaluation: (f_x, f_y, τ_i,z, τ_j,z) on j
    /// (see `twod`). A run that may use the 2-D kernel does its 3-D steps serially, so
    /// it holds only these 32 B per slot.
    rows2d: Vec<[f64; 4]>,
    /// Every stored z history value is known to be a zero (set by the 2-D kernel,
    /// cleared by a list build or a 3-D evaluation).
    zhist_zero: bool,
    /// The last evaluation used the 2-D kernel (see [`HotState::used_2d`]).
    used_2d: bool,
    /// Per atom (owned + ghost), the slots it takes part in, ascending:
    /// `inc[inc_first[a]..inc_first[a+1]]`, each `slot << 1 | role` (role 1: atom is j).
    inc_first: Vec<u32>,
    inc: Vec<u32>,
    /// `inc_first`/`inc` match the current list (only the parallel gather needs them).
    inc_valid: bool,
}

impl HotState {
    /// Whether the last evaluation was the 2-D kernel's: it stored +0 in f_z, τ_x, τ_y of
    /// every owned and ghost atom and found v_z, ω_x, ω_y all +0, so a `fix enforce2d`
    /// run right after it (before any other fix touches forces) changes no bit.
    pub fn used_2d(&self) -> bool {
        self.used_2d
    }

    /// Forget the incidence lists (call after every neighbour-list build).
    pub fn invalidate(&mut self) {
        self.valid = false;
        self.zhist_zero = false;
    }

    fn build(&mut self, list: &NeighList, p: &Particles, freeze_bit: u32, newton: bool) {
        let nslots = list.j.len();
        let (nlocal, nall) = (p.nlocal, p.nall());
        self.slot_i.clear();
        self.slot_i.reserve(nslots);
        for i in 0..nlocal {
            let n = list.first[i + 1] - list.first[i];
            self.slot_i.extend(std::iter::repeat_n(i as u32, n));
        }
        let pair = |slot: usize, j: u32| {
            let i = self.slot_i[slot] as usize;
            let j = j as usize;
            let (radi, radj) = (p.radius[i], p.radius[j]);
            let radsum = radi + radj;
            let reff = radi * radj / radsum;
            let (mi, mj) = (p.rmass[i], p.rmass[j]);
            let mut meff = mi * mj / (mi + mj);
            if p.mask[i] & freeze_bit != 0 {
                meff = mj;
            }
            if p.mask[j] & freeze_bit != 0 {
                meff = mi;
            }
            [reff, meff]
        };
        let bits = |c: [f64; 2]| [c[0].to_bits(), c[1].to_bits()];
        let first = list.j.first().map(|&j| pair(0, j));
        let same = first.is_some_and(|c0| {
            let b0 = bits(c0);
            list.j
                .iter()
                .enumerate()
                .all(|(slot, &j)| bits(pair(slot, j)) == b0)
        });
        let pc = &mut self.pair_const;
        match first {
            Some(c0) if same => {
                pc.per_slot = Vec::new();
                pc.uniform = Some([c0; BLOCK]);
            }
            _ => {
                pc.uniform = None;
                pc.per_slot.clear();
                pc.per_slot.reserve(nslots);
                for (slot, &j) in list.j.iter().enumerate() {
                    pc.per_slot.push(pair(slot, j));
                }
            }
        }
        self.newton = newton;
        self.nall = nall;
        self.valid = true;
        self.inc_valid = false;
        self.zhist_zero = false;
    }

    /// The incidence lists of the parallel gather, for the list of the last `build`.
    fn build_inc(&mut self, list: &NeighList, nlocal: usize) {
        if self.inc_valid {
            return;
        }
        let (nall, newton) = (self.nall, self.newton);
        let mut count = vec![0u32; nall + 1];
        for (slot, &j) in list.j.iter().enumerate() {
            count[self.slot_i[slot] as usize] += 1;
            if newton || (j as usize) < nlocal {
                count[j as usize] += 1;
            }
        }
        self.inc_first.clear();
        self.inc_first.reserve(nall + 1);
        let mut acc = 0u32;
        for &c in &count[..nall] {
            self.inc_first.push(acc);
            acc += c;
        }
        self.inc_first.push(acc);
        let mut fill: Vec<u32> = self.inc_first[..nall].to_vec();
        self.inc.clear();
        self.inc.resize(acc as usize, 0);
        // Walking slots in order fills each atom's incidences in ascending slot order.
        for (slot, &j) in list.j.iter().enumerate() {
            let i = self.slot_i[slot] as usize;
            self.inc[fill[i] as usize] = (slot as u32) << 1;
            fill[i] += 1;
            let j = j as usize;
            if newton || j < nlocal {
                self.inc[fill[j] as usize] = ((slot as u32) << 1) | 1;
                fill[j] += 1;
            }
        }
        self.inc_valid = true;
    }

    /// One force evaluation (LAMMPS `PairGranular::compute` for this model): fills
    /// `acc.f` and `acc.torque` for owned + ghost atoms (ghost parts still to be
    /// reverse-communicated) and tallies the virial when `acc` asks for it.
    #[allow(clippy::too_many_arguments)]
    pub fn compute(
        &mut self,
        model: &HotModel,
        p: &Particles,
        list: &NeighList,
        hist: &mut [f64],
        touch: &mut [bool],
        dt: f64,
        history_update: bool,
        newton: bool,
        freeze_bit: u32,
        twod: bool,
        acc: &mut ForceAccum,
    ) {
        let nlocal = p.nlocal;
        let nall = p.nall();
        let nslots = list.j.len();
        if !self.valid
            || self.newton != newton
            || self.nall != nall
            || self.slot_i.len() != nslots
            || list.first.len() != nlocal + 1
        {
            self.build(list, p, freeze_bit, newton);
        }
        self.used_2d = false;
        if hist.len() != 3 * nslots || touch.len() != nslots {
            return;
        }
        // The 2-D kernel, when the caller allows it (no virial on this step, enforce2d
        // zeroes what it leaves out) and the state satisfies its invariants: every
        // stored z history value a zero, the particles planar.
        if twod
            && history_update
            && model.twod_ok
            && !(acc.virial_global || acc.virial_atom)
            && (self.zhist_zero
                || hist
                    .chunks_exact(3)
                    .fold(0u64, |o, h| o | h[2].to_bits() << 1)
                    == 0)
            && twod::planar(p)
        {
            self.compute_2d(model, p, list, hist, touch, dt, acc);
            self.used_2d = true;
            return;
        }
        self.zhist_zero = false;
        // In a run whose ordinary steps may take the 2-D kernel, the 3-D one is left for
        // setups and virial steps (thermo output): those go serially, so the run never
        // holds the 3-D kernel's 72 B/slot of parallel results (2 threads, 145321
        // atoms: max RSS 147.6 -> 137.7 MiB; 131.0 with the 2-D kernel's 32 B/slot,
        // against 135.8 for `lmp -np 1`).
        if !in_pool() || (twod && model.twod_ok) {
            self.compute_serial(model, p, list, hist, touch, dt, history_update, acc);
            return;
        }
        self.build_inc(list, nlocal);
        // Sized here, not in build: a 2-D or serial run never needs the 3-D results.
        if self.rows.len() != 3 * nslots {
            self.rows.clear();
            self.rows.reserve_exact(3 * nslots);
            self.rows.resize(3 * nslots, [0.0; 3]);
        }
        // Pass 1: per-slot contributions, in parallel.
        let slot_chunk = task_len(nslots);
        let atom_chunk = task_len(acc.f.len());
        let slot_i = &self.slot_i;
        let pair_const = &self.pair_const;
        // One scratch block per task (zeroing it per chunk cost a memset of ~12 KB).
        let pass1 = |blk: &mut Block, (c, ((out, hist), touch)): SlotChunk<'_>| {
            let base = c * slot_chunk;
            let mut k0 = 0;
            let nc = touch.len();
            while k0 < nc {
                let n = BLOCK.min(nc - k0);
                let s0 = base + k0;
                let bi = &slot_i[s0..s0 + n];
                let bj = &list.j[s0..s0 + n];
                blk.normal(model, p, bi, bj, pair_const.get(s0, n));
                let h = &mut hist[3 * k0..3 * (k0 + n)];
                if history_update {
                    blk.history(h, dt);
                }
                blk.tangential(h, &mut out[3 * k0..3 * (k0 + n)], &mut touch[k0..k0 + n]);
                k0 += n;
            }
        };
        self.rows
            .par_chunks_mut(3 * slot_chunk)
            .zip(hist.par_chunks_mut(3 * slot_chunk))
            .zip(touch.par_chunks_mut(slot_chunk))
            .enumerate()
            .for_each_init(Block::default, pass1);

        // Pass 2: each atom sums its contributions in slot order, in parallel.
        let out = &self.rows;
        let touch: &[bool] = touch;
        let inc_first = &self.inc_first;
        let inc = &self.inc;
        let pass2 = |(c, (f, tq)): AtomChunk<'_>| {
            let base = c * atom_chunk;
            for (k, (fa, ta)) in f.iter_mut().zip(tq.iter_mut()).enumerate() {
                let a = base + k;
                let (s, e) = (inc_first[a] as usize, inc_first[a + 1] as usize);
                let mut fs = [0.0f64; 3];
                let mut ts = [0.0f64; 3];
                for &code in &inc[s..e] {
                    let slot = (code >> 1) as usize;
                    if !touch[slot] {
                        continue;
                    }
                    let (f, ti, tj) = (out[3 * slot], out[3 * slot + 1], out[3 * slot + 2]);
                    if code & 1 == 0 {
                        fs[0] += f[0];
                        fs[1] += f[1];
                        fs[2] += f[2];
                        ts[0] -= ti[0];
                        ts[1] -= ti[1];
                        ts[2] -= ti[2];
                    } else {
                        fs[0] -= f[0];
                        fs[1] -= f[1];
                        fs[2] -= f[2];
                        ts[0] -= tj[0];
                        ts[1] -= tj[1];
                        ts[2] -= tj[2];
                    }
                }
                *fa = fs;
                *ta = ts;
            }
        };
        acc.f
            .par_chunks_mut(atom_chunk)
            .zip(acc.torque.par_chunks_mut(atom_chunk))
            .enumerate()
            .for_each(pass2);

        // Virial, serially in LAMMPS's order, only when asked for.
        if acc.virial_global || acc.virial_atom {
            for slot in 0..nslots {
                if !touch[slot] {
                    continue;
                }
                let i = self.slot_i[slot] as usize;
                let j = list.j[slot] as usize;
                let (xi, xj) = (p.x[i], p.x[j]);
                let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                acc.tally(i, j, nlocal, newton, self.rows[3 * slot], d);
            }
        }
    }

    /// Start of a one-thread evaluation, which adds each block's terms into f and τ:
    /// zeroes them and returns how many slots there are to walk.
    fn serial_start(&self, list: &NeighList, acc: &mut ForceAccum) -> usize {
        acc.f.fill([0.0; 3]);
        acc.torque.fill([0.0; 3]);
        list.j
            .len()
            .min(self.slot_i.len())
            .min(self.pair_const.len())
    }

    /// [`HotState::compute`] on one thread: each block of slots is evaluated and its
    /// contributions added to f and τ of i and j at once. Slots are visited in
    /// increasing order, so every atom receives its terms in the gather's order (the
    /// same additions from the same +0 start give the same bits), and no per-slot
    /// result buffer or incidence list is needed (72 B per slot and 8 B per slot,
    /// streamed through memory every step).
    #[allow(clippy::too_many_arguments)]
    fn compute_serial(
        &self,
        model: &HotModel,
        p: &Particles,
        list: &NeighList,
        hist: &mut [f64],
        touch: &mut [bool],
        dt: f64,
        history_update: bool,
        acc: &mut ForceAccum,
    ) {
        let (nlocal, newton) = (p.nlocal, self.newton);
        let nslots = self.serial_start(list, acc);
        let tally = acc.virial_global || acc.virial_atom;
        let mut blk = Block::default();
        let mut out = [[0.0f64; 3]; 3 * BLOCK];
        let mut s0 = 0;
        while s0 < nslots {
            let n = BLOCK.min(nslots - s0);
            let bi = &self.slot_i[s0..s0 + n];
            let bj = &list.j[s0..s0 + n];
            blk.normal(model, p, bi, bj, self.pair_const.get(s0, n));
            let h = &mut hist[3 * s0..3 * (s0 + n)];
            if history_update {
                blk.history(h, dt);
            }
            let t = &mut touch[s0..s0 + n];
            blk.tangential(h, &mut out[..3 * n], t);
            for k in 0..n {
                if !t[k] {
                    continue;
                }
                let (i, j) = (bi[k] as usize, bj[k] as usize);
                let (f, oti, otj) = (out[3 * k], out[3 * k + 1], out[3 * k + 2]);
                let fi = &mut acc.f[i];
                fi[0] += f[0];
                fi[1] += f[1];
                fi[2] += f[2];
                let ti = &mut acc.torque[i];
                ti[0] -= oti[0];
                ti[1] -= oti[1];
                ti[2] -= oti[2];
                if newton || j < nlocal {
                    let fj = &mut acc.f[j];
                    fj[0] -= f[0];
                    fj[1] -= f[1];
                    fj[2] -= f[2];
                    let tj = &mut acc.torque[j];
                    tj[0] -= otj[0];
                    tj[1] -= otj[1];
                    tj[2] -= otj[2];
                }
                if tally {
                    let (xi, xj) = (p.x[i], p.x[j]);
                    let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                    acc.tally(i, j, nlocal, newton, f, d);
                }
            }
            s0 += n;
        }
    }
}

/// Slots evaluated stage by stage: each stage is a short loop whose iterations are
/// independent and branch-free (selects instead of `if`), so the CPU overlaps the long
/// sqrt/division chains of many contacts instead of waiting on one contact's chain, and
/// unpredictable branches (frame update, sliding) cost no pipeline flushes. The values
/// are those of LAMMPS's branchy code: both sides are computed, one is kept.
const BLOCK: usize = 64;

#[derive(Clone, Copy)]
struct Block {
    n: usize,
    touch: [bool; BLOCK],
    nx: [f64; BLOCK],
    ny: [f64; BLOCK],
    nz: [f64; BLOCK],
    vtr1: [f64; BLOCK],
    vtr2: [f64; BLOCK],
    vtr3: [f64; BLOCK],
    fntot: [f64; BLOCK],
    fscrit: [f64; BLOCK],
    k_t: [f64; BLOCK],
    damp_t: [f64; BLOCK],
    dist_i: [f64; BLOCK],
    dist_j: [f64; BLOCK],
    coeff: [HotCoeff; BLOCK],
    dx: [f64; BLOCK],
    dy: [f64; BLOCK],
    dz: [f64; BLOCK],
    r: [f64; BLOCK],
    radi: [f64; BLOCK],
    radj: [f64; BLOCK],
    vr1: [f64; BLOCK],
    vr2: [f64; BLOCK],
    vr3: [f64; BLOCK],
    wr1: [f64; BLOCK],
    wr2: [f64; BLOCK],
    wr3: [f64; BLOCK],
    delta: [f64; BLOCK],
    a: [f64; BLOCK],
}

impl Default for Block {
    fn default() -> Self {
        Block {
            n: 0,
            touch: [false; BLOCK],
            nx: [0.0; BLOCK],
            ny: [0.0; BLOCK],
            nz: [0.0; BLOCK],
            vtr1: [0.0; BLOCK],
            vtr2: [0.0; BLOCK],
            vtr3: [0.0; BLOCK],
            fntot: [0.0; BLOCK],
            fscrit: [0.0; BLOCK],
            k_t: [0.0; BLOCK],
            damp_t: [0.0; BLOCK],
            dist_i: [0.0; BLOCK],
            dist_j: [0.0; BLOCK],
            coeff: [HotCoeff::default(); BLOCK],
            dx: [0.0; BLOCK],
            dy: [0.0; BLOCK],
            dz: [0.0; BLOCK],
            r: [0.0; BLOCK],
            radi: [0.0; BLOCK],
            radj: [0.0; BLOCK],
            vr1: [0.0; BLOCK],
            vr2: [0.0; BLOCK],
            vr3: [0.0; BLOCK],
            wr1: [0.0; BLOCK],
            wr2: [0.0; BLOCK],
            wr3: [0.0; BLOCK],
            delta: [0.0; BLOCK],
            a: [0.0; BLOCK],
        }
    }
}

impl Block {
    /// Geometry, Hertz normal force with Tsuji damping, relative tangential velocity,
    /// Coulomb limit (LAMMPS's order of operations), in three short loops, each with a
    /// single sqrt on its dependency chain, so that many slots are in flight at once.
    fn normal(&mut self, model: &HotModel, p: &Particles, bi: &[u32], bj: &[u32], pc: &[[f64; 2]]) {
        let n = bi.len().min(bj.len()).min(pc.len()).min(BLOCK);
        self.n = n;
        // One range test against the shortest particle array lets the compiler drop the
        // per-array bounds checks below (they were ~20% of the kernel's samples).
        let lim =
            p.x.len()
                .min(p.v.len())
                .min(p.omega.len())
                .min(p.radius.len())
                .min(p.type_.len());
        // (1) gather, distance
        for k in 0..n {
            let i = bi[k] as usize;
            let j = bj[k] as usize;
            if i >= lim || j >= lim {
                self.touch[k] = false;
                continue;
            }
            let xi = p.x[i];
            let xj = p.x[j];
            let delx = xi[0] - xj[0];
            let dely = xi[1] - xj[1];
            let delz = xi[2] - xj[2];
            let rsq = delx * delx + dely * dely + delz * delz;
            let radi = p.radius[i];
            let radj = p.radius[j];
            let radsum = radi + radj;
            let coeff = model
                .coeffs
                .get(p.type_[i] * model.n1 + p.type_[j])
                .copied()
                .flatten();
            self.touch[k] = coeff.is_some() && rsq < radsum * radsum;
            self.coeff[k] = coeff.unwrap_or_default();
            self.dx[k] = delx;
            self.dy[k] = dely;
            self.dz[k] = delz;
            self.r[k] = rsq.sqrt();
            self.radi[k] = radi;
            self.radj[k] = radj;
            let (vi, vj) = (p.v[i], p.v[j]);
            self.vr1[k] = vi[0] - vj[0];
            self.vr2[k] = vi[1] - vj[1];
            self.vr3[k] = vi[2] - vj[2];
            let (wi, wj) = (p.omega[i], p.omega[j]);
            self.wr1[k] = radi * wi[0] + radj * wj[0];
            self.wr2[k] = radi * wi[1] + radj * wj[1];
            self.wr3[k] = radi * wi[2] + radj * wj[2];
        }
        // (2) normal, overlap, contact radius a = sqrt(delta reff)
        for k in 0..n {
            let r = self.r[k];
            let radsum = self.radi[k] + self.radj[k];
            let reff = pc[k][0];
            let rinv = 1.0 / r;
            self.nx[k] = self.dx[k] * rinv;
            self.ny[k] = self.dy[k] * rinv;
            self.nz[k] = self.dz[k] * rinv;
            let delta = radsum - r;
            self.delta[k] = delta;
            let dr = delta * reff;
            self.a[k] = dr.sqrt();
        }
        // (3) Hertz + Tsuji normal force, tangential relative velocity, Coulomb limit
        for k in 0..n {
            let c = self.coeff[k];
            let (nx, ny, nz) = (self.nx[k], self.ny[k], self.nz[k]);
            let (vr1, vr2, vr3) = (self.vr1[k], self.vr2[k], self.vr3[k]);
            let vnnr = vr1 * nx + vr2 * ny + vr3 * nz;
            let vn1 = nx * vnnr;
            let vn2 = ny * vnnr;
            let vn3 = nz * vnnr;
            let meff = pc[k][1];
            let delta = self.delta[k];
            let a = self.a[k];
            let e = c.kn;
            let mut kk = e;
            let mut fne = kk * delta;
            fne *= a;
            kk *= a;
            let knfac = kk;

            let damp_normal = (meff * knfac).sqrt();
            let damp_normal_prefactor = c.damp * damp_normal;
            let fdamp = -damp_normal_prefactor * vnnr;
            let fntot = fne + fdamp;

            let vt1 = vr1 - vn1;
            let vt2 = vr2 - vn2;
            let vt3 = vr3 - vn3;
            let (wr1, wr2, wr3) = (self.wr1[k], self.wr2[k], self.wr3[k]);
            self.vtr1[k] = vt1 - (nz * wr2 - ny * wr3);
            self.vtr2[k] = vt2 - (nx * wr3 - nz * wr1);
            self.vtr3[k] = vt3 - (ny * wr1 - nx * wr2);

            let fncrit = fntot.abs();
            self.fscrit[k] = c.mu * fncrit;
            let mut k_tangential = c.kt;
            self.damp_t[k] = c.xgammat * damp_normal_prefactor;
            k_tangential *= a;
            self.k_t[k] = k_tangential;
            self.fntot[k] = fntot;
            self.dist_i[k] = self.radi[k] - 0.5 * delta;
            self.dist_j[k] = self.radj[k] - 0.5 * delta;
        }
    }

    /// Mindlin history update: rotate the stored shear displacement into the current
    /// tangent plane (when its normal part is not negligible), then add vtr·dt.
    fn history(&self, hist: &mut [f64], dt: f64) {
        let n = self.n.min(BLOCK);
        for (k, h) in hist.chunks_exact_mut(3).take(n).enumerate() {
            if k >= n {
                break;
            }
            let (nx, ny, nz) = (self.nx[k], self.ny[k], self.nz[k]);
            let (h0, h1, h2) = (h[0], h[1], h[2]);
            let rsht = h0 * nx + h1 * ny + h2 * nz;
            let frameupdate = rsht.abs() * self.k_t[k] > EPSILON * self.fscrit[k];
            let shrmag = (h0 * h0 + h1 * h1 + h2 * h2).sqrt();
            let p0 = h0 - rsht * nx;
            let p1 = h1 - rsht * ny;
            let p2 = h2 - rsht * nz;
            let prjmag = (p0 * p0 + p1 * p1 + p2 * p2).sqrt();
            let scalefac = if prjmag > 0.0 { shrmag / prjmag } else { 0.0 };
            let (h0, h1, h2) = if frameupdate {
                (p0 * scalefac, p1 * scalefac, p2 * scalefac)
            } else {
                (h0, h1, h2)
            };
            h[0] = h0 + self.vtr1[k] * dt;
            h[1] = h1 + self.vtr2[k] * dt;
            h[2] = h2 + self.vtr3[k] * dt;
        }
    }

    /// Tangential force with the Coulomb cap (history rescaled when sliding), the
    /// per-slot force and torque terms (three rows per slot: f, τ_i and τ_j terms);
    /// non-touching slots get zero history and rows.
    fn tangential(&self, hist: &mut [f64], out: &mut [[f64; 3]], touch: &mut [bool]) {
        for (k, ((h, o), t)) in hist
            .chunks_exact_mut(3)
            .zip(out.chunks_exact_mut(3))
            .zip(touch.iter_mut())
            .take(self.n.min(BLOCK))
            .enumerate()
        {
            if k >= BLOCK {
                break;
            }
            let (k_t, damp_t, fscrit) = (self.k_t[k], self.damp_t[k], self.fscrit[k]);
            let (vtr1, vtr2, vtr3) = (self.vtr1[k], self.vtr2[k], self.vtr3[k]);
            let (h0, h1, h2) = (h[0], h[1], h[2]);
            let fs1 = -k_t * h0 - damp_t * vtr1;
            let fs2 = -k_t * h1 - damp_t * vtr2;
            let fs3 = -k_t * h2 - damp_t * vtr3;
            let fs = (fs1 * fs1 + fs2 * fs2 + fs3 * fs3).sqrt();
            let slide = fs > fscrit;
            let shrmag = (h0 * h0 + h1 * h1 + h2 * h2).sqrt();
            let minv = -1.0 / k_t;
            let s0 = minv * (fscrit * fs1 / fs + damp_t * vtr1);
            let s1 = minv * (fscrit * fs2 / fs + damp_t * vtr2);
            let s2 = minv * (fscrit * fs3 / fs + damp_t * vtr3);
            let ratio = fscrit / fs;
            let ((fs1, fs2, fs3), (h0, h1, h2)) = if slide {
                if shrmag != 0.0 {
                    ((fs1 * ratio, fs2 * ratio, fs3 * ratio), (s0, s1, s2))
                } else {
                    ((0.0, 0.0, 0.0), (h0, h1, h2))
                }
            } else {
                ((fs1, fs2, fs3), (h0, h1, h2))
            };
            let touching = self.touch[k];
            *t = touching;
            let (nx, ny, nz) = (self.nx[k], self.ny[k], self.nz[k]);
            let fntot = self.fntot[k];
            let tor1 = ny * fs3 - nz * fs2;
            let tor2 = nz * fs1 - nx * fs3;
            let tor3 = nx * fs2 - ny * fs1;
            let (di, dj) = (self.dist_i[k], self.dist_j[k]);
            if touching {
                h[0] = h0;
                h[1] = h1;
                h[2] = h2;
                o[0] = [nx * fntot + fs1, ny * fntot + fs2, nz * fntot + fs3];
                o[1] = [di * tor1, di * tor2, di * tor3];
                o[2] = [dj * tor1, dj * tor2, dj * tor3];
            } else {
                h[0] = 0.0;
                h[1] = 0.0;
                h[2] = 0.0;
                o.fill([0.0; 3]);
            }
        }
    }
}
