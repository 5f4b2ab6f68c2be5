//! `emit --dialect lammps` of a LIGGGHTS deck: its commands rewritten for LAMMPS 29 Sep
//! 2021 where LAMMPS can express them, with a comment on each rewrite saying how close
//! it is, and a refusal where it cannot (lammps_decks/liggghts/README.md, "Emitting
//! LIGGGHTS decks for LAMMPS", has the table and the measured closeness).
//!
//! - materials (`fix property/global`) and `pair_style gran model hertz` become
//!   `pair_style granular` with one `pair_coeff i j hertz/material` per type pair: E from
//!   LIGGGHTS's Y*ᵢⱼ, e through the Tsuji polynomial, k_t = 8G* (mindlin) or no_history;
//! - primitive plane walls and the centred z cylinder become `fix wall/gran granular`;
//! - templates and distributions feed the insertion fixes: `insert/pack` and
//!   `insert/rate/region` become one `fix pour` per template (its count by number
//!   fraction, its diameter and density, `vel`), which inserts into the same block or
//!   z-cylinder region with overlap checks;
//! - `check/timestep/gran` is dropped (LAMMPS has no such check), with its thermo
//!   columns.

use super::Line;
use crate::diag::Diagnostic;

/// Per-type materials and the pair settings of the deck.
#[derive(Default)]
struct Materials {
    young: Vec<f64>,
    poisson: Vec<f64>,
    /// Per type pair, row-major (ntypes²).
    restitution: Vec<f64>,
    friction: Vec<f64>,
    ntypes: usize,
}

/// A particle template: type, radius, density.
#[derive(Clone, Copy)]
struct Template {
    atom_type: usize,
    radius: f64,
    density: f64,
}

/// The Tsuji damping of LAMMPS's `damping tsuji` as a function of its restitution input.
fn tsuji(e: f64) -> f64 {
    let c = [1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218];
    c.iter().rev().fold(0.0, |acc, k| acc * e + k)
}

