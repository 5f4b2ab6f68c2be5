//! The interaction models of `fix wall/gran` and `wall/gran/region`: the classic
//! hooke, hooke/history, hertz/history (under LAMMPS 2021 their own normal law and the
//! shared classic tangential law; under 2025 coefficients of the one contact law,
//! [`classic_as_law`]) and `granular` (the one contact law with the wall as body j, under
//! the 2021, the corrected or the 2025 [`Variant`]); parsing of the `granular` model blocks.

use crate::diag::Diagnostic;
use crate::engine::physics::contact::classic as tangential;
use crate::engine::physics::contact::law::{
    self, tsuji_alpha_pow, Damping, Kinematics, Normal, PairCoeff, Roll, Slots, Step, Tangential,
    Twist, Variant,
};
use crate::engine::physics::pair::granular::coeff::{Dialect, ModelBlocks};
use crate::engine::setup::args;
use crate::engine::state::world::{WallLaw, World};
use crate::engine::version::{JkrForm, Semantics, TorqueAccumulation};
use crate::script::command::{Command, Word};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Classic {
    Hooke,
    HookeHistory,
    HertzHistory,
}

#[derive(Clone, Debug)]
pub(crate) struct GranularWall {
    /// The model and its coefficients, as pair granular stores them.
    pub(crate) c: PairCoeff,
    tangential_history: bool,
    slots: Slots,
    /// The 2021 wall law, or `-wall-law corrected` (module docs).
    law: Variant,
}

#[derive(Clone, Debug)]
pub(crate) enum Model {
    Classic {
        kind: Classic,
        kn: f64,
        kt: f64,
        gamman: f64,
        gammat: f64,
        xmu: f64,
        limit_damping: bool,
    },
    Granular(Box<GranularWall>),
}

impl Model {
    /// The interaction part of `fix wall/gran` / `wall/gran/region` (the words after the
    /// group and style); returns the model and the index of the next word.
    pub(crate) fn parse(
        cmd: &Command,
        world: &World,
        rest: &[Word],
    ) -> Result<(Model, usize), Diagnostic> {
        let style = rest
            .first()
            .ok_or_else(|| args::missing(cmd, "wall/gran interaction style"))?;
        let num = |k: usize, what: &str| -> Result<f64, Diagnostic> {
            let w = rest.get(k).ok_or_else(|| args::missing(cmd, what))?;
            args::float(w, what)
        };
        let mut k;
        let model = match style.text.as_str() {
            "hooke" | "hooke/history" | "hertz/history" => {
                let kind = match style.text.as_str() {
                    "hooke" => Classic::Hooke,
                    "hooke/history" => Classic::HookeHistory,
                    _ => Classic::HertzHistory,
                };
                let kn = num(1, "Kn")?;
                let kt = match rest.get(2) {
                    Some(w) if w.text == "NULL" => kn * 2.0 / 7.0,
                    _ => num(2, "Kt")?,
                };
                let gamman = num(3, "gamma_n")?;
                let mut gammat = match rest.get(4) {
                    Some(w) if w.text == "NULL" => 0.5 * gamman,
                    _ => num(4, "gamma_t")?,
                };
                let xmu = num(5, "xmu")?;
                let dw = rest.get(6).ok_or_else(|| args::missing(cmd, "dampflag"))?;
                let dampflag = args::int(dw, "dampflag")?;
                if dampflag == 0 {
                    gammat = 0.0;
                }
                if kn < 0.0
                    || kt < 0.0
                    || gamman < 0.0
                    || gammat < 0.0
                    || !(0.0..=10000.0).contains(&xmu)
                    || !(0..=1).contains(&dampflag)
                {
                    return Err(Diagnostic::error_at(
                        style.span,
                        "Illegal fix wall/gran command: coefficients out of range",
                    ));
                }
                let (mut kn, mut kt) = (kn, kt);
                if kind == Classic::HertzHistory {
                    kn /= world.units.nktv2p;
                    kt /= world.units.nktv2p;
                }
                k = 7;
                let mut limit_damping = false;
                if rest.get(k).map(|w| w.text.as_str()) == Some("limit_damping") {
                    limit_damping = true;
                    k += 1;
                }
                let sem = world.lammps.semantics();
                if sem.wall_classic_model {
                    let c = classic_as_law(kind, kn, kt, gamman, gammat, xmu, limit_damping);
                    Model::Granular(Box::new(GranularWall {
                        c,
                        tangential_history: kind != Classic::Hooke,
                        slots: Slots::default(),
                        law: Variant::WALL_2025.under(sem),
                    }))
                } else {
                    Model::Classic {
                        kind,
                        kn,
                        kt,
                        gamman,
                        gammat,
                        xmu,
                        limit_damping,
                    }
                }
            }
            "granular" => {
                k = 1;
                // 2025 §2.4: LAMMPS 2025's wall granular is pair granular's law.
                let sem = world.lammps.semantics();
                let corrected = world.wall_law == WallLaw::Corrected;
                let (g, next) = parse_granular(cmd, rest, k, corrected, sem)?;
                k = next;
                Model::Granular(Box::new(g))
            }
            _ => {
                return Err(args::unknown(
                    style,
                    "fix wall/gran",
                    &["hooke", "hooke/history", "hertz/history", "granular"],
                ))
            }
        };
        Ok((model, k))
    }

