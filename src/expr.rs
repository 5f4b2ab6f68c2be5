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

use crate::command::EvalContext;
use crate::variables::Variables;
use nom::bytes::complete::{take_while, take_while1};
use nom::character::complete::one_of;
use nom::combinator::{opt, recognize};
use nom::sequence::pair;
use nom::{IResult, Parser};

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
    pub fn scalar(&self) -> Result<f64, String> {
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

/// Constants LAMMPS 2021 knows in formulas.
pub fn constant(word: &str) -> Option<f64> {
    Some(match word {
        "PI" => std::f64::consts::PI,
        // LAMMPS's num_ver for 29 Sep 2021.
        "version" => 20210929.0,
        "yes" | "on" | "true" => 1.0,
        "no" | "off" | "false" => 0.0,
        _ => return None,
    })
}

/// Math functions of LAMMPS 2021 (all are implemented).
pub const MATH_FUNCTIONS: &[&str] = &[
    "sqrt",
    "exp",
    "ln",
    "log",
    "abs",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "random",
    "normal",
    "ceil",
    "floor",
    "round",
    "ramp",
    "stagger",
    "logfreq",
    "logfreq2",
    "logfreq3",
    "stride",
    "stride2",
    "vdisplace",
    "swiggle",
    "cwiggle",
];

/// Group functions, resolved through [`EvalContext::group_function`].
pub const GROUP_FUNCTIONS: &[&str] = &[
    "count", "mass", "charge", "xcm", "vcm", "fcm", "bound", "gyration", "ke", "angmom", "torque",
    "inertia", "omega",
];

/// Special functions; `is_file` and `is_defined(variable,..)` are answered here, the rest
/// through [`EvalContext::special_function`].
pub const SPECIAL_FUNCTIONS: &[&str] = &[
    "sum",
    "min",
    "max",
    "ave",
    "trap",
    "slope",
    "gmask",
    "rmask",
    "grmask",
    "next",
    "is_active",
    "is_defined",
    "is_available",
    "is_file",
];

/// Atom vectors a formula may name (LAMMPS 2021 list).
pub const ATOM_VECTORS: &[&str] = &[
    "id", "mass", "type", "mol", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "q",
];

const NO_BOX: &str = "Variable evaluation before simulation box is defined";

/// Thermo keywords of LAMMPS 2021 (resolved through [`EvalContext::thermo_keyword`]).
pub const THERMO_KEYWORDS: &[&str] = &[
    // The common ones first: "did you mean" prefers the earliest of equally near names.
    "temp",
    "press",
    "pe",
    "ke",
    "etotal",
    "vol",
    "step",
    "atoms",
    "time",
    "dt",
    "lx",
    "ly",
    "lz",
    "pxx",
    "pyy",
    "pzz",
    "pxy",
    "pxz",
    "pyz",
    "elapsed",
    "elaplong",
    "cpu",
    "tpcpu",
    "spcpu",
    "cpuremain",
    "part",
    "timeremain",
    "enthalpy",
    "evdwl",
    "ecoul",
    "epair",
    "ebond",
    "eangle",
    "edihed",
    "eimp",
    "emol",
    "elong",
    "etail",
    "density",
    "xlo",
    "xhi",
    "ylo",
    "yhi",
    "zlo",
    "zhi",
    "xy",
    "xz",
    "yz",
    "xlat",
    "ylat",
    "zlat",
    "bonds",
    "angles",
    "dihedrals",
    "impropers",
    "fmax",
    "fnorm",
    "nbuild",
    "ndanger",
    "cella",
    "cellb",
    "cellc",
    "cellalpha",
    "cellbeta",
    "cellgamma",
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Op {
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

fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

fn apply_scalar(op: Op, a: f64, b: f64) -> Result<f64, String> {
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
fn zip_values(
    a: Value,
    b: Value,
    mut f: impl FnMut(f64, f64) -> Result<f64, String>,
) -> Result<Value, String> {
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

fn map_value(a: Value, mut f: impl FnMut(f64) -> Result<f64, String>) -> Result<Value, String> {
    zip_values(a, Value::Scalar(0.0), |x, _| f(x))
}

/// State of one formula evaluation: the variable store (for `v_` references and the
/// random generator), the resolver of simulation names, and the variable that owns the
/// formula (for the `Variable NAME:` prefix of errors).
pub struct Evaluator<'a> {
    pub vars: &'a mut Variables,
    pub ctx: &'a mut dyn EvalContext,
    pub mode: Mode,
}

/// Nesting allowed in the `if` test (parentheses).
const MAX_DEPTH: usize = 128;

/// Evaluate `formula`. Errors carry LAMMPS's wording (without the variable-name prefix).
pub fn evaluate(
    formula: &str,
    mode: Mode,
    vars: &mut Variables,
    ctx: &mut dyn EvalContext,
) -> Result<Value, String> {
    let mut ev = Evaluator { vars, ctx, mode };
    ev.eval(formula)
}

fn syntax() -> String {
    "Invalid syntax in variable formula".into()
}

/// A LAMMPS number: digits and dots, then an optional exponent (`1.`, `.5`, `2e-3`).
fn number_token(s: &str) -> IResult<&str, &str> {
    recognize(pair(
        take_while1(|c: char| c.is_ascii_digit() || c == '.'),
        opt(pair(
            one_of("eE"),
            pair(opt(one_of("+-")), take_while(|c: char| c.is_ascii_digit())),
        )),
    ))
    .parse(s)
}

/// A word: a letter, then letters, digits and underscores.
fn word_token(s: &str) -> IResult<&str, &str> {
    recognize(pair(
        take_while1(|c: char| c.is_ascii_alphabetic()),
        take_while(|c: char| c.is_ascii_alphanumeric() || c == '_'),
    ))
    .parse(s)
}

/// C's atof on the longest numeric prefix (LAMMPS converts numbers and variable strings
/// this way; text that is not a number gives 0).
pub fn atof(s: &str) -> f64 {
    let t = s.trim_start();
    let b = t.as_bytes();
    let mut end = 0;
    let mut best = 0;
    if end < b.len() && (b[end] == b'+' || b[end] == b'-') {
        end += 1;
    }
    let lower = t.to_ascii_lowercase();
    let rest = &lower[end..];
    // glibc's strtod also reads hexadecimal integers.
    if let Some(hex) = rest.strip_prefix("0x") {
        let digits: String = hex.chars().take_while(|c| c.is_ascii_hexdigit()).collect();
        if !digits.is_empty() {
            let v = digits.chars().fold(0.0f64, |acc, c| {
                acc * 16.0 + f64::from(c.to_digit(16).unwrap_or(0))
            });
            return if b.first() == Some(&b'-') { -v } else { v };
        }
    }
    if rest.starts_with("inf") || rest.starts_with("nan") {
        let v = if rest.starts_with("inf") {
            f64::INFINITY
        } else {
            f64::NAN
        };
        return if b.first() == Some(&b'-') { -v } else { v };
    }
    let mut digits = false;
    while end < b.len() && b[end].is_ascii_digit() {
        end += 1;
        digits = true;
    }
    if end < b.len() && b[end] == b'.' {
        end += 1;
        while end < b.len() && b[end].is_ascii_digit() {
            end += 1;
            digits = true;
        }
    }
    if digits {
        best = end;
        if end < b.len() && (b[end] == b'e' || b[end] == b'E') {
            let mut e = end + 1;
            if e < b.len() && (b[e] == b'+' || b[e] == b'-') {
                e += 1;
            }
            let start = e;
            while e < b.len() && b[e].is_ascii_digit() {
                e += 1;
            }
            if e > start {
                best = e;
            }
        }
    }
    t.get(..best)
        .and_then(|p| p.parse::<f64>().ok())
        .unwrap_or(0.0)
}

/// Index of the `)` matching the `(` at `open`, allowing nesting.
fn matching_paren(b: &[u8], open: usize) -> Option<usize> {
    let mut level = 0usize;
    let mut i = open + 1;
    while i < b.len() {
        match b[i] {
            b'(' => level += 1,
            b')' if level > 0 => level -= 1,
            b')' => return Some(i),
            _ => {}
        }
        i += 1;
    }
    None
}

/// Split function arguments at top-level commas, trimming each (LAMMPS allows 6).
pub fn split_args(s: &str) -> Result<Vec<&str>, String> {
    let mut out = Vec::new();
    let mut level = 0i32;
    let mut start = 0;
    for (i, c) in s.char_indices() {
        match c {
            '(' => level += 1,
            ')' => level -= 1,
            ',' if level == 0 => {
                out.push(s[start..i].trim());
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(s[start..].trim());
    if out.len() > 6 {
        return Err("Too many args in variable function".into());
    }
    Ok(out)
}

impl Evaluator<'_> {
    fn push_op(&mut self, op: Op, ops: &mut Vec<Op>, args: &mut Vec<Value>) -> Result<(), String> {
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
    pub fn eval(&mut self, formula: &str) -> Result<Value, String> {
        if self.vars.depth >= crate::variables::MAX_DEPTH {
            return Err("Variable formula is nested too deeply".into());
        }
        self.vars.depth += 1;
        let r = self.eval_inner(formula);
        self.vars.depth -= 1;
        r
    }

    fn eval_inner(&mut self, s: &str) -> Result<Value, String> {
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
    fn bracket_index(&mut self, s: &str, i: &mut usize) -> Result<i64, String> {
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

    fn word(&mut self, s: &str, word: &str, i: &mut usize) -> Result<Value, String> {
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
                return Err(format!(
                    "Invalid variable reference {word} in variable formula"
                ));
            }
            if at(*i) == b'[' {
                let k = self.bracket_index(s, i)?;
                if self.vars.is_atom_style(name) {
                    let all = self.vars.evaluate_atom(name, self.ctx)?;
                    let id = self.ctx.per_atom("id");
                    return pick_atom(all, id, k).map(Value::Scalar);
                }
                return Err(format!(
                    "Variable {name}: Mismatched variable in variable formula"
                ));
            }
            if self.vars.is_atom_style(name) {
                if self.mode == Mode::Equal {
                    // LAMMPS names the referenced variable here.
                    return Err(format!(
                        "Variable {name}: Atom-style variable in equal-style variable formula"
                    ));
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
                None => Err(format!("Invalid atom vector {word} in variable formula")),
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
            None => Err(format!(
                "Invalid thermo keyword '{word}' in variable formula"
            )),
        }
    }

    fn function(&mut self, word: &str, contents: &str) -> Result<Value, String> {
        if MATH_FUNCTIONS.contains(&word) {
            return self.math_function(word, contents);
        }
        if GROUP_FUNCTIONS.contains(&word) {
            let parts = split_args(contents)?;
            let (group, rest) = parts.split_first().ok_or_else(syntax)?;
            if !self.ctx.box_exists() {
                return group_function_before_box(word, group, rest).map(Value::Scalar);
            }
            return self
                .ctx
                .group_function(word, group, rest)
                .map(Value::Scalar);
        }
        if matches!(word, "gmask" | "rmask" | "grmask") {
            // Per-atom masks: the resolver provides them as `gmask(group)` etc.
            if self.mode == Mode::Equal {
                let mut cap = word.to_string();
                cap[..1].make_ascii_uppercase();
                return Err(format!("{cap} function in equal-style variable formula"));
            }
            let parts = split_args(contents)?;
            let name = format!("{word}({})", parts.join(","));
            return match self.ctx.per_atom(&name) {
                Some(r) => r.map(Value::PerAtom),
                None => Err(format!(
                    "Invalid special function {word}() in variable formula"
                )),
            };
        }
        if SPECIAL_FUNCTIONS.contains(&word) {
            let parts = split_args(contents)?;
            return self.special_function(word, &parts).map(Value::Scalar);
        }
        Err(format!(
            "Invalid math/group/special function '{word}()'in variable formula"
        ))
    }

    fn special_function(&mut self, word: &str, parts: &[&str]) -> Result<f64, String> {
        match word {
            "is_file" => {
                if parts.len() != 1 {
                    return Err("Invalid is_file() function in variable formula".into());
                }
                Ok(truth(std::fs::File::open(parts[0]).is_ok()))
            }
            "is_defined" => {
                if parts.len() != 2 {
                    return Err("Invalid is_defined() function in variable formula".into());
                }
                let (category, name) = (parts[0], parts[1]);
                match category {
                    "variable" => Ok(truth(self.vars.exists(name))),
                    "compute" | "dump" | "fix" | "group" | "region" if !self.ctx.box_exists() => {
                        // Before the box only group `all` exists.
                        Ok(truth(category == "group" && name == "all"))
                    }
                    "compute" | "dump" | "fix" | "group" | "region" => {
                        self.ctx.special_function(word, parts)
                    }
                    _ => Err(format!(
                        "Unknown category for info is_defined(): {category}"
                    )),
                }
            }
            "sum" | "min" | "max" | "ave" | "trap" | "slope" if !self.ctx.box_exists() => {
                // No compute or fix exists before the box.
                let arg = parts.first().copied().unwrap_or("");
                let id = arg.split('[').next().unwrap_or("");
                if parts.len() != 1 {
                    Err("Invalid special function in variable formula".into())
                } else if let Some(c) = id.strip_prefix("c_") {
                    Err(format!("Invalid compute ID '{c}' in variable formula"))
                } else if let Some(f) = id.strip_prefix("f_") {
                    Err(format!("Invalid fix ID '{f}' in variable formula"))
                } else {
                    self.ctx.special_function(word, parts)
                }
            }
            _ => self.ctx.special_function(word, parts),
        }
    }

    fn math_function(&mut self, word: &str, contents: &str) -> Result<Value, String> {
        let parts = split_args(contents)?;
        let mut vals = Vec::with_capacity(parts.len());
        for p in &parts {
            vals.push(self.eval(p)?);
        }
        let want = match word {
            "atan2" | "ramp" | "stagger" | "vdisplace" => 2,
            "random" | "normal" | "logfreq" | "logfreq2" | "logfreq3" | "stride" | "swiggle"
            | "cwiggle" => 3,
            "stride2" => 6,
            _ => 1,
        };
        if vals.len() != want {
            return Err("Invalid math function in variable formula".into());
        }
        let one = |v: Value, f: fn(f64) -> Result<f64, String>| map_value(v, f);
        let mut it = vals.into_iter();
        let mut next = || it.next().unwrap_or(Value::Scalar(0.0));
        match word {
            "sqrt" => one(next(), |x| {
                if x < 0.0 {
                    Err("Sqrt of negative value in variable formula".into())
                } else {
                    Ok(x.sqrt())
                }
            }),
            "exp" => one(next(), |x| Ok(x.exp())),
            "ln" | "log" => {
                let ten = word == "log";
                map_value(next(), |x| {
                    if x <= 0.0 {
                        Err("Log of zero/negative value in variable formula".into())
                    } else if ten {
                        Ok(x.log10())
                    } else {
                        Ok(x.ln())
                    }
                })
            }
            "abs" => one(next(), |x| Ok(x.abs())),
            "sin" => one(next(), |x| Ok(x.sin())),
            "cos" => one(next(), |x| Ok(x.cos())),
            "tan" => one(next(), |x| Ok(x.tan())),
            "asin" => one(next(), |x| {
                if !(-1.0..=1.0).contains(&x) {
                    Err("Arcsin of invalid value in variable formula".into())
                } else {
                    Ok(x.asin())
                }
            }),
            "acos" => one(next(), |x| {
                if !(-1.0..=1.0).contains(&x) {
                    Err("Arccos of invalid value in variable formula".into())
                } else {
                    Ok(x.acos())
                }
            }),
            "atan" => one(next(), |x| Ok(x.atan())),
            "atan2" => {
                let y = next();
                zip_values(y, next(), |a, b| Ok(a.atan2(b)))
            }
            "ceil" => one(next(), |x| Ok(x.ceil())),
            "floor" => one(next(), |x| Ok(x.floor())),
            "round" => one(next(), |x| {
                Ok(if x - x.floor() >= 0.5 {
                    x.ceil()
                } else {
                    x.floor()
                })
            }),
            "random" | "normal" => {
                if self.mode == Mode::Atom {
                    return Err(format!(
                        "{word}() in an atom-style variable is not supported by lmp-rs"
                    ));
                }
                let lo = next().scalar()?;
                let hi = next().scalar()?;
                let seed = next().scalar()?;
                if word == "normal" && hi < 0.0 {
                    return Err("Invalid math function in variable formula".into());
                }
                let rng = self.vars.random_equal(seed as i32)?;
                Ok(Value::Scalar(if word == "random" {
                    rng.uniform() * (hi - lo) + lo
                } else {
                    lo + hi * rng.gaussian()
                }))
            }
            _ => {
                let mut xs = Vec::with_capacity(want);
                for _ in 0..want {
                    xs.push(next().scalar()?);
                }
                self.time_function(word, &xs).map(Value::Scalar)
            }
        }
    }

    /// The functions of the current timestep (ramp, stagger, logfreq, stride, wiggles).
    fn time_function(&mut self, word: &str, x: &[f64]) -> Result<f64, String> {
        let bad = || Err::<f64, String>("Invalid math function in variable formula".into());
        let arg = |k: usize| x.get(k).copied().unwrap_or(0.0);
        let ia = |k: usize| arg(k) as i64;
        let step = match self.ctx.thermo_keyword("step") {
            Some(Ok(s)) => s as i64,
            _ => 0,
        };
        let in_run = |ev: &mut Self, name: &str| {
            ev.ctx
                .run_window()
                .ok_or_else(|| format!("Cannot use {name} in variable formula between runs"))
        };
        match word {
            "ramp" => {
                let (begin, end, _) = in_run(self, "ramp")?;
                let mut delta = (step - begin) as f64;
                if delta != 0.0 {
                    delta /= (end - begin) as f64;
                }
                Ok(arg(0) + delta * (arg(1) - arg(0)))
            }
            "stagger" => {
                let (a, b) = (ia(0), ia(1));
                if a <= 0 || b <= 0 || a <= b {
                    return bad();
                }
                let lower = step / a * a;
                Ok(if step - lower < b {
                    lower + b
                } else {
                    lower + a
                } as f64)
            }
            "logfreq" => {
                let (a, b, c) = (ia(0), ia(1), ia(2));
                if a <= 0 || b <= 0 || c <= 0 || b >= c {
                    return bad();
                }
                if step < a {
                    return Ok(a as f64);
                }
                let mut lower = a;
                while step >= c.saturating_mul(lower) {
                    lower = lower.saturating_mul(c);
                }
                let multiple = step / lower;
                Ok(if multiple < b {
                    (multiple + 1) * lower
                } else {
                    lower * c
                } as f64)
            }
            "logfreq2" => {
                let (a, b, c) = (ia(0), ia(1), ia(2));
                if a <= 0 || b <= 0 || c <= 0 {
                    return bad();
                }
                if step < a {
                    return Ok(a as f64);
                }
                let mut value = a as f64;
                let mut delta = a as f64 * (c as f64 - 1.0) / b as f64;
                let mut count = 0i64;
                while step as f64 >= value {
                    value += delta;
                    count += 1;
                    if count % b == 0 {
                        delta *= c as f64;
                    }
                    if count > 10_000_000 {
                        return bad();
                    }
                }
                Ok(value.ceil())
            }
            "logfreq3" => {
                let (a, b, c) = (ia(0), ia(1), ia(2));
                if a <= 0 || b <= 1 || c <= 0 || c - a + 1 < b {
                    return bad();
                }
                // LAMMPS runs the loop below and then reports this; the loop has no
                // effect, so report it first (a huge step would loop for ages).
                if step > c {
                    return Err("Calls to variable exceeded limit".into());
                }
                let mut value = a as f64;
                if step >= a {
                    let mut logsp = a as f64;
                    let factor = (c as f64 / a as f64).powf(1.0 / (b - 1) as f64);
                    let mut linsp = a;
                    while step as f64 >= value {
                        logsp *= factor;
                        linsp += 1;
                        value = if linsp as f64 > logsp {
                            linsp as f64
                        } else {
                            logsp.ceil() - ((logsp.ceil() as i64 - 1) / c) as f64
                        };
                    }
                }
                Ok(value)
            }
            "stride" => {
                let (a, b, c) = (ia(0), ia(1), ia(2));
                if a < 0 || b < 0 || c <= 0 || a > b {
                    return bad();
                }
                Ok(if step < a {
                    a as f64
                } else if step < b {
                    let v = a + (step - a) / c * c + c;
                    if v > b {
                        i64::MAX as f64
                    } else {
                        v as f64
                    }
                } else {
                    i64::MAX as f64
                })
            }
            "stride2" => {
                let v: Vec<i64> = (0..6).map(ia).collect();
                let (a, b, c, d, e, f) = (v[0], v[1], v[2], v[3], v[4], v[5]);
                if a < 0 || b < 0 || c <= 0 || a > b || d < 0 || e < 0 || f <= 0 || d > e {
                    return bad();
                }
                if d < a || e > b {
                    return bad();
                }
                let istep = if step < a {
                    a
                } else if step < b {
                    if step < d || step > e {
                        let mut s = a + (step - a) / c * c + c;
                        if step < d && s > d {
                            s = d;
                        }
                        s
                    } else {
                        let mut s = d + (step - d) / f * f + f;
                        if s > e {
                            s = a + (e - a) / c * c + c;
                            if s > b {
                                s = i64::MAX;
                            }
                        }
                        s
                    }
                } else {
                    i64::MAX
                };
                Ok(istep as f64)
            }
            "vdisplace" => {
                let (begin, _, dt) = in_run(self, "vdisplace")?;
                Ok(arg(0) + arg(1) * (step - begin) as f64 * dt)
            }
            "swiggle" | "cwiggle" => {
                let (begin, _, dt) = in_run(self, word)?;
                if arg(2) == 0.0 {
                    return bad();
                }
                let omega = 2.0 * std::f64::consts::PI / arg(2);
                let t = omega * (step - begin) as f64 * dt;
                Ok(if word == "swiggle" {
                    arg(0) + arg(1) * t.sin()
                } else {
                    arg(0) + arg(1) * (1.0 - t.cos())
                })
            }
            _ => Err(format!(
                "Invalid math/group/special function '{word}()'in variable formula"
            )),
        }
    }
}

/// Group functions before the box exists, as LAMMPS answers them: only group `all`
/// exists, it is empty (sums 0, `bound()` gives +-1e20), and no region exists yet.
fn group_function_before_box(func: &str, group: &str, args: &[&str]) -> Result<f64, String> {
    if group != "all" {
        return Err(format!(
            "Group ID '{group}' in variable formula does not exist"
        ));
    }
    let bad = || Err::<f64, String>("Invalid group function in variable formula".into());
    let (keyword, extra): (Option<&str>, &[&str]) = match func {
        "count" | "mass" | "charge" | "ke" | "gyration" => (None, args),
        _ => match args.split_first() {
            Some((k, rest)) => (Some(*k), rest),
            None => return bad(),
        },
    };
    if extra.len() > 1 {
        return bad();
    }
    if let Some(r) = extra.first() {
        return Err(format!(
            "Region ID '{r}' in variable formula does not exist"
        ));
    }
    let Some(k) = keyword else { return Ok(0.0) };
    let valid = match func {
        "bound" => ["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"].contains(&k),
        "inertia" => ["xx", "yy", "zz", "xy", "yz", "xz"].contains(&k),
        _ => ["x", "y", "z"].contains(&k),
    };
    if !valid {
        return bad();
    }
    Ok(match (func, k.ends_with("min")) {
        ("bound", true) => 1e20,
        ("bound", false) => -1e20,
        _ => 0.0,
    })
}

/// The value of atom `id` in a per-atom vector (LAMMPS's `v_name[id]`).
fn pick_atom(
    values: Vec<f64>,
    ids: Option<Result<Vec<f64>, String>>,
    id: i64,
) -> Result<f64, String> {
    let ids = match ids {
        Some(r) => r?,
        None => return Err("Variable evaluation before simulation box is defined".into()),
    };
    ids.iter()
        .position(|&x| x as i64 == id)
        .and_then(|k| values.get(k).copied())
        .ok_or_else(|| "Variable atom ID is too large".to_string())
}

/// Marsaglia's universal random number generator, as LAMMPS's RanMars uses it for
/// `random()` and `normal()` in equal-style formulas.
#[derive(Clone, Debug)]
pub struct RanMars {
    u: [f64; 98],
    i97: usize,
    j97: usize,
    c: f64,
    cd: f64,
    cm: f64,
    saved: Option<f64>,
}

impl RanMars {
    pub fn new(seed: i32) -> Result<Self, String> {
        if seed <= 0 || seed > 900_000_000 {
            return Err("Invalid seed for Marsaglia random # generator".into());
        }
        let ij = (seed - 1) / 30082;
        let kl = (seed - 1) - 30082 * ij;
        let mut i = (ij / 177) % 177 + 2;
        let mut j = ij % 177 + 2;
        let mut k = (kl / 169) % 178 + 1;
        let mut l = kl % 169;
        let mut u = [0.0; 98];
        for slot in u.iter_mut().skip(1) {
            let mut s = 0.0;
            let mut t = 0.5;
            for _ in 0..24 {
                let m = ((i * j) % 179) * k % 179;
                i = j;
                j = k;
                k = m;
                l = (53 * l + 1) % 169;
                if (l * m) % 64 >= 32 {
                    s += t;
                }
                t *= 0.5;
            }
            *slot = s;
        }
        let mut r = RanMars {
            u,
            i97: 97,
            j97: 33,
            c: 362436.0 / 16777216.0,
            cd: 7654321.0 / 16777216.0,
            cm: 16777213.0 / 16777216.0,
            saved: None,
        };
        // LAMMPS discards the first draw.
        r.uniform();
        Ok(r)
    }

    /// Uniform deviate in (0,1).
    pub fn uniform(&mut self) -> f64 {
        let mut uni = self.u[self.i97] - self.u[self.j97];
        if uni < 0.0 {
            uni += 1.0;
        }
        self.u[self.i97] = uni;
        self.i97 -= 1;
        if self.i97 == 0 {
            self.i97 = 97;
        }
        self.j97 -= 1;
        if self.j97 == 0 {
            self.j97 = 97;
        }
        self.c -= self.cd;
        if self.c < 0.0 {
            self.c += self.cm;
        }
        uni -= self.c;
        if uni < 0.0 {
            uni += 1.0;
        }
        uni
    }

    /// Gaussian deviate (polar Box-Muller; the second value is kept for the next call).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(g) = self.saved.take() {
            return g;
        }
        loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                let fac = (-2.0 * rsq.ln() / rsq).sqrt();
                self.saved = Some(v1 * fac);
                return v2 * fac;
            }
        }
    }
}

/// One operand of the `if` test: a number or a bare word.
#[derive(Clone, Debug)]
enum BoolArg {
    Num(f64),
    Word(String),
}

fn bool_err() -> String {
    "Invalid Boolean syntax in if command".into()
}

/// The Boolean test of `if`: numbers, bare words (compared as strings with `==`/`!=`),
/// comparison and logical operators and parentheses; no arithmetic.
pub fn evaluate_boolean(s: &str) -> Result<f64, String> {
    evaluate_boolean_depth(s, 0)
}

fn evaluate_boolean_depth(s: &str, depth: usize) -> Result<f64, String> {
    if depth > MAX_DEPTH {
        return Err(bool_err());
    }
    let b = s.as_bytes();
    let mut i = 0;
    let mut expect_arg = true;
    let mut args: Vec<BoolArg> = Vec::new();
    let mut ops: Vec<Op> = Vec::new();
    loop {
        let c = b.get(i).copied().unwrap_or(0);
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c == b'(' {
            if !expect_arg {
                return Err(bool_err());
            }
            expect_arg = false;
            let close = matching_paren(b, i).ok_or_else(syntax)?;
            args.push(BoolArg::Num(evaluate_boolean_depth(
                &s[i + 1..close],
                depth + 1,
            )?));
            i = close + 1;
        } else if c.is_ascii_digit() || c == b'.' || c == b'-' {
            if !expect_arg {
                return Err(bool_err());
            }
            expect_arg = false;
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                i += 1;
                if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
                    i += 1;
                }
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
            }
            args.push(BoolArg::Num(atof(&s[start..i])));
        } else if c.is_ascii_alphabetic() {
            if !expect_arg {
                return Err(bool_err());
            }
            expect_arg = false;
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'/') {
                i += 1;
            }
            args.push(BoolArg::Word(s[start..i].to_string()));
        } else if c == 0 || b"<>=!&|".contains(&c) {
            let next = b.get(i + 1).copied().unwrap_or(0);
            let (op, two) = match (c, next) {
                (b'=', b'=') => (Op::Eq, true),
                (b'!', b'=') => (Op::Ne, true),
                (b'!', _) => (Op::Not, false),
                (b'<', b'=') => (Op::Le, true),
                (b'<', _) => (Op::Lt, false),
                (b'>', b'=') => (Op::Ge, true),
                (b'>', _) => (Op::Gt, false),
                (b'&', b'&') => (Op::And, true),
                (b'|', b'|') => (Op::Or, true),
                (b'|', b'^') => (Op::Xor, true),
                (0, _) => (Op::Done, false),
                _ => return Err(bool_err()),
            };
            i += if two { 2 } else { 1 };
            if op == Op::Not && expect_arg {
                ops.push(op);
                continue;
            }
            if expect_arg {
                return Err(bool_err());
            }
            expect_arg = true;
            while let Some(&top) = ops.last() {
                if top.precedence() < op.precedence() {
                    break;
                }
                ops.pop();
                let b2 = args.pop().ok_or_else(bool_err)?;
                let r = if top == Op::Not {
                    match b2 {
                        BoolArg::Num(y) => truth(y == 0.0),
                        BoolArg::Word(_) => return Err(bool_err()),
                    }
                } else {
                    let a = args.pop().ok_or_else(bool_err)?;
                    match (top, a, b2) {
                        (Op::Eq, BoolArg::Word(x), BoolArg::Word(y)) => truth(x == y),
                        (Op::Ne, BoolArg::Word(x), BoolArg::Word(y)) => truth(x != y),
                        (Op::Eq | Op::Ne, BoolArg::Num(x), BoolArg::Num(y)) => {
                            apply_scalar(top, x, y)?
                        }
                        (Op::Eq | Op::Ne, _, _) => return Err(bool_err()),
                        (_, _, BoolArg::Word(_)) => return Err(bool_err()),
                        // LAMMPS checks only the right operand's kind; a word on the
                        // left reads as 0.
                        (_, a, BoolArg::Num(y)) => {
                            let x = match a {
                                BoolArg::Num(x) => x,
                                BoolArg::Word(_) => 0.0,
                            };
                            apply_scalar(top, x, y)?
                        }
                    }
                };
                args.push(BoolArg::Num(r));
            }
            if op == Op::Done {
                break;
            }
            ops.push(op);
        } else {
            return Err(bool_err());
        }
    }
    if !ops.is_empty() || args.len() != 1 {
        return Err(bool_err());
    }
    match args.pop() {
        Some(BoolArg::Num(x)) => Ok(x),
        // A lone word: LAMMPS reads an unset value; treat it as false.
        _ => Ok(0.0),
    }
}

/// Whether `fmt` contains a floating-point conversion LAMMPS accepts for `$(..:fmt)` and
/// format-style variables: `%`, digits or spaces, `.`, digits, one of `efgEFG`.
pub fn valid_float_format(fmt: &str) -> bool {
    let b = fmt.as_bytes();
    (0..b.len()).any(|start| {
        if b[start] != b'%' {
            return false;
        }
        let mut i = start + 1;
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b' ') {
            i += 1;
        }
        if b.get(i) != Some(&b'.') {
            return false;
        }
        i += 1;
        let d = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i > d && b.get(i).is_some_and(|c| b"efgEFG".contains(c))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::command::NoSimulation;

    fn ev(s: &str) -> Result<f64, String> {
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
            .contains("Invalid math/group/special function"));
        assert!(ev("sqrt(1,2)")
            .unwrap_err()
            .contains("Invalid math function"));
        assert!(ev("v_nope")
            .unwrap_err()
            .contains("Invalid variable reference v_nope"));
        assert!(ev("ramp(0,1)").unwrap_err().contains("between runs"));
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