/// The `e` to give LAMMPS's tsuji damping for LIGGGHTS's damping of restitution `e`
/// (√5 |β(e)|, β = ln e / √(ln² e + π²)), by bisection (tsuji is decreasing on (0, 1]).
pub(super) fn tsuji_input(e: f64) -> f64 {
    let l = e.ln();
    let target = 5f64.sqrt() * (l / (l * l + std::f64::consts::PI.powi(2)).sqrt()).abs();
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if tsuji(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn num(w: &str, line: &Line) -> Result<f64, Diagnostic> {
    w.parse()
        .map_err(|_| refuse(line, &format!("'{w}' is not a number")))
}

fn refuse(line: &Line, why: &str) -> Diagnostic {
    Diagnostic::error_at(
        line.span,
        format!("emit --dialect lammps of this LIGGGHTS command: {why}"),
    )
    .with_help("emit --dialect liggghts writes the deck for LIGGGHTS itself")
}

fn g(x: f64) -> String {
    crate::io::printf::fmt_g(x, 17)
}

/// The state the translation collects while it walks the deck.
#[derive(Default)]
struct Deck {
    mat: Materials,
    templates: Vec<(String, Template)>,
    /// Distribution ID → (template, mass fraction) in the given order.
    dists: Vec<(String, Vec<(Template, f64)>)>,
    /// Region ID → its words (style and arguments).
    regions: Vec<(String, Vec<String>)>,
    /// The box bounds (create_box's region).
    lo: [f64; 3],
    hi: [f64; 3],
    /// Fix IDs dropped (their thermo columns go too).
    dropped: Vec<String>,
    /// The pair's tangential law: history, no_history or none.
    tangential: String,
    limit_force: bool,
}

impl Deck {
    /// The `hertz/material ... damping tsuji` coefficients of types i and j (1-based).
    /// For a wall (`wall`), E is given for 2021's wall modulus E/(2(1 − ν)), so that
    /// the wall's E* is LIGGGHTS's Y* too.
    fn coeff(&self, i: usize, j: usize, wall: bool, line: &Line) -> Result<String, Diagnostic> {
        let m = &self.mat;
        let (a, b) = (i - 1, j - 1);
        let get = |v: &Vec<f64>, k: usize, what: &str| {
            v.get(k).copied().ok_or_else(|| {
                refuse(
                    line,
                    &format!("no property/global {what} for type {}", k + 1),
                )
            })
        };
        let (yi, yj) = (
            get(&m.young, a, "youngsModulus")?,
            get(&m.young, b, "youngsModulus")?,
        );
        let (ni, nj) = (
            get(&m.poisson, a, "poissonsRatio")?,
            get(&m.poisson, b, "poissonsRatio")?,
        );
        let n = m.ntypes;
        let e = get(&m.restitution, a * n + b, "coefficientRestitution")?;
        let mu = get(&m.friction, a * n + b, "coefficientFriction")?;
        let ystar = 1.0 / ((1.0 - ni * ni) / yi + (1.0 - nj * nj) / yj);
        let nu = if ni == nj { ni } else { 0.5 * (ni + nj) };
        // LAMMPS mixes E with itself: E* = E/(2(1 − ν²)) (2021's walls: E/(2(1 − ν)))
        let emod = if wall {
            2.0 * (1.0 - nu) * ystar
        } else {
            2.0 * (1.0 - nu * nu) * ystar
        };
        let xgt = (2.0 * (1.0 - nu) / (2.0 - nu)).sqrt();
        let tang = match self.tangential.as_str() {
            "history" => format!("tangential mindlin NULL {} {}", g(xgt), g(mu)),
            "no_history" => format!("tangential linear_nohistory {} {}", g(xgt), g(mu)),
            _ => "tangential linear_nohistory 0 0".to_string(),
        };
        let limit = if self.limit_force {
            " limit_damping"
        } else {
            ""
        };
        Ok(format!(
            "hertz/material {} {} {} {tang} damping tsuji{limit}",
            g(emod),
            g(tsuji_input(e)),
            g(nu)
        ))
    }
}

/// Rewrite the recorded lines of a LIGGGHTS deck for LAMMPS 2021.
pub(super) fn translate(lines: &[Line]) -> Result<Vec<Line>, Diagnostic> {
    let mut d = Deck {
        tangential: "none".into(),
        ..Deck::default()
    };
    let mut out = Vec::with_capacity(lines.len());
    let mut topups: Vec<(i64, super::liggghts_pour::TopUp)> = Vec::new();
    let mut step = 0i64;
    let push = |out: &mut Vec<Line>, l: &Line, text: String| {
        out.push(Line {
            text,
            name: l.name.clone(),
            ..l.clone()
        })
    };
    for l in lines {
        let w: Vec<&str> = l.words.iter().map(String::as_str).collect();
        let style = w.get(2).copied().unwrap_or("");
        match (l.name.as_str(), style) {
            ("atom_style", _) if w.first() == Some(&"granular") => {
                push(&mut out, l, "atom_style sphere".into())
            }
            ("communicate", _) => push(&mut out, l, "comm_modify vel yes".into()),
            ("region", _) => {
                d.regions.push((w[0].to_string(), l.words[1..].to_vec()));
                out.push(l.clone());
            }
            ("create_box", _) => {
                let reg = w.get(1).and_then(|r| d.regions.iter().find(|x| x.0 == *r));
                if let Some((_, rw)) =
                    reg.filter(|x| x.1.first().map(String::as_str) == Some("block"))
                {
                    for k in 0..3 {
                        d.lo[k] = num(&rw[1 + 2 * k], l)?;
                        d.hi[k] = num(&rw[2 + 2 * k], l)?;
                    }
                }
                d.mat.ntypes = w.first().and_then(|n| n.parse().ok()).unwrap_or(0);
                out.push(l.clone());
            }
            ("fix", "property/global") => {
                material(&mut d.mat, &w, l)?;
                push(
                    &mut out,
                    l,
                    format!(
                        "# {} (LIGGGHTS material: in the pair_coeff and wall coefficients below)",
                        l.text
                    ),
                );
            }
            ("pair_style", _) => {
                pair_style(&mut d, &w, l)?;
                push(&mut out, l, "pair_style granular".into());
            }
            ("pair_coeff", _) => {
                let n = d.mat.ntypes;
                let mut text = String::from("# LIGGGHTS hertz as LAMMPS hertz/material: Y* exact per type pair (E = 2(1-nu^2) Y*), the Tsuji e for LIGGGHTS's damping (1e-14); not expressible: LIGGGHTS's lever arm r - delta/2, its shear update and Coulomb test (O(1) differences once contacts slide, README's mapping table); G* approximate when nu differs\n");
                for i in 1..=n {
                    for j in i..=n {
                        text.push_str(&format!(
                            "pair_coeff {i} {j} {}\n",
                            d.coeff(i, j, false, l)?
                        ));
                    }
                }
                push(&mut out, l, text.trim_end().to_string());
            }
            ("fix", "wall/gran") => push(&mut out, l, wall(&d, &w, l)?),
            ("fix", "particletemplate/sphere") => {
                d.templates.push((w[0].to_string(), template(&w, l)?));
                push(
                    &mut out,
                    l,
                    format!("# {} (its spheres come from the fix pour below)", l.text),
                );
            }
            ("fix", "particledistribution/discrete") => {
                let v = distribution(&d, &w, l)?;
                d.dists.push((w[0].to_string(), v));
                push(
                    &mut out,
                    l,
                    format!(
                        "# {} (number fractions in the fix pour counts below)",
                        l.text
                    ),
                );
            }
            ("fix", "insert/pack" | "insert/rate/region") => {
                let (text, topup) = super::liggghts_pour::insertion(&d_view(&d), &w, l)?;
                // LIGGGHTS's first insertion is on the next step, as the pours'
                topups.extend(topup.map(|t| (step, t)));
                push(&mut out, l, text)
            }
            ("reset_timestep", _) => {
                if !topups.is_empty() {
                    return Err(refuse(
                        l,
                        "reset_timestep with insert/pack top-ups is not translated",
                    ));
                }
                step = num(w.first().copied().unwrap_or(""), l)? as i64;
                out.push(l.clone());
            }
            ("run", _) => run_with_top_ups(l, &w, &mut step, &mut topups, &mut out)?,
            ("fix", "check/timestep/gran") => {
                d.dropped.push(w[0].to_string());
                push(&mut out, l, format!("# {} (not expressible: LAMMPS 2021 has no time-step check; dropped with its thermo columns)", l.text));
            }
            ("thermo_style", _) => {
                let kept: Vec<&str> = w
                    .iter()
                    .copied()
                    .filter(|c| !d.dropped.iter().any(|id| c.starts_with(&format!("f_{id}"))))
                    .collect();
                push(&mut out, l, format!("thermo_style {}", kept.join(" ")));
            }
            ("dump_modify", _)
                if w.get(1) == Some(&"format") && w.get(2).is_some_and(|f| f.contains('%')) =>
            {
                let rest: Vec<String> = l.words[3..].to_vec();
                push(
                    &mut out,
                    l,
                    format!(
                        "dump_modify {} format line \"{}\" {}",
                        w[0],
                        w[2],
                        rest.join(" ")
                    )
                    .trim_end()
                    .to_string(),
                );
            }
            ("fix", s) if LIGGGHTS_ONLY_FIXES.contains(&s) => {
                return Err(refuse(l, &format!("fix {s} has no LAMMPS 2021 equivalent")))
            }
            ("dump", "custom/vtk" | "mesh/stl" | "mesh/vtk") => {
                return Err(refuse(
                    l,
                    &format!("dump {style} has no LAMMPS 2021 equivalent"),
                ))
            }
            _ => out.push(l.clone()),
        }
    }
    Ok(out)
}

/// `run N` of a deck whose insert/pack tops its region up: the run split before each of
/// LIGGGHTS's insertion steps, with the top-up's pours between the parts.
fn run_with_top_ups(
    l: &Line,
    w: &[&str],
    step: &mut i64,
    topups: &mut [(i64, super::liggghts_pour::TopUp)],
    out: &mut Vec<Line>,
) -> Result<(), Diagnostic> {
    let n = num(w.first().copied().unwrap_or(""), l)? as i64;
    if topups.is_empty() {
        *step += n;
        out.push(l.clone());
        return Ok(());
    }
    if w.len() > 1 {
        return Err(refuse(
            l,
            "a run with keywords and insert/pack top-ups is not translated",
        ));
    }
    let line = |text: String| Line { text, ..l.clone() };
    let end = *step + n;
    loop {
        // the next top-up: LIGGGHTS inserts at s0 + 1 + m·every
        let next = topups
            .iter()
            .enumerate()
            .map(|(i, (s0, t))| (s0 + (t.done + 1) * t.every, i))
            .min();
        let Some((at, i)) = next.filter(|(at, _)| *at < end) else {
            break;
        };
        if at > *step {
            out.push(line(format!("run {}", at - *step)));
            *step = at;
        }
        out.push(line(topups[i].1.block(at + 1)));
    }
    if end > *step {
        out.push(line(format!("run {}", end - *step)));
    }
    *step = end;
    Ok(())
}

/// LIGGGHTS fixes the translation does not rewrite (and LAMMPS lacks).
const LIGGGHTS_ONLY_FIXES: &[&str] = &[
    "mesh/surface",
    "mesh/surface/planar",
    "mesh/surface/stress",
    "move/mesh",
    "insert/stream",
    "heat/gran",
    "particletemplate/multisphere",
];

/// A template as the insertion translation reads it: radius, density, type, mass weight.
pub(super) type Share = (f64, f64, usize, f64);

/// What the insertion translation reads.
pub(super) struct View<'a> {
    pub dists: Vec<(&'a str, Vec<Share>)>,
    pub regions: &'a [(String, Vec<String>)],
}

fn d_view(d: &Deck) -> View<'_> {
    View {
        dists: d
            .dists
            .iter()
            .map(|(id, v)| {
                (
                    id.as_str(),
                    v.iter()
                        .map(|(t, w)| (t.radius, t.density, t.atom_type, *w))
                        .collect(),
                )
            })
            .collect(),
        regions: &d.regions,
    }
}

/// `fix ID g particledistribution/discrete SEED N t1 w1 ...`: its templates and weights.
fn distribution(d: &Deck, w: &[&str], l: &Line) -> Result<Vec<(Template, f64)>, Diagnostic> {
    let n: usize = w.get(4).and_then(|x| x.parse().ok()).unwrap_or(0);
    let mut v = Vec::new();
    for k in 0..n {
        let (id, wt) = (w.get(5 + 2 * k), w.get(6 + 2 * k));
        let t = d.templates.iter().find(|t| Some(&t.0.as_str()) == id);
        match (t, wt) {
            (Some(t), Some(wt)) => v.push((t.1, num(wt, l)?)),
            _ => return Err(refuse(l, "a template of the distribution is missing")),
        }
    }
    Ok(v)
}

/// `fix ID all property/global NAME kind ... values`.
fn material(m: &mut Materials, w: &[&str], l: &Line) -> Result<(), Diagnostic> {
    let name = w.get(3).copied().unwrap_or("");
    let kind = w.get(4).copied().unwrap_or("");
    let vals = |from: usize| -> Result<Vec<f64>, Diagnostic> {
        w.get(from..)
            .unwrap_or(&[])
            .iter()
            .map(|x| num(x, l))
            .collect()
    };
    let start = if kind == "peratomtypepair" || kind == "matrix" {
        6
    } else {
        5
    };
    let v = vals(start)?;
    match name {
        "youngsModulus" => m.young = v,
        "poissonsRatio" => m.poisson = v,
        "coefficientRestitution" => m.restitution = v,
        "coefficientFriction" => m.friction = v,
        "characteristicVelocity" => {}
        _ => {
            return Err(refuse(
                l,
                &format!("property {name} belongs to a LIGGGHTS model LAMMPS 2021 cannot express"),
            ))
        }
    }
    Ok(())
}

/// `pair_style gran model hertz [tangential T] [limitForce on] ...`.
fn pair_style(d: &mut Deck, w: &[&str], l: &Line) -> Result<(), Diagnostic> {
    if w.first() != Some(&"gran") {
        return Ok(());
    }
    let mut k = 1;
    while k < w.len() {
        let (kw, v) = (w[k], w.get(k + 1).copied().unwrap_or(""));
        match (kw, v) {
            ("model", "hertz") => {}
            ("model", m) => {
                return Err(refuse(l, &format!("model {m} has no LAMMPS 2021 equivalent (LIGGGHTS's k_n depends on each contact's m* and R*)")))
            }
            ("tangential", t) => d.tangential = t.to_string(),
            ("limitForce", on) => d.limit_force = on == "on",
            ("cohesion" | "rolling_friction", "off") | ("surface", "default") => {}
            ("tangential_damping", "on") => {}
            (kw, v) => {
                return Err(refuse(l, &format!("{kw} {v} has no LAMMPS 2021 equivalent (README's mapping table)")))
            }
        }
        k += 2;
    }
    Ok(())
}

/// `fix ID g particletemplate/sphere SEED atom_type T density constant ρ radius constant r`.
fn template(w: &[&str], l: &Line) -> Result<Template, Diagnostic> {
    let mut t = Template {
        atom_type: 1,
        radius: 0.0,
        density: 0.0,
    };
    let mut k = 4;
    while k < w.len() {
        match w[k] {
            "atom_type" => {
                t.atom_type = w.get(k + 1).and_then(|x| x.parse().ok()).unwrap_or(1);
                k += 2;
            }
            "density" => {
                t.density = num(w.get(k + 2).copied().unwrap_or(""), l)?;
                k += 3;
            }
            "radius" => {
                t.radius = num(w.get(k + 2).copied().unwrap_or(""), l)?;
                k += 3;
            }
            _ => k += 2,
        }
    }
    Ok(t)
}

/// `fix ID g wall/gran model hertz ... primitive type N xplane|yplane|zplane P` or
/// `zcylinder R 0 0`.
fn wall(d: &Deck, w: &[&str], l: &Line) -> Result<String, Diagnostic> {
    let Some(p) = w.iter().position(|x| *x == "primitive") else {
        return Err(refuse(l, "only primitive walls have a LAMMPS 2021 form"));
    };
    let ty: usize = w.get(p + 2).and_then(|x| x.parse().ok()).unwrap_or(1);
    let shape = w.get(p + 3).copied().unwrap_or("");
    let val = |k: usize| num(w.get(p + 4 + k).copied().unwrap_or(""), l);
    let geometry = match shape {
        "xplane" | "yplane" | "zplane" => {
            let axis = (shape.as_bytes()[0] - b'x') as usize;
            let pos = val(0)?;
            if pos <= 0.5 * (d.lo[axis] + d.hi[axis]) {
                format!("{shape} {} NULL", g(pos))
            } else {
                format!("{shape} NULL {}", g(pos))
            }
        }
        "zcylinder" if val(1)? == 0.0 && val(2)? == 0.0 => format!("zcylinder {}", g(val(0)?)),
        _ => {
            return Err(refuse(
                l,
                &format!("a {shape} wall with this centre has no LAMMPS 2021 form (its zcylinder is about the z axis only)"),
            ))
        }
    };
    let coeff = d.coeff(ty, 1, true, l)?;
    Ok(format!(
        "# LIGGGHTS primitive wall of material type {ty}: coefficients of types {ty} and 1, E for 2021's wall modulus E/(2(1-nu)); not expressible: 2021's Mindlin wall stiffness and full-radius lever arm (README's mapping table)\nfix {} {} wall/gran granular {coeff} {geometry}",
        w[0], w[1]
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tsuji_input_inverts_the_polynomial() {
        // README's mapping table: e = 0.8 → 0.7292307431847037, e = 0.5 → 0.3666513615687179
        assert!((tsuji_input(0.8) - 0.7292307431847037).abs() < 1e-12);
        assert!((tsuji_input(0.5) - 0.3666513615687179).abs() < 1e-12);
    }
}
