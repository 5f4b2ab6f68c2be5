//! What LIGGGHTS's insertion fixes share (LIGGGHTS-PUBLIC 3.8.0, fix_insert.cpp): the
//! keywords every `fix insert/*` reads before its own, the insert's Park–Miller generator
//! (velocities, counts), the schedule, the log lines, and the appending of the placed
//! spheres. `fix insert/pack` (insert_pack.rs) is the style built on it.

use super::distribution_discrete::Distribution;
use super::template_sphere::{atof, atol, fix_error, liggghts_seed};
use super::Fix;
use crate::diag::Diagnostic;
use crate::engine::setup::random_park::RanPark;
use crate::engine::state::system::Atoms;
use crate::script::command::{Command, Word};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VelStyle {
    Constant,
    Uniform,
    Gaussian,
}

/// FixInsert's settings and running state.
#[derive(Clone, Debug)]
pub struct InsertBase {
    pub id: String,
    pub style: String,
    pub group_bit: u32,
    pub seed: i32,
    pub(crate) rng: RanPark,
    /// The distribution (its generator lives in its own fix, looked up by ID).
    pub dist: Distribution,
    pub maxattempt: i64,
    pub ninsert: i64,
    pub ninsert_exists: bool,
    pub massinsert: f64,
    pub nflowrate: f64,
    pub massflowrate: f64,
    /// Spheres per insertion step (insert/rate/region; 0 for insert/pack).
    pub ninsert_per: f64,
    /// −1 unset, 0 once.
    pub insert_every: i64,
    pub first_ins_step: i64,
    pub check_ol: bool,
    pub all_in: bool,
    pub exact_number: bool,
    pub vel: VelStyle,
    pub v_insert: [f64; 3],
    pub v_fluct: [f64; 3],
    pub omega: [f64; 3],
    pub quat_random: bool,
    pub verbose: bool,
    pub next_reneighbor: i64,
    pub most_recent_ins_step: i64,
    pub ninserted: i64,
    pub massinserted: f64,
    pub setup_done: bool,
    /// Largest insertion radius over all types (FixInsert::maxrad).
    pub maxrad: f64,
}

/// One sphere placed by an insertion step.
#[derive(Clone, Copy, Debug)]
pub struct Placed {
    pub template: usize,
    pub x: [f64; 3],
    pub v: [f64; 3],
}

pub(crate) fn illegal(style: &str, id: &str, w: &Word) -> Diagnostic {
    Diagnostic::error_at(w.span, format!("Illegal fix {style} (id {id}) command"))
}

impl InsertBase {
    /// `fix ID group STYLE seed S keyword values ...`: the base keywords, up to the first
    /// one FixInsert does not know (returned as the index where the style's own begin).
    pub fn parse(
        cmd: &Command,
        fixes: &[Fix],
        group_bit: u32,
        ntimestep: i64,
        dt: Option<f64>,
    ) -> Result<(InsertBase, usize), Diagnostic> {
        let a = &cmd.args;
        let id = a.first().map_or("", |w| w.text.as_str()).to_string();
        let style = a.get(2).map_or("", |w| w.text.as_str()).to_string();
        let err = |w: &Word, why: &str| fix_error(&style, &id, w, why);
        if a.len() < 7 {
            return Err(err(a.last().unwrap_or(&cmd.name), "not enough arguments"));
        }
        if a[3].text != "seed" {
            return Err(err(&a[3], "expecting keyword 'seed'"));
        }
        let seed = liggghts_seed(&a[4])?;
        let mut b = InsertBase {
            id: id.clone(),
            style: style.clone(),
            group_bit,
            seed,
            rng: RanPark::new(seed),
            dist: Distribution::placeholder(),
            maxattempt: 50,
            ninsert: 0,
            ninsert_exists: true,
            massinsert: 0.0,
            nflowrate: 0.0,
            massflowrate: 0.0,
            ninsert_per: 0.0,
            insert_every: -1,
            first_ins_step: ntimestep + 1,
            check_ol: true,
            all_in: false,
            exact_number: true,
            vel: VelStyle::Constant,
            v_insert: [0.0; 3],
            v_fluct: [0.0; 3],
            omega: [0.0; 3],
            quat_random: false,
            verbose: true,
            next_reneighbor: 0,
            most_recent_ins_step: -1,
            ninserted: 0,
            massinserted: 0.0,
            setup_done: false,
            maxrad: 0.0,
        };
        let mut dist = None;
        let mut k = 5;
        while k < a.len() {
            match b.keyword(cmd, k, fixes, ntimestep, dt, &mut dist)? {
                Some(next) => k = next,
                None => break,
            }
        }
        let Some(dist) = dist else {
            return Err(err(&cmd.name, "have to define a 'distributiontemplate'"));
        };
        b.dist = dist;
        if b.ninsert > 0 && b.massinsert > 0.0 {
            return Err(err(
                &cmd.name,
                "must not define both 'nparticles' and 'mass'",
            ));
        }
        if b.nflowrate > 0.0 && b.massflowrate > 0.0 {
            return Err(err(
                &cmd.name,
                "must not define both 'particlerate' and 'massrate'",
            ));
        }
        if b.insert_every == 0 && (b.massflowrate > 0.0 || b.nflowrate > 0.0) {
            return Err(err(
                &cmd.name,
                "must not define 'particlerate' or 'massrate' for 'insert_every' = 0",
            ));
        }
        b.check_seeds(&cmd.name)?;
        b.next_reneighbor = b.first_ins_step;
        b.maxrad = b.dist.max_r_bound();
        Ok((b, k))
    }

