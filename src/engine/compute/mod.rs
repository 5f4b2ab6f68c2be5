//! `compute` styles on the setup/output side: temp, ke, erotate/sphere, pressure, pe,
//! stress/atom, contact/atom, property/atom, reduce and pair/local. They are evaluated on demand at
//! output time, in LAMMPS's summation order (serial, local atom order).

use super::args::{err_at, illegal, split_reference};
use super::atomfield::AtomField;
use super::Engine;
use crate::command::{Command, Word};
use crate::diag::Diagnostic;
use crate::registry::{Kind, Support};
use crate::variables::Variables;

/// `compute erotate/sphere` and `temp/sphere` inertia prefactor: always 0.4.
const INERTIA: f64 = 0.4;
/// LAMMPS's "huge" initial value for reduce min/max.
const BIG: f64 = 1.0e20;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReduceMode {
    Sum,
    SumSq,
    Min,
    Max,
    Ave,
    AveSq,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ReduceInput {
    Atom(AtomField),
    /// Per-atom compute; column 0 = its per-atom vector, else 1-based array column.
    Compute(String, usize),
    /// Atom-style variable.
    Variable(String),
    /// Local compute (pair/local); column 0 = its local vector, else 1-based column.
    /// Its rows are reduced whatever the group (LAMMPS's LOCAL flavor).
    Local(String, usize),
}

/// One value of `compute pair/local` (compute_pair_local.cpp keywords).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairValue {
    Dist,
    Eng,
    Force,
    /// `fx fy fz`: component 0..2.
    F(usize),
    /// `pN`: 0-based index into the pair's single() extra values.
    P(usize),
}

/// Extra values pair granular's single() provides (LAMMPS `single_extra`).
const PAIR_GRANULAR_EXTRA: usize = 12;

#[derive(Clone, Debug, PartialEq)]
pub enum ComputeStyle {
    Temp,
    /// `temp/sphere [dof all|rotate]`: translational + rotational (inertia 0.4).
    TempSphere {
        rotate_only: bool,
    },
    Ke,
    ERotateSphere,
    /// Always 0: pair styles lmp-rs implements (granular) tally no energy.
    Pe,
    Pressure {
        temp: Option<String>,
        ke: bool,
        virial: bool,
    },
    StressAtom {
        temp: Option<String>,
        ke: bool,
        virial: bool,
    },
    ContactAtom,
    PropertyAtom(Vec<AtomField>),
    Reduce {
        mode: ReduceMode,
        inputs: Vec<ReduceInput>,
    },
    /// `pair/local values... [cutoff type|radius]`: one row per neighbour pair.
    PairLocal {
        values: Vec<PairValue>,
        cutoff_radius: bool,
    },
}

#[derive(Clone, Debug)]
pub struct Compute {
    pub id: String,
    pub group: String,
    pub style: ComputeStyle,
    /// Step of the last evaluation (LAMMPS `invoked_*`), for "not current" checks.
    pub invoked: Option<i64>,
    /// Values computed at a step, reused while the step is unchanged (LAMMPS returns a
    /// compute's stored result when it was already invoked on this step).
    pub cache: ComputeCache,
    /// `compute_modify extra/dof` (None: the dimension) and `dynamic/dof`.
    pub extra_dof: Option<f64>,
    pub dynamic_dof: bool,
    /// Temperature computes: dof counted at the last run init.
    pub dof_at_init: Option<f64>,
    /// Distinguishes a compute from an earlier one with the same ID (neighbour
    /// requests are per compute object in LAMMPS).
    pub serial: u64,
}

#[derive(Clone, Debug, Default)]
pub struct ComputeCache {
    pub scalar: Option<(i64, f64)>,
    pub vector: Option<(i64, Vec<f64>)>,
    /// (step, column, values).
    pub peratom: Vec<(i64, usize, Vec<f64>)>,
    /// (step, rows) of a local compute.
    pub local: Option<(i64, std::rc::Rc<Vec<Vec<f64>>>)>,
}

impl Compute {
    pub fn has_scalar(&self) -> bool {
        match &self.style {
            ComputeStyle::Temp
            | ComputeStyle::TempSphere { .. }
            | ComputeStyle::Ke
            | ComputeStyle::ERotateSphere
            | ComputeStyle::Pe
            | ComputeStyle::Pressure { .. } => true,
            ComputeStyle::Reduce { inputs, .. } => inputs.len() == 1,
            _ => false,
        }
    }

    /// Length of the global vector (0 = none).
    pub fn vector_len(&self) -> usize {
        match &self.style {
            ComputeStyle::Temp
            | ComputeStyle::TempSphere { .. }
            | ComputeStyle::Pressure { .. } => 6,
            ComputeStyle::Reduce { inputs, .. } if inputs.len() > 1 => inputs.len(),
            _ => 0,
        }
    }

    /// `Some(0)` per-atom vector, `Some(n)` per-atom array with n columns, `None` none.
    pub fn peratom_cols(&self) -> Option<usize> {
        match &self.style {
            ComputeStyle::StressAtom { .. } => Some(6),
            ComputeStyle::ContactAtom => Some(0),
            ComputeStyle::PropertyAtom(f) if f.len() == 1 => Some(0),
            ComputeStyle::PropertyAtom(f) => Some(f.len()),
            _ => None,
        }
    }

    /// `Some(0)` local vector, `Some(n)` local array with n columns, `None` no local data.
    pub fn local_cols(&self) -> Option<usize> {
        match &self.style {
            ComputeStyle::PairLocal { values, .. } if values.len() == 1 => Some(0),
            ComputeStyle::PairLocal { values, .. } => Some(values.len()),
            _ => None,
        }
    }

    /// Whether thermo `norm yes` divides the scalar by N.
    pub fn extensive_scalar(&self) -> bool {
        match &self.style {
            ComputeStyle::Ke | ComputeStyle::ERotateSphere | ComputeStyle::Pe => true,
            ComputeStyle::Reduce { mode, .. } => {
                matches!(mode, ReduceMode::Sum | ReduceMode::SumSq)
            }
            _ => false,
        }
    }

