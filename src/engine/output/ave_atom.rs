//! `fix ID group ave/atom Nevery Nrepeat Nfreq value ...`: per-atom averages of x y z vx vy
//! vz fx fy fz, c_ID, c_ID[i], f_ID, f_ID[i] and v_name over Nrepeat samples Nevery apart,
//! finished on multiples of Nfreq (LAMMPS 2021's fix_ave_atom.cpp: the sum of the samples
//! divided by Nrepeat; atoms outside the group hold 0). LAMMPS keeps the values in a
//! per-atom array that moves with its atom through sorts and deletions, so here they are
//! kept by atom ID. Dumps read it as f_ID / f_ID[i], fix ave/chunk as an input.

use std::collections::HashMap;

use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, parse_i64, split_reference};
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "ave/atom",
    Fix,
    Full,
    "x y z vx vy vz fx fy fz, c_ID, c_ID[i], f_ID, f_ID[i], v_name, [*]",
)];

#[derive(Clone, Debug, PartialEq)]
enum Input {
    X(usize),
    V(usize),
    F(usize),
    Compute(String, usize),
    Fix(String, usize),
    Var(String),
}

#[derive(Debug)]
pub struct AveAtom {
    pub id: String,
    group: String,
    pub serial: u64,
    nevery: i64,
    nrepeat: usize,
    /// LAMMPS `peratom_freq`.
    pub nfreq: i64,
    inputs: Vec<Input>,
    active: bool,
    nvalid: i64,
    nvalid_last: i64,
    irepeat: usize,
    /// Atom ID -> one value per input.
    values: HashMap<i64, Vec<f64>>,
    /// The IDs of the local atoms, in local order, at the last sample.
    tags: Vec<i64>,
}

impl AveAtom {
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

    pub fn next_sample(&self) -> i64 {
        self.nvalid
    }

    /// 0: a per-atom vector (one value), else the number of columns.
    pub fn peratom_cols(&self) -> usize {
        if self.inputs.len() == 1 {
            0
        } else {
            self.inputs.len()
        }
    }

    /// Column `col` (0: the vector) for the atoms `tags`, in their order.
    pub fn column_for(&self, tags: &[i64], col: usize) -> Vec<f64> {
        let j = col.saturating_sub(1);
        tags.iter()
            .map(|t| {
                self.values
                    .get(t)
                    .and_then(|v| v.get(j))
                    .copied()
                    .unwrap_or(0.0)
            })
            .collect()
    }

    /// Column `col` in the local order of the last sample.
    pub fn column(&self, col: usize) -> Vec<f64> {
        self.column_for(&self.tags, col)
    }

    pub fn inputs(&self) -> (std::collections::BTreeSet<String>, bool) {
        let ids = self
            .inputs
            .iter()
            .filter_map(|v| match v {
                Input::Compute(id, _) => Some(id.clone()),
                _ => None,
            })
            .collect();
        (ids, self.inputs.iter().any(|v| matches!(v, Input::Var(_))))
    }
}

fn illegal(w: &Word) -> Diagnostic {
    err_at(w, "Illegal fix ave/atom command")
}

impl Engine {
    pub(crate) fn find_ave_atom(&self, id: &str) -> Option<&AveAtom> {
        self.ave_atoms.iter().find(|a| a.id == id)
    }

    /// Whether an output-side fix (ave/time, ave/chunk, ave/atom) has this ID.
    pub(crate) fn observer_exists(&self, id: &str) -> bool {
        self.find_ave_time(id).is_some()
            || self.find_ave_chunk(id).is_some()
            || self.find_ave_atom(id).is_some()
    }