    /// (history values per contact, whether history is kept): FixWallGran's layout.
    pub(crate) fn history_layout(&self) -> (usize, bool) {
        match self {
            Model::Classic { kind, .. } => (3, *kind != Classic::Hooke),
            Model::Granular(g) => {
                let mut s = 3 * g.tangential_history as usize
                    + 3 * (g.c.roll != Roll::None) as usize
                    + (g.c.twist != Twist::None) as usize;
                if g.c.normal == Normal::Jkr {
                    s += 1;
                }
                if matches!(
                    g.c.tangential,
                    Tangential::MindlinRescale | Tangential::MindlinRescaleForce
                ) {
                    s += 1;
                }
                (s, true)
            }
        }
    }

    /// FixWallGran::init: the 2021 Tsuji conversion applied again at every init (the
    /// corrected law converted once, at parse time).
    pub(crate) fn init(&mut self) {
        if let Model::Granular(g) = self {
            if g.c.damping == Damping::Tsuji && g.law.tsuji_every_init {
                g.c.damp = tsuji_alpha_pow(g.c.damp);
            }
        }
    }

    /// JKR: the granular model with the JKR normal law (contacts reach beyond touching).
    pub(crate) fn is_jkr(&self) -> bool {
        matches!(self, Model::Granular(g) if g.c.normal == Normal::Jkr)
    }

    /// The contact reach for a sphere of this radius (radius + JKR pull-off distance);
    /// `rwall` is the wall's radius (0 for a plane), which LAMMPS 2025 folds into R_eff.
    pub(crate) fn reach(&self, radius: f64, rwall: f64) -> f64 {
        match self {
            Model::Granular(g) if g.c.normal == Normal::Jkr => {
                if g.law.sem.jkr_form == JkrForm::Lammps2025 {
                    let reff = if rwall == 0.0 {
                        radius
                    } else {
                        radius * rwall / (radius + rwall)
                    };
                    return g.law.jkr_reach(&g.c, radius, reff);
                }
                // 2021 adds the pull-off overlap (the contact outlives its physical end,
                // and the JKR radius solution can turn NaN); pair granular subtracts it.
                g.law.jkr_reach(&g.c, radius, radius)
            }
            _ => radius,
        }
    }

    /// The distance up to which wall/gran/region asks its region for surfaces. LAMMPS
    /// 2025 asks at radius + pulloff_distance(radius, 0), and a zero radius makes that
    /// pull-off 0, so a region never holds a JKR contact beyond touching.
    pub(crate) fn region_reach(&self, radius: f64) -> f64 {
        match self {
            Model::Granular(g) if g.law.sem.jkr_form == JkrForm::Lammps2025 => radius,
            _ => self.reach(radius, 0.0),
        }
    }

