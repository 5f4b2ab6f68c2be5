//! LAMMPS variables of the styles lmp-rs supports: index, loop, string, getenv, file,
//! format, equal, atom, internal. world, universe, uloop, atomfile, vector and python are
//! reported as unsupported.
//!
//! Redefinition follows LAMMPS 2021: `index`, `loop`, `file` and `format` keep an existing
//! variable (so a command-line `-var` wins over the script); `string`, `equal`, `atom`
//! and `getenv` replace one of the same style; `internal` keeps its value (LAMMPS 2021
//! stores the new value in the wrong slot, so a redefinition has no effect: verified
//! with lmp). Redefining as a different style is an error.

use super::context::{EvalContext, VarStore};
use super::error::EvalError;
use super::expr::{self, Mode, Value};
use super::random::RanMars;
use crate::diag::Span;

mod define;
mod next;
mod numbers;

pub use next::NextOutcome;
pub use numbers::{bounds, fmt15, format_float, inumeric, is_id, lammps2021_reads_as, numeric};

/// The style and data of one variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Style {
    Index {
        values: Vec<String>,
        which: usize,
    },
    Loop {
        first: i64,
        last: i64,
        current: i64,
        pad: usize,
    },
    Str(String),
    Getenv(String),
    Format {
        var: String,
        fmt: String,
    },
    Equal(String),
    Atom(String),
    Internal(f64),
    /// `file`: the values still to come (first word of each non-blank line, after
    /// comments are stripped) and the current one.
    File {
        current: String,
        rest: std::collections::VecDeque<String>,
    },
    /// `world` with one partition: its single value.
    World(String),
    /// `universe` with one partition.
    Universe {
        values: Vec<String>,
        which: usize,
    },
    /// `uloop N [pad]` with one partition: the value is `which + 1`.
    Uloop {
        count: i64,
        which: i64,
        pad: usize,
    },
}

impl Style {
    pub fn name(&self) -> &'static str {
        match self {
            Style::Index { .. } => "index",
            Style::Loop { .. } => "loop",
            Style::Str(_) => "string",
            Style::Getenv(_) => "getenv",
            Style::Format { .. } => "format",
            Style::Equal(_) => "equal",
            Style::Atom(_) => "atom",
            Style::Internal(_) => "internal",
            Style::File { .. } => "file",
            Style::World(_) => "world",
            Style::Universe { .. } => "universe",
            Style::Uloop { .. } => "uloop",
        }
    }
}

#[derive(Clone, Debug)]
struct Var {
    name: String,
    style: Style,
    /// Being evaluated now (to report circular references instead of recursing).
    busy: bool,
    /// Where the (current) definition is in the input, for diagnostics.
    origin: Option<Span>,
}

/// The variable store of one session.
#[derive(Debug, Default)]
pub struct Variables {
    vars: Vec<Var>,
    random: Option<RanMars>,
    /// The shared counter of universe/uloop variables (LAMMPS keeps it in the file
    /// tmp.lammps.variable; with one partition it restarts at 1 at each definition).
    universe_next: i64,
    /// Nesting of evaluations right now: variables inside variables and parentheses or
    /// function arguments inside formulas (bounded to keep the stack bounded).
    pub(crate) depth: usize,
}

/// Nesting allowed (variables and parentheses together).
pub(crate) use super::context::MAX_DEPTH;

/// Every style name `variable` accepts in LAMMPS 2021 (for "did you mean" hints).
pub const ALL_STYLES: &[&str] = &[
    "delete", "index", "loop", "world", "universe", "uloop", "string", "getenv", "file",
    "atomfile", "format", "equal", "vector", "atom", "python", "internal",
];

impl Variables {
    fn find(&self, name: &str) -> Option<usize> {
        self.vars.iter().position(|v| v.name == name)
    }

    /// The style of variable `name`.
    pub fn style(&self, name: &str) -> Option<&Style> {
        self.find(name).map(|i| &self.vars[i].style)
    }

    /// Remember where variable `name` was defined (the interpreter calls this).
    pub fn set_origin(&mut self, name: &str, span: Span) {
        if let Some(i) = self.find(name) {
            self.vars[i].origin = Some(span);
        }
    }

    /// Where variable `name` was defined, if known.
    pub fn origin(&self, name: &str) -> Option<Span> {
        self.find(name).and_then(|i| self.vars[i].origin)
    }

