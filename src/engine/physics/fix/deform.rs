//! `fix deform` on an orthogonal box: the box edges x, y, z follow a prescribed history
//! (final, delta, scale, vel, erate, trate, wiggle, volume), with LAMMPS 2021's
//! arithmetic (FixDeform: start/stop values at each run's init, the target as a linear
//! interpolation between them or, for trate and wiggle, a function of the elapsed time;
//! volume dimensions from the others; the box set at end_of_step). `variable` is refused.
//! Tilt factors (xy, xz, yz) need a triclinic box, which lmp-rs does not have.

use super::{args, fix_style_any, Args, FixStyle};
use crate::diag::Diagnostic;
use crate::engine::state::system::{Domain, Face};
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::Word;

/// LAMMPS's TWOPI of fix deform (2·MY_PI).
const TWOPI: f64 = 2.0 * std::f64::consts::PI;

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "deform",
    Fix,
    Partial,
    "orthogonal box: x y z final|delta|scale|vel|erate|trate|volume|wiggle, remap x|v|none, \
     flip, units; no tilt (triclinic) or variable",
)];

/// How one box dimension changes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum DimStyle {
    None,
    Final {
        lo: f64,
        hi: f64,
    },
    Delta {
        lo: f64,
        hi: f64,
    },
    Scale(f64),
    Vel(f64),
    Erate(f64),
    Trate(f64),
    Wiggle {
        amplitude: f64,
        period: f64,
    },
    /// Keeps the volume: its length follows from the other dimensions' (linked at parse).
    Volume(VolumeLink),
}

/// How a `volume` dimension is derived (FixDeform's substyles): from one other dimension
/// with the third fixed, from the two others, or shared with another `volume` dimension
/// from the one changing dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
enum VolumeLink {
    OneFromOne { fixed: usize, dynamic: usize },
    OneFromTwo { dynamic1: usize, dynamic2: usize },
    TwoFromOne { fixed: usize, dynamic: usize },
}

/// What happens to the atoms when the box changes (LAMMPS's remapflag).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Remap {
    /// Positions scale with the box (lamda coordinates kept).
    X,
    /// Velocities change by the box-edge velocity where an atom crosses a periodic face.
    V,
    None,
}

/// The run bounds FixDeform::init reads from `update`.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunSpan {
    pub firststep: i64,
    pub beginstep: i64,
    pub endstep: i64,
}

#[derive(Clone, Debug)]
pub struct Deform {
    nevery: i64,
    dims: [DimStyle; 3],
    pub remap: Remap,
    /// The box when the fix was defined (the start of runs with `start`).
    lo_initial: [f64; 3],
    hi_initial: [f64; 3],
    lo_start: [f64; 3],
    hi_start: [f64; 3],
    lo_stop: [f64; 3],
    hi_stop: [f64; 3],
    /// The box volume at the start (`volume` keeps it).
    vol_start: f64,
    span: RunSpan,
    /// Box-edge velocities (LAMMPS's domain->h_rate, h_ratelo), per dimension.
    pub h_rate: [f64; 3],
    pub h_ratelo: [f64; 3],
    /// How many observing fixes (ave/time, ave/chunk, ave/atom) were defined before this
    /// one: Modify::end_of_step calls those first, and they see the box before its change.
    pub observers_before: u64,
}

impl FixStyle for Deform {
    fix_style_any!();
}

fn illegal(w: &Word) -> Diagnostic {
    Diagnostic::error_at(w.span, "Illegal fix deform command")
}

