//! LAMMPS variables: index, loop, world, universe, uloop, string, getenv, file, atomfile,
//! format, equal, vector, atom, internal, python (only the styles lmp-rs supports are
//! accepted; the rest are reported as unsupported).
//!
//! STUB: the front end fills this in; the signatures below are the contract the engine
//! codes against.

use crate::command::EvalContext;

/// The variable store of one session.
#[derive(Debug, Default)]
pub struct Variables {}

impl Variables {
    /// Value of an equal-style (or any numeric-valued) variable, as `v_name` in thermo
    /// output, `fix move variable` or `fix setforce v_name` uses it.
    pub fn evaluate_equal(&mut self, name: &str, ctx: &mut dyn EvalContext) -> Result<f64, String> {
        let _ = ctx;
        Err(format!("Invalid variable name '{name}'"))
    }

    /// Value of an atom-style variable, one entry per local atom.
    pub fn evaluate_atom(
        &mut self,
        name: &str,
        ctx: &mut dyn EvalContext,
    ) -> Result<Vec<f64>, String> {
        let _ = ctx;
        Err(format!("Invalid variable name '{name}'"))
    }

    /// Whether `name` is an atom-style variable.
    pub fn is_atom_style(&self, name: &str) -> bool {
        let _ = name;
        false
    }

    /// Whether a variable called `name` exists.
    pub fn exists(&self, name: &str) -> bool {
        let _ = name;
        false
    }
}
