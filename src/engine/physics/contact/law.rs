//! The one granular contact law (LAMMPS 29 Sep 2021 `pair_style granular` and the
//! `granular` model of `fix wall/gran` / `wall/gran/region`), as sub-models: [`normal`]
//! (Hooke, Hertz, Hertz/material, DMT, JKR), [`damping`], [`fncrit`], [`tangential`]
//! (with its history), [`rolling`] and [`twisting`], and [`contact`] running them in
//! LAMMPS's order.
//!
//! LAMMPS 2021 wrote this law three times (pair compute, pair single, wall) and the copies
//! drifted apart; the drifts are reproduced through a [`Variant`] chosen once at setup, and
//! `single()` (compute pair/local) runs the same code as a read-only probe ([`Step::probe`]).
//! Every expression keeps LAMMPS's operation order, because the goal is bit-identical
//! trajectories; do not "simplify" it.

use super::libm::cbrt;

mod rotation;
mod tangential_classic;
pub use super::model::{
    mix_stiffness_e, mix_stiffness_g, tsuji_alpha, tsuji_alpha_pow, Damping, Normal, PairCoeff,
    Roll, Tangential, Twist,
};
use crate::engine::version::{
    CoulombCap, ElasticOrder, ForceIncrement, JkrForm, RollingForm, Semantics, TsujiForm,
    TwistForm, ViscoelasticOrder,
};
pub use rotation::{rolling, twisting};

pub const PI: f64 = std::f64::consts::PI;
const TWO_PI: f64 = std::f64::consts::TAU;
const PI27SQ: f64 = 266.479_318_829_412_65;
const THREEROOT3: f64 = 5.196_152_422_706_632;
const SIXROOT6: f64 = 14.696_938_456_699_067;
const INVROOT6: f64 = 0.408_248_290_463_863_1;
pub const FOURTHIRDS: f64 = 4.0 / 3.0;
pub const THREEQUARTERS: f64 = 0.75;
const TWOTHIRDS: f64 = 2.0 / 3.0;
const EPSILON: f64 = 1e-10;
/// cbrt(3π²/16) as the 2025 binary stores it (JKR pull-off distance).
const JKR_PULLOFF_2025: f64 = 1.227_722_850_784_288_8;
/// The 2021 wall's truncated 4/3.
const FOURTHIRDS_WALL: f64 = 1.333333333333333;
/// The 2021 wall writes 2π as the literal 6.28318530717959, which is not `TAU`.
#[allow(clippy::approx_constant)]
const TWOPI_WALL: f64 = 6.28318530717959;

/// Where the users of the law differ. LAMMPS 2021's wall copy of the law has the bugs
/// README lists under "Where LAMMPS 2021 differs"; `-wall-law corrected` replaces them
/// with the pair's choices; pair `single()` adds the pull-off distance where compute
/// subtracts it.
#[derive(Clone, Copy, Debug)]
pub struct Variant {
    /// 2π in JKR's adhesive force term.
    pub two_pi: f64,
    /// The JKR pull-off a0 = cbrt(9πγ·X/(4E)) with X = R_eff² (true) or R_eff (2021 wall).
    pub pulloff_r2: bool,
    /// The JKR contact reaches R + δ_pulloff (true: 2021 wall, pair single) instead of
    /// R − δ_pulloff.
    pub pulloff_added: bool,
    /// Torque arm: the full radius (2021 wall) instead of R − δ/2.
    pub full_radius_arm: bool,
    /// DMT's friction limit reads an unset surface energy, which is rsq in Debian's wall
    /// code (pair granular reads 0, or the last JKR pair's).
    pub dmt_coh_is_rsq: bool,
    /// The Tsuji conversion is applied (with pow()) at every init instead of once at parse.
    pub tsuji_every_init: bool,
    /// 4/3·E* of a material model from one (E, ν).
    pub kn_material: fn(f64, f64) -> f64,
    /// Mindlin `NULL` tangential stiffness from (E, ν).
    pub kt_mindlin_null: fn(f64, f64) -> f64,
    /// E* of a material model from one (E, ν), before the 4/3 (2025's JKR reads it).
    pub emix_material: fn(f64, f64) -> f64,
    /// The LAMMPS release whose operation orders the law follows (2021 unless
    /// [`Variant::under`] says otherwise).
    pub sem: &'static Semantics,
}