    /// `fix ID group ave/atom ...`.
    pub(crate) fn cmd_fix_ave_atom(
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
                "Replacing an existing fix with fix ave/atom is not supported by lmp-rs yet",
            ));
        }
        let num =
            |k: usize, what: &str| -> Result<i64, Diagnostic> { parse_i64(cmd.arg(k, what)?) };
        let (nevery, nrepeat, nfreq) = (num(3, "Nevery")?, num(4, "Nrepeat")?, num(5, "Nfreq")?);
        if cmd.args.len() < 7 {
            return Err(illegal(&cmd.name));
        }
        let words = self.expand_wildcards(&cmd.args[6..], false)?;
        let mut inputs = Vec::with_capacity(words.len());
        for w in &words {
            inputs.push(self.ave_atom_input(w, vars)?);
        }
        let at = &cmd.args[3];
        if nevery <= 0 || nrepeat <= 0 || nfreq <= 0 {
            return Err(illegal(at));
        }
        if nfreq % nevery != 0 || nrepeat * nevery > nfreq {
            return Err(illegal(at));
        }
        for (w, v) in words.iter().zip(&inputs) {
            if let Input::Fix(fid, _) = v {
                let ok = self
                    .find_ave_atom(fid)
                    .is_some_and(|f| nevery % f.nfreq == 0);
                if !ok {
                    return Err(err_at(
                        w,
                        "Fix for fix ave/atom not computed at compatible time",
                    ));
                }
            }
        }
        self.observer_serial += 1;
        let mut a = AveAtom {
            id: id.text.clone(),
            group: group.text.clone(),
            serial: self.observer_serial,
            nevery,
            nrepeat: nrepeat as usize,
            nfreq,
            inputs,
            active: false,
            nvalid: 0,
            nvalid_last: -1,
            irepeat: 0,
            values: HashMap::new(),
            tags: self.world.atoms.tag.clone(),
        };
        a.nvalid = a.next_valid(self.world.ntimestep);
        self.ave_atoms.push(a);
        Ok(())
    }

    fn ave_atom_input(&self, w: &Word, vars: &Variables) -> Result<Input, Diagnostic> {
        let fields = ["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"];
        if let Some(k) = fields.iter().position(|f| *f == w.text) {
            return Ok(match k / 3 {
                0 => Input::X(k % 3),
                1 => Input::V(k % 3),
                _ => Input::F(k % 3),
            });
        }
        let m = |s: &str| err_at(w, s.to_string());
        let Some((kind, id, idx)) = split_reference(&w.text) else {
            return Err(illegal(w));
        };
        let idx = idx.map_err(|_| illegal(w))?;
        match kind {
            'c' => {
                let ci = self
                    .find_compute(id)
                    .ok_or_else(|| m("Compute ID for fix ave/atom does not exist"))?;
                let cols = self.computes[ci]
                    .peratom_cols()
                    .ok_or_else(|| m("Fix ave/atom compute does not calculate per-atom values"))?;
                if idx == 0 && cols != 0 {
                    return Err(m(
                        "Fix ave/atom compute does not calculate a per-atom vector",
                    ));
                }
                if idx > 0 && cols == 0 {
                    return Err(m(
                        "Fix ave/atom compute does not calculate a per-atom array",
                    ));
                }
                if idx > cols {
                    return Err(m("Fix ave/atom compute array is accessed out-of-range"));
                }
                Ok(Input::Compute(id.to_string(), idx))
            }
            'f' => {
                let cols = match self.find_ave_atom(id) {
                    Some(a) => a.peratom_cols(),
                    None if self.observer_exists(id) || self.physics.has_fix(id) => {
                        return Err(m("Fix ave/atom fix does not calculate per-atom values"))
                    }
                    None => return Err(m("Fix ID for fix ave/atom does not exist")),
                };
                if idx == 0 && cols != 0 {
                    return Err(m("Fix ave/atom fix does not calculate a per-atom vector"));
                }
                if idx > 0 && cols == 0 {
                    return Err(m("Fix ave/atom fix does not calculate a per-atom array"));
                }
                if idx > cols {
                    return Err(m("Fix ave/atom fix array is accessed out-of-range"));
                }
                Ok(Input::Fix(id.to_string(), idx))
            }
            _ => {
                if !vars.exists(id) {
                    return Err(m("Variable name for fix ave/atom does not exist"));
                }
                if !vars.is_atom_style(id) || idx > 0 {
                    return Err(m("Fix ave/atom variable is not atom-style variable"));
                }
                Ok(Input::Var(id.to_string()))
            }
        }
    }

    /// Each run's init: inputs must still exist; an epoch a reset left behind restarts.
    pub(crate) fn ave_atom_init(&mut self) -> Result<(), Diagnostic> {
        let step = self.world.ntimestep;
        for k in 0..self.ave_atoms.len() {
            for v in &self.ave_atoms[k].inputs {
                let gone = match v {
                    Input::Compute(id, _) => self.find_compute(id).is_none(),
                    Input::Fix(id, _) => self.find_ave_atom(id).is_none(),
                    _ => false,
                };
                if gone {
                    return Err(Diagnostic::error(match v {
                        Input::Compute(..) => "Compute ID for fix ave/atom does not exist",
                        _ => "Fix ID for fix ave/atom does not exist",
                    }));
                }
            }
            let a = &mut self.ave_atoms[k];
            a.active = true;
            if a.nvalid < step {
                a.irepeat = 0;
                a.nvalid = a.next_valid(step);
            }
        }
        Ok(())
    }

    /// end_of_step() of ave/atom fix `k`.
    pub(crate) fn ave_atom_end_of_step(
        &mut self,
        k: usize,
        vars: &mut Variables,
        setup: bool,
    ) -> Result<(), Diagnostic> {
        let step = self.world.ntimestep;
        let a = &self.ave_atoms[k];
        if !a.active || (!setup && step % a.nevery != 0) {
            return Ok(());
        }
        if step < a.nvalid_last || step > a.nvalid {
            return Err(Diagnostic::error("Invalid timestep reset for fix ave/atom"));
        }
        if step != a.nvalid {
            return Ok(());
        }
        let bit = self
            .world
            .group_bit(&a.group)
            .ok_or_else(|| Diagnostic::error("Fix ave/atom group no longer exists"))?;
        let inputs = a.inputs.clone();
        self.ave_atoms[k].nvalid_last = step;
        self.clear_compute_caches();
        let mut columns: Vec<Option<Vec<f64>>> = Vec::with_capacity(inputs.len());
        for v in &inputs {
            columns.push(match v {
                Input::Compute(id, col) => {
                    let ci = self.find_compute(id).ok_or_else(|| {
                        Diagnostic::error("Compute ID for fix ave/atom does not exist")
                    })?;
                    Some(self.compute_peratom(ci, *col, Some(vars))?)
                }
                Input::Fix(id, col) => Some(
                    self.find_ave_atom(id)
                        .map(|f| f.column_for(&self.world.atoms.tag, *col))
                        .ok_or_else(|| {
                            Diagnostic::error("Fix ID for fix ave/atom does not exist")
                        })?,
                ),
                Input::Var(name) => Some(vars.evaluate_atom(name, self).map_err(Diagnostic::from)?),
                _ => None,
            });
        }
        let atoms = &self.world.atoms;
        let a = &mut self.ave_atoms[k];
        let nv = inputs.len();
        if a.irepeat == 0 {
            a.values.clear();
        }
        for i in 0..atoms.len() {
            let row = a
                .values
                .entry(atoms.tag[i])
                .or_insert_with(|| vec![0.0; nv]);
            if atoms.mask[i] & bit == 0 {
                continue;
            }
            for (j, v) in inputs.iter().enumerate() {
                row[j] += match v {
                    Input::X(d) => atoms.x[i][*d],
                    Input::V(d) => atoms.v[i][*d],
                    Input::F(d) => atoms.f[i][*d],
                    _ => columns[j]
                        .as_ref()
                        .and_then(|c| c.get(i))
                        .copied()
                        .unwrap_or(0.0),
                };
            }
        }
        a.tags.clone_from(&atoms.tag);
        a.irepeat += 1;
        if a.irepeat < a.nrepeat {
            a.nvalid += a.nevery;
            return Ok(());
        }
        a.irepeat = 0;
        a.nvalid = step + a.nfreq - (a.nrepeat as i64 - 1) * a.nevery;
        let repeat = a.nrepeat as f64;
        for row in a.values.values_mut() {
            row.iter_mut().for_each(|x| *x /= repeat);
        }
        Ok(())
    }

    /// `unfix ID` of an ave/atom fix (true when it was one).
    pub(crate) fn unfix_ave_atom(&mut self, id: &str) -> bool {
        let n = self.ave_atoms.len();
        self.ave_atoms.retain(|a| a.id != id);
        self.ave_atoms.len() != n
    }

    /// The end of a step (and `Modify::setup`): every observing fix in definition order.
    pub(crate) fn observers_end_of_step(
        &mut self,
        vars: &mut Variables,
        setup: bool,
    ) -> Result<(), Diagnostic> {
        self.observers_end_of_step_in(vars, setup, |_| true)
    }

    /// [`Engine::observers_end_of_step`] of the observers whose serial `take` accepts.
    pub(crate) fn observers_end_of_step_in(
        &mut self,
        vars: &mut Variables,
        setup: bool,
        take: impl Fn(u64) -> bool,
    ) -> Result<(), Diagnostic> {
        let mut order: Vec<(u64, u8, usize)> = Vec::new();
        order.extend(
            self.ave_times
                .iter()
                .enumerate()
                .map(|(k, a)| (a.serial, 0, k)),
        );
        order.extend(
            self.ave_chunks
                .iter()
                .enumerate()
                .map(|(k, a)| (a.serial, 1, k)),
        );
        order.extend(
            self.ave_atoms
                .iter()
                .enumerate()
                .map(|(k, a)| (a.serial, 2, k)),
        );
        order.retain(|&(serial, _, _)| take(serial));
        order.sort_unstable();
        for (_, kind, k) in order {
            match kind {
                0 => self.ave_time_sample(k, vars, setup)?,
                1 => self.ave_chunk_end_of_step(k, vars, setup)?,
                _ => self.ave_atom_end_of_step(k, vars, setup)?,
            }
        }
        Ok(())
    }

    /// Each run's init of every observing fix.
    pub(crate) fn observers_init(&mut self) -> Result<(), Diagnostic> {
        self.ave_time_init()?;
        self.ave_chunk_init()?;
        self.ave_atom_init()
    }
}
