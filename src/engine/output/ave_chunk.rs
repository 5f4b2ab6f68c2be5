//! `fix ID group ave/chunk Nevery Nrepeat Nfreq chunkID value ... keyword args ...`:
//! per-chunk averages of per-atom values (vx vy vz fx fy fz, density/number, density/mass,
//! mass, temp, c_ID, c_ID[i], f_ID, f_ID[i], v_name) over Nrepeat samples Nevery apart,
//! finished on multiples of Nfreq, with LAMMPS 2021's fix_ave_chunk.cpp arithmetic: sums in
//! local atom order, `norm all` divides the epoch's total by its total count, `norm
//! sample` averages each sample's per-chunk mean, `norm none` sums; then one / running /
//! window over the Nfreq results. Like ave/time it only observes, so it lives with the
//! output and runs at the end of a step in the order the fixes were defined.

use std::fs::File;
use std::io::{BufWriter, Write};

mod parse;
use parse::{header, illegal, open_file, parse_options, KEYWORDS};

use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, parse_i64, split_reference};
use crate::engine::Engine;
use crate::io::printf::{c_format, fmt_g, fmt_shortest, FmtArg};
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "ave/chunk",
    Fix,
    Partial,
    "vx vy vz fx fy fz density/number density/mass mass temp, c_ID, c_ID[i], f_ID, f_ID[i], \
     v_name, [*]; norm all|sample|none, ave one|running|window, adof, cdof, file, format, \
     title1/2/3, its array f_ID[i][j] in variables and thermo_style; no bias or overwrite",
)];

