//! LIGGGHTS-PUBLIC 3.8.0 `pair_style gran model hertz|hooke [tangential history|no_history]
//! [key on|off ...]` with its own contact laws (not LAMMPS's): material properties from
//! `fix property/global` mixed per type pair, damping from the restitution coefficient,
//! the elastic-only Coulomb test, shear += v dt then projected, lever arms r − δ/2.
//!
//! Written from the LIGGGHTS sources as facts (surface_model_default.h,
//! normal_model_hertz.h, normal_model_hooke.h, tangential_model_history.h,
//! tangential_model_no_history.h, global_properties.cpp, pair_gran_base.h); arithmetic is
//! in LIGGGHTS's evaluation order so results agree bit for bit on x86-64 (no FMA).
//!
//! History semantics that differ from LAMMPS: a contact's shear is **not** reset when the
//! pair separates (LIGGGHTS only clears it in `surfacesClose`, which with the default
//! contact distance factor 1 is never called). It survives until the next neighbour
//! rebuild, where only pairs overlapping at build time keep it (as in LAMMPS).

/// Support rows of LIGGGHTS's pair style and its `communicate` command.
pub(crate) const REGISTRY: &[crate::registry::Entry] = {
    use crate::registry::{e, Kind::*, Support::*};
    &[
        e("gran", PairStyle, Partial, "LIGGGHTS 3.8.0 model hertz|hooke, tangential history|no_history, rolling_friction cdt|epsd|epsd2, cohesion sjkr|sjkr2"),
        e("communicate", Command, Partial, "LIGGGHTS: single vel yes|no; multi refused"),
    ]
};

use crate::diag::Diagnostic;
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::pair::liggghts_props::Props;
use crate::engine::physics::particles::{ForceAccum, Particles};
use crate::engine::setup::args;
use crate::script::command::{Command, Word};

/// √(5/6), the literal LIGGGHTS writes (rounded to a double by the compiler, as in C).
#[allow(clippy::excessive_precision)]
const SQRT_FIVE_OVER_SIX: f64 = 0.91287092917527685576161630466800355658790782499663875;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalModel {
    Hertz,
    Hooke,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentialModel {
    /// No tangential force (LIGGGHTS's default when `tangential` is omitted).
    Off,
    History,
    NoHistory,
}

/// `cohesion MODEL` (LIGGGHTS cohesion_model_sjkr.h, cohesion_model_sjkr2.h).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CohesionModel {
    Off,
    /// F = −k_c A with A the lens area of the two spheres (π r_i² − ... for a wall).
    Sjkr,
    /// F = −k_c 2π(2R*)δ: the area of a sphere cap.
    Sjkr2,
}

/// `rolling_friction MODEL` (LIGGGHTS rolling_model_cdt.h, _epsd.h, _epsd2.h).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollingModel {
    Off,
    /// Constant directional torque μ_r k_n δ R* along the relative spin.
    Cdt,
    /// Elastic-plastic spring-dashpot (spring k_r = 2.25 k_n μ_r² R*², viscous dashpot).
    Epsd,
    /// Elastic-plastic spring (k_r = k_t R*²), no dashpot.
    Epsd2,
}

/// `pair_style gran` settings.
#[derive(Clone, Debug, PartialEq)]
pub struct GranSettings {
    pub normal: NormalModel,
    pub tangential: TangentialModel,
    /// `tangential_damping on|off` (default on).
    pub tangential_damping: bool,
    /// `limitForce on|off` (default off): clip a negative total normal force to 0.
    pub limit_force: bool,
    /// hooke `ktToKnUser on`: kt = kn·0.285714286 instead of kt = kn.
    pub kt_to_kn: bool,
    pub cohesion: CohesionModel,
    /// cohesion `tangential_reduce on`: the cohesive force enters the Coulomb limit.
    pub tangential_reduce: bool,
    pub rolling: RollingModel,
    /// rolling `torsionTorque on`: keep the normal (torsion) part of the relative spin.
    pub torsion_torque: bool,
}

impl GranSettings {
    /// History values per contact: 3 tangential (history), then 3 rolling (epsd, epsd2).
    pub fn history_size(&self) -> usize {
        self.rolling_offset() + if self.rolling_history() { 3 } else { 0 }
    }

    /// Where the rolling torque's history starts (after the tangential shear).
    fn rolling_offset(&self) -> usize {
        if self.tangential == TangentialModel::History {
            3
        } else {
            0
        }
    }

    fn rolling_history(&self) -> bool {
        matches!(self.rolling, RollingModel::Epsd | RollingModel::Epsd2)
    }
}

/// Effective material quantities per type pair (index i*(n+1)+j), as LIGGGHTS's
/// `createYeff`, `createGeff`, `createBetaEff` / `createCoeffRestLog`, `createCoeffFrict`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Materials {
    pub ntypes: usize,
    pub yeff: Vec<f64>,
    pub geff: Vec<f64>,
    /// hertz: β = ln e / sqrt(ln²e + π²).
    pub betaeff: Vec<f64>,
    /// hooke: ln e.
    pub coeff_rest_log: Vec<f64>,
    pub coeff_frict: Vec<f64>,
    /// hooke: characteristicVelocity.
    pub char_vel: f64,
    /// rolling: coefficientRollingFriction.
    pub coeff_roll_frict: Vec<f64>,
    /// epsd: coefficientRollingViscousDamping.
    pub coeff_roll_visc: Vec<f64>,
    /// sjkr, sjkr2: cohesionEnergyDensity.
    pub coh_energy_dens: Vec<f64>,
    /// 2-d run (epsd's rolling inertia factor 1.5 instead of 1.4).
    pub dim2: bool,
}