    pub fn extensive_vector(&self) -> bool {
        match &self.style {
            ComputeStyle::Temp | ComputeStyle::TempSphere { .. } => true,
            ComputeStyle::Reduce { mode, .. } => {
                matches!(mode, ReduceMode::Sum | ReduceMode::SumSq)
            }
            _ => false,
        }
    }

    /// A temperature compute (usable as temp-ID by pressure and thermo_modify temp).
    pub fn is_temperature(&self) -> bool {
        matches!(
            self.style,
            ComputeStyle::Temp | ComputeStyle::TempSphere { .. }
        )
    }

    /// Needs the global virial on the steps it is evaluated.
    pub fn needs_virial_global(&self) -> bool {
        matches!(self.style, ComputeStyle::Pressure { virial: true, .. })
    }

    /// Needs the per-atom virial on the steps it is evaluated.
    pub fn needs_virial_atom(&self) -> bool {
        matches!(self.style, ComputeStyle::StressAtom { virial: true, .. })
    }
}

impl Engine {
    pub(crate) fn find_compute(&self, id: &str) -> Option<usize> {
        self.computes.iter().position(|c| c.id == id)
    }

    /// `compute ID group style args...`
    pub(crate) fn cmd_compute(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let id_w = cmd.arg(0, "compute ID")?;
        let group_w = cmd.arg(1, "group ID")?;
        let style_w = cmd.arg(2, "compute style")?;
        if !id_w
            .text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(err_at(
                id_w,
                "Compute ID must be alphanumeric or underscore characters",
            ));
        }
        if self.world.group_bit(&group_w.text).is_none() {
            return Err(err_at(group_w, "Could not find compute group ID"));
        }
        if self.find_compute(&id_w.text).is_some() {
            return Err(err_at(id_w, format!("Reuse of compute ID '{}'", id_w.text)));
        }
        let args = &cmd.args[3..];
        let all_group = group_w.text == "all";
        let style = match style_w.text.as_str() {
            "temp" | "ke" | "erotate/sphere" | "pe" | "contact/atom" => {
                if let Some(extra) = args.first() {
                    if style_w.text != "pe" {
                        return Err(illegal(cmd, extra, "this compute style takes no arguments"));
                    }
                    return Err(err_at(
                        extra,
                        "compute pe keywords are not supported by lmp-rs yet",
                    ));
                }
                match style_w.text.as_str() {
                    "temp" => ComputeStyle::Temp,
                    "ke" => ComputeStyle::Ke,
                    "erotate/sphere" => {
                        self.require_sphere(
                            style_w,
                            "Compute erotate/sphere requires atom style sphere",
                        )?;
                        ComputeStyle::ERotateSphere
                    }
                    "pe" => {
                        if !all_group {
                            return Err(err_at(group_w, "Compute pe must use group all"));
                        }
                        ComputeStyle::Pe
                    }
                    _ => {
                        self.require_sphere(
                            style_w,
                            "Compute contact/atom requires atom style sphere",
                        )?;
                        ComputeStyle::ContactAtom
                    }
                }
            }
            "pressure" => {
                if !all_group {
                    return Err(err_at(group_w, "Compute pressure must use group all"));
                }
                let t = args.first().ok_or_else(|| {
                    illegal(cmd, style_w, "missing temperature compute ID (or NULL)")
                })?;
                let temp =
                    self.temp_reference(t, "Could not find compute pressure temperature ID")?;
                let (mut ke, mut virial) = (true, true);
                if args.len() > 1 {
                    ke = false;
                    virial = false;
                    for w in &args[1..] {
                        match w.text.as_str() {
                            "ke" => ke = true,
                            "virial" | "pair" => virial = true,
                            "bond" | "angle" | "dihedral" | "improper" | "kspace" | "fix" => {}
                            "pair/hybrid" => {
                                return Err(err_at(
                                    w,
                                    "compute pressure pair/hybrid is not supported by lmp-rs yet",
                                ))
                            }
                            _ => {
                                return Err(illegal(
                                    cmd,
                                    w,
                                    &format!("unknown keyword '{}'", w.text),
                                ))
                            }
                        }
                    }
                }
                if ke && temp.is_none() {
                    return Err(err_at(
                        &args[0],
                        "Compute pressure requires temperature ID to include kinetic energy",
                    ));
                }
                ComputeStyle::Pressure { temp, ke, virial }
            }
            "stress/atom" => {
                let t = args.first().ok_or_else(|| {
                    illegal(cmd, style_w, "missing temperature compute ID (or NULL)")
                })?;
                let temp =
                    self.temp_reference(t, "Could not find compute stress/atom temperature ID")?;
                let (mut ke, mut virial) = (true, true);
                if args.len() > 1 {
                    ke = false;
                    virial = false;
                    for w in &args[1..] {
                        match w.text.as_str() {
                            "ke" => ke = true,
                            "pair" | "virial" => virial = true,
                            "bond" | "angle" | "dihedral" | "improper" | "kspace" | "fix" => {}
                            _ => {
                                return Err(illegal(
                                    cmd,
                                    w,
                                    &format!("unknown keyword '{}'", w.text),
                                ))
                            }
                        }
                    }
                }
                ComputeStyle::StressAtom { temp, ke, virial }
            }
            "property/atom" => {
                if args.is_empty() {
                    return Err(illegal(cmd, style_w, "missing attribute names"));
                }
                let mut fields = Vec::new();
                for w in args {
                    match AtomField::parse(&w.text) {
                        Some(f) => fields.push(f),
                        None => {
                            return Err(err_at(
                                w,
                                format!(
                                "Compute property/atom attribute '{}' is not supported by lmp-rs",
                                w.text
                            ),
                            ))
                        }
                    }
                }
                ComputeStyle::PropertyAtom(fields)
            }
            "reduce" => self.parse_reduce(cmd, args, style_w)?,
            "pair/local" => parse_pair_local(cmd, args, style_w)?,
            "temp/sphere" => {
                self.require_sphere(style_w, "Compute temp/sphere requires atom style sphere")?;
                let mut rotate_only = false;
                let mut k = 0;
                while k < args.len() {
                    let kw = &args[k];
                    let v = cmd.arg(3 + k + 1, "keyword value")?;
                    match kw.text.as_str() {
                        "dof" => {
                            rotate_only = match v.text.as_str() {
                                "all" => false,
                                "rotate" => true,
                                _ => return Err(illegal(cmd, v, "dof must be all or rotate")),
                            }
                        }
                        "bias" => {
                            return Err(err_at(
                                kw,
                                "compute temp/sphere bias is not supported by lmp-rs yet",
                            ))
                        }
                        _ => {
                            return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text)))
                        }
                    }
                    k += 2;
                }
                ComputeStyle::TempSphere { rotate_only }
            }
            other
                if other.contains('/')
                    || crate::registry::find(Kind::Compute, other)
                        .is_some_and(|e| e.support == Support::No) =>
            {
                return Err(err_at(
                    style_w,
                    format!("Compute style {other} is not supported by lmp-rs yet"),
                ))
            }
            other => {
                let mut d = err_at(style_w, format!("Unrecognized compute style '{other}'"));
                let supported = crate::registry::entries()
                    .into_iter()
                    .filter(|e| e.kind == Kind::Compute && e.support != Support::No)
                    .map(|e| e.name);
                if let Some(s) = crate::diag::suggest(other, supported) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
                return Err(d);
            }
        };
        self.compute_serial += 1;
        self.computes.push(Compute {
            serial: self.compute_serial,
            id: id_w.text.clone(),
            group: group_w.text.clone(),
            style,
            invoked: None,
            cache: ComputeCache::default(),
            extra_dof: None,
            dynamic_dof: false,
            dof_at_init: None,
        });
        Ok(())
    }

    fn temp_reference(&self, w: &Word, missing: &str) -> Result<Option<String>, Diagnostic> {
        if w.text == "NULL" {
            return Ok(None);
        }
        let idx = self
            .find_compute(&w.text)
            .ok_or_else(|| err_at(w, missing))?;
        if !self.computes[idx].is_temperature() {
            return Err(err_at(
                w,
                "Compute temperature ID does not compute temperature",
            ));
        }
        Ok(Some(w.text.clone()))
    }

    fn parse_reduce(
        &self,
        cmd: &Command,
        args: &[Word],
        style_w: &Word,
    ) -> Result<ComputeStyle, Diagnostic> {
        let mode_w = args
            .first()
            .ok_or_else(|| illegal(cmd, style_w, "missing reduce mode"))?;
        let mode = match mode_w.text.as_str() {
            "sum" => ReduceMode::Sum,
            "sumsq" => ReduceMode::SumSq,
            "min" => ReduceMode::Min,
            "max" => ReduceMode::Max,
            "ave" => ReduceMode::Ave,
            "avesq" => ReduceMode::AveSq,
            _ => {
                return Err(illegal(
                    cmd,
                    mode_w,
                    "mode must be sum, sumsq, min, max, ave or avesq",
                ))
            }
        };
        let mut inputs = Vec::new();
        let expanded = self.expand_wildcards(&args[1..], false)?;
        for w in &expanded {
            if w.text == "replace" {
                return Err(err_at(
                    w,
                    "compute reduce replace is not supported by lmp-rs yet",
                ));
            }
            if let Some(f) = AtomField::parse(&w.text) {
                let ok = matches!(f, AtomField::X(_) | AtomField::V(_) | AtomField::F(_));
                if !ok {
                    return Err(illegal(
                        cmd,
                        w,
                        &format!("'{}' is not a reduce input", w.text),
                    ));
                }
                inputs.push(ReduceInput::Atom(f));
                continue;
            }
            match split_reference(&w.text) {
                Some(('c', id, idx)) => {
                    let idx = idx.map_err(|_| illegal(cmd, w, "bad index"))?;
                    let ci = self
                        .find_compute(id)
                        .ok_or_else(|| err_at(w, "Compute ID for compute reduce does not exist"))?;
                    let c = &self.computes[ci];
                    if let (None, Some(n)) = (c.peratom_cols(), c.local_cols()) {
                        let msg = match idx {
                            0 if n > 0 => {
                                Some("Compute reduce compute does not calculate a local vector")
                            }
                            i if i > 0 && n == 0 => {
                                Some("Compute reduce compute does not calculate a local array")
                            }
                            i if i > n => {
                                Some("Compute reduce compute array is accessed out-of-range")
                            }
                            _ => None,
                        };
                        if let Some(m) = msg {
                            return Err(err_at(w, m));
                        }
                        inputs.push(ReduceInput::Local(id.to_string(), idx));
                        continue;
                    }
                    match (c.peratom_cols(), idx) {
                        (Some(0), 0) => {}
                        (Some(n), i) if n > 0 && i > 0 && i <= n => {}
                        (Some(n), 0) if n > 0 => {
                            return Err(err_at(
                                w,
                                "Compute reduce compute does not calculate a per-atom vector",
                            ))
                        }
                        (Some(0), _) => {
                            return Err(err_at(
                                w,
                                "Compute reduce compute does not calculate a per-atom array",
                            ))
                        }
                        (Some(_), _) => {
                            return Err(err_at(
                                w,
                                "Compute reduce compute array is accessed out-of-range",
                            ))
                        }
                        (None, _) => {
                            return Err(err_at(
                                w,
                                "Compute reduce compute calculates global values",
                            ))
                        }
                    }
                    inputs.push(ReduceInput::Compute(id.to_string(), idx));
                }
                Some(('f', _, _)) => {
                    return Err(err_at(
                        w,
                        "compute reduce of fix values is not supported by lmp-rs yet",
                    ))
                }
                Some(('v', name, Ok(0))) => inputs.push(ReduceInput::Variable(name.to_string())),
                _ => {
                    return Err(illegal(
                        cmd,
                        w,
                        &format!("unknown reduce input '{}'", w.text),
                    ))
                }
            }
        }
        if inputs.is_empty() {
            return Err(illegal(cmd, mode_w, "no values to reduce"));
        }
        Ok(ComputeStyle::Reduce { mode, inputs })
    }

    /// LAMMPS `utils::expand_args`: `c_ID[*]`, `c_ID[2*]`, `c_ID[*3]`, `c_ID[2*4]` (and
    /// `f_ID[*]` of a fix's global vector, in thermo) become one word per index. `global` (thermo) expands a global vector first; otherwise,
    /// and as a fallback, a per-atom array's columns. Other words pass through.
    pub(crate) fn expand_wildcards(
        &self,
        words: &[Word],
        global: bool,
    ) -> Result<Vec<Word>, Diagnostic> {
        let mut out = Vec::with_capacity(words.len());
        for w in words {
            let t = w.text.as_str();
            let expanded = (|| {
                let (kind, rest) = match t.get(..2)? {
                    "c_" => ('c', &t[2..]),
                    "f_" => ('f', &t[2..]),
                    _ => return None,
                };
                let open = rest.find('[')?;
                let close = rest[open..].find(']')? + open;
                let wc = &rest[open + 1..close];
                if !wc.contains('*') || !wc.chars().all(|c| c.is_ascii_digit() || c == '*') {
                    return None;
                }
                let id = &rest[..open];
                let tail = &rest[close + 1..];
                if kind == 'f' {
                    // a fix's global vector (thermo); lmp-rs fixes have no per-atom arrays
                    let n = self.fix_vector_len(id);
                    return (global && n > 0)
                        .then(|| (kind, id.to_string(), wc.to_string(), tail.to_string(), n));
                }
                let c = &self.computes[self.find_compute(id)?];
                let nmax = if global && c.vector_len() > 0 {
                    c.vector_len()
                } else {
                    match (c.peratom_cols(), c.local_cols()) {
                        (Some(n), _) | (None, Some(n)) if n > 0 => n,
                        _ => return None,
                    }
                };
                Some((kind, id.to_string(), wc.to_string(), tail.to_string(), nmax))
            })();
            match expanded {
                None => out.push(w.clone()),
                Some((kind, id, wc, tail, nmax)) => {
                    let range = Word {
                        text: wc,
                        ..w.clone()
                    };
                    let (lo, hi) = super::args::bounds(&range, 1, nmax as i64)?;
                    for k in lo..=hi {
                        out.push(Word {
                            text: format!("{kind}_{id}[{k}]{tail}"),
                            ..w.clone()
                        });
                    }
                }
            }
        }
        Ok(out)
    }

    /// `uncompute ID`.
    pub(crate) fn cmd_uncompute(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "compute ID")?;
        let idx = self
            .find_compute(&id.text)
            .ok_or_else(|| err_at(id, format!("Could not find uncompute ID '{}'", id.text)))?;
        self.computes.remove(idx);
        Ok(())
    }

    fn group_bit_of(&self, group: &str) -> Result<u32, String> {
        self.world
            .group_bit(group)
            .ok_or_else(|| format!("Group '{group}' used by a compute no longer exists"))
    }

    fn compute_by_id(&self, id: &str) -> Result<usize, String> {
        self.find_compute(id)
            .ok_or_else(|| format!("Could not find compute ID '{id}'"))
    }

    /// Degrees of freedom of temperature compute `ci`: dimension·N − extra (default
    /// the dimension). Without `dynamic/dof` it is the count fixed at the last run init.
    pub(crate) fn temp_dof(&self, ci: usize) -> f64 {
        let Some(c) = self.computes.get(ci) else {
            return 0.0;
        };
        if !c.dynamic_dof {
            if let Some(d) = c.dof_at_init {
                return d;
            }
        }
        self.current_dof(c)
    }

    fn current_dof(&self, c: &Compute) -> f64 {
        let bit = self.world.group_bit(&c.group).unwrap_or(0);
        let n = self
            .world
            .atoms
            .mask
            .iter()
            .filter(|&&m| m & bit != 0)
            .count() as f64;
        let dim = self.world.dimension as f64;
        if let ComputeStyle::TempSphere { rotate_only } = c.style {
            // 6/3 dof per finite/point particle in 3-d, 3/2 in 2-d (rotate: 3/0, 1/0);
            // dof rotate has no default extra dof
            let a = &self.world.atoms;
            let mut count = 0i64;
            for i in 0..a.len() {
                if a.mask[i] & bit == 0 {
                    continue;
                }
                let point = a.radius[i] == 0.0;
                count += match (self.world.dimension == 3, point, rotate_only) {
                    (true, true, false) => 3,
                    (true, false, false) => 6,
                    (true, false, true) => 3,
                    (false, true, false) => 2,
                    (false, false, false) => 3,
                    (false, false, true) => 1,
                    (_, true, true) => 0,
                };
            }
            let extra = c.extra_dof.unwrap_or(if rotate_only { 0.0 } else { dim });
            return count as f64 - extra;
        }
        dim * n - c.extra_dof.unwrap_or(dim)
    }

    /// Run init: temperature computes fix their degrees of freedom (ComputeTemp::setup).
    pub(crate) fn init_computes(&mut self) {
        let dofs: Vec<Option<f64>> = self
            .computes
            .iter()
            .map(|c| c.is_temperature().then(|| self.current_dof(c)))
            .collect();
        for (c, d) in self.computes.iter_mut().zip(dofs) {
            c.dof_at_init = d;
        }
    }

    /// `compute_modify ID extra/dof N | dynamic/dof yes|no`.
    pub(crate) fn cmd_compute_modify(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "compute ID")?;
        let ci = self
            .find_compute(&id.text)
            .ok_or_else(|| err_at(id, "Could not find compute_modify ID"))?;
        if cmd.args.len() < 2 {
            return Err(illegal(cmd, id, "no keywords"));
        }
        let mut i = 1;
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            let v = cmd.arg(i + 1, "keyword value")?;
            match kw.text.as_str() {
                "extra" | "extra/dof" => {
                    self.computes[ci].extra_dof = Some(super::args::parse_f64(v)?)
                }
                "dynamic" | "dynamic/dof" => {
                    self.computes[ci].dynamic_dof = super::args::parse_yes_no(cmd, v)?
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
            i += 2;
        }
        Ok(())
    }

    /// Start of an output pass (a thermo line, a dump snapshot): LAMMPS recomputes every
    /// compute the pass uses, even if it was invoked earlier on the same step.
    pub(crate) fn clear_compute_caches(&mut self) {
        for c in &mut self.computes {
            c.cache = ComputeCache::default();
        }
    }

    /// Global scalar of compute `idx` (cached per step).
    pub(crate) fn compute_scalar(
        &mut self,
        idx: usize,
        vars: Option<&mut Variables>,
    ) -> Result<f64, String> {
        let step = self.world.ntimestep;
        if let Some((s, v)) = self.computes.get(idx).and_then(|c| c.cache.scalar) {
            if s == step {
                return Ok(v);
            }
        }
        let v = self.compute_scalar_raw(idx, vars)?;
        if let Some(c) = self.computes.get_mut(idx) {
            c.cache.scalar = Some((step, v));
        }
        Ok(v)
    }

    /// Global vector element `i` (1-based) of compute `idx`; the whole vector is
    /// computed at once and cached per step.
    pub(crate) fn compute_vector(
        &mut self,
        idx: usize,
        i: usize,
        mut vars: Option<&mut Variables>,
    ) -> Result<f64, String> {
        let step = self.world.ntimestep;
        let n = self.computes.get(idx).map(|c| c.vector_len()).unwrap_or(0);
        let cached = self.computes.get(idx).and_then(|c| c.cache.vector.clone());
        let values = match cached {
            Some((s, v)) if s == step => v,
            _ => {
                let mut v = Vec::with_capacity(n);
                for k in 1..=n {
                    v.push(self.compute_vector_raw(idx, k, vars.as_deref_mut())?);
                }
                if let Some(c) = self.computes.get_mut(idx) {
                    c.cache.vector = Some((step, v.clone()));
                }
                v
            }
        };
        if n == 0 {
            return self.compute_vector_raw(idx, i, vars);
        }
        values.get(i.wrapping_sub(1)).copied().ok_or_else(|| {
            format!(
                "Compute {} vector is accessed out-of-range",
                self.computes[idx].id
            )
        })
    }

    /// Per-atom column `col` (0 = vector) of compute `idx`, cached per step.
    pub(crate) fn compute_peratom(
        &mut self,
        idx: usize,
        col: usize,
        vars: Option<&mut Variables>,
    ) -> Result<Vec<f64>, String> {
        let step = self.world.ntimestep;
        if let Some(c) = self.computes.get(idx) {
            if let Some((_, _, v)) = c
                .cache
                .peratom
                .iter()
                .find(|(s, k, _)| *s == step && *k == col)
            {
                return Ok(v.clone());
            }
        }
        let v = self.compute_peratom_raw(idx, col, vars)?;
        if let Some(c) = self.computes.get_mut(idx) {
            c.cache.peratom.retain(|(s, _, _)| *s == step);
            c.cache.peratom.push((step, col, v.clone()));
        }
        Ok(v)
    }

    /// Global scalar of compute `idx`.
    fn compute_scalar_raw(
        &mut self,
        idx: usize,
        vars: Option<&mut Variables>,
    ) -> Result<f64, String> {
        let c = self.computes.get(idx).ok_or("invalid compute")?.clone();
        let bit = self.group_bit_of(&c.group)?;
        let w = &self.world;
        let a = &w.atoms;
        let value = match &c.style {
            ComputeStyle::Temp => {
                let mut t = 0.0;
                for i in 0..a.len() {
                    if a.mask[i] & bit != 0 {
                        let v = a.v[i];
                        t += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * a.rmass[i];
                    }
                }
                let dof = self.temp_dof(idx);
                let tfactor = if dof > 0.0 {
                    w.units.mvv2e / (dof * w.units.boltz)
                } else {
                    0.0
                };
                t * tfactor
            }
            ComputeStyle::TempSphere { rotate_only } => {
                let mut t = 0.0;
                for i in 0..a.len() {
                    if a.mask[i] & bit != 0 {
                        let (v, o, m, r) = (a.v[i], a.omega[i], a.rmass[i], a.radius[i]);
                        if !rotate_only {
                            t += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * m;
                        }
                        t += (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) * INERTIA * m * r * r;
                    }
                }
                let dof = self.temp_dof(idx);
                let tfactor = if dof > 0.0 {
                    w.units.mvv2e / (dof * w.units.boltz)
                } else {
                    0.0
                };
                t * tfactor
            }
            ComputeStyle::Ke => {
                let mut ke = 0.0;
                for i in 0..a.len() {
                    if a.mask[i] & bit != 0 {
                        let v = a.v[i];
                        ke += a.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                    }
                }
                ke * (0.5 * w.units.mvv2e)
            }
            ComputeStyle::ERotateSphere => {
                let mut e = 0.0;
                for i in 0..a.len() {
                    if a.mask[i] & bit != 0 {
                        let o = a.omega[i];
                        e += (o[0] * o[0] + o[1] * o[1] + o[2] * o[2])
                            * a.radius[i]
                            * a.radius[i]
                            * a.rmass[i];
                    }
                }
                e * (0.5 * w.units.mvv2e * INERTIA)
            }
            ComputeStyle::Pe => 0.0,
            ComputeStyle::Pressure { temp, ke, virial } => {
                let vir = self.global_virial_checked(*virial)?;
                let dofkt = match (ke, temp) {
                    (true, Some(t)) => {
                        let ti = self.compute_by_id(t)?;
                        let dof = self.temp_dof(ti);
                        let tval = self.compute_scalar(ti, None)?;
                        Some(dof * self.world.units.boltz * tval)
                    }
                    _ => None,
                };
                let w = &self.world;
                let dimension = w.dimension;
                let d = w
                    .domain
                    .as_ref()
                    .ok_or("Compute pressure before simulation box is defined")?;
                let nktv2p = w.units.nktv2p;
                if dimension == 3 {
                    let inv_volume = 1.0 / (d.len(0) * d.len(1) * d.len(2));
                    match dofkt {
                        Some(k) => (k + vir[0] + vir[1] + vir[2]) / 3.0 * inv_volume * nktv2p,
                        None => (vir[0] + vir[1] + vir[2]) / 3.0 * inv_volume * nktv2p,
                    }
                } else {
                    let inv_volume = 1.0 / (d.len(0) * d.len(1));
                    match dofkt {
                        Some(k) => (k + vir[0] + vir[1]) / 2.0 * inv_volume * nktv2p,
                        None => (vir[0] + vir[1]) / 2.0 * inv_volume * nktv2p,
                    }
                }
            }
            ComputeStyle::Reduce { mode, inputs } if inputs.len() == 1 => {
                let (mode, input) = (*mode, inputs[0].clone());
                self.reduce_one(mode, &input, bit, vars)?
            }
            _ => return Err(format!("Compute {} does not compute a scalar", c.id)),
        };
        if let Some(cm) = self.computes.get_mut(idx) {
            cm.invoked = Some(self.world.ntimestep);
        }
        Ok(value)
    }

    /// Global vector element `i` (1-based) of compute `idx`.
    fn compute_vector_raw(
        &mut self,
        idx: usize,
        i: usize,
        vars: Option<&mut Variables>,
    ) -> Result<f64, String> {
        let c = self.computes.get(idx).ok_or("invalid compute")?.clone();
        let n = c.vector_len();
        if n == 0 {
            return Err(format!("Compute {} does not compute a vector", c.id));
        }
        if i == 0 || i > n {
            return Err(format!("Compute {} vector is accessed out-of-range", c.id));
        }
        let bit = self.group_bit_of(&c.group)?;
        let value = match &c.style {
            ComputeStyle::Temp => self.temp_tensor(bit)[i - 1],
            ComputeStyle::TempSphere { rotate_only } => {
                self.temp_sphere_tensor(bit, *rotate_only)[i - 1]
            }
            ComputeStyle::Pressure { temp, ke, virial } => {
                let vir = self.global_virial_checked(*virial)?;
                let ke_tensor = match (ke, temp) {
                    (true, Some(t)) => {
                        let ti = self.compute_by_id(t)?;
                        let mut tt = [0.0; 6];
                        for (k, slot) in tt.iter_mut().enumerate() {
                            *slot = self.compute_vector(ti, k + 1, None)?;
                        }
                        Some(tt)
                    }
                    _ => None,
                };
                let w = &self.world;
                let d = w
                    .domain
                    .as_ref()
                    .ok_or("Compute pressure before simulation box is defined")?;
                let nktv2p = w.units.nktv2p;
                let mut out = [0.0; 6];
                if w.dimension == 3 {
                    let inv_volume = 1.0 / (d.len(0) * d.len(1) * d.len(2));
                    for k in 0..6 {
                        out[k] = match ke_tensor {
                            Some(t) => (t[k] + vir[k]) * inv_volume * nktv2p,
                            None => vir[k] * inv_volume * nktv2p,
                        };
                    }
                } else {
                    let inv_volume = 1.0 / (d.len(0) * d.len(1));
                    for k in [0, 1, 3] {
                        out[k] = match ke_tensor {
                            Some(t) => (t[k] + vir[k]) * inv_volume * nktv2p,
                            None => vir[k] * inv_volume * nktv2p,
                        };
                    }
                }
                out[i - 1]
            }
            ComputeStyle::Reduce { mode, inputs } => {
                let (mode, input) = (*mode, inputs[i - 1].clone());
                self.reduce_one(mode, &input, bit, vars)?
            }
            _ => return Err(format!("Compute {} does not compute a vector", c.id)),
        };
        if let Some(cm) = self.computes.get_mut(idx) {
            cm.invoked = Some(self.world.ntimestep);
        }
        Ok(value)
    }

    /// Σ m v_a v_b over the group, LAMMPS order xx yy zz xy xz yz.
    fn temp_tensor(&self, bit: u32) -> [f64; 6] {
        let a = &self.world.atoms;
        let mut t = [0.0; 6];
        for i in 0..a.len() {
            if a.mask[i] & bit != 0 {
                let m = a.rmass[i];
                let v = a.v[i];
                t[0] += m * v[0] * v[0];
                t[1] += m * v[1] * v[1];
                t[2] += m * v[2] * v[2];
                t[3] += m * v[0] * v[1];
                t[4] += m * v[0] * v[2];
                t[5] += m * v[1] * v[2];
            }
        }
        let mvv2e = self.world.units.mvv2e;
        t.map(|x| x * mvv2e)
    }

    /// temp/sphere's tensor: Σ m v_a v_b (unless rotate) + Σ 0.4 m r² ω_a ω_b.
    fn temp_sphere_tensor(&self, bit: u32, rotate_only: bool) -> [f64; 6] {
        let a = &self.world.atoms;
        let mut t = [0.0; 6];
        for i in 0..a.len() {
            if a.mask[i] & bit == 0 {
                continue;
            }
            let (v, o) = (a.v[i], a.omega[i]);
            if !rotate_only {
                let m = a.rmass[i];
                t[0] += m * v[0] * v[0];
                t[1] += m * v[1] * v[1];
                t[2] += m * v[2] * v[2];
                t[3] += m * v[0] * v[1];
                t[4] += m * v[0] * v[2];
                t[5] += m * v[1] * v[2];
            }
            let inertia = INERTIA * a.rmass[i] * a.radius[i] * a.radius[i];
            t[0] += inertia * o[0] * o[0];
            t[1] += inertia * o[1] * o[1];
            t[2] += inertia * o[2] * o[2];
            t[3] += inertia * o[0] * o[1];
            t[4] += inertia * o[0] * o[2];
            t[5] += inertia * o[1] * o[2];
        }
        let mvv2e = self.world.units.mvv2e;
        t.map(|x| x * mvv2e)
    }

    fn global_virial_checked(&self, wanted: bool) -> Result<[f64; 6], String> {
        if !wanted {
            return Ok([0.0; 6]);
        }
        // check mode keeps the values of the last setup (it integrates nothing)
        if self.dry_run {
            return Ok(self.physics.virial_global());
        }
        if self.virial_global_step != Some(self.world.ntimestep) {
            return Err("Virial was not tallied on needed timestep".into());
        }
        Ok(self.physics.virial_global())
    }

    /// Per-atom values of compute `idx`: column 0 = its per-atom vector, else the
    /// 1-based array column.
    pub(crate) fn compute_peratom_raw(
        &mut self,
        idx: usize,
        col: usize,
        vars: Option<&mut Variables>,
    ) -> Result<Vec<f64>, String> {
        let _ = vars;
        let c = self.computes.get(idx).ok_or("invalid compute")?.clone();
        let cols = c
            .peratom_cols()
            .ok_or_else(|| format!("Compute {} does not compute per-atom values", c.id))?;
        if (cols == 0 && col != 0) || (cols > 0 && (col == 0 || col > cols)) {
            return Err(format!(
                "Compute {} per-atom values are accessed out-of-range",
                c.id
            ));
        }
        let bit = self.group_bit_of(&c.group)?;
        let n = self.world.atoms.len();
        let out = match &c.style {
            ComputeStyle::ContactAtom => {
                let mut v = self.physics.contact_counts(&self.world, bit);
                v.resize(n, 0.0);
                v
            }
            ComputeStyle::PropertyAtom(fields) => {
                let f = fields[if cols == 0 { 0 } else { col - 1 }];
                let a = &self.world.atoms;
                (0..n)
                    .map(|i| {
                        if a.mask[i] & bit != 0 {
                            f.value(&self.world, i)
                        } else {
                            0.0
                        }
                    })
                    .collect()
            }
            ComputeStyle::StressAtom { temp, ke, virial } => {
                let _ = temp; // temp/NULL only selects a velocity bias; plain temp has none
                let k = col - 1;
                let a = &self.world.atoms;
                let mut s = vec![0.0; n];
                if *virial {
                    if !self.dry_run && self.virial_atom_step != Some(self.world.ntimestep) {
                        return Err("Per-atom virial was not tallied on needed timestep".into());
                    }
                    // an empty slice means no pair style tallied anything (LAMMPS: no pair)
                    let va = self.physics.virial_atom();
                    if !va.is_empty() {
                        for i in 0..n {
                            s[i] += va.get(i).map(|r| r[k]).unwrap_or(0.0);
                        }
                    }
                }
                for i in 0..n {
                    if a.mask[i] & bit == 0 {
                        s[i] = 0.0;
                    }
                }
                if *ke {
                    let (p, q) = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)][k];
                    let mvv2e = self.world.units.mvv2e;
                    for i in 0..n {
                        if a.mask[i] & bit != 0 {
                            let onemass = mvv2e * a.rmass[i];
                            s[i] += onemass * a.v[i][p] * a.v[i][q];
                        }
                    }
                }
                let nktv2p = -self.world.units.nktv2p;
                for i in 0..n {
                    if a.mask[i] & bit != 0 {
                        s[i] *= nktv2p;
                    }
                }
                s
            }
            _ => return Err(format!("Compute {} does not compute per-atom values", c.id)),
        };
        if let Some(cm) = self.computes.get_mut(idx) {
            cm.invoked = Some(self.world.ntimestep);
        }
        Ok(out)
    }

    fn reduce_one(
        &mut self,
        mode: ReduceMode,
        input: &ReduceInput,
        bit: u32,
        vars: Option<&mut Variables>,
    ) -> Result<f64, String> {
        if let ReduceInput::Local(id, col) = input {
            let ci = self.compute_by_id(id)?;
            let rows = self.compute_local(ci)?;
            let k = col.saturating_sub(1);
            let values: Vec<f64> = rows
                .iter()
                .map(|r| r.get(k).copied().unwrap_or(0.0))
                .collect();
            return Ok(reduce_values(mode, &values));
        }
        let values: Vec<f64> = match input {
            // handled above
            ReduceInput::Local(..) => return Err("compute reduce: local input".into()),
            ReduceInput::Atom(f) => (0..self.world.atoms.len()).map(|i| f.value(&self.world, i)).collect(),
            ReduceInput::Compute(id, col) => {
                let ci = self.compute_by_id(id)?;
                self.compute_peratom(ci, *col, None)?
            }
            ReduceInput::Variable(name) => match vars {
                Some(v) => {
                    if !v.is_atom_style(name) {
                        return Err(format!("Compute reduce variable {name} is not atom-style variable"));
                    }
                    v.evaluate_atom(name, self)?
                }
                // check mode integrates nothing, so a placeholder is as good as any value
                None if self.dry_run => return Ok(0.0),
                None => {
                    return Err(format!(
                        "compute reduce of v_{name} inside a variable formula is not supported by lmp-rs yet"
                    ))
                }
            },
        };
        let mask = &self.world.atoms.mask;
        let mut one = match mode {
            ReduceMode::Min => BIG,
            ReduceMode::Max => -BIG,
            _ => 0.0,
        };
        let mut count = 0i64;
        for (i, &m) in mask.iter().enumerate() {
            if m & bit == 0 {
                continue;
            }
            count += 1;
            let two = values.get(i).copied().unwrap_or(0.0);
            match mode {
                ReduceMode::Sum | ReduceMode::Ave => one += two,
                ReduceMode::SumSq | ReduceMode::AveSq => one += two * two,
                ReduceMode::Min => {
                    if two < one {
                        one = two
                    }
                }
                ReduceMode::Max => {
                    if two > one {
                        one = two
                    }
                }
            }
        }
        if matches!(mode, ReduceMode::Ave | ReduceMode::AveSq) && count > 0 {
            one /= count as f64;
        }
        Ok(one)
    }
}

