//! `v_name` arguments of the fixes and the variable evaluation the setup side provides.

use super::args;
use crate::diag::Diagnostic;
use crate::engine::physics::restart::FixState;
use crate::engine::state::world::World;
use crate::engine::version::LammpsVersion;
use crate::script::vars::EvalError;

/// Style of a variable a fix names (`v_name`), as the fixes' init checks need it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarStyle {
    Missing,
    /// equal (or internal) style: one value.
    Equal,
    /// atom style: one value per local atom.
    Atom,
    Other,
}

/// Variable evaluation for fixes during a run (the setup side owns the variables).
pub trait FixVars {
    fn style(&self, name: &str) -> VarStyle;
    fn equal(&mut self, world: &mut World, name: &str) -> Result<f64, EvalError>;
    /// One value per local atom, in local order.
    fn atom(&mut self, world: &mut World, name: &str) -> Result<Vec<f64>, EvalError>;
    /// Some dynamic group is re-evaluated at the post_integrate of `step`.
    fn post_integrate_due(&self, _step: i64) -> bool {
        false
    }
    /// Re-evaluate the dynamic groups due (all of them at `setup`): LAMMPS's fixes
    /// GROUP_ID, at their setup and post_integrate.
    fn post_integrate(&mut self, _world: &mut World, _setup: bool) -> Result<(), EvalError> {
        Ok(())
    }
}

/// No variables (physics driven without the interpreter): every `v_` fails.
pub struct NoVars;

impl FixVars for NoVars {
    fn style(&self, _: &str) -> VarStyle {
        VarStyle::Missing
    }
    fn equal(&mut self, _: &mut World, name: &str) -> Result<f64, EvalError> {
        Err(format!("Variable {name} is not available here").into())
    }
    fn atom(&mut self, _: &mut World, name: &str) -> Result<Vec<f64>, EvalError> {
        Err(format!("Variable {name} is not available here").into())
    }
}

/// A fix argument given as `v_name`, with its values from the last evaluation.
#[derive(Clone, Debug)]
pub struct VarArg {
    pub name: String,
    pub atom: bool,
    pub value: f64,
    pub per_atom: Vec<f64>,
}

impl VarArg {
    pub(super) fn new(name: &str) -> Self {
        VarArg {
            name: name.to_string(),
            atom: false,
            value: 0.0,
            per_atom: Vec::new(),
        }
    }

    /// Value for local atom i.
    pub(super) fn get(&self, i: usize) -> f64 {
        if self.atom {
            self.per_atom.get(i).copied().unwrap_or(0.0)
        } else {
            self.value
        }
    }

    /// The fix's init check: the variable exists and has a style the fix can use.
    pub(super) fn check(
        &self,
        world: &World,
        vars: &dyn FixVars,
        fix: &str,
        atom_ok: bool,
    ) -> Result<VarStyle, Diagnostic> {
        let style = vars.style(&self.name);
        let problem = match style {
            VarStyle::Missing => "does not exist",
            VarStyle::Equal => return Ok(style),
            VarStyle::Atom if atom_ok => return Ok(style),
            _ => "is invalid style",
        };
        Err(Diagnostic::error(variable_message(
            world.lammps,
            fix,
            &self.name,
            problem,
        )))
    }

    /// LAMMPS init's check, then compute_equal / compute_atom.
    pub(super) fn evaluate(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        fix: &str,
        atom_ok: bool,
    ) -> Result<(), Diagnostic> {
        if self.check(world, vars, fix, atom_ok)? == VarStyle::Equal {
            self.atom = false;
            self.value = vars.equal(world, &self.name).map_err(Diagnostic::from)?;
        } else {
            self.atom = true;
            self.per_atom = vars.atom(world, &self.name).map_err(Diagnostic::from)?;
        }
        Ok(())
    }
}

