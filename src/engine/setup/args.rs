//! The one argument parser of the engine, shared by the setup and the physics commands:
//! numbers with LAMMPS's strictness (`utils::numeric`, `utils::inumeric`), `yes`/`no`
//! switches, ranges like `2*4` (`utils::bounds`), and diagnostics placed on the word.
//!
//! Two message dialects exist and are kept byte for byte: the setup commands say
//! "... in input script or data file" (`parse_f64`, `parse_i64`, `bounds`, `parse_yes_no`),
//! the physics commands name what was expected (`float`, `int`, `type_range`, `yes_no`).
//! Both accept exactly the same words ([`is_lammps_double`], [`is_lammps_int`]).

use crate::diag::Diagnostic;
use crate::engine::state::world::World;
use crate::script::command::{Command, Word};

/// LAMMPS accepts a floating-point argument only in plain decimal or exponent notation:
/// optional sign, digits with an optional point (or a point and digits), optional exponent.
/// `inf`, `nan`, hex floats and trailing garbage are rejected. (Exactly the words made of
/// digits, signs, `.`, `e`, `E` that Rust's `f64` parser accepts.)
pub fn is_lammps_double(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let int_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - int_start;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let frac_start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        digits += i - frac_start;
    }
    if digits == 0 {
        return false;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let exp_start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == exp_start {
            return false;
        }
    }
    i == b.len()
}

/// LAMMPS `utils::inumeric`: an optional sign and digits only.
pub fn is_lammps_int(s: &str) -> bool {
    let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
    !digits.is_empty() && digits.bytes().all(|c| c.is_ascii_digit())
}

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
    let value = if is_lammps_double(s) {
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
        None => Err(with_2021_note(
            err_at(
                word,
                format!(
                "Expected floating point parameter instead of '{s}' in input script or data file"
            ),
            ),
            s,
            false,
        )),
    }
}

/// LAMMPS `utils::inumeric` / `bnumeric`: digits and signs only.
pub fn parse_i64(word: &Word) -> Result<i64, Diagnostic> {
    let s = word.text.as_str();
    let value = if is_lammps_int(s) {
        s.parse::<i64>().ok()
    } else {
        None
    };
    value.ok_or_else(|| {
        with_2021_note(
            err_at(
                word,
                format!("Expected integer parameter instead of '{s}' in input script or data file"),
            ),
            s,
            true,
        )
    })
}

/// Adds the note on a malformed number LAMMPS 2021 would have read anyway.
fn with_2021_note(d: Diagnostic, s: &str, integer: bool) -> Diagnostic {
    match crate::script::vars::variables::lammps2021_reads_as(s, integer) {
        Some(note) if d.help.is_none() => d.with_help(note),
        _ => d,
    }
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

// The physics commands' dialect: the message names what was expected.

/// A floating-point argument (physics dialect: "... for {what}").
pub fn float(w: &Word, what: &str) -> Result<f64, Diagnostic> {
    if is_lammps_double(&w.text) {
        if let Ok(v) = w.text.parse::<f64>() {
            if v.is_finite() {
                return Ok(v);
            }
        }
    }
    Err(with_2021_note(
        Diagnostic::error_at(
            w.span,
            format!(
                "Expected floating point parameter instead of '{}' for {}",
                w.text, what
            ),
        ),
        &w.text,
        false,
    ))
}

/// An integer argument (physics dialect).
pub fn int(w: &Word, what: &str) -> Result<i64, Diagnostic> {
    let s = w.text.as_str();
    if is_lammps_int(s) {
        if let Ok(v) = s.parse::<i64>() {
            return Ok(v);
        }
    }
    Err(Diagnostic::error_at(
        w.span,
        format!(
            "Expected integer parameter instead of '{}' for {}",
            w.text, what
        ),
    ))
}

/// `yes` or `no`.
pub fn yes_no(w: &Word, what: &str) -> Result<bool, Diagnostic> {
    match w.text.as_str() {
        "yes" => Ok(true),
        "no" => Ok(false),
        _ => Err(Diagnostic::error_at(
            w.span,
            format!(
                "Expected 'yes' or 'no' for {} instead of '{}'",
                what, w.text
            ),
        )),
    }
}

/// A type range as in `pair_coeff`: `N`, `*`, `N*`, `*M`, `N*M`, checked against
/// 1..=ntypes (LAMMPS `utils::bounds`, physics dialect: "Invalid type range"; the
/// setup commands use [`bounds`]).
pub fn type_range(w: &Word, ntypes: usize) -> Result<(usize, usize), Diagnostic> {
    let s = w.text.as_str();
    let bad = |msg: String| Diagnostic::error_at(w.span, msg);
    let parse = |p: &str| -> Result<usize, Diagnostic> {
        if !p.is_empty() && p.bytes().all(|c| c.is_ascii_digit()) {
            p.parse::<usize>()
                .map_err(|_| bad(format!("Invalid type range '{s}'")))
        } else {
            Err(bad(format!("Invalid type range '{s}'")))
        }
    };
    let (lo, hi) = match s.find('*') {
        None => {
            let v = parse(s)?;
            (v, v)
        }
        Some(k) => {
            let (a, b) = (&s[..k], &s[k + 1..]);
            let lo = if a.is_empty() { 1 } else { parse(a)? };
            let hi = if b.is_empty() { ntypes } else { parse(b)? };
            (lo, hi)
        }
    };
    if lo < 1 || hi > ntypes || lo > hi {
        return Err(bad(format!(
            "Numeric index {s} is out of bounds (1-{ntypes})"
        )));
    }
    Ok((lo, hi))
}

/// The group named by `w`, as its mask bit.
pub fn group_bit(world: &World, w: &Word) -> Result<u32, Diagnostic> {
    world.group_bit(&w.text).ok_or_else(|| {
        let d = Diagnostic::error_at(w.span, format!("Could not find group ID '{}'", w.text));
        match crate::diag::suggest(&w.text, world.groups.iter().map(|g| g.as_str())) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => d,
        }
    })
}

/// Error for a word that is not one of the accepted keywords.
pub fn unknown(w: &Word, context: &str, allowed: &[&str]) -> Diagnostic {
    let d = Diagnostic::error_at(
        w.span,
        format!("Illegal {context} command: unknown keyword '{}'", w.text),
    );
    match crate::diag::suggest(&w.text, allowed.iter().copied()) {
        Some(s) => d.with_help(format!("did you mean `{s}`?")),
        None => d.with_help(format!("expected one of: {}", allowed.join(", "))),
    }
}

/// Error at the end of `cmd` for a missing argument.
pub fn missing(cmd: &Command, what: &str) -> Diagnostic {
    match cmd.arg(cmd.args.len(), what) {
        Err(d) => d,
        Ok(_) => Diagnostic::error(format!("Illegal {} command: missing {what}", cmd.name.text)),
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
    fn doubles_follow_lammps_rules() {
        for ok in ["1", "-1.5", "+.5", "1e7", "2.5E-3", "1.", "0.0"] {
            assert!(is_lammps_double(ok), "{ok}");
        }
        for bad in [
            "", "inf", "nan", "1e", "e5", "1.5x", ".", "-", "0x10", "1,0",
        ] {
            assert!(!is_lammps_double(bad), "{bad}");
        }
    }

    #[test]
    fn references_split() {
        assert_eq!(split_reference("c_s[4]"), Some(('c', "s", Ok(4))));
        assert_eq!(split_reference("v_x"), Some(('v', "x", Ok(0))));
        assert_eq!(split_reference("c_s[0]"), Some(('c', "s", Err(()))));
        assert_eq!(split_reference("x"), None);
    }
}
