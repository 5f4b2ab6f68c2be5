//! `fix ID group particletemplate/sphere seed keyword values ...` (LIGGGHTS-PUBLIC 3.8.0,
//! fix_template_sphere.cpp): one kind of sphere the insertion fixes draw from, through a
//! `fix particledistribution/discrete`. LIGGGHTS 3.8.0 knows only the `constant` random
//! style for radius and density, so a template draws no random numbers: every sphere it
//! makes has the same radius, density, volume r³·4π/3 and mass ρ·volume.
//!
//! The fix has no hooks; the distribution copies what it needs when it is defined.

use super::{fix_style_any, FixStyle};
use crate::diag::Diagnostic;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

use std::f64::consts::PI;

/// Support rows of the styles this file implements.
pub(crate) const REGISTRY: &[Entry] = &[e(
    "particletemplate/sphere",
    Fix,
    Partial,
    "LIGGGHTS: atom_type, density constant, radius constant, volume_limit, relative; other random styles refused as LIGGGHTS 3.8.0 does; region, region_variable, additional_group refused",
)];

/// `ERROR: Fix STYLE (id ID): WHY` at `w`, LIGGGHTS's fix_error.
pub(crate) fn fix_error(style: &str, id: &str, w: &Word, why: &str) -> Diagnostic {
    Diagnostic::error_at(w.span, format!("Fix {style} (id {id}): {why}"))
}

/// LIGGGHTS's `Random` constructor check: a seed that fits an int, > 10000 and prime.
pub(crate) fn liggghts_seed(w: &Word) -> Result<i32, Diagnostic> {
    let v: i64 = atol(&w.text);
    let Ok(seed) = i32::try_from(v) else {
        return Err(Diagnostic::error_at(
            w.span,
            format!("Seed {v} is larger than INT_MAX (2147483647)"),
        ));
    };
    if seed < 10000 || !is_prime(seed) {
        return Err(Diagnostic::error_at(
            w.span,
            format!(
                "Random number generation: It is required that the random seed value is > 10000 and a prime number.\nThe random seed used was {seed}"
            ),
        ));
    }
    Ok(seed)
}

/// C's `atol`/`atoi`: leading digits (with sign), 0 when there are none.
pub(crate) fn atol(s: &str) -> i64 {
    let t = s.trim_start();
    let (neg, digits) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let mut v: i64 = 0;
    for c in digits.bytes().take_while(u8::is_ascii_digit) {
        v = v.saturating_mul(10).saturating_add(i64::from(c - b'0'));
    }
    if neg {
        -v
    } else {
        v
    }
}

/// C's `atof` on the words LIGGGHTS reads with it: the longest leading number, else 0.
pub(crate) fn atof(s: &str) -> f64 {
    let t = s.trim_start();
    (1..=t.len())
        .rev()
        .filter(|&n| t.is_char_boundary(n))
        .find_map(|n| t[..n].parse::<f64>().ok())
        .filter(|v: &f64| v.is_finite())
        .unwrap_or(0.0)
}

fn is_prime(v: i32) -> bool {
    if v < 2 {
        return false;
    }
    if v < 4 {
        return true;
    }
    if v % 2 == 0 || v % 3 == 0 {
        return false;
    }
    let mut k = 5i64;
    let v = i64::from(v);
    while k * k <= v {
        if v % k == 0 || v % (k + 2) == 0 {
            return false;
        }
        k += 6;
    }
    true
}

#[derive(Clone, Debug)]
pub struct TemplateSphere {
    pub id: String,
    /// The template's own generator seed (LIGGGHTS's seeds must all differ).
    pub seed: i32,
    pub atom_type: usize,
    pub radius: f64,
    pub density: f64,
    /// r³·4π/3 as LIGGGHTS computes it (cubic expectancy, then ·4·π/3).
    pub volume: f64,
    pub mass: f64,
    pub volume_limit: f64,
    /// Group bits of the fix's group (every sphere joins it).
    pub group_bit: u32,
}

impl TemplateSphere {
    /// `volexpect()`: the template's volume, refused below `volume_limit`.
    pub fn volexpect(&self, at: &Word) -> Result<f64, Diagnostic> {
        if self.volume < self.volume_limit {
            return Err(fix_error(
                "particletemplate/sphere",
                &self.id,
                at,
                "Volume expectancy too small. Change 'volume_limit' if you are sure you know what you're doing",
            ));
        }
        Ok(self.volume)
    }
}