impl Materials {
    /// Derive the tables from the property/global fixes, with LIGGGHTS's sanity checks
    /// (SI: 5e6 ≤ Y ≤ 1e9; 0 ≤ ν ≤ 0.5; 0.05 < e ≤ 1).
    pub fn from_props(
        props: &Props,
        ntypes: usize,
        units: &str,
        s: &GranSettings,
        caller: &str,
    ) -> Result<Self, Diagnostic> {
        let n1 = ntypes + 1;
        let y = props.per_type("youngsModulus", ntypes, caller)?;
        let nu = props.per_type("poissonsRatio", ntypes, caller)?;
        for t in 1..=ntypes {
            let (lo, hi) = match units {
                "si" => (5e6, 1e9),
                "cgs" => (5e7, 1e10),
                _ => (f64::NEG_INFINITY, f64::INFINITY),
            };
            if y[t] < lo {
                return Err(Diagnostic::error(format!(
                    "youngsModulus >= {lo:e} required for {} units (use command 'soft_particles yes' to override)",
                    units.to_uppercase()
                ))
                .with_help(format!("atom type {t} has youngsModulus {}", y[t])));
            }
            if y[t] > hi {
                return Err(Diagnostic::error(format!(
                    "youngsModulus <= {hi:e} required for {} units (use command 'hard_particles yes' to override)",
                    units.to_uppercase()
                )));
            }
            if !(0.0..=0.5).contains(&nu[t]) {
                return Err(Diagnostic::error("0 <= poissonsRatio <= 0.5 required")
                    .with_help(format!("atom type {t} has poissonsRatio {}", nu[t])));
            }
        }
        let cor = props.per_type_pair("coefficientRestitution", ntypes, caller)?;
        let mut m = Materials {
            ntypes,
            yeff: vec![0.0; n1 * n1],
            geff: vec![0.0; n1 * n1],
            betaeff: vec![0.0; n1 * n1],
            coeff_rest_log: vec![0.0; n1 * n1],
            coeff_frict: vec![0.0; n1 * n1],
            char_vel: 0.0,
            ..Materials::default()
        };
        for i in 1..=ntypes {
            for j in 1..=ntypes {
                let k = i * n1 + j;
                let e = cor[k];
                if e <= 0.05 || e > 1.0 {
                    return Err(
                        Diagnostic::error("0.05 < coefficientRestitution <= 1 required")
                            .with_help(format!("types {i} {j} have {e}")),
                    );
                }
                let (yi, yj, vi, vj) = (y[i], y[j], nu[i], nu[j]);
                // pow(v, 2.) is compiled to v*v (exact transformation).
                m.yeff[k] = 1. / ((1. - vi * vi) / yi + (1. - vj * vj) / yj);
                m.geff[k] =
                    1. / (2. * (2. - vi) * (1. + vi) / yi + 2. * (2. - vj) * (1. + vj) / yj);
                let l = e.ln();
                m.coeff_rest_log[k] = l;
                let pi = std::f64::consts::PI;
                m.betaeff[k] = l / (l * l + pi * pi).sqrt();
            }
        }
        if s.tangential != TangentialModel::Off {
            m.coeff_frict = props.per_type_pair("coefficientFriction", ntypes, caller)?;
        }
        if s.normal == NormalModel::Hooke {
            let cv = props.scalar("characteristicVelocity", caller)?;
            if units == "si" && cv < 1e-2 {
                return Err(Diagnostic::error(
                    "characteristicVelocity >= 1e-2 required for SI units",
                ));
            }
            m.char_vel = cv;
        }
        // LIGGGHTS names the model as the requester ("rolling_model cdt")
        let rolling = match s.rolling {
            RollingModel::Off => None,
            RollingModel::Cdt => Some("rolling_model cdt"),
            RollingModel::Epsd => Some("rolling_model epsd"),
            RollingModel::Epsd2 => Some("rolling_model epsd2"),
        };
        if let Some(who) = rolling {
            m.coeff_roll_frict = props.per_type_pair("coefficientRollingFriction", ntypes, who)?;
        }
        if s.rolling == RollingModel::Epsd {
            m.coeff_roll_visc = props.per_type_pair(
                "coefficientRollingViscousDamping",
                ntypes,
                "rolling_model epsd",
            )?;
        }
        let cohesion = match s.cohesion {
            CohesionModel::Off => None,
            CohesionModel::Sjkr => Some("cohesion_model sjkr"),
            CohesionModel::Sjkr2 => Some("cohesion_model sjkr2"),
        };
        if let Some(who) = cohesion {
            m.coh_energy_dens = props.per_type_pair("cohesionEnergyDensity", ntypes, who)?;
        }
        Ok(m)
    }
}

/// `pair_style gran ...` with its resolved materials.
#[derive(Clone, Debug)]
pub struct PairGran {
    pub settings: GranSettings,
    pub ntypes: usize,
    /// setflag per (i,j), i ≤ j, from `pair_coeff`.
    pub set: Vec<bool>,
    /// Resolved at run init from the property/global fixes ([`PairGran::resolve`]).
    pub mat: Materials,
    pub nktv2p: f64,
}

fn on_off(w: &Word) -> Result<bool, Diagnostic> {
    match w.text.as_str() {
        "on" | "yes" => Ok(true),
        "off" | "no" => Ok(false),
        _ => Err(Diagnostic::error_at(
            w.span,
            format!("expected on or off, got '{}'", w.text),
        )),
    }
}

/// Parse the model words of `pair_style gran` or `fix wall/gran` starting at `a[0]`
/// (`model X [tangential Y] [cohesion Z] [rolling_friction R] [surface S] [key on|off]...`).
/// Returns the settings and the number of words consumed.
pub fn parse_models(
    a: &[Word],
    anchor: &Word,
    what: &str,
) -> Result<(GranSettings, usize), Diagnostic> {
    let mut s = GranSettings {
        normal: NormalModel::Hertz,
        tangential: TangentialModel::Off,
        tangential_damping: true,
        limit_force: false,
        kt_to_kn: false,
        cohesion: CohesionModel::Off,
        tangential_reduce: false,
        rolling: RollingModel::Off,
        torsion_torque: false,
    };
    let mut k = 0;
    let word = |k: usize, why: &str| {
        a.get(k).ok_or_else(|| {
            Diagnostic::error_at(anchor.span, format!("Illegal {what} command: {why}"))
        })
    };
    let mw = word(0, "expected `model hertz|hooke`")?;
    if mw.text != "model" {
        return Err(Diagnostic::error_at(
            mw.span,
            format!("Illegal {what} command: expected `model hertz|hooke`"),
        ));
    }
    let m = word(1, "missing the normal model after `model`")?;
    s.normal = match m.text.as_str() {
        "hertz" => NormalModel::Hertz,
        "hooke" => NormalModel::Hooke,
        "hertz/stiffness"
        | "hooke/stiffness"
        | "hooke/hysteresis"
        | "luding"
        | "thornton_ning"
        | "edinburgh"
        | "edinburgh/stiffness" => {
            return Err(Diagnostic::error_at(
                m.span,
                format!(
                    "LIGGGHTS normal model {} is not supported by lmp-rs yet",
                    m.text
                ),
            ))
        }
        _ => return Err(args::unknown(m, "model", &["hertz", "hooke"])),
    };
    k += 2;
    if a.get(k).map(|w| w.text.as_str()) == Some("tangential") {
        let t = word(k + 1, "missing the tangential model")?;
        s.tangential = match t.text.as_str() {
            "history" => TangentialModel::History,
            "no_history" => TangentialModel::NoHistory,
            "off" => TangentialModel::Off,
            _ => {
                return Err(args::unknown(
                    t,
                    "tangential",
                    &["history", "no_history", "off"],
                ))
            }
        };
        k += 2;
    }
    for key in ["cohesion", "rolling_friction", "surface"] {
        if a.get(k).map(|w| w.text.as_str()) == Some(key) {
            let v = word(k + 1, &format!("missing the {key} model"))?;
            match (key, v.text.as_str()) {
                ("cohesion", "sjkr") => s.cohesion = CohesionModel::Sjkr,
                ("cohesion", "sjkr2") => s.cohesion = CohesionModel::Sjkr2,
                ("rolling_friction", "cdt") => s.rolling = RollingModel::Cdt,
                ("rolling_friction", "epsd") => s.rolling = RollingModel::Epsd,
                ("rolling_friction", "epsd2") => s.rolling = RollingModel::Epsd2,
                (_, "off") | ("surface", "default") => {}
                _ => {
                    return Err(Diagnostic::error_at(
                        v.span,
                        format!(
                            "LIGGGHTS {key} model {} is not supported by lmp-rs yet",
                            v.text
                        ),
                    )
                    .with_help(match key {
                        "cohesion" => "supported: cohesion off|sjkr|sjkr2",
                        "rolling_friction" => "supported: rolling_friction off|cdt|epsd|epsd2",
                        _ => "supported: surface default",
                    }))
                }
            }
            k += 2;
        }
    }
    // settings: key on|off pairs
    while k < a.len() {
        let key = &a[k];
        let val = match key.text.as_str() {
            "tangential_damping"
            | "limitForce"
            | "ktToKnUser"
            | "torsionTorque"
            | "tangential_reduce"
            | "viscous"
            | "heating_normal_hertz"
            | "heating_normal_hooke"
            | "heating_tracking"
            | "heating_tangential_history"
            | "computeElasticPotential"
            | "computeDissipatedEnergy"
            | "disableNormalWhenBonded" => {
                on_off(word(k + 1, &format!("missing on|off after {}", key.text))?)?
            }
            _ => break,
        };
        match key.text.as_str() {
            "tangential_damping" => s.tangential_damping = val,
            "limitForce" => s.limit_force = val,
            "ktToKnUser" if s.normal == NormalModel::Hooke => s.kt_to_kn = val,
            "torsionTorque" if s.rolling != RollingModel::Off => s.torsion_torque = val,
            "tangential_reduce" if s.cohesion != CohesionModel::Off => s.tangential_reduce = val,
            // only the chosen models register these keys; LIGGGHTS refuses them otherwise
            "torsionTorque" | "tangential_reduce" => {
                return Err(Diagnostic::error_at(
                    key.span,
                    format!("Unknown argument or wrong keyword order: '{}'", key.text),
                )
                .with_help(if key.text == "torsionTorque" {
                    "torsionTorque needs rolling_friction cdt|epsd|epsd2"
                } else {
                    "tangential_reduce needs cohesion sjkr|sjkr2"
                }))
            }
            _ if !val => {}
            _ => {
                return Err(Diagnostic::error_at(
                    key.span,
                    format!(
                        "LIGGGHTS option {} is not supported by lmp-rs yet",
                        key.text
                    ),
                ))
            }
        }
        k += 2;
    }
    Ok((s, k))
}

