//! `compute reduce mode inputs...`: sum, sumsq, min, max, ave or avesq over the group of
//! atom attributes, per-atom computes and atom-style variables, or over the rows of a
//! local compute (compute_reduce.cpp).

use super::{compute_style_any, ComputeStyle, Invocation, Reads, StyleArgs, BIG};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal, split_reference};
use crate::engine::state::atomfield::AtomField;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};
use crate::script::command::{Command, Word};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "reduce",
    K,
    Partial,
    "sum sumsq min max ave avesq of x v f, per-atom c_ and atom-style v_; replace refused",
)];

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

/// `compute reduce mode inputs...`: a scalar for one input, else a vector.
#[derive(Clone, Debug)]
pub(crate) struct Reduce {
    mode: ReduceMode,
    inputs: Vec<ReduceInput>,
}

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    let StyleArgs {
        cmd, args, style_w, ..
    } = *a;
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
    let expanded = engine.expand_wildcards(&args[1..], false)?;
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
        inputs.push(parse_reference(engine, a.vars, cmd, w)?);
    }
    if inputs.is_empty() {
        return Err(illegal(cmd, mode_w, "no values to reduce"));
    }
    Ok(Box::new(Reduce { mode, inputs }))
}

impl ComputeStyle for Reduce {
    fn name(&self) -> &'static str {
        "reduce"
    }
    fn has_scalar(&self) -> bool {
        self.inputs.len() == 1
    }
    fn vector_len(&self) -> usize {
        if self.inputs.len() > 1 {
            self.inputs.len()
        } else {
            0
        }
    }
    fn extensive_scalar(&self) -> bool {
        matches!(self.mode, ReduceMode::Sum | ReduceMode::SumSq)
    }
    fn extensive_vector(&self) -> bool {
        self.extensive_scalar()
    }
    fn reads(&self) -> Reads {
        let mut ids = Vec::new();
        for input in &self.inputs {
            match input {
                ReduceInput::Compute(c, _) | ReduceInput::Local(c, _) => ids.push(c.clone()),
                ReduceInput::Variable(_) => return Reads::Any,
                ReduceInput::Atom(_) => {}
            }
        }
        Reads::Computes(ids)
    }
    fn scalar(
        &self,
        engine: &mut Engine,
        at: Invocation,
        vars: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        engine
            .reduce_one(self.mode, &self.inputs[0], at.bit, vars)
            .map(Some)
    }
    fn vector(
        &self,
        engine: &mut Engine,
        at: Invocation,
        i: usize,
        vars: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        engine
            .reduce_one(self.mode, &self.inputs[i - 1], at.bit, vars)
            .map(Some)
    }
    compute_style_any!();
}

/// A `c_ID[i]`, `f_ID` or `v_name` input, checked against what the compute provides.
fn parse_reference(
    engine: &Engine,
    vars: &Variables,
    cmd: &Command,
    w: &Word,
) -> Result<ReduceInput, Diagnostic> {
    match split_reference(&w.text) {
        Some(('c', id, idx)) => {
            let idx = idx.map_err(|_| illegal(cmd, w, "bad index"))?;
            let ci = engine
                .find_compute(id)
                .ok_or_else(|| err_at(w, "Compute ID for compute reduce does not exist"))?;
            let c = &engine.computes[ci];
            if let (None, Some(n)) = (c.peratom_cols(), c.local_cols()) {
                let msg = match idx {
                    0 if n > 0 => Some("Compute reduce compute does not calculate a local vector"),
                    i if i > 0 && n == 0 => {
                        Some("Compute reduce compute does not calculate a local array")
                    }
                    i if i > n => Some("Compute reduce compute array is accessed out-of-range"),
                    _ => None,
                };
                if let Some(m) = msg {
                    return Err(err_at(w, m));
                }
                return Ok(ReduceInput::Local(id.to_string(), idx));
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
                    return Err(err_at(w, "Compute reduce compute calculates global values"))
                }
            }
            Ok(ReduceInput::Compute(id.to_string(), idx))
        }
        Some(('f', _, _)) => Err(err_at(
            w,
            "compute reduce of fix values is not supported by lmp-rs yet",
        )),
        Some(('v', name, Ok(0))) => {
            if !vars.exists(name) {
                return Err(err_at(w, "Variable name for compute reduce does not exist"));
            }
            if !vars.is_atom_style(name) {
                return Err(err_at(
                    w,
                    "Compute reduce variable is not atom-style variable",
                ));
            }
            Ok(ReduceInput::Variable(name.to_string()))
        }
        _ => Err(illegal(
            cmd,
            w,
            &format!("unknown reduce input '{}'", w.text),
        )),
    }
}

impl Engine {
    pub(super) fn reduce_one(
        &mut self,
        mode: ReduceMode,
        input: &ReduceInput,
        bit: u32,
        vars: Option<&mut Variables>,
    ) -> Result<f64, Diagnostic> {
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
            ReduceInput::Local(..) => return Err(Diagnostic::error("compute reduce: local input")),
            ReduceInput::Atom(f) => (0..self.world.atoms.len())
                .map(|i| f.value(&self.world, i))
                .collect(),
            ReduceInput::Compute(id, col) => {
                let ci = self.compute_by_id(id)?;
                self.compute_peratom(ci, *col, None)?
            }
            ReduceInput::Variable(name) => match vars {
                Some(v) => {
                    if !v.is_atom_style(name) {
                        return Err(Diagnostic::error(format!(
                            "Compute reduce variable {name} is not atom-style variable"
                        )));
                    }
                    v.evaluate_atom(name, self).map_err(Diagnostic::from)?
                }
                // check mode integrates nothing, so a placeholder is as good as any value
                None if self.dry_run => return Ok(0.0),
                None => {
                    return Err(Diagnostic::error(format!(
                        "compute reduce of v_{name} inside a variable formula is not supported by lmp-rs yet"
                    )))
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
