//! C printf-style number formatting (`%g`, `%e`, `%f`, `%d`, widths, flags), byte-for-byte
//! as glibc prints, and the shortest round-trip form that LAMMPS's fmt library uses for
//! data files.
//!
//! STUB: signatures are the contract; the implementation comes with the front end.

/// One value passed to a printf-style format.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FmtArg {
    Int(i64),
    Float(f64),
}

/// Format `spec` (a printf format string, literal text allowed, e.g. `"%12.8g"`,
/// `"x = %.17g"`) with `args` as glibc's `snprintf` would.
pub fn c_format(spec: &str, args: &[FmtArg]) -> Result<String, String> {
    let _ = args;
    Err(format!("unsupported format '{spec}'"))
}

/// `%g` with the given precision (what LAMMPS's default `%g` dump and print use).
pub fn fmt_g(x: f64, precision: usize) -> String {
    let _ = precision;
    format!("{x}")
}

/// fmt's `{}` for a double: shortest digits that round-trip, plain notation when the
/// decimal exponent is in [-4, 16), else `d.ddde+XX` (as LAMMPS write_data prints).
pub fn fmt_shortest(x: f64) -> String {
    format!("{x}")
}