    /// Names of all variables, in definition order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.vars.iter().map(|v| v.name.as_str())
    }

    /// Whether a variable called `name` exists.
    pub fn exists(&self, name: &str) -> bool {
        self.find(name).is_some()
    }

    /// Whether `name` is an atom-style variable.
    pub fn is_atom_style(&self, name: &str) -> bool {
        matches!(self.style(name), Some(Style::Atom(_)))
    }

    /// Whether `name` is equal-style or internal-style (a numeric global value).
    pub fn is_equal_style(&self, name: &str) -> bool {
        matches!(self.style(name), Some(Style::Equal(_) | Style::Internal(_)))
    }

    /// The value of an internal-style variable.
    pub fn internal_value(&self, name: &str) -> Option<f64> {
        match self.style(name) {
            Some(Style::Internal(x)) => Some(*x),
            _ => None,
        }
    }

    /// Set an internal-style variable (as fixes and `run every` do).
    pub fn set_internal(&mut self, name: &str, value: f64) -> Result<(), EvalError> {
        match self.find(name) {
            Some(i) => match &mut self.vars[i].style {
                Style::Internal(x) => {
                    *x = value;
                    Ok(())
                }
                _ => Err(format!("Variable {name} is not internal-style").into()),
            },
            None => Err(format!("Invalid variable name '{name}'").into()),
        }
    }

    /// The generator of `random()`/`normal()` in equal-style formulas, seeded on first use.
    pub fn random_equal(&mut self, seed: i32) -> Result<&mut RanMars, EvalError> {
        if self.random.is_none() {
            if seed <= 0 {
                return Err("Invalid math function in variable formula".into());
            }
            self.random = Some(RanMars::new(seed)?);
        }
        self.random
            .as_mut()
            .ok_or_else(|| "Invalid math function in variable formula".into())
    }

    /// The text `${name}` substitutes; `Ok(None)` when there is no such variable or it
    /// has no text form (atom style), which LAMMPS reports as "Substitution for illegal
    /// variable".
    pub fn retrieve(
        &mut self,
        name: &str,
        ctx: &mut dyn EvalContext,
    ) -> Result<Option<String>, EvalError> {
        let Some(i) = self.find(name) else {
            return Ok(None);
        };
        if self.vars[i].busy {
            return Err(format!("Variable {name}: has a circular dependency").into());
        }
        let style = self.vars[i].style.clone();
        let text = match style {
            Style::Index { values, which } => values.get(which).cloned(),
            Style::Loop { current, pad, .. } => Some(format!("{current:0pad$}")),
            Style::Str(s) => Some(s),
            Style::File { current, .. } => Some(current),
            Style::World(v) => Some(v),
            Style::Universe { values, which } => values.get(which).cloned(),
            Style::Uloop { which, pad, .. } => Some(format!("{:0pad$}", which + 1)),
            Style::Getenv(var) => Some(std::env::var(&var).unwrap_or_default()),
            Style::Internal(x) => Some(fmt15(x)),
            Style::Atom(_) => None,
            Style::Equal(formula) => {
                let x = self.with_busy(i, |vars| {
                    expr::evaluate(&formula, Mode::Equal, vars, ctx)?.scalar()
                });
                Some(fmt15(x.map_err(|e| prefix(name, e))?))
            }
            Style::Format { var, fmt } => {
                if !self.is_equal_style(&var) {
                    return Ok(None);
                }
                let x = self.with_busy(i, |vars| vars.evaluate_equal(&var, ctx))?;
                Some(format_float(&fmt, x)?)
            }
        };
        Ok(text)
    }

    fn with_busy<T>(
        &mut self,
        i: usize,
        f: impl FnOnce(&mut Variables) -> Result<T, EvalError>,
    ) -> Result<T, EvalError> {
        if self.depth >= MAX_DEPTH {
            return Err("Variable formula is nested too deeply".into());
        }
        let name = self.vars[i].name.clone();
        self.vars[i].busy = true;
        self.depth += 1;
        let r = f(self);
        self.depth -= 1;
        if let Some(j) = self.find(&name) {
            self.vars[j].busy = false;
        }
        r
    }

    /// Value of an equal-style (or internal-style) variable, as `v_name` in thermo
    /// output, `fix move variable` or `fix setforce v_name` uses it.
    pub fn evaluate_equal(
        &mut self,
        name: &str,
        ctx: &mut dyn EvalContext,
    ) -> Result<f64, EvalError> {
        let Some(i) = self.find(name) else {
            return Err(format!("Invalid variable name '{name}'").into());
        };
        if self.vars[i].busy {
            return Err(format!("Variable {name}: has a circular dependency").into());
        }
        match self.vars[i].style.clone() {
            Style::Internal(x) => Ok(x),
            Style::Equal(formula) => self
                .with_busy(i, |vars| {
                    expr::evaluate(&formula, Mode::Equal, vars, ctx)?.scalar()
                })
                .map_err(|e| prefix(name, e)),
            s => Err(format!("Variable {name} is {}-style, not equal-style", s.name()).into()),
        }
    }

    /// Value of an atom-style variable, one entry per local atom.
    pub fn evaluate_atom(
        &mut self,
        name: &str,
        ctx: &mut dyn EvalContext,
    ) -> Result<Vec<f64>, EvalError> {
        let Some(i) = self.find(name) else {
            return Err(format!("Invalid variable name '{name}'").into());
        };
        if self.vars[i].busy {
            return Err(format!("Variable {name}: has a circular dependency").into());
        }
        let Style::Atom(formula) = self.vars[i].style.clone() else {
            return Err(format!("Variable {name} is not atom-style").into());
        };
        let n = ctx.nlocal();
        self.with_busy(i, |vars| expr::evaluate(&formula, Mode::Atom, vars, ctx))
            .map(|v: Value| v.per_atom(n))
            .map_err(|e| prefix(name, e))
    }

    /// An immediate `$(formula)`.
    pub fn evaluate_immediate(
        &mut self,
        formula: &str,
        ctx: &mut dyn EvalContext,
    ) -> Result<f64, EvalError> {
        expr::evaluate(formula, Mode::Equal, self, ctx)?.scalar()
    }
}

