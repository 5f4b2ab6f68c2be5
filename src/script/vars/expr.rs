//! LAMMPS formula evaluation (equal- and atom-style) and the Boolean test of `if`.
//!
//! The evaluator is an operator-precedence stack machine that reads the formula left to
//! right, as LAMMPS 2021 does, so evaluation order (and therefore which error is reported
//! first, and the draws of `random()`) is the same. Precedence from low to high:
//! `|| |^`, `&&`, `== !=`, `< <= > >=`, `+ -`, `* / %`, `^`, unary `- !`. A pending
//! operator is applied when the next operator has lower *or equal* precedence, so every
//! binary operator is left-associative (2^3^2 = 64) and unary minus binds tighter than
//! `^` (-2^2 = 4).
//!
//! Values are either a scalar or one number per local atom (atom-style formulas); binary
//! operators broadcast a scalar against a per-atom vector.

//!
//! Files: [`names`] (constants, function and keyword tables), [`lexer`] (number and word
//! tokens, `atof`, argument splitting), [`functions`] (math, group, special and time
//! functions), [`boolean`] (the `if` test).

mod boolean;
mod functions;
mod lexer;
mod names;

use super::context::{EvalContext, VarStore, MAX_DEPTH as NESTING};
use super::error::EvalError;
pub use boolean::evaluate_boolean;
use functions::pick_atom;
pub use lexer::{atof, split_args, valid_float_format};
use lexer::{matching_paren, number_token, word_token};
use names::NO_BOX;
pub use names::{
    constant, ATOM_VECTORS, GROUP_FUNCTIONS, MATH_FUNCTIONS, SPECIAL_FUNCTIONS, THERMO_KEYWORDS,
};

/// Whether a formula is evaluated as one number or one number per atom.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Equal,
    Atom,
}

/// The value of a (sub)formula.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Scalar(f64),
    PerAtom(Vec<f64>),
}

impl Value {
    /// The scalar, or an error for a per-atom value in a scalar context.
    pub fn scalar(&self) -> Result<f64, EvalError> {
        match self {
            Value::Scalar(x) => Ok(*x),
            Value::PerAtom(_) => Err("Atom-style value in equal-style variable formula".into()),
        }
    }

