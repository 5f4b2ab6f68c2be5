//! The column words of `dump custom`, `dump local` and the dump styles built on them:
//! per-atom attributes, `c_`/`f_`/`v_` references, and dump local's entries.

use super::dump::DumpColumn;
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, split_reference};
use crate::engine::state::atomfield::AtomField;
use crate::engine::Engine;
use crate::script::command::Word;
use crate::script::vars::variables::Variables;

impl Engine {
    /// A dump local column: `index`, `c_ID` or `c_ID[i]` of a local compute.
    pub(super) fn parse_local_column(&self, w: &Word) -> Result<DumpColumn, Diagnostic> {
        if w.text == "index" {
            return Ok(DumpColumn::Index);
        }
        match split_reference(&w.text) {
            Some(('c', id, idx)) => {
                let idx = idx.map_err(|_| err_at(w, "Invalid attribute in dump local command"))?;
                let ci = self
                    .find_compute(id)
                    .ok_or_else(|| err_at(w, "Could not find dump local compute ID"))?;
                match (self.computes[ci].local_cols(), idx) {
                    (None, _) => Err(err_at(w, "Dump local compute does not compute local info")),
                    (Some(n), 0) if n > 0 => Err(err_at(
                        w,
                        "Dump local compute does not calculate local vector",
                    )),
                    (Some(0), i) if i > 0 => Err(err_at(
                        w,
                        "Dump local compute does not calculate local array",
                    )),
                    (Some(n), i) if i > n => Err(err_at(
                        w,
                        "Dump local compute vector is accessed out-of-range",
                    )),
                    (Some(_), i) => Ok(DumpColumn::Local(id.into(), i)),
                }
            }
            Some(('f', id, _)) => Err(err_at(
                w,
                if self.physics.has_fix(id) {
                    "Dump local fix columns are not supported by lmp-rs yet"
                } else {
                    "Could not find dump local fix ID"
                },
            )),
            _ => Err(err_at(w, "Invalid attribute in dump local command")),
        }
    }

    pub(super) fn parse_dump_column(
        &self,
        w: &Word,
        vars: &Variables,
    ) -> Result<DumpColumn, Diagnostic> {
        if let Some(f) = AtomField::parse(&w.text) {
            return Ok(DumpColumn::Atom(f));
        }
        match split_reference(&w.text) {
            Some(('c', id, idx)) => {
                let idx = idx.map_err(|_| err_at(w, "Invalid attribute in dump custom command"))?;
                let ci = self.find_compute(id).ok_or_else(|| {
                    err_at(w, format!("Could not find dump custom compute ID: {id}"))
                })?;
                match (self.computes[ci].peratom_cols(), idx) {
                    (None, _) => Err(err_at(
                        w,
                        format!("Dump custom compute {id} does not compute per-atom info"),
                    )),
                    (Some(0), 0) => Ok(DumpColumn::Compute(id.into(), 0)),
                    (Some(0), _) => Err(err_at(
                        w,
                        format!("Dump custom compute {id} does not calculate per-atom array"),
                    )),
                    (Some(_), 0) => Err(err_at(
                        w,
                        format!("Dump custom compute {id} does not calculate per-atom vector"),
                    )),
                    (Some(n), i) if i > n => Err(err_at(
                        w,
                        format!("Dump custom compute {id} vector is accessed out-of-range"),
                    )),
                    (Some(_), i) => Ok(DumpColumn::Compute(id.into(), i)),
                }
            }
            Some(('v', name, Ok(0))) => {
                if !vars.exists(name) {
                    return Err(err_at(
                        w,
                        format!("Could not find dump custom variable name {name}"),
                    ));
                }
                if !vars.is_atom_style(name) {
                    return Err(err_at(
                        w,
                        format!("Dump custom variable {name} is not atom-style variable"),
                    ));
                }
                Ok(DumpColumn::Variable(name.into()))
            }
            Some(('f', id, _))
                if self
                    .physics
                    .is_heat_property(w.text[2..].strip_suffix("[0]").unwrap_or(id)) =>
            {
                let name = w.text[2..].strip_suffix("[0]").unwrap_or(id);
                Ok(DumpColumn::Heat(name.into()))
            }
            Some(('f', id, idx)) => {
                let idx = idx.map_err(|_| err_at(w, "Invalid attribute in dump custom command"))?;
                let Some(f) = self.find_ave_atom(id) else {
                    if self.observer_exists(id) || self.physics.has_fix(id) {
                        return Err(err_at(
                            w,
                            format!("Dump custom fix {id} does not compute per-atom info"),
                        ));
                    }
                    return Err(err_at(
                        w,
                        format!("Could not find dump custom fix ID: {id}"),
                    ));
                };
                match (f.peratom_cols(), idx) {
                    (0, 0) => Ok(DumpColumn::Fix(id.into(), 0)),
                    (0, _) => Err(err_at(
                        w,
                        format!("Dump custom fix {id} does not compute per-atom array"),
                    )),
                    (_, 0) => Err(err_at(
                        w,
                        format!("Dump custom fix {id} does not compute per-atom vector"),
                    )),
                    (n, i) if i > n => Err(err_at(
                        w,
                        format!("Dump custom fix {id} vector is accessed out-of-range"),
                    )),
                    (_, i) => Ok(DumpColumn::Fix(id.into(), i)),
                }
            }
            _ => {
                let known = [
                    "mol", "proc", "procp1", "element", "q", "xs", "ys", "zs", "xsu", "ysu", "zsu",
                    "mux", "muy", "muz", "mu", "angmomx", "angmomy", "angmomz",
                ];
                if known.contains(&w.text.as_str()) {
                    Err(err_at(
                        w,
                        format!(
                            "Dump custom attribute {} is not supported by lmp-rs yet",
                            w.text
                        ),
                    ))
                } else {
                    Err(err_at(
                        w,
                        format!("Invalid attribute {} in dump custom command", w.text),
                    ))
                }
            }
        }
    }
}
