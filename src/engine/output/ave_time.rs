//! `fix ID group ave/time Nevery Nrepeat Nfreq value ... keyword args ...`: averages of
//! global values (c_ID, c_ID[i], f_ID, f_ID[i], v_name; `[*]` wildcards) over Nrepeat
//! samples Nevery apart, finished on multiples of Nfreq, as LAMMPS 2021's fix_ave_time.cpp
//! computes them (the sum of the samples divided by Nrepeat, then one / running / window
//! over the Nfreq results). The fix only observes, so it lives with the output: it reads
//! computes, fixes and variables at the end of a step, and thermo reads it as f_ID.
//!
//! Values are kept as a grid of rows × values: mode scalar is one row, mode vector has one
//! row per element of its vectors.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::{BufWriter, Write};

use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, parse_i64, split_reference};
use crate::engine::Engine;
use crate::io::printf::{c_format, FmtArg};
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "ave/time",
    Fix,
    Partial,
    "c_ID, c_ID[i], f_ID, f_ID[i], v_name, [*]; mode scalar|vector, ave one|running|window, \
     start, off, file, format, title1/2/3; no arrays or vector-style variables",
)];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ave {
    One,
    Running,
    Window(usize),
}

/// One input: `c_`, `f_` or `v_`, its ID and index (0: the scalar or whole vector).
#[derive(Clone, Debug)]
struct Value {
    kind: char,
    id: String,
    index: usize,
    /// The word as expanded (the file's column title).
    name: String,
}

#[derive(Debug)]
pub struct AveTime {
    pub id: String,
    /// Definition order among the observing fixes (end-of-step order).
    pub serial: u64,
    nevery: i64,
    nrepeat: usize,
    pub nfreq: i64,
    values: Vec<Value>,
    vector_mode: bool,
    nrows: usize,
    ave: Ave,
    startstep: i64,
    offcol: Vec<bool>,
    /// Whether each value is extensive (thermo_modify norm); None: unknown to lmp-rs.
    extensive: Vec<Option<bool>>,
    format: String,
    file: Option<BufWriter<File>>,
    nvalid: i64,
    nvalid_last: i64,
    irepeat: usize,
    /// In LAMMPS's end-of-step list: a fix joins it at the next init, so one defined
    /// before `run ... pre no` stays idle through that run.
    active: bool,
    /// The sum of this epoch's samples (rows × values).
    sum: Vec<Vec<f64>>,
    total: Vec<Vec<f64>>,
    window: Vec<Vec<Vec<f64>>>,
    iwindow: usize,
    window_full: bool,
    norm: usize,
}

impl AveTime {
    /// fix_ave_time.cpp's nextvalid(): the first step of the next averaging epoch.
    fn next_valid(&self, ntimestep: i64) -> i64 {
        let mut nvalid = (ntimestep / self.nfreq) * self.nfreq + self.nfreq;
        while nvalid < self.startstep {
            nvalid += self.nfreq;
        }
        if nvalid - self.nfreq == ntimestep && self.nrepeat == 1 {
            nvalid = ntimestep;
        } else {
            nvalid -= (self.nrepeat as i64 - 1) * self.nevery;
        }
        if nvalid < ntimestep {
            nvalid += self.nfreq;
        }
        nvalid
    }

    fn averaged(&self, row: usize, col: usize) -> f64 {
        if self.norm == 0 {
            return 0.0;
        }
        self.total[row][col] / self.norm as f64
    }

    /// The global scalar (mode scalar, one value).
    pub fn scalar(&self) -> Option<f64> {
        (!self.vector_mode && self.values.len() == 1).then(|| self.averaged(0, 0))
    }

    /// Element `i` (from 1) of the global vector: the values of mode scalar, the rows of
    /// mode vector with one value.
    pub fn vector(&self, i: usize) -> Option<f64> {
        let n = self.vector_len();
        if i == 0 || i > n {
            return None;
        }
        Some(if self.vector_mode {
            self.averaged(i - 1, 0)
        } else {
            self.averaged(0, i - 1)
        })
    }

