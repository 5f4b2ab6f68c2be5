//! What the kernels keep per neighbour-list build: each slot's owner atom and pair
//! constants, and (for the parallel gather) which slots touch which atom.

use super::driver::{Slots, BLOCK};
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::particles::{ForceAccum, Particles};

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

/// Per-list slot data of the specialised kernels.
#[derive(Clone, Debug, Default)]
pub(super) struct SlotTable {
    /// False after a neighbour-list build: everything must be rebuilt.
    valid: bool,
    newton: bool,
    nall: usize,
    /// Owner atom i of each slot.
    slot_i: Vec<u32>,
    /// Per slot (reff, meff): they depend only on radii, masses and the freeze group,
    /// which do not change between neighbour builds, so their two divisions are done
    /// once per build instead of every step.
    pair_const: PairConst,
    /// Per atom (owned + ghost), the slots it takes part in, ascending:
    /// `inc[inc_first[a]..inc_first[a+1]]`, each `slot << 1 | role` (role 1: atom is j).
    inc_first: Vec<u32>,
    inc: Vec<u32>,
    /// `inc_first`/`inc` match the current list (only the parallel gather needs them).
    inc_valid: bool,
}

impl SlotTable {
    /// Forget everything (call after every neighbour-list build).
    pub(super) fn invalidate(&mut self) {
        self.valid = false;
    }

    pub(super) fn newton(&self) -> bool {
        self.newton
    }

    /// Whether the table was built for this list, these atoms and this newton setting.
    pub(super) fn current(&self, list: &NeighList, p: &Particles, newton: bool) -> bool {
        self.valid
            && self.newton == newton
            && self.nall == p.nall()
            && self.slot_i.len() == list.j.len()
            && list.first.len() == p.nlocal + 1
    }

    /// Slots `s0..s0 + n` of `list` (n ≤ BLOCK).
    #[inline]
    pub(super) fn block<'a>(&'a self, list: &'a NeighList, s0: usize, n: usize) -> Slots<'a> {
        Slots {
            i: &self.slot_i[s0..s0 + n],
            j: &list.j[s0..s0 + n],
            pc: self.pair_const.get(s0, n),
        }
    }

    /// The incidence lists of the last [`SlotTable::build_inc`].
    pub(super) fn incidence(&self) -> (&[u32], &[u32]) {
        (&self.inc_first, &self.inc)
    }

    /// Owner of slot `slot`.
    #[inline]
    pub(super) fn owner(&self, slot: usize) -> usize {
        self.slot_i[slot] as usize
    }

    pub(super) fn build(&mut self, list: &NeighList, p: &Particles, freeze_bit: u32, newton: bool) {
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
    }

    /// The incidence lists of the parallel gather, for the list of the last `build`.
    pub(super) fn build_inc(&mut self, list: &NeighList, nlocal: usize) {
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

    /// Start of a one-thread evaluation, which adds each block's terms into f and τ:
    /// zeroes them and returns how many slots there are to walk. The zero is passed
    /// through `black_box`, so the compiler cannot turn the fills into memset calls,
    /// which it did or did not depending on inlining (+50 Ir/atom-step on the paper deck
    /// when it did, callgrind counting `rep stosb` per byte); it is +0 all the same.
    #[inline(always)]
    pub(super) fn serial_start(&self, list: &NeighList, acc: &mut ForceAccum) -> usize {
        let zero = std::hint::black_box(0.0_f64);
        acc.f.fill([zero; 3]);
        acc.torque.fill([zero; 3]);
        list.j
            .len()
            .min(self.slot_i.len())
            .min(self.pair_const.len())
    }
}
