//! Coefficient lookup: the per-type-pair material tables LIGGGHTS derives from
//! `fix property/global` (global_properties.cpp).

use super::settings::{CohesionModel, GranSettings, NormalModel, RollingModel, TangentialModel};
use crate::diag::Diagnostic;
use crate::engine::physics::pair::liggghts_props::Props;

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
    /// hooke/hysteresis: coefficientMaxElasticStiffness (k2max / kn),
    /// coefficientAdhesionStiffness (kc / kn), coefficientPlasticityDepth (φ_f).
    pub kn2k2max: Vec<f64>,
    pub kn2kc: Vec<f64>,
    pub phif: Vec<f64>,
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
        if matches!(s.normal, NormalModel::Hooke | NormalModel::HookeHysteresis) {
            let cv = props.scalar("characteristicVelocity", caller)?;
            if units == "si" && cv < 1e-2 {
                return Err(Diagnostic::error(
                    "characteristicVelocity >= 1e-2 required for SI units",
                ));
            }
            m.char_vel = cv;
        }
        if s.normal == NormalModel::HookeHysteresis {
            let who = "model hooke/hysteresis";
            m.kn2k2max = props.per_type_pair("coefficientMaxElasticStiffness", ntypes, who)?;
            m.kn2kc = props.per_type_pair("coefficientAdhesionStiffness", ntypes, who)?;
            m.phif = props.per_type_pair("coefficientPlasticityDepth", ntypes, who)?;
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

/// The value of a per-type-pair table at index `k` (0 where the table is not used).
#[inline]
pub(super) fn at(v: &[f64], k: usize) -> f64 {
    v.get(k).copied().unwrap_or(0.0)
}
