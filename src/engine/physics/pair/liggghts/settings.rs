//! `pair_style gran` settings: the model enums and the parser of the model words shared
//! by `pair_style gran` and LIGGGHTS's `fix wall/gran`.

use crate::diag::Diagnostic;
use crate::engine::setup::args;
use crate::script::command::Word;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalModel {
    Hertz,
    Hooke,
    /// `hooke/hysteresis`: Hooke's stiffness with a plastic unloading branch and adhesion
    /// (hysteresis.rs); keeps the largest overlap as contact history.
    HookeHysteresis,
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

/// The slot of hooke/hysteresis's largest overlap in a contact's history. It is slot 3
/// whatever the tangential model (slots 0-2 then unused), because slot 3 is the one the
/// history transfer keeps unsigned for the partner's view (LIGGGHTS registers deltaMax
/// without sign flip; the `rescale` rule of [`crate::engine::physics::pair::Pair::history_layout`]).
pub const DELTA_MAX: usize = 3;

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
    /// History values per contact: 3 tangential (history), hooke/hysteresis's largest
    /// overlap at 3, then 3 rolling (epsd, epsd2).
    pub fn history_size(&self) -> usize {
        self.rolling_offset() + if self.rolling_history() { 3 } else { 0 }
    }

    /// Where the rolling torque's history starts (after the tangential shear and the
    /// largest overlap).
    pub(super) fn rolling_offset(&self) -> usize {
        if self.normal == NormalModel::HookeHysteresis {
            DELTA_MAX + 1
        } else if self.tangential == TangentialModel::History {
            3
        } else {
            0
        }
    }

    fn rolling_history(&self) -> bool {
        matches!(self.rolling, RollingModel::Epsd | RollingModel::Epsd2)
    }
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
        "hooke/hysteresis" => NormalModel::HookeHysteresis,
        "hertz/stiffness"
        | "hooke/stiffness"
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
        _ => {
            return Err(args::unknown(
                m,
                "model",
                &["hertz", "hooke", "hooke/hysteresis"],
            ))
        }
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
    let k = parse_switches(a, k, &mut s, anchor, what)?;
    Ok((s, k))
}

/// The model settings after the model words: `key on|off` pairs from `a[k]` on, up to
/// the first word that is not such a key; returns the index of that word.
fn parse_switches(
    a: &[Word],
    mut k: usize,
    s: &mut GranSettings,
    anchor: &Word,
    what: &str,
) -> Result<usize, Diagnostic> {
    let word = |k: usize, why: &str| {
        a.get(k).ok_or_else(|| {
            Diagnostic::error_at(anchor.span, format!("Illegal {what} command: {why}"))
        })
    };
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
            // hooke/hysteresis registers Hooke's keys but reads neither this nor limitForce
            "ktToKnUser" if s.normal == NormalModel::HookeHysteresis => {}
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
    Ok(k)
}
