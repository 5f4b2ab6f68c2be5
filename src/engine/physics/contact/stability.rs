//! Critical timestep of a contact model, for the run-setup warning and for explaining a
//! blown-up run (NaN/Inf) to the user.
//!
//! Velocity Verlet on an undamped linear spring of stiffness k and reduced mass m* is
//! stable only for dt < 2/ω with ω = sqrt(k/m*) ([`critical_timestep`] returns exactly
//! this bound). Hertz contacts stiffen with overlap: k(δ) = dF/dδ = 2·E*·sqrt(R*·δ), and
//! the largest overlap of a head-on impact at speed v follows from energy balance,
//! ½·m*·v² = (8/15)·E*·sqrt(R*)·δ_max^{5/2}, so the bound uses k(δ_max). Stable is not
//! accurate: a contact lasts t_c = π·sqrt(m*/k) (Hooke) and resolving it needs 10-50
//! steps, hence the warning fires above [`SAFE_FRACTION`] of the bound (dt > 0.2/ω,
//! about t_c/16).
//!
//! Nothing here knows the pair styles or fixes: the caller (`Physics`) names each type
//! pair's law and the accelerations of the gravity fixes.

/// The run setup warns when dt exceeds this fraction of [`critical_timestep`].
pub const SAFE_FRACTION: f64 = 0.1;

/// Normal contact law of one pair of particle types.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactLaw {
    /// F = kn·δ (`pair_style granular ... hooke`, `gran/hooke[/history]`).
    Hooke { kn: f64 },
    /// F = (4/3)·E*·sqrt(R*)·δ^{3/2} (`hertz/material`, `dmt`, `jkr`; `hertz kn` and
    /// `gran/hertz/history` with kn = (4/3)·E*). E* is the effective Young's modulus
    /// E*⁻¹ = (1-ν₁²)/E₁ + (1-ν₂²)/E₂, R* = R₁R₂/(R₁+R₂).
    Hertz { e_star: f64, r_star: f64 },
}

/// Stability bound of velocity Verlet for one contact: 2·sqrt(m*/k), with k = kn for
/// Hooke and k = 2·E*·sqrt(R*·δ_max) for Hertz, δ_max the overlap of a head-on impact at
/// relative speed `v_impact` (ignored for Hooke). `m_star` = m₁m₂/(m₁+m₂) (m₁ against a
/// wall or frozen particle). Returns +∞ when there is no bound (zero stiffness, Hertz at
/// v = 0) and NaN for non-physical input (negative or NaN arguments).
pub fn critical_timestep(law: ContactLaw, m_star: f64, v_impact: f64) -> f64 {
    let k = match law {
        ContactLaw::Hooke { kn } => kn,
        ContactLaw::Hertz { e_star, r_star } => {
            if e_star.is_nan() || r_star.is_nan() || v_impact.is_nan() || v_impact < 0.0 {
                return f64::NAN;
            }
            if e_star <= 0.0 || r_star <= 0.0 {
                return if e_star < 0.0 || r_star < 0.0 {
                    f64::NAN
                } else {
                    f64::INFINITY
                };
            }
            let delta =
                (15.0 * m_star * v_impact * v_impact / (16.0 * e_star * r_star.sqrt())).powf(0.4);
            2.0 * e_star * (r_star * delta).sqrt()
        }
    };
    if k.is_nan() || m_star.is_nan() || k < 0.0 || m_star < 0.0 {
        return f64::NAN;
    }
    if k == 0.0 {
        return f64::INFINITY;
    }
    2.0 * (m_star / k).sqrt()
}

/// The smallest critical timestep over the deck's type pairs, and what it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    pub dt_crit: f64,
    pub law: ContactLaw,
    pub types: (usize, usize),
    pub m_star: f64,
    pub v_impact: f64,
}

impl Estimate {
    /// "hertz, types 1-1, m* = ..., R* = ..., E* = ..., v = ..." for messages.
    pub fn describe(&self) -> String {
        let g = |x: f64| {
            crate::io::printf::c_format("%.4g", &[crate::io::printf::FmtArg::Float(x)])
                .unwrap_or_default()
        };
        let (a, b) = self.types;
        match self.law {
            ContactLaw::Hooke { kn } => format!(
                "hooke, types {a}-{b}: 2*sqrt(m*/kn) with m* = {}, kn = {}",
                g(self.m_star),
                g(kn)
            ),
            ContactLaw::Hertz { e_star, r_star } => format!(
                "hertz, types {a}-{b}: 2*sqrt(m*/k) at the overlap of an impact at speed {}, m* = {}, R* = {}, E* = {}",
                g(self.v_impact),
                g(self.m_star),
                g(r_star),
                g(e_star)
            ),
        }
    }
}

