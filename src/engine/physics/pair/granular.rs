//! `pair_style granular` with LAMMPS 29 Sep 2021 semantics: coefficient parsing (`coeff`),
//! per-pair cutoffs (`init_one`) and the per-contact force law (`compute`).
//!
//! The arithmetic in [`PairGranular::compute`] follows LAMMPS's evaluation order operation
//! by operation, because the goal is bit-identical trajectories; do not "simplify" it.

use crate::diag::Diagnostic;
use crate::script::command::{Command, Word};
pub(crate) mod coeff;
mod per_contact;
mod style;

use self::coeff::{Dialect, ModelBlocks};
use self::per_contact::accumulate_per_contact;
use crate::engine::physics::contact::libm::cbrt;
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::particles::{ForceAccum, Particles};
use crate::engine::setup::args;
use crate::engine::version::{JkrForm, PairSingle as SingleForm, Semantics, TorqueAccumulation};

use crate::engine::physics::contact::law::{
    self, Kinematics, Outcome, Slots, Step, Variant, PI, THREEQUARTERS,
};
pub use crate::engine::physics::contact::law::{
    mix_stiffness_e, mix_stiffness_g, tsuji_alpha, Damping, Normal, PairCoeff, Roll, Tangential,
    Twist, FOURTHIRDS,
};

/// The registry row of `pair_style granular` (moved from `registry::ENTRIES`).
pub(crate) const REGISTRY: &[crate::registry::Entry] = &[crate::registry::e(
    "granular",
    crate::registry::Kind::PairStyle,
    crate::registry::Support::Full,
    "hooke hertz hertz/material dmt jkr; velocity mass_velocity viscoelastic tsuji; all tangential, rolling sds, twisting marshall/sds, limit_damping; unset i,j pairs refused (2021 mixing bug)",
)];

/// The constructor row of `pair_style granular` (joined in [`super::STYLES`]).
pub(crate) const STYLES: &[(&str, super::PairNew)] = &[("granular", style::new_style)];

/// History layout derived at init (LAMMPS `init_style`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HistoryLayout {
    pub size: usize,
    pub roll_index: usize,
    pub twist_index: usize,
    /// Any rescale variant: slot 3 (the stored contact radius) keeps its sign on transfer.
    pub rescale: bool,
    /// JKR: history kept for every neighbour, not only those touching at build time.
    pub beyond_contact: bool,
}

#[derive(Clone, Debug)]
pub struct PairGranular {
    pub ntypes: usize,
    /// (ntypes+1)² entries, index i*(ntypes+1)+j, both triangles filled.
    pub coeffs: Vec<Option<PairCoeff>>,
    pub cutoff_global: f64,
    pub tangential_history: bool,
    pub roll_history: bool,
    pub twist_history: bool,
    pub beyond_contact: bool,
    pub layout: HistoryLayout,
    /// The LAMMPS release whose semantics the law follows (`-lammps`).
    pub sem: &'static Semantics,
}

/// Per-compute inputs that are not particle data.
pub struct ComputeCtx {
    pub dt: f64,
    pub history_update: bool,
    pub newton_pair: bool,
    pub freeze_group_bit: u32,
}

impl PairGranular {
    /// `pair_style granular [cutoff]`.
    pub fn new(cmd: &Command, ntypes: usize) -> Result<Self, Diagnostic> {
        let mut p = PairGranular {
            ntypes,
            coeffs: vec![None; (ntypes + 1) * (ntypes + 1)],
            cutoff_global: -1.0,
            tangential_history: false,
            roll_history: false,
            twist_history: false,
            beyond_contact: false,
            layout: HistoryLayout::default(),
            sem: &Semantics::LAMMPS_2021,
        };
        p.settings(cmd)?;
        Ok(p)
    }

    /// Re-issued `pair_style granular`: LAMMPS keeps the coefficients but resets the
    /// global history flags (they are set again only by later `pair_coeff` commands).
    pub fn settings(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let rest = &cmd.args[1..];
        if rest.len() > 1 {
            return Err(Diagnostic::error_at(
                rest[1].span,
                "Illegal pair_style granular command: expected at most one argument (the cutoff)",
            ));
        }
        self.cutoff_global = match rest.first() {
            Some(w) => args::float(w, "the pair_style granular cutoff")?,
            None => -1.0,
        };
        self.tangential_history = false;
        self.roll_history = false;
        self.twist_history = false;
        Ok(())
    }