impl PairGran {
    /// `pair_style gran model ... `.
    pub fn new(cmd: &Command, ntypes: usize, nktv2p: f64) -> Result<Self, Diagnostic> {
        let a = &cmd.args[1..];
        let (settings, used) = parse_models(a, &cmd.args[0], "pair_style gran")?;
        if let Some(w) = a.get(used) {
            return Err(Diagnostic::error_at(
                w.span,
                format!("Illegal pair_style gran command: unexpected '{}'", w.text),
            )
            .with_help("pair_style gran model hertz|hooke [tangential history|no_history] [limitForce on|off] [tangential_damping on|off]"));
        }
        Ok(PairGran {
            settings,
            ntypes,
            set: vec![false; (ntypes + 1) * (ntypes + 1)],
            mat: Materials::default(),
            nktv2p,
        })
    }

    /// Whether contacts keep history (tangential shear or the epsd rolling torque).
    pub fn history(&self) -> bool {
        self.history_size() > 0
    }

    /// History values per contact slot.
    pub fn history_size(&self) -> usize {
        self.settings.history_size()
    }

    /// `pair_coeff I J` (no further arguments for the gran styles).
    pub fn coeff(&mut self, cmd: &Command, ntypes: usize) -> Result<(), Diagnostic> {
        let a = &cmd.args;
        if a.len() < 2 {
            return Err(args::missing(cmd, "type ranges I J"));
        }
        if let Some(w) = a.get(2) {
            return Err(Diagnostic::error_at(
                w.span,
                "Incorrect args for pair coefficients: pair_style gran takes its parameters from fix property/global",
            ));
        }
        if self.ntypes != ntypes || self.set.len() != (ntypes + 1) * (ntypes + 1) {
            self.ntypes = ntypes;
            self.set = vec![false; (ntypes + 1) * (ntypes + 1)];
        }
        let (ilo, ihi) = args::type_range(&a[0], ntypes)?;
        let (jlo, jhi) = args::type_range(&a[1], ntypes)?;
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.set[i * (ntypes + 1) + j] = true;
                count += 1;
            }
        }
        if count == 0 {
            return Err(Diagnostic::error_at(
                a[1].span,
                "Incorrect args for pair coefficients",
            ));
        }
        Ok(())
    }

    /// Run init: read the materials from the property/global fixes.
    pub fn resolve(
        &mut self,
        props: &Props,
        world: &crate::engine::state::world::World,
    ) -> Result<(), Diagnostic> {
        refuse_2d(world)?;
        if self.history() && world.newton_pair {
            return Err(Diagnostic::error(
                "Pair granular with shear history requires newton pair off",
            )
            .with_help("add `newton off` (LIGGGHTS refuses newton on here)"));
        }
        self.mat = Materials::from_props(
            props,
            world.ntypes,
            world.units.name,
            &self.settings,
            "pair gran",
        )?;
        self.mat.dim2 = world.dimension == 2;
        Ok(())
    }

    /// `init_one` for every pair: cutsq (index i*(n+1)+j), from the largest radii.
    pub fn init(&self, dyn_: &[f64], frz: &[f64]) -> Result<Vec<f64>, Diagnostic> {
        let n = self.ntypes;
        let g = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(0.0);
        let mut cutsq = vec![0.0; (n + 1) * (n + 1)];
        for i in 1..=n {
            for j in i..=n {
                if !self.set.get(i * (n + 1) + j).copied().unwrap_or(false) {
                    return Err(Diagnostic::error(format!(
                        "All pair coeffs are not set (types {i} {j})"
                    ))
                    .with_help("add `pair_coeff * *`"));
                }
                let mut cut = g(dyn_, i) + g(dyn_, j);
                cut = cut.max(g(frz, i) + g(dyn_, j));
                cut = cut.max(g(dyn_, i) + g(frz, j));
                cutsq[i * (n + 1) + j] = cut * cut;
                cutsq[j * (n + 1) + i] = cut * cut;
            }
        }
        Ok(cutsq)
    }
}

/// One contact's inputs (particle–particle, or particle–wall with `wall = true`, where
/// j's radius is unused, R_eff = r_i, m_eff = m_i and the lever arm is r_i − δ/2).
#[derive(Clone, Copy, Debug)]
pub struct ContactIn {
    /// x_i − x_j (for a wall: from the wall's contact point to x_i).
    pub del: [f64; 3],
    /// |del| as LIGGGHTS has it: sqrt(rsq) for pairs; for walls r_i − overlap.
    pub r: f64,
    /// Walls only: the overlap the wall fix passes in (the lever arm r_i − ½ of it).
    pub wall_overlap: f64,
    pub radi: f64,
    pub radj: f64,
    pub radsum: f64,
    pub vi: [f64; 3],
    pub vj: [f64; 3],
    pub wi: [f64; 3],
    pub wj: [f64; 3],
    pub meff: f64,
    /// The masses themselves (epsd's rolling inertia); mj unused for walls.
    pub mi: f64,
    pub mj: f64,
    pub itype: usize,
    pub jtype: usize,
    pub wall: bool,
}