/// Parse one `x|y|z style args` group starting at rest[k]; returns the style and the
/// index after it.
fn dim_style(rest: &[Word], k: usize, kw: &Word) -> Result<(DimStyle, usize), Diagnostic> {
    let style = rest.get(k + 1).ok_or_else(|| illegal(kw))?;
    let num = |j: usize| -> Result<f64, Diagnostic> {
        let w = rest.get(k + j).ok_or_else(|| illegal(style))?;
        args::float(w, "fix deform")
    };
    let refuse = |what: &str| {
        Diagnostic::error_at(
            style.span,
            format!("fix deform style {what} is not supported by lmp-rs yet"),
        )
    };
    Ok(match style.text.as_str() {
        "final" => (
            DimStyle::Final {
                lo: num(2)?,
                hi: num(3)?,
            },
            k + 4,
        ),
        "delta" => (
            DimStyle::Delta {
                lo: num(2)?,
                hi: num(3)?,
            },
            k + 4,
        ),
        "scale" => (DimStyle::Scale(num(2)?), k + 3),
        "vel" => (DimStyle::Vel(num(2)?), k + 3),
        "erate" => (DimStyle::Erate(num(2)?), k + 3),
        "trate" => (DimStyle::Trate(num(2)?), k + 3),
        "wiggle" => {
            let (amplitude, period) = (num(2)?, num(3)?);
            if period <= 0.0 {
                return Err(illegal(style));
            }
            (DimStyle::Wiggle { amplitude, period }, k + 4)
        }
        // linked to the other dimensions once all are read
        "volume" => (
            DimStyle::Volume(VolumeLink::OneFromOne {
                fixed: 0,
                dynamic: 0,
            }),
            k + 2,
        ),
        "variable" => return Err(refuse(&style.text)),
        _ => return Err(illegal(style)),
    })
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    let (cmd, world, rest) = (a.cmd, a.world, a.rest);
    let n = rest.first().ok_or_else(|| args::missing(cmd, "N"))?;
    let nevery = args::int(n, "fix deform N")?;
    if nevery <= 0 {
        return Err(illegal(n));
    }
    let mut dims = [DimStyle::None; 3];
    let mut k = 1;
    while let Some(kw) = rest.get(k) {
        let d = match kw.text.as_str() {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            "xy" | "xz" | "yz" => {
                return Err(Diagnostic::error_at(
                    kw.span,
                    format!(
                        "fix deform {}: tilt factors need a triclinic box, which is not \
                         supported by lmp-rs yet",
                        kw.text
                    ),
                ))
            }
            _ => break,
        };
        let (style, next) = dim_style(rest, k, kw)?;
        dims[d] = style;
        k = next;
    }
    let (mut remap, mut lattice_units) = (Remap::X, true);
    while let Some(kw) = rest.get(k) {
        let val = rest.get(k + 1).ok_or_else(|| illegal(kw))?;
        match (kw.text.as_str(), val.text.as_str()) {
            ("remap", "x") => remap = Remap::X,
            ("remap", "v") => remap = Remap::V,
            ("remap", "none") => remap = Remap::None,
            ("units", "box") => lattice_units = false,
            ("units", "lattice") => lattice_units = true,
            // flips happen only to tilted boxes
            ("flip", "yes" | "no") => {}
            ("remap" | "units" | "flip", _) => return Err(illegal(val)),
            _ => return Err(illegal(kw)),
        }
        k += 2;
    }
    link_volumes(&mut dims).map_err(|()| {
        Diagnostic::error_at(cmd.name.span, "Fix deform volume setting is invalid")
    })?;
    let Some(domain) = world.domain.as_ref() else {
        return Err(illegal(n));
    };
    for (d, s) in dims.iter().enumerate() {
        let shrink = domain.boundary[d]
            .iter()
            .any(|f| matches!(f, Face::Shrink | Face::ShrinkMin));
        if *s != DimStyle::None && shrink {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Cannot use fix deform on a shrink-wrapped boundary",
            ));
        }
    }
    // final, delta and vel are lengths: in lattice units unless `units box`
    let has_length = dims.iter().any(|s| {
        matches!(
            s,
            DimStyle::Final { .. }
                | DimStyle::Delta { .. }
                | DimStyle::Vel(_)
                | DimStyle::Wiggle { .. }
        )
    });
    if has_length && lattice_units {
        let s = world.lattice_spacing;
        for (d, st) in dims.iter_mut().enumerate() {
            *st = match *st {
                DimStyle::Final { lo, hi } => DimStyle::Final {
                    lo: lo * s[d],
                    hi: hi * s[d],
                },
                DimStyle::Delta { lo, hi } => DimStyle::Delta {
                    lo: lo * s[d],
                    hi: hi * s[d],
                },
                DimStyle::Vel(v) => DimStyle::Vel(v * s[d]),
                DimStyle::Wiggle { amplitude, period } => DimStyle::Wiggle {
                    amplitude: amplitude * s[d],
                    period,
                },
                other => other,
            };
        }
    }
    Ok(Box::new(Deform {
        nevery,
        dims,
        remap,
        lo_initial: domain.lo,
        hi_initial: domain.hi,
        lo_start: domain.lo,
        hi_start: domain.hi,
        lo_stop: domain.lo,
        hi_stop: domain.hi,
        vol_start: 0.0,
        span: RunSpan::default(),
        h_rate: [0.0; 3],
        h_ratelo: [0.0; 3],
        observers_before: 0,
    }))
}

