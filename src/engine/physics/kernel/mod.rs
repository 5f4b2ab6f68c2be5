//! The contact kernel specialised to the model the granular decks use most
//! (`hertz` or `hertz/material`, `damping tsuji`, `tangential mindlin`, no rolling, no
//! twisting, no `limit_damping`), evaluated in parallel and summed deterministically.
//!
//! [`PairGranular::compute`](super::pair::granular::PairGranular::compute) walks the half list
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
//! with LAMMPS, in the operation orders of the run's release (`orders`: one monomorphised
//! kernel per set of orders, chosen once per run, no per-contact switch). The virial is
//! tallied serially in slot order, only on steps that need it.
//!
//! Layout: `driver` holds both passes and the serial fusion once, generic over a
//! `driver::Dim` and an `orders::Orders`; `threed` and `twod` supply the block arithmetic
//! and row layouts of the 3-D kernel and of its 2-D form; `orders` the release-dependent
//! expressions; `slots` the per-list slot table.

use self::driver::Eval;
use self::orders::{Instance, Orders, Orders2021, Orders2025};
use self::slots::SlotTable;
use self::threed::ThreeD;
use self::twod::TwoD;
use super::neighbor::NeighList;
use super::pair::granular::{Damping, Normal, PairGranular, Roll, Tangential, Twist};
use super::parallel::in_pool;
use super::particles::{ForceAccum, Particles};

mod driver;
mod orders;
mod slots;
mod threed;
mod twod;

/// LAMMPS's EPSILON in the tangential frame-update test.
const EPSILON: f64 = 1e-10;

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
    /// The operation orders of the run's release.
    orders: Instance,
}

impl HotModel {
    /// The kernel applies when the pair's history is exactly the three Mindlin shear
    /// displacements, every set type pair is hertz(/material) + tsuji + mindlin, and the
    /// release's switches in the kernel's remit have an instance (`orders`).
    pub fn detect(pair: &PairGranular) -> Option<HotModel> {
        let orders = Instance::of(pair.sem)?;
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
            orders,
        })
    }
}

/// Per-list scratch of the specialised kernel.
#[derive(Clone, Debug, Default)]
pub struct HotState {
    table: SlotTable,
    /// Per-slot results of a parallel 3-D evaluation (force on i, j gets its negative;
    /// the torque terms LAMMPS subtracts from τ_i and τ_j).
    rows: Vec<[[f64; 3]; 3]>,
    /// Per-slot results of a parallel 2-D evaluation: (f_x, f_y, τ_i,z, τ_j,z) on j
    /// (see `twod`). A run that may use the 2-D kernel does its 3-D steps serially, so
    /// it holds only these 32 B per slot.
    rows2d: Vec<[f64; 4]>,
    /// Every stored z history value is known to be a zero (set by the 2-D kernel,
    /// cleared by a list build or a 3-D evaluation).
    zhist_zero: bool,
    /// The last evaluation used the 2-D kernel (see [`HotState::used_2d`]).
    used_2d: bool,
}

impl HotState {
    /// Whether the last evaluation was the 2-D kernel's: it stored +0 in f_z, τ_x, τ_y of
    /// every owned and ghost atom and found v_z, ω_x, ω_y all +0, so a `fix enforce2d`
    /// run right after it (before any other fix touches forces) changes no bit.
    pub fn used_2d(&self) -> bool {
        self.used_2d
    }

    /// Forget the slot table (call after every neighbour-list build).
    pub fn invalidate(&mut self) {
        self.table.invalidate();
        self.zhist_zero = false;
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
        let nslots = list.j.len();
        if !self.table.current(list, p, newton) {
            self.table.build(list, p, freeze_bit, newton);
            self.zhist_zero = false;
        }
        self.used_2d = false;
        if hist.len() != 3 * nslots || touch.len() != nslots {
            return;
        }
        let e = Eval {
            model,
            p,
            list,
            dt,
            history_update,
        };
        match model.orders {
            Instance::Lammps2021 => self.evaluate::<Orders2021>(&e, hist, touch, twod, acc),
            Instance::Lammps2025 => self.evaluate::<Orders2025>(&e, hist, touch, twod, acc),
        }
    }

    /// [`HotState::compute`] in the operation orders `O`: the 2-D kernel when it applies,
    /// else the 3-D one, serial or parallel.
    fn evaluate<O: Orders>(
        &mut self,
        e: &Eval<'_>,
        hist: &mut [f64],
        touch: &mut [bool],
        twod: bool,
        acc: &mut ForceAccum,
    ) {
        let (model, p, list) = (e.model, e.p, e.list);
        if twod && self.twod_applies(e, hist, acc) {
            // Every slot's z history is a zero from here on (until the next list build
            // or 3-D evaluation), so the next step need not scan for it.
            self.zhist_zero = true;
            self.used_2d = true;
            if in_pool() {
                self.table.build_inc(list, p.nlocal);
                driver::parallel::<TwoD, O>(&self.table, &mut self.rows2d, e, hist, touch, acc);
            } else {
                driver::serial::<TwoD, O>(&self.table, e, hist, touch, acc);
            }
            return;
        }
        self.zhist_zero = false;
        // In a run whose ordinary steps may take the 2-D kernel, the 3-D one is left for
        // setups and virial steps (thermo output): those go serially, so the run never
        // holds the 3-D kernel's 72 B/slot of parallel results (2 threads, 145321
        // atoms: max RSS 147.6 -> 137.7 MiB; 131.0 with the 2-D kernel's 32 B/slot,
        // against 135.8 for `lmp -np 1`).
        if !in_pool() || (twod && model.twod_ok) {
            driver::serial::<ThreeD, O>(&self.table, e, hist, touch, acc);
            return;
        }
        self.table.build_inc(list, p.nlocal);
        driver::parallel::<ThreeD, O>(&self.table, &mut self.rows, e, hist, touch, acc);
        if acc.virial_global || acc.virial_atom {
            threed::tally_rows(&self.table, &self.rows, e, touch, acc);
        }
    }

    /// Whether the 2-D kernel may run, given that the caller allows it (`fix enforce2d`
    /// zeroes what it leaves out): the history is updated, no virial is tallied on this
    /// step, the coefficients qualify and the state satisfies its invariants (every
    /// stored z history value a zero, the particles planar).
    fn twod_applies(&self, e: &Eval<'_>, hist: &[f64], acc: &ForceAccum) -> bool {
        e.history_update
            && e.model.twod_ok
            && !(acc.virial_global || acc.virial_atom)
            && (self.zhist_zero
                || hist
                    .chunks_exact(3)
                    .fold(0u64, |o, h| o | h[2].to_bits() << 1)
                    == 0)
            && twod::planar(e.p)
    }
}