    /// One sphere/wall interaction (FixWallGran's hooke, hooke_history, hertz_history or
    /// granular): the force and the torque additions in LAMMPS's order.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn force(
        &self,
        rsq: f64,
        d: [f64; 3],
        vwall: [f64; 3],
        rwall: f64,
        v: [f64; 3],
        omega: [f64; 3],
        radius: f64,
        meff: f64,
        history: &mut [f64],
        history_update: bool,
        dt: f64,
    ) -> ([f64; 3], Torques) {
        match self {
            Model::Classic {
                kind,
                kn,
                kt,
                gamman,
                gammat,
                xmu,
                limit_damping,
            } => classic_force(
                *kind,
                *kn,
                *kt,
                *gamman,
                *gammat,
                *xmu,
                *limit_damping,
                rsq,
                d,
                vwall,
                rwall,
                v,
                omega,
                radius,
                meff,
                history,
                history_update,
                dt,
            ),
            Model::Granular(g) => granular_force(
                g,
                rsq,
                d,
                vwall,
                rwall,
                v,
                omega,
                radius,
                meff,
                history,
                history_update,
                dt,
            ),
        }
    }
}

/// `granular <model blocks>`: the keyword loop; stops at the wall style word.
pub(crate) fn parse_granular(
    cmd: &Command,
    rest: &[Word],
    mut k: usize,
    corrected: bool,
    sem: &'static Semantics,
) -> Result<(GranularWall, usize), Diagnostic> {
    let law = if sem.wall_granular_model {
        Variant::WALL_2025
    } else if corrected {
        Variant::WALL_CORRECTED
    } else {
        Variant::WALL_2021
    }
    .under(sem);
    let mut b = ModelBlocks::new(cmd, rest, Dialect::Wall(law));
    let mut limit_damping = false;
    while k < rest.len() {
        let w = &rest[k];
        k = match w.text.as_str() {
            "hooke" | "hertz" | "hertz/material" | "dmt" | "jkr" => b.normal(k)?,
            "damping" => b.damping(k)?,
            "tangential" => b.tangential(k)?,
            "rolling" => b.rolling(k)?,
            "twisting" => b.twisting(k)?,
            "limit_damping" => {
                limit_damping = true;
                k + 1
            }
            "xplane" | "yplane" | "zplane" | "zcylinder" | "region" => break,
            _ => {
                return Err(args::unknown(
                    w,
                    "fix wall/gran granular",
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
                        "limit_damping",
                        "xplane",
                        "yplane",
                        "zplane",
                        "zcylinder",
                    ],
                ))
            }
        };
    }
    b.check_cohesion(sem)?;
    let Some(c) = b.finish_wall(limit_damping) else {
        return Err(Diagnostic::error_at(
            cmd.name.span,
            "fix wall/gran granular needs a normal model and a tangential model",
        ));
    };
    let mut g = GranularWall {
        c,
        tangential_history: b.tangential_history,
        slots: Slots::default(),
        law,
    };
    if g.c.limit_damping && matches!(g.c.normal, Normal::Jkr | Normal::Dmt) {
        return Err(Diagnostic::error_at(
            cmd.name.span,
            "Illegal fix wall/gran command, cannot limit damping with JKR or DMT model",
        ));
    }
    if !g.law.tsuji_every_init && g.c.damping == Damping::Tsuji {
        g.c.damp = law::tsuji_alpha_in(sem, g.c.damp);
    }
    g.slots = wall_slots(&g);
    Ok((g, k))
}

