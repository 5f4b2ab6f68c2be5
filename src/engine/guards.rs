//! Run-time guards: the critical-timestep warning at run setup, the NaN/Inf check of
//! positions, velocities and forces (at thermo output and after each neighbour build,
//! never per contact), and the atom IDs behind a lost-atom count.

use super::physics::contact::stability::{Estimate, SAFE_FRACTION};
use super::Engine;
use crate::diag::Diagnostic;
use crate::io::printf::fmt_shortest;
use crate::script::command::Env;

/// Engine state of these guards.
#[derive(Clone, Debug, Default)]
pub struct Guards {
    /// Estimate of the last run setup.
    pub estimate: Option<Estimate>,
    /// Timesteps already warned about (bits), so each is reported once.
    warned: Vec<u64>,
    /// Neighbour builds at the last check.
    builds: u64,
    /// Sorted atom IDs at the last lost-atom check.
    pub tags_ref: Vec<i64>,
}

impl Engine {
    /// Run setup: estimate the critical timestep and warn once per timestep when it is
    /// above the safe fraction (on the screen; LAMMPS has no such warning, and logs are
    /// compared with lmp's).
    pub(crate) fn stability_setup(&mut self, env: &mut Env) {
        self.guards.builds = 0;
        let est = self.physics.critical_timestep_estimate(&self.world);
        let dt = self.world.dt;
        if let Some(e) = &est {
            let safe = SAFE_FRACTION * e.dt_crit;
            if dt > safe && !self.guards.warned.contains(&dt.to_bits()) {
                self.guards.warned.push(dt.to_bits());
                // screen only: the log stays line-for-line comparable with lmp's
                env.out.screen_line(&format!(
                    "WARNING: Timestep {} is {}x the estimated critical timestep {} ({}); \
                     keep it below {} ({} of critical) for a stable run",
                    fmt_shortest(dt),
                    ratio(dt / e.dt_crit),
                    g4(e.dt_crit),
                    e.describe(),
                    g4(safe),
                    fmt_shortest(SAFE_FRACTION)
                ));
            }
        }
        self.guards.estimate = est;
    }

    /// After a step: check for non-finite state on thermo steps and after a rebuild.
    pub(crate) fn fault_check(&mut self, thermo_step: bool) -> Result<(), Diagnostic> {
        let builds = self.physics.neighbor_stats().1;
        if !thermo_step && builds == self.guards.builds {
            return Ok(());
        }
        self.guards.builds = builds;
        let a = &self.world.atoms;
        let bad = |v: &[[f64; 3]]| v.iter().position(|x| !x.iter().all(|c| c.is_finite()));
        let found = [("position", &a.x), ("velocity", &a.v), ("force", &a.f)]
            .into_iter()
            .find_map(|(what, v)| bad(v).map(|i| (what, i, v[i])))
            .or_else(|| {
                bad(&a.omega)
                    .map(|i| ("angular velocity", i, a.omega[i]))
                    .or_else(|| bad(&a.torque).map(|i| ("torque", i, a.torque[i])))
            });
        let Some((what, i, val)) = found else {
            return Ok(());
        };
        let nbad = (0..a.len())
            .filter(|&k| {
                [a.x[k], a.v[k], a.f[k], a.omega[k], a.torque[k]]
                    .iter()
                    .flatten()
                    .any(|c| !c.is_finite())
            })
            .count();
        let step = self.world.ntimestep;
        let dt = self.world.dt;
        let cause = match (&self.guards.estimate, self.unsafe_timestep()) {
            (_, Some(c)) => format!("likely cause: {c}"),
            (Some(e), None) => format!(
                "the timestep {} is only {}x the estimated critical timestep {}, so the likely \
                 cause is the setup: overlapping or zero-size particles, extreme coefficients \
                 or velocities",
                fmt_shortest(dt),
                ratio(dt / e.dt_crit),
                g4(e.dt_crit)
            ),
            (None, None) => {
                "likely cause: an unstable setup (no contact model to estimate a critical \
                     timestep from): check the timestep, masses and applied forces"
                    .to_string()
            }
        };
        Err(Diagnostic::error(format!(
            "Non-finite {what} of atom {} at step {step} ({}, {}, {}); {nbad} atom(s) affected; {cause}",
            a.tag[i],
            fmt_shortest(val[0]),
            fmt_shortest(val[1]),
            fmt_shortest(val[2]),
        ))
        .with_help(
            "LAMMPS accepts this and goes on integrating NaN or infinite values; lmp-rs \
             stops the run here, with the log and dumps written so far",
        ))
    }

    /// "the timestep ... is Nx the estimated critical timestep ..." when dt is above the
    /// safe fraction of the last setup's estimate.
    pub(crate) fn unsafe_timestep(&self) -> Option<String> {
        let e = self.guards.estimate.as_ref()?;
        let dt = self.world.dt;
        (dt > SAFE_FRACTION * e.dt_crit).then(|| {
            format!(
                "the timestep {} is {}x the estimated critical timestep {} ({}); use at most {}",
                fmt_shortest(dt),
                ratio(dt / e.dt_crit),
                g4(e.dt_crit),
                e.describe(),
                g4(SAFE_FRACTION * e.dt_crit)
            )
        })
    }

    /// The IDs lost since the last check (sorted), and remember the current ones.
    pub(crate) fn lost_ids(&mut self) -> Vec<i64> {
        let mut now = self.world.atoms.tag.clone();
        now.sort_unstable();
        let mut lost = Vec::new();
        let (mut i, mut j) = (0, 0);
        let old = &self.guards.tags_ref;
        while i < old.len() {
            if j < now.len() && now[j] == old[i] {
                i += 1;
                j += 1;
            } else if j < now.len() && now[j] < old[i] {
                j += 1;
            } else {
                lost.push(old[i]);
                i += 1;
            }
        }
        self.guards.tags_ref = now;
        lost
    }

    /// Remember the atom IDs when the atom count grew (or at the first check).
    pub(crate) fn note_tags(&mut self) {
        if self.guards.tags_ref.len() != self.world.atoms.len() {
            self.guards.tags_ref = self.world.atoms.tag.clone();
            self.guards.tags_ref.sort_unstable();
        }
    }
}

fn g4(x: f64) -> String {
    crate::io::printf::c_format("%.4g", &[crate::io::printf::FmtArg::Float(x)]).unwrap_or_default()
}

fn ratio(x: f64) -> String {
    crate::io::printf::c_format("%.3g", &[crate::io::printf::FmtArg::Float(x)]).unwrap_or_default()
}
