//! The values of a thermo line and of thermo keywords in variables.

use super::{keyword_static, ThermoNumber, ThermoValue, VType};
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::script::vars::variables::Variables;

impl Engine {
    /// Whether thermo `norm` is on (user setting, else yes only in lj units).
    pub(crate) fn thermo_norm(&self) -> bool {
        self.thermo
            .norm_user
            .unwrap_or(self.world.units.name == "lj")
    }

    /// Evaluate a thermo keyword (also used by `EvalContext::thermo_keyword`).
    pub(crate) fn thermo_keyword_value(&mut self, name: &str) -> Option<Result<f64, Diagnostic>> {
        let key = keyword_static(name)?;
        // between runs a keyword backed by a compute must have been computed this step
        let backing = match key {
            "temp" | "ke" | "etotal" => Some(self.thermo_temp_id.clone()),
            "press" | "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => {
                Some("thermo_press".to_string())
            }
            _ => None,
        };
        if let Some(id) = backing {
            let press = id == "thermo_press";
            let id = id.as_str();
            let uses = self.thermo.fields.iter().any(|f| match f.value {
                ThermoValue::Keyword(k) => {
                    let is_press =
                        matches!(k, "press" | "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz");
                    is_press || (!press && matches!(k, "temp" | "ke" | "etotal"))
                }
                _ => false,
            });
            // LAMMPS needs the thermo style to use the compute and a run init to have happened
            if !self.dry_run && (!uses || self.thermo.init_formats.is_none()) {
                let what = if press { "press" } else { "temp" };
                return Some(Err(Diagnostic::error(format!(
                    "Thermo keyword in variable requires thermo to use/init {what}"
                ))));
            }
            let current = self
                .find_compute(id)
                .map(|ci| self.computes[ci].invoked == Some(self.world.ntimestep))
                .unwrap_or(false);
            if !self.in_run && !self.dry_run && !current {
                return Some(Err(Diagnostic::error(
                    "Compute used in variable thermo keyword between runs is not current",
                )));
            }
        }
        Some(self.eval_keyword(key))
    }

    fn eval_keyword(&mut self, key: &str) -> Result<f64, Diagnostic> {
        let natoms = self.world.atoms.len() as f64;
        let norm = self.thermo_norm() && natoms > 0.0;
        let needs_box = !matches!(
            key,
            "step" | "elapsed" | "elaplong" | "dt" | "time" | "cpu" | "atoms"
        );
        if needs_box && self.world.domain.is_none() {
            return Err(Diagnostic::error(format!(
                "Thermo keyword {key} in variable requires simulation box to be defined"
            )));
        }
        let w = &self.world;
        let d = w.domain.clone();
        let dd = || d.clone().ok_or_else(|| Diagnostic::error("no box"));
        let v = match key {
            "step" => w.ntimestep as f64,
            "elapsed" => (w.ntimestep - self.firststep) as f64,
            "elaplong" => (w.ntimestep - self.beginstep) as f64,
            "dt" => w.dt,
            "time" => self.atime + (w.ntimestep - self.atimestep) as f64 * w.dt,
            "cpu" => {
                if self.in_setup_output {
                    0.0
                } else {
                    self.run_timer
                        .map(|t| t.elapsed().as_secs_f64())
                        .unwrap_or(0.0)
                }
            }
            "atoms" => natoms,
            "temp" => {
                let ci = self
                    .find_compute(&self.thermo_temp_id.clone())
                    .ok_or_else(|| Diagnostic::error("Could not find thermo_temp"))?;
                self.compute_scalar(ci, None)?
            }
            // LIGGGHTS's thermo ke is its compute ke (thermo_kin_eng): Σ m v² · ½mvv2e
            // over all atoms, whatever the temperature's degrees of freedom
            "ke" if self.thermo.liggghts => {
                let mut ke = self.ke_scalar(1);
                if norm {
                    ke /= natoms;
                }
                ke
            }
            "ke" => {
                let ci = self
                    .find_compute(&self.thermo_temp_id.clone())
                    .ok_or_else(|| Diagnostic::error("Could not find thermo_temp"))?;
                let t = self.compute_scalar(ci, None)?;
                let dof = self.temp_dof(ci);
                let mut ke = t;
                ke *= 0.5 * dof * self.world.units.boltz;
                if norm {
                    ke /= natoms;
                }
                ke
            }
            "etotal" => {
                let ke = self.eval_keyword("ke")?;
                let pe = self.eval_keyword("pe")?;
                ke + pe
            }
            // pair styles lmp-rs implements (granular) tally no energy; no bonds exist
            "pe" | "evdwl" | "ecoul" | "epair" | "ebond" | "eangle" | "edihed" | "eimp"
            | "emol" | "elong" | "etail" => 0.0,
            "press" => {
                let ci = self
                    .find_compute("thermo_press")
                    .ok_or_else(|| Diagnostic::error("Could not find thermo_press"))?;
                self.compute_scalar(ci, None)?
            }
            "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => {
                let ci = self
                    .find_compute("thermo_press")
                    .ok_or_else(|| Diagnostic::error("Could not find thermo_press"))?;
                let k = ["pxx", "pyy", "pzz", "pxy", "pxz", "pyz"]
                    .iter()
                    .position(|&s| s == key)
                    .unwrap_or(0);
                self.compute_vector(ci, k + 1, None)?
            }
            "vol" => dd()?.volume(),
            "lx" => dd()?.len(0),
            "ly" => dd()?.len(1),
            "lz" => dd()?.len(2),
            "xlo" => dd()?.lo[0],
            "xhi" => dd()?.hi[0],
            "ylo" => dd()?.lo[1],
            "yhi" => dd()?.hi[1],
            "zlo" => dd()?.lo[2],
            "zhi" => dd()?.hi[2],
            "xlat" => w.lattice_spacing[0],
            "ylat" => w.lattice_spacing[1],
            "zlat" => w.lattice_spacing[2],
            "fmax" => {
                let mut m = 0.0f64;
                for f in &w.atoms.f {
                    m = m.max(f[0].abs()).max(f[1].abs()).max(f[2].abs());
                }
                m
            }
            "fnorm" => {
                let mut s = 0.0;
                for f in &w.atoms.f {
                    s += f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
                }
                s.sqrt()
            }
            _ => {
                return Err(Diagnostic::error(format!(
                    "Thermo keyword {key} is not supported by lmp-rs yet"
                )))
            }
        };
        Ok(v)
    }

    /// Thermo::init at every run: each compute, fix and variable the thermo line names
    /// must still exist (in LAMMPS's order: computes, fixes, variables).
    pub(crate) fn check_thermo_init(&self, vars: &Variables) -> Result<(), Diagnostic> {
        let fields = &self.thermo.fields;
        let missing = |msg: &str| Err(Diagnostic::error(msg.to_string()));
        for f in fields {
            if let ThermoValue::Compute(id, _) = &f.value {
                if self.find_compute(id).is_none() {
                    return missing("Could not find thermo compute ID");
                }
            }
        }
        for f in fields {
            if let ThermoValue::Fix(id, _) | ThermoValue::FixArray(id, ..) = &f.value {
                if !self.fix_exists(id) {
                    return missing("Could not find thermo fix ID");
                }
            }
        }
        for f in fields {
            if let ThermoValue::Variable(name) = &f.value {
                if !vars.exists(name) {
                    return missing("Could not find thermo variable name");
                }
            }
        }
        Ok(())
    }

    /// Values of the current thermo line.
    pub(crate) fn thermo_values(
        &mut self,
        vars: &mut crate::script::vars::variables::Variables,
    ) -> Result<Vec<ThermoNumber>, Diagnostic> {
        let fields = self.thermo.fields.clone();
        let natoms = self.world.atoms.len() as f64;
        let norm = self.thermo_norm() && natoms > 0.0;
        let mut out = Vec::with_capacity(fields.len());
        for f in &fields {
            let v = match &f.value {
                ThermoValue::Keyword(k) => {
                    let x = self.eval_keyword(k)?;
                    if f.vtype == VType::Float {
                        ThermoNumber::Float(x)
                    } else {
                        ThermoNumber::Int(x as i64)
                    }
                }
                ThermoValue::Compute(id, idx) => {
                    let ci = self
                        .find_compute(id)
                        .ok_or_else(|| Diagnostic::error("Could not find thermo compute ID"))?;
                    let (mut x, ext) = if *idx == 0 {
                        let ext = self.computes[ci].extensive_scalar();
                        (self.compute_scalar(ci, Some(vars))?, ext)
                    } else {
                        let ext = self.computes[ci].extensive_vector();
                        (self.compute_vector(ci, *idx, Some(vars))?, ext)
                    };
                    if norm && ext {
                        x /= natoms;
                    }
                    ThermoNumber::Float(x)
                }
                ThermoValue::Fix(id, idx) => {
                    if !self.fix_exists(id) {
                        return Err(Diagnostic::error("Could not find thermo fix ID"));
                    }
                    let mut x = self.fix_value(id, *idx)?;
                    if norm {
                        match self.fix_extensive(id, *idx) {
                            Some(true) => x /= natoms,
                            Some(false) => {}
                            None => {
                                return Err(Diagnostic::error(format!(
                                    "thermo_modify norm yes with fix {id}: lmp-rs does not know whether its values are extensive"
                                )))
                            }
                        }
                    }
                    ThermoNumber::Float(x)
                }
                ThermoValue::FixArray(id, i, j) => {
                    ThermoNumber::Float(self.fix_array_value(id, *i, *j)?)
                }
                ThermoValue::Variable(name) => {
                    if !vars.exists(name) {
                        return Err(Diagnostic::error("Could not find thermo variable name"));
                    }
                    ThermoNumber::Float(vars.evaluate_equal(name, self).map_err(Diagnostic::from)?)
                }
            };
            out.push(v);
        }
        Ok(out)
    }
}