/// compute reduce over local rows: every row counts (no group), `ave` divides by the
/// number of rows (ComputeReduce::combine and count for the LOCAL flavor).
fn reduce_values(mode: ReduceMode, values: &[f64]) -> f64 {
    let mut one = match mode {
        ReduceMode::Min => BIG,
        ReduceMode::Max => -BIG,
        _ => 0.0,
    };
    for &two in values {
        match mode {
            ReduceMode::Sum | ReduceMode::Ave => one += two,
            ReduceMode::SumSq | ReduceMode::AveSq => one += two * two,
            ReduceMode::Min => {
                if two < one {
                    one = two
                }
            }
            ReduceMode::Max => {
                if two > one {
                    one = two
                }
            }
        }
    }
    if matches!(mode, ReduceMode::Ave | ReduceMode::AveSq) && !values.is_empty() {
        one /= values.len() as f64;
    }
    one
}

/// `compute ID g pair/local values... [cutoff type|radius]` (values end at the first
/// word that is not one; only the cutoff keyword may follow).
fn parse_pair_local(
    cmd: &Command,
    args: &[Word],
    style_w: &Word,
) -> Result<ComputeStyle, Diagnostic> {
    if args.is_empty() {
        return Err(illegal(cmd, style_w, "missing values"));
    }
    let mut values = Vec::new();
    let mut k = 0;
    while let Some(w) = args.get(k) {
        let v = match w.text.as_str() {
            "dist" => PairValue::Dist,
            "eng" => PairValue::Eng,
            "force" => PairValue::Force,
            "fx" => PairValue::F(0),
            "fy" => PairValue::F(1),
            "fz" => PairValue::F(2),
            t if t.starts_with('p') && t != "p" => {
                let n = t[1..]
                    .parse::<usize>()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| err_at(w, "Invalid keyword in compute pair/local command"))?;
                PairValue::P(n - 1)
            }
            _ => break,
        };
        values.push(v);
        k += 1;
    }
    if values.is_empty() {
        return Err(illegal(
            cmd,
            &args[0],
            &format!("'{}' is not a pair/local value", args[0].text),
        ));
    }
    let mut cutoff_radius = false;
    while let Some(w) = args.get(k) {
        if w.text != "cutoff" {
            return Err(illegal(cmd, w, &format!("unknown keyword '{}'", w.text)));
        }
        let v = cmd.arg(3 + k + 1, "type or radius")?;
        cutoff_radius = match v.text.as_str() {
            "type" => false,
            "radius" => true,
            _ => return Err(illegal(cmd, v, "cutoff must be type or radius")),
        };
        k += 2;
    }
    Ok(ComputeStyle::PairLocal {
        values,
        cutoff_radius,
    })
}

