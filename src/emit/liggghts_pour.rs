//! LIGGGHTS's `fix insert/pack` and `fix insert/rate/region` as LAMMPS 2021 `fix pour`s
//! (for `emit --dialect lammps`, liggghts_lammps.rs): one pour per template of the
//! distribution, with the template's type, diameter and density and its share of the
//! count by number fraction (LIGGGHTS's mass fractions over the template masses), into
//! the same block or z-cylinder region, with LAMMPS's overlap checks. What pour cannot
//! do is said in the emitted comment.

use super::liggghts_lammps::View;
use super::Line;
use crate::diag::Diagnostic;
use std::f64::consts::PI;

fn refuse(line: &Line, why: &str) -> Diagnostic {
    Diagnostic::error_at(
        line.span,
        format!("emit --dialect lammps of this LIGGGHTS insertion: {why}"),
    )
    .with_help("emit --dialect liggghts writes the deck for LIGGGHTS itself")
}

fn num(w: Option<&&str>, line: &Line) -> Result<f64, Diagnostic> {
    w.and_then(|x| x.parse().ok())
        .ok_or_else(|| refuse(line, "a number is missing"))
}

fn g(x: f64) -> String {
    crate::io::printf::fmt_g(x, 17)
}

/// The volume of a block or z-cylinder region (its words: style, arguments).
fn region_volume(r: &[String], line: &Line) -> Result<f64, Diagnostic> {
    let f = |k: usize| r.get(k).and_then(|x| x.parse::<f64>().ok());
    match (r.first().map(String::as_str), r.get(1).map(String::as_str)) {
        (Some("block"), _) => {
            let v: Option<Vec<f64>> = (1..7).map(f).collect();
            let v = v.ok_or_else(|| refuse(line, "the region's bounds are not numbers"))?;
            Ok((v[1] - v[0]) * (v[3] - v[2]) * (v[5] - v[4]))
        }
        (Some("cylinder"), Some("z")) => match (f(4), f(5), f(6)) {
            (Some(rad), Some(lo), Some(hi)) => Ok(PI * rad * rad * (hi - lo)),
            _ => Err(refuse(line, "the region's bounds are not numbers")),
        },
        _ => Err(refuse(
            line,
            "fix pour inserts into a block or a z cylinder only",
        )),
    }
}

/// Split `n` by the fractions `f` (rounded, the rest to the last).
fn split(n: usize, f: &[f64]) -> Vec<usize> {
    let mut out: Vec<usize> = f
        .iter()
        .map(|x| (n as f64 * x + 0.5).floor() as usize)
        .collect();
    if let Some((last, rest)) = out.split_last_mut() {
        *last = n.saturating_sub(rest.iter().sum());
    }
    out
}

/// insert/pack's top-ups to `particles_in_region N` every `every` steps: before each of
/// LIGGGHTS's insertion steps the run is split and new pours add the deficit, counted by
/// `count(group, region)` (LIGGGHTS counts the spheres whose centre is in the region).
pub(super) struct TopUp {
    id: String,
    group: String,
    region: String,
    target: usize,
    pub every: i64,
    /// Per template: type, seed, the pour's words after the seed, number fraction.
    pours: Vec<(usize, i64, String, f64)>,
    /// Top-ups written so far.
    pub done: i64,
}

impl TopUp {
    /// The commands of the next top-up (written just before LIGGGHTS's insertion step
    /// `step`: a pour defined now inserts on the next step).
    pub fn block(&mut self, step: i64) -> String {
        self.done += 1;
        let (id, m) = (&self.id, self.done);
        let mut s = format!(
            "# LIGGGHTS insert/pack {id}: top-up at step {step} to {} spheres in region {}
variable {id}_need equal {}-count({},{})
",
            self.target, self.region, self.target, self.group, self.region
        );
        let last = self.pours.len().saturating_sub(1);
        let mut before = String::new();
        for (k, (ty, seed, rest, f)) in self.pours.iter().enumerate() {
            let n = if k == last {
                format!("v_{id}_need{before}")
            } else {
                format!("round(v_{id}_need*{})", g(*f))
            };
            s.push_str(&format!(
                "variable {id}_n{k} equal {n}
"
            ));
            before.push_str(&format!("-v_{id}_n{k}"));
            s.push_str(&format!(
                "if \"${{{id}_n{k}}} > 0\" then \"fix {id}_{m}_{k} {} pour ${{{id}_n{k}}} {ty} {} {rest}\"\n",
                self.group,
                seed + 100 * m
            ));
        }
        s.trim_end().to_string()
    }
}