/// One contact's result: force and torque on i (and torque on j for pairs).
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactOut {
    pub fi: [f64; 3],
    pub fj: [f64; 3],
    pub ti: [f64; 3],
    pub tj: [f64; 3],
}

/// LIGGGHTS's contact law for one touching contact (surface default + normal model +
/// tangential model + rolling model), arithmetic in its order. `shear` is the contact's
/// history ([`GranSettings::history_size`] values: tangential shear, then the rolling
/// torque of epsd/epsd2).
pub fn contact(
    s: &GranSettings,
    mat: &Materials,
    nktv2p: f64,
    c: &ContactIn,
    shear: &mut [f64],
    dt: f64,
    update_history: bool,
) -> ContactOut {
    let n1 = mat.ntypes + 1;
    let k = c.itype * n1 + c.jtype;
    let tab = |v: &[f64]| v.get(k).copied().unwrap_or(0.0);
    let r = c.r;
    let rinv = 1.0 / r;
    let en = [c.del[0] * rinv, c.del[1] * rinv, c.del[2] * rinv];
    // --- surface model (default)
    let vr1 = c.vi[0] - c.vj[0];
    let vr2 = c.vi[1] - c.vj[1];
    let vr3 = c.vi[2] - c.vj[2];
    let vn = vr1 * en[0] + vr2 * en[1] + vr3 * en[2];
    let vt1 = vr1 - vn * en[0];
    let vt2 = vr2 - vn * en[1];
    let vt3 = vr3 - vn * en[2];
    let deltan = c.radsum - r;
    let (dx, dy, dz) = (c.del[0], c.del[1], c.del[2]);
    let (cri, crj);
    let (wr1, wr2, wr3);
    if c.wall {
        cri = c.radi - 0.5 * c.wall_overlap;
        crj = 0.0;
        wr1 = cri * c.wi[0] * rinv;
        wr2 = cri * c.wi[1] * rinv;
        wr3 = cri * c.wi[2] * rinv;
    } else {
        cri = c.radi - 0.5 * deltan;
        crj = c.radj - 0.5 * deltan;
        wr1 = (cri * c.wi[0] + crj * c.wj[0]) * rinv;
        wr2 = (cri * c.wi[1] + crj * c.wj[1]) * rinv;
        wr3 = (cri * c.wi[2] + crj * c.wj[2]) * rinv;
    }
    let vtr1 = vt1 - (dz * wr2 - dy * wr3);
    let vtr2 = vt2 - (dx * wr3 - dz * wr1);
    let vtr3 = vt3 - (dy * wr1 - dx * wr2);
    // --- normal model
    let reff = if c.wall {
        c.radi
    } else {
        c.radi * c.radj / (c.radi + c.radj)
    };
    let meff = c.meff;
    let yeff = tab(&mat.yeff);
    let (mut kn, mut kt, gamman, gammat);
    match s.normal {
        NormalModel::Hertz => {
            let sqrtval = (reff * deltan).sqrt();
            let sn = 2. * yeff * sqrtval;
            let st = 8. * tab(&mat.geff) * sqrtval;
            kn = 4. / 3. * yeff * sqrtval;
            kt = st;
            let beta = tab(&mat.betaeff);
            gamman = -2. * SQRT_FIVE_OVER_SIX * beta * (sn * meff).sqrt();
            gammat = if s.tangential_damping {
                -2. * SQRT_FIVE_OVER_SIX * beta * (st * meff).sqrt()
            } else {
                0.0
            };
        }
        NormalModel::Hooke => {
            let sqrtval = reff.sqrt();
            let cv = mat.char_vel;
            kn = 16. / 15.
                * sqrtval
                * yeff
                * (15. * meff * cv * cv / (16. * sqrtval * yeff)).powf(0.2);
            kt = kn;
            if s.kt_to_kn {
                kt *= 0.285714286;
            }
            let l = tab(&mat.coeff_rest_log);
            let lsq = l * l;
            let pi = std::f64::consts::PI;
            gamman = (4. * meff * kn * lsq / (lsq + pi * pi)).sqrt();
            gammat = if s.tangential_damping { gamman } else { 0.0 };
        }
    }
    kn /= nktv2p;
    kt /= nktv2p;
    let fn_damping = -gamman * vn;
    let fn_contact = kn * deltan;
    // sidata.Fn: the normal model's force (plus cohesion with tangential_reduce)
    let mut fnorm = fn_damping + fn_contact;
    if s.limit_force && fnorm < 0.0 {
        fnorm = 0.0;
    }
    // ForceData starts at zero; each model adds into it.
    let mut out = ContactOut::default();
    out.fi[0] += fnorm * en[0];
    out.fi[1] += fnorm * en[1];
    out.fi[2] += fnorm * en[2];
    if !c.wall {
        out.fj[0] += -out.fi[0];
        out.fj[1] += -out.fi[1];
        out.fj[2] += -out.fi[2];
    }
    // --- cohesion model (sidata.Fn only changes with tangential_reduce)
    if s.cohesion != CohesionModel::Off {
        let pi = std::f64::consts::PI;
        let (ri, rj) = (c.radi, c.radj);
        // primitive walls have area_ratio 1 (applied twice by LIGGGHTS, exact either way)
        let acont = match (s.cohesion, c.wall) {
            (CohesionModel::Sjkr, true) => (ri * ri - r * r) * pi * 1.0,
            (CohesionModel::Sjkr, false) => {
                -pi / 4. * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj)) / (r * r)
            }
            (_, true) => pi * 2. * ri * (ri - r) * 1.0,
            (_, false) => pi * 2. * (2. * ri * rj / (ri + rj)) * (ri + rj - r),
        };
        let fn_coh = -tab(&mat.coh_energy_dens) * acont;
        if s.tangential_reduce {
            fnorm += fn_coh;
        }
        let f = [fn_coh * en[0], fn_coh * en[1], fn_coh * en[2]];
        for d in 0..3 {
            out.fi[d] += f[d];
            if !c.wall {
                out.fj[d] -= f[d];
            }
        }
    }
    // --- tangential model
    let xmu = tab(&mat.coeff_frict);
    let ft = match s.tangential {
        TangentialModel::Off => None,
        TangentialModel::History => {
            if update_history {
                shear[0] += vtr1 * dt;
                shear[1] += vtr2 * dt;
                shear[2] += vtr3 * dt;
                let rsht = shear[0] * en[0] + shear[1] * en[1] + shear[2] * en[2];
                shear[0] -= rsht * en[0];
                shear[1] -= rsht * en[1];
                shear[2] -= rsht * en[2];
            }
            let shrmag = (shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]).sqrt();
            let mut f = [-(kt * shear[0]), -(kt * shear[1]), -(kt * shear[2])];
            let ft_shear = kt * shrmag;
            let ft_friction = xmu * fnorm.abs();
            if ft_shear > ft_friction {
                if shrmag != 0.0 {
                    let ratio = ft_friction / ft_shear;
                    f[0] *= ratio;
                    f[1] *= ratio;
                    f[2] *= ratio;
                    if update_history {
                        shear[0] = -f[0] / kt;
                        shear[1] = -f[1] / kt;
                        shear[2] = -f[2] / kt;
                    }
                } else {
                    f = [0.0; 3];
                }
            } else {
                f[0] -= gammat * vtr1;
                f[1] -= gammat * vtr2;
                f[2] -= gammat * vtr3;
            }
            Some(f)
        }
        TangentialModel::NoHistory => {
            let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();
            let ft_friction = xmu * fnorm.abs();
            let gamma = if ft_friction < gammat * vrel {
                ft_friction / vrel
            } else {
                gammat
            };
            Some([-gamma * vtr1, -gamma * vtr2, -gamma * vtr3])
        }
    };
    if let Some(f) = ft {
        let tor1 = en[1] * f[2] - en[2] * f[1];
        let tor2 = en[2] * f[0] - en[0] * f[2];
        let tor3 = en[0] * f[1] - en[1] * f[0];
        out.fi[0] += f[0];
        out.fi[1] += f[1];
        out.fi[2] += f[2];
        out.ti[0] += -cri * tor1;
        out.ti[1] += -cri * tor2;
        out.ti[2] += -cri * tor3;
        if !c.wall {
            out.fj[0] += -f[0];
            out.fj[1] += -f[1];
            out.fj[2] += -f[2];
            out.tj[0] += -crj * tor1;
            out.tj[1] += -crj * tor2;
            out.tj[2] += -crj * tor3;
        }
    }
    // --- rolling model
    if s.rolling != RollingModel::Off {
        let rmu = tab(&mat.coeff_roll_frict);
        // cdt between particles and every epsd use their own relative spin: ω_i − ω_j for
        // pairs, the surface model's cr ω_i / r for walls
        let wr = if c.wall {
            [wr1, wr2, wr3]
        } else {
            [c.wi[0] - c.wj[0], c.wi[1] - c.wj[1], c.wi[2] - c.wj[2]]
        };
        let rt = match s.rolling {
            RollingModel::Cdt => rolling_cdt(s, c, &en, wr, rmu, kn, deltan, reff),
            _ => {
                let off = s.rolling_offset();
                let hist = &mut shear[off..off + 3];
                rolling_epsd(
                    s,
                    mat,
                    c,
                    &en,
                    wr,
                    rmu,
                    (kn, kt),
                    fnorm,
                    reff,
                    hist,
                    dt,
                    update_history,
                    k,
                )
            }
        };
        for d in 0..3 {
            out.ti[d] -= rt[d];
            out.tj[d] += rt[d];
        }
    }
    out
}