    /// This pair style under a release's semantics (set before any `pair_coeff`).
    pub fn under(mut self, sem: &'static Semantics) -> Self {
        self.sem = sem;
        self
    }

    /// The law as this pair style's compute runs it.
    #[inline(always)]
    fn variant(&self) -> Variant {
        Variant::PAIR.under(self.sem)
    }

    pub fn coeff_at(&self, i: usize, j: usize) -> Option<&PairCoeff> {
        self.coeffs.get(i * (self.ntypes + 1) + j)?.as_ref()
    }

    /// `pair_coeff I J <model blocks>`.
    pub fn coeff(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let a = &cmd.args;
        if a.len() < 2 {
            return Err(args::missing(cmd, "type ranges I J"));
        }
        let (ilo, ihi) = args::type_range(&a[0], self.ntypes)?;
        let (jlo, jhi) = args::type_range(&a[1], self.ntypes)?;
        let mut b = ModelBlocks::new(cmd, a, Dialect::PairCoeff);
        let read = read_blocks(&mut b, a);
        // LAMMPS sets these while it reads, so they stand even if a later word fails
        self.beyond_contact |= b.beyond_contact;
        self.tangential_history |= b.tangential_history;
        self.roll_history |= b.roll_history;
        self.twist_history |= b.twist_history;
        read?;
        let c = b.finish_pair(self.sem)?;
        self.set_coeffs(a, c, (ilo, ihi), (jlo, jhi))
    }