/// A fix's error about its variable, worded as the release words it (2021 never names
/// the variable; 2025 does for setforce and move, each its own way).
fn variable_message(release: LammpsVersion, fix: &str, name: &str, problem: &str) -> String {
    let subject = match (release, fix, problem) {
        (LammpsVersion::Lammps2025, "setforce", _) => format!("Variable {name}"),
        (LammpsVersion::Lammps2025, "move", _) => format!("Variable name {name}"),
        (_, _, "does not exist") => "Variable name".to_string(),
        _ => "Variable".to_string(),
    };
    format!("{subject} for fix {fix} {problem}")
}

/// A constant, `NULL`, or `v_name` argument.
pub(super) fn arg_or_var(
    w: &crate::script::command::Word,
    what: &str,
) -> Result<(Option<f64>, Option<VarArg>), Diagnostic> {
    if let Some(name) = w.text.strip_prefix("v_") {
        return Ok((None, Some(VarArg::new(name))));
    }
    xyz_or_null(w, what).map(|v| (v, None))
}

pub(super) fn xyz_or_null(
    w: &crate::script::command::Word,
    what: &str,
) -> Result<Option<f64>, Diagnostic> {
    if w.text == "NULL" {
        return Ok(None);
    }
    if w.text.starts_with("v_") {
        return Err(Diagnostic::error_at(
            w.span,
            format!(
                "{what}: variable references ('{}') are not supported yet",
                w.text
            ),
        )
        .with_help("give a constant or NULL"));
    }
    args::float(w, what).map(Some)
}

/// `fx fy fz` of `fix setforce|aveforce` (each a constant, NULL or `v_name`); nothing may
/// follow but the refused `region` keyword.
#[allow(clippy::type_complexity)]
pub(super) fn force_components(
    a: &super::Args,
    style: &str,
) -> Result<([Option<f64>; 3], [Option<VarArg>; 3]), Diagnostic> {
    let (cmd, rest) = (a.cmd, a.rest);
    if rest.len() < 3 {
        return Err(args::missing(cmd, "fx fy fz"));
    }
    let (x, y, z) = (
        arg_or_var(&rest[0], &format!("fix {style} fx"))?,
        arg_or_var(&rest[1], &format!("fix {style} fy"))?,
        arg_or_var(&rest[2], &format!("fix {style} fz"))?,
    );
    if let Some(w) = rest.get(3) {
        if w.text == "region" {
            return Err(Diagnostic::error_at(
                w.span,
                format!("fix {style} region is not supported yet"),
            ));
        }
        return Err(args::unknown(w, &format!("fix {style}"), &["region"]));
    }
    Ok(([x.0, y.0, z.0], [x.1, y.1, z.1]))
}

/// The group force a fix saw before changing it (setforce, aveforce, freeze): the fix's
/// global vector `f_ID[1..3]`, kept in restart files.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct ForceBefore(pub(super) [f64; 3]);

impl ForceBefore {
    pub(super) fn element(&self, i: usize) -> Option<f64> {
        self.0.get(i.checked_sub(1)?).copied()
    }

    pub(super) fn save(&self, s: &mut FixState) {
        s.values = self.0.to_vec();
    }

    pub(super) fn load(&mut self, s: &FixState) {
        if let Ok(v) = s.values.as_slice().try_into() {
            self.0 = v;
        }
    }
}

/// The [`super::FixStyle`] vector and restart hooks of a fix whose state is one
/// [`ForceBefore`] field.
macro_rules! force_before_hooks {
    ($field:ident) => {
        fn vector(&self, i: usize) -> Option<f64> {
            self.$field.element(i)
        }

        fn save_restart(&self, s: &mut crate::engine::physics::restart::FixState) {
            self.$field.save(s)
        }

        fn load_restart(&mut self, s: &crate::engine::physics::restart::FixState) {
            self.$field.load(s)
        }
    };
}
pub(super) use force_before_hooks;

/// Evaluate the `v_` components of setforce or aveforce before their post_force.
pub(super) fn evaluate_components(
    components: &mut [Option<VarArg>; 3],
    world: &mut World,
    vars: &mut dyn FixVars,
    fix: &str,
    atom_ok: bool,
) -> Result<(), Diagnostic> {
    for a in components.iter_mut().flatten() {
        a.evaluate(world, vars, fix, atom_ok)?;
    }
    Ok(())
}