/// The part of a torque (or spin) along the normal removed, as LIGGGHTS writes it.
fn remove_normal(v: [f64; 3], en: &[f64; 3]) -> [f64; 3] {
    let dot = v[0] * en[0] + v[1] * en[1] + v[2] * en[2];
    let n = [en[0] * dot, en[1] * dot, en[2] * dot];
    [v[0] - n[0], v[1] - n[1], v[2] - n[2]]
}

/// rolling_friction cdt: the torque μ_r k_n δ R* along the relative spin (subtracted from
/// i, added to j by the caller).
#[allow(clippy::too_many_arguments)]
fn rolling_cdt(
    s: &GranSettings,
    c: &ContactIn,
    en: &[f64; 3],
    wr: [f64; 3],
    rmu: f64,
    kn: f64,
    deltan: f64,
    reff: f64,
) -> [f64; 3] {
    let wrmag = (wr[0] * wr[0] + wr[1] * wr[1] + wr[2] * wr[2]).sqrt();
    if wrmag <= 0. {
        return [0.0; 3];
    }
    let t = if c.wall {
        let fn_ = deltan * kn;
        [
            rmu * fn_ * wr[0] / wrmag * reff,
            rmu * fn_ * wr[1] / wrmag * reff,
            rmu * fn_ * wr[2] / wrmag * reff,
        ]
    } else {
        let f = rmu * kn * deltan * reff / wrmag;
        [f * wr[0], f * wr[1], f * wr[2]]
    };
    if s.torsion_torque {
        t
    } else {
        remove_normal(t, en)
    }
}

/// rolling_friction epsd / epsd2: an elastic-plastic spring on the relative rolling
/// angle, kept in `hist` (the spring torque), capped at μ_r |F_n| R*; epsd adds a dashpot
/// while the spring is not at its cap.
#[allow(clippy::too_many_arguments)]
fn rolling_epsd(
    s: &GranSettings,
    mat: &Materials,
    c: &ContactIn,
    en: &[f64; 3],
    wr: [f64; 3],
    rmu: f64,
    (kn, kt): (f64, f64),
    fnorm: f64,
    reff: f64,
    hist: &mut [f64],
    dt: f64,
    update_history: bool,
    k: usize,
) -> [f64; 3] {
    let epsd = s.rolling == RollingModel::Epsd;
    let wr_tot = if s.torsion_torque {
        wr
    } else {
        remove_normal(wr, en)
    };
    let kr = if epsd {
        2.25 * kn * rmu * rmu * reff * reff
    } else {
        kt * reff * reff
    };
    let m = dt * kr;
    let dr = [m * wr_tot[0], m * wr_tot[1], m * wr_tot[2]];
    let mut t = [hist[0] + dr[0], hist[1] + dr[1], hist[2] + dr[2]];
    let mag = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    let max = fnorm.abs() * reff * rmu;
    let capped = mag > max;
    if capped {
        let factor = max / mag;
        t[0] *= factor;
        t[1] *= factor;
        t[2] *= factor;
    }
    if update_history {
        hist.copy_from_slice(&t);
    }
    if epsd && !capped {
        let fac = if mat.dim2 { 1.5 } else { 1.4 };
        let r_inertia = if c.wall {
            fac * c.mi * reff * reff
        } else {
            let ii = c.mi * c.radi * c.radi;
            let ij = c.mj * c.radj * c.radj;
            fac * ii * ij / (ii + ij)
        };
        let visc = mat.coeff_roll_visc.get(k).copied().unwrap_or(0.0);
        let r_coef = visc * 2. * (r_inertia * kr).sqrt();
        t[0] += r_coef * wr_tot[0];
        t[1] += r_coef * wr_tot[1];
        t[2] += r_coef * wr_tot[2];
    }
    t
}