    /// Store `c` for every pair I ≤ J of the ranges (both triangles).
    fn set_coeffs(
        &mut self,
        a: &[Word],
        c: PairCoeff,
        (ilo, ihi): (usize, usize),
        (jlo, jhi): (usize, usize),
    ) -> Result<(), Diagnostic> {
        let n1 = self.ntypes + 1;
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.coeffs[i * n1 + j] = Some(c);
                self.coeffs[j * n1 + i] = Some(c);
                count += 1;
            }
        }
        if count == 0 {
            return Err(Diagnostic::error_at(
                a[1].span,
                "Incorrect args for pair coefficients: the type ranges select no pair with I <= J",
            ));
        }
        Ok(())
    }

    /// LAMMPS `init_style` + `init_one` for every pair: checks that every pair is set,
    /// derives the history layout, and returns the largest pair cutoff (cutforce) and the
    /// per-pair cutoffs (cutsq as LAMMPS stores them).
    /// `maxrad_dynamic` / `maxrad_frozen` are indexed by type (index 0 unused).
    pub fn init(
        &mut self,
        maxrad_dynamic: &[f64],
        maxrad_frozen: &[f64],
    ) -> Result<Vec<f64>, Diagnostic> {
        self.init_pairs(maxrad_dynamic, maxrad_frozen, None)
    }

    /// [`PairGranular::init`]; as a hybrid sub-style, `used` names the pairs it must
    /// have (the others are neither checked nor given a cutoff).
    pub fn init_pairs(
        &mut self,
        maxrad_dynamic: &[f64],
        maxrad_frozen: &[f64],
        used: Option<&[bool]>,
    ) -> Result<Vec<f64>, Diagnostic> {
        let n = self.ntypes;
        let n1 = n + 1;
        let wanted = |k: usize| used.is_none_or(|u| u.get(k).copied().unwrap_or(false));
        for i in 1..=n {
            for j in i..=n {
                if wanted(i * n1 + j) && self.coeffs[i * n1 + j].is_none() {
                    return Err(Diagnostic::error(format!(
                        "pair granular: no pair_coeff was given for types {i} {j}"
                    ))
                    .with_help(format!(
                        "LAMMPS 29Sep2021 'mixes' unset granular pairs incorrectly (it keeps the \
                         model choice of a zeroed allocation: hooke + velocity damping + \
                         linear_nohistory); give an explicit `pair_coeff {i} {j} ...` (or \
                         `pair_coeff * * ...`) for every pair of types"
                    )));
                }
            }
        }
        // A re-issued `pair_style granular` clears the history flags but keeps the
        // coefficients; LAMMPS then indexes rolling/twisting history it never allocated.
        let needs = |f: &dyn Fn(&PairCoeff) -> bool| {
            (1..=n).any(|i| (i..=n).any(|j| self.coeffs[i * n1 + j].as_ref().is_some_and(f)))
        };
        if (!self.roll_history && needs(&|c| c.roll != Roll::None))
            || (!self.twist_history && needs(&|c| c.twist != Twist::None))
        {
            return Err(Diagnostic::error(
                "pair_style granular was given again after pair_coeff commands with rolling or twisting",
            )
            .with_help("repeat the pair_coeff commands after the last pair_style granular"));
        }
        let th = self.tangential_history as usize;
        let rh = self.roll_history as usize;
        let twh = self.twist_history as usize;
        let mut layout = HistoryLayout {
            size: 3 * th + 3 * rh + twh,
            roll_index: 0,
            twist_index: 0,
            rescale: false,
            beyond_contact: self.beyond_contact,
        };
        if rh == 1 {
            layout.roll_index = if th == 1 { 3 } else { 0 };
        }
        if twh == 1 {
            layout.twist_index = 3 * th + 3 * rh;
        }
        let any_rescale = (1..=n).any(|i| {
            (i..=n).any(|j| {
                self.coeffs[i * n1 + j]
                    .map(|c| c.tangential.rescale())
                    .unwrap_or(false)
            })
        });
        if any_rescale {
            layout.size += 1;
            layout.roll_index += 1;
            layout.twist_index += 1;
            layout.rescale = true;
        }
        self.layout = layout;

        let mut cutsq = vec![0.0; n1 * n1];
        for i in 1..=n {
            for j in i..=n {
                let Some(c) = self.coeffs[i * n1 + j].filter(|_| wanted(i * n1 + j)) else {
                    continue;
                };
                let cut = self.init_one(&c, i, j, maxrad_dynamic, maxrad_frozen);
                cutsq[i * n1 + j] = cut * cut;
                cutsq[j * n1 + i] = cut * cut;
            }
        }
        Ok(cutsq)
    }

    fn pulloff_distance(&self, c: &PairCoeff, radi: f64, radj: f64) -> f64 {
        let reff = radi * radj / (radi + radj);
        if self.sem.jkr_form == JkrForm::Lammps2025 {
            return Variant::pulloff_2025(c, reff);
        }
        if reff <= 0.0 {
            return 0.0;
        }
        let coh = c.cohesion;
        let e = c.kn * THREEQUARTERS;
        let a = cbrt(9.0 * PI * coh * reff * reff / (4.0 * e));
        a * a / reff - 2.0 * (PI * coh * a / e).sqrt()
    }

    fn init_one(&self, c: &PairCoeff, i: usize, j: usize, dyn_: &[f64], frz: &[f64]) -> f64 {
        let g = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(0.0);
        let (di, dj, fi, fj) = (g(dyn_, i), g(dyn_, j), g(frz, i), g(frz, j));
        let jkr = c.normal == Normal::Jkr;
        if c.cutoff < 0.0 && self.cutoff_global < 0.0 {
            if (di > 0.0 && (dj > 0.0 || fj > 0.0)) || (fi > 0.0 && dj > 0.0) {
                let mut cutoff = di + dj;
                let mut pulloff = 0.0;
                if jkr {
                    pulloff = self.pulloff_distance(c, di, dj);
                    cutoff += pulloff;
                }
                if jkr {
                    pulloff = self.pulloff_distance(c, fi, dj);
                }
                cutoff = cutoff.max(fi + dj + pulloff);
                if jkr {
                    pulloff = self.pulloff_distance(c, di, fj);
                }
                cutoff.max(di + fj + pulloff)
            } else {
                let mut cutmax: f64 = 0.0;
                for k in 1..=self.ntypes {
                    cutmax = cutmax.max(2.0 * g(dyn_, k));
                    cutmax = cutmax.max(2.0 * g(frz, k));
                }
                cutmax
            }
        } else if c.cutoff > 0.0 {
            c.cutoff
        } else if self.cutoff_global > 0.0 {
            self.cutoff_global
        } else {
            0.0
        }
    }

    /// One force evaluation over the half neighbour list (LAMMPS `PairGranular::compute`).
    pub fn compute(
        &self,
        p: &Particles,
        list: &NeighList,
        hist: &mut [f64],
        touch: &mut [bool],
        ctx: &ComputeCtx,
        acc: &mut ForceAccum,
    ) {
        let n1 = self.ntypes + 1;
        let dnum = self.layout.size;
        let use_history = dnum > 0 || self.beyond_contact;
        let nlocal = p.nlocal;
        let step = Step {
            dt: ctx.dt,
            update: ctx.history_update,
            probe: false,
        };
        let slots = self.slots();
        let variant = self.variant();
        // LAMMPS declares the surface energy `coh` once per compute() and assigns it only
        // for JKR pairs, yet DMT's F_ncrit reads it: Debian's binary behaves as if it
        // starts at 0 and carries the last JKR value (verified: pure DMT runs match lmp
        // bit for bit with F_ncrit = |F_ne|).
        let mut coh = 0.0;
        for i in 0..nlocal {
            let xi = p.x[i];
            let itype = p.type_[i];
            let radi = p.radius[i];
            let (s0, s1) = (list.first[i], list.first[i + 1]);
            for slot in s0..s1 {
                let j = list.j[slot] as usize;
                let delx = xi[0] - p.x[j][0];
                let dely = xi[1] - p.x[j][1];
                let delz = xi[2] - p.x[j][2];
                let jtype = p.type_[j];
                let rsq = delx * delx + dely * dely + delz * delz;
                let radj = p.radius[j];
                let radsum = radi + radj;
                let Some(c) = self.coeffs.get(itype * n1 + jtype).and_then(|c| c.as_ref()) else {
                    continue;
                };
                let reff = radi * radj / radsum;
                let h0 = slot * dnum;
                let touchflag = if c.normal == Normal::Jkr && touch[slot] {
                    coh = c.cohesion;
                    let dist_pulloff = variant.jkr_reach(c, radsum, reff);
                    rsq < dist_pulloff * dist_pulloff
                } else {
                    rsq < radsum * radsum
                };
                if !touchflag {
                    if use_history {
                        touch[slot] = false;
                        for h in &mut hist[h0..h0 + dnum] {
                            *h = 0.0;
                        }
                    }
                    continue;
                }
                if use_history || c.normal == Normal::Jkr {
                    touch[slot] = true;
                }
                let b = Bodies {
                    del: [delx, dely, delz],
                    rsq,
                    radi,
                    radj,
                    vi: p.v[i],
                    vj: p.v[j],
                    wi: p.omega[i],
                    wj: p.omega[j],
                    meff: effective_mass(
                        p.rmass[i],
                        p.rmass[j],
                        p.mask[i] & ctx.freeze_group_bit != 0,
                        p.mask[j] & ctx.freeze_group_bit != 0,
                    ),
                };
                let k = pair_kinematics(&b, c, reff);
                let h = &mut hist[h0..h0 + dnum];
                let out = law::contact(
                    &variant,
                    c,
                    self.tangential_history,
                    slots,
                    &k,
                    h,
                    &mut coh,
                    step,
                );
                if self.sem.torque_accumulation == TorqueAccumulation::PerContactRollFirst {
                    accumulate_per_contact(acc, c, &k, &out, (i, j), (radi, radj), nlocal, ctx);
                } else {
                    Self::accumulate(acc, c, &k, &out, i, j, radi, radj, nlocal, ctx.newton_pair);
                }
                acc.tally(
                    i,
                    j,
                    nlocal,
                    ctx.newton_pair,
                    out.force(k.n),
                    [delx, dely, delz],
                );
            }
        }
    }

    /// Where this pair style's history keeps each sub-model (tangential first).
    #[inline(always)]
    fn slots(&self) -> Slots {
        Slots {
            tangential: 0,
            roll: self.layout.roll_index,
            twist: self.layout.twist_index,
        }
    }

    /// The forces and torques of one contact added to i and (newton or local) j, in
    /// LAMMPS's order.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn accumulate(
        acc: &mut ForceAccum,
        c: &PairCoeff,
        k: &Kinematics,
        out: &Outcome,
        i: usize,
        j: usize,
        radi: f64,
        radj: f64,
        nlocal: usize,
        newton_pair: bool,
    ) {
        let n = k.n;
        let [fx, fy, fz] = out.force(n);
        acc.f[i][0] += fx;
        acc.f[i][1] += fy;
        acc.f[i][2] += fz;
        let [tor1, tor2, tor3] = out.tangential_torque(n);
        let dist_i = Variant::PAIR.arm(radi, k.delta);
        acc.torque[i][0] -= dist_i * tor1;
        acc.torque[i][1] -= dist_i * tor2;
        acc.torque[i][2] -= dist_i * tor3;
        let [tw1, tw2, tw3] = out.twist_torque(n);
        if c.twist != Twist::None {
            acc.torque[i][0] += tw1;
            acc.torque[i][1] += tw2;
            acc.torque[i][2] += tw3;
        }
        let [mut rl1, mut rl2, mut rl3] = [0.0; 3];
        if c.roll != Roll::None {
            [rl1, rl2, rl3] = out.roll_torque(n, k.reff);
            acc.torque[i][0] += rl1;
            acc.torque[i][1] += rl2;
            acc.torque[i][2] += rl3;
        }
        if newton_pair || j < nlocal {
            acc.f[j][0] -= fx;
            acc.f[j][1] -= fy;
            acc.f[j][2] -= fz;
            let dist_j = Variant::PAIR.arm(radj, k.delta);
            acc.torque[j][0] -= dist_j * tor1;
            acc.torque[j][1] -= dist_j * tor2;
            acc.torque[j][2] -= dist_j * tor3;
            if c.twist != Twist::None {
                acc.torque[j][0] -= tw1;
                acc.torque[j][1] -= tw2;
                acc.torque[j][2] -= tw3;
            }
            if c.roll != Roll::None {
                acc.torque[j][0] -= rl1;
                acc.torque[j][1] -= rl2;
                acc.torque[j][2] -= rl3;
            }
        }
    }
}

