//! Formula tokens: numbers and words (nom, as the script lexer), and the scanning helpers
//! around them (C's `atof`, matching parentheses, function arguments, float formats).

use nom::bytes::complete::{take_while, take_while1};
use nom::character::complete::one_of;
use nom::combinator::{opt, recognize};
use nom::sequence::pair;
use nom::{IResult, Parser};

use crate::script::vars::EvalError;

/// A LAMMPS number: digits and dots, then an optional exponent (`1.`, `.5`, `2e-3`).
pub(super) fn number_token(s: &str) -> IResult<&str, &str> {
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
pub(super) fn word_token(s: &str) -> IResult<&str, &str> {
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
pub(super) fn matching_paren(b: &[u8], open: usize) -> Option<usize> {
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
pub fn split_args(s: &str) -> Result<Vec<&str>, EvalError> {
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