impl TemplateSphere {
    pub fn parse(cmd: &Command, group_bit: u32) -> Result<Self, Diagnostic> {
        const STYLE: &str = "particletemplate/sphere";
        let a = &cmd.args;
        let id = a.first().map_or("", |w| w.text.as_str()).to_string();
        let err = |w: &Word, why: &str| fix_error(STYLE, &id, w, why);
        let Some(seed_w) = a.get(3) else {
            return Err(err(a.last().unwrap_or(&cmd.name), "not enough arguments"));
        };
        let seed = liggghts_seed(seed_w)?;
        let mut t = TemplateSphere {
            id: id.clone(),
            seed,
            atom_type: 1,
            radius: 0.0,
            density: 0.0,
            volume: 0.0,
            mass: 0.0,
            volume_limit: 1e-12,
            group_bit,
        };
        let (mut radius, mut density) = (None, None);
        let mut k = 4;
        while k < a.len() {
            let w = &a[k];
            let need = |n: usize, why: &str| {
                if k + n > a.len() {
                    Err(err(w, why))
                } else {
                    Ok(())
                }
            };
            match w.text.as_str() {
                "atom_type" => {
                    need(2, "not enough arguments")?;
                    let v = atol(&a[k + 1].text);
                    if v < 1 {
                        return Err(err(&a[k + 1], "invalid atom type (must be >=1)"));
                    }
                    t.atom_type = v as usize;
                    k += 2;
                }
                "relative" => {
                    need(2, "not enough arguments for 'relative'")?;
                    if !matches!(a[k + 1].text.as_str(), "yes" | "no") {
                        return Err(err(&a[k + 1], "expecting 'yes' or 'no' after 'relative'"));
                    }
                    k += 2;
                }
                "volume_limit" => {
                    need(2, "not enough arguments for 'volume_limit'")?;
                    t.volume_limit = atof(&a[k + 1].text);
                    if t.volume_limit <= 0.0 {
                        return Err(err(&a[k + 1], "volume_limit > 0 required"));
                    }
                    k += 2;
                }
                "radius" | "density" => {
                    if k + 3 > a.len() {
                        return Err(if w.text == "radius" {
                            Diagnostic::error_at(
                                w.span,
                                "Illegal fix particletemplate/sphere command, not enough arguments",
                            )
                        } else {
                            err(w, "not enough arguments")
                        });
                    }
                    if a[k + 1].text != "constant" {
                        let why = format!("invalid {} random style", w.text);
                        return Err(err(&a[k + 1], &why));
                    }
                    let v = atof(&a[k + 2].text);
                    if w.text == "radius" {
                        if v <= 0.0 {
                            return Err(Diagnostic::error_at(
                                a[k + 2].span,
                                "Illegal fix particletemplate/sphere command, radius must be >= 0",
                            ));
                        }
                        radius = Some(v);
                    } else {
                        if v <= 0.0 {
                            return Err(err(&a[k + 2], "density must be >= 0"));
                        }
                        density = Some(v);
                    }
                    k += 3;
                }
                "region" | "region_variable" | "additional_group" => {
                    return Err(Diagnostic::error_at(
                        w.span,
                        format!("fix particletemplate/sphere: keyword {} is not supported by lmp-rs yet", w.text),
                    ));
                }
                _ => return Err(err(w, "unrecognized keyword")),
            }
        }
        let Some(density) = density else {
            return Err(err(&cmd.name, "have to define 'density'"));
        };
        let Some(radius) = radius else {
            return Err(err(&cmd.name, "have to define 'radius'"));
        };
        t.radius = radius;
        t.density = density;
        t.volume = radius * radius * radius * 4. * PI / 3.;
        t.mass = density * t.volume;
        Ok(t)
    }
}

impl FixStyle for TemplateSphere {
    fix_style_any!();
}

#[cfg(test)]
mod tests {
    use super::{atof, atol, is_prime};

    #[test]
    fn c_number_readers_and_primes() {
        assert_eq!(atol("15485863"), 15485863);
        assert_eq!(atol("12abc"), 12);
        assert_eq!(atol("x"), 0);
        assert_eq!(atof("0.0025"), 0.0025);
        assert_eq!(atof("2.5e-3x"), 2.5e-3);
        assert!(is_prime(15485863) && is_prime(32452843) && !is_prime(15485862));
        assert!(!is_prime(3012211 * 3) && is_prime(10007));
    }
}
