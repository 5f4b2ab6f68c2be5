//! LIGGGHTS's `fix ID group heat/gran initial_temperature T0 [contact_area overlap|
//! projection|constant A]` (= heat/gran/conduction; facts from fix_heat_gran.cpp,
//! fix_heat_gran_conduction.cpp and fix_scalar_transport_equation.cpp):
//!
//! - each particle carries a temperature (LIGGGHTS's property/atom `Temp`, T0 for
//!   every atom, inserted ones too) and a heat flux (`heatFlux`);
//! - a step zeroes the flux (initial_integrate), adds the conduction of every touching
//!   pair of the pair style's neighbour list, in list order, after the forces
//!   (post_force): q = (T_j − T_i)·4 k_i k_j/(k_i + k_j)·√A, A the contact area
//!   (overlap: the lens area of the two spheres, or π min(r)² when one holds the
//!   other's centre), then advances T += q dt/(m c) for the group's atoms
//!   (final_integrate, skipped where |c| ≤ 1e-8);
//! - the run setup computes no flux: `heatFlux` keeps the last step's;
//! - `f_ID` is Σ c m T over the atoms, in their order; `f_ID`, `f_Temp` (per atom) are
//!   T, `f_heatFlux` the flux, `f_heatSource` the source each atom adds to it (0 unless
//!   `set ... property/atom heatSource` gives one).
//!
//! k and c are `fix property/global thermalConductivity|thermalCapacity peratomtype`.
//! The values follow the atoms by tag: sorting, insertion and deletion keep them.

use super::{fix_style_any, FixStyle};
use crate::diag::Diagnostic;
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::pair::liggghts_props::Props;
use crate::engine::physics::particles::Particles;
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;
use crate::io::printf::{c_format, FmtArg};
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};
use std::collections::HashMap;

/// Support rows of the styles this file implements.
pub(crate) const REGISTRY: &[Entry] = &[
    e(
        "heat/gran",
        Fix,
        Partial,
        "LIGGGHTS: initial_temperature, contact_area overlap|projection|constant; conduction through particle contacts; f_ID = sum c m T; per-atom f_Temp, f_heatFlux, f_heatSource (set property/atom Temp|heatFlux|heatSource); area_correction, store_contact_data refused",
    ),
    e(
        "heat/gran/conduction",
        Fix,
        Partial,
        "as heat/gran",
    ),
];

/// LIGGGHTS's SMALL_FIX_HEAT_GRAN: a conductivity below it conducts nothing.
const SMALL_K: f64 = 1e-6;
/// fix transportequation/scalar's SMALL: a capacity at most this is not integrated.
const SMALL_C: f64 = 1e-8;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactArea {
    Overlap,
    Projection,
    Constant(f64),
}

#[derive(Clone, Debug)]
pub struct HeatGran {
    /// The initial temperature as the transport equation receives it (%f, then %e).
    pub t0: f64,
    pub area: ContactArea,
    /// Temp, heatFlux per atom, with the tags of the atoms they belong to.
    pub temp: Vec<f64>,
    pub flux: Vec<f64>,
    /// heatSource per atom (`set ... property/atom heatSource`; 0 for new atoms).
    pub source: Vec<f64>,
    tags: Vec<i64>,
    /// Per type (index = type): conductivity, capacity (run init).
    conductivity: Vec<f64>,
    capacity: Vec<f64>,
    dt: f64,
    /// Σ c m T after the last update (the thermo's f_ID).
    sum: f64,
}

fn fix_error(w: &Word, style: &str, msg: &str) -> Diagnostic {
    Diagnostic::error_at(w.span, format!("Fix {style} (id ...): {msg}"))
}

/// A C `atof` of `%f`/`%e` text made by the C library: the two conversions LIGGGHTS
/// puts T0 through before it is the atoms' value.
fn through_printf(x: f64, spec: &str) -> f64 {
    c_format(spec, &[FmtArg::Float(x)])
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(x)
}