    pub fn vector_len(&self) -> usize {
        match (self.vector_mode, self.values.len()) {
            (false, 1) => 0,
            (false, n) => n,
            (true, 1) => self.nrows,
            (true, _) => 0,
        }
    }

    /// Whether value `idx` (0: the scalar) is extensive.
    pub fn extensive(&self, idx: usize) -> Option<bool> {
        if self.vector_mode {
            return self.extensive.first().copied().flatten();
        }
        self.extensive.get(idx.saturating_sub(1)).copied().flatten()
    }

    /// The computes this fix reads and whether it evaluates variables.
    pub fn inputs(&self) -> (BTreeSet<String>, bool) {
        let ids = self
            .values
            .iter()
            .filter(|v| v.kind == 'c')
            .map(|v| v.id.clone())
            .collect();
        (ids, self.values.iter().any(|v| v.kind == 'v'))
    }

    /// The step of the next sample.
    pub fn next_sample(&self) -> i64 {
        self.nvalid
    }

    fn write_line(&mut self, step: i64) -> std::io::Result<()> {
        if self.file.is_none() {
            return Ok(());
        }
        let mut s = String::new();
        let fmt = |s: &mut String, v: f64| -> std::io::Result<()> {
            let t = c_format(&self.format, &[FmtArg::Float(v)])
                .map_err(|e| std::io::Error::other(e.to_string()))?;
            s.push_str(&t);
            Ok(())
        };
        if self.vector_mode {
            s.push_str(&format!("{step} {}\n", self.nrows));
            for i in 0..self.nrows {
                s.push_str(&(i + 1).to_string());
                for j in 0..self.values.len() {
                    fmt(&mut s, self.averaged(i, j))?;
                }
                s.push('\n');
            }
        } else {
            s.push_str(&step.to_string());
            for j in 0..self.values.len() {
                fmt(&mut s, self.averaged(0, j))?;
            }
            s.push('\n');
        }
        let Some(f) = self.file.as_mut() else {
            return Ok(());
        };
        f.write_all(s.as_bytes())?;
        f.flush()
    }

    /// One sample `got` (rows × values) at `step`; at the end of an epoch, the average and
    /// the file line.
    fn accumulate(&mut self, step: i64, got: Vec<Vec<f64>>) -> std::io::Result<()> {
        if self.irepeat == 0 {
            for row in &mut self.sum {
                row.iter_mut().for_each(|x| *x = 0.0);
            }
        }
        for (i, row) in got.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                if self.offcol[j] {
                    self.sum[i][j] = x;
                } else {
                    self.sum[i][j] += x;
                }
            }
        }
        self.irepeat += 1;
        if self.irepeat < self.nrepeat {
            self.nvalid += self.nevery;
            return Ok(());
        }
        self.irepeat = 0;
        self.nvalid = step + self.nfreq - (self.nrepeat as i64 - 1) * self.nevery;
        let repeat = self.nrepeat as f64;
        let (nrows, nvals) = (self.nrows, self.values.len());
        for i in 0..nrows {
            for j in 0..nvals {
                if !self.offcol[j] {
                    self.sum[i][j] /= repeat;
                }
            }
        }
        match self.ave {
            Ave::One => {
                self.total.clone_from(&self.sum);
                self.norm = 1;
            }
            Ave::Running => {
                for i in 0..nrows {
                    for j in 0..nvals {
                        self.total[i][j] += self.sum[i][j];
                    }
                }
                self.norm += 1;
            }
            Ave::Window(n) => {
                let w = self.iwindow;
                for i in 0..nrows {
                    for j in 0..nvals {
                        self.total[i][j] += self.sum[i][j];
                        if self.window_full {
                            self.total[i][j] -= self.window[w][i][j];
                        }
                        self.window[w][i][j] = self.sum[i][j];
                    }
                }
                self.iwindow += 1;
                if self.iwindow == n {
                    self.iwindow = 0;
                    self.window_full = true;
                }
                self.norm = if self.window_full { n } else { self.iwindow };
            }
        }
        // an `off` column holds its last sample, whatever the averaging
        for i in 0..nrows {
            for j in 0..nvals {
                if self.offcol[j] {
                    self.total[i][j] = self.norm as f64 * self.sum[i][j];
                }
            }
        }
        self.write_line(step)
    }
}

