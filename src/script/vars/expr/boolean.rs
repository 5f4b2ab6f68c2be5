//! The Boolean test of `if`.

use super::lexer::{atof, matching_paren};
use super::{apply_scalar, syntax, truth, Op, MAX_DEPTH};
use crate::script::vars::EvalError;

/// One operand of the `if` test: a number or a bare word.
#[derive(Clone, Debug)]
enum BoolArg {
    Num(f64),
    Word(String),
}

fn bool_err() -> EvalError {
    "Invalid Boolean syntax in if command".into()
}

/// The Boolean test of `if`: numbers, bare words (compared as strings with `==`/`!=`),
/// comparison and logical operators and parentheses; no arithmetic.
pub fn evaluate_boolean(s: &str) -> Result<f64, EvalError> {
    evaluate_boolean_depth(s, 0)
}

fn evaluate_boolean_depth(s: &str, depth: usize) -> Result<f64, EvalError> {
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
                        (_, BoolArg::Num(x), BoolArg::Num(y)) => apply_scalar(top, x, y)?,
                        // LAMMPS 2021 checks only the right operand's kind and compares
                        // the left word's unset number; 2025 refuses it in these words
                        (_, BoolArg::Word(_), BoolArg::Num(_)) => {
                            return Err(EvalError::new(
                                "If command boolean can only operate on numbers (LAMMPS 2021 \
                                 accepts a word left of a comparison and compares an \
                                 uninitialised value; LAMMPS 2025 refuses it too)",
                            ))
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
        // LAMMPS 2021 returns the lone word's unset number (garbage: the then-branch ran
        // in every test here); 2025 refuses it with these words, and so does lmp-rs
        _ => Err(EvalError::new(
            "If command boolean cannot be single string (LAMMPS 2021 accepts it and tests \
             an uninitialised value; LAMMPS 2025 refuses it too)",
        )),
    }
}