impl PairGran {
    /// The pair loop (`PairStyles::Granular::compute_force`): i in list order, j in i's
    /// list. Touching slots get `touch = true` and keep it (and their shear) until the next
    /// rebuild, as LIGGGHTS's contact flags do.
    #[allow(clippy::too_many_arguments)]
    pub fn compute(
        &self,
        p: &Particles,
        list: &NeighList,
        hist: &mut [f64],
        touch: &mut [bool],
        dt: f64,
        shearupdate: bool,
        newton_pair: bool,
        freeze_group_bit: u32,
        acc: &mut ForceAccum,
    ) {
        let nlocal = p.nlocal;
        let hs = self.history_size();
        let mut scratch = [0.0f64; 6];
        for i in 0..nlocal {
            let xi = p.x[i];
            let radi = p.radius[i];
            for slot in list.first[i]..list.first[i + 1] {
                let j = list.j[slot] as usize;
                let delx = xi[0] - p.x[j][0];
                let dely = xi[1] - p.x[j][1];
                let delz = xi[2] - p.x[j][2];
                let rsq = delx * delx + dely * dely + delz * delz;
                let radj = p.radius[j];
                let radsum = radi + radj;
                if rsq >= radsum * radsum {
                    continue;
                }
                let (mi, mj) = (p.rmass[i], p.rmass[j]);
                let mut meff = mi * mj / (mi + mj);
                if p.mask[i] & freeze_group_bit != 0 {
                    meff = mj;
                }
                if p.mask[j] & freeze_group_bit != 0 {
                    meff = mi;
                }
                let c = ContactIn {
                    del: [delx, dely, delz],
                    r: rsq.sqrt(),
                    wall_overlap: 0.0,
                    radi,
                    radj,
                    radsum,
                    vi: p.v[i],
                    vj: p.v[j],
                    wi: p.omega[i],
                    wj: p.omega[j],
                    meff,
                    mi,
                    mj,
                    itype: p.type_[i],
                    jtype: p.type_[j],
                    wall: false,
                };
                let shear: &mut [f64] = if hs > 0 {
                    touch[slot] = true;
                    &mut hist[hs * slot..hs * slot + hs]
                } else {
                    &mut scratch
                };
                let o = contact(
                    &self.settings,
                    &self.mat,
                    self.nktv2p,
                    &c,
                    shear,
                    dt,
                    shearupdate,
                );
                // force_update with relax = 1
                for d in 0..3 {
                    acc.f[i][d] += 1.0 * o.fi[d];
                    acc.torque[i][d] += 1.0 * o.ti[d];
                }
                if newton_pair || j < nlocal {
                    for d in 0..3 {
                        acc.f[j][d] += 1.0 * o.fj[d];
                        acc.torque[j][d] += 1.0 * o.tj[d];
                    }
                }
                acc.tally(i, j, nlocal, newton_pair, o.fi, [delx, dely, delz]);
            }
        }
    }
}

/// `fix ID group property/global ...` (physics.rs forwards it here).
pub fn fix_property_global(
    phys: &mut crate::engine::physics::Physics,
    cmd: &Command,
) -> Result<bool, Diagnostic> {
    let p = crate::engine::physics::pair::liggghts_props::GlobalProperty::parse(cmd)?;
    phys.liggghts_props.add(p, cmd)?;
    Ok(true)
}

/// LIGGGHTS `communicate single vel yes|no` (= `comm_modify vel ...`; `multi` refused).
pub fn communicate(cmd: &Command, comm_vel: &mut bool) -> Result<(), Diagnostic> {
    let a = &cmd.args;
    let Some(mode) = a.first() else {
        return Err(args::missing(cmd, "communicate style (single)"));
    };
    if mode.text != "single" {
        return Err(Diagnostic::error_at(
            mode.span,
            format!(
                "communicate {} is not supported by lmp-rs yet (use single)",
                mode.text
            ),
        ));
    }
    let mut k = 1;
    while k < a.len() {
        let v = a
            .get(k + 1)
            .ok_or_else(|| args::missing(cmd, &format!("value for {}", a[k].text)))?;
        match a[k].text.as_str() {
            "vel" => *comm_vel = args::yes_no(v, "communicate vel")?,
            _ => return Err(args::unknown(&a[k], "communicate", &["vel"])),
        }
        k += 2;
    }
    Ok(())
}

/// History values per atom of a primitive wall (3 shear, 3 rolling torque).
const WALL_HIST: usize = 6;

/// A primitive wall's geometry (LIGGGHTS primitive_wall_definitions.h).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallGeom {
    /// `xplane|yplane|zplane POS`.
    Plane { axis: usize, pos: f64 },
    /// `xcylinder|ycylinder|zcylinder R C1 C2`: the axis is parallel to `axis` through
    /// (C1, C2) in the coordinates (axis+1)%3 and (axis+2)%3, as LIGGGHTS reads them; so
    /// `ycylinder R C1 C2` has its axis at z = C1, x = C2.
    Cylinder {
        axis: usize,
        radius: f64,
        c: [f64; 2],
    },
}

impl WallGeom {
    /// `resolveContact`: the gap (negative when overlapping) and the vector from the
    /// particle's centre towards the wall, in LIGGGHTS's arithmetic.
    fn resolve(&self, x: &[f64; 3], r: f64) -> (f64, [f64; 3]) {
        match *self {
            WallGeom::Plane { axis, pos } => {
                let mut delta = [0.0; 3];
                delta[axis] = pos - x[axis];
                let gap = if x[axis] > pos {
                    x[axis] - pos - r
                } else {
                    pos - x[axis] - r
                };
                (gap, delta)
            }
            WallGeom::Cylinder { axis, radius, c } => {
                let (ay, az) = ((axis + 1) % 3, (axis + 2) % 3);
                let dy = x[ay] - c[0];
                let dz = x[az] - c[1];
                let dist = (dy * dy + dz * dz).sqrt();
                let mut delta = [0.0; 3];
                // MathExtraLiggghts::compDouble(dist, 0) (precision 1e-13): on the axis
                if dist < 1e-13 && dist > -1e-13 {
                    return (0.0, delta);
                }
                let gap;
                if dist > radius {
                    gap = dist - radius - r;
                    let fact = (dist - radius) / dist;
                    delta[ay] = -dy * fact;
                    delta[az] = -dz * fact;
                } else {
                    gap = radius - dist - r;
                    let fact = (radius - dist) / dist;
                    delta[ay] = dy * fact;
                    delta[az] = dz * fact;
                }
                (gap, delta)
            }
        }
    }
}

/// LIGGGHTS `fix ID group wall/gran model ... primitive type N GEOMETRY ARGS`: a plane or
/// a cylinder of material type N, one contact per particle with its history
/// (LIGGGHTS `FixWallGran::post_force_primitive` and the wall branch of the contact
/// models: R* = r_i, m* = m_i, wall velocity 0).
#[derive(Clone, Debug)]
pub struct LiggghtsWall {
    pub settings: GranSettings,
    pub wall_type: usize,
    pub geom: WallGeom,
    pub mat: Materials,
    nktv2p: f64,
    dt: f64,
    /// 3 values per local atom, and the tags they belong to.
    history: Vec<f64>,
    history_tags: Vec<i64>,
}

impl LiggghtsWall {
    /// Whether this `fix` line is LIGGGHTS's wall/gran syntax (`... wall/gran model ...`).
    pub fn is_liggghts_syntax(cmd: &Command) -> bool {
        cmd.args.get(2).map(|w| w.text.as_str()) == Some("wall/gran")
            && cmd.args.get(3).map(|w| w.text.as_str()) == Some("model")
    }