/// The keywords after the values.
struct Options {
    vector_mode: bool,
    ave: Ave,
    startstep: i64,
    off: Vec<(usize, Word)>,
    file: Option<Word>,
    format: String,
    titles: [Option<String>; 3],
}

/// "Illegal fix ave/time command" at `w`, with what was wrong.
fn illegal_at(w: &Word, detail: &str) -> Diagnostic {
    err_at(w, format!("Illegal fix ave/time command: {detail}"))
}

fn parse_options(words: &[Word]) -> Result<Options, Diagnostic> {
    let mut o = Options {
        vector_mode: false,
        ave: Ave::One,
        startstep: 0,
        off: Vec::new(),
        file: None,
        format: " %g".into(),
        titles: [None, None, None],
    };
    let mut i = 0;
    let value = |i: usize| {
        words
            .get(i + 1)
            .ok_or_else(|| illegal_at(&words[i], "missing value"))
    };
    while i < words.len() {
        let kw = &words[i];
        match kw.text.as_str() {
            "mode" => {
                let v = value(i)?;
                o.vector_mode = match v.text.as_str() {
                    "scalar" => false,
                    "vector" => true,
                    _ => return Err(illegal_at(v, "mode must be scalar or vector")),
                };
                i += 2;
            }
            "ave" => {
                let v = value(i)?;
                o.ave = match v.text.as_str() {
                    "one" => Ave::One,
                    "running" => Ave::Running,
                    "window" => {
                        let n = words
                            .get(i + 2)
                            .ok_or_else(|| illegal_at(v, "window needs M"))?;
                        let m = parse_i64(n)?;
                        if m <= 0 {
                            return Err(illegal_at(n, "window M must be > 0"));
                        }
                        i += 1;
                        Ave::Window(m as usize)
                    }
                    _ => return Err(illegal_at(v, "ave must be one, running or window")),
                };
                i += 2;
            }
            "start" => {
                o.startstep = parse_i64(value(i)?)?;
                i += 2;
            }
            "off" => {
                let v = value(i)?;
                let n = parse_i64(v)?;
                o.off.push((n.max(0) as usize, v.clone()));
                i += 2;
            }
            "file" => {
                o.file = Some(value(i)?.clone());
                i += 2;
            }
            "format" => {
                // 2021 uses the user's format as given (no leading space)
                o.format = value(i)?.text.clone();
                i += 2;
            }
            t @ ("title1" | "title2" | "title3") => {
                let k = usize::from(t.as_bytes()[5] - b'1');
                o.titles[k] = Some(value(i)?.text.clone());
                i += 2;
            }
            _ => return Err(illegal_at(kw, "unknown keyword")),
        }
    }
    Ok(o)
}

impl Engine {
    pub(crate) fn find_ave_time(&self, id: &str) -> Option<&AveTime> {
        self.ave_times.iter().find(|a| a.id == id)
    }

