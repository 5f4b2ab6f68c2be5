//! `fix ID group check/timestep/gran N f_rayleigh f_hertz [warn yes|no] [error yes|no]
//! [vmax V]` (LIGGGHTS-PUBLIC 3.8.0, fix_check_timestep_gran.cpp): every N steps, at the
//! end of the step, the time step as a fraction of the smallest Rayleigh time
//! π r sqrt(ρ/G)/(0.1631 ν + 0.8766) and of a Hertz collision time
//! 2.87 (m²/(r/2 · Y*² · v_rel))^0.2 of the group's spheres (v_rel = 2 v_max), warned
//! about (or an error with `error yes`) above the limits, with LIGGGHTS's words. The
//! fractions are the fix's vector `f_ID[1..3]` (Rayleigh, Hertz, skin).
//!
//! lmp-rs keeps no per-atom density: it is m / (4π/3 r³) (m / (π r²) in 2-d, where
//! LIGGGHTS's granular masses are discs), equal to LIGGGHTS's stored density within an
//! ulp or so. Mesh walls (whose speed LIGGGHTS adds) do not exist in lmp-rs.

use super::template_sphere::{atof, atol, fix_error};
use super::{fix_style_any, FixStyle};
use crate::diag::Diagnostic;
use crate::engine::physics::pair::liggghts_props::Props;
use crate::engine::state::system::Atoms;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

use std::f64::consts::PI;

/// Support rows of the styles this file implements.
pub(crate) const REGISTRY: &[Entry] = &[e(
    "check/timestep/gran",
    Fix,
    Partial,
    "LIGGGHTS: Rayleigh and Hertz time fractions and its warnings (warn, error, vmax); f_ID[1..3]",
)];

const STYLE: &str = "check/timestep/gran";
/// LIGGGHTS's global_properties.h BIG.
const BIG: f64 = 1.0e20;

#[derive(Clone, Debug)]
pub struct CheckTimestepGran {
    id: String,
    pub nevery: i64,
    rayleigh_lim: f64,
    hertz_lim: f64,
    warn: bool,
    error: bool,
    vmax_user: f64,
    /// youngsModulus and poissonsRatio per type (index 1..), resolved at run init.
    y: Vec<f64>,
    nu: Vec<f64>,
    dimension: usize,
    fractions: [f64; 3],
    at: Word,
}

impl CheckTimestepGran {
    pub fn parse(cmd: &Command) -> Result<Self, Diagnostic> {
        let a = &cmd.args;
        let id = a.first().map_or("", |w| w.text.as_str()).to_string();
        let err = |w: &Word, why: &str| fix_error(STYLE, &id, w, why);
        if a.len() < 6 {
            return Err(Diagnostic::error_at(
                a.last().unwrap_or(&cmd.name).span,
                "Illegal fix check/timestep/gran command, not enough arguments",
            ));
        }
        let first = if a[3].text == "check_every_time" {
            4
        } else {
            3
        };
        let Some(hertz_w) = a.get(first + 2) else {
            return Err(Diagnostic::error_at(
                a[a.len() - 1].span,
                "Illegal fix check/timestep/gran command, not enough arguments",
            ));
        };
        let mut c = CheckTimestepGran {
            id: id.clone(),
            nevery: atol(&a[first].text),
            rayleigh_lim: atof(&a[first + 1].text),
            hertz_lim: atof(&hertz_w.text),
            warn: true,
            error: false,
            vmax_user: 0.0,
            y: Vec::new(),
            nu: Vec::new(),
            dimension: 3,
            fractions: [0.0; 3],
            at: a[2].clone(),
        };
        if c.nevery <= 0 {
            return Err(err(&a[first], "nevery must be > 0"));
        }
        let mut k = first + 3;
        while k < a.len() {
            let w = &a[k];
            let Some(v) = a.get(k + 1) else {
                return Err(err(w, &format!("not enough arguments for '{}'", w.text)));
            };
            let yes_no = |why: &str| match v.text.as_str() {
                "yes" => Ok(true),
                "no" => Ok(false),
                _ => Err(err(v, why)),
            };
            match w.text.as_str() {
                "warn" => c.warn = yes_no("expecting 'yes' or 'no' after 'warn'")?,
                "error" => c.error = yes_no("expecting 'yes' or 'no' after 'error'")?,
                "vmax" => c.vmax_user = crate::engine::setup::args::float(v, "vmax")?,
                // LIGGGHTS 3.8.0 loops forever on any other word
                _ => return Err(err(w, &format!("unknown keyword '{}'", w.text))),
            }
            k += 2;
        }
        Ok(c)
    }

    /// FixCheckTimestepGran::init: pair gran and the material properties.
    pub fn resolve(
        &mut self,
        props: &Props,
        ntypes: usize,
        dimension: usize,
        pair_gran: bool,
    ) -> Result<(), Diagnostic> {
        if !pair_gran {
            return Err(Diagnostic::error_at(
                self.at.span,
                "Fix check/timestep/gran can only be used together with: gran",
            ));
        }
        self.y = props.per_type("youngsModulus", ntypes, STYLE)?;
        self.nu = props.per_type("poissonsRatio", ntypes, STYLE)?;
        self.dimension = dimension;
        Ok(())
    }