impl VarStore for Variables {
    fn depth_mut(&mut self) -> &mut usize {
        &mut self.depth
    }
    fn exists(&self, name: &str) -> bool {
        Variables::exists(self, name)
    }
    fn is_atom_style(&self, name: &str) -> bool {
        Variables::is_atom_style(self, name)
    }
    fn internal_value(&self, name: &str) -> Option<f64> {
        Variables::internal_value(self, name)
    }
    fn evaluate_atom(
        &mut self,
        name: &str,
        ctx: &mut dyn EvalContext,
    ) -> Result<Vec<f64>, EvalError> {
        Variables::evaluate_atom(self, name, ctx)
    }
    fn retrieve(
        &mut self,
        name: &str,
        ctx: &mut dyn EvalContext,
    ) -> Result<Option<String>, EvalError> {
        Variables::retrieve(self, name, ctx)
    }
    fn random_equal(&mut self, seed: i32) -> Result<&mut RanMars, EvalError> {
        Variables::random_equal(self, seed)
    }
}

/// Formula errors LAMMPS reports without naming the variable (they are raised outside
/// its variable-error helper, or with the name shadowed by a missing reference).
const UNPREFIXED: &[&str] = &[
    "Invalid variable reference",
    "Mismatched brackets in variable",
    "Empty brackets in variable",
    "Non digit character between brackets",
    "Index between variable brackets",
    "Invalid variable name in variable formula",
    "Variable name between brackets",
    "Too many args in variable function",
    "Calls to variable exceeded limit",
    "Atom vector in equal-style variable formula",
];