/// FixDeform's links of each `volume` dimension to the others; Err when a setting leaves
/// nothing to derive it from.
fn link_volumes(dims: &mut [DimStyle; 3]) -> Result<(), ()> {
    let is = |s: DimStyle, none: bool| {
        if none {
            s == DimStyle::None
        } else {
            matches!(s, DimStyle::Volume(_))
        }
    };
    for i in 0..3 {
        if !matches!(dims[i], DimStyle::Volume(_)) {
            continue;
        }
        let (o1, o2) = ((i + 1) % 3, (i + 2) % 3);
        let (s1, s2) = (dims[o1], dims[o2]);
        // the one other dimension a link reads must be neither unset nor volume
        let dynamic_ok = |s: DimStyle| !is(s, true) && !is(s, false);
        let link = if is(s1, true) {
            dynamic_ok(s2).then_some(VolumeLink::OneFromOne {
                fixed: o1,
                dynamic: o2,
            })
        } else if is(s2, true) {
            dynamic_ok(s1).then_some(VolumeLink::OneFromOne {
                fixed: o2,
                dynamic: o1,
            })
        } else if is(s1, false) {
            dynamic_ok(s2).then_some(VolumeLink::TwoFromOne {
                fixed: o1,
                dynamic: o2,
            })
        } else if is(s2, false) {
            dynamic_ok(s1).then_some(VolumeLink::TwoFromOne {
                fixed: o2,
                dynamic: o1,
            })
        } else {
            Some(VolumeLink::OneFromTwo {
                dynamic1: o1,
                dynamic2: o2,
            })
        };
        dims[i] = DimStyle::Volume(link.ok_or(())?);
    }
    Ok(())
}

impl Deform {
    /// Whether this fix changes any box dimension (LAMMPS's box_change flags).
    pub fn changes_box(&self) -> bool {
        self.dims.iter().any(|s| *s != DimStyle::None)
    }