    /// One value per atom (a scalar is repeated `n` times).
    pub fn per_atom(self, n: usize) -> Vec<f64> {
        match self {
            Value::Scalar(x) => vec![x; n],
            Value::PerAtom(v) => v,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Op {
    Done,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Mod,
    Neg,
    Not,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    And,
    Or,
    Xor,
}

impl Op {
    fn precedence(self) -> u8 {
        match self {
            Op::Done => 0,
            Op::Or | Op::Xor => 1,
            Op::And => 2,
            Op::Eq | Op::Ne => 3,
            Op::Lt | Op::Le | Op::Gt | Op::Ge => 4,
            Op::Add | Op::Sub => 5,
            Op::Mul | Op::Div | Op::Mod => 6,
            Op::Pow => 7,
            Op::Neg | Op::Not => 8,
        }
    }
    fn unary(self) -> bool {
        matches!(self, Op::Neg | Op::Not)
    }
}

pub(super) fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

pub(super) fn apply_scalar(op: Op, a: f64, b: f64) -> Result<f64, EvalError> {
    Ok(match op {
        Op::Add => a + b,
        Op::Sub => a - b,
        Op::Mul => a * b,
        Op::Div => {
            if b == 0.0 {
                return Err("Divide by 0 in variable formula".into());
            }
            a / b
        }
        Op::Mod => {
            if b == 0.0 {
                return Err("Modulo 0 in variable formula".into());
            }
            a % b
        }
        Op::Pow => {
            if b == 0.0 {
                1.0
            } else if a == 0.0 && b < 0.0 {
                return Err("Invalid power expression in variable formula".into());
            } else {
                a.powf(b)
            }
        }
        Op::Neg => -b,
        Op::Not => truth(b == 0.0),
        Op::Eq => truth(a == b),
        Op::Ne => truth(a != b),
        Op::Lt => truth(a < b),
        Op::Le => truth(a <= b),
        Op::Gt => truth(a > b),
        Op::Ge => truth(a >= b),
        Op::And => truth(a != 0.0 && b != 0.0),
        Op::Or => truth(a != 0.0 || b != 0.0),
        Op::Xor => truth((a == 0.0) != (b == 0.0)),
        Op::Done => b,
    })
}

/// Apply `f` elementwise, broadcasting scalars.
pub(super) fn zip_values(
    a: Value,
    b: Value,
    mut f: impl FnMut(f64, f64) -> Result<f64, EvalError>,
) -> Result<Value, EvalError> {
    match (a, b) {
        (Value::Scalar(x), Value::Scalar(y)) => Ok(Value::Scalar(f(x, y)?)),
        (Value::PerAtom(xs), Value::Scalar(y)) => Ok(Value::PerAtom(
            xs.into_iter().map(|x| f(x, y)).collect::<Result<_, _>>()?,
        )),
        (Value::Scalar(x), Value::PerAtom(ys)) => Ok(Value::PerAtom(
            ys.into_iter().map(|y| f(x, y)).collect::<Result<_, _>>()?,
        )),
        (Value::PerAtom(xs), Value::PerAtom(ys)) => {
            if xs.len() != ys.len() {
                return Err("Inconsistent lengths of per-atom values in variable formula".into());
            }
            Ok(Value::PerAtom(
                xs.into_iter()
                    .zip(ys)
                    .map(|(x, y)| f(x, y))
                    .collect::<Result<_, _>>()?,
            ))
        }
    }
}

pub(super) fn map_value(
    a: Value,
    mut f: impl FnMut(f64) -> Result<f64, EvalError>,
) -> Result<Value, EvalError> {
    zip_values(a, Value::Scalar(0.0), |x, _| f(x))
}

/// State of one formula evaluation: the variable store (for `v_` references and the
/// random generator), the resolver of simulation names, and the variable that owns the
/// formula (for the `Variable NAME:` prefix of errors).
pub struct Evaluator<'a> {
    pub vars: &'a mut dyn VarStore,
    pub ctx: &'a mut dyn EvalContext,
    pub mode: Mode,
}

/// Nesting allowed in the `if` test (parentheses).
pub(super) const MAX_DEPTH: usize = 128;

/// Evaluate `formula`. Errors carry LAMMPS's wording (without the variable-name prefix).
pub fn evaluate(
    formula: &str,
    mode: Mode,
    vars: &mut dyn VarStore,
    ctx: &mut dyn EvalContext,
) -> Result<Value, EvalError> {
    let mut ev = Evaluator { vars, ctx, mode };
    ev.eval(formula)
}

pub(super) fn syntax() -> EvalError {
    "Invalid syntax in variable formula".into()
}

impl Evaluator<'_> {
    fn push_op(
        &mut self,
        op: Op,
        ops: &mut Vec<Op>,
        args: &mut Vec<Value>,
    ) -> Result<(), EvalError> {
        while let Some(&top) = ops.last() {
            if top.precedence() < op.precedence() {
                break;
            }
            ops.pop();
            let b = args.pop().ok_or_else(syntax)?;
            let v = if top.unary() {
                map_value(b, |y| apply_scalar(top, 0.0, y))?
            } else {
                let a = args.pop().ok_or_else(syntax)?;
                zip_values(a, b, |x, y| apply_scalar(top, x, y))?
            };
            args.push(v);
        }
        if op != Op::Done {
            ops.push(op);
        }
        Ok(())
    }

    /// Evaluate one formula (or the contents of parentheses / a function argument).
    pub fn eval(&mut self, formula: &str) -> Result<Value, EvalError> {
        if *self.vars.depth_mut() >= NESTING {
            return Err("Variable formula is nested too deeply".into());
        }
        *self.vars.depth_mut() += 1;
        let r = self.eval_inner(formula);
        *self.vars.depth_mut() -= 1;
        r
    }

    fn eval_inner(&mut self, s: &str) -> Result<Value, EvalError> {
        let b = s.as_bytes();
        let mut i = 0;
        let mut expect_arg = true;
        let mut args: Vec<Value> = Vec::new();
        let mut ops: Vec<Op> = Vec::new();
        loop {
            let c = b.get(i).copied().unwrap_or(0);
            if c.is_ascii_whitespace() {
                i += 1;
            } else if c == b'(' {
                if !expect_arg {
                    return Err(syntax());
                }
                expect_arg = false;
                let close = matching_paren(b, i).ok_or_else(syntax)?;
                let v = self.eval(&s[i + 1..close])?;
                args.push(v);
                i = close + 1;
            } else if c.is_ascii_digit() || c == b'.' {
                if !expect_arg {
                    return Err(syntax());
                }
                expect_arg = false;
                let (rest, num) = number_token(&s[i..]).map_err(|_| syntax())?;
                args.push(Value::Scalar(atof(num)));
                i = s.len() - rest.len();
            } else if c.is_ascii_alphabetic() {
                if !expect_arg {
                    return Err(syntax());
                }
                expect_arg = false;
                let (rest, word) = word_token(&s[i..]).map_err(|_| syntax())?;
                i = s.len() - rest.len();
                let v = self.word(s, word, &mut i)?;
                args.push(v);
            } else if c == 0 || b"+-*/^<>=!&|%".contains(&c) {
                let next = b.get(i + 1).copied().unwrap_or(0);
                let mut two = false;
                let op = match c {
                    b'+' => Op::Add,
                    b'-' => Op::Sub,
                    b'*' => Op::Mul,
                    b'/' => Op::Div,
                    b'%' => Op::Mod,
                    b'^' => Op::Pow,
                    b'=' if next == b'=' => {
                        two = true;
                        Op::Eq
                    }
                    b'!' if next == b'=' => {
                        two = true;
                        Op::Ne
                    }
                    b'!' => Op::Not,
                    b'<' | b'>' => {
                        two = next == b'=';
                        match (c, two) {
                            (b'<', false) => Op::Lt,
                            (b'<', true) => Op::Le,
                            (_, false) => Op::Gt,
                            _ => Op::Ge,
                        }
                    }
                    b'&' if next == b'&' => {
                        two = true;
                        Op::And
                    }
                    b'|' if next == b'|' => {
                        two = true;
                        Op::Or
                    }
                    b'|' if next == b'^' => {
                        two = true;
                        Op::Xor
                    }
                    0 => Op::Done,
                    _ => return Err(syntax()),
                };
                i += if two { 2 } else { 1 };
                if expect_arg && op == Op::Sub {
                    ops.push(Op::Neg);
                    continue;
                }
                if expect_arg && op == Op::Not {
                    ops.push(Op::Not);
                    continue;
                }
                if expect_arg {
                    return Err(syntax());
                }
                expect_arg = true;
                self.push_op(op, &mut ops, &mut args)?;
                if op == Op::Done {
                    break;
                }
            } else {
                return Err(syntax());
            }
        }
        if !ops.is_empty() || args.len() != 1 {
            return Err(syntax());
        }
        args.pop().ok_or_else(syntax)
    }

    /// Bracket index after a name: digits, or `v_name` (value truncated to an integer).
    fn bracket_index(&mut self, s: &str, i: &mut usize) -> Result<i64, EvalError> {
        let b = s.as_bytes();
        let start = *i + 1;
        let close = s[start..]
            .find(']')
            .map(|k| k + start)
            .ok_or_else(|| "Mismatched brackets in variable".to_string())?;
        let inner = &s[start..close];
        if inner.is_empty() {
            return Err("Empty brackets in variable".into());
        }
        let index = if let Some(name) = inner.strip_prefix("v_") {
            if !inner
                .bytes()
                .all(|c| c.is_ascii_alphanumeric() || c == b'_')
            {
                return Err(
                    "Variable name between brackets must be alphanumeric or underscore characters"
                        .into(),
                );
            }
            if !self.vars.exists(name) {
                return Err("Invalid variable name in variable formula".into());
            }
            let text = self
                .vars
                .retrieve(name, self.ctx)?
                .ok_or_else(|| "Invalid variable evaluation in variable formula".to_string())?;
            atof(&text) as i64
        } else {
            if !inner.bytes().all(|c| c.is_ascii_digit()) {
                return Err("Non digit character between brackets in variable".into());
            }
            inner.parse::<i64>().unwrap_or(i64::MAX)
        };
        let _ = b;
        *i = close + 1;
        if index == 0 {
            return Err("Index between variable brackets must be positive".into());
        }
        Ok(index)
    }

    fn word(&mut self, s: &str, word: &str, i: &mut usize) -> Result<Value, EvalError> {
        let b = s.as_bytes();
        let at = |k: usize| b.get(k).copied().unwrap_or(0);
        let lower2 = word.get(..2).map(|p| p.to_ascii_lowercase());
        if lower2.as_deref() == Some("c_") || lower2.as_deref() == Some("f_") {
            if !self.ctx.box_exists() {
                return Err(NO_BOX.into());
            }
            let id = &word[2..];
            let is_compute = lower2.as_deref() == Some("c_");
            let mut idx = [0usize; 2];
            let mut n = 0;
            while n < 2 && at(*i) == b'[' {
                let k = self.bracket_index(s, i)?;
                idx[n] = usize::try_from(k).unwrap_or(usize::MAX);
                n += 1;
            }
            if self.mode == Mode::Atom {
                let name = match n {
                    0 => word.to_string(),
                    1 => format!("{word}[{}]", idx[0]),
                    _ => format!("{word}[{}][{}]", idx[0], idx[1]),
                };
                if let Some(r) = self.ctx.per_atom(&name) {
                    return r.map(Value::PerAtom);
                }
            }
            let v = if is_compute {
                self.ctx.compute_global(id, idx[0], idx[1])?
            } else {
                self.ctx.fix_global(id, idx[0], idx[1])?
            };
            return Ok(Value::Scalar(v));
        }
        if let Some(name) = word.strip_prefix("v_") {
            if !self.vars.exists(name) {
                return Err(
                    format!("Invalid variable reference {word} in variable formula").into(),
                );
            }
            if at(*i) == b'[' {
                let k = self.bracket_index(s, i)?;
                if self.vars.is_atom_style(name) {
                    let all = self.vars.evaluate_atom(name, self.ctx)?;
                    let id = self.ctx.per_atom("id");
                    return pick_atom(all, id, k).map(Value::Scalar);
                }
                return Err(
                    format!("Variable {name}: Mismatched variable in variable formula").into(),
                );
            }
            if self.vars.is_atom_style(name) {
                if self.mode == Mode::Equal {
                    // LAMMPS names the referenced variable here.
                    return Err(format!(
                        "Variable {name}: Atom-style variable in equal-style variable formula"
                    )
                    .into());
                }
                return self.vars.evaluate_atom(name, self.ctx).map(Value::PerAtom);
            }
            if let Some(x) = self.vars.internal_value(name) {
                return Ok(Value::Scalar(x));
            }
            let text = self.vars.retrieve(name, self.ctx)?.ok_or_else(|| {
                format!("Variable {name}: Invalid variable evaluation in variable formula")
            })?;
            return Ok(Value::Scalar(atof(&text)));
        }
        if at(*i) == b'(' {
            let close = matching_paren(b, *i).ok_or_else(syntax)?;
            let contents = &s[*i + 1..close];
            *i = close + 1;
            return self.function(word, contents);
        }
        if at(*i) == b'[' {
            if !self.ctx.box_exists() {
                return Err(NO_BOX.into());
            }
            let k = self.bracket_index(s, i)?;
            return self.ctx.atom_value(word, k).map(Value::Scalar);
        }
        if ATOM_VECTORS.contains(&word) {
            if !self.ctx.box_exists() {
                return Err(NO_BOX.into());
            }
            return match self.ctx.per_atom(word) {
                None => Err(format!("Invalid atom vector {word} in variable formula").into()),
                Some(Err(e)) => Err(e),
                Some(Ok(v)) => {
                    if self.mode == Mode::Equal {
                        Err("Atom vector in equal-style variable formula".into())
                    } else {
                        Ok(Value::PerAtom(v))
                    }
                }
            };
        }
        if let Some(c) = constant(word) {
            return Ok(Value::Scalar(c));
        }
        if !self.ctx.box_exists() {
            return Err(NO_BOX.into());
        }
        match self.ctx.thermo_keyword(word) {
            Some(r) => r.map(Value::Scalar),
            None => Err(format!("Invalid thermo keyword '{word}' in variable formula").into()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::command::NoSimulation;
    use crate::script::vars::random::RanMars;
    use crate::script::vars::variables::Variables;

    fn ev(s: &str) -> Result<f64, EvalError> {
        let mut vars = Variables::default();
        let mut ctx = NoSimulation;
        evaluate(s, Mode::Equal, &mut vars, &mut ctx).and_then(|v| v.scalar())
    }

    #[test]
    fn precedence_matches_lammps() {
        // Values checked against lmp 29 Sep 2021.
        assert_eq!(ev("2^3^2"), Ok(64.0));
        assert_eq!(ev("-2^2"), Ok(4.0));
        assert_eq!(ev("2*-3^2"), Ok(18.0));
        assert_eq!(ev("1+2*3-4/8"), Ok(6.5));
        assert_eq!(ev("!2+1"), Ok(1.0));
        assert_eq!(ev("3>2>0.5"), Ok(1.0));
        assert_eq!(ev("1||0&&0"), Ok(1.0));
        assert_eq!(ev("1|^1"), Ok(0.0));
        assert_eq!(ev("10%-3"), Ok(1.0));
        assert_eq!(ev("-7%3"), Ok(-1.0));
        assert_eq!(ev("2^-2"), Ok(0.25));
        assert_eq!(ev("(1+2)*3"), Ok(9.0));
        assert_eq!(ev("--2"), Ok(2.0));
    }

    #[test]
    fn numbers_and_constants() {
        assert_eq!(ev("1e3"), Ok(1000.0));
        assert_eq!(ev(".5"), Ok(0.5));
        assert_eq!(ev("2."), Ok(2.0));
        assert_eq!(ev("1.5e-3"), Ok(0.0015));
        assert_eq!(ev("PI"), Ok(std::f64::consts::PI));
        assert_eq!(ev("yes+on+true+no"), Ok(3.0));
        assert_eq!(ev("version"), Ok(20210929.0));
    }

    #[test]
    fn functions() {
        assert_eq!(ev("sqrt(16)"), Ok(4.0));
        assert_eq!(ev("round(2.5)"), Ok(3.0));
        assert_eq!(ev("round(-2.5)"), Ok(-2.0));
        assert_eq!(ev("atan2(1,1)*4"), Ok(std::f64::consts::PI));
        assert_eq!(ev("log(1000)"), Ok(3.0));
        assert_eq!(ev("stagger(1000,100)"), Ok(100.0));
        assert_eq!(ev("logfreq(100,3,10)"), Ok(100.0));
        assert_eq!(ev("stride(1,100,10)"), Ok(1.0));
        assert_eq!(ev("abs(-3)+floor(2.7)+ceil(2.1)"), Ok(8.0));
    }

    #[test]
    fn errors_have_lammps_wording() {
        assert_eq!(ev("1/0"), Err("Divide by 0 in variable formula".into()));
        assert_eq!(
            ev("0^-1"),
            Err("Invalid power expression in variable formula".into())
        );
        assert_eq!(ev("5%0"), Err("Modulo 0 in variable formula".into()));
        assert_eq!(
            ev("sqrt(-1)"),
            Err("Sqrt of negative value in variable formula".into())
        );
        assert_eq!(ev("1+"), Err("Invalid syntax in variable formula".into()));
        assert_eq!(ev("(1"), Err("Invalid syntax in variable formula".into()));
        assert_eq!(ev("1 2"), Err("Invalid syntax in variable formula".into()));
        assert!(ev("foo(1)")
            .unwrap_err()
            .message()
            .contains("Invalid math/group/special function"));
        assert!(ev("sqrt(1,2)")
            .unwrap_err()
            .message()
            .contains("Invalid math function"));
        assert!(ev("v_nope")
            .unwrap_err()
            .message()
            .contains("Invalid variable reference v_nope"));
        assert!(ev("ramp(0,1)")
            .unwrap_err()
            .message()
            .contains("between runs"));
        assert_eq!(
            ev("gmask(all)"),
            Err("Gmask function in equal-style variable formula".into())
        );
    }

    #[test]
    fn ranmars_matches_lammps_first_draws() {
        // lmp: variable r equal random(0,1,12345) printed 0.869953095912933 then
        // 0.0104259252548218 (%.15g).
        let mut r = RanMars::new(12345).unwrap();
        assert_eq!(format!("{:.15}", r.uniform()), "0.869953095912933");
        assert_eq!(format!("{:.16}", r.uniform()), "0.0104259252548218");
    }

    #[test]
    fn boolean_tests() {
        assert_eq!(evaluate_boolean("1 > 0"), Ok(1.0));
        assert_eq!(evaluate_boolean("abc == abc"), Ok(1.0));
        assert_eq!(evaluate_boolean("abc != abd && 2 <= 2"), Ok(1.0));
        assert_eq!(evaluate_boolean("!(1 < 0)"), Ok(1.0));
        assert_eq!(evaluate_boolean("-1.5e1 < -14"), Ok(1.0));
        assert!(evaluate_boolean("1 + 2").is_err());
        assert!(evaluate_boolean("abc == 1").is_err());
        // LAMMPS 2025's rule (2021 tests an uninitialised value)
        let lone = evaluate_boolean("abc").unwrap_err();
        assert!(lone
            .message()
            .starts_with("If command boolean cannot be single string"));
    }

    #[test]
    fn format_check() {
        assert!(valid_float_format("%.3f"));
        assert!(valid_float_format("x=%10.4e m"));
        assert!(!valid_float_format("%d"));
        assert!(!valid_float_format("%f"));
        assert!(!valid_float_format("%.f"));
    }

    #[test]
    fn atof_prefixes() {
        assert_eq!(number_token("1e3+"), Ok(("+", "1e3")));
        assert_eq!(number_token("1e3"), Ok(("", "1e3")));
        assert_eq!(atof("1e3"), 1000.0);
        assert_eq!(atof("3.5abc"), 3.5);
        assert_eq!(atof("abc"), 0.0);
        assert_eq!(atof("-2e3"), -2000.0);
        assert_eq!(atof("1e"), 1.0);
        assert_eq!(atof("inf"), f64::INFINITY);
        assert_eq!(atof("0x10"), 16.0);
        assert_eq!(atof("-0x1F"), -31.0);
    }
}