/// A classic wall keyword as LAMMPS 2025 maps it onto the sub-models of the one law
/// (GranularModel::define_classic_model, 2025 §2): hooke = hooke + mass_velocity +
/// linear_nohistory, hooke/history = hooke + mass_velocity + linear_history_classic,
/// hertz/history = hertz + viscoelastic + mindlin_classic; the normal damping is γn and
/// the tangential damping the ratio γt/γn (so that x_γt·η_n = γt·m, times a for Hertz).
fn classic_as_law(
    kind: Classic,
    kn: f64,
    kt: f64,
    gamman: f64,
    gammat: f64,
    xmu: f64,
    limit_damping: bool,
) -> PairCoeff {
    let (normal, damping, tangential) = match kind {
        Classic::Hooke => (
            Normal::Hooke,
            Damping::MassVelocity,
            Tangential::LinearNoHistory,
        ),
        Classic::HookeHistory => (
            Normal::Hooke,
            Damping::MassVelocity,
            Tangential::LinearHistoryClassic,
        ),
        Classic::HertzHistory => (
            Normal::Hertz,
            Damping::Viscoelastic,
            Tangential::MindlinClassic,
        ),
    };
    PairCoeff {
        normal,
        damping,
        tangential,
        roll: Roll::None,
        twist: Twist::None,
        limit_damping,
        kn,
        damp: gamman,
        cohesion: 0.0,
        emod: 0.0,
        poiss: 0.0,
        emix: 0.0,
        // linear_nohistory has no spring
        kt: if kind == Classic::Hooke { 0.0 } else { kt },
        xgammat: gammat / gamman,
        mu: xmu,
        roll_coeffs: [0.0; 3],
        twist_coeffs: [0.0; 3],
        cutoff: -1.0,
    }
}

pub(crate) type Torques = [Option<[f64; 3]>; 3];

#[allow(clippy::too_many_arguments)]
fn classic_force(
    kind: Classic,
    kn: f64,
    kt: f64,
    gamman: f64,
    gammat: f64,
    xmu: f64,
    limit_damping: bool,
    rsq: f64,
    d: [f64; 3],
    vwall: [f64; 3],
    rwall: f64,
    v: [f64; 3],
    omega: [f64; 3],
    radius: f64,
    meff: f64,
    history: &mut [f64],
    history_update: bool,
    dt: f64,
) -> ([f64; 3], Torques) {
    let [dx, dy, dz] = d;
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / rsq;
    let vr1 = v[0] - vwall[0];
    let vr2 = v[1] - vwall[1];
    let vr3 = v[2] - vwall[2];
    let vnnr = vr1 * dx + vr2 * dy + vr3 * dz;
    let (vn1, vn2, vn3) = if kind == Classic::HertzHistory {
        (dx * vnnr / rsq, dy * vnnr / rsq, dz * vnnr / rsq)
    } else {
        (dx * vnnr * rsqinv, dy * vnnr * rsqinv, dz * vnnr * rsqinv)
    };
    let vt1 = vr1 - vn1;
    let vt2 = vr2 - vn2;
    let vt3 = vr3 - vn3;
    let wr1 = radius * omega[0] * rinv;
    let wr2 = radius * omega[1] * rinv;
    let wr3 = radius * omega[2] * rinv;
    let damp = meff * gamman * vnnr * rsqinv;
    let mut ccel = kn * (radius - r) * rinv - damp;
    let mut polyhertz = 1.0;
    if kind == Classic::HertzHistory {
        polyhertz = if rwall == 0.0 {
            ((radius - r) * radius).sqrt()
        } else {
            ((radius - r) * radius * rwall / (rwall + radius)).sqrt()
        };
        ccel *= polyhertz;
    }
    if limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }
    let vtr1 = vt1 - (dz * wr2 - dy * wr3);
    let vtr2 = vt2 - (dx * wr3 - dz * wr1);
    let vtr3 = vt3 - (dy * wr1 - dx * wr2);
    let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();
    let fnc = xmu * (ccel * r).abs();
    let vtr = [vtr1, vtr2, vtr3];
    let [fs1, fs2, fs3] = if kind == Classic::Hooke {
        tangential::no_history(vtr, vrel, meff, gammat, fnc)
    } else {
        tangential::history(
            history,
            d,
            rsqinv,
            vtr,
            kt,
            meff,
            gammat,
            (kind == Classic::HertzHistory).then_some(polyhertz),
            fnc,
            history_update,
            dt,
        )
    };
    let f = [dx * ccel + fs1, dy * ccel + fs2, dz * ccel + fs3];
    let tor1 = rinv * (dy * fs3 - dz * fs2);
    let tor2 = rinv * (dz * fs1 - dx * fs3);
    let tor3 = rinv * (dx * fs2 - dy * fs1);
    (
        f,
        [
            Some([-(radius * tor1), -(radius * tor2), -(radius * tor3)]),
            None,
            None,
        ],
    )
}