impl Engine {
    /// Run init checks of the local computes (ComputePairLocal::init).
    pub(crate) fn check_local_computes(&self) -> Result<(), String> {
        let pair = self.physics.neighbor_info(&self.world).pair_style;
        for c in &self.computes {
            let ComputeStyle::PairLocal { values, .. } = &c.style else {
                continue;
            };
            let Some(style) = pair.as_deref() else {
                // LAMMPS needs no pair for `dist` alone, but lmp-rs's list comes from it
                return Err(if values.iter().all(|v| *v == PairValue::Dist) {
                    "compute pair/local without a pair style is not supported by lmp-rs yet".into()
                } else {
                    "No pair style is defined for compute pair/local".into()
                });
            };
            if style != "granular" {
                return Err(format!(
                    "compute pair/local with pair_style {style} is not supported by lmp-rs yet"
                ));
            }
            if values
                .iter()
                .any(|v| matches!(v, PairValue::P(n) if *n >= PAIR_GRANULAR_EXTRA))
            {
                return Err(
                    "Pair style does not have extra field requested by compute pair/local".into(),
                );
            }
        }
        Ok(())
    }

    /// Rows of local compute `idx` at the current step (cached per step), each with one
    /// value per column of the compute.
    pub(crate) fn compute_local(
        &mut self,
        idx: usize,
    ) -> Result<std::rc::Rc<Vec<Vec<f64>>>, String> {
        let step = self.world.ntimestep;
        let c = self.computes.get(idx).ok_or("invalid compute")?;
        if let Some((s, rows)) = &c.cache.local {
            if *s == step {
                return Ok(rows.clone());
            }
        }
        let ComputeStyle::PairLocal {
            values,
            cutoff_radius,
        } = c.style.clone()
        else {
            return Err(format!("Compute {} does not compute local info", c.id));
        };
        let bit = self.group_bit_of(&c.group.clone())?;
        let pairs = self
            .physics
            .pair_local(&self.world, bit, cutoff_radius)
            .map_err(|d| d.message)?;
        let rows: Vec<Vec<f64>> = pairs
            .iter()
            .map(|r| {
                values
                    .iter()
                    .map(|v| match *v {
                        PairValue::Dist => r.dist,
                        // pair styles lmp-rs implements (granular) tally no energy
                        PairValue::Eng => 0.0,
                        PairValue::Force => r.force,
                        PairValue::F(k) => r.fxyz[k],
                        PairValue::P(k) => r.p.get(k).copied().unwrap_or(0.0),
                    })
                    .collect()
            })
            .collect();
        let rows = std::rc::Rc::new(rows);
        if let Some(cm) = self.computes.get_mut(idx) {
            cm.invoked = Some(step);
            cm.cache.local = Some((step, rows.clone()));
        }
        Ok(rows)
    }
}