    /// One FixInsert keyword at `k`: the index after it, or None for a word FixInsert
    /// does not know (the style's own keywords start there).
    fn keyword(
        &mut self,
        cmd: &Command,
        mut k: usize,
        fixes: &[Fix],
        ntimestep: i64,
        dt: Option<f64>,
        dist: &mut Option<Distribution>,
    ) -> Result<Option<usize>, Diagnostic> {
        let a = &cmd.args;
        let (style, id) = (self.style.clone(), self.id.clone());
        let err = |w: &Word, why: &str| fix_error(&style, &id, w, why);
        let ill = |w: &Word| illegal(&style, &id, w);
        let yes_no = |w: Option<&Word>, at: &Word| -> Result<bool, Diagnostic> {
            match w.map(|w| w.text.as_str()) {
                Some("yes") => Ok(true),
                Some("no") => Ok(false),
                _ => Err(ill(w.unwrap_or(at))),
            }
        };
        let b = self;
        let w = &a[k];
        let v = a.get(k + 1);
        let val = || v.ok_or_else(|| ill(w));
        match w.text.as_str() {
            "distributiontemplate" => {
                let v = val()?;
                let d = fixes
                    .iter()
                    .find(|f| f.id == v.text)
                    .and_then(|f| f.get::<Distribution>());
                let Some(d) = d else {
                    return Err(err(v, "Fix insert requires you to define a valid ID for a fix of type particledistribution/discrete"));
                };
                *dist = Some(d.clone());
                k += 2;
            }
            "maxattempt" => {
                b.maxattempt = atol(&val()?.text);
                k += 2;
            }
            "nparticles" | "mass" => {
                let v = val()?;
                if v.text == "INF" {
                    b.ninsert_exists = false;
                } else if w.text == "mass" {
                    b.massinsert = atof(&v.text);
                } else {
                    b.ninsert = atof(&v.text) as i32 as i64;
                }
                k += 2;
            }
            "massrate" => {
                b.massflowrate = atof(&val()?.text);
                k += 2;
            }
            "particlerate" => {
                b.nflowrate = atof(&val()?.text);
                k += 2;
            }
            "insert_every_time" | "insert_every" | "every" => {
                let v = val()?;
                b.insert_every = if v.text == "once" {
                    0
                } else if w.text == "insert_every_time" {
                    let Some(dt) = dt else {
                        return Err(err(v, "need so set 'timestep' before"));
                    };
                    (atof(&v.text) / dt) as i32 as i64
                } else {
                    atol(&v.text)
                };
                if b.insert_every < 0 {
                    return Err(err(v, "insert_every must be >= 0"));
                }
                k += 2;
            }
            "start" => {
                let v = val()?;
                b.first_ins_step = atol(&v.text);
                if b.first_ins_step < ntimestep + 1 {
                    return Err(err(v, "'start' step can not be before current step"));
                }
                k += 2;
            }
            "overlapcheck" => {
                b.check_ol = yes_no(v, w)?;
                k += 2;
            }
            "all_in" => {
                b.all_in = yes_no(v, w)?;
                k += 2;
            }
            "random_distribute" => {
                b.exact_number = match v.map(|w| w.text.as_str()) {
                    Some("uncorrelated") => false,
                    Some("exact") => true,
                    _ => return Err(ill(v.unwrap_or(w))),
                };
                k += 2;
            }
            "verbose" => {
                b.verbose = yes_no(v, w)?;
                k += 2;
            }
            "compress_tags" => {
                let v = val()?;
                match v.text.as_str() {
                    "no" => {}
                    "yes" => {
                        return Err(Diagnostic::error_at(
                            v.span,
                            format!(
                                "fix {style}: compress_tags yes is not supported by lmp-rs yet"
                            ),
                        ))
                    }
                    _ => return Err(err(v, "expecting 'yes' or 'no' after 'compress_tags'")),
                }
                k += 2;
            }
            "vel" => k = b.parse_vel(cmd, k)?,
            "omega" => {
                if k + 5 > a.len() {
                    return Err(ill(w));
                }
                if a[k + 1].text != "constant" {
                    return Err(err(
                        &a[k + 1],
                        "expecting keyword 'constant' after keyword 'omega'",
                    ));
                }
                for d in 0..3 {
                    b.omega[d] = atof(&a[k + 2 + d].text);
                }
                k += 5;
            }
            "orientation" => k = b.parse_orientation(cmd, k)?,
            "set_property" => {
                return Err(Diagnostic::error_at(
                    w.span,
                    format!("fix {style}: set_property is not supported by lmp-rs yet"),
                ))
            }
            _ => return Ok(None),
        }
        Ok(Some(k))
    }