fn emix_pair(e: f64, nu: f64) -> f64 {
    mix_stiffness_e(e, e, nu, nu)
}

/// 2025 wall (`mix_stiffnessE_wall`).
fn emix_wall(e: f64, nu: f64) -> f64 {
    e / (2.0 * (1.0 - nu * nu))
}

fn kn_material_pair(e: f64, nu: f64) -> f64 {
    FOURTHIRDS * mix_stiffness_e(e, e, nu, nu)
}

fn kt_mindlin_pair(e: f64, nu: f64) -> f64 {
    8.0 * mix_stiffness_g(e, e, nu, nu)
}

/// 2021 wall bug: (1 − ν), not (1 − ν²); truncated 4/3.
fn kn_material_wall_2021(e: f64, nu: f64) -> f64 {
    e / (2.0 * (1.0 - nu)) * FOURTHIRDS_WALL
}

/// 2021 wall bug: multiplied by (2−ν)(1+ν), no factor 8.
fn kt_mindlin_wall_2021(e: f64, nu: f64) -> f64 {
    e / 4.0 * (2.0 - nu) * (1.0 + nu)
}

/// 2025 wall (`mix_stiffnessE_wall`): 4/3·(E/(2(1 − ν²))), the pair's E* in the wall's
/// rounding.
fn kn_material_wall_2025(e: f64, nu: f64) -> f64 {
    FOURTHIRDS * (e / (2.0 * (1.0 - nu * nu)))
}

/// 2025 wall (`mix_stiffnessG_wall`): 8·(E/(4(2 − ν)(1 + ν))).
fn kt_mindlin_wall_2025(e: f64, nu: f64) -> f64 {
    8.0 * (e / (4.0 * (2.0 - nu) * (1.0 + nu)))
}

impl Variant {
    /// `pair_style granular` compute.
    pub const PAIR: Variant = Variant {
        two_pi: TWO_PI,
        pulloff_r2: true,
        pulloff_added: false,
        full_radius_arm: false,
        dmt_coh_is_rsq: false,
        tsuji_every_init: false,
        kn_material: kn_material_pair,
        kt_mindlin_null: kt_mindlin_pair,
        emix_material: emix_pair,
        sem: &Semantics::LAMMPS_2021,
    };
    /// `pair_style granular` single() (compute pair/local): adds the pull-off distance.
    pub const PAIR_SINGLE: Variant = Variant {
        pulloff_added: true,
        ..Variant::PAIR
    };
    /// `fix wall/gran granular` as LAMMPS 2021 has it.
    pub const WALL_2021: Variant = Variant {
        two_pi: TWOPI_WALL,
        pulloff_r2: false,
        pulloff_added: true,
        full_radius_arm: true,
        dmt_coh_is_rsq: true,
        tsuji_every_init: true,
        kn_material: kn_material_wall_2021,
        kt_mindlin_null: kt_mindlin_wall_2021,
        emix_material: emix_wall,
        sem: &Semantics::LAMMPS_2021,
    };
    /// `-wall-law corrected`: the wall is a particle of infinite radius and mass under pair
    /// granular's law.
    pub const WALL_CORRECTED: Variant = Variant {
        two_pi: TWOPI_WALL,
        ..Variant::PAIR
    };
    /// LAMMPS 2025's wall (`GranularModel` with a WALL contact, 2025 §2.4): the corrected
    /// law, but the tangential torque acts at the full radius.
    pub const WALL_2025: Variant = Variant {
        // JKR's adhesive term takes 2π itself (0x2056bf8 in the binary), not the 2021
        // wall's rounded literal.
        two_pi: TWO_PI,
        full_radius_arm: true,
        kn_material: kn_material_wall_2025,
        kt_mindlin_null: kt_mindlin_wall_2025,
        emix_material: emix_wall,
        ..Variant::WALL_CORRECTED
    };