/// The atoms the estimate samples (per-atom arrays of equal length).
#[derive(Clone, Copy)]
pub struct Sample<'a> {
    pub type_: &'a [usize],
    pub radius: &'a [f64],
    pub rmass: &'a [f64],
    pub v: &'a [[f64; 3]],
}

/// The smallest critical timestep over the type pairs 1..=`ntypes` of the atoms present
/// (smallest radius and mass per type; impact speed twice the fastest atom, or the free
/// fall over `span` under each acceleration of `gravity`, whichever is larger). `law_of`
/// gives the normal law of type pair (i, j), i ≤ j, at effective radius R*. None without
/// atoms or a finite bound.
pub fn smallest_bound(
    ntypes: usize,
    atoms: Sample<'_>,
    span: Option<f64>,
    gravity: impl Iterator<Item = [f64; 3]>,
    law_of: impl Fn(usize, usize, f64) -> Option<ContactLaw>,
) -> Option<Estimate> {
    let n = ntypes;
    let mut rmin = vec![f64::INFINITY; n + 1];
    let mut mmin = vec![f64::INFINITY; n + 1];
    let mut vmax: f64 = 0.0;
    let per_atom = atoms.type_.iter().zip(atoms.radius).zip(atoms.rmass);
    for (((&t, &r), &m), v) in per_atom.zip(atoms.v) {
        if t > n {
            continue;
        }
        rmin[t] = rmin[t].min(r);
        mmin[t] = mmin[t].min(m);
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        // a non-finite speed is the NaN check's business, not an impact speed
        if speed.is_finite() {
            vmax = vmax.max(speed);
        }
    }
    let mut v_impact = 2.0 * vmax;
    if let Some(span) = span {
        for acc in gravity {
            let g = (acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]).sqrt();
            v_impact = v_impact.max((2.0 * g * span).sqrt());
        }
    }
    let mut best: Option<Estimate> = None;
    for i in 1..=n {
        for j in i..=n {
            if !(rmin[i].is_finite() && rmin[j].is_finite()) {
                continue;
            }
            let r_star = rmin[i] * rmin[j] / (rmin[i] + rmin[j]);
            let m_star = mmin[i] * mmin[j] / (mmin[i] + mmin[j]);
            let Some(law) = law_of(i, j, r_star) else {
                continue;
            };
            let dt_crit = critical_timestep(law, m_star, v_impact);
            if dt_crit.is_finite() && best.as_ref().is_none_or(|b| dt_crit < b.dt_crit) {
                best = Some(Estimate {
                    dt_crit,
                    law,
                    types: (i, j),
                    m_star,
                    v_impact,
                });
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hooke_bound_is_two_over_omega() {
        let dt = critical_timestep(ContactLaw::Hooke { kn: 4.0 }, 1.0, 0.0);
        assert_eq!(dt, 1.0);
    }

    #[test]
    fn hertz_bound_from_energy_balance() {
        // Closed form: δ = (15·m·v²/(16·E·sqrt R))^{2/5}, k = 2E·sqrt(Rδ).
        let (e, r, m, v): (f64, f64, f64, f64) = (1.0e7, 0.005, 1.0e-3, 1.0);
        let delta = (15.0 * m * v * v / (16.0 * e * r.sqrt())).powf(0.4);
        let k = 2.0 * e * (r * delta).sqrt();
        let dt = critical_timestep(
            ContactLaw::Hertz {
                e_star: e,
                r_star: r,
            },
            m,
            v,
        );
        assert!((dt - 2.0 * (m / k).sqrt()).abs() <= 1e-15 * dt);
        // faster impacts overlap more and need a shorter step
        assert!(
            critical_timestep(
                ContactLaw::Hertz {
                    e_star: e,
                    r_star: r
                },
                m,
                10.0
            ) < dt
        );
        assert_eq!(
            critical_timestep(
                ContactLaw::Hertz {
                    e_star: e,
                    r_star: r
                },
                m,
                0.0
            ),
            f64::INFINITY
        );
        assert!(critical_timestep(ContactLaw::Hooke { kn: -1.0 }, m, v).is_nan());
    }
}
