//! The driver shared by the 3-D and the 2-D kernel: the serial pass (evaluate a block of
//! slots, scatter it into f and τ at once) and the two parallel passes (evaluate every
//! slot into per-slot rows, then gather per atom in slot order), generic over a [`Dim`]
//! that supplies the specialised block arithmetic and the row layout. Each dimension's
//! driver is monomorphised, so the inner loops are the dimension's own.

use rayon::prelude::*;

use super::orders::Orders;
use super::slots::SlotTable;
use super::HotModel;
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::parallel::task_len;
use crate::engine::physics::particles::{ForceAccum, Particles};

/// Slots per stage loop: short enough for the block's arrays to stay in L1, long enough
/// for many contacts' sqrt/division chains to be in flight at once.
pub(super) const BLOCK: usize = 64;

/// What one evaluation reads besides the slots.
#[derive(Clone, Copy)]
pub(super) struct Eval<'a> {
    pub model: &'a HotModel,
    pub p: &'a Particles,
    pub list: &'a NeighList,
    pub dt: f64,
    pub history_update: bool,
}

/// One block of slots (at most [`BLOCK`]): owner i, partner j and the pair constants
/// (reff, meff) of each.
#[derive(Clone, Copy)]
pub(super) struct Slots<'a> {
    pub i: &'a [u32],
    pub j: &'a [u32],
    pub pc: &'a [[f64; 2]],
}

/// Where the serial scatter adds: j's terms only for owned j or with newton on; the
/// virial tallied when asked for.
#[derive(Clone, Copy)]
pub(super) struct ScatterCtx {
    pub nlocal: usize,
    pub newton: bool,
    pub tally: bool,
}

/// One dimension's specialised kernel.
pub(super) trait Dim: Sized {
    /// The stage arrays of one block.
    type Block: Send;
    /// One slot's evaluated terms, as the serial scatter adds them.
    type Out: Copy + Send;
    /// One slot's terms as a parallel evaluation keeps them for the gather.
    type Row: Copy + Send + Sync;
    /// An atom's running sums in the gather.
    type Sum: Copy + Default;
    /// What the serial scatter carries from one block to the next.
    type Carry;

    const ZERO_OUT: Self::Out;
    const ZERO_ROW: Self::Row;

    fn block() -> Self::Block;

    /// Evaluates `s` (updating its history and touch flags) into `out`, one per slot, in
    /// the operation orders `O`.
    fn eval<O: Orders>(
        blk: &mut Self::Block,
        e: &Eval<'_>,
        s: Slots<'_>,
        hist: &mut [f64],
        touch: &mut [bool],
        out: &mut [Self::Out],
    );

    /// The rows a parallel evaluation keeps for `out`.
    fn keep(out: &[Self::Out], rows: &mut [Self::Row]);

    /// [`Dim::eval`] then [`Dim::keep`]; a dimension whose rows are its outputs
    /// evaluates into them directly.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn eval_rows<O: Orders>(
        blk: &mut Self::Block,
        out: &mut [Self::Out],
        e: &Eval<'_>,
        s: Slots<'_>,
        hist: &mut [f64],
        touch: &mut [bool],
        rows: &mut [Self::Row],
    ) {
        Self::eval::<O>(blk, e, s, hist, touch, out);
        Self::keep(out, rows);
    }

    /// Adds a touching slot's row into an atom's sums (`as_j`: the atom is the slot's j).
    fn add(sum: &mut Self::Sum, row: &Self::Row, as_j: bool);

    /// Stores an atom's gathered sums.
    fn put(sum: Self::Sum, f: &mut [f64; 3], t: &mut [f64; 3]);

    fn carry() -> Self::Carry;

    /// Adds one evaluated block into f and τ of its atoms, in slot order.
    fn scatter(
        out: &[Self::Out],
        s: Slots<'_>,
        touch: &[bool],
        carry: &mut Self::Carry,
        acc: &mut ForceAccum,
        p: &Particles,
        sc: ScatterCtx,
    );

    /// Ends a serial pass: stores what the carry still holds.
    fn flush(carry: Self::Carry, acc: &mut ForceAccum);

    /// Runs `f` with this thread's serial scratch, kept from step to step (zeroing
    /// ~15-20 kB every step showed up as memset in the instruction counts).
    fn with_scratch<R>(f: impl FnOnce(&mut Scratch<Self>) -> R) -> R;
}

/// One task's scratch: the block's stage arrays and its outputs. Reused from block to
/// block unzeroed: every lane an evaluation reads, it has written first.
pub(super) struct Scratch<D: Dim> {
    blk: D::Block,
    out: [D::Out; BLOCK],
}

impl<D: Dim> Scratch<D> {
    pub(super) fn new() -> Self {
        Scratch {
            blk: D::block(),
            out: [D::ZERO_OUT; BLOCK],
        }
    }
}

