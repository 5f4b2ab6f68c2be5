//! C printf-style number formatting (`%g`, `%e`, `%f`, `%d`, widths, flags), byte-for-byte
//! as glibc prints, and the shortest round-trip form that LAMMPS's fmt library uses for
//! data files.
//!
//! Digits come from Rust's float formatting, which is exact: `{:.*e}` and `{:.*}` round the
//! exact binary value to nearest with ties to even, as glibc does in the default rounding
//! mode, and `{:e}` gives the shortest round-trip digits (closest to the exact value), as
//! fmt's Dragonbox does. This module only lays those digits out. The tests check the layout
//! against the real glibc `snprintf` and the real `lmp` `write_data`.

/// A format string `c_format` refuses (the message names the conversion and the format).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct FormatError(String);

impl From<String> for FormatError {
    fn from(message: String) -> Self {
        FormatError(message)
    }
}

impl From<&str> for FormatError {
    fn from(message: &str) -> Self {
        FormatError(message.to_string())
    }
}

/// A bad format reported at the command that used it.
impl From<FormatError> for crate::diag::Diagnostic {
    fn from(e: FormatError) -> Self {
        crate::diag::Diagnostic::error(e.0)
    }
}

/// One value passed to a printf-style format.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FmtArg {
    Int(i64),
    Float(f64),
}

/// Format `spec` (a printf format string, literal text allowed, e.g. `"%12.8g"`,
/// `"x = %.17g"`) with `args` as glibc's `snprintf` would.
///
/// Supported: `%d %i %u %x %X %o %e %E %f %F %g %G %%`, flags `- + space # 0`, width,
/// precision (`.` alone means 0), length modifiers `h hh l ll L q j z t` (accepted; see
/// below). Not supported (Err): `*` width/precision, `%s %c %p %n %a`, positional `%1$`.
///
/// Argument types: an `Int` given to a float conversion is formatted as the double with the
/// same value (so `%g` of `Int(3)` is `3`); a `Float` given to an integer conversion is an
/// error, since C would print garbage there. `%d`/`%i` print the full 64-bit value whatever
/// the length modifier. `%u %x %o` without `l`/`ll`/`j`/`z`/`t` treat a value in the 32-bit
/// range as C's `unsigned int` (so `%x` of -1 is `ffffffff`), otherwise as a 64-bit
/// unsigned value. A different number of arguments than conversions is an error.
pub fn c_format(spec: &str, args: &[FmtArg]) -> Result<String, FormatError> {
    let mut out = String::with_capacity(spec.len() + 16 * args.len());
    let mut remaining_args = args.iter();
    let mut rest = spec;
    while let Some(pos) = rest.find('%') {
        out.push_str(&rest[..pos]);
        let after = &rest[pos + 1..];
        let (conv, consumed) =
            parse_conversion(after).map_err(|e| FormatError(format!("{e} in '{spec}'")))?;
        rest = &after[consumed..];
        if conv.kind == 'p' {
            // '%' kind reused as marker for a literal percent sign
            out.push('%');
            continue;
        }
        let arg = remaining_args.next().ok_or_else(|| {
            format!(
                "format '{spec}' has more conversions than the {} argument(s) given",
                args.len()
            )
        })?;
        format_one(&conv, *arg, &mut out).map_err(|e| format!("{e} in '{spec}'"))?;
    }
    out.push_str(rest);
    if remaining_args.next().is_some() {
        return Err(format!(
            "format '{spec}' has fewer conversions than the {} argument(s) given",
            args.len()
        )
        .into());
    }
    Ok(out)
}

/// [`c_format`] as C's printf takes extra arguments: a format with fewer conversions than
/// `args` (`dump_modify format float .17g`, no `%` at all) prints with the first ones and
/// ignores the rest. More conversions than arguments is still an error.
pub fn c_format_extra_ok(spec: &str, args: &[FmtArg]) -> Result<String, FormatError> {
    let mut n = 0;
    let mut rest = spec;
    while let Some(pos) = rest.find('%') {
        let after = &rest[pos + 1..];
        let (conv, consumed) =
            parse_conversion(after).map_err(|e| FormatError(format!("{e} in '{spec}'")))?;
        rest = &after[consumed..];
        if conv.kind != 'p' {
            n += 1;
        }
    }
    c_format(spec, &args[..n.min(args.len())])
}

