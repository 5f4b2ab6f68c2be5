//! Argument parsing shared by the setup commands: numbers with LAMMPS's strictness,
//! `yes`/`no` switches, type ranges like `2*4`, and diagnostics placed on the word.

use crate::command::{Command, Word};
use crate::diag::Diagnostic;

/// An error at `word` with `msg`.
pub fn err_at(word: &Word, msg: impl Into<String>) -> Diagnostic {
    Diagnostic::error_at(word.span, msg)
}

/// "Illegal `cmd` command" at `word` (LAMMPS's generic wording), with a hint of what
/// was wrong.
pub fn illegal(cmd: &Command, word: &Word, detail: &str) -> Diagnostic {
    let msg = if detail.is_empty() {
        format!("Illegal {} command", cmd.name.text)
    } else {
        format!("Illegal {} command: {}", cmd.name.text, detail)
    };
    err_at(word, msg)
}

/// LAMMPS `utils::numeric`: only digits, signs, '.', 'e' and 'E' are allowed, so `inf`
/// and `nan` are refused like in LAMMPS.
pub fn parse_f64(word: &Word) -> Result<f64, Diagnostic> {
    let s = word.text.as_str();
    let chars_ok = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '-' | '+' | '.' | 'e' | 'E'));
    let value = if chars_ok {
        s.parse::<f64>().ok()
    } else {
        None
    };
    match value {
        // an overflowing literal (1e999) would seed Inf/NaN into the run
        Some(v) if !v.is_finite() => Err(err_at(
            word,
            format!("Floating point parameter '{s}' is out of range"),
        )),
        Some(v) => Ok(v),
        None => Err(err_at(
            word,
            format!(
                "Expected floating point parameter instead of '{s}' in input script or data file"
            ),
        )),
    }
}

/// LAMMPS `utils::inumeric` / `bnumeric`: digits and signs only.
pub fn parse_i64(word: &Word) -> Result<i64, Diagnostic> {
    let s = word.text.as_str();
    let chars_ok = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_digit() || c == '-' || c == '+');
    let value = if chars_ok {
        s.parse::<i64>().ok()
    } else {
        None
    };
    value.ok_or_else(|| {
        err_at(
            word,
            format!("Expected integer parameter instead of '{s}' in input script or data file"),
        )
    })
}

/// `yes` / `no`.
pub fn parse_yes_no(cmd: &Command, word: &Word) -> Result<bool, Diagnostic> {
    match word.text.as_str() {
        "yes" => Ok(true),
        "no" => Ok(false),
        _ => Err(illegal(
            cmd,
            word,
            &format!("expected yes or no, got '{}'", word.text),
        )),
    }
}

/// Argument `i` of `cmd` as a float.
pub fn f64_arg(cmd: &Command, i: usize, what: &str) -> Result<f64, Diagnostic> {
    parse_f64(cmd.arg(i, what)?)
}

/// Argument `i` of `cmd` as an integer.
pub fn i64_arg(cmd: &Command, i: usize, what: &str) -> Result<i64, Diagnostic> {
    parse_i64(cmd.arg(i, what)?)
}

/// LAMMPS `utils::bounds`: `N`, `*`, `*N`, `N*`, `M*N` within `[nmin, nmax]`.
pub fn bounds(word: &Word, nmin: i64, nmax: i64) -> Result<(i64, i64), Diagnostic> {
    let s = word.text.as_str();
    let invalid = || err_at(word, format!("Invalid range string: {s}"));
    if s.is_empty()
        || !s
            .chars()
            .all(|c| c.is_ascii_digit() || c == '*' || c == '-')
    {
        return Err(invalid());
    }
    // strtol semantics: a leading number, anything unparsable is 0 (then rejected below).
    let num = |t: &str| -> i64 {
        let end = t
            .char_indices()
            .find(|&(i, c)| !(c.is_ascii_digit() || (i == 0 && c == '-')))
            .map(|(i, _)| i)
            .unwrap_or(t.len());
        t[..end].parse::<i64>().unwrap_or(0)
    };
    let (lo, hi) = match s.find('*') {
        None => (num(s), num(s)),
        Some(_) if s.len() == 1 => (nmin, nmax),
        Some(0) => (nmin, num(&s[1..])),
        Some(p) if p + 1 == s.len() => (num(s), nmax),
        Some(p) => (num(s), num(&s[p + 1..])),
    };
    if lo <= 0 || hi <= 0 {
        return Err(invalid());
    }
    if lo < nmin {
        return Err(err_at(
            word,
            format!("Numeric index {lo} is out of bounds ({nmin}-{nmax})"),
        ));
    }
    if hi > nmax {
        return Err(err_at(
            word,
            format!("Numeric index {hi} is out of bounds ({nmin}-{nmax})"),
        ));
    }
    if lo > hi {
        return Err(err_at(
            word,
            format!("Numeric index {lo} is out of bounds ({nmin}-{hi})"),
        ));
    }
    Ok((lo, hi))
}

/// Split `c_ID[3]` / `c_ID` / `v_name` / `f_ID[2]` into (prefix letter, ID, index);
/// index 0 means no brackets. `None` if `text` has no such prefix.
pub fn split_reference(text: &str) -> Option<(char, &str, Result<usize, ()>)> {
    let (kind, rest) = if let Some(r) = text.strip_prefix("c_") {
        ('c', r)
    } else if let Some(r) = text.strip_prefix("f_") {
        ('f', r)
    } else if let Some(r) = text.strip_prefix("v_") {
        ('v', r)
    } else {
        return None;
    };
    match rest.find('[') {
        None => Some((kind, rest, Ok(0))),
        Some(p) => {
            let id = &rest[..p];
            let inner = rest[p + 1..].strip_suffix(']');
            let idx = match inner {
                Some(n) if !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()) => {
                    n.parse::<usize>().ok().filter(|&v| v > 0).ok_or(())
                }
                _ => Err(()),
            };
            Some((kind, id, idx))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diag::Span;

    fn w(s: &str) -> Word {
        Word {
            text: s.into(),
            span: Span::default(),
            quoted: false,
        }
    }

    #[test]
    fn numbers_are_strict_like_lammps() {
        assert_eq!(parse_f64(&w("1e-3")).ok(), Some(1e-3));
        assert!(parse_f64(&w("inf")).is_err());
        assert!(parse_f64(&w("1.0x")).is_err());
        assert!(parse_i64(&w("2.5")).is_err());
        assert_eq!(parse_i64(&w("-7")).ok(), Some(-7));
    }

    #[test]
    fn ranges_follow_utils_bounds() {
        assert_eq!(bounds(&w("*"), 1, 4).ok(), Some((1, 4)));
        assert_eq!(bounds(&w("2*"), 1, 4).ok(), Some((2, 4)));
        assert_eq!(bounds(&w("*3"), 1, 4).ok(), Some((1, 3)));
        assert_eq!(bounds(&w("2*3"), 1, 4).ok(), Some((2, 3)));
        let e = bounds(&w("5"), 1, 4).unwrap_err();
        assert_eq!(e.message, "Numeric index 5 is out of bounds (1-4)");
        assert!(bounds(&w("a"), 1, 4).is_err());
    }

    #[test]
    fn references_split() {
        assert_eq!(split_reference("c_s[4]"), Some(('c', "s", Ok(4))));
        assert_eq!(split_reference("v_x"), Some(('v', "x", Ok(0))));
        assert_eq!(split_reference("c_s[0]"), Some(('c', "s", Err(()))));
        assert_eq!(split_reference("x"), None);
    }
}
