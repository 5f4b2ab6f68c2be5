//! `fix ID group particledistribution/discrete seed N tmpl1 w1 ... tmplN wN`
//! (LIGGGHTS-PUBLIC 3.8.0, fix_particledistribution_discrete.cpp): the templates an
//! insertion fix draws from, by mass fraction. The weights are normalised (with
//! LIGGGHTS's warning when they do not sum to 1), turned from mass into number fractions
//! through each template's mass, and the templates are ordered by volume, largest first:
//! the insertion places the large spheres first.
//!
//! Per insertion step, [`Distribution::randomize_list`] splits the step's count between
//! the templates with this fix's own Park–Miller generator, as LIGGGHTS does.

use super::template_sphere::{atol, fix_error, liggghts_seed, TemplateSphere};
use super::{fix_style_any, Fix, FixStyle};
use crate::diag::Diagnostic;
use crate::engine::setup::random_park::RanPark;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::Command;

/// Support rows of the styles this file implements.
pub(crate) const REGISTRY: &[Entry] = &[e(
    "particledistribution/discrete",
    Fix,
    Partial,
    "LIGGGHTS: mass fractions of particletemplate/sphere templates; LIGGGHTS's Park-Miller split per insertion (random_distribute exact|uncorrelated)",
)];

const STYLE: &str = "particledistribution/discrete";

#[derive(Clone, Debug)]
pub struct Distribution {
    pub id: String,
    pub seed: i32,
    pub templates: Vec<TemplateSphere>,
    /// Number fractions, in template order.
    pub weight: Vec<f64>,
    /// Template indices by volume, largest first.
    pub order: Vec<usize>,
    pub volexpect: f64,
    pub massexpect: f64,
    pub group_bit: u32,
    pub(crate) rng: RanPark,
    /// WARNING lines the definition printed.
    pub warnings: Vec<String>,
}

impl Distribution {
    pub fn parse(cmd: &Command, fixes: &[Fix], group_bit: u32) -> Result<Self, Diagnostic> {
        let a = &cmd.args;
        let id = a.first().map_or("", |w| w.text.as_str()).to_string();
        let err = |w: &crate::script::command::Word, why: &str| fix_error(STYLE, &id, w, why);
        if a.len() < 7 {
            return Err(err(a.last().unwrap_or(&cmd.name), "not enough arguments"));
        }
        let seed = liggghts_seed(&a[3])?;
        let n = atol(&a[4].text);
        if n < 1 {
            return Err(err(&a[4], "illegal number of templates"));
        }
        let n = n as usize;
        if a.len() != 5 + 2 * n {
            return Err(err(&a[4], "# of templates does not match # of arguments"));
        }
        let mut templates: Vec<TemplateSphere> = Vec::with_capacity(n);
        let mut weight = Vec::with_capacity(n);
        for i in 0..n {
            let tw = &a[5 + 2 * i];
            let Some(f) = fixes.iter().find(|f| f.id == tw.text) else {
                return Err(err(tw, "invalid ID for fix particletemplate provided"));
            };
            let Some(t) = f.get::<TemplateSphere>() else {
                return Err(err(tw, "fix is not of type particletemplate"));
            };
            let w = super::template_sphere::atof(&a[6 + 2 * i].text);
            if w < 0.0 {
                return Err(err(&a[6 + 2 * i], "invalid weight"));
            }
            if templates.iter().any(|o| o.id == t.id) {
                return Err(err(tw, "cannot use the same template twice"));
            }
            templates.push(t.clone());
            weight.push(w);
        }
        let mut warnings = Vec::new();
        let mut sum = 0.0;
        for w in &weight {
            sum += w;
        }
        if (sum - 1.0f64).abs() > 0.00001 {
            warnings.push(
                "WARNING: particledistribution/discrete: sum of distribution weights != 1, normalizing distribution (./src/fix_particledistribution_discrete.cpp:135)"
                    .to_string(),
            );
        }
        for w in weight.iter_mut() {
            *w /= sum;
        }
        // mass % to number %
        for (w, t) in weight.iter_mut().zip(&templates) {
            *w /= t.mass;
        }
        let mut sum = 0.0;
        for w in &weight {
            sum += w;
        }
        for w in weight.iter_mut() {
            *w /= sum;
        }
        let (mut volexpect, mut massexpect) = (0.0, 0.0);
        for (t, w) in templates.iter().zip(&weight) {
            volexpect += t.volexpect(&a[3])? * w;
            massexpect += t.mass * w;
        }
        // bubble sort by volume, descending (stable for equal volumes, as LIGGGHTS's)
        let mut order: Vec<usize> = (0..n).collect();
        loop {
            let mut swapped = false;
            for i in 0..n.saturating_sub(1) {
                if templates[order[i]].volume < templates[order[i + 1]].volume {
                    order.swap(i, i + 1);
                    swapped = true;
                }
            }
            if !swapped {
                break;
            }
        }
        Ok(Distribution {
            id,
            seed,
            templates,
            weight,
            order,
            volexpect,
            massexpect,
            group_bit,
            rng: RanPark::new(seed),
            warnings,
        })
    }

    /// The largest radius of the templates of type `itype` (0 if none).
    pub fn max_rad(&self, itype: usize) -> f64 {
        let mut r: f64 = 0.0;
        for t in &self.templates {
            if t.atom_type == itype && t.radius > r {
                r = t.radius;
            }
        }
        r
    }

    /// The largest bounding radius of all templates.
    pub fn max_r_bound(&self) -> f64 {
        let mut r: f64 = 0.0;
        for t in &self.templates {
            if t.radius > r {
                r = t.radius;
            }
        }
        r
    }

    /// `randomize_list`: how many of each template this step inserts, `exact` so that the
    /// counts sum to `ntotal` (LIGGGHTS's default), otherwise each count rounded with a
    /// draw. Returns the template indices in insertion order (largest first), one per
    /// sphere.
    pub fn randomize_list(&mut self, ntotal: i64, exact: bool) -> Vec<usize> {
        let n = self.templates.len();
        let mut parttogen = vec![0i64; n];
        let fn_total = ntotal as f64;
        if !exact {
            for (i, p) in parttogen.iter_mut().enumerate() {
                *p = (fn_total * self.weight[i] + self.rng.uniform()) as i32 as i64;
            }
        } else {
            let mut remainder = vec![0.0; n];
            let mut truncated = 0;
            for i in 0..n {
                parttogen[i] = (fn_total * self.weight[i]) as i32 as i64;
                truncated += parttogen[i];
                remainder[i] = fn_total * self.weight[i] - parttogen[i] as f64;
            }
            let gap = ntotal - truncated;
            for _ in 0..gap {
                let r = self.rng.uniform() * gap as f64;
                let mut j = 0;
                let mut rsum = remainder[0];
                while rsum < r && j < n - 1 {
                    j += 1;
                    rsum += remainder[j];
                }
                parttogen[j] += 1;
            }
        }
        let mut list = Vec::new();
        for &i in &self.order {
            for _ in 0..parttogen[i] {
                list.push(i);
            }
        }
        list
    }
}

impl FixStyle for Distribution {
    /// write_restart: the generator's state.
    fn save_restart(&self, s: &mut crate::engine::physics::restart::FixState) {
        s.values = vec![f64::from(self.rng.state())];
    }

    fn load_restart(&mut self, s: &crate::engine::physics::restart::FixState) {
        if let Some(&seed) = s.values.first() {
            self.rng = RanPark::new(seed as i32);
        }
    }

    fix_style_any!();
}