    fn parse_vel(&mut self, cmd: &Command, k: usize) -> Result<usize, Diagnostic> {
        let a = &cmd.args;
        let err = |w: &Word, why: &str| fix_error(&self.style, &self.id, w, why);
        if k + 5 > a.len() {
            return Err(err(&a[k], "not enough keyword for 'vel'"));
        }
        let style = a[k + 1].text.as_str();
        let (vel, n) =
            match style {
                "constant" => (VelStyle::Constant, 5),
                "uniform" => (VelStyle::Uniform, 8),
                "gaussian" => (VelStyle::Gaussian, 8),
                _ => return Err(err(
                    &a[k + 1],
                    "expecting keyword 'constant' or 'uniform' or 'gaussian' after keyword 'vel'",
                )),
            };
        if k + n > a.len() {
            return Err(err(&a[k + 1], &format!("not enough keyword for '{style}'")));
        }
        self.vel = vel;
        for d in 0..3 {
            self.v_insert[d] = atof(&a[k + 2 + d].text);
            if n == 8 {
                self.v_fluct[d] = atof(&a[k + 5 + d].text);
            }
        }
        Ok(k + n)
    }

    /// `orientation random|template|constant q0 q1 q2 q3`: spheres need none, but
    /// `random` draws three numbers per placement (LIGGGHTS's random_unit_quat).
    fn parse_orientation(&mut self, cmd: &Command, k: usize) -> Result<usize, Diagnostic> {
        let a = &cmd.args;
        let err = |w: &Word, why: &str| fix_error(&self.style, &self.id, w, why);
        if k + 2 > a.len() {
            return Err(err(&a[k], "not enough arguments for 'orientation'"));
        }
        match a[k + 1].text.as_str() {
            "random" => {
                self.quat_random = true;
                Ok(k + 2)
            }
            "template" => {
                self.quat_random = false;
                Ok(k + 2)
            }
            "constant" => {
                if k + 6 > a.len() {
                    return Err(illegal(&self.style, &self.id, &a[k + 1]));
                }
                let q: Vec<f64> = (0..4).map(|d| atof(&a[k + 2 + d].text)).collect();
                let m = q.iter().map(|v| v * v).sum::<f64>();
                if (m - 1.0).abs() > 1e-10 {
                    return Err(err(&a[k + 1], "quaternion not valid"));
                }
                Ok(k + 6)
            }
            _ => Err(err(
                &a[k + 1],
                "expecting 'random', template' or 'constant' after keyword 'quat'",
            )),
        }
    }

    /// LIGGGHTS's rule that the insert's, the distribution's and the templates' seeds
    /// all differ.
    fn check_seeds(&self, at: &Word) -> Result<(), Diagnostic> {
        let mut seeds = vec![self.seed, self.dist.seed];
        seeds.extend(self.dist.templates.iter().map(|t| t.seed));
        seeds.sort_unstable();
        if seeds.windows(2).any(|w| w[0] == w[1]) {
            return Err(Diagnostic::error_at(
                at.span,
                format!(
                    "Fix {}, ID {}: Random number generation: It is required that all the random seeds of this fix insert/*, \n  the random seed of particle distribution fix (id {}) template and all random seeds of the \n  fix particletemplate/* commands used by particle distribution fix (id {}) are different",
                    self.style, self.id, self.dist.id, self.dist.id
                ),
            ));
        }
        Ok(())
    }

    /// The largest radius this fix inserts of type `itype` (pair cutoffs count it).
    pub fn max_rad(&self, itype: usize) -> f64 {
        self.dist.max_rad(itype)
    }

    /// One velocity drawn as FixInsert::generate_random_velocity does.
    pub fn velocity(&mut self) -> [f64; 3] {
        let mut v = self.v_insert;
        match self.vel {
            VelStyle::Constant => {}
            VelStyle::Uniform => {
                for d in 0..3 {
                    v[d] = self.v_insert[d] + self.v_fluct[d] * 2.0 * (self.rng.uniform() - 0.50);
                }
            }
            VelStyle::Gaussian => {
                for d in 0..3 {
                    v[d] = self.v_insert[d] + self.v_fluct[d] * self.rng.gaussian();
                }
            }
        }
        v
    }