    /// `fix ID group ave/time ...`.
    pub(crate) fn cmd_fix_ave_time(
        &mut self,
        cmd: &Command,
        vars: &Variables,
    ) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "fix ID")?;
        let group = cmd.arg(1, "group ID")?;
        if self.world.group_bit(&group.text).is_none() {
            return Err(err_at(group, "Could not find fix group ID"));
        }
        if self.physics.has_fix(&id.text) || self.observer_exists(&id.text) {
            return Err(err_at(
                id,
                "Replacing an existing fix with fix ave/time is not supported by lmp-rs yet",
            ));
        }
        let num =
            |k: usize, what: &str| -> Result<i64, Diagnostic> { parse_i64(cmd.arg(k, what)?) };
        let (nevery, nrepeat, nfreq) = (num(3, "Nevery")?, num(4, "Nrepeat")?, num(5, "Nfreq")?);
        let at = &cmd.args[3];
        if nevery <= 0 || nrepeat <= 0 || nfreq <= 0 {
            return Err(illegal_at(at, "Nevery, Nrepeat and Nfreq must be > 0"));
        }
        if nfreq % nevery != 0 || nrepeat * nevery > nfreq {
            return Err(illegal_at(
                at,
                "Nfreq must be a multiple of Nevery and >= Nrepeat*Nevery",
            ));
        }
        let rest = &cmd.args[6..];
        let nwords = rest
            .iter()
            .position(|w| !["c_", "f_", "v_"].iter().any(|p| w.text.starts_with(p)))
            .unwrap_or(rest.len());
        if nwords == 0 {
            return Err(illegal_at(&cmd.name, "no values"));
        }
        let opts = parse_options(&rest[nwords..])?;
        let words = self.expand_wildcards(&rest[..nwords], true)?;
        let mut values = Vec::with_capacity(words.len());
        let mut extensive = Vec::with_capacity(words.len());
        let mut nrows: Option<usize> = None;
        for w in &words {
            let (v, ext, len) = self.ave_time_value(w, opts.vector_mode, nevery, vars)?;
            if opts.vector_mode {
                if nrows.is_some_and(|n| n != len) {
                    return Err(err_at(w, "Fix ave/time columns are inconsistent lengths"));
                }
                nrows = Some(len);
            }
            values.push(v);
            extensive.push(ext);
        }
        let nvals = values.len();
        let mut offcol = vec![false; nvals];
        for (k, w) in &opts.off {
            if *k == 0 || *k > nvals {
                return Err(err_at(w, "Invalid fix ave/time off column"));
            }
            offcol[k - 1] = true;
        }
        let nrows = nrows.unwrap_or(1);
        let file = match &opts.file {
            Some(w) if !self.dry_run => Some(open_file(w, &id.text, &opts, &values)?),
            _ => None,
        };
        let window = match opts.ave {
            Ave::Window(n) => vec![vec![vec![0.0; nvals]; nrows]; n],
            _ => Vec::new(),
        };
        self.observer_serial += 1;
        let mut a = AveTime {
            id: id.text.clone(),
            serial: self.observer_serial,
            nevery,
            nrepeat: nrepeat as usize,
            nfreq,
            values,
            vector_mode: opts.vector_mode,
            nrows,
            ave: opts.ave,
            startstep: opts.startstep,
            offcol,
            extensive,
            format: opts.format,
            file,
            nvalid: 0,
            nvalid_last: -1,
            irepeat: 0,
            active: false,
            sum: vec![vec![0.0; nvals]; nrows],
            total: vec![vec![0.0; nvals]; nrows],
            window,
            iwindow: 0,
            window_full: false,
            norm: 0,
        };
        a.nvalid = a.next_valid(self.world.ntimestep);
        self.ave_times.push(a);
        Ok(())
    }

    /// One value word: its source, whether it is extensive, and its length (mode vector).
    fn ave_time_value(
        &self,
        w: &Word,
        vector_mode: bool,
        nevery: i64,
        vars: &Variables,
    ) -> Result<(Value, Option<bool>, usize), Diagnostic> {
        let Some((kind, id, idx)) = split_reference(&w.text) else {
            return Err(err_at(w, "Illegal fix ave/time command"));
        };
        let idx = idx.map_err(|_| err_at(w, "Illegal fix ave/time command"))?;
        let value = Value {
            kind,
            id: id.to_string(),
            index: idx,
            name: w.text.clone(),
        };
        let m = |s: &str| err_at(w, s.to_string());
        match kind {
            'c' => {
                let ci = self
                    .find_compute(id)
                    .ok_or_else(|| m("Compute ID for fix ave/time does not exist"))?;
                let c = &self.computes[ci];
                match (vector_mode, idx) {
                    (false, 0) if !c.has_scalar() => {
                        Err(m("Fix ave/time compute does not calculate a scalar"))
                    }
                    (false, 0) => Ok((value, Some(c.extensive_scalar()), 1)),
                    (false, _) if c.vector_len() == 0 => {
                        Err(m("Fix ave/time compute does not calculate a vector"))
                    }
                    (false, i) if i > c.vector_len() => {
                        Err(m("Fix ave/time compute vector is accessed out-of-range"))
                    }
                    (false, _) => Ok((value, Some(c.extensive_vector()), 1)),
                    (true, 0) if c.vector_len() == 0 => {
                        Err(m("Fix ave/time compute does not calculate a vector"))
                    }
                    (true, 0) => Ok((value, Some(c.extensive_vector()), c.vector_len())),
                    (true, _) => Err(m("Fix ave/time compute does not calculate an array")),
                }
            }
            'f' => {
                if !self.fix_exists(id) {
                    return Err(m("Fix ID for fix ave/time does not exist"));
                }
                let n = self.fix_vector_len(id);
                let has_scalar = self.fix_value(id, 0).is_ok();
                match (vector_mode, idx) {
                    (false, 0) if !has_scalar => {
                        return Err(m("Fix ave/time fix does not calculate a scalar"))
                    }
                    (false, i) if i > 0 && n == 0 => {
                        return Err(m("Fix ave/time fix does not calculate a vector"))
                    }
                    (false, i) if i > n => {
                        return Err(m("Fix ave/time fix vector is accessed out-of-range"))
                    }
                    (true, 0) if n == 0 => {
                        return Err(m("Fix ave/time fix does not calculate a vector"))
                    }
                    (true, i) if i > 0 => {
                        return Err(m("Fix ave/time fix does not calculate an array"))
                    }
                    _ => {}
                }
                if nevery % self.fix_global_freq(id) != 0 {
                    return Err(m("Fix for fix ave/time not computed at compatible time"));
                }
                let ext = self.fix_extensive(id, idx);
                Ok((value, ext, if vector_mode { n } else { 1 }))
            }
            _ => {
                if !vars.exists(id) {
                    return Err(m("Variable name for fix ave/time does not exist"));
                }
                if !vars.is_equal_style(id) && !vector_mode && idx == 0 {
                    return Err(m("Fix ave/time variable is not equal-style variable"));
                }
                if idx > 0 || vector_mode {
                    return Err(m(
                        "Vector-style variables in fix ave/time are not supported by lmp-rs yet",
                    ));
                }
                Ok((value, Some(false), 1))
            }
        }
    }

    /// `f_ID` of an ave/time or ave/chunk fix: its Nfreq; any other fix: every step.
    pub(crate) fn fix_global_freq(&self, id: &str) -> i64 {
        match (self.find_ave_time(id), self.find_ave_chunk(id)) {
            (Some(a), _) => a.nfreq,
            (_, Some(a)) => a.nfreq,
            _ => 1,
        }
    }

    /// end_of_step() of ave/time fix `k` (and the setup of a run, `fix->setup()`): the
    /// sample when it is due.
    pub(crate) fn ave_time_sample(
        &mut self,
        k: usize,
        vars: &mut Variables,
        setup: bool,
    ) -> Result<(), Diagnostic> {
        let step = self.world.ntimestep;
        let a = &self.ave_times[k];
        // LAMMPS calls end_of_step only on multiples of Nevery (setup: always)
        if !a.active || (!setup && step % a.nevery != 0) {
            return Ok(());
        }
        if step < a.nvalid_last || step > a.nvalid {
            return Err(Diagnostic::error("Invalid timestep reset for fix ave/time"));
        }
        if step != a.nvalid {
            return Ok(());
        }
        let (values, vector_mode, nrows) = (a.values.clone(), a.vector_mode, a.nrows);
        self.ave_times[k].nvalid_last = step;
        self.clear_compute_caches();
        let mut got = vec![vec![0.0; values.len()]; nrows];
        for (j, v) in values.iter().enumerate() {
            if vector_mode {
                for (i, row) in got.iter_mut().enumerate() {
                    row[j] = self.sample(v, i + 1, vars)?;
                }
            } else {
                got[0][j] = self.sample(v, v.index, vars)?;
            }
        }
        let a = &mut self.ave_times[k];
        a.accumulate(step, got).map_err(|e| {
            Diagnostic::error(format!("Error writing file of fix ave/time {}: {e}", a.id))
        })
    }

    fn sample(&mut self, v: &Value, idx: usize, vars: &mut Variables) -> Result<f64, Diagnostic> {
        match v.kind {
            'c' => {
                let ci = self.find_compute(&v.id).ok_or_else(|| {
                    Diagnostic::error("Compute ID for fix ave/time does not exist")
                })?;
                if idx == 0 {
                    self.compute_scalar(ci, Some(vars))
                } else {
                    self.compute_vector(ci, idx, Some(vars))
                }
            }
            'f' => self.fix_value(&v.id, idx),
            _ => vars.evaluate_equal(&v.id, self).map_err(Diagnostic::from),
        }
    }

    /// At each run's init: an epoch that a reset or a minimizer left behind restarts.
    pub(crate) fn ave_time_init(&mut self) -> Result<(), Diagnostic> {
        let step = self.world.ntimestep;
        let thermo_every = self.thermo_every;
        for a in &mut self.ave_times {
            a.active = true;
            if a.nvalid < step {
                a.irepeat = 0;
                a.nvalid = a.next_valid(step);
            }
        }
        let thermo_fixes: Vec<String> = self.thermo_fix_ids();
        for id in thermo_fixes {
            if thermo_every % self.fix_global_freq(&id) != 0 {
                return Err(Diagnostic::error(
                    "Thermo and fix not computed at compatible times",
                ));
            }
        }
        Ok(())
    }

    /// `unfix ID` of an ave/time fix (true when it was one).
    pub(crate) fn unfix_ave_time(&mut self, id: &str) -> bool {
        let n = self.ave_times.len();
        self.ave_times.retain(|a| a.id != id);
        self.ave_times.len() != n
    }
}