    /// This variant under another release's semantics.
    pub const fn under(self, sem: &'static Semantics) -> Variant {
        Variant { sem, ..self }
    }

    /// The distance from a centre at which the torque of the tangential force acts.
    #[inline(always)]
    pub fn arm(&self, radius: f64, delta: f64) -> f64 {
        if self.full_radius_arm {
            radius
        } else {
            radius - 0.5 * delta
        }
    }

    /// The JKR pull-off overlap for an effective radius.
    #[inline(always)]
    pub fn pulloff(&self, c: &PairCoeff, reff: f64) -> f64 {
        let coh = c.cohesion;
        let e = c.kn * THREEQUARTERS;
        let x = if self.pulloff_r2 { reff * reff } else { reff };
        let a = cbrt(9.0 * PI * coh * x / (4.0 * e));
        a * a / reff - 2.0 * (PI * coh * a / e).sqrt()
    }

    /// LAMMPS 2025's JKR pull-off distance (`GranSubModNormalJKR::pulloff_distance` and
    /// `touch`): cbrt(3π²/16)·cbrt(R_eff·γ²/E*²), 0 for R_eff ≤ 0 (2025 §1.17).
    #[inline(always)]
    pub fn pulloff_2025(c: &PairCoeff, reff: f64) -> f64 {
        if reff <= 0.0 {
            return 0.0;
        }
        cbrt(((reff * c.cohesion) * c.cohesion) / (c.emix * c.emix)) * JKR_PULLOFF_2025
    }

    /// The centre distance up to which a JKR contact holds (`radsum` the touching distance).
    #[inline(always)]
    pub fn jkr_reach(&self, c: &PairCoeff, radsum: f64, reff: f64) -> f64 {
        if self.sem.jkr_form == JkrForm::Lammps2025 {
            return radsum + Variant::pulloff_2025(c, reff);
        }
        if self.pulloff_added {
            radsum + self.pulloff(c, reff)
        } else {
            radsum - self.pulloff(c, reff)
        }
    }

    /// The surface energy DMT's friction limit reads before any JKR contact set it.
    #[inline(always)]
    pub fn dmt_coh(&self, c: &PairCoeff, rsq: f64) -> f64 {
        if self.dmt_coh_is_rsq && c.normal == Normal::Dmt {
            rsq
        } else {
            0.0
        }
    }
}

/// `0 > x ? 0 : x` (C's MAX(0, x), which passes NaN through).
#[inline(always)]
fn max0(x: f64) -> f64 {
    if 0.0 > x {
        0.0
    } else {
        x
    }
}

/// The normal relative speed, the relative tangential velocity at the contact point and
/// its magnitude, from the normal `n`, the relative velocity `vr` and the rotational part
/// `wr` (R_i ω_i + R_j ω_j).
#[inline(always)]
pub fn relative_velocity(n: [f64; 3], vr: [f64; 3], wr: [f64; 3]) -> (f64, [f64; 3], f64) {
    let [nx, ny, nz] = n;
    let vnnr = vr[0] * nx + vr[1] * ny + vr[2] * nz;
    let vn1 = nx * vnnr;
    let vn2 = ny * vnnr;
    let vn3 = nz * vnnr;
    let vt1 = vr[0] - vn1;
    let vt2 = vr[1] - vn2;
    let vt3 = vr[2] - vn3;
    let vtr1 = vt1 - (nz * wr[1] - ny * wr[2]);
    let vtr2 = vt2 - (nx * wr[2] - nz * wr[0]);
    let vtr3 = vt3 - (ny * wr[0] - nx * wr[1]);
    let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();
    (vnnr, [vtr1, vtr2, vtr3], vrel)
}

/// The elastic normal force and what damping and friction need of it.
#[derive(Clone, Copy, Debug)]
pub struct NormalForce {
    /// Contact radius.
    pub a: f64,
    /// Normal stiffness (Tsuji damping).
    pub knfac: f64,
    /// Elastic (and adhesive) normal force F_ne.
    pub fne: f64,
}