    /// end_of_step: the fractions, and the warnings (or the error) they raise.
    pub fn end_of_step(
        &mut self,
        atoms: &Atoms,
        group_bit: u32,
        dt: f64,
        skin: f64,
        templates: &[(f64, f64, f64)],
    ) -> Result<Vec<String>, Diagnostic> {
        let (rayleigh, hertz, v_rel, r_min) = self.estimates(atoms, group_bit, templates);
        let fr = dt / rayleigh;
        let fh = dt / hertz;
        let fs = (v_rel * dt) / skin;
        self.fractions = [fr, fh, fs];
        let mut out = Vec::new();
        if !(self.error || self.warn) {
            return Ok(out);
        }
        let mut report = |text: String, line: u32| -> Result<(), Diagnostic> {
            if self.error {
                return Err(fix_error(STYLE, &self.id, &self.at, &text));
            }
            out.push(format!(
                "WARNING: {text} (./src/fix_check_timestep_gran.cpp:{line})"
            ));
            Ok(())
        };
        if fr > self.rayleigh_lim {
            report(
                format!("time-step is {:.6} % of rayleigh time", fr * 100.),
                200,
            )?;
        }
        if fh > self.hertz_lim {
            report(
                format!("time-step is {:.6} % of hertz time", fh * 100.),
                208,
            )?;
        }
        if fs > 1.0 {
            report(format!("time step too large or skin too small - particles may relatively travel a distance of {:.6} per time-step, but skin is {:.6}", v_rel * dt, skin), 217)?;
        }
        if v_rel * dt > r_min {
            report("time step way too large - particles relativley move further than the minimum radius in one step".into(), 226)?;
        }
        Ok(out)
    }

    /// calc_rayleigh_hertz_estims: (Rayleigh time, Hertz time, v_rel_max, r_min).
    /// `templates` are the (radius, mass, density) of the particle templates: LIGGGHTS
    /// keeps an inserted sphere's density as the template's, which its mass divided by
    /// the volume does not always give back to the last bit (r 5 mm, ρ 2500).
    fn estimates(
        &self,
        atoms: &Atoms,
        group_bit: u32,
        templates: &[(f64, f64, f64)],
    ) -> (f64, f64, f64, f64) {
        let mut rayleigh = BIG;
        let mut r_min = BIG;
        let mut vmax_sqr: f64 = 0.0;
        let density = |i: usize| {
            let r = atoms.radius[i];
            let m = atoms.rmass[i];
            if let Some(t) = templates.iter().find(|t| t.0 == r && t.1 == m) {
                return t.2;
            }
            if self.dimension == 2 {
                atoms.rmass[i] / (PI * r * r)
            } else {
                atoms.rmass[i] / (4.0 * PI / 3.0 * r * r * r)
            }
        };
        for i in 0..atoms.len() {
            if atoms.mask[i] & group_bit == 0 {
                continue;
            }
            let t = atoms.type_[i];
            let rad = atoms.radius[i];
            let nu = self.nu[t];
            let shear_mod = self.y[t] / (2. * (nu + 1.));
            let ti = PI * rad * (density(i) / shear_mod).sqrt() / (0.1631 * nu + 0.8766);
            if ti < rayleigh {
                rayleigh = ti;
            }
            let v = atoms.v[i];
            let vsq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            if vsq > vmax_sqr {
                vmax_sqr = vsq;
            }
            if rad < r_min {
                r_min = rad;
            }
        }
        if self.vmax_user * self.vmax_user > vmax_sqr {
            vmax_sqr = self.vmax_user * self.vmax_user;
        }
        let v_rel = f64::max(2. * vmax_sqr.sqrt(), vmax_sqr.sqrt() + 0.0);
        let mut hertz: f64 = 1000000.;
        // !MathExtraLiggghts::compDouble(v_rel, 0.0): |v_rel| not below 1e-13
        if !(v_rel < 1e-13 && v_rel > -1e-13) {
            for i in 0..atoms.len() {
                if atoms.mask[i] & group_bit == 0 {
                    continue;
                }
                let t = atoms.type_[i];
                let (y, nu) = (self.y[t], self.nu[t]);
                let eeff = 1. / ((1. - nu.powf(2.)) / y + (1. - nu.powf(2.)) / y);
                let r = atoms.radius[i];
                let meff = 4. * r * r * r * PI / 3. * density(i);
                let reff = r / 2.;
                let h = 2.87 * (meff * meff / (reff * eeff * eeff * v_rel)).powf(0.2);
                if h < hertz {
                    hertz = h;
                }
            }
        }
        (rayleigh, hertz, v_rel, r_min)
    }
}

impl FixStyle for CheckTimestepGran {
    /// f_ID[1..3]: the Rayleigh, Hertz and skin fractions of the last check.
    fn vector(&self, i: usize) -> Option<f64> {
        self.fractions.get(i.checked_sub(1)?).copied()
    }

    fix_style_any!();
}