    /// Parse `fix ID g wall/gran model ... primitive type N xplane|yplane|zplane POS`.
    pub fn parse(
        cmd: &Command,
        world: &crate::engine::state::world::World,
    ) -> Result<Self, Diagnostic> {
        let rest = &cmd.args[3..];
        // LIGGGHTS reads the model words, then the wall (`primitive ...`), then the model
        // settings (`limitForce on` ...) from the words after the wall's.
        let p = rest
            .iter()
            .position(|w| w.text == "primitive" || w.text == "mesh")
            .unwrap_or(rest.len());
        let (_, used_models) = parse_models(&rest[..p], &cmd.args[2], "fix wall/gran")?;
        let model_keys = [
            "model",
            "tangential",
            "cohesion",
            "rolling_friction",
            "surface",
        ];
        let settings_first = rest[..p]
            .iter()
            .step_by(2)
            .any(|w| !model_keys.contains(&w.text.as_str()));
        if used_models < p || settings_first {
            return Err(Diagnostic::error_at(
                rest.get(p).map(|w| w.span).unwrap_or(cmd.name.span),
                format!(
                    "Fix wall/gran: Unknown argument or wrong keyword order: '{}'",
                    rest.get(p).map(|w| w.text.as_str()).unwrap_or("")
                ),
            )
            .with_help("LIGGGHTS takes the wall's model settings (limitForce on ...) after the wall geometry"));
        }
        let nparam = match rest.get(p + 3).map(|w| w.text.as_str()) {
            Some(g) if g.ends_with("cylinder") => 3,
            _ => 1,
        };
        let mut model_words: Vec<Word> = rest[..p].to_vec();
        model_words.extend(rest.iter().skip(p + 4 + nparam).cloned());
        let (settings, used) = parse_models(&model_words, &cmd.args[2], "fix wall/gran")?;
        if let Some(w) = model_words.get(used) {
            return Err(Diagnostic::error_at(
                w.span,
                format!(
                    "Fix wall/gran: Unknown argument or wrong keyword order: '{}'",
                    w.text
                ),
            ));
        }
        let a = &rest[p..rest.len().min(p + 4)];
        let help = "fix ID group wall/gran model hertz|hooke [tangential history|no_history] primitive type N xplane|yplane|zplane POS | xcylinder|ycylinder|zcylinder R C1 C2";
        let bad = |w: Option<&Word>, what: &str| {
            Diagnostic::error_at(
                w.map(|w| w.span).unwrap_or(cmd.name.span),
                format!("Illegal fix wall/gran command: {what}"),
            )
            .with_help(help)
        };
        match a.first().map(|w| w.text.as_str()) {
            Some("primitive") => {}
            Some("mesh") => {
                return Err(Diagnostic::error_at(
                    a[0].span,
                    "LIGGGHTS mesh walls (fix wall/gran ... mesh n_meshes N meshes ...) are not supported by lmp-rs yet",
                )
                .with_help("use primitive walls: xplane|yplane|zplane|xcylinder|ycylinder|zcylinder"))
            }
            _ => return Err(bad(a.first(), "expected `primitive type N ...`")),
        }
        if a.get(1).map(|w| w.text.as_str()) != Some("type") {
            return Err(bad(a.get(1), "expected `type N` after primitive"));
        }
        let tw = a
            .get(2)
            .ok_or_else(|| bad(None, "missing the wall's atom type"))?;
        let wall_type = args::int(tw, "wall atom type")?;
        if wall_type < 1 || wall_type as usize > world.ntypes {
            return Err(Diagnostic::error_at(
                tw.span,
                format!("wall atom type {wall_type} out of range 1-{}", world.ntypes),
            ));
        }
        let geom = a
            .get(3)
            .ok_or_else(|| bad(None, "missing the wall geometry"))?;
        let (cyl, axis) = match geom.text.as_str() {
            "xplane" => (false, 0),
            "yplane" => (false, 1),
            "zplane" => (false, 2),
            "xcylinder" => (true, 0),
            "ycylinder" => (true, 1),
            "zcylinder" => (true, 2),
            _ => {
                return Err(args::unknown(
                    geom,
                    "primitive wall",
                    &[
                        "xplane",
                        "yplane",
                        "zplane",
                        "xcylinder",
                        "ycylinder",
                        "zcylinder",
                    ],
                ))
            }
        };
        let nparam = if cyl { 3 } else { 1 };
        let mut param = [0.0; 3];
        for (q, v) in param.iter_mut().enumerate().take(nparam) {
            let what = match (cyl, q) {
                (false, _) => "plane position",
                (true, 0) => "cylinder radius",
                _ => "cylinder axis coordinate",
            };
            let w = rest
                .get(p + 4 + q)
                .ok_or_else(|| bad(None, &format!("missing the {what}")))?;
            *v = args::float(w, what)?;
        }
        let geom = if cyl {
            WallGeom::Cylinder {
                axis,
                radius: param[0],
                c: [param[1], param[2]],
            }
        } else {
            WallGeom::Plane {
                axis,
                pos: param[0],
            }
        };
        Ok(LiggghtsWall {
            settings,
            wall_type: wall_type as usize,
            geom,
            mat: Materials::default(),
            nktv2p: world.units.nktv2p,
            dt: world.dt,
            history: Vec::new(),
            history_tags: Vec::new(),
        })
    }

    /// Run init: materials from the property/global fixes; history carried by tag.
    pub fn resolve(
        &mut self,
        props: &Props,
        world: &crate::engine::state::world::World,
    ) -> Result<(), Diagnostic> {
        refuse_2d(world)?;
        self.mat = Materials::from_props(
            props,
            world.ntypes,
            world.units.name,
            &self.settings,
            "fix wall/gran",
        )?;
        self.mat.dim2 = world.dimension == 2;
        self.dt = world.dt;
        if self.history_tags != world.atoms.tag {
            let mut by_tag = std::collections::HashMap::new();
            for (k, t) in self.history_tags.iter().enumerate() {
                if let Some(h) = self.history.get(WALL_HIST * k..WALL_HIST * (k + 1)) {
                    by_tag.insert(*t, h.to_vec());
                }
            }
            self.history.clear();
            for t in &world.atoms.tag {
                match by_tag.get(t) {
                    Some(h) => self.history.extend_from_slice(h),
                    None => self.history.extend_from_slice(&[0.0; WALL_HIST]),
                }
            }
            self.history_tags = world.atoms.tag.clone();
        }
        Ok(())
    }

    /// (per-atom history, its tags) for a restart file (restart.rs).
    pub(crate) fn restart_state(&self) -> (&[f64], &[i64]) {
        (&self.history, &self.history_tags)
    }

    /// Restore [`LiggghtsWall::restart_state`]; `init` remaps the history by tags.
    pub(crate) fn set_restart_state(&mut self, h: &[f64], tags: &[i64]) {
        self.history = h.to_vec();
        self.history_tags = tags.to_vec();
    }