/// FixWallGran's granular model: the one contact law with the wall as body j (no
/// velocity but the wall's, no spin, R_eff = R or R·R_wall/(R + R_wall)).
#[allow(clippy::too_many_arguments)]
fn granular_force(
    g: &GranularWall,
    rsq: f64,
    d: [f64; 3],
    vwall: [f64; 3],
    rwall: f64,
    v: [f64; 3],
    omega: [f64; 3],
    radius: f64,
    meff: f64,
    history: &mut [f64],
    history_update: bool,
    dt: f64,
) -> ([f64; 3], Torques) {
    let h = history;
    let c = &g.c;
    let r = rsq.sqrt();
    let reff = if rwall == 0.0 {
        radius
    } else {
        radius * rwall / (radius + rwall)
    };
    let rinv = 1.0 / r;
    let n = [d[0] * rinv, d[1] * rinv, d[2] * rinv];
    let vr = [v[0] - vwall[0], v[1] - vwall[1], v[2] - vwall[2]];
    let wr = [radius * omega[0], radius * omega[1], radius * omega[2]];
    let (vnnr, vtr, vrel) = law::relative_velocity(n, vr, wr);
    let delta = radius - r;
    let mut coh = g.law.dmt_coh(c, rsq);
    if c.normal == Normal::Jkr {
        // slot 0 marks a JKR contact that has touched (post_force's pull-off rule)
        h[0] = 1.0;
    }
    let k = Kinematics {
        n,
        rinv,
        delta,
        reff,
        meff,
        vnnr,
        vtr,
        vrel,
        relrot: omega,
    };
    let step = Step {
        dt,
        update: history_update,
        probe: false,
    };
    let out = law::contact(
        &g.law,
        c,
        g.tangential_history,
        g.slots,
        &k,
        h,
        &mut coh,
        step,
    );
    let f = out.force(n);
    let [tor1, tor2, tor3] = out.tangential_torque(n);
    let arm = g.law.arm(radius, delta);
    let twist = (c.twist != Twist::None).then(|| out.twist_torque(n));
    let roll = (c.roll != Roll::None).then(|| out.roll_torque(n, reff));
    if g.law.sem.torque_accumulation == TorqueAccumulation::PerContactRollFirst {
        // 2025 §1.13: the contact's total (tangential, roll, twist) added once.
        let mut t = [-(arm * tor1), -(arm * tor2), -(arm * tor3)];
        for extra in [roll, twist].into_iter().flatten() {
            for d in 0..3 {
                t[d] += extra[d];
            }
        }
        return (f, [Some(t), None, None]);
    }
    (
        f,
        [
            Some([-(arm * tor1), -(arm * tor2), -(arm * tor3)]),
            twist,
            roll,
        ],
    )
}

/// History layout of a granular wall (FixWallGran::init): JKR's touch flag first, then
/// tangential, rolling, the rescale contact radius, twisting.
fn wall_slots(g: &GranularWall) -> Slots {
    let (th, rh, twh) = (
        g.tangential_history,
        g.c.roll != Roll::None,
        g.c.twist != Twist::None,
    );
    let mut slots = Slots {
        tangential: 0,
        roll: if rh && th { 3 } else { 0 },
        twist: if twh {
            3 * th as usize + 3 * rh as usize
        } else {
            0
        },
    };
    if g.c.normal == Normal::Jkr {
        slots.tangential += 1;
        slots.roll += 1;
        slots.twist += 1;
    }
    if g.c.tangential.rescale() {
        slots.roll += 1;
        slots.twist += 1;
    }
    slots
}