/// Create the file and write its header (fix_ave_time.cpp writes it at the fix command).
fn open_file(
    w: &Word,
    id: &str,
    o: &Options,
    values: &[Value],
) -> Result<BufWriter<File>, Diagnostic> {
    let fail =
        |e: std::io::Error| err_at(w, format!("Cannot open fix ave/time file {}: {e}", w.text));
    let mut f = BufWriter::new(File::create(&w.text).map_err(fail)?);
    let mut s = match &o.titles[0] {
        Some(t) => format!("{t}\n"),
        None => format!("# Time-averaged data for fix {id}\n"),
    };
    let names: String = values.iter().map(|v| format!(" {}", v.name)).collect();
    match (&o.titles[1], o.vector_mode) {
        (Some(t), _) => s.push_str(&format!("{t}\n")),
        (None, false) => s.push_str(&format!("# TimeStep{names}\n")),
        (None, true) => s.push_str("# TimeStep Number-of-rows\n"),
    }
    if o.vector_mode {
        match &o.titles[2] {
            Some(t) => s.push_str(&format!("{t}\n")),
            None => s.push_str(&format!("# Row{names}\n")),
        }
    }
    f.write_all(s.as_bytes())
        .and_then(|_| f.flush())
        .map_err(fail)?;
    Ok(f)
}