/// LAMMPS prefixes a formula error with the variable it belongs to, once.
fn prefix(name: &str, e: EvalError) -> EvalError {
    let m = e.message();
    if m.starts_with("Variable ") || UNPREFIXED.iter().any(|u| m.starts_with(u)) {
        e
    } else {
        format!("Variable {name}: {m}").into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::command::NoSimulation;

    fn def(v: &mut Variables, line: &str) -> Result<(), EvalError> {
        let args: Vec<&str> = line.split_whitespace().collect();
        v.define(&args)
    }

    #[test]
    fn index_redefinition_is_ignored_equal_replaces() {
        let mut v = Variables::default();
        v.set_cli("a", &["cli".into()]).unwrap();
        def(&mut v, "a index script").unwrap();
        let mut ctx = NoSimulation;
        assert_eq!(v.retrieve("a", &mut ctx).unwrap().as_deref(), Some("cli"));
        def(&mut v, "e equal 1+1").unwrap();
        def(&mut v, "e equal 2+2").unwrap();
        assert_eq!(v.retrieve("e", &mut ctx).unwrap().as_deref(), Some("4"));
        assert!(def(&mut v, "e string x").is_err());
    }

    #[test]
    fn loop_with_pad_and_next() {
        let mut v = Variables::default();
        def(&mut v, "n loop 8 10 pad").unwrap();
        let mut ctx = NoSimulation;
        assert_eq!(v.retrieve("n", &mut ctx).unwrap().as_deref(), Some("08"));
        assert!(!v.next(&["n"]).unwrap().exhausted);
        assert!(!v.next(&["n"]).unwrap().exhausted);
        assert_eq!(v.retrieve("n", &mut ctx).unwrap().as_deref(), Some("10"));
        assert!(v.next(&["n"]).unwrap().exhausted);
        assert!(!v.exists("n"));
    }

    #[test]
    fn circular_reference_is_an_error() {
        let mut v = Variables::default();
        def(&mut v, "a equal v_b+1").unwrap();
        def(&mut v, "b equal v_a+1").unwrap();
        let mut ctx = NoSimulation;
        let e = v.retrieve("a", &mut ctx).unwrap_err();
        assert!(e.message().contains("circular dependency"), "{e}");
        // The flags are cleared afterwards.
        def(&mut v, "b equal 1").unwrap();
        assert_eq!(v.evaluate_equal("a", &mut ctx), Ok(2.0));
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let mut v = Variables::default();
        let mut ctx = NoSimulation;
        let deep = format!("{}1{}", "(".repeat(500), ")".repeat(500));
        let e = v.evaluate_immediate(&deep, &mut ctx).unwrap_err();
        assert!(e.message().contains("nested too deeply"), "{e}");
        let ok = format!("{}1{}", "sqrt(".repeat(60), ")".repeat(60));
        assert_eq!(v.evaluate_immediate(&ok, &mut ctx), Ok(1.0));
        for k in 0..300 {
            def(&mut v, &format!("c{k} equal v_c{}+1", k + 1)).unwrap();
        }
        def(&mut v, "c300 equal 0").unwrap();
        let e = v.evaluate_equal("c0", &mut ctx).unwrap_err();
        assert!(e.message().contains("nested too deeply"), "{e}");
        // A chain within the bound works: c250 = 50.
        assert_eq!(v.evaluate_equal("c250", &mut ctx), Ok(50.0));
    }

    #[test]
    fn bounds_like_lammps() {
        assert_eq!(bounds("*", 1, 4), Ok((1, 4)));
        assert_eq!(bounds("2*", 1, 4), Ok((2, 4)));
        assert_eq!(bounds("*3", 1, 4), Ok((1, 3)));
        assert_eq!(bounds("2*3", 1, 4), Ok((2, 3)));
        assert_eq!(bounds("3", 1, 4), Ok((3, 3)));
        assert_eq!(
            bounds("5", 1, 4),
            Err("Numeric index 5 is out of bounds (1-4)".into())
        );
        assert_eq!(
            bounds("3*2", 1, 4),
            Err("Numeric index 3 is out of bounds (1-2)".into())
        );
        assert_eq!(bounds("a", 1, 4), Err("Invalid range string: a".into()));
        assert_eq!(bounds("0", 1, 4), Err("Invalid range string: 0".into()));
    }

    #[test]
    fn internal_keeps_first_value() {
        let mut v = Variables::default();
        def(&mut v, "i internal 3.5").unwrap();
        def(&mut v, "i internal 4").unwrap();
        assert_eq!(v.internal_value("i"), Some(3.5));
        v.set_internal("i", 7.0).unwrap();
        assert_eq!(v.internal_value("i"), Some(7.0));
    }

    #[test]
    fn bad_definitions() {
        let mut v = Variables::default();
        assert!(def(&mut v, "x loop 0").is_err());
        assert!(def(&mut v, "x loop 5 2").is_err());
        assert!(def(&mut v, "x-y index 1")
            .unwrap_err()
            .message()
            .contains("alphanumeric"));
        assert!(def(&mut v, "f format a %d")
            .unwrap_err()
            .message()
            .contains("Incorrect conversion"));
        assert!(def(&mut v, "w vector 1")
            .unwrap_err()
            .message()
            .contains("not supported"));
        assert!(def(&mut v, "w world a b")
            .unwrap_err()
            .message()
            .contains("partitions"));
        def(&mut v, "u universe a b").unwrap();
        assert!(def(&mut v, "l uloop 3")
            .unwrap_err()
            .message()
            .contains("same # of values"));
        assert_eq!(
            def(&mut v, "x bogus 1"),
            Err("Illegal variable command".into())
        );
        assert_eq!(
            v.next(&["nope"]),
            Err("Invalid variable 'nope' in next command".into())
        );
    }
}