impl HeatGran {
    /// `fix ID group heat/gran initial_temperature T0 [keywords]`.
    pub fn parse(cmd: &Command) -> Result<Self, Diagnostic> {
        let style = &cmd.args[2];
        let a = &cmd.args[3..];
        let s = style.text.as_str();
        if a.len() < 2 {
            return Err(fix_error(style, s, "not enough arguments"));
        }
        if a[0].text != "initial_temperature" {
            return Err(fix_error(
                &a[0],
                s,
                "expecting keyword 'initial_temperature'",
            ));
        }
        let t0 = super::template_sphere::atof(&a[1].text);
        let t0 = through_printf(through_printf(t0, "%f"), "%e");
        let mut area = ContactArea::Overlap;
        let mut k = 2;
        while k < a.len() {
            let w = &a[k];
            let v = a.get(k + 1);
            match w.text.as_str() {
                "contact_area" => {
                    area = match v.map(|v| v.text.as_str()) {
                        Some("overlap") => ContactArea::Overlap,
                        Some("projection") => ContactArea::Projection,
                        Some("constant") => {
                            let c = a.get(k + 2).ok_or_else(|| {
                                fix_error(
                                    w,
                                    s,
                                    "not enough arguments for keyword 'contact_area constant'",
                                )
                            })?;
                            let x = super::template_sphere::atof(&c.text);
                            if x <= 0.0 {
                                return Err(fix_error(
                                    c,
                                    s,
                                    "'contact_area constant' value must be > 0",
                                ));
                            }
                            k += 1;
                            ContactArea::Constant(x)
                        }
                        _ => return Err(fix_error(
                            v.unwrap_or(w),
                            s,
                            "expecting 'overlap', 'projection' or 'constant' after 'contact_area'",
                        )),
                    };
                    k += 2;
                }
                "area_correction" | "store_contact_data" => {
                    let on = v.is_some_and(|v| v.text == "yes");
                    if on {
                        return Err(Diagnostic::error_at(
                            w.span,
                            format!(
                                "fix heat/gran {} yes is not supported by lmp-rs yet",
                                w.text
                            ),
                        ));
                    }
                    if !matches!(v.map(|v| v.text.as_str()), Some("no")) {
                        return Err(fix_error(
                            w,
                            s,
                            &format!("expecting 'yes' or 'no' after '{}'", w.text),
                        ));
                    }
                    k += 2;
                }
                _ if s == "heat/gran/conduction" => return Err(fix_error(w, s, "unknown keyword")),
                // heat/gran stops reading at an unknown word (LIGGGHTS ignores the rest)
                _ => break,
            }
        }
        Ok(HeatGran {
            t0,
            area,
            temp: Vec::new(),
            flux: Vec::new(),
            source: Vec::new(),
            tags: Vec::new(),
            conductivity: Vec::new(),
            capacity: Vec::new(),
            dt: 0.0,
            sum: 0.0,
        })
    }

    /// Put the per-atom values in the atoms' current order: known tags keep theirs, new
    /// atoms get T0 and no flux.
    pub fn follow(&mut self, tags: &[i64]) {
        if self.tags == tags {
            return;
        }
        let old: HashMap<i64, usize> = self.tags.iter().enumerate().map(|(k, &t)| (t, k)).collect();
        let n = tags.len();
        let (mut temp, mut flux, mut source) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        for t in tags {
            match old.get(t) {
                Some(&k) => {
                    temp.push(self.temp[k]);
                    flux.push(self.flux[k]);
                    source.push(self.source[k]);
                }
                None => {
                    temp.push(self.t0);
                    flux.push(0.0);
                    source.push(0.0);
                }
            }
        }
        self.temp = temp;
        self.flux = flux;
        self.source = source;
        self.tags = tags.to_vec();
    }

    /// Run init: the material tables (FixHeatGranCond::init, the transport equation's).
    pub fn resolve(&mut self, props: &Props, world: &World, gran: bool) -> Result<(), Diagnostic> {
        if !gran {
            return Err(Diagnostic::error(
                "Fix heat/gran (id ...): needs a granular pair style to be used",
            ));
        }
        let who = "heat/gran";
        let n = world.ntypes;
        self.conductivity = props.per_type("thermalConductivity", n, who)?;
        if self.conductivity.iter().skip(1).any(|&k| k < 0.0) {
            return Err(Diagnostic::error(
                "Fix heat/gran/conduction: Thermal conductivity must not be < 0",
            ));
        }
        self.capacity = props.per_type("thermalCapacity", n, who)?;
        self.dt = world.dt;
        self.follow(&world.atoms.tag);
        self.sum = self.total(&world.atoms);
        Ok(())
    }

    /// Σ c m T in atom order (FixScalarTransportEquation::compute_scalar).
    fn total(&self, atoms: &Atoms) -> f64 {
        let mut s = 0.0;
        for i in 0..atoms.len().min(self.temp.len()) {
            let c = self.capacity.get(atoms.type_[i]).copied().unwrap_or(0.0);
            s += c * atoms.rmass[i] * self.temp[i];
        }
        s
    }