/// The normal sub-model for overlap `delta` (`dr` = δ·R_eff). JKR sets `coh` to its
/// surface energy (LAMMPS's function-wide variable, which DMT's friction limit reads).
#[inline(always)]
pub fn normal(
    v: &Variant,
    c: &PairCoeff,
    delta: f64,
    dr: f64,
    reff: f64,
    coh: &mut f64,
) -> NormalForce {
    let e = c.kn;
    if c.normal == Normal::Jkr {
        // 2025 keeps E* itself; 2021 takes it back from k = (4/3)E* (one ulp apart at times).
        let e = if v.sem.jkr_form == JkrForm::Lammps2025 {
            c.emix
        } else {
            e * THREEQUARTERS
        };
        let r2 = reff * reff;
        *coh = c.cohesion;
        let coh = *coh;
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
        let a = INVROOT6 * (t6 + sqrt3.sqrt());
        let a2 = a * a;
        let knfac = c.kn * a;
        let fne = knfac * a2 / reff - v.two_pi * a2 * (4.0 * coh * e / (PI * a)).sqrt();
        NormalForce { a, knfac, fne }
    } else {
        let mut k = e;
        let mut fne = k * delta;
        let a = dr.sqrt();
        if c.normal != Normal::Hooke {
            fne *= a;
            k *= a;
            if v.sem.elastic_order == ElasticOrder::RadiusFirst {
                // 2025 §1.1: (k·a)·δ.
                fne = k * delta;
            }
        }
        if c.normal == Normal::Dmt {
            fne -= 4.0 * PI * c.cohesion * reff;
        }
        NormalForce { a, knfac: k, fne }
    }
}

/// The damping sub-model: the normal damping prefactor (η_n).
#[inline(always)]
pub fn damping(v: &Variant, c: &PairCoeff, meff: f64, nf: &NormalForce, delta: f64) -> f64 {
    match c.damping {
        // 2025 §1.2: sqrt(max((m_eff·F_ne)/δ, 0))·α.
        Damping::Tsuji if v.sem.tsuji_form == TsujiForm::SqrtMassForceOverOverlap => {
            let s = if delta > 0.0 {
                max0((meff * nf.fne) / delta).sqrt()
            } else {
                0.0
            };
            return s * c.damp;
        }
        // 2025 §1.4: (damp·m_eff)·a.
        Damping::Viscoelastic if v.sem.viscoelastic_order == ViscoelasticOrder::DampMassFirst => {
            return (c.damp * meff) * nf.a;
        }
        _ => {}
    }
    let damp_normal = match c.damping {
        Damping::Velocity => 1.0,
        Damping::MassVelocity => meff,
        Damping::Viscoelastic => nf.a * meff,
        Damping::Tsuji => (meff * nf.knfac).sqrt(),
    };
    c.damp * damp_normal
}

/// The total normal force: elastic plus damping, floored at 0 with `limit_damping`.
#[inline(always)]
pub fn normal_total(c: &PairCoeff, fne: f64, damp_normal_prefactor: f64, vnnr: f64) -> f64 {
    let fdamp = -damp_normal_prefactor * vnnr;
    let fntot = fne + fdamp;
    if c.limit_damping && fntot < 0.0 {
        0.0
    } else {
        fntot
    }
}

/// The normal force the friction limits scale with.
#[inline(always)]
pub fn fncrit(c: &PairCoeff, fne: f64, fntot: f64, coh: f64, reff: f64) -> f64 {
    match c.normal {
        Normal::Jkr => {
            let f_pulloff = 3.0 * PI * coh * reff;
            (fne + 2.0 * f_pulloff).abs()
        }
        Normal::Dmt => {
            let f_pulloff = 4.0 * PI * coh * reff;
            (fne + 2.0 * f_pulloff).abs()
        }
        _ => fntot.abs(),
    }
}

/// How one evaluation treats the history.
#[derive(Clone, Copy, Debug)]
pub struct Step {
    pub dt: f64,
    /// Advance the history (false in setup and in `single()`).
    pub update: bool,
    /// `single()`: read the history only, and report magnitudes as LAMMPS 2021's single()
    /// does (its own stiffness rule, no rescale, twist torque 0 below the limit).
    pub probe: bool,
}