/// One thread's evaluation: each block of slots is evaluated and added into f and τ of
/// i and j at once. Slots are visited in increasing order, so every atom receives its
/// terms in the gather's order (the same additions from the same +0 start give the same
/// bits), and no per-slot rows or incidence lists are stored.
pub(super) fn serial<D: Dim, O: Orders>(
    table: &SlotTable,
    e: &Eval<'_>,
    hist: &mut [f64],
    touch: &mut [bool],
    acc: &mut ForceAccum,
) {
    let nslots = table.serial_start(e.list, acc);
    let sc = ScatterCtx {
        nlocal: e.p.nlocal,
        newton: table.newton(),
        tally: acc.virial_global || acc.virial_atom,
    };
    D::with_scratch(|scr| {
        let mut carry = D::carry();
        let mut s0 = 0;
        while s0 < nslots {
            let n = BLOCK.min(nslots - s0);
            let s = table.block(e.list, s0, n);
            let h = &mut hist[3 * s0..3 * (s0 + n)];
            let t = &mut touch[s0..s0 + n];
            let out = &mut scr.out[..n];
            D::eval::<O>(&mut scr.blk, e, s, h, t, out);
            D::scatter(out, s, t, &mut carry, acc, e.p, sc);
            s0 += n;
        }
        D::flush(carry, acc);
    });
}

/// One evaluation task: chunk index, its slot rows, history and touch flags.
type SlotChunk<'a, R> = (usize, ((&'a mut [R], &'a mut [f64]), &'a mut [bool]));

/// One gather task: chunk index, its atoms' forces and torques.
type AtomChunk<'a> = (usize, (&'a mut [[f64; 3]], &'a mut [[f64; 3]]));

/// A parallel evaluation in two passes that give the same bits for any thread count:
/// every slot evaluated independently into `rows`, then every atom summing its rows in
/// increasing slot order (LAMMPS's order). `table`'s incidence lists must be built.
pub(super) fn parallel<D: Dim, O: Orders>(
    table: &SlotTable,
    rows: &mut Vec<D::Row>,
    e: &Eval<'_>,
    hist: &mut [f64],
    touch: &mut [bool],
    acc: &mut ForceAccum,
) {
    let nslots = e.list.j.len();
    // Sized here, not at the list build: a serial run never needs them.
    if rows.len() != nslots {
        rows.clear();
        rows.reserve_exact(nslots);
        rows.resize(nslots, D::ZERO_ROW);
    }
    let slot_chunk = task_len(nslots);
    let atom_chunk = task_len(acc.f.len());
    // One scratch per task (zeroing it per chunk cost a memset of ~12 kB).
    let pass1 = |scr: &mut Scratch<D>, (c, ((rows, hist), touch)): SlotChunk<'_, D::Row>| {
        let base = c * slot_chunk;
        let mut k0 = 0;
        let nc = touch.len();
        while k0 < nc {
            let n = BLOCK.min(nc - k0);
            let s = table.block(e.list, base + k0, n);
            let h = &mut hist[3 * k0..3 * (k0 + n)];
            let (t, r) = (&mut touch[k0..k0 + n], &mut rows[k0..k0 + n]);
            D::eval_rows::<O>(&mut scr.blk, &mut scr.out[..n], e, s, h, t, r);
            k0 += n;
        }
    };
    rows.par_chunks_mut(slot_chunk)
        .zip(hist.par_chunks_mut(3 * slot_chunk))
        .zip(touch.par_chunks_mut(slot_chunk))
        .enumerate()
        .for_each_init(Scratch::<D>::new, pass1);

    // Each atom sums its rows in slot order. A non-touching slot is skipped: its stored
    // zeros, negated, could turn a −0 sum into +0.
    let rows: &[D::Row] = rows;
    let touch: &[bool] = touch;
    let (inc_first, inc) = table.incidence();
    let pass2 = |(c, (f, tq)): AtomChunk<'_>| {
        let base = c * atom_chunk;
        for (k, (fa, ta)) in f.iter_mut().zip(tq.iter_mut()).enumerate() {
            let a = base + k;
            let (Some(&s), Some(&end)) = (inc_first.get(a), inc_first.get(a + 1)) else {
                continue;
            };
            let mut sum = D::Sum::default();
            for &code in inc.get(s as usize..end as usize).unwrap_or(&[]) {
                let slot = (code >> 1) as usize;
                let (Some(r), Some(true)) = (rows.get(slot), touch.get(slot)) else {
                    continue;
                };
                D::add(&mut sum, r, code & 1 == 1);
            }
            D::put(sum, fa, ta);
        }
    };
    acc.f
        .par_chunks_mut(atom_chunk)
        .zip(acc.torque.par_chunks_mut(atom_chunk))
        .enumerate()
        .for_each(pass2);
}
