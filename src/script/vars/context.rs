//! What a formula asks of the world around it: the simulation ([`EvalContext`]) and the
//! variable store ([`VarStore`]). A leaf, so `expr` imports neither `variables` nor
//! `command`.

use super::error::EvalError;
use super::random::RanMars;

/// Nesting of formulas (parentheses, function arguments, `v_` references) allowed.
pub(crate) const MAX_DEPTH: usize = 128;

/// Resolves the names an expression can refer to. The default methods say there is no
/// simulation box, which is what LAMMPS says before `create_box`.
pub trait EvalContext {
    /// Whether the simulation box exists (`create_box`/`read_data` ran). Before it, LAMMPS
    /// answers every compute, fix, atom or thermo reference in a formula with "Variable
    /// evaluation before simulation box is defined".
    fn box_exists(&self) -> bool {
        false
    }

    /// A thermo keyword (`step`, `time`, `dt`, `atoms`, `vol`, `lx`, `ke`, `press`, `pxx`,
    /// ...). `None` when `name` is not a thermo keyword at all.
    fn thermo_keyword(&mut self, name: &str) -> Option<Result<f64, EvalError>> {
        let _ = name;
        None
    }

    /// `c_ID` (i = 0), `c_ID[i]`, `c_ID[i][j]` as a global value.
    fn compute_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        let _ = (i, j);
        Err(format!("Invalid compute ID '{id}' in variable formula").into())
    }

    /// `f_ID`, `f_ID[i]`, `f_ID[i][j]` as a global value.
    fn fix_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        let _ = (i, j);
        Err(format!("Invalid fix ID '{id}' in variable formula").into())
    }

    /// An indexed atom value such as `x[12]` (name `x`, atom id 12).
    fn atom_value(&mut self, name: &str, id: i64) -> Result<f64, EvalError> {
        let _ = (name, id);
        Err("Variable evaluation before simulation box is defined".into())
    }

    /// A per-atom vector in local atom order for atom-style formulas: atom vectors
    /// (`x`, `vx`, `fx`, `mass`, `type`, `id`, ...) and per-atom `c_ID`, `c_ID[i]`,
    /// `f_ID`, `f_ID[i]`, and the masks `gmask(GROUP)`, `rmask(REGION)`,
    /// `grmask(GROUP,REGION)` (1 or 0 per atom). `None` when `name` is not a per-atom
    /// quantity.
    fn per_atom(&mut self, name: &str) -> Option<Result<Vec<f64>, EvalError>> {
        let _ = name;
        None
    }

    /// Number of atoms in local order (the length of every `per_atom` vector).
    fn nlocal(&self) -> usize {
        0
    }

    /// Group functions: `count(g)`, `mass(g)`, `xcm(g,x)`, `vcm(g,x)`, `fcm(g,x)`,
    /// `bound(g,xmin)`, ... `args` are the words after the group name.
    fn group_function(&mut self, func: &str, group: &str, args: &[&str]) -> Result<f64, EvalError> {
        let _ = (group, args);
        Err(
            format!("Group function {func}() in variable formula before simulation box is defined")
                .into(),
        )
    }

    /// Special functions other than `is_file()` and `is_defined(variable,...)`:
    /// `sum(c_ID)`, `min()`, `max()`, `ave()`, `trap()`, `slope()`, `is_active()`,
    /// `is_defined()`, `is_available()`, ... `args` are the trimmed arguments.
    fn special_function(&mut self, func: &str, args: &[&str]) -> Result<f64, EvalError> {
        let _ = args;
        Err(format!("Special function {func}() in variable formula is not available here").into())
    }

    /// During a run: (first step of the run, last step, timestep size), for `ramp()`,
    /// `vdisplace()`, `swiggle()`, `cwiggle()`. `None` between runs.
    fn run_window(&mut self) -> Option<(i64, i64, f64)> {
        None
    }
}

/// The variables a formula can reference (`v_name`, `v_name[i]`, `${name}` inside
/// brackets, `is_defined(variable,...)`, the generator of `random()`). Implemented by
/// [`super::variables::Variables`].
pub trait VarStore {
    /// Current formula nesting, checked against [`MAX_DEPTH`].
    fn depth_mut(&mut self) -> &mut usize;
    fn exists(&self, name: &str) -> bool;
    fn is_atom_style(&self, name: &str) -> bool;
    fn internal_value(&self, name: &str) -> Option<f64>;
    /// Value of an atom-style variable, one entry per local atom.
    fn evaluate_atom(
        &mut self,
        name: &str,
        ctx: &mut dyn EvalContext,
    ) -> Result<Vec<f64>, EvalError>;
    /// The text `${name}` substitutes (`None`: no such variable, or no text form).
    fn retrieve(
        &mut self,
        name: &str,
        ctx: &mut dyn EvalContext,
    ) -> Result<Option<String>, EvalError>;
    /// The generator of `random()`/`normal()`, seeded on first use.
    fn random_equal(&mut self, seed: i32) -> Result<&mut RanMars, EvalError>;
}