/// `%g` with the given precision (what LAMMPS's default `%g` dump and print use).
pub fn fmt_g(x: f64, precision: usize) -> String {
    let conv = Conversion {
        // %g drops trailing zeros, and a double has at most 767 significant digits, so
        // clamping an absurd precision changes nothing in the output.
        precision: Some(precision.min(MAX_FIELD)),
        kind: 'g',
        ..Conversion::default()
    };
    let mut out = String::new();
    format_float(&conv, x, &mut out);
    out
}

/// fmt's `{}` for a double: shortest digits that round-trip, plain notation when the
/// decimal exponent is in [-4, 16), else `d.ddde+XX` (as LAMMPS write_data prints).
///
/// Integral values print without a decimal point (`2500`), negative zero as `-0`, and the
/// non-finite values as `inf`, `-inf`, `nan`, `-nan` (the sign bit decides).
pub fn fmt_shortest(x: f64) -> String {
    let sign = if x.is_sign_negative() { "-" } else { "" };
    if x.is_nan() {
        return format!("{sign}nan");
    }
    if x.is_infinite() {
        return format!("{sign}inf");
    }
    if x == 0.0 {
        return format!("{sign}0");
    }
    let (digits, exp) = shortest_digits(x.abs());
    let mut out = String::from(sign);
    if (-4..16).contains(&exp) {
        place_point(&digits, exp, &mut out);
    } else {
        out.push_str(&digits[..1]);
        if digits.len() > 1 {
            out.push('.');
            out.push_str(&digits[1..]);
        }
        push_exponent(exp, 'e', &mut out);
    }
    out
}

/// Shortest round-trip digits of a positive finite `a` and the decimal exponent of the
/// first digit, choosing as fmt's Dragonbox does: fewest digits, then the candidate nearest
/// the exact value, ties to even. Rust's `{:e}` gives the fewest digits but may take the
/// upper candidate on a tie (1000000000000000.25 -> ...0.3 where fmt prints ...0.2), so the
/// correctly rounded value at that length (ties to even) wins whenever it round-trips.
fn shortest_digits(a: f64) -> (String, i64) {
    let (digits, exp) = split_exp_form(&format!("{a:e}"));
    let precision = digits.len().saturating_sub(1);
    let nearest = format!("{a:.precision$e}");
    if nearest.parse::<f64>() == Ok(a) {
        let (near_digits, near_exp) = split_exp_form(&nearest);
        // Trailing zeros would mean a shorter form exists, which `{:e}` already found.
        if near_digits.len() == digits.len() {
            return (near_digits, near_exp);
        }
    }
    (digits, exp)
}

/// One parsed `%...` conversion.
#[derive(Clone, Copy, Debug, Default)]
struct Conversion {
    left: bool,
    plus: bool,
    space: bool,
    alt: bool,
    zero: bool,
    width: usize,
    precision: Option<usize>,
    /// `l`, `ll`, `j`, `z` or `t` seen: unsigned conversions use 64 bits.
    long: bool,
    /// The conversion letter; `p` marks a literal `%%`.
    kind: char,
}

/// Width and precision above this are refused: a hostile format cannot ask for gigabytes,
/// and Rust's formatter panics on a precision near `u16::MAX`.
const MAX_FIELD: usize = 60_000;

/// Parse the part of a conversion after `%`. Returns it and the number of bytes consumed.
fn parse_conversion(s: &str) -> Result<(Conversion, usize), FormatError> {
    let bytes = s.as_bytes();
    let mut i = 0;
    let mut conv = Conversion::default();
    while let Some(&b) = bytes.get(i) {
        match b {
            b'-' => conv.left = true,
            b'+' => conv.plus = true,
            b' ' => conv.space = true,
            b'#' => conv.alt = true,
            b'0' => conv.zero = true,
            _ => break,
        }
        i += 1;
    }
    let (width, used) = parse_number(&bytes[i..])?;
    conv.width = width.unwrap_or(0);
    i += used;
    if bytes.get(i) == Some(&b'.') {
        i += 1;
        let (prec, used) = parse_number(&bytes[i..])?;
        conv.precision = Some(prec.unwrap_or(0));
        i += used;
    }
    if matches!(bytes.get(i), Some(b'*')) || matches!(bytes.get(i), Some(b'$')) {
        return Err("'*' and '$' in printf conversions are not supported".into());
    }
    while let Some(&b) = bytes.get(i) {
        match b {
            b'h' | b'L' => {}
            b'l' | b'q' | b'j' | b'z' | b't' => conv.long = true,
            _ => break,
        }
        i += 1;
    }
    let kind = match bytes.get(i) {
        None => return Err("format ends inside a '%' conversion".into()),
        Some(b'%') => 'p',
        Some(&b) if b"diuxXoeEfFgG".contains(&b) => b as char,
        Some(_) => {
            let bad: String = s[i..].chars().take(1).collect();
            return Err(format!("unsupported printf conversion '%{bad}'").into());
        }
    };
    conv.kind = kind;
    Ok((conv, i + 1))
}

