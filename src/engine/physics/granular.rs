//! `pair_style granular` with LAMMPS 29 Sep 2021 semantics: coefficient parsing (`coeff`),
//! per-pair cutoffs (`init_one`) and the per-contact force law (`compute`).
//!
//! The arithmetic in [`PairGranular::compute`] follows LAMMPS's evaluation order operation
//! by operation, because the goal is bit-identical trajectories; do not "simplify" it.

use super::args;
use super::libm::cbrt;
use super::neighbor::{ForceAccum, NeighList, Particles};
use crate::command::Command;
use crate::diag::Diagnostic;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Normal {
    Hooke,
    Hertz,
    HertzMaterial,
    Dmt,
    Jkr,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Damping {
    Velocity,
    MassVelocity,
    Viscoelastic,
    Tsuji,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tangential {
    LinearNoHistory,
    LinearHistory,
    Mindlin,
    MindlinRescale,
    MindlinForce,
    MindlinRescaleForce,
}

impl Tangential {
    /// The history holds a displacement (as opposed to a force).
    fn displacement(self) -> bool {
        matches!(
            self,
            Tangential::LinearHistory | Tangential::Mindlin | Tangential::MindlinRescale
        )
    }
    fn force_variant(self) -> bool {
        matches!(
            self,
            Tangential::MindlinForce | Tangential::MindlinRescaleForce
        )
    }
    fn rescale(self) -> bool {
        matches!(
            self,
            Tangential::MindlinRescale | Tangential::MindlinRescaleForce
        )
    }
    fn mindlin(self) -> bool {
        matches!(
            self,
            Tangential::Mindlin
                | Tangential::MindlinRescale
                | Tangential::MindlinForce
                | Tangential::MindlinRescaleForce
        )
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Roll {
    None,
    Sds,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Twist {
    None,
    Marshall,
    Sds,
}

/// Coefficients of one type pair, as LAMMPS stores them after `pair_coeff`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairCoeff {
    pub normal: Normal,
    pub damping: Damping,
    pub tangential: Tangential,
    pub roll: Roll,
    pub twist: Twist,
    pub limit_damping: bool,
    /// `normal_coeffs[0]`: kn (hooke, hertz) or 4/3·E* (material models).
    pub kn: f64,
    /// `normal_coeffs[1]`: damping coefficient (tsuji: already converted from e).
    pub damp: f64,
    /// `normal_coeffs[3]`: surface energy (dmt, jkr).
    pub cohesion: f64,
    pub emod: f64,
    pub poiss: f64,
    /// tangential_coeffs: kt (Mindlin NULL: 8·G*), x_γt, μ.
    pub kt: f64,
    pub xgammat: f64,
    pub mu: f64,
    pub roll_coeffs: [f64; 3],
    pub twist_coeffs: [f64; 3],
    /// Per-pair `cutoff` keyword, or -1.
    pub cutoff: f64,
}

const PI: f64 = std::f64::consts::PI;
const TWO_PI: f64 = std::f64::consts::TAU;
const PI27SQ: f64 = 266.479_318_829_412_65;
const THREEROOT3: f64 = 5.196_152_422_706_632;
const SIXROOT6: f64 = 14.696_938_456_699_067;
const INVROOT6: f64 = 0.408_248_290_463_863_1;
pub(super) const FOURTHIRDS: f64 = 4.0 / 3.0;
const THREEQUARTERS: f64 = 0.75;
const TWOTHIRDS: f64 = 2.0 / 3.0;
const EPSILON: f64 = 1e-10;

/// LAMMPS `MathSpecial::powint`: binary exponentiation.
fn powint(x: f64, n: u32) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let mut nn = n;
    let mut ww = x;
    let mut yy = 1.0;
    while nn != 0 {
        if nn & 1 != 0 {
            yy *= ww;
        }
        nn >>= 1;
        ww *= ww;
    }
    yy
}

/// The 2021 Tsuji conversion of a restitution coefficient into the damping prefactor α,
/// in LAMMPS's evaluation order.
pub fn tsuji_alpha(cor: f64) -> f64 {
    1.2728 - 4.2783 * cor + 11.087 * (cor * cor) - 22.348 * (cor * cor * cor)
        + 27.467 * powint(cor, 4)
        - 18.022 * powint(cor, 5)
        + 4.8218 * powint(cor, 6)
}

pub(super) fn mix_stiffness_e(eii: f64, ejj: f64, pii: f64, pjj: f64) -> f64 {
    1.0 / ((1.0 - pii * pii) / eii + (1.0 - pjj * pjj) / ejj)
}

pub(super) fn mix_stiffness_g(eii: f64, ejj: f64, pii: f64, pjj: f64) -> f64 {
    1.0 / ((2.0 * (2.0 - pii) * (1.0 + pii) / eii) + (2.0 * (2.0 - pjj) * (1.0 + pjj) / ejj))
}

/// `0 > x ? 0 : x` (C's MAX(0, x), which passes NaN through).
fn max0(x: f64) -> f64 {
    if 0.0 > x {
        0.0
    } else {
        x
    }
}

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
        let mut normal: Option<Normal> = None;
        let mut normal_word = None;
        let mut nc = [0.0f64; 4];
        let mut damping = Damping::Viscoelastic;
        let mut tangential: Option<Tangential> = None;
        let mut kt_null = false;
        let mut kt_word = None;
        let mut tc = [0.0f64; 3];
        let mut roll = Roll::None;
        let mut rc = [0.0f64; 3];
        let mut twist = Twist::None;
        let mut twc = [0.0f64; 3];
        let mut cutoff_one = -1.0;
        let mut ld_flag = false;
        let mut ld_word = None;
        let mut k = 2;
        let need = |k: usize, n: usize, what: &str| -> Result<(), Diagnostic> {
            if k + n >= a.len() {
                Err(Diagnostic::error_at(
                    a[k].span,
                    format!(
                        "Illegal pair_coeff command: not enough parameters for {what} (needs {n})"
                    ),
                ))
            } else {
                Ok(())
            }
        };
        while k < a.len() {
            let w = &a[k];
            match w.text.as_str() {
                "hooke" | "hertz" => {
                    need(k, 2, &w.text)?;
                    normal = Some(if w.text == "hooke" {
                        Normal::Hooke
                    } else {
                        Normal::Hertz
                    });
                    normal_word = Some(k);
                    nc[0] = args::float(&a[k + 1], "kn")?;
                    nc[1] = args::float(&a[k + 2], "the normal damping")?;
                    k += 3;
                }
                "hertz/material" => {
                    need(k, 3, "hertz/material")?;
                    normal = Some(Normal::HertzMaterial);
                    normal_word = Some(k);
                    nc[0] = args::float(&a[k + 1], "Young's modulus E")?;
                    nc[1] = args::float(&a[k + 2], "the normal damping")?;
                    nc[2] = args::float(&a[k + 3], "Poisson's ratio")?;
                    k += 4;
                }
                "dmt" | "jkr" => {
                    need(k, 4, &w.text)?;
                    let jkr = w.text == "jkr";
                    normal = Some(if jkr { Normal::Jkr } else { Normal::Dmt });
                    if jkr {
                        self.beyond_contact = true;
                    }
                    normal_word = Some(k);
                    nc[0] = args::float(&a[k + 1], "Young's modulus E")?;
                    nc[1] = args::float(&a[k + 2], "the normal damping")?;
                    nc[2] = args::float(&a[k + 3], "Poisson's ratio")?;
                    nc[3] = args::float(&a[k + 4], "the surface energy")?;
                    k += 5;
                }
                "damping" => {
                    need(k, 1, "damping")?;
                    let m = &a[k + 1];
                    damping = match m.text.as_str() {
                        "velocity" => Damping::Velocity,
                        "mass_velocity" => Damping::MassVelocity,
                        "viscoelastic" => Damping::Viscoelastic,
                        "tsuji" => Damping::Tsuji,
                        _ => {
                            return Err(args::unknown(
                                m,
                                "pair_coeff (damping model)",
                                &["velocity", "mass_velocity", "viscoelastic", "tsuji"],
                            ))
                        }
                    };
                    k += 2;
                }
                "tangential" => {
                    need(k, 1, "tangential")?;
                    let m = &a[k + 1];
                    let model = match m.text.as_str() {
                        "linear_nohistory" => Tangential::LinearNoHistory,
                        "linear_history" => Tangential::LinearHistory,
                        "mindlin" => Tangential::Mindlin,
                        "mindlin_rescale" => Tangential::MindlinRescale,
                        "mindlin/force" => Tangential::MindlinForce,
                        "mindlin_rescale/force" => Tangential::MindlinRescaleForce,
                        _ => {
                            return Err(args::unknown(
                                m,
                                "pair_coeff (tangential model)",
                                &[
                                    "linear_nohistory",
                                    "linear_history",
                                    "mindlin",
                                    "mindlin_rescale",
                                    "mindlin/force",
                                    "mindlin_rescale/force",
                                ],
                            ))
                        }
                    };
                    tangential = Some(model);
                    if model == Tangential::LinearNoHistory {
                        need(k, 3, "tangential linear_nohistory")?;
                        tc[0] = 0.0;
                        tc[1] = args::float(&a[k + 2], "the tangential damping ratio x_gammat")?;
                        tc[2] = args::float(&a[k + 3], "the friction coefficient")?;
                        k += 4;
                    } else {
                        need(k, 4, &format!("tangential {}", m.text))?;
                        self.tangential_history = true;
                        kt_null = false;
                        if model.mindlin() && a[k + 2].text == "NULL" {
                            kt_null = true;
                            kt_word = Some(k + 2);
                            tc[0] = -1.0;
                        } else {
                            tc[0] = args::float(&a[k + 2], "the tangential stiffness kt")?;
                        }
                        tc[1] = args::float(&a[k + 3], "the tangential damping ratio x_gammat")?;
                        tc[2] = args::float(&a[k + 4], "the friction coefficient")?;
                        k += 5;
                    }
                }
                "rolling" => {
                    need(k, 1, "rolling")?;
                    let m = &a[k + 1];
                    match m.text.as_str() {
                        "none" => {
                            roll = Roll::None;
                            k += 2;
                        }
                        "sds" => {
                            need(k, 4, "rolling sds")?;
                            roll = Roll::Sds;
                            self.roll_history = true;
                            rc[0] = args::float(&a[k + 2], "the rolling stiffness")?;
                            rc[1] = args::float(&a[k + 3], "the rolling damping")?;
                            rc[2] = args::float(&a[k + 4], "the rolling friction")?;
                            k += 5;
                        }
                        _ => {
                            return Err(args::unknown(
                                m,
                                "pair_coeff (rolling model)",
                                &["none", "sds"],
                            ))
                        }
                    }
                }
                "twisting" => {
                    need(k, 1, "twisting")?;
                    let m = &a[k + 1];
                    match m.text.as_str() {
                        "none" => {
                            twist = Twist::None;
                            k += 2;
                        }
                        "marshall" => {
                            twist = Twist::Marshall;
                            self.twist_history = true;
                            k += 2;
                        }
                        "sds" => {
                            need(k, 4, "twisting sds")?;
                            twist = Twist::Sds;
                            self.twist_history = true;
                            twc[0] = args::float(&a[k + 2], "the twisting stiffness")?;
                            twc[1] = args::float(&a[k + 3], "the twisting damping")?;
                            twc[2] = args::float(&a[k + 4], "the twisting friction")?;
                            k += 5;
                        }
                        _ => {
                            return Err(args::unknown(
                                m,
                                "pair_coeff (twisting model)",
                                &["none", "marshall", "sds"],
                            ))
                        }
                    }
                }
                "cutoff" => {
                    need(k, 1, "cutoff")?;
                    cutoff_one = args::float(&a[k + 1], "the pair cutoff")?;
                    k += 2;
                }
                "limit_damping" => {
                    ld_flag = true;
                    ld_word = Some(k);
                    k += 1;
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
            }
        }
        let (Some(normal), Some(tangential)) = (normal, tangential) else {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Illegal pair_coeff command, must specify normal or tangential contact model",
            )
            .with_help("pair granular needs a normal model (hooke, hertz, hertz/material, dmt, jkr) and `tangential <model> ...`"));
        };
        let material = !matches!(normal, Normal::Hooke | Normal::Hertz);
        if kt_null && !material {
            let span = kt_word.map(|k| a[k].span).unwrap_or(cmd.name.span);
            return Err(Diagnostic::error_at(
                span,
                "NULL setting for Mindlin tangential stiffness requires a normal contact model that specifies material properties",
            )
            .with_help("use hertz/material, dmt or jkr, or give kt explicitly"));
        }
        if ld_flag && matches!(normal, Normal::Jkr | Normal::Dmt) {
            let span = ld_word.map(|k| a[k].span).unwrap_or(cmd.name.span);
            let which = if normal == Normal::Jkr { "JKR" } else { "DMT" };
            return Err(Diagnostic::error_at(
                span,
                format!("Illegal pair_coeff command, Cannot limit damping with {which} model"),
            ));
        }
        let _ = normal_word;
        let damp = if damping == Damping::Tsuji {
            tsuji_alpha(nc[1])
        } else {
            nc[1]
        };
        let (kn, emod, poiss) = if material {
            (
                FOURTHIRDS * mix_stiffness_e(nc[0], nc[0], nc[2], nc[2]),
                nc[0],
                nc[2],
            )
        } else {
            (nc[0], 0.0, 0.0)
        };
        let kt = if kt_null {
            8.0 * mix_stiffness_g(emod, emod, poiss, poiss)
        } else {
            tc[0]
        };
        let c = PairCoeff {
            normal,
            damping,
            tangential,
            roll,
            twist,
            limit_damping: ld_flag,
            kn,
            damp,
            cohesion: if matches!(normal, Normal::Jkr | Normal::Dmt) {
                nc[3]
            } else {
                0.0
            },
            emod,
            poiss,
            kt,
            xgammat: tc[1],
            mu: tc[2],
            roll_coeffs: rc,
            twist_coeffs: twc,
            cutoff: cutoff_one,
        };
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
        let n = self.ntypes;
        let n1 = n + 1;
        for i in 1..=n {
            for j in i..=n {
                if self.coeffs[i * n1 + j].is_none() {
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
                let Some(c) = self.coeffs[i * n1 + j] else {
                    continue;
                };
                let cut = self.init_one(&c, i, j, maxrad_dynamic, maxrad_frozen);
                cutsq[i * n1 + j] = cut * cut;
                cutsq[j * n1 + i] = cut * cut;
            }
        }
        Ok(cutsq)
    }

    fn pulloff_distance(c: &PairCoeff, radi: f64, radj: f64) -> f64 {
        let reff = radi * radj / (radi + radj);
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
                    pulloff = Self::pulloff_distance(c, di, dj);
                    cutoff += pulloff;
                }
                if jkr {
                    pulloff = Self::pulloff_distance(c, fi, dj);
                }
                cutoff = cutoff.max(fi + dj + pulloff);
                if jkr {
                    pulloff = Self::pulloff_distance(c, di, fj);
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
        let dt = ctx.dt;
        let historyupdate = ctx.history_update;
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
                let mut e = c.kn;
                let reff = radi * radj / radsum;
                let h0 = slot * dnum;
                let touchflag = if c.normal == Normal::Jkr {
                    e *= THREEQUARTERS;
                    if touch[slot] {
                        let r2 = reff * reff;
                        coh = c.cohesion;
                        let a = cbrt(9.0 * PI * coh * r2 / (4.0 * e));
                        let delta_pulloff = a * a / reff - 2.0 * (PI * coh * a / e).sqrt();
                        let dist_pulloff = radsum - delta_pulloff;
                        rsq < dist_pulloff * dist_pulloff
                    } else {
                        rsq < radsum * radsum
                    }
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
                let r = rsq.sqrt();
                let rinv = 1.0 / r;
                let nx = delx * rinv;
                let ny = dely * rinv;
                let nz = delz * rinv;

                let vr1 = p.v[i][0] - p.v[j][0];
                let vr2 = p.v[i][1] - p.v[j][1];
                let vr3 = p.v[i][2] - p.v[j][2];
                let vnnr = vr1 * nx + vr2 * ny + vr3 * nz;
                let vn1 = nx * vnnr;
                let vn2 = ny * vnnr;
                let vn3 = nz * vnnr;

                let mi = p.rmass[i];
                let mj = p.rmass[j];
                let mut meff = mi * mj / (mi + mj);
                if p.mask[i] & ctx.freeze_group_bit != 0 {
                    meff = mj;
                }
                if p.mask[j] & ctx.freeze_group_bit != 0 {
                    meff = mi;
                }

                let delta = radsum - r;
                let dr = delta * reff;
                let a;
                let knfac;
                let mut fne;
                if c.normal == Normal::Jkr {
                    touch[slot] = true;
                    let r2 = reff * reff;
                    coh = c.cohesion;
                    let dr2 = dr * dr;
                    let t0 = coh * coh * r2 * r2 * e;
                    let t1 = PI27SQ * t0;
                    let t2 = 8.0 * dr * dr2 * e * e * e;
                    let t3 = 4.0 * dr2 * e;
                    let sqrt1 = max0(t0 * (t1 + 2.0 * t2));
                    let t4 = cbrt(t1 + t2 + THREEROOT3 * PI * sqrt1.sqrt());
                    let t5 = t3 / t4 + t4 / e;
                    let sqrt2 = max0(2.0 * dr + t5);
                    let t6 = sqrt2.sqrt();
                    let sqrt3 = max0(4.0 * dr - t5 + SIXROOT6 * coh * PI * r2 / (e * t6));
                    a = INVROOT6 * (t6 + sqrt3.sqrt());
                    let a2 = a * a;
                    knfac = c.kn * a;
                    fne = knfac * a2 / reff - TWO_PI * a2 * (4.0 * coh * e / (PI * a)).sqrt();
                } else {
                    let mut k = e;
                    fne = k * delta;
                    a = dr.sqrt();
                    if c.normal != Normal::Hooke {
                        fne *= a;
                        k *= a;
                    }
                    knfac = k;
                    if c.normal == Normal::Dmt {
                        fne -= 4.0 * PI * c.cohesion * reff;
                    }
                }

                let damp_normal = match c.damping {
                    Damping::Velocity => 1.0,
                    Damping::MassVelocity => meff,
                    Damping::Viscoelastic => a * meff,
                    Damping::Tsuji => (meff * knfac).sqrt(),
                };
                let damp_normal_prefactor = c.damp * damp_normal;
                let fdamp = -damp_normal_prefactor * vnnr;
                let mut fntot = fne + fdamp;
                if c.limit_damping && fntot < 0.0 {
                    fntot = 0.0;
                }

                let vt1 = vr1 - vn1;
                let vt2 = vr2 - vn2;
                let vt3 = vr3 - vn3;
                let wr1 = radi * p.omega[i][0] + radj * p.omega[j][0];
                let wr2 = radi * p.omega[i][1] + radj * p.omega[j][1];
                let wr3 = radi * p.omega[i][2] + radj * p.omega[j][2];
                let vtr1 = vt1 - (nz * wr2 - ny * wr3);
                let vtr2 = vt2 - (nx * wr3 - nz * wr1);
                let vtr3 = vt3 - (ny * wr1 - nx * wr2);
                let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();

                if use_history {
                    touch[slot] = true;
                }
                let h = &mut hist[h0..h0 + dnum];

                let fncrit = match c.normal {
                    Normal::Jkr => {
                        let f_pulloff = 3.0 * PI * coh * reff;
                        (fne + 2.0 * f_pulloff).abs()
                    }
                    Normal::Dmt => {
                        let f_pulloff = 4.0 * PI * coh * reff;
                        (fne + 2.0 * f_pulloff).abs()
                    }
                    _ => fntot.abs(),
                };
                let fscrit = c.mu * fncrit;

                let mut k_tangential = c.kt;
                let damp_tangential = c.xgammat * damp_normal_prefactor;
                let (mut fs1, mut fs2, mut fs3);
                if self.tangential_history {
                    let tm = c.tangential;
                    if tm.mindlin() {
                        k_tangential *= a;
                        if tm.rescale() && a < h[3] {
                            let factor = a / h[3];
                            h[0] *= factor;
                            h[1] *= factor;
                            h[2] *= factor;
                        }
                    }
                    if historyupdate {
                        let rsht = h[0] * nx + h[1] * ny + h[2] * nz;
                        let frameupdate = if tm.force_variant() {
                            rsht.abs() > EPSILON * fscrit
                        } else {
                            rsht.abs() * k_tangential > EPSILON * fscrit
                        };
                        if frameupdate {
                            let shrmag = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
                            h[0] -= rsht * nx;
                            h[1] -= rsht * ny;
                            h[2] -= rsht * nz;
                            let prjmag = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
                            let scalefac = if prjmag > 0.0 { shrmag / prjmag } else { 0.0 };
                            h[0] *= scalefac;
                            h[1] *= scalefac;
                            h[2] *= scalefac;
                        }
                        if tm.displacement() {
                            h[0] += vtr1 * dt;
                            h[1] += vtr2 * dt;
                            h[2] += vtr3 * dt;
                        } else {
                            h[0] -= k_tangential * vtr1 * dt;
                            h[1] -= k_tangential * vtr2 * dt;
                            h[2] -= k_tangential * vtr3 * dt;
                        }
                        if tm.rescale() {
                            h[3] = a;
                        }
                    }
                    if tm.displacement() {
                        fs1 = -k_tangential * h[0] - damp_tangential * vtr1;
                        fs2 = -k_tangential * h[1] - damp_tangential * vtr2;
                        fs3 = -k_tangential * h[2] - damp_tangential * vtr3;
                    } else {
                        fs1 = h[0] - damp_tangential * vtr1;
                        fs2 = h[1] - damp_tangential * vtr2;
                        fs3 = h[2] - damp_tangential * vtr3;
                    }
                    let fs = (fs1 * fs1 + fs2 * fs2 + fs3 * fs3).sqrt();
                    if fs > fscrit {
                        let shrmag = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
                        if shrmag != 0.0 {
                            if tm.displacement() {
                                h[0] = -1.0 / k_tangential
                                    * (fscrit * fs1 / fs + damp_tangential * vtr1);
                                h[1] = -1.0 / k_tangential
                                    * (fscrit * fs2 / fs + damp_tangential * vtr2);
                                h[2] = -1.0 / k_tangential
                                    * (fscrit * fs3 / fs + damp_tangential * vtr3);
                            } else {
                                h[0] = fscrit * fs1 / fs + damp_tangential * vtr1;
                                h[1] = fscrit * fs2 / fs + damp_tangential * vtr2;
                                h[2] = fscrit * fs3 / fs + damp_tangential * vtr3;
                            }
                            fs1 *= fscrit / fs;
                            fs2 *= fscrit / fs;
                            fs3 *= fscrit / fs;
                        } else {
                            fs1 = 0.0;
                            fs2 = 0.0;
                            fs3 = 0.0;
                        }
                    }
                } else {
                    let fs = damp_tangential * vrel;
                    let ft = if vrel != 0.0 {
                        fscrit.min(fs) / vrel
                    } else {
                        0.0
                    };
                    fs1 = -ft * vtr1;
                    fs2 = -ft * vtr2;
                    fs3 = -ft * vtr3;
                }

                let (mut relrot1, mut relrot2, mut relrot3) = (0.0, 0.0, 0.0);
                if c.roll != Roll::None || c.twist != Twist::None {
                    relrot1 = p.omega[i][0] - p.omega[j][0];
                    relrot2 = p.omega[i][1] - p.omega[j][1];
                    relrot3 = p.omega[i][2] - p.omega[j][2];
                }
                let (mut fr1, mut fr2, mut fr3) = (0.0, 0.0, 0.0);
                if c.roll != Roll::None {
                    let vrl1 = reff * (relrot2 * nz - relrot3 * ny);
                    let vrl2 = reff * (relrot3 * nx - relrot1 * nz);
                    let vrl3 = reff * (relrot1 * ny - relrot2 * nx);
                    let ri = self.layout.roll_index;
                    let k_roll = c.roll_coeffs[0];
                    let damp_roll = c.roll_coeffs[1];
                    let frcrit = c.roll_coeffs[2] * fncrit;
                    if historyupdate {
                        let rolldotn = h[ri] * nx + h[ri + 1] * ny + h[ri + 2] * nz;
                        if rolldotn.abs() * k_roll > EPSILON * frcrit {
                            let rollmag =
                                (h[ri] * h[ri] + h[ri + 1] * h[ri + 1] + h[ri + 2] * h[ri + 2])
                                    .sqrt();
                            h[ri] -= rolldotn * nx;
                            h[ri + 1] -= rolldotn * ny;
                            h[ri + 2] -= rolldotn * nz;
                            let prjmag =
                                (h[ri] * h[ri] + h[ri + 1] * h[ri + 1] + h[ri + 2] * h[ri + 2])
                                    .sqrt();
                            let scalefac = if prjmag > 0.0 { rollmag / prjmag } else { 0.0 };
                            h[ri] *= scalefac;
                            h[ri + 1] *= scalefac;
                            h[ri + 2] *= scalefac;
                        }
                        h[ri] += vrl1 * dt;
                        h[ri + 1] += vrl2 * dt;
                        h[ri + 2] += vrl3 * dt;
                    }
                    fr1 = -k_roll * h[ri] - damp_roll * vrl1;
                    fr2 = -k_roll * h[ri + 1] - damp_roll * vrl2;
                    fr3 = -k_roll * h[ri + 2] - damp_roll * vrl3;
                    let fr = (fr1 * fr1 + fr2 * fr2 + fr3 * fr3).sqrt();
                    if fr > frcrit {
                        let rollmag =
                            (h[ri] * h[ri] + h[ri + 1] * h[ri + 1] + h[ri + 2] * h[ri + 2]).sqrt();
                        if rollmag != 0.0 {
                            h[ri] = -1.0 / k_roll * (frcrit * fr1 / fr + damp_roll * vrl1);
                            h[ri + 1] = -1.0 / k_roll * (frcrit * fr2 / fr + damp_roll * vrl2);
                            h[ri + 2] = -1.0 / k_roll * (frcrit * fr3 / fr + damp_roll * vrl3);
                            fr1 *= frcrit / fr;
                            fr2 *= frcrit / fr;
                            fr3 *= frcrit / fr;
                        } else {
                            fr1 = 0.0;
                            fr2 = 0.0;
                            fr3 = 0.0;
                        }
                    }
                }

                let mut magtortwist = 0.0;
                if c.twist != Twist::None {
                    let magtwist = relrot1 * nx + relrot2 * ny + relrot3 * nz;
                    let (k_twist, damp_twist, mu_twist) = if c.twist == Twist::Marshall {
                        (
                            0.5 * k_tangential * a * a,
                            0.5 * damp_tangential * a * a,
                            TWOTHIRDS * a * c.mu,
                        )
                    } else {
                        (c.twist_coeffs[0], c.twist_coeffs[1], c.twist_coeffs[2])
                    };
                    let ti = self.layout.twist_index;
                    if historyupdate {
                        h[ti] += magtwist * dt;
                    }
                    magtortwist = -k_twist * h[ti] - damp_twist * magtwist;
                    let signtwist = ((magtwist > 0.0) as i32 - (magtwist < 0.0) as i32) as f64;
                    let mtcrit = mu_twist * fncrit;
                    if magtortwist.abs() > mtcrit {
                        h[ti] = 1.0 / k_twist * (mtcrit * signtwist - damp_twist * magtwist);
                        magtortwist = -mtcrit * signtwist;
                    }
                }

                let fx = nx * fntot + fs1;
                let fy = ny * fntot + fs2;
                let fz = nz * fntot + fs3;
                acc.f[i][0] += fx;
                acc.f[i][1] += fy;
                acc.f[i][2] += fz;
                let tor1 = ny * fs3 - nz * fs2;
                let tor2 = nz * fs1 - nx * fs3;
                let tor3 = nx * fs2 - ny * fs1;
                let dist_i = radi - 0.5 * delta;
                acc.torque[i][0] -= dist_i * tor1;
                acc.torque[i][1] -= dist_i * tor2;
                acc.torque[i][2] -= dist_i * tor3;
                let (tw1, tw2, tw3) = (magtortwist * nx, magtortwist * ny, magtortwist * nz);
                if c.twist != Twist::None {
                    acc.torque[i][0] += tw1;
                    acc.torque[i][1] += tw2;
                    acc.torque[i][2] += tw3;
                }
                let (mut rl1, mut rl2, mut rl3) = (0.0, 0.0, 0.0);
                if c.roll != Roll::None {
                    rl1 = reff * (ny * fr3 - nz * fr2);
                    rl2 = reff * (nz * fr1 - nx * fr3);
                    rl3 = reff * (nx * fr2 - ny * fr1);
                    acc.torque[i][0] += rl1;
                    acc.torque[i][1] += rl2;
                    acc.torque[i][2] += rl3;
                }
                if ctx.newton_pair || j < nlocal {
                    acc.f[j][0] -= fx;
                    acc.f[j][1] -= fy;
                    acc.f[j][2] -= fz;
                    let dist_j = radj - 0.5 * delta;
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
                acc.tally(
                    i,
                    j,
                    nlocal,
                    ctx.newton_pair,
                    [fx, fy, fz],
                    [delx, dely, delz],
                );
            }
        }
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
    /// pair's history slot. The particle data are what `compute pair/local` sees.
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
        let mut e = c.kn;
        let mut coh = 0.0;
        let mut r2 = 0.0;
        let touch = if c.normal == Normal::Jkr {
            e *= THREEQUARTERS;
            r2 = reff * reff;
            coh = c.cohesion;
            let a = cbrt(9.0 * PI * coh * r2 / (4.0 * e));
            let delta_pulloff = a * a / reff - 2.0 * (PI * coh * a / e).sqrt();
            // LAMMPS adds the pull-off distance here (the force loop subtracts it).
            let dist_pulloff = radsum + delta_pulloff;
            rsq <= dist_pulloff * dist_pulloff
        } else {
            rsq <= radsum * radsum
        };
        if !touch {
            return zero;
        }
        let h = |k: usize| hist.get(k).copied().unwrap_or(0.0);
        let r = rsq.sqrt();
        let rinv = 1.0 / r;
        let nx = delx * rinv;
        let ny = dely * rinv;
        let nz = delz * rinv;
        let vr1 = vi[0] - vj[0];
        let vr2 = vi[1] - vj[1];
        let vr3 = vi[2] - vj[2];
        let vnnr = vr1 * nx + vr2 * ny + vr3 * nz;
        let vn1 = nx * vnnr;
        let vn2 = ny * vnnr;
        let vn3 = nz * vnnr;
        let vt1 = vr1 - vn1;
        let vt2 = vr2 - vn2;
        let vt3 = vr3 - vn3;
        let wr1 = radi * wi[0] + radj * wj[0];
        let wr2 = radi * wi[1] + radj * wj[1];
        let wr3 = radi * wi[2] + radj * wj[2];
        let mut meff = mi * mj / (mi + mj);
        if frozen_i {
            meff = mj;
        }
        if frozen_j {
            meff = mi;
        }
        let delta = radsum - r;
        let dr = delta * reff;
        let a;
        let knfac;
        let mut fne;
        if c.normal == Normal::Jkr {
            let dr2 = dr * dr;
            let t0 = coh * coh * r2 * r2 * e;
            let t1 = PI27SQ * t0;
            let t2 = 8.0 * dr * dr2 * e * e * e;
            let t3 = 4.0 * dr2 * e;
            let sqrt1 = max0(t0 * (t1 + 2.0 * t2));
            let t4 = cbrt(t1 + t2 + THREEROOT3 * PI * sqrt1.sqrt());
            let t5 = t3 / t4 + t4 / e;
            let sqrt2 = max0(2.0 * dr + t5);
            let t6 = sqrt2.sqrt();
            let sqrt3 = max0(4.0 * dr - t5 + SIXROOT6 * coh * PI * r2 / (e * t6));
            a = INVROOT6 * (t6 + sqrt3.sqrt());
            let a2 = a * a;
            knfac = c.kn * a;
            fne = knfac * a2 / reff - TWO_PI * a2 * (4.0 * coh * e / (PI * a)).sqrt();
        } else {
            let mut k = e;
            fne = k * delta;
            a = dr.sqrt();
            if c.normal != Normal::Hooke {
                fne *= a;
                k *= a;
            }
            knfac = k;
            if c.normal == Normal::Dmt {
                fne -= 4.0 * PI * c.cohesion * reff;
            }
        }
        let damp_normal = match c.damping {
            Damping::Velocity => 1.0,
            Damping::MassVelocity => meff,
            Damping::Viscoelastic => a * meff,
            Damping::Tsuji => (meff * knfac).sqrt(),
        };
        let damp_normal_prefactor = c.damp * damp_normal;
        let fdamp = -damp_normal_prefactor * vnnr;
        let mut fntot = fne + fdamp;
        if c.limit_damping && fntot < 0.0 {
            fntot = 0.0;
        }
        let vtr1 = vt1 - (nz * wr2 - ny * wr3);
        let vtr2 = vt2 - (nx * wr3 - nz * wr1);
        let vtr3 = vt3 - (ny * wr1 - nx * wr2);
        let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();
        let fncrit = match c.normal {
            Normal::Jkr => (fne + 2.0 * (3.0 * PI * coh * reff)).abs(),
            Normal::Dmt => (fne + 2.0 * (4.0 * PI * coh * reff)).abs(),
            _ => fntot.abs(),
        };
        let fscrit = c.mu * fncrit;
        let mut k_tangential = c.kt;
        let damp_tangential = c.xgammat * damp_normal_prefactor;
        let (mut fs1, mut fs2, mut fs3, mut fs);
        if self.tangential_history {
            if c.tangential != Tangential::LinearHistory {
                k_tangential *= a;
            }
            let shrmag = (h(0) * h(0) + h(1) * h(1) + h(2) * h(2)).sqrt();
            if c.tangential.displacement() {
                fs1 = -k_tangential * h(0) - damp_tangential * vtr1;
                fs2 = -k_tangential * h(1) - damp_tangential * vtr2;
                fs3 = -k_tangential * h(2) - damp_tangential * vtr3;
            } else {
                fs1 = h(0) - damp_tangential * vtr1;
                fs2 = h(1) - damp_tangential * vtr2;
                fs3 = h(2) - damp_tangential * vtr3;
            }
            fs = (fs1 * fs1 + fs2 * fs2 + fs3 * fs3).sqrt();
            if fs > fscrit {
                if shrmag != 0.0 {
                    fs1 *= fscrit / fs;
                    fs2 *= fscrit / fs;
                    fs3 *= fscrit / fs;
                    fs *= fscrit / fs;
                } else {
                    fs1 = 0.0;
                    fs2 = 0.0;
                    fs3 = 0.0;
                    fs = 0.0;
                }
            }
        } else {
            let f = damp_tangential * vrel;
            let ft = if vrel != 0.0 {
                fscrit.min(f) / vrel
            } else {
                0.0
            };
            fs1 = -ft * vtr1;
            fs2 = -ft * vtr2;
            fs3 = -ft * vtr3;
            fs = ft * vrel;
        }
        let (mut fr1, mut fr2, mut fr3, mut fr) = (0.0, 0.0, 0.0, 0.0);
        let (mut relrot1, mut relrot2, mut relrot3) = (0.0, 0.0, 0.0);
        if c.roll != Roll::None || c.twist != Twist::None {
            relrot1 = wi[0] - wj[0];
            relrot2 = wi[1] - wj[1];
            relrot3 = wi[2] - wj[2];
            let vrl1 = reff * (relrot2 * nz - relrot3 * ny);
            let vrl2 = reff * (relrot3 * nx - relrot1 * nz);
            let vrl3 = reff * (relrot1 * ny - relrot2 * nx);
            let ri = self.layout.roll_index;
            let rollmag = (h(ri) * h(ri) + h(ri + 1) * h(ri + 1) + h(ri + 2) * h(ri + 2)).sqrt();
            let [k_roll, damp_roll, mu_roll] = c.roll_coeffs;
            fr1 = -k_roll * h(ri) - damp_roll * vrl1;
            fr2 = -k_roll * h(ri + 1) - damp_roll * vrl2;
            fr3 = -k_roll * h(ri + 2) - damp_roll * vrl3;
            let frcrit = mu_roll * fncrit;
            fr = (fr1 * fr1 + fr2 * fr2 + fr3 * fr3).sqrt();
            if fr > frcrit {
                if rollmag != 0.0 {
                    fr1 *= frcrit / fr;
                    fr2 *= frcrit / fr;
                    fr3 *= frcrit / fr;
                    fr *= frcrit / fr;
                } else {
                    fr1 = 0.0;
                    fr2 = 0.0;
                    fr3 = 0.0;
                    fr = 0.0;
                }
            }
        }
        let mut magtortwist = 0.0;
        if c.twist != Twist::None {
            let magtwist = relrot1 * nx + relrot2 * ny + relrot3 * nz;
            let (k_twist, damp_twist, mu_twist) = if c.twist == Twist::Marshall {
                (
                    0.5 * k_tangential * a * a,
                    0.5 * damp_tangential * a * a,
                    TWOTHIRDS * a * c.mu,
                )
            } else {
                (c.twist_coeffs[0], c.twist_coeffs[1], c.twist_coeffs[2])
            };
            let t = -k_twist * h(self.layout.twist_index) - damp_twist * magtwist;
            let signtwist = ((magtwist > 0.0) as i32 - (magtwist < 0.0) as i32) as f64;
            let mtcrit = mu_twist * fncrit;
            // As in LAMMPS 2021: below the limit the reported torque is 0.
            magtortwist = if t.abs() > mtcrit {
                -mtcrit * signtwist
            } else {
                0.0
            };
        }
        PairSingle {
            fforce: fntot * rinv,
            svector: [
                fs1,
                fs2,
                fs3,
                fs,
                fr1,
                fr2,
                fr3,
                fr,
                magtortwist,
                delx,
                dely,
                delz,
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