    /// Atoms were re-ordered (new k = old `perm[k]`).
    /// Atoms appended after the known ones start with zero history.
    pub fn atoms_added(&mut self, tags: &[i64]) {
        let from = self.history_tags.len().min(tags.len());
        self.history_tags.extend_from_slice(&tags[from..]);
        self.history.resize(self.history_tags.len() * 3, 0.0);
    }

    pub fn permute(&mut self, perm: &[usize]) {
        let old = std::mem::take(&mut self.history);
        let old_tags = std::mem::take(&mut self.history_tags);
        for &i in perm {
            match old.get(WALL_HIST * i..WALL_HIST * (i + 1)) {
                Some(h) => self.history.extend_from_slice(h),
                None => self.history.extend_from_slice(&[0.0; WALL_HIST]),
            }
            self.history_tags
                .push(old_tags.get(i).copied().unwrap_or(0));
        }
    }

    /// post_force (and its run-setup call, `setup` = true: no shear increment).
    pub fn post_force(
        &mut self,
        atoms: &mut crate::engine::state::system::Atoms,
        group_bit: u32,
        setup: bool,
    ) {
        let n = atoms.len();
        if self.history.len() != WALL_HIST * n {
            self.history.resize(WALL_HIST * n, 0.0);
            self.history_tags = atoms.tag.clone();
        }
        let hs = self.settings.history_size();
        for i in 0..n {
            if atoms.mask[i] & group_bit == 0 {
                continue;
            }
            let radi = atoms.radius[i];
            let (gap, delta) = self.geom.resolve(&atoms.x[i], radi);
            let shear = &mut self.history[WALL_HIST * i..WALL_HIST * i + hs];
            if gap > 0.0 {
                shear.fill(0.0);
                continue;
            }
            let overlap = -gap;
            // sidata.delta = −delta (its untouched components are −0.0)
            let del = [-delta[0], -delta[1], -delta[2]];
            let c = ContactIn {
                del,
                r: radi - overlap,
                wall_overlap: overlap,
                radi,
                radj: 0.0,
                radsum: radi,
                vi: atoms.v[i],
                vj: [0.0; 3],
                wi: atoms.omega[i],
                wj: [0.0; 3],
                meff: atoms.rmass[i],
                mi: atoms.rmass[i],
                mj: 0.0,
                itype: atoms.type_[i],
                jtype: self.wall_type,
                wall: true,
            };
            let o = contact(
                &self.settings,
                &self.mat,
                self.nktv2p,
                &c,
                shear,
                self.dt,
                !setup,
            );
            for d in 0..3 {
                atoms.f[i][d] += o.fi[d];
                atoms.torque[i][d] += o.ti[d];
            }
        }
    }
}

/// `fix ID g wall/gran model ...` (LIGGGHTS syntax; physics.rs forwards it here).
pub fn add_wall(
    phys: &mut crate::engine::physics::Physics,
    cmd: &Command,
    world: &crate::engine::state::world::World,
) -> Result<bool, Diagnostic> {
    let wall = LiggghtsWall::parse(cmd, world)?;
    let group = cmd.args.get(1).ok_or_else(|| args::missing(cmd, "group"))?;
    let fix = crate::engine::physics::fix::Fix {
        id: cmd.args[0].text.clone(),
        group_bit: args::group_bit(world, group)?,
        style: "wall/gran".into(),
        kind: crate::engine::physics::fix::FixKind::LiggghtsWall(Box::new(wall)),
    };
    match phys.fixes.iter().position(|f| f.id == fix.id) {
        Some(k) => phys.fixes[k] = fix,
        None => phys.fixes.push(fix),
    }
    Ok(true)
}

/// Whether the deck is a LIGGGHTS deck (LIGGGHTS's pair style, walls or material
/// properties): its runs then print LIGGGHTS's log layout (engine/liggghts_log.rs).
pub fn is_liggghts_deck(phys: &crate::engine::physics::Physics) -> bool {
    matches!(phys.pair, Some(super::PairStyle::Liggghts(_)))
        || !phys.liggghts_props.list.is_empty()
        || phys.fixes.iter().any(|f| {
            matches!(
                f.kind,
                crate::engine::physics::fix::FixKind::LiggghtsWall(_)
            )
        })
}

/// First line of the header of a deck emitted for LIGGGHTS (`lmp-rs emit --dialect
/// liggghts`): the cli writes `DIR/in.liggghts` with it instead of the LAMMPS note.
pub const EMIT_HEADER_NOTE: &str =
    "LIGGGHTS-PUBLIC 3.8.0 syntax; variables, loops and includes are resolved.";

/// Whether the deck recorded by the emitter (its dry-run engine's physics) can be written
/// for LIGGGHTS as recorded. The recorder writes the commands as given, so a deck in
/// LIGGGHTS syntax goes through unchanged (checked: the emitted in.wall reproduces
/// liggghts's dump byte for byte). LAMMPS-only physics (pair_style granular or gran/*,
/// LAMMPS's fix wall/gran) has no LIGGGHTS equivalent with the same numbers, so it is
/// refused here rather than translated (see lammps_decks/liggghts/README.md).
pub fn check_emit_liggghts(phys: &crate::engine::physics::Physics) -> Result<(), Diagnostic> {
    let help = "LIGGGHTS has other contact formulas (lammps_decks/liggghts/README.md); write the deck with pair_style gran and fix property/global";
    match &phys.pair {
        None | Some(super::PairStyle::Liggghts(_)) => {}
        Some(super::PairStyle::Granular(_)) => {
            return Err(Diagnostic::error(
                "emit --dialect liggghts: pair_style granular has no LIGGGHTS equivalent with the same numbers",
            )
            .with_help(help))
        }
        Some(super::PairStyle::Classic(_)) => {
            return Err(Diagnostic::error(
                "emit --dialect liggghts: pair_style gran/* (LAMMPS) has no LIGGGHTS equivalent with the same numbers",
            )
            .with_help(help))
        }
    }
    for f in &phys.fixes {
        if let crate::engine::physics::fix::FixKind::WallGran(_) = f.kind {
            return Err(Diagnostic::error(format!(
                "emit --dialect liggghts: fix {} is LAMMPS's wall/gran, which LIGGGHTS cannot reproduce",
                f.id
            ))
            .with_help(help));
        }
    }
    Ok(())
}

/// 2-d LIGGGHTS runs differ from LAMMPS's outside the contact law: LIGGGHTS gives discs
/// the mass π r² ρ and `fix nve/sphere` the inertia 0.5 m r² by itself. lmp-rs does the
/// same for `atom_style granular` (World::liggghts_atoms); a 2-d deck that uses LIGGGHTS's
/// physics with `atom_style sphere` would get LAMMPS's sphere masses, so it is refused.
fn refuse_2d(world: &crate::engine::state::world::World) -> Result<(), Diagnostic> {
    if world.dimension == 2 && !world.liggghts_atoms {
        return Err(Diagnostic::error(
            "2-d LIGGGHTS decks need atom_style granular in lmp-rs",
        )
        .with_help("LIGGGHTS uses disc masses (pi r^2 rho) and disc inertia in 2-d; lmp-rs does so for atom_style granular"));
    }
    Ok(())
}