    /// The contact area of a touching pair at distance r.
    #[inline]
    fn contact_area(&self, r: f64, radi: f64, radj: f64) -> f64 {
        match self.area {
            ContactArea::Overlap => {
                if r < radi.max(radj) {
                    let a = radi.min(radj);
                    a * (a * std::f64::consts::PI)
                } else {
                    -std::f64::consts::PI / 4.0
                        * ((r - radi - radj)
                            * (r + radi - radj)
                            * (r - radi + radj)
                            * (r + radi + radj))
                        / (r * r)
                }
            }
            ContactArea::Projection => {
                let m = radi.max(radj);
                std::f64::consts::PI * m * m
            }
            ContactArea::Constant(a) => a,
        }
    }

    /// post_force: the conduction of every touching pair of the half list `list` over
    /// particles `p` (owned atoms first, as the atoms; ghosts take their owner's T).
    pub fn conduct(&mut self, p: &Particles, list: &NeighList, group_bit: u32, newton_pair: bool) {
        let nlocal = p.nlocal;
        self.follow(&p.tag[..nlocal]);
        let owner: HashMap<i64, usize> = if p.nall() > nlocal {
            p.tag[..nlocal]
                .iter()
                .enumerate()
                .map(|(k, &t)| (t, k))
                .collect()
        } else {
            HashMap::new()
        };
        let temp_of = |j: usize, temp: &[f64]| -> f64 {
            if j < nlocal {
                temp[j]
            } else {
                owner.get(&p.tag[j]).map_or(0.0, |&k| temp[k])
            }
        };
        for i in 0..nlocal {
            let xi = p.x[i];
            let radi = p.radius[i];
            for slot in list.first[i]..list.first[i + 1] {
                let j = list.j[slot] as usize;
                if p.mask[i] & group_bit == 0 && p.mask[j] & group_bit == 0 {
                    continue;
                }
                let delx = xi[0] - p.x[j][0];
                let dely = xi[1] - p.x[j][1];
                let delz = xi[2] - p.x[j][2];
                let rsq = delx * delx + dely * dely + delz * delz;
                let radj = p.radius[j];
                let radsum = radi + radj;
                if rsq >= radsum * radsum {
                    continue;
                }
                let r = rsq.sqrt();
                let area = self.contact_area(r, radi, radj);
                let ki = self.conductivity.get(p.type_[i]).copied().unwrap_or(0.0);
                let kj = self.conductivity.get(p.type_[j]).copied().unwrap_or(0.0);
                let hc = if ki < SMALL_K || kj < SMALL_K {
                    0.0
                } else {
                    4. * ki * kj / (ki + kj) * area.sqrt()
                };
                let q = (temp_of(j, &self.temp) - self.temp[i]) * hc;
                self.flux[i] += q;
                if newton_pair || j < nlocal {
                    if let Some(f) = self.flux.get_mut(j) {
                        *f -= q;
                    }
                }
            }
        }
    }

    /// `set ... property/atom Temp|heatFlux V` on the selected atoms; the count set.
    pub fn set_property(&mut self, name: &str, tags: &[i64], select: &[bool], v: f64) -> usize {
        self.follow(tags);
        let dst = match name {
            "Temp" => &mut self.temp,
            "heatSource" => &mut self.source,
            _ => &mut self.flux,
        };
        let mut n = 0;
        for (k, d) in dst.iter_mut().enumerate() {
            if select.get(k).copied().unwrap_or(false) {
                *d = v;
                n += 1;
            }
        }
        n
    }

    /// Per-atom values of LIGGGHTS's property `name` (Temp, heatFlux, heatSource) in the
    /// atoms' order.
    pub fn property(&mut self, name: &str, tags: &[i64]) -> Option<Vec<f64>> {
        self.follow(tags);
        match name {
            "Temp" => Some(self.temp.clone()),
            "heatFlux" => Some(self.flux.clone()),
            "heatSource" => Some(self.source.clone()),
            _ => None,
        }
    }
}

impl FixStyle for HeatGran {
    fn initial_integrate(&mut self, atoms: &mut Atoms, _bit: u32, _step: &super::StepInfo) {
        self.follow(&atoms.tag);
        self.flux.iter_mut().for_each(|f| *f = 0.0);
    }

    fn final_integrate(&mut self, atoms: &mut Atoms, group_bit: u32, _dtf: f64) {
        self.follow(&atoms.tag);
        for i in 0..atoms.len() {
            if atoms.mask[i] & group_bit == 0 {
                continue;
            }
            let c = self.capacity.get(atoms.type_[i]).copied().unwrap_or(0.0);
            if c.abs() > SMALL_C {
                // (flux + source·nevery) dt / (m c), nevery 1
                let q = self.flux[i] + self.source[i] * 1.0;
                self.temp[i] += q * self.dt / (atoms.rmass[i] * c);
            }
        }
        self.sum = self.total(atoms);
    }

    fn scalar(&self) -> Option<f64> {
        Some(self.sum)
    }

    fix_style_any!();
}