    /// FixDeform::init: the start and stop box of this run and the constant edge rates.
    pub fn init_run(&mut self, domain: &Domain, span: RunSpan, dt: f64) -> Result<(), Diagnostic> {
        self.span = span;
        let delt = (span.endstep - span.beginstep) as f64 * dt;
        let vol = |lo: [f64; 3], hi: [f64; 3]| (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
        self.vol_start = if span.firststep == span.beginstep {
            vol(domain.lo, domain.hi)
        } else {
            vol(self.lo_initial, self.hi_initial)
        };
        for i in 0..3 {
            let (lo, hi) = if span.firststep == span.beginstep {
                (domain.lo[i], domain.hi[i])
            } else {
                (self.lo_initial[i], self.hi_initial[i])
            };
            self.lo_start[i] = lo;
            self.hi_start[i] = hi;
            let mid = 0.5 * (lo + hi);
            let (lo_stop, hi_stop) = match self.dims[i] {
                DimStyle::None => (lo, hi),
                DimStyle::Final { lo: flo, hi: fhi } => (flo, fhi),
                DimStyle::Delta { lo: dlo, hi: dhi } => (lo + dlo, hi + dhi),
                DimStyle::Scale(s) => (mid - 0.5 * s * (hi - lo), mid + 0.5 * s * (hi - lo)),
                DimStyle::Vel(v) => (lo - 0.5 * delt * v, hi + 0.5 * delt * v),
                DimStyle::Erate(r) => {
                    let lo_stop = lo - 0.5 * delt * r * (hi - lo);
                    let hi_stop = hi + 0.5 * delt * r * (hi - lo);
                    if hi_stop <= lo_stop {
                        return Err(Diagnostic::error(
                            "Final box dimension due to fix deform is < 0.0",
                        ));
                    }
                    (lo_stop, hi_stop)
                }
                DimStyle::Trate(r) => {
                    let half = 0.5 * ((hi - lo) * (r * delt).exp());
                    (mid - half, mid + half)
                }
                DimStyle::Wiggle { amplitude, period } => {
                    let s = 0.5 * amplitude * (TWOPI * delt / period).sin();
                    (lo - s, hi + s)
                }
                DimStyle::Volume(_) => (lo, hi),
            };
            self.lo_stop[i] = lo_stop;
            self.hi_stop[i] = hi_stop;
            self.h_rate[i] = 0.0;
            self.h_ratelo[i] = 0.0;
            // not constant for trate, wiggle and volume: set as the box moves
            if !matches!(
                self.dims[i],
                DimStyle::None | DimStyle::Trate(_) | DimStyle::Wiggle { .. } | DimStyle::Volume(_)
            ) {
                let (dlo, dhi) = if delt != 0.0 {
                    ((lo_stop - lo) / delt, (hi_stop - hi) / delt)
                } else {
                    (0.0, 0.0)
                };
                self.h_rate[i] = dhi - dlo;
                self.h_ratelo[i] = dlo;
            }
        }
        Ok(())
    }

    /// FixDeform::end_of_step: set the new box and, with remap x, carry the group's
    /// atoms along in box fractions. Returns whether it ran (every N steps).
    pub fn end_of_step(&mut self, world: &mut World, group_bit: u32) -> bool {
        let nt = world.ntimestep;
        if nt % self.nevery != 0 {
            return false;
        }
        let Some(domain) = world.domain.as_mut() else {
            return false;
        };
        let span = self.span;
        let mut delta = (nt - span.beginstep) as f64;
        if delta != 0.0 {
            delta /= (span.endstep - span.beginstep) as f64;
        }
        let mut lo_t = domain.lo;
        let mut hi_t = domain.hi;
        for i in 0..3 {
            let (lo, hi) = (self.lo_start[i], self.hi_start[i]);
            match self.dims[i] {
                DimStyle::None => {}
                DimStyle::Trate(r) => {
                    let delt = (nt - span.beginstep) as f64 * world.dt;
                    let half = 0.5 * ((hi - lo) * (r * delt).exp());
                    lo_t[i] = 0.5 * (lo + hi) - half;
                    hi_t[i] = 0.5 * (lo + hi) + half;
                    // the rate of the box before this change (domain->h)
                    self.h_rate[i] = r * (domain.hi[i] - domain.lo[i]);
                    self.h_ratelo[i] = -0.5 * self.h_rate[i];
                }
                DimStyle::Wiggle { amplitude, period } => {
                    let delt = (nt - span.beginstep) as f64 * world.dt;
                    let s = 0.5 * amplitude * (TWOPI * delt / period).sin();
                    lo_t[i] = lo - s;
                    hi_t[i] = hi + s;
                    self.h_rate[i] = TWOPI / period * amplitude * (TWOPI * delt / period).cos();
                    self.h_ratelo[i] = -0.5 * self.h_rate[i];
                }
                DimStyle::Volume(_) => {}
                _ => {
                    lo_t[i] = lo + delta * (self.lo_stop[i] - lo);
                    hi_t[i] = hi + delta * (self.hi_stop[i] - hi);
                }
            }
        }
        let rate_2025 = world.lammps.semantics().deform_volume_rate;
        self.volume_targets(&mut lo_t, &mut hi_t, domain, rate_2025, world.dt);
        let old_lo = domain.lo;
        // h_inv as set_global_box stores it: a reciprocal, then products
        let h_inv: [f64; 3] = std::array::from_fn(|d| 1.0 / (domain.hi[d] - domain.lo[d]));
        for i in 0..3 {
            if self.dims[i] != DimStyle::None {
                domain.lo[i] = lo_t[i];
                domain.hi[i] = hi_t[i];
            }
        }
        if self.remap == Remap::X {
            let h: [f64; 3] = std::array::from_fn(|d| domain.hi[d] - domain.lo[d]);
            let new_lo = domain.lo;
            let atoms = &mut world.atoms;
            for (x, &m) in atoms.x.iter_mut().zip(atoms.mask.iter()) {
                if m & group_bit == 0 {
                    continue;
                }
                for d in 0..3 {
                    let lamda = h_inv[d] * (x[d] - old_lo[d]);
                    x[d] = h[d] * lamda + new_lo[d];
                }
            }
        }
        true
    }
}

impl Deform {
    /// The `volume` dimensions' targets from the other dimensions' (this step's targets
    /// for the changing ones, the start box for the fixed one).
    /// With `rate_2025` (Semantics::deform_volume_rate) also their edge rate, from the box
    /// before this change.
    fn volume_targets(
        &mut self,
        lo_t: &mut [f64; 3],
        hi_t: &mut [f64; 3],
        domain: &Domain,
        rate_2025: bool,
        dt: f64,
    ) {
        for i in 0..3 {
            let DimStyle::Volume(link) = self.dims[i] else {
                continue;
            };
            let len_t = |d: usize| hi_t[d] - lo_t[d];
            let len_start = |d: usize| self.hi_start[d] - self.lo_start[d];
            let (lo, hi) = (self.lo_start[i], self.hi_start[i]);
            let half = match link {
                VolumeLink::OneFromOne { fixed, dynamic } => {
                    0.5 * (self.vol_start / len_t(dynamic) / len_start(fixed))
                }
                VolumeLink::OneFromTwo { dynamic1, dynamic2 } => {
                    0.5 * (self.vol_start / len_t(dynamic1) / len_t(dynamic2))
                }
                VolumeLink::TwoFromOne { fixed, dynamic } if rate_2025 => {
                    0.5 * (self.vol_start * (hi - lo) / len_t(dynamic) / len_start(fixed)).sqrt()
                }
                VolumeLink::TwoFromOne { fixed, dynamic } => {
                    0.5 * (self.vol_start / len_t(dynamic) / len_start(fixed) * (hi - lo)).sqrt()
                }
            };
            if rate_2025 {
                self.h_rate[i] = (2.0 * half / (domain.hi[i] - domain.lo[i]) - 1.0) / dt;
            }
            lo_t[i] = 0.5 * (lo + hi) - half;
            hi_t[i] = 0.5 * (lo + hi) + half;
        }
    }
}