/// The keyword loop of pair granular's `pair_coeff I J ...` (words from 2 on).
fn read_blocks(b: &mut ModelBlocks, a: &[Word]) -> Result<(), Diagnostic> {
    let mut k = 2;
    while k < a.len() {
        let w = &a[k];
        k = match w.text.as_str() {
            "hooke" | "hertz" | "hertz/material" | "dmt" | "jkr" => b.normal(k)?,
            "damping" => b.damping(k)?,
            "tangential" => b.tangential(k)?,
            "rolling" => b.rolling(k)?,
            "twisting" => b.twisting(k)?,
            "cutoff" => {
                b.need(k, 1, "cutoff")?;
                b.cutoff_one = args::float(&a[k + 1], "the pair cutoff")?;
                k + 2
            }
            "limit_damping" => {
                b.ld_flag = true;
                b.ld_word = Some(k);
                k + 1
            }
            _ => {
                return Err(args::unknown(
                    w,
                    "pair_coeff",
                    &[
                        "hooke",
                        "hertz",
                        "hertz/material",
                        "dmt",
                        "jkr",
                        "damping",
                        "tangential",
                        "rolling",
                        "twisting",
                        "cutoff",
                        "limit_damping",
                    ],
                ))
            }
        };
    }
    Ok(())
}