/// Parse a run of decimal digits; `None` if there are none.
fn parse_number(bytes: &[u8]) -> Result<(Option<usize>, usize), FormatError> {
    let mut value: usize = 0;
    let mut used = 0;
    while let Some(&b) = bytes.get(used) {
        if !b.is_ascii_digit() {
            break;
        }
        value = value * 10 + usize::from(b - b'0');
        if value > MAX_FIELD {
            return Err(format!("printf width or precision above {MAX_FIELD}").into());
        }
        used += 1;
    }
    Ok(((used > 0).then_some(value), used))
}

fn format_one(conv: &Conversion, arg: FmtArg, out: &mut String) -> Result<(), FormatError> {
    match (conv.kind, arg) {
        ('e' | 'E' | 'f' | 'F' | 'g' | 'G', FmtArg::Float(x)) => format_float(conv, x, out),
        // Exact for |v| <= 2^53, which covers every count LAMMPS prints.
        ('e' | 'E' | 'f' | 'F' | 'g' | 'G', FmtArg::Int(v)) => format_float(conv, v as f64, out),
        (_, FmtArg::Int(v)) => format_int(conv, v, out),
        (kind, FmtArg::Float(x)) => {
            return Err(format!(
                "floating-point value {} given to integer conversion '%{kind}'",
                fmt_shortest(x)
            )
            .into())
        }
    }
    Ok(())
}

/// Lay out `sign`, `prefix` and `body` in the field: spaces on the left (default), spaces
/// on the right (`-`), or zeros between prefix and body (`0`, when `zero_pad` allows it).
fn pad_field(
    conv: &Conversion,
    sign: &str,
    prefix: &str,
    body: &str,
    zero_pad: bool,
    out: &mut String,
) {
    let len = sign.len() + prefix.len() + body.len();
    let fill = conv.width.saturating_sub(len);
    if conv.left {
        out.push_str(sign);
        out.push_str(prefix);
        out.push_str(body);
        out.extend(std::iter::repeat_n(' ', fill));
    } else if zero_pad {
        out.push_str(sign);
        out.push_str(prefix);
        out.extend(std::iter::repeat_n('0', fill));
        out.push_str(body);
    } else {
        out.extend(std::iter::repeat_n(' ', fill));
        out.push_str(sign);
        out.push_str(prefix);
        out.push_str(body);
    }
}

fn format_int(conv: &Conversion, v: i64, out: &mut String) {
    let (negative, magnitude, digits) = match conv.kind {
        'd' | 'i' => {
            let m = v.unsigned_abs();
            (v < 0, m, m.to_string())
        }
        kind => {
            let u = if conv.long || !(i64::from(i32::MIN)..=i64::from(u32::MAX)).contains(&v) {
                v as u64
            } else {
                u64::from(v as u32)
            };
            let text = match kind {
                'x' => format!("{u:x}"),
                'X' => format!("{u:X}"),
                'o' => format!("{u:o}"),
                _ => u.to_string(),
            };
            (false, u, text)
        }
    };
    let mut body = match conv.precision {
        // C: precision 0 with value 0 prints no digits at all.
        Some(0) if magnitude == 0 => String::new(),
        Some(p) if p > digits.len() => "0".repeat(p - digits.len()) + &digits,
        _ => digits,
    };
    // '#' with 'o' makes the first digit a 0.
    if conv.alt && conv.kind == 'o' && !body.starts_with('0') {
        body.insert(0, '0');
    }
    let prefix = match conv.kind {
        'x' if conv.alt && magnitude != 0 => "0x",
        'X' if conv.alt && magnitude != 0 => "0X",
        _ => "",
    };
    let sign = if !matches!(conv.kind, 'd' | 'i') {
        ""
    } else if negative {
        "-"
    } else if conv.plus {
        "+"
    } else if conv.space {
        " "
    } else {
        ""
    };
    let zero_pad = conv.zero && conv.precision.is_none();
    pad_field(conv, sign, prefix, &body, zero_pad, out);
}