    /// The orientation draws of one placement (none unless `orientation random`).
    pub fn orientation_draws(&mut self) {
        if self.quat_random {
            for _ in 0..3 {
                self.rng.uniform();
            }
        }
    }

    /// print_stats_start: the line FixInsert::setup writes once.
    pub fn stats_start(&self, final_step: i64) -> String {
        let every = self.insert_every;
        if self.ninsert_exists {
            format!(
                "INFO: Particle insertion {}: {:.6} particles every {every} steps - particle rate {:.6}, (mass rate {})\n      {} particles (mass {}) within {} steps",
                self.id,
                self.ninsert_per,
                self.nflowrate,
                exp_e(self.massflowrate),
                self.ninsert,
                exp_e(self.massinsert),
                final_step - self.first_ins_step
            )
        } else if self.massflowrate > 0.0 {
            format!(
                "INFO: Particle insertion {}: {:.6} particles every {every} steps - particle rate {:.6}, (mass rate {})",
                self.id,
                self.ninsert_per,
                self.nflowrate,
                exp_e(self.massflowrate)
            )
        } else {
            format!(
                "INFO: Particle insertion {}: inserting every {every} steps",
                self.id
            )
        }
    }

    /// FixInsert::calc_ninsert_this: ninsert_per rounded with a draw, clipped to what
    /// is left of a total.
    pub fn ninsert_this(&mut self, at: &Word) -> Result<i64, Diagnostic> {
        if self.ninsert_per == 0.0 {
            return Err(fix_error(&self.style, &self.id, at, "ninsert_per == 0."));
        }
        let mut n = (self.ninsert_per + self.rng.uniform()) as i32 as i64;
        if self.ninsert_exists && self.ninserted + n > self.ninsert {
            n = self.ninsert - self.ninserted;
        }
        Ok(n)
    }

    /// The last insertion step FixInsert::setup computes (-1 without a total).
    pub fn final_ins_step(&self) -> i64 {
        if !self.ninsert_exists {
            return -1;
        }
        if self.ninsert as f64 <= self.ninsert_per {
            return self.first_ins_step;
        }
        let periods = (self.ninsert as f64 / self.ninsert_per) as i32;
        (self.first_ins_step as f64 + f64::from(periods) * self.insert_every as f64) as i64
    }

    /// print_stats_during.
    pub fn stats_during(&self, n: i64, mass: f64, step: i64) -> Option<String> {
        self.verbose.then(|| {
            format!(
                "INFO: Particle insertion {}: inserted {n} particle templates (mass {}) at step {step}\n - a total of {} particle templates (mass {}) inserted so far.",
                self.id,
                exp_e(mass),
                self.ninserted,
                exp_e(self.massinserted)
            )
        })
    }

    /// Append the placed spheres (tags after the current maximum, as Atom::tag_extend),
    /// with the template's type, radius and mass. Returns the mass inserted.
    pub fn create(&self, atoms: &mut Atoms, placed: &[Placed]) -> f64 {
        let mut maxtag = atoms.tag.iter().copied().max().unwrap_or(0).max(0);
        let mut mass = 0.0;
        for p in placed {
            let t = &self.dist.templates[p.template];
            let n = atoms.len();
            maxtag += 1;
            atoms.push_default(maxtag, t.atom_type, p.x);
            atoms.mask[n] = 1 | t.group_bit | self.dist.group_bit | self.group_bit;
            atoms.v[n] = p.v;
            atoms.omega[n] = self.omega;
            atoms.radius[n] = t.radius;
            atoms.rmass[n] = t.mass;
            mass += t.mass;
        }
        mass
    }
}

/// C's `%e`: six decimals and a two-digit (at least) signed exponent.
pub(crate) fn exp_e(v: f64) -> String {
    let s = format!("{v:.6e}");
    let Some((m, e)) = s.split_once('e') else {
        return s;
    };
    let (sign, digits) = match e.strip_prefix('-') {
        Some(d) => ('-', d),
        None => ('+', e),
    };
    format!("{m}e{sign}{digits:0>2}")
}

impl Distribution {
    /// An empty distribution, replaced before [`InsertBase::parse`] returns.
    fn placeholder() -> Distribution {
        Distribution {
            id: String::new(),
            seed: 1,
            templates: Vec::new(),
            weight: Vec::new(),
            order: Vec::new(),
            volexpect: 0.0,
            massexpect: 0.0,
            group_bit: 0,
            rng: RanPark::new(1),
            warnings: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::exp_e;

    #[test]
    fn c_exponent_format() {
        assert_eq!(exp_e(3.163846e-03), "3.163846e-03");
        assert_eq!(exp_e(0.0), "0.000000e+00");
        assert_eq!(exp_e(1.5e120), "1.500000e+120");
    }
}
