//! `fix wall/gran` with LAMMPS 29 Sep 2021 semantics, bugs included (reference §8.1):
//! * material walls use E/(2(1−ν))·1.333333333333333 (not 1−ν², and a truncated 4/3);
//! * Mindlin NULL wall stiffness is (E/4)(2−ν)(1+ν) (no factor 8, multiplied);
//! * the Tsuji conversion is re-applied to the already converted value at every init;
//! * contact is r ≤ R (inclusive), R_eff = R (planes), m_eff = m_i, torque arm = R;
//! * JKR reaches R + δ_pulloff with a0 = cbrt(9πγR/(4E)) (R, not R²: reference §8.1 misses it);
//! * DMT's friction limit reads an unset surface energy, which is rsq in Debian's binary;
//! * `xplane lo hi` acts on the nearer plane only and both share one history;
//! * wiggle is lo + A − A·cos(ωΔt) with v = Aω·sin(ωΔt), time from fix creation.
//!
//! With `-wall-law corrected` (`WallLaw::Corrected`) the `granular` wall is instead a
//! particle of the same material with infinite radius and mass under pair granular's law:
//! E* = E/(2(1−ν²)) and k_n = (4/3)E*, Mindlin NULL k_t = 8G* = 8·E/(4(2−ν)(1+ν)) (both
//! with pair granular's own mixing functions, so a wall and a frozen huge sphere agree), the
//! Tsuji conversion applied once (pair granular's evaluation), the torque arm R − δ/2, and
//! JKR's pull-off reach R − δ_pulloff with a0 = cbrt(9πγR²/(4E)) (2021: R + δ_pulloff with
//! R in place of R², so a wall contact outlives its end and can turn NaN), and DMT's friction
//! limit |F_ne| (pair granular 2021 reads its unset pull-off term as 0).
//! The classic styles (hooke, hooke/history, hertz/history) have no such bugs and are the
//! same under both laws; the geometry rules above (r ≤ R, nearer plane) are kept.

use super::args;
use super::granular::{
    mix_stiffness_e, mix_stiffness_g, tsuji_alpha, Damping, Normal, Roll, Tangential, Twist,
    FOURTHIRDS,
};
use super::libm::cbrt;
use crate::command::{Command, Word};
use crate::diag::Diagnostic;
use crate::engine::system::Atoms;
use crate::engine::world::{WallLaw, World};

const PI: f64 = std::f64::consts::PI;
const PI27SQ: f64 = 266.479_318_829_412_65;
const THREEROOT3: f64 = 5.196_152_422_706_632;
const SIXROOT6: f64 = 14.696_938_456_699_067;
const INVROOT6: f64 = 0.408_248_290_463_863_1;
/// The wall's own (truncated) constants.
const FOURTHIRDS_WALL: f64 = 1.333333333333333;
/// LAMMPS writes 2π as the literal 6.28318530717959 here, which is not `TAU`.
#[allow(clippy::approx_constant)]
const TWOPI_WALL: f64 = 6.28318530717959;
const THREEQUARTERS: f64 = 0.75;
const TWOTHIRDS: f64 = 2.0 / 3.0;
const EPSILON: f64 = 1e-10;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Classic {
    Hooke,
    HookeHistory,
    HertzHistory,
}

#[derive(Clone, Debug)]
pub(super) struct GranularWall {
    normal: Normal,
    damping: Damping,
    tangential: Tangential,
    roll: Roll,
    twist: Twist,
    limit_damping: bool,
    normal_coeffs: [f64; 4],
    tangential_coeffs: [f64; 3],
    roll_coeffs: [f64; 3],
    twist_coeffs: [f64; 3],
    tangential_history: bool,
    tangential_index: usize,
    roll_index: usize,
    twist_index: usize,
    /// `-wall-law corrected` (module docs).
    corrected: bool,
}