/// LAMMPS's `extscalar` / `extvector` of the fix styles with global values that lmp-rs
/// implements: setforce, freeze and aveforce (the force on the group before the reset)
/// and gravity (its potential energy) are all extensive.
fn fix_style_extensive(style: &str) -> Option<bool> {
    match style {
        "setforce" | "freeze" | "aveforce" | "gravity" => Some(true),
        // LIGGGHTS's stress module sets extvector 1: force, torque and the reference point
        "mesh/surface/stress" => Some(true),
        // the imbalance factor
        "balance" => Some(false),
        _ => None,
    }
}

impl Engine {
    /// Length of fix `id`'s global vector (0: none).
    pub(crate) fn fix_vector_len(&self, id: &str) -> usize {
        if let Some(a) = self.find_ave_time(id) {
            return a.vector_len();
        }
        // the physics side answers None past the end
        (1..=4096)
            .take_while(|&i| self.physics.fix_vector(id, i).is_some())
            .count()
    }

    /// `f_ID` (index 0: the global scalar) or `f_ID[i]` of an existing fix.
    pub(crate) fn fix_value(&self, id: &str, idx: usize) -> Result<f64, Diagnostic> {
        let v = if let Some(a) = self.find_ave_time(id) {
            if idx == 0 {
                a.scalar()
            } else {
                a.vector(idx)
            }
        } else if idx == 0 {
            self.physics.fix_scalar(id)
        } else {
            self.physics.fix_vector(id, idx)
        };
        v.ok_or_else(|| Diagnostic::error(format!("Fix {id} has no global value {idx}")))
    }

    /// A fix of the physics side or an observing one (ave/time, ave/chunk, ave/atom).
    pub(crate) fn fix_exists(&self, id: &str) -> bool {
        self.physics.has_fix(id) || self.observer_exists(id)
    }

    /// Whether value `idx` of fix `id` is extensive (None: unknown to lmp-rs).
    pub(crate) fn fix_extensive(&self, id: &str, idx: usize) -> Option<bool> {
        match self.find_ave_time(id) {
            Some(a) => a.extensive(idx),
            None => self.physics.fix_style(id).and_then(fix_style_extensive),
        }
    }

    /// The fixes thermo prints (f_ID columns).
    pub(crate) fn thermo_fix_ids(&self) -> Vec<String> {
        self.thermo
            .fields
            .iter()
            .filter_map(|f| match &f.value {
                ThermoValue::Fix(id, _) | ThermoValue::FixArray(id, ..) => Some(id.clone()),
                _ => None,
            })
            .collect()
    }
}