/// Where a contact's history keeps each sub-model's values.
#[derive(Clone, Copy, Debug, Default)]
pub struct Slots {
    pub tangential: usize,
    pub roll: usize,
    pub twist: usize,
}

/// The tangential sub-model's result.
#[derive(Clone, Copy, Debug)]
pub struct Tangent {
    /// k_t (times a for Mindlin) and η_t, which Marshall twisting reuses.
    pub k: f64,
    pub damp: f64,
    pub f: [f64; 3],
    /// |F_t| as single() reports it.
    pub mag: f64,
}

/// The tangential sub-model: force and history (`history`: the pair style or wall keeps a
/// tangential history at all; `t` its first slot, a rescale model's contact radius at t+3).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn tangential(
    v: &Variant,
    c: &PairCoeff,
    history: bool,
    h: &mut [f64],
    t: usize,
    n: [f64; 3],
    a: f64,
    fscrit: f64,
    damp_normal_prefactor: f64,
    vtr: [f64; 3],
    vrel: f64,
    step: Step,
) -> Tangent {
    let [vtr1, vtr2, vtr3] = vtr;
    let mut k_tangential = c.kt;
    let damp_tangential = c.xgammat * damp_normal_prefactor;
    let (mut fs1, mut fs2, mut fs3, mut fs);
    if history && c.tangential.classic() {
        return tangential_classic::tangential(c, h, t, n, a, fscrit, damp_tangential, vtr, step);
    }
    if history {
        let tm = c.tangential;
        if step.probe {
            // 2021 single(): every model but linear_history scales kt by a.
            if tm != Tangential::LinearHistory {
                k_tangential *= a;
            }
        } else if tm.mindlin() {
            k_tangential *= a;
            if tm.rescale() && a < h[t + 3] {
                let factor = a / h[t + 3];
                h[t] *= factor;
                h[t + 1] *= factor;
                h[t + 2] *= factor;
            }
        }
        if step.update {
            let [nx, ny, nz] = n;
            let rsht = h[t] * nx + h[t + 1] * ny + h[t + 2] * nz;
            let frameupdate = if tm.force_variant() {
                rsht.abs() > EPSILON * fscrit
            } else {
                rsht.abs() * k_tangential > EPSILON * fscrit
            };
            if frameupdate {
                rotate_into_plane(h, t, rsht, n);
            }
            let dt = step.dt;
            if tm.displacement() {
                h[t] += vtr1 * dt;
                h[t + 1] += vtr2 * dt;
                h[t + 2] += vtr3 * dt;
            } else if v.sem.force_increment == ForceIncrement::StiffnessDtFirst {
                // 2025 §1.8: h += ((−k)·dt)·v.
                let kdt = -k_tangential * dt;
                h[t] += kdt * vtr1;
                h[t + 1] += kdt * vtr2;
                h[t + 2] += kdt * vtr3;
            } else {
                h[t] -= k_tangential * vtr1 * dt;
                h[t + 1] -= k_tangential * vtr2 * dt;
                h[t + 2] -= k_tangential * vtr3 * dt;
            }
            if tm.rescale() {
                h[t + 3] = a;
            }
        }
        if tm.displacement() {
            fs1 = -k_tangential * h[t] - damp_tangential * vtr1;
            fs2 = -k_tangential * h[t + 1] - damp_tangential * vtr2;
            fs3 = -k_tangential * h[t + 2] - damp_tangential * vtr3;
        } else {
            fs1 = h[t] - damp_tangential * vtr1;
            fs2 = h[t + 1] - damp_tangential * vtr2;
            fs3 = h[t + 2] - damp_tangential * vtr3;
        }
        fs = (fs1 * fs1 + fs2 * fs2 + fs3 * fs3).sqrt();
        if fs > fscrit {
            let shrmag = (h[t] * h[t] + h[t + 1] * h[t + 1] + h[t + 2] * h[t + 2]).sqrt();
            if shrmag != 0.0 && v.sem.coulomb_cap == CoulombCap::ScaleFactor {
                // 2025 §1.6, §1.7: one scale factor s = F_s·(1/|f|), from the pre-cap f.
                let s = fscrit * (1.0 / fs);
                if !step.probe {
                    let g = damp_tangential;
                    if tm.displacement() {
                        let kinv = -1.0 / k_tangential;
                        h[t] = (s * fs1 + g * vtr1) * kinv;
                        h[t + 1] = (s * fs2 + g * vtr2) * kinv;
                        h[t + 2] = (s * fs3 + g * vtr3) * kinv;
                    } else {
                        h[t] = s * fs1 + g * vtr1;
                        h[t + 1] = s * fs2 + g * vtr2;
                        h[t + 2] = s * fs3 + g * vtr3;
                    }
                }
                fs1 *= s;
                fs2 *= s;
                fs3 *= s;
                fs *= s;
            } else if shrmag != 0.0 {
                if !step.probe {
                    if tm.displacement() {
                        h[t] = -1.0 / k_tangential * (fscrit * fs1 / fs + damp_tangential * vtr1);
                        h[t + 1] =
                            -1.0 / k_tangential * (fscrit * fs2 / fs + damp_tangential * vtr2);
                        h[t + 2] =
                            -1.0 / k_tangential * (fscrit * fs3 / fs + damp_tangential * vtr3);
                    } else {
                        h[t] = fscrit * fs1 / fs + damp_tangential * vtr1;
                        h[t + 1] = fscrit * fs2 / fs + damp_tangential * vtr2;
                        h[t + 2] = fscrit * fs3 / fs + damp_tangential * vtr3;
                    }
                }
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
    Tangent {
        k: k_tangential,
        damp: damp_tangential,
        f: [fs1, fs2, fs3],
        mag: fs,
    }
}

/// Rotate the history vector at `h[k..k+3]` (normal component `dotn`) into the tangent
/// plane, keeping its length.
#[inline(always)]
fn rotate_into_plane(h: &mut [f64], k: usize, dotn: f64, n: [f64; 3]) {
    let [nx, ny, nz] = n;
    let mag = (h[k] * h[k] + h[k + 1] * h[k + 1] + h[k + 2] * h[k + 2]).sqrt();
    h[k] -= dotn * nx;
    h[k + 1] -= dotn * ny;
    h[k + 2] -= dotn * nz;
    let prjmag = (h[k] * h[k] + h[k + 1] * h[k + 1] + h[k + 2] * h[k + 2]).sqrt();
    let scalefac = if prjmag > 0.0 { mag / prjmag } else { 0.0 };
    h[k] *= scalefac;
    h[k + 1] *= scalefac;
    h[k + 2] *= scalefac;
}

/// One touching contact, as the law sees it.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    /// Unit normal (from j, or the wall, to i).
    pub n: [f64; 3],
    /// 1/r.
    pub rinv: f64,
    /// Overlap δ and R_eff.
    pub delta: f64,
    pub reff: f64,
    pub meff: f64,
    pub vnnr: f64,
    pub vtr: [f64; 3],
    pub vrel: f64,
    /// ω_i − ω_j (or ω_i at a wall); read only with rolling or twisting.
    pub relrot: [f64; 3],
}

/// What one evaluation of the law produced.
#[derive(Clone, Copy, Debug)]
pub struct Outcome {
    pub fntot: f64,
    pub fs: [f64; 3],
    pub fs_mag: f64,
    pub fr: [f64; 3],
    pub fr_mag: f64,
    pub twist: f64,
}

impl Outcome {
    /// The total force on i.
    #[inline(always)]
    pub fn force(&self, n: [f64; 3]) -> [f64; 3] {
        [
            n[0] * self.fntot + self.fs[0],
            n[1] * self.fntot + self.fs[1],
            n[2] * self.fntot + self.fs[2],
        ]
    }
    /// n × F_t, which each side's torque arm multiplies.
    #[inline(always)]
    pub fn tangential_torque(&self, n: [f64; 3]) -> [f64; 3] {
        let [nx, ny, nz] = n;
        let [fs1, fs2, fs3] = self.fs;
        [
            ny * fs3 - nz * fs2,
            nz * fs1 - nx * fs3,
            nx * fs2 - ny * fs1,
        ]
    }
    #[inline(always)]
    pub fn twist_torque(&self, n: [f64; 3]) -> [f64; 3] {
        [self.twist * n[0], self.twist * n[1], self.twist * n[2]]
    }
    #[inline(always)]
    pub fn roll_torque(&self, n: [f64; 3], reff: f64) -> [f64; 3] {
        let [nx, ny, nz] = n;
        let [fr1, fr2, fr3] = self.fr;
        [
            reff * (ny * fr3 - nz * fr2),
            reff * (nz * fr1 - nx * fr3),
            reff * (nx * fr2 - ny * fr1),
        ]
    }
}

/// The whole law for one touching contact, sub-model by sub-model in LAMMPS's order.
/// `tangential_history`: the pair style or wall keeps tangential history; `coh` is
/// LAMMPS's function-wide surface energy (see [`normal`], [`Variant::dmt_coh`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn contact(
    v: &Variant,
    c: &PairCoeff,
    tangential_history: bool,
    slots: Slots,
    k: &Kinematics,
    h: &mut [f64],
    coh: &mut f64,
    step: Step,
) -> Outcome {
    let dr = k.delta * k.reff;
    let nf = normal(v, c, k.delta, dr, k.reff, coh);
    let damp_normal_prefactor = damping(v, c, k.meff, &nf, k.delta);
    let fntot = normal_total(c, nf.fne, damp_normal_prefactor, k.vnnr);
    // 2025 §1.15: DMT's friction limit reads its own surface energy.
    let coh_fncrit = if v.sem.dmt_fncrit_own_cohesion && c.normal == Normal::Dmt {
        c.cohesion
    } else {
        *coh
    };
    let fncrit = fncrit(c, nf.fne, fntot, coh_fncrit, k.reff);
    let fscrit = c.mu * fncrit;
    let tan = tangential(
        v,
        c,
        tangential_history,
        h,
        slots.tangential,
        k.n,
        nf.a,
        fscrit,
        damp_normal_prefactor,
        k.vtr,
        k.vrel,
        step,
    );
    // single() evaluates the rolling model whenever twisting is on too.
    let (fr, fr_mag) = if c.roll != Roll::None || (step.probe && c.twist != Twist::None) {
        rolling(v, c, h, slots.roll, k.n, k.relrot, k.reff, fncrit, step)
    } else {
        ([0.0; 3], 0.0)
    };
    let twist = if c.twist != Twist::None {
        twisting(
            v,
            c,
            h,
            slots.twist,
            k.n,
            k.relrot,
            nf.a,
            &tan,
            fncrit,
            step,
        )
    } else {
        0.0
    };
    Outcome {
        fntot,
        fs: tan.f,
        fs_mag: tan.mag,
        fr,
        fr_mag,
        twist,
    }
}

/// The Tsuji α of a restitution coefficient e, summed as release `sem` sums it (2025 §1.3;
/// powers as LAMMPS's powint: e⁴ = (e²)², e⁵ = e·e⁴, e⁶ = e²·e⁴).
pub fn tsuji_alpha_in(sem: &crate::engine::version::Semantics, e: f64) -> f64 {
    use crate::engine::version::TsujiAlphaSum;
    match sem.tsuji_alpha_sum {
        TsujiAlphaSum::LeftToRight => tsuji_alpha(e),
        TsujiAlphaSum::ThreeGroups => {
            let e2 = e * e;
            let e3 = e2 * e;
            let e4 = e2 * e2;
            let e5 = e * e4;
            let e6 = e2 * e4;
            let a = (1.2728 - 4.2783 * e) + 11.087 * e2;
            let b = -22.348 * e3 + 27.467 * e4;
            let c = -18.022 * e5 + 4.8218 * e6;
            (a + b) + c
        }
    }
}