#[derive(Clone, Debug)]
pub(super) enum Model {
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

#[derive(Clone, Copy, Debug, PartialEq)]
enum Geometry {
    /// axis 0/1/2, lo, hi (±1e20 for NULL).
    Plane(usize, f64, f64),
    ZCylinder(f64),
}

#[derive(Clone, Debug)]
pub struct WallGran {
    model: Model,
    geometry: Geometry,
    /// (axis, amplitude, ω)
    wiggle: Option<(usize, f64, f64)>,
    /// (axis, velocity)
    shear: Option<(usize, f64)>,
    time_origin: i64,
    dt: f64,
    size_history: usize,
    use_history: bool,
    /// Per-atom history in local order, and the tags it belongs to.
    history: Vec<f64>,
    history_tags: Vec<i64>,
}

const BIG: f64 = 1.0e20;

fn wall_tsuji(cor: f64) -> f64 {
    // The wall uses pow(); black_box keeps LLVM from expanding the constant powers into
    // multiplications (glibc's pow rounds differently from repeated products). GCC folds
    // only pow(x, 2) = x·x, which is exact either way.
    let p = |k: f64| cor.powf(std::hint::black_box(k));
    1.2728 - 4.2783 * cor + 11.087 * (cor * cor) - 22.348 * p(3.0) + 27.467 * p(4.0)
        - 18.022 * p(5.0)
        + 4.8218 * p(6.0)
}

impl Model {
    /// The interaction part of `fix wall/gran` / `wall/gran/region` (the words after the
    /// group and style); returns the model and the index of the next word.
    pub(super) fn parse(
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
            "granular" => {
                k = 1;
                let corrected = world.wall_law == WallLaw::Corrected;
                let (g, next) = WallGran::parse_granular(cmd, rest, k, corrected)?;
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
    pub(super) fn history_layout(&self) -> (usize, bool) {
        match self {
            Model::Classic { kind, .. } => (3, *kind != Classic::Hooke),
            Model::Granular(g) => {
                let mut s = 3 * g.tangential_history as usize
                    + 3 * (g.roll != Roll::None) as usize
                    + (g.twist != Twist::None) as usize;
                if g.normal == Normal::Jkr {
                    s += 1;
                }
                if matches!(
                    g.tangential,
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
    pub(super) fn init(&mut self) {
        if let Model::Granular(g) = self {
            if g.damping == Damping::Tsuji && !g.corrected {
                g.normal_coeffs[1] = wall_tsuji(g.normal_coeffs[1]);
            }
        }
    }

    /// JKR: the granular model with the JKR normal law (contacts reach beyond touching).
    pub(super) fn is_jkr(&self) -> bool {
        matches!(self, Model::Granular(g) if g.normal == Normal::Jkr)
    }

    /// The contact reach for a sphere of this radius (radius + JKR pull-off distance).
    pub(super) fn reach(&self, radius: f64) -> f64 {
        match self {
            // 2021 adds the pull-off overlap (the contact outlives its physical end, and
            // the JKR radius solution can turn NaN); pair granular subtracts it.
            Model::Granular(g) if g.normal == Normal::Jkr && g.corrected => {
                radius - WallGran::pulloff_distance(g, radius)
            }
            Model::Granular(g) if g.normal == Normal::Jkr => {
                radius + WallGran::pulloff_distance(g, radius)
            }
            _ => radius,
        }
    }

    /// One sphere/wall interaction (FixWallGran's hooke, hooke_history, hertz_history or
    /// granular): the force and the torque additions in LAMMPS's order.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn force(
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

impl WallGran {
    pub fn parse(cmd: &Command, world: &World, rest: &[Word]) -> Result<WallGran, Diagnostic> {
        let (model, mut k) = Model::parse(cmd, world, rest)?;
        let num = |k: usize, what: &str| -> Result<f64, Diagnostic> {
            let w = rest.get(k).ok_or_else(|| args::missing(cmd, what))?;
            args::float(w, what)
        };
        let wsw = rest
            .get(k)
            .ok_or_else(|| args::missing(cmd, "wall style (xplane, yplane, zplane, zcylinder)"))?;
        let bound = |k: usize, what: &str, null: f64| -> Result<f64, Diagnostic> {
            match rest.get(k) {
                Some(w) if w.text == "NULL" => Ok(null),
                _ => num(k, what),
            }
        };
        let geometry = match wsw.text.as_str() {
            "xplane" | "yplane" | "zplane" => {
                let axis = (wsw.text.as_bytes()[0] - b'x') as usize;
                let lo = bound(k + 1, "lo", -BIG)?;
                let hi = bound(k + 2, "hi", BIG)?;
                k += 3;
                Geometry::Plane(axis, lo, hi)
            }
            "zcylinder" => {
                let r = num(k + 1, "cylinder radius")?;
                k += 2;
                Geometry::ZCylinder(r)
            }
            "region" => {
                return Err(Diagnostic::error_at(
                    wsw.span,
                    "fix wall/gran region is not supported yet",
                ))
            }
            _ => {
                return Err(args::unknown(
                    wsw,
                    "fix wall/gran",
                    &["xplane", "yplane", "zplane", "zcylinder", "region"],
                ))
            }
        };
        let axis_of = |w: Option<&Word>| -> Result<usize, Diagnostic> {
            let w = w.ok_or_else(|| args::missing(cmd, "x, y or z"))?;
            match w.text.as_str() {
                "x" => Ok(0),
                "y" => Ok(1),
                "z" => Ok(2),
                _ => Err(args::unknown(w, "fix wall/gran", &["x", "y", "z"])),
            }
        };
        let mut wiggle = None;
        let mut shear = None;
        while k < rest.len() {
            let w = &rest[k];
            match w.text.as_str() {
                "wiggle" => {
                    let axis = axis_of(rest.get(k + 1))?;
                    let amp = num(k + 2, "wiggle amplitude")?;
                    let period = num(k + 3, "wiggle period")?;
                    wiggle = Some((axis, amp, 2.0 * PI / period));
                    k += 4;
                }
                "shear" => {
                    let axis = axis_of(rest.get(k + 1))?;
                    let v = num(k + 2, "shear velocity")?;
                    shear = Some((axis, v));
                    k += 3;
                }
                "contacts" => {
                    return Err(Diagnostic::error_at(
                        w.span,
                        "fix wall/gran contacts (per-atom output) is not supported yet",
                    ))
                }
                _ => {
                    return Err(args::unknown(
                        w,
                        "fix wall/gran",
                        &["wiggle", "shear", "contacts"],
                    ))
                }
            }
        }
        let dom = world.domain.as_ref().ok_or_else(|| {
            Diagnostic::error_at(
                cmd.name.span,
                "Fix command before simulation box is defined",
            )
        })?;
        let periodic_bad = match geometry {
            Geometry::Plane(a, _, _) => dom.periodic(a),
            Geometry::ZCylinder(_) => dom.periodic(0) || dom.periodic(1),
        };
        if periodic_bad {
            return Err(Diagnostic::error_at(
                wsw.span,
                "Cannot use wall in periodic dimension",
            ));
        }
        if wiggle.is_some() && shear.is_some() {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Cannot wiggle and shear fix wall/gran",
            ));
        }
        if let (Some((a, _, _)), Geometry::ZCylinder(_)) = (wiggle, geometry) {
            if a != 2 {
                return Err(Diagnostic::error_at(
                    cmd.name.span,
                    "Invalid wiggle direction for fix wall/gran",
                ));
            }
        }
        if let (Some((a, _)), Geometry::Plane(p, _, _)) = (shear, geometry) {
            if a == p {
                return Err(Diagnostic::error_at(
                    cmd.name.span,
                    "Invalid shear direction for fix wall/gran",
                ));
            }
        }
        let (size_history, use_history) = model.history_layout();
        Ok(WallGran {
            model,
            geometry,
            wiggle,
            shear,
            time_origin: world.ntimestep,
            dt: world.dt,
            size_history,
            use_history,
            history: vec![0.0; size_history * world.atoms.len()],
            history_tags: world.atoms.tag.clone(),
        })
    }

    fn parse_granular(
        cmd: &Command,
        rest: &[Word],
        mut k: usize,
        corrected: bool,
    ) -> Result<(GranularWall, usize), Diagnostic> {
        let num = |k: usize, what: &str| -> Result<f64, Diagnostic> {
            let w = rest.get(k).ok_or_else(|| args::missing(cmd, what))?;
            args::float(w, what)
        };
        let mut g = GranularWall {
            normal: Normal::Hooke,
            damping: Damping::Viscoelastic,
            tangential: Tangential::LinearNoHistory,
            roll: Roll::None,
            twist: Twist::None,
            limit_damping: false,
            normal_coeffs: [0.0; 4],
            tangential_coeffs: [0.0; 3],
            roll_coeffs: [0.0; 3],
            twist_coeffs: [0.0; 3],
            tangential_history: false,
            tangential_index: 0,
            roll_index: 0,
            twist_index: 0,
            corrected,
        };
        let (mut have_normal, mut have_tangential) = (false, false);
        let mut material: Option<(f64, f64)> = None;
        while k < rest.len() {
            let w = &rest[k];
            match w.text.as_str() {
                "hooke" | "hertz" => {
                    g.normal = if w.text == "hooke" {
                        Normal::Hooke
                    } else {
                        Normal::Hertz
                    };
                    g.normal_coeffs[0] = num(k + 1, "kn")?;
                    g.normal_coeffs[1] = num(k + 2, "the normal damping")?;
                    have_normal = true;
                    k += 3;
                }
                "hertz/material" | "dmt" | "jkr" => {
                    g.normal = match w.text.as_str() {
                        "hertz/material" => Normal::HertzMaterial,
                        "dmt" => Normal::Dmt,
                        _ => Normal::Jkr,
                    };
                    let e = num(k + 1, "Young's modulus E")?;
                    g.normal_coeffs[1] = num(k + 2, "the normal damping")?;
                    let nu = num(k + 3, "Poisson's ratio")?;
                    g.normal_coeffs[0] = if corrected {
                        FOURTHIRDS * mix_stiffness_e(e, e, nu, nu)
                    } else {
                        // 2021 wall bug: (1 - ν), not (1 - ν²); truncated 4/3.
                        e / (2.0 * (1.0 - nu)) * FOURTHIRDS_WALL
                    };
                    g.normal_coeffs[2] = nu;
                    material = Some((e, nu));
                    k += 4;
                    if g.normal != Normal::HertzMaterial {
                        g.normal_coeffs[3] = num(k, "the surface energy")?;
                        k += 1;
                    }
                    have_normal = true;
                }
                "damping" => {
                    let m = rest
                        .get(k + 1)
                        .ok_or_else(|| args::missing(cmd, "damping model"))?;
                    g.damping = match m.text.as_str() {
                        "velocity" => Damping::Velocity,
                        "mass_velocity" => Damping::MassVelocity,
                        "viscoelastic" => Damping::Viscoelastic,
                        "tsuji" => Damping::Tsuji,
                        _ => {
                            return Err(args::unknown(
                                m,
                                "fix wall/gran (damping model)",
                                &["velocity", "mass_velocity", "viscoelastic", "tsuji"],
                            ))
                        }
                    };
                    k += 2;
                }
                "tangential" => {
                    let m = rest
                        .get(k + 1)
                        .ok_or_else(|| args::missing(cmd, "tangential model"))?;
                    g.tangential = match m.text.as_str() {
                        "linear_nohistory" => Tangential::LinearNoHistory,
                        "linear_history" => Tangential::LinearHistory,
                        "mindlin" => Tangential::Mindlin,
                        "mindlin_rescale" => Tangential::MindlinRescale,
                        "mindlin/force" => Tangential::MindlinForce,
                        "mindlin_rescale/force" => Tangential::MindlinRescaleForce,
                        _ => {
                            return Err(args::unknown(
                                m,
                                "fix wall/gran (tangential model)",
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
                    have_tangential = true;
                    if g.tangential == Tangential::LinearNoHistory {
                        g.tangential_coeffs[0] = 0.0;
                        g.tangential_coeffs[1] = num(k + 2, "x_gammat")?;
                        g.tangential_coeffs[2] = num(k + 3, "the friction coefficient")?;
                        k += 4;
                    } else {
                        let ktw = rest.get(k + 2).ok_or_else(|| args::missing(cmd, "kt"))?;
                        let mindlin = !matches!(g.tangential, Tangential::LinearHistory);
                        if mindlin && ktw.text == "NULL" {
                            if matches!(g.normal, Normal::Hooke | Normal::Hertz) && have_normal {
                                return Err(Diagnostic::error_at(ktw.span, "NULL setting for Mindlin tangential stiffness requires a normal contact model that specifies material properties"));
                            }
                            let Some((e, nu)) = material else {
                                return Err(Diagnostic::error_at(ktw.span, "fix wall/gran: give the material normal model before `tangential ... NULL` (LAMMPS would read an unset modulus)"));
                            };
                            g.tangential_coeffs[0] = if corrected {
                                8.0 * mix_stiffness_g(e, e, nu, nu)
                            } else {
                                // 2021 wall bug: multiplied by (2−ν)(1+ν), no factor 8.
                                e / 4.0 * (2.0 - nu) * (1.0 + nu)
                            };
                        } else {
                            g.tangential_coeffs[0] = args::float(ktw, "kt")?;
                        }
                        g.tangential_history = true;
                        g.tangential_coeffs[1] = num(k + 3, "x_gammat")?;
                        g.tangential_coeffs[2] = num(k + 4, "the friction coefficient")?;
                        k += 5;
                    }
                }
                "rolling" => {
                    let m = rest
                        .get(k + 1)
                        .ok_or_else(|| args::missing(cmd, "rolling model"))?;
                    match m.text.as_str() {
                        "none" => {
                            g.roll = Roll::None;
                            k += 2;
                        }
                        "sds" => {
                            g.roll = Roll::Sds;
                            for c in 0..3 {
                                g.roll_coeffs[c] = num(k + 2 + c, "rolling coefficient")?;
                            }
                            k += 5;
                        }
                        _ => {
                            return Err(args::unknown(
                                m,
                                "fix wall/gran (rolling model)",
                                &["none", "sds"],
                            ))
                        }
                    }
                }
                "twisting" => {
                    let m = rest
                        .get(k + 1)
                        .ok_or_else(|| args::missing(cmd, "twisting model"))?;
                    match m.text.as_str() {
                        "none" => {
                            g.twist = Twist::None;
                            k += 2;
                        }
                        "marshall" => {
                            g.twist = Twist::Marshall;
                            k += 2;
                        }
                        "sds" => {
                            g.twist = Twist::Sds;
                            for c in 0..3 {
                                g.twist_coeffs[c] = num(k + 2 + c, "twisting coefficient")?;
                            }
                            k += 5;
                        }
                        _ => {
                            return Err(args::unknown(
                                m,
                                "fix wall/gran (twisting model)",
                                &["none", "marshall", "sds"],
                            ))
                        }
                    }
                }
                "limit_damping" => {
                    g.limit_damping = true;
                    k += 1;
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
            }
        }
        if !have_normal || !have_tangential {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "fix wall/gran granular needs a normal model and a tangential model",
            ));
        }
        if g.limit_damping && matches!(g.normal, Normal::Jkr | Normal::Dmt) {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Illegal fix wall/gran command, cannot limit damping with JKR or DMT model",
            ));
        }
        if corrected && g.damping == Damping::Tsuji {
            g.normal_coeffs[1] = tsuji_alpha(g.normal_coeffs[1]);
        }
        // History layout (FixWallGran::init).
        let (th, rh, twh) = (
            g.tangential_history,
            g.roll != Roll::None,
            g.twist != Twist::None,
        );
        g.tangential_index = 0;
        g.roll_index = if rh {
            if th {
                3
            } else {
                0
            }
        } else {
            0
        };
        g.twist_index = if twh {
            3 * th as usize + 3 * rh as usize
        } else {
            0
        };
        if g.normal == Normal::Jkr {
            g.tangential_index += 1;
            g.roll_index += 1;
            g.twist_index += 1;
        }
        if matches!(
            g.tangential,
            Tangential::MindlinRescale | Tangential::MindlinRescaleForce
        ) {
            g.roll_index += 1;
            g.twist_index += 1;
        }
        Ok((g, k))
    }

    /// `FixWallGran::init`: dt, and the 2021 Tsuji conversion applied again.
    pub fn init(&mut self, world: &World) {
        self.dt = world.dt;
        self.model.init();
        // Carry per-atom history across changes of the atom set by tag.
        if self.history_tags != world.atoms.tag {
            let n = self.size_history;
            let mut by_tag = std::collections::HashMap::new();
            for (k, t) in self.history_tags.iter().enumerate() {
                if let Some(h) = self.history.get(k * n..k * n + n) {
                    by_tag.insert(*t, h.to_vec());
                }
            }
            self.history.clear();
            for t in &world.atoms.tag {
                match by_tag.get(t) {
                    Some(h) => self.history.extend_from_slice(h),
                    None => self.history.extend(std::iter::repeat_n(0.0, n)),
                }
            }
            self.history_tags = world.atoms.tag.clone();
        }
    }

    /// Atoms appended after the known ones start with zero history.
    pub fn atoms_added(&mut self, tags: &[i64]) {
        let from = self.history_tags.len().min(tags.len());
        self.history_tags.extend_from_slice(&tags[from..]);
        self.history
            .resize(self.history_tags.len() * self.size_history, 0.0);
    }

    /// (time origin, per-atom history, its tags) for a restart file (restart.rs).
    pub(crate) fn restart_state(&self) -> (i64, &[f64], &[i64]) {
        (self.time_origin, &self.history, &self.history_tags)
    }

    /// Restore [`WallGran::restart_state`]; `init` remaps the history by tags.
    pub(crate) fn set_restart_state(&mut self, origin: Option<i64>, h: &[f64], tags: &[i64]) {
        if let Some(t) = origin {
            self.time_origin = t;
        }
        self.history = h.to_vec();
        self.history_tags = tags.to_vec();
    }

    /// New atom IDs in the current local order: the history stays with the atoms.
    pub fn retag(&mut self, tags: &[i64]) {
        if self.history_tags.len() == tags.len() {
            self.history_tags = tags.to_vec();
        }
    }

    pub fn permute(&mut self, perm: &[usize]) {
        let n = self.size_history;
        let old = std::mem::take(&mut self.history);
        let old_tags = std::mem::take(&mut self.history_tags);
        for &i in perm {
            match old.get(i * n..i * n + n) {
                Some(h) => self.history.extend_from_slice(h),
                None => self.history.extend(std::iter::repeat_n(0.0, n)),
            }
            self.history_tags
                .push(old_tags.get(i).copied().unwrap_or(0));
        }
    }

    fn pulloff_distance(g: &GranularWall, radius: f64) -> f64 {
        let coh = g.normal_coeffs[3];
        let e = g.normal_coeffs[0] * THREEQUARTERS;
        // 2021 has R where JKR's a0 = cbrt(9πγR²/(4E)) needs R² (pair granular has R²).
        let a = if g.corrected {
            cbrt(9.0 * PI * coh * (radius * radius) / (4.0 * e))
        } else {
            cbrt(9.0 * PI * coh * radius / (4.0 * e))
        };
        a * a / radius - 2.0 * (PI * coh * a / e).sqrt()
    }

    /// post_force (and setup): wall forces on the group's atoms.
    pub fn post_force(&mut self, atoms: &mut Atoms, group_bit: u32, ntimestep: i64, setup: bool) {
        let history_update = !setup;
        let n = atoms.len();
        let nh = self.size_history;
        if self.history.len() != n * nh {
            self.history.resize(n * nh, 0.0);
            self.history_tags = atoms.tag.clone();
        }
        let (mut wlo, mut whi, cylradius, wallaxis) = match self.geometry {
            Geometry::Plane(a, lo, hi) => (lo, hi, 0.0, Some(a)),
            Geometry::ZCylinder(r) => (0.0, 0.0, r, None),
        };
        let mut vwall0 = [0.0f64; 3];
        if let Some((axis, amplitude, omega)) = self.wiggle {
            let arg = omega * (ntimestep - self.time_origin) as f64 * self.dt;
            if wallaxis == Some(axis) {
                wlo = wlo + amplitude - amplitude * arg.cos();
                whi = whi + amplitude - amplitude * arg.cos();
            }
            vwall0[axis] = amplitude * omega * arg.sin();
        } else if let Some((axis, v)) = self.shear {
            vwall0[axis] = v;
        }
        let mut rwall = 0.0;
        for i in 0..n {
            if atoms.mask[i] & group_bit == 0 {
                continue;
            }
            let x = atoms.x[i];
            let radius = atoms.radius[i];
            let (mut dx, mut dy, mut dz) = (0.0, 0.0, 0.0);
            let mut vwall = vwall0;
            match self.geometry {
                Geometry::Plane(a, _, _) => {
                    let del1 = x[a] - wlo;
                    let del2 = whi - x[a];
                    let d = if del1 < del2 { del1 } else { -del2 };
                    match a {
                        0 => dx = d,
                        1 => dy = d,
                        _ => dz = d,
                    }
                }
                Geometry::ZCylinder(_) => {
                    let delxy = (x[0] * x[0] + x[1] * x[1]).sqrt();
                    let delr = cylradius - delxy;
                    if delr > radius {
                        dz = cylradius;
                        rwall = 0.0;
                    } else {
                        dx = -delr / delxy * x[0];
                        dy = -delr / delxy * x[1];
                        rwall = if delxy < cylradius {
                            -2.0 * cylradius
                        } else {
                            2.0 * cylradius
                        };
                        if let Some((axis, vshear)) = self.shear {
                            if axis != 2 {
                                // LAMMPS accumulates into the shared wall velocity.
                                vwall0[0] += vshear * x[1] / delxy;
                                vwall0[1] += -vshear * x[0] / delxy;
                                vwall0[2] = 0.0;
                                vwall = vwall0;
                            }
                        }
                    }
                }
            }
            let rsq = dx * dx + dy * dy + dz * dz;
            let h = &mut self.history[i * nh..i * nh + nh];
            let rad = self.model.reach(radius);
            if rsq > rad * rad {
                if self.use_history {
                    h.fill(0.0);
                }
                continue;
            }
            if let Model::Granular(g) = &self.model {
                if g.normal == Normal::Jkr
                    && h.first().copied() == Some(0.0)
                    && rsq > radius * radius
                {
                    h.fill(0.0);
                    continue;
                }
            }
            let meff = atoms.rmass[i];
            let d = [dx, dy, dz];
            let (v, omega) = (atoms.v[i], atoms.omega[i]);
            let (f, t) = self.model.force(
                rsq,
                d,
                vwall,
                rwall,
                v,
                omega,
                radius,
                meff,
                h,
                history_update,
                self.dt,
            );
            for c in 0..3 {
                atoms.f[i][c] += f[c];
            }
            // Torque contributions are applied in LAMMPS's order inside the model
            // functions; `t` holds the sequence of additions.
            for add in t.iter().flatten() {
                for c in 0..3 {
                    atoms.torque[i][c] += add[c];
                }
            }
        }
    }
}

pub(super) type Torques = [Option<[f64; 3]>; 3];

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
    let (mut fs1, mut fs2, mut fs3);
    if kind == Classic::Hooke {
        let fnc = xmu * (ccel * r).abs();
        let fs = meff * gammat * vrel;
        let ft = if vrel != 0.0 { fnc.min(fs) / vrel } else { 0.0 };
        fs1 = -ft * vtr1;
        fs2 = -ft * vtr2;
        fs3 = -ft * vtr3;
    } else {
        let h = history;
        if history_update {
            h[0] += vtr1 * dt;
            h[1] += vtr2 * dt;
            h[2] += vtr3 * dt;
        }
        let shrmag = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
        let mut rsht = h[0] * dx + h[1] * dy + h[2] * dz;
        rsht *= rsqinv;
        if history_update {
            h[0] -= rsht * dx;
            h[1] -= rsht * dy;
            h[2] -= rsht * dz;
        }
        if kind == Classic::HertzHistory {
            fs1 = -polyhertz * (kt * h[0] + meff * gammat * vtr1);
            fs2 = -polyhertz * (kt * h[1] + meff * gammat * vtr2);
            fs3 = -polyhertz * (kt * h[2] + meff * gammat * vtr3);
        } else {
            fs1 = -(kt * h[0] + meff * gammat * vtr1);
            fs2 = -(kt * h[1] + meff * gammat * vtr2);
            fs3 = -(kt * h[2] + meff * gammat * vtr3);
        }
        let fs = (fs1 * fs1 + fs2 * fs2 + fs3 * fs3).sqrt();
        let fnc = xmu * (ccel * r).abs();
        if fs > fnc {
            if shrmag != 0.0 {
                h[0] = (fnc / fs) * (h[0] + meff * gammat * vtr1 / kt) - meff * gammat * vtr1 / kt;
                h[1] = (fnc / fs) * (h[1] + meff * gammat * vtr2 / kt) - meff * gammat * vtr2 / kt;
                h[2] = (fnc / fs) * (h[2] + meff * gammat * vtr3 / kt) - meff * gammat * vtr3 / kt;
                fs1 *= fnc / fs;
                fs2 *= fnc / fs;
                fs3 *= fnc / fs;
            } else {
                fs1 = 0.0;
                fs2 = 0.0;
                fs3 = 0.0;
            }
        }
    }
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
    let r = rsq.sqrt();
    let mut e = g.normal_coeffs[0];
    let reff = if rwall == 0.0 {
        radius
    } else {
        radius * rwall / (radius + rwall)
    };
    let rinv = 1.0 / r;
    let nx = d[0] * rinv;
    let ny = d[1] * rinv;
    let nz = d[2] * rinv;
    let vr1 = v[0] - vwall[0];
    let vr2 = v[1] - vwall[1];
    let vr3 = v[2] - vwall[2];
    let vnnr = vr1 * nx + vr2 * ny + vr3 * nz;
    let vn1 = nx * vnnr;
    let vn2 = ny * vnnr;
    let vn3 = nz * vnnr;
    let delta = radius - r;
    let dr = delta * reff;
    let a;
    let knfac;
    let mut fne;
    // DMT's F_ncrit reads a surface energy LAMMPS 2021 assigns only for JKR. The pair style
    // reads 0 there; Debian's wall code reads what its register holds, which is rsq (the
    // call's first argument; found in the binary's disassembly, matched bit for bit). The
    // corrected law reads 0, as pair granular does.
    let mut coh = if g.normal == Normal::Dmt && !g.corrected {
        rsq
    } else {
        0.0
    };
    if g.normal == Normal::Jkr {
        h[0] = 1.0;
        e *= THREEQUARTERS;
        let r2 = reff * reff;
        coh = g.normal_coeffs[3];
        let dr2 = dr * dr;
        let t0 = coh * coh * r2 * r2 * e;
        let t1 = PI27SQ * t0;
        let t2 = 8.0 * dr * dr2 * e * e * e;
        let t3 = 4.0 * dr2 * e;
        let sqrt1 = if 0.0 > t0 * (t1 + 2.0 * t2) {
            0.0
        } else {
            t0 * (t1 + 2.0 * t2)
        };
        let t4 = cbrt(t1 + t2 + THREEROOT3 * PI * sqrt1.sqrt());
        let t5 = t3 / t4 + t4 / e;
        let s2 = 2.0 * dr + t5;
        let sqrt2 = if 0.0 > s2 { 0.0 } else { s2 };
        let t6 = sqrt2.sqrt();
        let s3 = 4.0 * dr - t5 + SIXROOT6 * coh * PI * r2 / (e * t6);
        let sqrt3 = if 0.0 > s3 { 0.0 } else { s3 };
        a = INVROOT6 * (t6 + sqrt3.sqrt());
        let a2 = a * a;
        knfac = g.normal_coeffs[0] * a;
        fne = knfac * a2 / reff - TWOPI_WALL * a2 * (4.0 * coh * e / (PI * a)).sqrt();
    } else {
        let mut k = e;
        a = dr.sqrt();
        fne = k * delta;
        if g.normal != Normal::Hooke {
            fne *= a;
            k *= a;
        }
        knfac = k;
        if g.normal == Normal::Dmt {
            fne -= 4.0 * PI * g.normal_coeffs[3] * reff;
        }
    }
    let damp_normal = match g.damping {
        Damping::Velocity => 1.0,
        Damping::MassVelocity => meff,
        Damping::Viscoelastic => a * meff,
        Damping::Tsuji => (meff * knfac).sqrt(),
    };
    let damp_normal_prefactor = g.normal_coeffs[1] * damp_normal;
    let fdamp = -damp_normal_prefactor * vnnr;
    let mut fntot = fne + fdamp;
    if g.limit_damping && fntot < 0.0 {
        fntot = 0.0;
    }
    let vt1 = vr1 - vn1;
    let vt2 = vr2 - vn2;
    let vt3 = vr3 - vn3;
    let wr1 = radius * omega[0];
    let wr2 = radius * omega[1];
    let wr3 = radius * omega[2];
    let vtr1 = vt1 - (nz * wr2 - ny * wr3);
    let vtr2 = vt2 - (nx * wr3 - nz * wr1);
    let vtr3 = vt3 - (ny * wr1 - nx * wr2);
    let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();
    let fncrit = match g.normal {
        Normal::Jkr => (fne + 2.0 * (3.0 * PI * coh * reff)).abs(),
        Normal::Dmt => (fne + 2.0 * (4.0 * PI * coh * reff)).abs(),
        _ => fntot.abs(),
    };
    let mut k_tangential = g.tangential_coeffs[0];
    let damp_tangential = g.tangential_coeffs[1] * damp_normal_prefactor;
    let fscrit = g.tangential_coeffs[2] * fncrit;
    let (t0, t1, t2) = (
        g.tangential_index,
        g.tangential_index + 1,
        g.tangential_index + 2,
    );
    let tm = g.tangential;
    let displacement = matches!(
        tm,
        Tangential::LinearHistory | Tangential::Mindlin | Tangential::MindlinRescale
    );
    let rescale = matches!(
        tm,
        Tangential::MindlinRescale | Tangential::MindlinRescaleForce
    );
    let (mut fs1, mut fs2, mut fs3);
    if g.tangential_history {
        if matches!(tm, Tangential::Mindlin | Tangential::MindlinForce) {
            k_tangential *= a;
        } else if rescale {
            k_tangential *= a;
            if a < h[t2 + 1] {
                let factor = a / h[t2 + 1];
                h[t0] *= factor;
                h[t1] *= factor;
                h[t2] *= factor;
            }
        }
        if history_update {
            let rsht = h[t0] * nx + h[t1] * ny + h[t2] * nz;
            let frameupdate = if matches!(
                tm,
                Tangential::MindlinForce | Tangential::MindlinRescaleForce
            ) {
                rsht.abs() > EPSILON * fscrit
            } else {
                rsht.abs() * k_tangential > EPSILON * fscrit
            };
            if frameupdate {
                let shrmag = (h[t0] * h[t0] + h[t1] * h[t1] + h[t2] * h[t2]).sqrt();
                h[t0] -= rsht * nx;
                h[t1] -= rsht * ny;
                h[t2] -= rsht * nz;
                let prjmag = (h[t0] * h[t0] + h[t1] * h[t1] + h[t2] * h[t2]).sqrt();
                let scalefac = if prjmag > 0.0 { shrmag / prjmag } else { 0.0 };
                h[t0] *= scalefac;
                h[t1] *= scalefac;
                h[t2] *= scalefac;
            }
            if displacement {
                h[t0] += vtr1 * dt;
                h[t1] += vtr2 * dt;
                h[t2] += vtr3 * dt;
            } else {
                h[t0] -= k_tangential * vtr1 * dt;
                h[t1] -= k_tangential * vtr2 * dt;
                h[t2] -= k_tangential * vtr3 * dt;
            }
            if rescale {
                h[t2 + 1] = a;
            }
        }
        if displacement {
            fs1 = -k_tangential * h[t0] - damp_tangential * vtr1;
            fs2 = -k_tangential * h[t1] - damp_tangential * vtr2;
            fs3 = -k_tangential * h[t2] - damp_tangential * vtr3;
        } else {
            fs1 = h[t0] - damp_tangential * vtr1;
            fs2 = h[t1] - damp_tangential * vtr2;
            fs3 = h[t2] - damp_tangential * vtr3;
        }
        let fs = (fs1 * fs1 + fs2 * fs2 + fs3 * fs3).sqrt();
        if fs > fscrit {
            let shrmag = (h[t0] * h[t0] + h[t1] * h[t1] + h[t2] * h[t2]).sqrt();
            if shrmag != 0.0 {
                if displacement {
                    h[t0] = -1.0 / k_tangential * (fscrit * fs1 / fs + damp_tangential * vtr1);
                    h[t1] = -1.0 / k_tangential * (fscrit * fs2 / fs + damp_tangential * vtr2);
                    h[t2] = -1.0 / k_tangential * (fscrit * fs3 / fs + damp_tangential * vtr3);
                } else {
                    h[t0] = fscrit * fs1 / fs + damp_tangential * vtr1;
                    h[t1] = fscrit * fs2 / fs + damp_tangential * vtr2;
                    h[t2] = fscrit * fs3 / fs + damp_tangential * vtr3;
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
    let relrot = omega;
    let (mut fr1, mut fr2, mut fr3) = (0.0, 0.0, 0.0);
    if g.roll != Roll::None {
        let vrl1 = reff * (relrot[1] * nz - relrot[2] * ny);
        let vrl2 = reff * (relrot[2] * nx - relrot[0] * nz);
        let vrl3 = reff * (relrot[0] * ny - relrot[1] * nx);
        let ri = g.roll_index;
        let [k_roll, damp_roll, mu_roll] = g.roll_coeffs;
        let frcrit = mu_roll * fncrit;
        if history_update {
            let rolldotn = h[ri] * nx + h[ri + 1] * ny + h[ri + 2] * nz;
            if rolldotn.abs() * k_roll > EPSILON * frcrit {
                let rollmag =
                    (h[ri] * h[ri] + h[ri + 1] * h[ri + 1] + h[ri + 2] * h[ri + 2]).sqrt();
                h[ri] -= rolldotn * nx;
                h[ri + 1] -= rolldotn * ny;
                h[ri + 2] -= rolldotn * nz;
                let prjmag = (h[ri] * h[ri] + h[ri + 1] * h[ri + 1] + h[ri + 2] * h[ri + 2]).sqrt();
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
            let rollmag = (h[ri] * h[ri] + h[ri + 1] * h[ri + 1] + h[ri + 2] * h[ri + 2]).sqrt();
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
    let mut twist = None;
    if g.twist != Twist::None {
        let magtwist = relrot[0] * nx + relrot[1] * ny + relrot[2] * nz;
        let (k_twist, damp_twist, mu_twist) = if g.twist == Twist::Marshall {
            (
                0.5 * k_tangential * a * a,
                0.5 * damp_tangential * a * a,
                TWOTHIRDS * a * g.tangential_coeffs[2],
            )
        } else {
            (g.twist_coeffs[0], g.twist_coeffs[1], g.twist_coeffs[2])
        };
        let ti = g.twist_index;
        if history_update {
            h[ti] += magtwist * dt;
        }
        let mut magtortwist = -k_twist * h[ti] - damp_twist * magtwist;
        let signtwist = ((magtwist > 0.0) as i32 - (magtwist < 0.0) as i32) as f64;
        let mtcrit = mu_twist * fncrit;
        if magtortwist.abs() > mtcrit {
            h[ti] = 1.0 / k_twist * (mtcrit * signtwist - damp_twist * magtwist);
            magtortwist = -mtcrit * signtwist;
        }
        twist = Some([magtortwist * nx, magtortwist * ny, magtortwist * nz]);
    }
    let f = [nx * fntot + fs1, ny * fntot + fs2, nz * fntot + fs3];
    let tor1 = ny * fs3 - nz * fs2;
    let tor2 = nz * fs1 - nx * fs3;
    let tor3 = nx * fs2 - ny * fs1;
    // 2021 uses the full radius; pair granular (and the corrected law) the distance from
    // the centre to the middle of the overlap.
    let arm = if g.corrected {
        radius - 0.5 * delta
    } else {
        radius
    };
    let roll = if g.roll != Roll::None {
        Some([
            reff * (ny * fr3 - nz * fr2),
            reff * (nz * fr1 - nx * fr3),
            reff * (nx * fr2 - ny * fr1),
        ])
    } else {
        None
    };
    (
        f,
        [
            Some([-(arm * tor1), -(arm * tor2), -(arm * tor3)]),
            twist,
            roll,
        ],
    )
}