fn format_float(conv: &Conversion, x: f64, out: &mut String) {
    let upper = conv.kind.is_ascii_uppercase();
    let sign = if x.is_sign_negative() {
        "-"
    } else if conv.plus {
        "+"
    } else if conv.space {
        " "
    } else {
        ""
    };
    if !x.is_finite() {
        let word = match (x.is_nan(), upper) {
            (true, false) => "nan",
            (true, true) => "NAN",
            (false, false) => "inf",
            (false, true) => "INF",
        };
        // glibc pads inf/nan with spaces even under the '0' flag.
        pad_field(conv, sign, "", word, false, out);
        return;
    }
    let a = x.abs();
    let precision = conv.precision.unwrap_or(6);
    let exp_char = if upper { 'E' } else { 'e' };
    let body = match conv.kind {
        'f' | 'F' => fixed(a, precision, conv.alt),
        'e' | 'E' => exponential(a, precision, conv.alt, exp_char),
        _ => general(a, precision, conv.alt, exp_char),
    };
    pad_field(conv, sign, "", &body, conv.zero, out);
}

/// `%.{p}f` of a non-negative finite value.
fn fixed(a: f64, precision: usize, alt: bool) -> String {
    let mut s = format!("{a:.precision$}");
    if alt && precision == 0 {
        s.push('.');
    }
    s
}

/// `%.{p}e` of a non-negative finite value.
fn exponential(a: f64, precision: usize, alt: bool, exp_char: char) -> String {
    let (digits, exp) = split_exp_form(&format!("{a:.precision$e}"));
    let mut s = String::with_capacity(digits.len() + 6);
    s.push_str(&digits[..1]);
    if precision > 0 || alt {
        s.push('.');
    }
    s.push_str(&digits[1..]);
    push_exponent(exp, exp_char, &mut s);
    s
}

/// `%.{p}g` of a non-negative finite value.
fn general(a: f64, precision: usize, alt: bool, exp_char: char) -> String {
    let p = precision.max(1);
    // The exponent X after rounding to P significant digits decides the style.
    let (digits, x) = split_exp_form(&format!("{a:.prec$e}", prec = p - 1));
    let p_i = p as i64;
    let mut s = String::with_capacity(p + 8);
    if alt && x == p_i && carried_into_new_decade(a, x) {
        // glibc quirk, kept for byte equality: when rounding carries a value that would
        // have used plain style (e.g. 999999.5 under %#g) into the exponent style, glibc
        // prints just "1." and the exponent ("1.e+06"), not "1.00000e+06".
        s.push_str("1.");
        push_exponent(x, exp_char, &mut s);
    } else if x < -4 || x >= p_i {
        s.push_str(&digits[..1]);
        let mut frac = &digits[1..];
        if !alt {
            frac = frac.trim_end_matches('0');
        }
        if !frac.is_empty() || alt {
            s.push('.');
        }
        s.push_str(frac);
        push_exponent(x, exp_char, &mut s);
    } else {
        // Same P significant digits, laid out without exponent.
        place_point(&digits, x, &mut s);
        if alt {
            // Keep trailing zeros, and the point even if nothing follows it.
            if !s.contains('.') {
                s.push('.');
            }
        } else if s.contains('.') {
            let trimmed = s.trim_end_matches('0').trim_end_matches('.').len();
            s.truncate(trimmed);
        }
    }
    s
}

/// Whether `a` (finite, > 0) is below 10^`exp`, i.e. rounding carried it up a decade.
fn carried_into_new_decade(a: f64, exp: i64) -> bool {
    // 800 significant digits are exact for every double (at most 767 are needed), so this
    // exponent is floor(log10(a)) with no rounding.
    let (_, true_exp) = split_exp_form(&format!("{a:.800e}"));
    true_exp < exp
}

/// Split Rust's `{:e}` output (`d.ddde-5`, `1e16`) into its digits (no point) and exponent.
fn split_exp_form(s: &str) -> (String, i64) {
    let (mantissa, exp) = s.split_once('e').unwrap_or((s, "0"));
    let digits: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
    (digits, exp.parse().unwrap_or(0))
}

/// Write `digits` (first digit at decimal exponent `exp`) in plain notation, with all the
/// digits given (`digits` = "25", exp 3 -> "2500"; exp -2 -> "0.025").
fn place_point(digits: &str, exp: i64, out: &mut String) {
    let n = digits.len() as i64;
    if exp < 0 {
        out.push_str("0.");
        out.extend(std::iter::repeat_n('0', (-exp - 1) as usize));
        out.push_str(digits);
    } else if exp + 1 >= n {
        out.push_str(digits);
        out.extend(std::iter::repeat_n('0', (exp + 1 - n) as usize));
    } else {
        let (int_part, frac_part) = digits.split_at((exp + 1) as usize);
        out.push_str(int_part);
        out.push('.');
        out.push_str(frac_part);
    }
}