/// The two bodies of a pair contact as the law needs them.
#[derive(Clone, Copy)]
struct Bodies {
    del: [f64; 3],
    rsq: f64,
    radi: f64,
    radj: f64,
    vi: [f64; 3],
    vj: [f64; 3],
    wi: [f64; 3],
    wj: [f64; 3],
    meff: f64,
}

/// `m_i m_j / (m_i + m_j)`, or the other mass when one body is frozen.
#[inline(always)]
fn effective_mass(mi: f64, mj: f64, frozen_i: bool, frozen_j: bool) -> f64 {
    let mut meff = mi * mj / (mi + mj);
    if frozen_i {
        meff = mj;
    }
    if frozen_j {
        meff = mi;
    }
    meff
}

/// Normal, relative velocities and overlap of a touching pair.
#[inline(always)]
fn pair_kinematics(b: &Bodies, c: &PairCoeff, reff: f64) -> Kinematics {
    let r = b.rsq.sqrt();
    let rinv = 1.0 / r;
    let n = [b.del[0] * rinv, b.del[1] * rinv, b.del[2] * rinv];
    let vr = [b.vi[0] - b.vj[0], b.vi[1] - b.vj[1], b.vi[2] - b.vj[2]];
    let wr = [
        b.radi * b.wi[0] + b.radj * b.wj[0],
        b.radi * b.wi[1] + b.radj * b.wj[1],
        b.radi * b.wi[2] + b.radj * b.wj[2],
    ];
    let (vnnr, vtr, vrel) = law::relative_velocity(n, vr, wr);
    let relrot = if c.roll != Roll::None || c.twist != Twist::None {
        [b.wi[0] - b.wj[0], b.wi[1] - b.wj[1], b.wi[2] - b.wj[2]]
    } else {
        [0.0; 3]
    };
    Kinematics {
        n,
        rinv,
        delta: b.radi + b.radj - r,
        reff,
        meff: b.meff,
        vnnr,
        vtr,
        vrel,
        relrot,
    }
}

/// One row of `compute pair/local` for pair granular (`PairGranular::single`).
#[derive(Clone, Debug, PartialEq)]
pub struct PairSingle {
    /// F_ntot / r (LAMMPS `fforce`).
    pub fforce: f64,
    /// svector: fs1 fs2 fs3 |fs| fr1 fr2 fr3 |fr| twist-torque delx dely delz.
    pub svector: [f64; 12],
}