/// The insertion fix as pours, with its comment (and insert/pack's top-ups, if any).
pub(super) fn insertion(
    v: &View,
    w: &[&str],
    l: &Line,
) -> Result<(String, Option<TopUp>), Diagnostic> {
    let (id, group, style) = (w[0], w[1], w[2]);
    let at = |kw: &str| w.iter().position(|x| *x == kw);
    let dist_id = at("distributiontemplate")
        .and_then(|k| w.get(k + 1))
        .copied()
        .unwrap_or("");
    let Some((_, tpl)) = v.dists.iter().find(|d| d.0 == dist_id) else {
        return Err(refuse(l, "its distribution template is not known"));
    };
    let seed = num(at("seed").and_then(|k| w.get(k + 1)), l)? as i64;
    let region = at("region")
        .and_then(|k| w.get(k + 1))
        .copied()
        .unwrap_or("");
    let Some((_, rwords)) = v.regions.iter().find(|r| r.0 == region) else {
        return Err(refuse(l, "its region is not known"));
    };
    let vol = region_volume(rwords, l)?;
    // mass fractions → number fractions
    let wsum: f64 = tpl.iter().map(|t| t.3).sum();
    let mass = |t: &super::liggghts_lammps::Share| t.1 * 4.0 / 3.0 * PI * t.0.powi(3);
    let per_mass: Vec<f64> = tpl.iter().map(|t| t.3 / wsum / mass(t)).collect();
    let psum: f64 = per_mass.iter().sum();
    let nfrac: Vec<f64> = per_mass.iter().map(|x| x / psum).collect();
    let mean_mass: f64 = tpl.iter().zip(&nfrac).map(|(t, f)| f * mass(t)).sum();
    let mean_vol: f64 = tpl
        .iter()
        .zip(&nfrac)
        .map(|(t, f)| f * 4.0 / 3.0 * PI * t.0.powi(3))
        .sum();
    let value = |kw: &str| at(kw).map(|k| num(w.get(k + 1), l)).transpose();
    let total = if let Some(n) = value("particles_in_region")?.or(value("nparticles")?) {
        n
    } else if let Some(f) = value("volumefraction_region")? {
        (f * vol / mean_vol).round()
    } else if let Some(m) = value("mass_in_region")?.or(value("mass")?) {
        (m / mean_mass).round()
    } else {
        return Err(refuse(l, "no count, volume fraction or mass to insert"));
    } as usize;
    let mut notes = vec![format!(
        "LIGGGHTS {style} {id} as fix pour: {total} spheres in all, by number fraction per template, into region {region} with overlap checks"
    )];
    let every = at("insert_every").and_then(|k| w.get(k + 1)).copied();
    let every_n = every.and_then(|e| e.parse::<i64>().ok()).filter(|n| *n > 0);
    let topup = style == "insert/pack" && every_n.is_some();
    let by_count = at("particles_in_region").is_some();
    if topup && by_count {
        notes.push(format!("the top-ups to the target every {} steps: the runs are split before LIGGGHTS's insertion steps and pours add the deficit count(group,region), by number fraction", every.unwrap_or("")));
    } else if topup {
        notes.push(format!("not expressible: the top-ups every {} steps to a volume or mass in the region (pour inserts the count once)", every.unwrap_or("")));
    }
    if style == "insert/rate/region" {
        notes.push("not expressible: the particle rate and insert_every (pour inserts a batch each time the previous one has fallen out of the region)".into());
    }
    notes.push("not expressible: pour adds the free-fall speed from the region's top to vz, draws LAMMPS's positions (not LIGGGHTS's), and keeps all_in by its own rule".into());
    let vel = at("vel");
    let vtext = match vel.and_then(|k| w.get(k + 1)).copied() {
        Some("constant") => {
            let k = vel.unwrap_or(0);
            let (x, y, z) = (
                num(w.get(k + 2), l)?,
                num(w.get(k + 3), l)?,
                num(w.get(k + 4), l)?,
            );
            format!(" vel {} {} {} {} {}", g(x), g(x), g(y), g(y), g(z))
        }
        Some(kind @ ("uniform" | "gaussian")) => {
            let k = vel.unwrap_or(0);
            let c: Result<Vec<f64>, Diagnostic> = (2..8).map(|j| num(w.get(k + j), l)).collect();
            let c = c?;
            notes.push(format!("vel {kind}: x and y spread as uniform ranges mean ± spread, the z spread is not expressible"));
            format!(
                " vel {} {} {} {} {}",
                g(c[0] - c[3]),
                g(c[0] + c[3]),
                g(c[1] - c[4]),
                g(c[1] + c[4]),
                g(c[2])
            )
        }
        _ => String::new(),
    };
    if at("omega").is_some() {
        notes.push("not expressible: omega (pour inserts without spin)".into());
    }
    if at("overlapcheck").and_then(|k| w.get(k + 1)) == Some(&"no") {
        notes.push("not expressible: overlapcheck no (pour always checks)".into());
    }
    let counts = split(total, &nfrac);
    if rwords.first().map(String::as_str) == Some("cylinder")
        && counts.iter().filter(|n| **n > 0).count() > 1
    {
        // seen on Debian's lmp: with in.insert_pack's z-cylinder fill (59 + 338 spheres)
        // the second pour's first insertion aborts ("corrupted double-linked list"); a
        // small fill (10 + 20) runs. Where the limit lies is not known, so none is written
        return Err(refuse(l, "several templates into a z cylinder: Debian's LAMMPS 2021 aborted when a second fix pour filled a z-cylinder region the first had filled (59 + 338 spheres; 10 + 20 ran)"));
    }
    let mut text: String = notes.iter().map(|n| format!("# {n}\n")).collect();
    let mut pours = Vec::new();
    for (k, (t, n)) in tpl.iter().zip(&counts).enumerate() {
        let v_one = 4.0 / 3.0 * PI * t.0.powi(3);
        // enough volume fraction for the whole count in one batch
        let frac = (*n.max(&1) as f64 * v_one / vol * 1.000001).min(1.0);
        let rest = format!(
            "region {region} diam one {} dens {} {} vol {} 1000{vtext}",
            g(2.0 * t.0),
            g(t.1),
            g(t.1),
            g(frac)
        );
        pours.push((t.2, seed + k as i64, rest.clone(), nfrac[k]));
        if *n > 0 {
            text.push_str(&format!(
                "fix {id}_{k} {group} pour {n} {} {} {rest}\n",
                t.2,
                seed + k as i64
            ));
        }
    }
    let topup = (topup && by_count).then(|| TopUp {
        id: id.to_string(),
        group: group.to_string(),
        region: region.to_string(),
        target: total,
        every: every_n.unwrap_or(1),
        pours,
        done: 0,
    });
    // LAMMPS's thermo ke is its temperature's: with the atoms counted when the run starts
    // (none yet) it stays 0 (LIGGGHTS's ke is ½ Σ m v²); lost atoms are ignored as in
    // LIGGGHTS
    text.push_str("compute_modify thermo_temp dynamic/dof yes\nthermo_modify lost ignore");
    Ok((text, topup))
}

#[cfg(test)]
mod tests {
    use super::split;

    #[test]
    fn counts_split_by_fraction_sum_to_the_total() {
        assert_eq!(split(40, &[0.25, 0.75]), vec![10, 30]);
        assert_eq!(split(7, &[0.5, 0.5]), vec![4, 3]);
        assert_eq!(split(60, &[0.2, 0.3, 0.5]), vec![12, 18, 30]);
    }
}
