//! `thermo`, `thermo_style one|custom`, `thermo_modify`: which values a thermo line holds
//! and how each is printed (thermo.cpp: `%8ld` for step-like integers, `%8d` ints,
//! `%12.8g` floats, every value followed by one space).

pub mod liggghts;

use crate::command::Command;
use crate::diag::Diagnostic;
use crate::engine::args::{err_at, illegal, parse_i64, parse_yes_no, split_reference};
use crate::engine::Engine;
use crate::format::{c_format, FmtArg};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VType {
    Float,
    Int,
    BigInt,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ThermoValue {
    Keyword(&'static str),
    /// `c_ID` (index 0) or `c_ID[i]`.
    Compute(String, usize),
    Fix(String, usize),
    Variable(String),
}

#[derive(Clone, Debug)]
pub struct ThermoField {
    pub header: String,
    pub value: ThermoValue,
    pub vtype: VType,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lost {
    Ignore,
    Warn,
    Error,
}

#[derive(Clone, Debug)]
pub struct Thermo {
    pub fields: Vec<ThermoField>,
    pub norm_user: Option<bool>,
    pub format_line: Option<Vec<String>>,
    pub format_float: Option<String>,
    pub format_int: Option<String>,
    pub format_column: Vec<Option<String>>,
    pub lost: Lost,
    pub flush: bool,
    /// Formats and norm fixed at the last run init (LAMMPS `Thermo::init`); a
    /// `run ... pre no` reuses them even if `thermo_modify` changed since.
    pub init_formats: Option<Vec<String>>,
    pub init_norm: Option<bool>,
    /// LIGGGHTS layout (set at run setup for a LIGGGHTS deck): its header and default
    /// float format (engine/liggghts_log.rs).
    pub liggghts: bool,
    /// `thermo_style one`, whose run init adds a Volume column while the box can change.
    pub style_one: bool,
}

/// (keyword, header, type). The thermo keywords lmp-rs evaluates.
const KEYWORDS: &[(&str, &str, VType)] = &[
    ("step", "Step", VType::BigInt),
    ("elapsed", "Elapsed", VType::BigInt),
    ("elaplong", "Elaplong", VType::BigInt),
    ("dt", "Dt", VType::Float),
    ("time", "Time", VType::Float),
    ("cpu", "CPU", VType::Float),
    ("atoms", "Atoms", VType::BigInt),
    ("temp", "Temp", VType::Float),
    ("press", "Press", VType::Float),
    ("pe", "PotEng", VType::Float),
    ("ke", "KinEng", VType::Float),
    ("etotal", "TotEng", VType::Float),
    ("evdwl", "E_vdwl", VType::Float),
    ("ecoul", "E_coul", VType::Float),
    ("epair", "E_pair", VType::Float),
    ("ebond", "E_bond", VType::Float),
    ("eangle", "E_angle", VType::Float),
    ("edihed", "E_dihed", VType::Float),
    ("eimp", "E_impro", VType::Float),
    ("emol", "E_mol", VType::Float),
    ("elong", "E_long", VType::Float),
    ("etail", "E_tail", VType::Float),
    ("vol", "Volume", VType::Float),
    ("lx", "Lx", VType::Float),
    ("ly", "Ly", VType::Float),
    ("lz", "Lz", VType::Float),
    ("xlo", "Xlo", VType::Float),
    ("xhi", "Xhi", VType::Float),
    ("ylo", "Ylo", VType::Float),
    ("yhi", "Yhi", VType::Float),
    ("zlo", "Zlo", VType::Float),
    ("zhi", "Zhi", VType::Float),
    ("xlat", "Xlat", VType::Float),
    ("ylat", "Ylat", VType::Float),
    ("zlat", "Zlat", VType::Float),
    ("pxx", "Pxx", VType::Float),
    ("pyy", "Pyy", VType::Float),
    ("pzz", "Pzz", VType::Float),
    ("pxy", "Pxy", VType::Float),
    ("pxz", "Pxz", VType::Float),
    ("pyz", "Pyz", VType::Float),
    ("fmax", "Fmax", VType::Float),
    ("fnorm", "Fnorm", VType::Float),
];

/// LAMMPS keywords lmp-rs does not evaluate.
const UNSUPPORTED: &[&str] = &[
    "tpcpu",
    "spcpu",
    "cpuremain",
    "part",
    "timeremain",
    "enthalpy",
    "ecouple",
    "econserve",
    "density",
    "xy",
    "xz",
    "yz",
    "bonds",
    "angles",
    "dihedrals",
    "impropers",
    "nbuild",
    "ndanger",
    "cella",
    "cellb",
    "cellc",
    "cellalpha",
    "cellbeta",
    "cellgamma",
];

pub fn keyword_type(name: &str) -> Option<VType> {
    KEYWORDS.iter().find(|k| k.0 == name).map(|k| k.2)
}

fn keyword_static(name: &str) -> Option<&'static str> {
    KEYWORDS.iter().find(|k| k.0 == name).map(|k| k.0)
}

/// Thermo keywords that `norm yes` divides by the atom count.
pub fn keyword_extensive(name: &str) -> bool {
    matches!(
        name,
        "pe" | "ke"
            | "etotal"
            | "evdwl"
            | "ecoul"
            | "epair"
            | "ebond"
            | "eangle"
            | "edihed"
            | "eimp"
            | "emol"
            | "elong"
            | "etail"
    )
}

impl Thermo {
    fn with_fields(fields: Vec<ThermoField>) -> Self {
        let n = fields.len();
        Thermo {
            fields,
            norm_user: None,
            format_line: None,
            format_float: None,
            format_int: None,
            format_column: vec![None; n],
            lost: Lost::Error,
            flush: false,
            init_formats: None,
            init_norm: None,
            liggghts: false,
            style_one: false,
        }
    }

    /// LAMMPS `Thermo::init`: a non-custom style gets a trailing Volume column while the
    /// box can change (shrink-wrapped faces), and loses it when it cannot.
    pub fn volume_for_box_change(&mut self, box_change: bool) {
        if !self.style_one {
            return;
        }
        let has = self.fields.len() == 7;
        if box_change && !has {
            if let Some(&(k, h, t)) = KEYWORDS.iter().find(|e| e.0 == "vol") {
                self.fields.push(ThermoField {
                    header: h.to_string(),
                    value: ThermoValue::Keyword(k),
                    vtype: t,
                });
                self.format_column.push(None);
            }
        } else if !box_change && has {
            self.fields.pop();
            self.format_column.pop();
        }
    }

    /// `thermo_style one`: Step Temp E_pair E_mol TotEng Press.
    pub fn one() -> Self {
        let fields = ["step", "temp", "epair", "emol", "etotal", "press"]
            .iter()
            .filter_map(|k| KEYWORDS.iter().find(|e| e.0 == *k))
            .map(|&(k, h, t)| ThermoField {
                header: h.to_string(),
                value: ThermoValue::Keyword(k),
                vtype: t,
            })
            .collect();
        let mut t = Thermo::with_fields(fields);
        t.style_one = true;
        t
    }

    /// The header line (each name followed by a space, as LAMMPS prints it).
    pub fn header(&self) -> String {
        if self.liggghts {
            return liggghts::thermo_header(self);
        }
        let mut s = String::new();
        for f in &self.fields {
            s.push_str(&f.header);
            s.push(' ');
        }
        s
    }

    /// Fix formats and norm as a run init does.
    pub fn init(&mut self, norm: bool) {
        self.init_formats = None;
        let formats = (0..self.fields.len()).map(|i| self.format_of(i)).collect();
        self.init_formats = Some(formats);
        self.init_norm = Some(norm);
    }

    /// The printf format of field `i`, without the trailing space.
    pub fn format_of(&self, i: usize) -> String {
        if let Some(f) = self.init_formats.as_ref().and_then(|v| v.get(i)) {
            return f.clone();
        }
        if let Some(Some(f)) = self.format_column.get(i) {
            return f.clone();
        }
        let line_word = self.format_line.as_ref().and_then(|l| l.get(i)).cloned();
        match self.fields.get(i).map(|f| f.vtype).unwrap_or(VType::Float) {
            VType::Float => self.format_float.clone().or(line_word).unwrap_or_else(|| {
                if self.liggghts {
                    liggghts::FLOAT_FORMAT.into()
                } else {
                    "%12.8g".into()
                }
            }),
            VType::Int => self
                .format_int
                .clone()
                .or(line_word)
                .unwrap_or_else(|| "%8d".into()),
            VType::BigInt => self
                .format_int
                .clone()
                .or(line_word)
                .unwrap_or_else(|| "%8ld".into()),
        }
    }
}

/// A value ready for formatting.
#[derive(Clone, Copy, Debug)]
pub enum ThermoNumber {
    Float(f64),
    Int(i64),
}

/// Format one thermo row (with LAMMPS's trailing space).
pub fn format_row(thermo: &Thermo, values: &[ThermoNumber]) -> Result<String, String> {
    let mut line = String::new();
    for (i, v) in values.iter().enumerate() {
        let spec = thermo.format_of(i);
        let arg = match v {
            ThermoNumber::Float(x) => FmtArg::Float(*x),
            ThermoNumber::Int(n) => FmtArg::Int(*n),
        };
        line.push_str(&c_format(&spec, &[arg])?);
        line.push(' ');
    }
    Ok(line)
}

impl Engine {
    /// `thermo N`.
    pub(crate) fn cmd_thermo(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "thermo frequency")?;
        if w.text.starts_with("v_") {
            return Err(err_at(
                w,
                "thermo with a variable frequency is not supported by lmp-rs yet",
            ));
        }
        let n = parse_i64(w)?;
        if n < 0 {
            return Err(illegal(cmd, w, "frequency must be >= 0"));
        }
        if let Some(extra) = cmd.args.get(1) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        self.thermo_every = n;
        Ok(())
    }

    /// `thermo_style one|custom ...`.
    pub(crate) fn cmd_thermo_style(
        &mut self,
        cmd: &Command,
        env: &mut crate::command::Env,
    ) -> Result<(), Diagnostic> {
        let style = cmd.arg(0, "thermo style")?;
        self.world.domain_or_err(cmd, "Thermo_style")?;
        if self.thermo_modified {
            env.out.message(
                "WARNING: New thermo_style command, previous thermo_modify settings will be lost",
            );
        }
        self.thermo_modified = false;
        self.thermo_temp_id = "thermo_temp".to_string();
        match style.text.as_str() {
            "one" => {
                if let Some(extra) = cmd.args.get(1) {
                    return Err(illegal(cmd, extra, "unexpected argument"));
                }
                self.thermo = Thermo::one();
                Ok(())
            }
            "multi" | "yaml" => Err(err_at(
                style,
                format!("thermo_style {} is not supported by lmp-rs yet", style.text),
            )),
            "custom" => {
                if cmd.args.len() < 2 {
                    return Err(illegal(cmd, style, "custom needs at least one keyword"));
                }
                let mut fields = Vec::new();
                let words = self.expand_wildcards(&cmd.args[1..], true)?;
                for w in &words {
                    let f = self.parse_thermo_field(w)?;
                    fields.push(f);
                }
                self.thermo = Thermo::with_fields(fields);
                Ok(())
            }
            _ => Err(illegal(cmd, style, "style must be one or custom")),
        }
    }

    fn parse_thermo_field(&self, w: &crate::command::Word) -> Result<ThermoField, Diagnostic> {
        let t = w.text.as_str();
        if let Some((k, h, ty)) = KEYWORDS.iter().find(|e| e.0 == t).copied() {
            return Ok(ThermoField {
                header: h.into(),
                value: ThermoValue::Keyword(k),
                vtype: ty,
            });
        }
        if UNSUPPORTED.contains(&t) {
            return Err(err_at(
                w,
                format!("Thermo keyword {t} is not supported by lmp-rs yet"),
            ));
        }
        if t.contains('*') {
            return Err(err_at(
                w,
                format!("Unknown keyword '{t}' in thermo_style custom command"),
            ));
        }
        match split_reference(t) {
            Some((kind, id, idx)) => {
                // f_ID[i][j]: no fix lmp-rs implements has a global array
                if kind == 'f' && t.contains("][") && self.physics.has_fix(id) {
                    return Err(err_at(w, "Thermo fix does not compute array"));
                }
                let idx = idx.map_err(|_| err_at(w, format!("Invalid thermo keyword '{t}'")))?;
                let value = match kind {
                    'c' => {
                        let ci = self
                            .find_compute(id)
                            .ok_or_else(|| err_at(w, "Could not find thermo custom compute ID"))?;
                        let c = &self.computes[ci];
                        if idx == 0 && !c.has_scalar() {
                            return Err(err_at(w, "Thermo compute does not compute scalar"));
                        }
                        if idx > 0 {
                            if c.vector_len() == 0 {
                                return Err(err_at(w, "Thermo compute does not compute vector"));
                            }
                            if idx > c.vector_len() {
                                return Err(err_at(
                                    w,
                                    "Thermo compute vector is accessed out-of-range",
                                ));
                            }
                        }
                        ThermoValue::Compute(id.into(), idx)
                    }
                    'f' => {
                        if !self.physics.has_fix(id) {
                            return Err(err_at(w, "Could not find thermo custom fix ID"));
                        }
                        if idx == 0 && self.physics.fix_scalar(id).is_none() {
                            return Err(err_at(w, "Thermo fix does not compute scalar"));
                        }
                        if idx > 0 {
                            let n = self.fix_vector_len(id);
                            if n == 0 {
                                return Err(err_at(w, "Thermo fix does not compute vector"));
                            }
                            if idx > n {
                                return Err(err_at(
                                    w,
                                    "Thermo fix vector is accessed out-of-range",
                                ));
                            }
                        }
                        ThermoValue::Fix(id.into(), idx)
                    }
                    _ => {
                        if idx != 0 {
                            return Err(err_at(
                                w,
                                "thermo v_name[i] is not supported by lmp-rs yet",
                            ));
                        }
                        ThermoValue::Variable(id.into())
                    }
                };
                Ok(ThermoField {
                    header: t.into(),
                    value,
                    vtype: VType::Float,
                })
            }
            None => {
                let mut d = err_at(
                    w,
                    format!("Unknown keyword '{t}' in thermo_style custom command"),
                );
                if let Some(s) = crate::diag::suggest(t, KEYWORDS.iter().map(|k| k.0)) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
                Err(d)
            }
        }
    }

    /// `thermo_modify keyword value ...`.
    pub(crate) fn cmd_thermo_modify(
        &mut self,
        cmd: &Command,
        env: &mut crate::command::Env,
    ) -> Result<(), Diagnostic> {
        if cmd.args.is_empty() {
            return Err(illegal(cmd, &cmd.name, "no keywords"));
        }
        self.thermo_modified = true;
        let mut warnings: Vec<String> = Vec::new();
        let mut i = 0;
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            match kw.text.as_str() {
                "norm" => {
                    let v = cmd.arg(i + 1, "norm value")?;
                    self.thermo.norm_user = Some(parse_yes_no(cmd, v)?);
                    i += 2;
                }
                "flush" => {
                    let v = cmd.arg(i + 1, "flush value")?;
                    self.thermo.flush = parse_yes_no(cmd, v)?;
                    i += 2;
                }
                "lost" => {
                    let v = cmd.arg(i + 1, "lost value")?;
                    self.thermo.lost = match v.text.as_str() {
                        "ignore" => Lost::Ignore,
                        "warn" => Lost::Warn,
                        "error" => Lost::Error,
                        _ => return Err(illegal(cmd, v, "lost must be ignore, warn or error")),
                    };
                    i += 2;
                }
                "lost/bond" | "warn" => {
                    cmd.arg(i + 1, "value")?;
                    i += 2;
                }
                "line" => {
                    let v = cmd.arg(i + 1, "line value")?;
                    if v.text != "one" {
                        return Err(err_at(
                            v,
                            "thermo_modify line multi/yaml is not supported by lmp-rs yet",
                        ));
                    }
                    i += 2;
                }
                "format" => {
                    let what = cmd.arg(i + 1, "format target")?;
                    if what.text == "none" {
                        let n = self.thermo.fields.len();
                        self.thermo.format_line = None;
                        self.thermo.format_float = None;
                        self.thermo.format_int = None;
                        self.thermo.format_column = vec![None; n];
                        i += 2;
                        continue;
                    }
                    let spec_w = cmd.arg(i + 2, "format string")?;
                    let spec = spec_w.text.clone();
                    match what.text.as_str() {
                        "line" => {
                            let words: Vec<String> =
                                spec.split_whitespace().map(String::from).collect();
                            for (k, f) in words.iter().enumerate() {
                                let ty = self
                                    .thermo
                                    .fields
                                    .get(k)
                                    .map(|f| f.vtype)
                                    .unwrap_or(VType::Float);
                                check_format(spec_w, f, ty)?;
                            }
                            self.thermo.format_line = Some(words);
                        }
                        "float" => {
                            check_format(spec_w, &spec, VType::Float)?;
                            self.thermo.format_float = Some(spec);
                        }
                        "int" => {
                            check_format(spec_w, &spec, VType::Int)?;
                            self.thermo.format_int = Some(spec);
                        }
                        _ => {
                            let n = parse_i64(what)?;
                            let nf = self.thermo.fields.len() as i64;
                            if n < 1 || n > nf {
                                return Err(illegal(
                                    cmd,
                                    what,
                                    &format!("column must be in 1..{nf}"),
                                ));
                            }
                            let ty = self.thermo.fields[(n - 1) as usize].vtype;
                            check_format(spec_w, &spec, ty)?;
                            self.thermo.format_column[(n - 1) as usize] = Some(spec);
                        }
                    }
                    i += 3;
                }
                "temp" => {
                    let v = cmd.arg(i + 1, "temperature compute ID")?;
                    let uses_temp = self.thermo.fields.iter().any(|f| {
                        matches!(
                            f.value,
                            ThermoValue::Keyword(
                                "temp"
                                    | "ke"
                                    | "etotal"
                                    | "press"
                                    | "pxx"
                                    | "pyy"
                                    | "pzz"
                                    | "pxy"
                                    | "pxz"
                                    | "pyz"
                            )
                        )
                    });
                    if !uses_temp {
                        return Err(err_at(kw, "Thermo style does not use temp"));
                    }
                    let ci = self
                        .find_compute(&v.text)
                        .ok_or_else(|| err_at(v, "Could not find thermo_modify temperature ID"))?;
                    if !self.computes[ci].is_temperature() {
                        return Err(err_at(
                            v,
                            "Thermo_modify temperature ID does not compute temperature",
                        ));
                    }
                    if self.computes[ci].group != "all" {
                        warnings.push(
                            "WARNING: Temperature for thermo pressure is not for group all"
                                .to_string(),
                        );
                    }
                    self.thermo_temp_id = v.text.clone();
                    // the thermo pressure now uses this temperature too (LAMMPS resets
                    // thermo_press's temperature compute, permanently)
                    if let Some(pi) = self.find_compute("thermo_press") {
                        if let crate::engine::compute::ComputeStyle::Pressure { temp, .. } =
                            &mut self.computes[pi].style
                        {
                            *temp = Some(v.text.clone());
                        }
                    }
                    i += 2;
                }
                "press" => {
                    return Err(err_at(
                        kw,
                        "thermo_modify press is not supported by lmp-rs yet",
                    ))
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
        }
        for w in warnings {
            env.out.message(&w);
        }
        Ok(())
    }

    /// Whether thermo `norm` is on (user setting, else yes only in lj units).
    pub(crate) fn thermo_norm(&self) -> bool {
        self.thermo
            .norm_user
            .unwrap_or(self.world.units.name == "lj")
    }

    /// Evaluate a thermo keyword (also used by `EvalContext::thermo_keyword`).
    pub(crate) fn thermo_keyword_value(&mut self, name: &str) -> Option<Result<f64, String>> {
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
                return Some(Err(format!(
                    "Thermo keyword in variable requires thermo to use/init {what}"
                )));
            }
            let current = self
                .find_compute(id)
                .map(|ci| self.computes[ci].invoked == Some(self.world.ntimestep))
                .unwrap_or(false);
            if !self.in_run && !self.dry_run && !current {
                return Some(Err(
                    "Compute used in variable thermo keyword between runs is not current".into(),
                ));
            }
        }
        Some(self.eval_keyword(key))
    }

    fn eval_keyword(&mut self, key: &str) -> Result<f64, String> {
        let natoms = self.world.atoms.len() as f64;
        let norm = self.thermo_norm() && natoms > 0.0;
        let needs_box = !matches!(
            key,
            "step" | "elapsed" | "elaplong" | "dt" | "time" | "cpu" | "atoms"
        );
        if needs_box && self.world.domain.is_none() {
            return Err(format!(
                "Thermo keyword {key} in variable requires simulation box to be defined"
            ));
        }
        let w = &self.world;
        let d = w.domain.clone();
        let dd = || d.clone().ok_or_else(|| "no box".to_string());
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
                    .ok_or("Could not find thermo_temp")?;
                self.compute_scalar(ci, None)?
            }
            "ke" => {
                let ci = self
                    .find_compute(&self.thermo_temp_id.clone())
                    .ok_or("Could not find thermo_temp")?;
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
                    .ok_or("Could not find thermo_press")?;
                self.compute_scalar(ci, None)?
            }
            "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => {
                let ci = self
                    .find_compute("thermo_press")
                    .ok_or("Could not find thermo_press")?;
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
                return Err(format!(
                    "Thermo keyword {key} is not supported by lmp-rs yet"
                ))
            }
        };
        Ok(v)
    }

    /// Values of the current thermo line.
    pub(crate) fn thermo_values(
        &mut self,
        vars: &mut crate::variables::Variables,
    ) -> Result<Vec<ThermoNumber>, String> {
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
                        .ok_or_else(|| "Could not find thermo compute ID".to_string())?;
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
                    if !self.physics.has_fix(id) {
                        return Err("Could not find thermo fix ID".into());
                    }
                    let mut x = self.fix_value(id, *idx)?;
                    if norm {
                        match self.physics.fix_style(id).and_then(fix_style_extensive) {
                            Some(true) => x /= natoms,
                            Some(false) => {}
                            None => {
                                return Err(format!(
                                    "thermo_modify norm yes with fix {id}: lmp-rs does not know whether its values are extensive"
                                ))
                            }
                        }
                    }
                    ThermoNumber::Float(x)
                }
                ThermoValue::Variable(name) => {
                    if !vars.exists(name) {
                        return Err("Could not find thermo variable name".into());
                    }
                    ThermoNumber::Float(vars.evaluate_equal(name, self)?)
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
        // the imbalance factor
        "balance" => Some(false),
        _ => None,
    }
}

impl Engine {
    /// Length of fix `id`'s global vector (0: none).
    pub(crate) fn fix_vector_len(&self, id: &str) -> usize {
        // the physics side answers None past the end
        (1..=4096)
            .take_while(|&i| self.physics.fix_vector(id, i).is_some())
            .count()
    }

    /// `f_ID` (index 0: the global scalar) or `f_ID[i]` of an existing fix.
    pub(crate) fn fix_value(&self, id: &str, idx: usize) -> Result<f64, String> {
        let v = if idx == 0 {
            self.physics.fix_scalar(id)
        } else {
            self.physics.fix_vector(id, idx)
        };
        v.ok_or_else(|| format!("Fix {id} has no global value {idx}"))
    }
}

/// Reject a user format that the printf engine cannot render for this value type.
fn check_format(w: &crate::command::Word, spec: &str, ty: VType) -> Result<(), Diagnostic> {
    let arg = if ty == VType::Float {
        FmtArg::Float(1.0)
    } else {
        FmtArg::Int(1)
    };
    c_format(spec, &[arg])
        .map(|_| ())
        .map_err(|e| err_at(w, format!("Invalid thermo format '{spec}': {e}")))
}
