//! `thermo`, `thermo_style one|custom`, `thermo_modify`: which values a thermo line holds
//! and how each is printed (the default formats and the joining of columns are the
//! [`Layout`]'s: [`lammps`] for 2021, [`lammps2025`], [`liggghts`]).

pub(crate) mod commands;
pub mod lammps;
pub mod lammps2025;
pub mod liggghts;
mod values;

use std::time::SystemTime;

use crate::diag::Diagnostic;
use crate::engine::version::LogLayout;
use crate::io::printf::{c_format, FmtArg};

/// The log layout of one program version: the thermo header and default float format,
/// and the lines that open and close a run. [`Thermo::layout`] picks one per run; a
/// further version (LAMMPS 2025) is one more implementation in a file of its own.
pub trait Layout: Sync {
    /// The thermo header line.
    fn header(&self, t: &Thermo) -> String;
    /// The default printf format of a column of this type.
    fn default_format(&self, vtype: VType) -> &'static str;
    /// A thermo row from its formatted values: each followed by one space (LAMMPS 2021,
    /// LIGGGHTS).
    fn row(&self, cells: &[String]) -> String {
        let mut line = String::new();
        for c in cells {
            line.push_str(c);
            line.push(' ');
        }
        line
    }
    /// The "Neighbor list info" block's update line.
    fn neighbor_update_line(&self, every: i64, delay: i64, check: bool) -> String {
        let check = if check { "yes" } else { "no" };
        format!("  update every {every} steps, delay {delay} steps, check {check}")
    }
    /// The block's "pair build:" name for a size list lmp-rs calls `build`
    /// (`half/size/bin/newton`).
    fn pair_build(&self, build: &str) -> String {
        build.to_string()
    }
    /// Finish::end's "Performance:" line of an lj run.
    fn performance_line(
        &self,
        tau_day: f64,
        steps_per_s: f64,
        _natoms: usize,
    ) -> Result<String, Diagnostic> {
        let f = |x: f64| c_format("%.3f", &[FmtArg::Float(x)]).map_err(Diagnostic::from);
        Ok(format!(
            "Performance: {} tau/day, {} timesteps/s",
            f(tau_day)?,
            f(steps_per_s)?
        ))
    }
    /// Lines a run init prints before the neighbour-list block (Force::init).
    fn init_lines(&self, _ntypes: usize) -> Vec<String> {
        Vec::new()
    }
    /// Output::setup's lines before the thermo header (the memory estimate).
    fn setup_lines(&self, now: SystemTime, mbytes: f64) -> Result<Vec<String>, Diagnostic>;
    /// Finish::end's "Loop time" line and the lines after it.
    fn loop_lines(
        &self,
        loop_time: f64,
        nsteps: i64,
        natoms: usize,
        now: SystemTime,
    ) -> Result<Vec<String>, Diagnostic>;
    /// Finish::end's atom and neighbour statistics.
    fn summary_lines(&self, s: &RunStats) -> Result<Vec<String>, Diagnostic>;
}

/// What Finish::end reports about a run (one process: ave = max = min).
#[derive(Clone, Copy, Debug)]
pub struct RunStats {
    pub nlocal: f64,
    /// Left out when lmp-rs cannot vouch for the count.
    pub nghost: Option<f64>,
    pub neighs: f64,
    /// FullNghs: the first full list's size (a compute coord/atom exists).
    pub full_neighs: Option<f64>,
    pub builds: u64,
    pub dangerous: u64,
    /// `neigh_modify check yes`.
    pub check: bool,
}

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
    /// `f_ID[i][j]` (both from 1) of a fix's global array.
    FixArray(String, usize, usize),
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
    /// `thermo_modify lost` was given (else LIGGGHTS's default, ignore, applies to a
    /// LIGGGHTS deck: its Thermo sets lostflag = IGNORE).
    pub lost_set: bool,
    pub flush: bool,
    /// Formats and norm fixed at the last run init (LAMMPS `Thermo::init`); a
    /// `run ... pre no` reuses them even if `thermo_modify` changed since.
    pub init_formats: Option<Vec<String>>,
    pub init_norm: Option<bool>,
    /// LIGGGHTS layout (set at run setup for a LIGGGHTS deck): its header, default
    /// float format and run banners ([`liggghts`]); else LAMMPS 2021's ([`lammps`]).
    pub liggghts: bool,
    /// `thermo_style one`, whose run init adds a Volume column while the box can change.
    pub style_one: bool,
    /// The LAMMPS release's log layout (set at each run from `-lammps`).
    pub log_layout: LogLayout,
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
            lost_set: false,
            flush: false,
            init_formats: None,
            init_norm: None,
            liggghts: false,
            style_one: false,
            log_layout: LogLayout::Lammps2021,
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
        self.layout().header(self)
    }

    /// The log layout this thermo prints in.
    pub fn layout(&self) -> &'static dyn Layout {
        if self.liggghts {
            return &liggghts::Liggghts380;
        }
        layout_of(self.log_layout)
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
        let vtype = self.fields.get(i).map(|f| f.vtype).unwrap_or(VType::Float);
        let user = match vtype {
            VType::Float => self.format_float.clone(),
            VType::Int | VType::BigInt => self.format_int.clone(),
        };
        user.or(line_word)
            .unwrap_or_else(|| self.layout().default_format(vtype).into())
    }
}

/// The layout of a LAMMPS release's log.
pub fn layout_of(log: LogLayout) -> &'static dyn Layout {
    match log {
        LogLayout::Lammps2021 => &lammps::Lammps2021,
        LogLayout::Lammps2025 => &lammps2025::Lammps2025,
    }
}

/// A value ready for formatting.
#[derive(Clone, Copy, Debug)]
pub enum ThermoNumber {
    Float(f64),
    Int(i64),
}

/// Format one thermo row as the layout joins its columns.
pub fn format_row(thermo: &Thermo, values: &[ThermoNumber]) -> Result<String, Diagnostic> {
    let mut cells = Vec::with_capacity(values.len());
    for (i, v) in values.iter().enumerate() {
        let spec = thermo.format_of(i);
        let arg = match v {
            ThermoNumber::Float(x) => FmtArg::Float(*x),
            ThermoNumber::Int(n) => FmtArg::Int(*n),
        };
        cells.push(c_format(&spec, &[arg]).map_err(Diagnostic::from)?);
    }
    Ok(thermo.layout().row(&cells))
}
