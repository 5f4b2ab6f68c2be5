//! Argument checks shared by the physics commands, with LAMMPS's acceptance rules
//! (`utils::numeric`, `utils::inumeric`, `utils::bounds`) but errors that point at the word.

use crate::command::{Command, Word};
use crate::diag::Diagnostic;

/// LAMMPS accepts a floating-point argument only in plain decimal or exponent notation:
/// optional sign, digits with an optional point (or a point and digits), optional exponent.
/// `inf`, `nan`, hex floats and trailing garbage are rejected.
fn is_lammps_double(s: &str) -> bool {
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

/// A floating-point argument.
pub fn float(w: &Word, what: &str) -> Result<f64, Diagnostic> {
    if is_lammps_double(&w.text) {
        if let Ok(v) = w.text.parse::<f64>() {
            if v.is_finite() {
                return Ok(v);
            }
        }
    }
    Err(Diagnostic::error_at(
        w.span,
        format!(
            "Expected floating point parameter instead of '{}' for {}",
            w.text, what
        ),
    ))
}

/// An integer argument.
pub fn int(w: &Word, what: &str) -> Result<i64, Diagnostic> {
    let s = w.text.as_str();
    let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
    if !digits.is_empty() && digits.bytes().all(|c| c.is_ascii_digit()) {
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
/// 1..=ntypes (LAMMPS `utils::bounds`).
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
pub fn group_bit(world: &super::World, w: &Word) -> Result<u32, Diagnostic> {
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
}