impl PairGranular {
    /// `PairGranular::single` for the pair (i, j): no history update; `hist` is the
    /// pair's history slot and `touched` its touch flag (from the last force
    /// computation). The particle data are what `compute pair/local` sees.
    #[allow(clippy::too_many_arguments)]
    pub fn single(
        &self,
        xi: [f64; 3],
        xj: [f64; 3],
        vi: [f64; 3],
        vj: [f64; 3],
        wi: [f64; 3],
        wj: [f64; 3],
        radi: f64,
        radj: f64,
        mi: f64,
        mj: f64,
        itype: usize,
        jtype: usize,
        frozen_i: bool,
        frozen_j: bool,
        hist: &[f64],
        touched: bool,
    ) -> PairSingle {
        let zero = PairSingle {
            fforce: 0.0,
            svector: [0.0; 12],
        };
        let Some(c) = self.coeff_at(itype, jtype) else {
            return zero;
        };
        let delx = xi[0] - xj[0];
        let dely = xi[1] - xj[1];
        let delz = xi[2] - xj[2];
        let rsq = delx * delx + dely * dely + delz * delz;
        let radsum = radi + radj;
        let reff = if radsum > 0.0 {
            radi * radj / radsum
        } else {
            0.0
        };
        let mut coh = 0.0;
        let touch = if self.sem.pair_single == SingleForm::SameLaw {
            // 2025: the force loop's own contact test, with the pair's touch flag (a JKR
            // contact that touched holds to its pull-off reach)
            if c.normal == Normal::Jkr {
                coh = c.cohesion;
            }
            if c.normal == Normal::Jkr && touched {
                let dist_pulloff = self.variant().jkr_reach(c, radsum, reff);
                rsq < dist_pulloff * dist_pulloff
            } else {
                rsq < radsum * radsum
            }
        } else if c.normal == Normal::Jkr {
            coh = c.cohesion;
            // LAMMPS adds the pull-off distance here (the force loop subtracts it).
            let dist_pulloff = Variant::PAIR_SINGLE.jkr_reach(c, radsum, reff);
            rsq <= dist_pulloff * dist_pulloff
        } else {
            rsq <= radsum * radsum
        };
        if !touch {
            return zero;
        }
        let b = Bodies {
            del: [delx, dely, delz],
            rsq,
            radi,
            radj,
            vi,
            vj,
            wi,
            wj,
            meff: effective_mass(mi, mj, frozen_i, frozen_j),
        };
        let k = pair_kinematics(&b, c, reff);
        // single() reads the history only; slots past its end read 0.
        let mut h = [0.0; 16];
        let nh = hist.len().min(h.len());
        h[..nh].copy_from_slice(&hist[..nh]);
        // 2025's single() runs the force law itself (no history update, on this copy).
        let step = Step {
            dt: 0.0,
            update: false,
            probe: self.sem.pair_single == SingleForm::OwnCopy,
        };
        let out = law::contact(
            &Variant::PAIR_SINGLE.under(self.sem),
            c,
            self.tangential_history,
            self.slots(),
            &k,
            &mut h,
            &mut coh,
            step,
        );
        PairSingle {
            fforce: out.fntot * k.rinv,
            svector: [
                out.fs[0], out.fs[1], out.fs[2], out.fs_mag, out.fr[0], out.fr[1], out.fr[2],
                out.fr_mag, out.twist, delx, dely, delz,
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tsuji_matches_reference_values() {
        // Exact doubles of LAMMPS's evaluation order (the two-disc tsuji run against lmp
        // is bit-identical with this function). The reference notes print α(0.8) as
        // ...0053, which is not what this order of operations gives.
        assert_eq!(tsuji_alpha(0.8), 0.11270417920000253);
        assert_eq!(tsuji_alpha(0.5), 0.3407406250000001);
        assert!((tsuji_alpha(0.9) - 0.0529).abs() < 1e-4);
    }

    #[test]
    fn material_stiffness_values() {
        let es = mix_stiffness_e(1e7, 1e7, 0.3, 0.3);
        assert!((es - 5.4945e6).abs() / 5.4945e6 < 1e-4);
        let g = mix_stiffness_g(1e7, 1e7, 0.3, 0.3);
        assert!((8.0 * g - 9.04977e6).abs() / 9.04977e6 < 1e-5);
    }
}
