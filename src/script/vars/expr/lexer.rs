//! Formula tokens and the scanners around them, all in nom: numbers and words, C's
//! `atof`, matching parentheses, function arguments and float formats.

use nom::branch::alt;
use nom::bytes::complete::{tag_no_case, take_till, take_while, take_while1};
use nom::character::complete::{char, digit1, hex_digit1, one_of};
use nom::combinator::{opt, recognize};
use nom::sequence::{pair, preceded};
use nom::{IResult, Parser};

use crate::script::vars::EvalError;

/// The error type of the scanners below: none of them reports why a parser failed.
type Scan<I, O> = IResult<I, O, ()>;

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

/// The prefix strtod reads as a decimal number: an optional sign, digits with at most one
/// dot (at least one digit), and an exponent only when it has digits.
fn decimal(s: &str) -> Scan<&str, &str> {
    // Not nom 8.0's `digit0`: at the end of a &str it returns its remainder at the wrong
    // place, and `recognize` then cuts the number short ("3.25" -> "3.").
    let digits0 = take_while(|c: char| c.is_ascii_digit());
    recognize((
        opt(one_of("+-")),
        alt((
            recognize(pair(digit1, opt(pair(char('.'), digits0)))),
            recognize(pair(char('.'), digit1)),
        )),
        opt((one_of("eE"), opt(one_of("+-")), digit1)),
    ))
    .parse(s)
}

/// C's atof on the longest numeric prefix (LAMMPS converts numbers and variable strings
/// this way; text that is not a number gives 0).
pub fn atof(s: &str) -> f64 {
    let t = s.trim_start();
    let negative = t.starts_with('-');
    let signed = |v: f64| if negative { -v } else { v };
    let unsigned = t.strip_prefix(['+', '-']).unwrap_or(t);
    // glibc's strtod also reads hexadecimal integers.
    let hex: Scan<&str, &str> = preceded(tag_no_case("0x"), hex_digit1).parse(unsigned);
    if let Ok((_, digits)) = hex {
        let v = digits.chars().fold(0.0f64, |acc, c| {
            acc * 16.0 + f64::from(c.to_digit(16).unwrap_or(0))
        });
        return signed(v);
    }
    let special: Scan<&str, &str> = alt((tag_no_case("inf"), tag_no_case("nan"))).parse(unsigned);
    if let Ok((_, word)) = special {
        let inf = word.eq_ignore_ascii_case("inf");
        return signed(if inf { f64::INFINITY } else { f64::NAN });
    }
    decimal(t)
        .ok()
        .and_then(|(_, p)| p.parse::<f64>().ok())
        .unwrap_or(0.0)
}

/// Index of the `)` matching the `(` at `open`, allowing nesting.
pub(super) fn matching_paren(b: &[u8], open: usize) -> Option<usize> {
    let mut level = 0usize;
    let mut rest = b.get(open + 1..)?;
    // A loop over nom steps rather than a recursive grammar: the nesting is unbounded
    // here (the evaluator bounds it later), and the stack must not be.
    loop {
        let step: Scan<&[u8], (&[u8], char)> =
            pair(take_till(|c| c == b'(' || c == b')'), one_of("()")).parse(rest);
        let (after, (_, paren)) = step.ok()?;
        match paren {
            '(' => level += 1,
            _ if level > 0 => level -= 1,
            _ => return Some(b.len() - after.len() - 1),
        }
        rest = after;
    }
}

/// Split function arguments at top-level commas, trimming each (LAMMPS allows 6).
pub fn split_args(s: &str) -> Result<Vec<&str>, EvalError> {
    let mut out = Vec::new();
    // An unmatched `)` takes the level below zero, and commas there do not split.
    let mut level = 0i32;
    let mut start = 0;
    let mut rest = s;
    loop {
        let step: Scan<&str, (&str, char)> =
            pair(take_till(|c| matches!(c, '(' | ')' | ',')), one_of("(),")).parse(rest);
        let Ok((after, (_, c))) = step else { break };
        match c {
            '(' => level += 1,
            ')' => level -= 1,
            _ if level == 0 => {
                let comma = s.len() - after.len() - 1;
                out.push(s[start..comma].trim());
                start = comma + 1;
            }
            _ => {}
        }
        rest = after;
    }
    out.push(s[start..].trim());
    if out.len() > 6 {
        return Err("Too many args in variable function".into());
    }
    Ok(out)
}

/// The float conversion after a `%`: digits or spaces, `.`, digits, one of `efgEFG`.
fn float_conversion(s: &str) -> Scan<&str, char> {
    preceded(
        (
            take_while(|c: char| c.is_ascii_digit() || c == ' '),
            char('.'),
            digit1,
        ),
        one_of("efgEFG"),
    )
    .parse(s)
}

/// Whether `fmt` contains a floating-point conversion LAMMPS accepts for `$(..:fmt)` and
/// format-style variables: `%`, digits or spaces, `.`, digits, one of `efgEFG`.
pub fn valid_float_format(fmt: &str) -> bool {
    fmt.match_indices('%')
        .any(|(k, _)| float_conversion(&fmt[k + 1..]).is_ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atof_reads_the_longest_number_prefix_like_glibc() {
        let cases: &[(&str, f64)] = &[
            ("  -3.25", -3.25),
            ("3.25", 3.25),
            ("5.", 5.0),
            (".5x", 0.5),
            ("+.5", 0.5),
            ("1e", 1.0),
            ("1e+", 1.0),
            ("2E-3", 2e-3),
            ("5.5.5", 5.5),
            ("0x1f", 31.0),
            ("-0X10", -16.0),
            ("0x", 0.0),
            (".", 0.0),
            ("--1", 0.0),
            ("abc", 0.0),
            ("", 0.0),
        ];
        for &(s, want) in cases {
            assert_eq!(atof(s).to_bits(), want.to_bits(), "{s:?}");
        }
        assert_eq!(atof("-inf"), f64::NEG_INFINITY);
        assert!(atof("NaN").is_nan());
    }

    #[test]
    fn scanners_follow_nesting() {
        assert_eq!(matching_paren(b"(a(b)c)d", 0), Some(6));
        assert_eq!(matching_paren(b"(a(b", 0), None);
        assert_eq!(matching_paren(b"(", 5), None);
        assert_eq!(split_args("a, f(b,c) ,d"), Ok(vec!["a", "f(b,c)", "d"]));
        assert_eq!(split_args(")a,b"), Ok(vec![")a,b"]));
        assert!(split_args("1,2,3,4,5,6,7").is_err());
        assert!(valid_float_format("x %10.3e y"));
        assert!(!valid_float_format("%.f") && !valid_float_format("%d"));
    }
}