/// `e+05`, `e-300`: sign always, at least two digits (C and fmt agree on this).
fn push_exponent(exp: i64, exp_char: char, out: &mut String) {
    out.push(exp_char);
    out.push(if exp < 0 { '-' } else { '+' });
    let m = exp.unsigned_abs();
    if m < 10 {
        out.push('0');
    }
    out.push_str(&m.to_string());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(spec: &str, x: f64) -> String {
        c_format(spec, &[FmtArg::Float(x)]).unwrap_or_else(|e| e.to_string())
    }

    #[test]
    fn g_examples() {
        assert_eq!(f("%g", 0.0086602540378), "0.00866025");
        assert_eq!(f("%g", 100000.0), "100000");
        assert_eq!(f("%g", 1000000.0), "1e+06");
        assert_eq!(f("%g", 0.0001), "0.0001");
        assert_eq!(f("%g", 0.00001), "1e-05");
        assert_eq!(f("%12.8g", 0.0013089969389957), "0.0013089969");
        assert_eq!(f("%g", -0.0), "-0");
        assert_eq!(fmt_g(9.9999996, 6), "10");
    }

    #[test]
    fn errors_not_panics() {
        assert!(c_format("%d %d", &[FmtArg::Int(1)]).is_err());
        assert!(c_format("%d", &[FmtArg::Int(1), FmtArg::Int(2)]).is_err());
        assert!(c_format("%d", &[FmtArg::Float(1.0)]).is_err());
        assert!(c_format("%", &[]).is_err());
        assert!(c_format("%s", &[FmtArg::Int(1)]).is_err());
        assert!(c_format("%*d", &[FmtArg::Int(1)]).is_err());
        assert!(c_format("%99999999999999999999d", &[FmtArg::Int(1)]).is_err());
        assert!(c_format("%.60001f", &[FmtArg::Float(1.5)]).is_err());
        assert!(c_format("%60001d", &[FmtArg::Int(1)]).is_err());
        assert_eq!(
            c_format("%.60000e", &[FmtArg::Float(1.5)]).map(|s| s.len()),
            Ok(60006)
        );
        assert_eq!(
            c_format("%60000.60000f", &[FmtArg::Float(-1e308)]).map(|s| s.len()),
            Ok(60311)
        );
        assert_eq!(fmt_g(1.5, usize::MAX), "1.5");
        assert_eq!(
            c_format("%#.60000g", &[FmtArg::Float(1.5)]).map(|s| s.len()),
            Ok(60001)
        );
        assert_eq!(
            c_format("100%% é %d", &[FmtArg::Int(-3)]).as_deref(),
            Ok("100% é -3")
        );
    }

    proptest::proptest! {
        #[test]
        fn arbitrary_formats_never_panic(
            spec in "[%a-z0-9 .+#*$lhLé-]{0,12}",
            ints in proptest::collection::vec(proptest::num::i64::ANY, 0..3),
            x in proptest::num::f64::ANY,
        ) {
            let mut args: Vec<FmtArg> = ints.into_iter().map(FmtArg::Int).collect();
            args.push(FmtArg::Float(x));
            let _ = c_format(&spec, &args);
            let _ = c_format(&spec, &args[..args.len() - 1]);
        }
    }

    #[test]
    fn shortest_examples() {
        assert_eq!(fmt_shortest(1.5e15), "1500000000000000");
        assert_eq!(fmt_shortest(1e16), "1e+16");
        assert_eq!(fmt_shortest(1e-4), "0.0001");
        assert_eq!(fmt_shortest(1e-5), "1e-05");
        assert_eq!(fmt_shortest(1.5e20), "1.5e+20");
        assert_eq!(fmt_shortest(1e-300), "1e-300");
        assert_eq!(fmt_shortest(2500.0), "2500");
        assert_eq!(fmt_shortest(-0.004726588911448249), "-0.004726588911448249");
        assert_eq!(
            fmt_shortest(-1.228316880382317e-06),
            "-1.228316880382317e-06"
        );
        assert_eq!(fmt_shortest(-0.0), "-0");
        assert_eq!(fmt_shortest(0.0), "0");
    }
}