#[derive(Clone, Debug, PartialEq)]
enum Input {
    V(usize),
    F(usize),
    DensityNumber,
    DensityMass,
    Mass,
    Temp,
    /// compute ID, column (0: vector).
    Compute(String, usize),
    Fix(String, usize),
    Var(String),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Norm {
    All,
    Sample,
    None,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ave {
    One,
    Running,
    Window(usize),
}

#[derive(Debug)]
pub struct AveChunk {
    pub id: String,
    group: String,
    /// Definition order among the observing fixes (end-of-step order).
    pub serial: u64,
    nevery: i64,
    nrepeat: usize,
    pub nfreq: i64,
    pub(crate) chunk: String,
    inputs: Vec<Input>,
    norm: Norm,
    ave: Ave,
    adof: f64,
    cdof: f64,
    format: String,
    file: Option<BufWriter<File>>,
    active: bool,
    nvalid: i64,
    nvalid_last: i64,
    irepeat: usize,
    lock_forever: bool,
    nchunk: usize,
    maxchunk: usize,
    count_one: Vec<f64>,
    count_many: Vec<f64>,
    count_sum: Vec<f64>,
    count_total: Vec<f64>,
    count_list: Vec<Vec<f64>>,
    values_one: Vec<Vec<f64>>,
    values_many: Vec<Vec<f64>>,
    values_sum: Vec<Vec<f64>>,
    values_total: Vec<Vec<f64>>,
    values_list: Vec<Vec<Vec<f64>>>,
    iwindow: usize,
    window_full: bool,
    normcount: usize,
}

impl AveChunk {
    /// fix_ave_chunk.cpp's nextvalid() (no `start` keyword here).
    fn next_valid(&self, ntimestep: i64) -> i64 {
        let mut nvalid = (ntimestep / self.nfreq) * self.nfreq + self.nfreq;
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

    /// The step of the next sample.
    pub fn next_sample(&self) -> i64 {
        self.nvalid
    }

    /// The computes this fix reads, its chunk compute first, and whether it evaluates
    /// variables.
    pub fn inputs(&self) -> (std::collections::BTreeSet<String>, bool) {
        let mut ids: std::collections::BTreeSet<String> = self
            .inputs
            .iter()
            .filter_map(|v| match v {
                Input::Compute(id, _) => Some(id.clone()),
                _ => None,
            })
            .collect();
        ids.insert(self.chunk.clone());
        (ids, self.inputs.iter().any(|v| matches!(v, Input::Var(_))))
    }

    /// Columns of the global array: chunk ID (compress), coordinates, count, values.
    pub(crate) fn array_cols(&self, chunk: &crate::engine::compute::ChunkAtom) -> usize {
        usize::from(chunk.compress) + chunk.ncoord() + 1 + self.inputs.len()
    }

    /// compute_array(): element (i, j) from 1 of the global array; 0 past the current
    /// chunks or before the first average. Like LAMMPS, a compressed chunk's coordinates
    /// are read at the row of its new ID.
    pub(crate) fn array(
        &self,
        i: usize,
        j: usize,
        chunk: &crate::engine::compute::ChunkAtom,
    ) -> f64 {
        let (i, j) = (i - 1, j - 1);
        if i >= self.nchunk {
            return 0.0;
        }
        let extra = usize::from(chunk.compress) + chunk.ncoord();
        let coord = |r: usize, k: usize| chunk.coord.get(r).and_then(|c| c.get(k)).copied();
        if j < extra {
            return match (chunk.compress, j) {
                (true, 0) => chunk.chunk_id.get(i).copied().unwrap_or(0) as f64,
                (true, _) => coord(i, j - 1).unwrap_or(0.0),
                _ => coord(i, j).unwrap_or(0.0),
            };
        }
        if self.normcount == 0 {
            return 0.0;
        }
        let norm = self.normcount as f64;
        match j - extra {
            0 => self.count_total[i] / norm,
            k => self.values_total[i][k - 1] / norm,
        }
    }

    /// allocate(): grow the per-chunk arrays; a regrowth restarts the running totals.
    fn allocate(&mut self) {
        let (n, nv) = (self.nchunk, self.inputs.len());
        if n <= self.maxchunk {
            return;
        }
        self.maxchunk = n;
        for v in [
            &mut self.count_one,
            &mut self.count_many,
            &mut self.count_sum,
            &mut self.count_total,
        ] {
            v.resize(n, 0.0);
        }
        for v in [
            &mut self.values_one,
            &mut self.values_many,
            &mut self.values_sum,
            &mut self.values_total,
        ] {
            v.resize(n, vec![0.0; nv]);
        }
        if let Ave::Window(w) = self.ave {
            self.count_list = vec![vec![0.0; n]; w];
            self.values_list = vec![vec![vec![0.0; nv]; n]; w];
        }
        for m in 0..n {
            self.count_total[m] = 0.0;
            self.values_total[m].iter_mut().for_each(|x| *x = 0.0);
        }
    }

    /// The sample taken: fold it into the epoch (norm all / sample / none).
    fn fold_sample(&mut self, volume: f64, mvv2e: f64, boltz: f64, mv2d: f64) {
        let n = self.nchunk;
        if self.norm == Norm::All {
            for m in 0..n {
                self.count_many[m] += self.count_one[m];
                for j in 0..self.inputs.len() {
                    self.values_many[m][j] += self.values_one[m][j];
                }
            }
            return;
        }
        for m in 0..n {
            self.count_many[m] = self.count_one[m];
            let cm = self.count_many[m];
            if cm > 0.0 {
                for j in 0..self.inputs.len() {
                    let one = self.values_one[m][j];
                    let add = match self.inputs[j] {
                        Input::Temp => mvv2e * one / ((self.cdof + self.adof * cm) * boltz),
                        Input::DensityNumber => one / volume,
                        Input::DensityMass => mv2d * (one / volume),
                        _ if self.norm == Norm::None => one,
                        _ => one / cm,
                    };
                    self.values_many[m][j] += add;
                }
            }
            self.count_sum[m] += cm;
        }
    }

    /// The end of an epoch: the epoch's average, then one / running / window.
    fn finish_epoch(&mut self, volume: f64, mvv2e: f64, boltz: f64, mv2d: f64) {
        let (n, nv) = (self.nchunk, self.inputs.len());
        let repeat = self.nrepeat as f64;
        for m in 0..n {
            self.values_sum[m][..nv].copy_from_slice(&self.values_many[m][..nv]);
        }
        if self.norm == Norm::All {
            for m in 0..n {
                self.count_sum[m] = self.count_many[m];
                let cs = self.count_sum[m];
                if cs > 0.0 {
                    for j in 0..nv {
                        let s = &mut self.values_sum[m][j];
                        match self.inputs[j] {
                            Input::Temp => {
                                *s *= mvv2e / ((repeat * self.cdof + self.adof * cs) * boltz)
                            }
                            Input::DensityNumber => {
                                *s /= volume;
                                *s /= repeat;
                            }
                            Input::DensityMass => {
                                *s /= volume;
                                *s *= mv2d / repeat;
                            }
                            _ if self.norm == Norm::None => *s /= repeat,
                            _ => *s /= cs,
                        }
                    }
                }
                self.count_sum[m] /= repeat;
            }
        } else {
            for m in 0..n {
                for j in 0..nv {
                    self.values_sum[m][j] /= repeat;
                }
                self.count_sum[m] /= repeat;
            }
        }
        match self.ave {
            Ave::One => {
                for m in 0..n {
                    self.values_total[m][..nv].copy_from_slice(&self.values_sum[m][..nv]);
                    self.count_total[m] = self.count_sum[m];
                }
                self.normcount = 1;
            }
            Ave::Running => {
                for m in 0..n {
                    for j in 0..nv {
                        self.values_total[m][j] += self.values_sum[m][j];
                    }
                    self.count_total[m] += self.count_sum[m];
                }
                self.normcount += 1;
            }
            Ave::Window(w) => {
                let k = self.iwindow;
                for m in 0..n {
                    for j in 0..nv {
                        self.values_total[m][j] += self.values_sum[m][j];
                        if self.window_full {
                            self.values_total[m][j] -= self.values_list[k][m][j];
                        }
                        self.values_list[k][m][j] = self.values_sum[m][j];
                    }
                    self.count_total[m] += self.count_sum[m];
                    if self.window_full {
                        self.count_total[m] -= self.count_list[k][m];
                    }
                    self.count_list[k][m] = self.count_sum[m];
                }
                self.iwindow += 1;
                if self.iwindow == w {
                    self.iwindow = 0;
                    self.window_full = true;
                }
                self.normcount = if self.window_full { w } else { self.iwindow };
            }
        }
    }

    /// One block of the file: the step line, then a row per chunk.
    fn write_block(
        &mut self,
        step: i64,
        chunk: &crate::engine::compute::ChunkAtom,
        shortest_total: bool,
    ) -> std::io::Result<()> {
        if self.file.is_none() {
            return Ok(());
        }
        let n = self.nchunk;
        let norm = self.normcount as f64;
        let count: f64 = (0..n).fold(0.0, |a, m| a + self.count_total[m]);
        // 2025 prints the total count with {fmt}'s {} (2025 §12)
        let total = if shortest_total {
            fmt_shortest(count)
        } else {
            fmt_g(count, 6)
        };
        let mut s = format!("{step} {n} {total}\n");
        let err = |e: crate::io::printf::FormatError| std::io::Error::other(e.to_string());
        for m in 0..n {
            s.push_str(&format!("  {}", m + 1));
            let row = if chunk.compress {
                let orig = chunk.chunk_id.get(m).copied().unwrap_or(0);
                s.push_str(&format!(" {orig}"));
                (orig - 1).max(0) as usize
            } else {
                m
            };
            for k in 0..chunk.ncoord() {
                let x = chunk.coord.get(row).and_then(|r| r.get(k)).copied();
                s.push_str(&format!(" {}", fmt_g(x.unwrap_or(0.0), 6)));
            }
            s.push_str(&format!(" {}", fmt_g(self.count_total[m] / norm, 6)));
            for j in 0..self.inputs.len() {
                let v = self.values_total[m][j] / norm;
                s.push_str(&c_format(&self.format, &[FmtArg::Float(v)]).map_err(err)?);
            }
            s.push('\n');
        }
        let Some(f) = self.file.as_mut() else {
            return Ok(());
        };
        f.write_all(s.as_bytes())?;
        f.flush()
    }
}

impl Engine {
    pub(crate) fn find_ave_chunk(&self, id: &str) -> Option<&AveChunk> {
        self.ave_chunks.iter().find(|a| a.id == id)
    }

    /// Element (i, j), both from 1, of fix ave/chunk `id`'s global array (thermo's
    /// f_ID[i][j], whose indices thermo_style checked).
    pub(crate) fn fix_array_value(&self, id: &str, i: usize, j: usize) -> Result<f64, Diagnostic> {
        let a = self
            .find_ave_chunk(id)
            .ok_or_else(|| Diagnostic::error("Could not find thermo fix ID"))?;
        let ci = self.find_compute(&a.chunk).ok_or_else(|| {
            Diagnostic::error("Chunk/atom compute does not exist for fix ave/chunk")
        })?;
        Ok(a.array(i, j, self.chunk_state(ci)?))
    }

    /// `fix ID group ave/chunk ...`.
    pub(crate) fn cmd_fix_ave_chunk(
        &mut self,
        cmd: &Command,
        vars: &Variables,
    ) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "fix ID")?;
        let group = cmd.arg(1, "group ID")?;
        if self.world.group_bit(&group.text).is_none() {
            return Err(err_at(group, "Could not find fix group ID"));
        }
        if self.observer_exists(&id.text) || self.physics.has_fix(&id.text) {
            return Err(err_at(
                id,
                "Replacing an existing fix with fix ave/chunk is not supported by lmp-rs yet",
            ));
        }
        let num =
            |k: usize, what: &str| -> Result<i64, Diagnostic> { parse_i64(cmd.arg(k, what)?) };
        let (nevery, nrepeat, nfreq) = (num(3, "Nevery")?, num(4, "Nrepeat")?, num(5, "Nfreq")?);
        let chunk_w = cmd.arg(6, "chunk ID")?;
        let rest = &cmd.args[7..];
        let is_value = |w: &Word| {
            KEYWORDS.iter().any(|(k, _)| *k == w.text)
                || ["c_", "f_", "v_"].iter().any(|p| w.text.starts_with(p))
        };
        let nwords = rest.iter().position(|w| !is_value(w)).unwrap_or(rest.len());
        if nwords == 0 {
            return Err(err_at(&cmd.name, "No values in fix ave/chunk command"));
        }
        let words = self.expand_wildcards(&rest[..nwords], false)?;
        let opts = parse_options(&rest[nwords..])?;
        let at = &cmd.args[3];
        if nevery <= 0 || nrepeat <= 0 || nfreq <= 0 {
            return Err(illegal(at));
        }
        if nfreq % nevery != 0 || nrepeat * nevery > nfreq {
            return Err(illegal(at));
        }
        let mut inputs = Vec::with_capacity(words.len());
        for w in &words {
            inputs.push(self.ave_chunk_input(w, vars)?);
        }
        let ci = self.find_compute(&chunk_w.text).ok_or_else(|| {
            err_at(
                chunk_w,
                "Chunk/atom compute does not exist for fix ave/chunk",
            )
        })?;
        let chunk = self
            .chunk_state(ci)
            .map_err(|_| err_at(chunk_w, "Fix ave/chunk does not use chunk/atom compute"))?;
        let file = match &opts.file {
            Some(w) if !self.dry_run => {
                let header = header(&id.text, &group.text, &opts, chunk, &words);
                Some(open_file(w, &header)?)
            }
            _ => None,
        };
        let dimension = self.world.domain.as_ref().map_or(3, |d| d.dimension) as f64;
        self.observer_serial += 1;
        let mut a = AveChunk {
            id: id.text.clone(),
            group: group.text.clone(),
            serial: self.observer_serial,
            nevery,
            nrepeat: nrepeat as usize,
            nfreq,
            chunk: chunk_w.text.clone(),
            inputs,
            norm: opts.norm,
            ave: opts.ave,
            adof: opts.adof.unwrap_or(dimension),
            cdof: opts.cdof,
            format: opts.format,
            file,
            active: false,
            nvalid: 0,
            nvalid_last: -1,
            irepeat: 0,
            lock_forever: false,
            nchunk: 1,
            maxchunk: 0,
            count_one: Vec::new(),
            count_many: Vec::new(),
            count_sum: Vec::new(),
            count_total: Vec::new(),
            count_list: Vec::new(),
            values_one: Vec::new(),
            values_many: Vec::new(),
            values_sum: Vec::new(),
            values_total: Vec::new(),
            values_list: Vec::new(),
            iwindow: 0,
            window_full: false,
            normcount: 0,
        };
        a.allocate();
        a.nvalid = a.next_valid(self.world.ntimestep);
        self.ave_chunks.push(a);
        Ok(())
    }

    /// One value word and the checks LAMMPS makes at the fix command.
    fn ave_chunk_input(&self, w: &Word, vars: &Variables) -> Result<Input, Diagnostic> {
        if let Some((_, v)) = KEYWORDS.iter().find(|(k, _)| *k == w.text) {
            return Ok(v.clone());
        }
        let m = |s: &str| err_at(w, s.to_string());
        let Some((kind, id, idx)) = split_reference(&w.text) else {
            return Err(m("Invalid fix ave/chunk command"));
        };
        let idx = idx.map_err(|_| m("Invalid fix ave/chunk command"))?;
        match kind {
            'c' => {
                let ci = self
                    .find_compute(id)
                    .ok_or_else(|| m("Compute ID for fix ave/chunk does not exist"))?;
                let cols = self.computes[ci]
                    .peratom_cols()
                    .ok_or_else(|| m("Fix ave/chunk compute does not calculate per-atom values"))?;
                if idx == 0 && cols != 0 {
                    return Err(m(
                        "Fix ave/chunk compute does not calculate a per-atom vector",
                    ));
                }
                if idx > 0 && cols == 0 {
                    return Err(m(
                        "Fix ave/chunk compute does not calculate a per-atom array",
                    ));
                }
                if idx > cols {
                    return Err(m("Fix ave/chunk compute vector is accessed out-of-range"));
                }
                Ok(Input::Compute(id.to_string(), idx))
            }
            'f' => {
                let cols = match self.find_ave_atom(id) {
                    Some(a) => a.peratom_cols(),
                    None if self.observer_exists(id) || self.physics.has_fix(id) => {
                        return Err(m("Fix ave/chunk fix does not calculate per-atom values"))
                    }
                    None => return Err(m("Fix ID for fix ave/chunk does not exist")),
                };
                if idx == 0 && cols != 0 {
                    return Err(m("Fix ave/chunk fix does not calculate a per-atom vector"));
                }
                if idx > 0 && cols == 0 {
                    return Err(m("Fix ave/chunk fix does not calculate a per-atom array"));
                }
                if idx > cols {
                    return Err(m("Fix ave/chunk fix vector is accessed out-of-range"));
                }
                Ok(Input::Fix(id.to_string(), idx))
            }
            _ => {
                if !vars.exists(id) {
                    return Err(m("Variable name for fix ave/chunk does not exist"));
                }
                if !vars.is_atom_style(id) || idx > 0 {
                    return Err(m("Fix ave/chunk variable is not atom-style variable"));
                }
                Ok(Input::Var(id.to_string()))
            }
        }
    }

    /// Each run's init: the chunk compute and the inputs must still exist; an epoch that
    /// a reset left behind restarts.
    pub(crate) fn ave_chunk_init(&mut self) -> Result<(), Diagnostic> {
        let step = self.world.ntimestep;
        for k in 0..self.ave_chunks.len() {
            let a = &self.ave_chunks[k];
            let ok = self
                .find_compute(&a.chunk)
                .is_some_and(|ci| self.chunk_state(ci).is_ok());
            if !ok {
                return Err(Diagnostic::error(
                    "Chunk/atom compute does not exist for fix ave/chunk",
                ));
            }
            for v in &a.inputs {
                match v {
                    Input::Compute(id, _) if self.find_compute(id).is_none() => {
                        return Err(Diagnostic::error(
                            "Compute ID for fix ave/chunk does not exist",
                        ))
                    }
                    Input::Fix(id, _) => match self.find_ave_atom(id) {
                        None => {
                            return Err(Diagnostic::error(
                                "Fix ID for fix ave/chunk does not exist",
                            ))
                        }
                        Some(f) if a.nevery % f.nfreq != 0 => {
                            return Err(Diagnostic::error(
                                "Fix for fix ave/chunk not computed at compatible time",
                            ))
                        }
                        _ => {}
                    },
                    _ => {}
                }
            }
            let a = &mut self.ave_chunks[k];
            a.active = true;
            if a.nvalid < step {
                a.irepeat = 0;
                a.nvalid = a.next_valid(step);
            }
        }
        Ok(())
    }

    /// end_of_step() of ave/chunk fix `k` (setup: always called; else on multiples of
    /// Nevery).
    pub(crate) fn ave_chunk_end_of_step(
        &mut self,
        k: usize,
        vars: &mut Variables,
        setup: bool,
    ) -> Result<(), Diagnostic> {
        let step = self.world.ntimestep;
        let a = &self.ave_chunks[k];
        if !a.active || (!setup && step % a.nevery != 0) {
            return Ok(());
        }
        if step < a.nvalid_last || step > a.nvalid {
            return Err(Diagnostic::error(
                "Invalid timestep reset for fix ave/chunk",
            ));
        }
        if step != a.nvalid {
            return Ok(());
        }
        let (fix_id, chunk_id) = (a.id.clone(), a.chunk.clone());
        let ci = self.compute_by_id(&chunk_id)?;
        self.ave_chunks[k].nvalid_last = step;
        let a = &self.ave_chunks[k];
        let (nrepeat, ave, nevery) = (a.nrepeat, a.ave, a.nevery);
        let density = a
            .inputs
            .iter()
            .any(|v| matches!(v, Input::DensityNumber | Input::DensityMass));
        let (irepeat, lock_forever) = (a.irepeat, a.lock_forever);
        if irepeat == 0 {
            let nchunk = self.chunk_setup(ci)?;
            let a = &mut self.ave_chunks[k];
            a.nchunk = nchunk;
            a.allocate();
            if nrepeat > 1 && ave == Ave::One {
                let stop = step + (nrepeat as i64 - 1) * nevery;
                self.chunk_lock(ci, &fix_id, step, stop)?;
            } else if ave != Ave::One && !lock_forever {
                self.chunk_lock(ci, &fix_id, step, -1)?;
                self.ave_chunks[k].lock_forever = true;
            }
            let a = &mut self.ave_chunks[k];
            for m in 0..a.nchunk {
                a.count_many[m] = 0.0;
                a.count_sum[m] = 0.0;
                a.values_many[m].iter_mut().for_each(|x| *x = 0.0);
            }
        } else if density {
            self.chunk_setup(ci)?;
        }
        self.ave_chunk_sample(k, ci, vars)?;
        let volume = self.chunk_state(ci)?.volume;
        let u = self.world.units;
        // LAMMPS's mv2d is 1 in the lj and si unit styles lmp-rs runs
        let mv2d = 1.0;
        let a = &mut self.ave_chunks[k];
        a.fold_sample(volume, u.mvv2e, u.boltz, mv2d);
        a.irepeat += 1;
        if a.irepeat < a.nrepeat {
            a.nvalid += a.nevery;
            return Ok(());
        }
        a.irepeat = 0;
        a.nvalid = step + a.nfreq - (a.nrepeat as i64 - 1) * a.nevery;
        if nrepeat > 1 && ave == Ave::One {
            self.chunk_unlock(ci, &fix_id);
        }
        let a = &mut self.ave_chunks[k];
        a.finish_epoch(volume, u.mvv2e, u.boltz, mv2d);
        let shortest = self.world.lammps.semantics().ave_chunk_count_shortest;
        let chunk = self.chunk_state(ci)?.clone();
        let a = &mut self.ave_chunks[k];
        a.write_block(step, &chunk, shortest).map_err(|e| {
            Diagnostic::error(format!(
                "Error writing averaged chunk data of fix {}: {e}",
                a.id
            ))
        })
    }

    /// One sample: counts and per-chunk sums of every input, in local atom order.
    fn ave_chunk_sample(
        &mut self,
        k: usize,
        ci: usize,
        vars: &mut Variables,
    ) -> Result<(), Diagnostic> {
        let ichunk = self.chunk_ids(ci)?;
        let a = &self.ave_chunks[k];
        let bit = self
            .world
            .group_bit(&a.group)
            .ok_or_else(|| Diagnostic::error("Fix ave/chunk group no longer exists"))?;
        let inputs = a.inputs.clone();
        let nchunk = a.nchunk;
        self.clear_compute_caches();
        let mut columns: Vec<Option<Vec<f64>>> = Vec::with_capacity(inputs.len());
        for v in &inputs {
            columns.push(match v {
                Input::Compute(id, col) => {
                    let idx = self.compute_by_id(id)?;
                    Some(self.compute_peratom(idx, *col, Some(vars))?)
                }
                Input::Fix(id, col) => Some(
                    self.find_ave_atom(id)
                        .map(|f| f.column(*col))
                        .ok_or_else(|| {
                            Diagnostic::error("Fix ID for fix ave/chunk does not exist")
                        })?,
                ),
                Input::Var(name) => Some(vars.evaluate_atom(name, self).map_err(Diagnostic::from)?),
                _ => None,
            });
        }
        let atoms = &self.world.atoms;
        let a = &mut self.ave_chunks[k];
        for m in 0..nchunk {
            a.count_one[m] = 0.0;
            a.values_one[m].iter_mut().for_each(|x| *x = 0.0);
        }
        let member = |i: usize| atoms.mask[i] & bit != 0 && ichunk[i] > 0;
        for i in 0..atoms.len() {
            if member(i) {
                if let Some(c) = a.count_one.get_mut(ichunk[i] as usize - 1) {
                    *c += 1.0;
                }
            }
        }
        for (j, v) in inputs.iter().enumerate() {
            for i in 0..atoms.len() {
                if !member(i) {
                    continue;
                }
                let x = match v {
                    Input::V(d) => atoms.v[i][*d],
                    Input::F(d) => atoms.f[i][*d],
                    Input::DensityNumber => 1.0,
                    Input::DensityMass | Input::Mass => atoms.rmass[i],
                    Input::Temp => {
                        let w = atoms.v[i];
                        (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * atoms.rmass[i]
                    }
                    _ => columns[j]
                        .as_ref()
                        .and_then(|c| c.get(i))
                        .copied()
                        .unwrap_or(0.0),
                };
                if let Some(row) = a.values_one.get_mut(ichunk[i] as usize - 1) {
                    row[j] += x;
                }
            }
        }
        Ok(())
    }

    /// `unfix ID` of an ave/chunk fix: its lock on the chunk compute goes with it.
    pub(crate) fn unfix_ave_chunk(&mut self, id: &str) -> bool {
        let Some(k) = self.ave_chunks.iter().position(|a| a.id == id) else {
            return false;
        };
        let a = self.ave_chunks.remove(k);
        if a.ave != Ave::One {
            if let Some(ci) = self.find_compute(&a.chunk) {
                self.chunk_unlock(ci, &a.id);
            }
        }
        true
    }
}
