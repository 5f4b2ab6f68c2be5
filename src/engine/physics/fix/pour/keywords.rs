//! The keywords of `fix pour` after `N type seed` (region, diam, vol, rate, vel, ...) with
//! LAMMPS's defaults and messages.

use super::{args, illegal, Diameter, SMALL};
use crate::diag::Diagnostic;
use crate::engine::geometry::region::Region;
use crate::script::command::Command;

/// The keywords of `fix pour` after `N type seed`, with LAMMPS's defaults.
pub(super) struct Keywords<'r> {
    pub(super) region: Option<&'r Region>,
    pub(super) idnext: bool,
    pub(super) diam: Diameter,
    pub(super) radius_max: f64,
    pub(super) density: (f64, f64),
    pub(super) volfrac: f64,
    pub(super) maxattempt: i64,
    pub(super) rate: f64,
    pub(super) vx: (f64, f64),
    pub(super) vy: (f64, f64),
    pub(super) vfall: f64,
}

pub(super) fn parse_keywords<'r>(
    cmd: &Command,
    regions: &'r [Region],
    dim: usize,
) -> Result<Keywords<'r>, Diagnostic> {
    let a = &cmd.args;
    let mut region: Option<&Region> = None;
    let mut idnext = false;
    let mut diam = Diameter::One(0.5);
    let mut radius_max = 0.5;
    let mut density = (1.0, 1.0);
    let mut volfrac = 0.25;
    let mut maxattempt = 50;
    let mut rate = 0.0;
    let (mut vx, mut vy, mut vfall) = ((0.0, 0.0), (0.0, 0.0), 0.0);
    let mut k = 6;
    let word = |k: usize, what: &str| a.get(k).ok_or_else(|| args::missing(cmd, what));
    let num = |k: usize, what: &str| -> Result<f64, Diagnostic> {
        args::float(word(k, what)?, &format!("fix pour {what}"))
    };
    while k < a.len() {
        let kw = &a[k];
        match kw.text.as_str() {
            "region" => {
                let w = word(k + 1, "region ID")?;
                region = Some(regions.iter().find(|r| r.id == w.text).ok_or_else(|| {
                    Diagnostic::error_at(w.span, "Fix pour region ID does not exist")
                })?);
                k += 2;
            }
            "mol" | "molfrac" | "rigid" | "shake" => {
                return Err(Diagnostic::error_at(
                    kw.span,
                    format!(
                        "fix pour {}: molecule insertion is not supported by lmp-rs yet",
                        kw.text
                    ),
                ))
            }
            "id" => {
                let w = word(k + 1, "max or next")?;
                idnext = match w.text.as_str() {
                    "max" => false,
                    "next" => true,
                    _ => return Err(args::unknown(w, "fix pour id", &["max", "next"])),
                };
                k += 2;
            }
            // only line/tri particles are ignored, and atom_style sphere has none
            "ignore" => k += 1,
            "diam" => {
                (diam, radius_max, k) = parse_diam(cmd, k)?;
            }
            "dens" => {
                density = (num(k + 1, "density lo")?, num(k + 2, "density hi")?);
                if density.0 > density.1 {
                    return Err(illegal(&a[k + 1], "density lo > hi"));
                }
                k += 3;
            }
            "vol" => {
                volfrac = num(k + 1, "volume fraction")?;
                maxattempt = args::int(word(k + 2, "max attempts")?, "fix pour attempts")?;
                k += 3;
            }
            "rate" => {
                rate = num(k + 1, "rate")?;
                k += 2;
            }
            "vel" => {
                vx = (num(k + 1, "vxlo")?, num(k + 2, "vxhi")?);
                if dim == 3 {
                    vy = (num(k + 3, "vylo")?, num(k + 4, "vyhi")?);
                    vfall = num(k + 5, "vz")?;
                    if vx.0 > vx.1 || vy.0 > vy.1 {
                        return Err(illegal(kw, "velocity lo > hi"));
                    }
                    k += 6;
                } else {
                    vfall = num(k + 3, "vy")?;
                    if vx.0 > vx.1 {
                        return Err(illegal(kw, "velocity lo > hi"));
                    }
                    k += 4;
                }
            }
            _ => {
                return Err(args::unknown(
                    kw,
                    "fix pour",
                    &[
                        "region", "diam", "dens", "vol", "rate", "vel", "id", "ignore", "mol",
                    ],
                ))
            }
        }
    }
    Ok(Keywords {
        region,
        idnext,
        diam,
        radius_max,
        density,
        volfrac,
        maxattempt,
        rate,
        vx,
        vy,
        vfall,
    })
}

/// `diam one|range|poly ...` at `a[k]`: the distribution, the largest radius and the
/// index after it.
fn parse_diam(cmd: &Command, k: usize) -> Result<(Diameter, f64, usize), Diagnostic> {
    let a = &cmd.args;
    let word = |k: usize, what: &str| a.get(k).ok_or_else(|| args::missing(cmd, what));
    let num = |k: usize, what: &str| -> Result<f64, Diagnostic> {
        args::float(word(k, what)?, &format!("fix pour {what}"))
    };
    let mut k = k;
    let diam;
    let mut radius_max: f64;
    let w = word(k + 1, "one, range or poly")?;
    match w.text.as_str() {
        "one" => {
            let r = 0.5 * num(k + 2, "diameter")?;
            diam = Diameter::One(r);
            radius_max = r;
            k += 3;
        }
        "range" => {
            let lo = 0.5 * num(k + 2, "diameter lo")?;
            let hi = 0.5 * num(k + 3, "diameter hi")?;
            if lo > hi {
                return Err(illegal(&a[k + 2], "diameter lo > hi"));
            }
            diam = Diameter::Range(lo, hi);
            radius_max = hi;
            k += 4;
        }
        "poly" => {
            let nw = word(k + 2, "number of diameters")?;
            let npoly = args::int(nw, "fix pour poly count")?;
            if npoly <= 0 {
                return Err(illegal(nw, "poly count must be positive"));
            }
            let mut list = Vec::new();
            radius_max = 0.0;
            for i in 0..npoly as usize {
                let r = 0.5 * num(k + 3 + 2 * i, "poly diameter")?;
                let f = num(k + 4 + 2 * i, "poly fraction")?;
                if r <= 0.0 || f < 0.0 {
                    return Err(illegal(&a[k + 3 + 2 * i], "bad poly entry"));
                }
                radius_max = f64::max(radius_max, r);
                list.push((r, f));
            }
            let sum: f64 = list.iter().map(|p| p.1).sum();
            if (sum - 1.0).abs() > SMALL {
                return Err(Diagnostic::error_at(
                    nw.span,
                    "Fix pour polydisperse fractions do not sum to 1.0",
                ));
            }
            diam = Diameter::Poly(list);
            k += 3 + 2 * npoly as usize;
        }
        _ => return Err(args::unknown(w, "fix pour diam", &["one", "range", "poly"])),
    }
    Ok((diam, radius_max, k))
}
