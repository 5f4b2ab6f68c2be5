//! LAMMPS's argument parsers (`utils::inumeric`, `numeric`, `bounds`), IDs, and the
//! printf of variable values.

use crate::io::printf::{c_format, FmtArg};
use crate::script::vars::EvalError;

/// Whether `name` is a valid LAMMPS ID (letters, digits, underscores).
pub fn is_id(name: &str) -> bool {
    !name.is_empty() && name.bytes().all(|c| c.is_ascii_alphanumeric() || c == b'_')
}

/// printf one float with a C format (through crate::io::printf).
pub fn format_float(spec: &str, x: f64) -> Result<String, EvalError> {
    Ok(c_format(spec, &[FmtArg::Float(x)])?)
}

/// C's `%.15g`, LAMMPS's format for equal-style values in `${name}`.
pub fn fmt15(x: f64) -> String {
    format_float("%.15g", x).unwrap_or_else(|_| format!("{x}"))
}

/// LAMMPS's `utils::inumeric`: an integer, or the LAMMPS error for anything else.
pub fn inumeric(s: &str) -> Result<i64, EvalError> {
    let t = s.trim();
    let digits = t.strip_prefix(['-', '+']).unwrap_or(t);
    if digits.is_empty() || !digits.bytes().all(|c| c.is_ascii_digit()) {
        return Err(format!(
            "Expected integer parameter instead of '{s}' in input script or data file"
        )
        .into());
    }
    t.parse::<i64>().map_err(|_| {
        format!("Expected integer parameter instead of '{s}' in input script or data file").into()
    })
}

/// LAMMPS's `utils::bounds`: a range `N`, `*`, `*N`, `N*` or `M*N` within
/// `[nmin, nmax]` (as pair_coeff, mass and partition take them).
pub fn bounds(s: &str, nmin: i64, nmax: i64) -> Result<(i64, i64), EvalError> {
    if !s
        .chars()
        .all(|c| c == '*' || c == '-' || c.is_ascii_digit())
    {
        return Err(format!("Invalid range string: {s}").into());
    }
    // strtol: the leading integer, 0 when there is none.
    let num = |t: &str| -> i64 {
        let end = t
            .char_indices()
            .take_while(|&(k, c)| c.is_ascii_digit() || (k == 0 && c == '-'))
            .count();
        t[..end].parse().unwrap_or(0)
    };
    let (lo, hi) = match s.find('*') {
        None => (num(s), num(s)),
        Some(_) if s.len() == 1 => (nmin, nmax),
        Some(0) => (nmin, num(&s[1..])),
        Some(k) if k + 1 == s.len() => (num(s), nmax),
        Some(k) => (num(s), num(&s[k + 1..])),
    };
    if lo <= 0 || hi <= 0 {
        return Err(format!("Invalid range string: {s}").into());
    }
    if lo < nmin {
        return Err(format!("Numeric index {lo} is out of bounds ({nmin}-{nmax})").into());
    }
    if hi > nmax {
        return Err(format!("Numeric index {hi} is out of bounds ({nmin}-{nmax})").into());
    }
    if lo > hi {
        return Err(format!("Numeric index {lo} is out of bounds ({nmin}-{hi})").into());
    }
    Ok((lo, hi))
}

/// LAMMPS's `utils::numeric`: a floating-point number, or the LAMMPS error.
pub fn numeric(s: &str) -> Result<f64, EvalError> {
    let t = s.trim();
    let ok = !t.is_empty()
        && t.bytes()
            .all(|c| c.is_ascii_digit() || b"+-.eE".contains(&c))
        && t.parse::<f64>().is_ok();
    if !ok {
        return Err(format!(
            "Expected floating point parameter instead of '{s}' in input script or data file"
        )
        .into());
    }
    t.parse::<f64>().map_err(|e| EvalError::new(e.to_string()))
}

/// C's `atof`: the value of the longest numeric prefix (0 when there is none).
fn c_atof(s: &str) -> f64 {
    (0..=s.len())
        .rev()
        .filter(|&k| s.is_char_boundary(k))
        .find_map(|k| {
            s[..k]
                .parse::<f64>()
                .ok()
                .filter(|_| !s[..k].ends_with(['e', 'E']))
        })
        .unwrap_or(0.0)
}

/// C's `atoi`: an optional sign and the digits after it (0 when there are none).
fn c_atoi(s: &str) -> i64 {
    let (sign, rest) = match s.strip_prefix('-') {
        Some(r) => (-1, r),
        None => (1, s.strip_prefix('+').unwrap_or(s)),
    };
    let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
    sign * digits.parse::<i64>().unwrap_or(0)
}

/// A word LAMMPS 2021 takes as a number although it is malformed: its `utils::numeric`
/// checks only that every character is a digit, a sign, '.', 'e' or 'E' (`inumeric`:
/// a digit or a sign) and then reads the word with `atof` (`atoi`). LAMMPS 2025 refuses
/// such words, and so does lmp-rs; this is the note its error carries.
pub fn lammps2021_reads_as(s: &str, integer: bool) -> Option<String> {
    let allowed: &[u8] = if integer { b"+-" } else { b"+-.eE" };
    let lenient = !s.is_empty()
        && s.bytes()
            .all(|c| c.is_ascii_digit() || allowed.contains(&c));
    if !lenient {
        return None;
    }
    let value = if integer {
        c_atoi(s).to_string()
    } else {
        fmt15(c_atof(s))
    };
    Some(format!(
        "LAMMPS 2021 accepts '{s}' and reads it as {value}; lmp-rs refuses it, as LAMMPS 2025 does"
    ))
}

#[cfg(test)]
mod tests {
    use super::lammps2021_reads_as;

    /// The values are what Debian's lmp 2021 printed for `timestep W` / `thermo W`.
    #[test]
    fn malformed_numbers_lammps_2021_reads() {
        let note = |s, int| lammps2021_reads_as(s, int).unwrap_or_default();
        assert!(note("e0", false).contains("reads it as 0;"));
        assert!(note("1.2.3", false).contains("reads it as 1.2;"));
        assert!(note("1e+", false).contains("reads it as 1;"));
        assert!(note("-.5e-1x", false).is_empty());
        assert!(note("1-2", true).contains("reads it as 1;"));
        assert!(note("--3", true).contains("reads it as 0;"));
        assert!(note("5.", true).is_empty());
        assert!(lammps2021_reads_as("inf", false).is_none());
    }
}
