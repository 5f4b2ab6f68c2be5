//! `$`-substitution as LAMMPS 2021 does it, usable without an interpreter (the engine's
//! `fix print` and `run every` need it too).
//!
//! Facts (input.cpp `substitute`, checked with lmp): `$x` takes exactly one character as
//! the name; `${name}` ends at the first `}`; `$(formula)` ends at the matching `)` and
//! is printed with `%.20g`, or with the format after its last `:` when that starts with
//! `%` (only `%[0-9 ]*.[0-9]+[efgEFG]` conversions are accepted); equal-style variables
//! substitute with `%.15g`. Nothing is substituted inside quotes, and the substituted
//! text is not scanned again.

use super::syntax::{span_of, text_at, to_string, Ch, Origin, Quotes, Text};
use crate::diag::{suggest, Diagnostic};
use crate::script::vars::expr;
use crate::script::vars::variables::{format_float, Style, Variables};
use crate::script::vars::{EvalContext, EvalError};

/// Substitute `text` (no spans: errors carry LAMMPS's message only).
pub fn substitute_str(
    text: &str,
    vars: &mut Variables,
    ctx: &mut dyn EvalContext,
) -> Result<String, EvalError> {
    let o = Origin {
        file: 0,
        line: 0,
        col: 0,
        len: 0,
    };
    substitute(&text_at(text, o), vars, ctx, &mut |_| {})
        .map(|t| to_string(&t))
        .map_err(|d| EvalError::new(d.message))
}

/// Substitute `$x`, `${name}`, `$(formula)` and `$(formula:%fmt)` outside quotes in
/// `t`; `on_step` sees the whole line after each substitution (LAMMPS echoes it).
pub fn substitute(
    t: &[Ch],
    vars: &mut Variables,
    ctx: &mut dyn EvalContext,
    on_step: &mut dyn FnMut(&str),
) -> Result<Text, Diagnostic> {
    let mut out: Text = Vec::with_capacity(t.len());
    let mut q = Quotes::default();
    let mut i = 0;
    while i < t.len() {
        if t[i].c == '$' && q.flag == 0 {
            let next = t.get(i + 1).map(|c| c.c);
            let (value, end) = match next {
                Some('{') => {
                    let close = t[i + 2..].iter().position(|c| c.c == '}');
                    let Some(k) = close else {
                        return Err(Diagnostic::error_at(
                            span_of(&t[i..]).unwrap_or_default(),
                            "Invalid variable name",
                        ));
                    };
                    let end = i + 2 + k + 1;
                    let name = to_string(&t[i + 2..end - 1]);
                    (retrieve(&name, &t[i..end], vars, ctx)?, end)
                }
                Some('(') => {
                    let mut level = 0i32;
                    let mut j = i + 2;
                    while j < t.len() && !(t[j].c == ')' && level == 0) {
                        match t[j].c {
                            '(' => level += 1,
                            ')' => level -= 1,
                            _ => {}
                        }
                        j += 1;
                    }
                    if j >= t.len() {
                        return Err(Diagnostic::error_at(
                            span_of(&t[i..]).unwrap_or_default(),
                            "Invalid immediate variable",
                        ));
                    }
                    let end = j + 1;
                    let reference = &t[i..end];
                    (
                        immediate(&to_string(&t[i + 2..j]), reference, vars, ctx)?,
                        end,
                    )
                }
                _ => {
                    let end = (i + 2).min(t.len());
                    let name = next.map(String::from).unwrap_or_default();
                    (retrieve(&name, &t[i..end], vars, ctx)?, end)
                }
            };
            let o = span_of(&t[i..end]).map_or(t[i].o, |s| Origin {
                file: s.file,
                line: s.line,
                col: s.col,
                len: s.len,
            });
            out.extend(value.chars().map(|c| Ch { c, o }));
            i = end;
            on_step(&format!("{}{}", to_string(&out), to_string(&t[i..])));
            continue;
        }
        let extra = q.step(t, i);
        for k in 0..=extra {
            if let Some(c) = t.get(i + k) {
                out.push(*c);
            }
        }
        i += extra + 1;
    }
    Ok(out)
}

fn retrieve(
    name: &str,
    reference: &[Ch],
    vars: &mut Variables,
    ctx: &mut dyn EvalContext,
) -> Result<String, Diagnostic> {
    let span = span_of(reference).unwrap_or_default();
    match vars.retrieve(name, ctx) {
        Ok(Some(v)) => Ok(v),
        Ok(None) => {
            let mut d =
                Diagnostic::error_at(span, format!("Substitution for illegal variable {name}"));
            if let Some(Style::Format { var, .. }) = vars.style(name) {
                let why = if vars.exists(var) {
                    "is not an equal-style variable"
                } else {
                    "is not defined"
                };
                d = d.with_help(format!(
                    "format variable {name} formats `{var}`, which {why}"
                ));
            } else if let Some(st) = vars.style(name) {
                d = d.with_help(format!(
                    "variable {name} has no single value to substitute (it is {}-style)",
                    st.name()
                ));
            } else if let Some(s) = (name.len() >= 3)
                .then(|| suggest(name, vars.names().filter(|n| *n != name)))
                .flatten()
            {
                d = d.with_help(format!("did you mean `{s}`?"));
            }
            Err(d)
        }
        Err(e) => Err(Diagnostic::error_at(span, e.to_string())),
    }
}

fn immediate(
    inner: &str,
    reference: &[Ch],
    vars: &mut Variables,
    ctx: &mut dyn EvalContext,
) -> Result<String, Diagnostic> {
    let span = span_of(reference).unwrap_or_default();
    let (formula, fmt) = match inner.rfind(':') {
        Some(k) if inner[k + 1..].starts_with('%') => (&inner[..k], &inner[k + 1..]),
        _ => (inner, "%.20g"),
    };
    if !expr::valid_float_format(fmt) {
        return Err(Diagnostic::error_at(
            span,
            "Incorrect conversion in format string",
        ));
    }
    let x = vars
        .evaluate_immediate(formula, ctx)
        .map_err(|e| Diagnostic::error_at(span, e.to_string()))?;
    let mut s = format_float(fmt, x).map_err(|e| Diagnostic::error_at(span, e.to_string()))?;
    // LAMMPS formats into a 256-byte buffer.
    if s.len() > 255 {
        let mut k = 255;
        while !s.is_char_boundary(k) {
            k -= 1;
        }
        s.truncate(k);
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::command::NoSimulation;

    #[test]
    fn substitute_str_follows_lammps_rules() {
        let mut vars = Variables::default();
        vars.define(&["a", "equal", "1/3"]).unwrap();
        vars.define(&["x", "index", "X"]).unwrap();
        let mut ctx = NoSimulation;
        let mut sub = |s: &str| substitute_str(s, &mut vars, &mut ctx);
        // `v_a` goes through a's `%.15g` text, as in LAMMPS (lmp prints the same digits).
        assert_eq!(
            sub("${a} $(v_a) $(1/3) $(v_a:%.2f)").unwrap(),
            "0.333333333333333 0.33333333333333298176 0.33333333333333331483 0.33"
        );
        // One character after `$`; nothing inside quotes; no rescan of substituted text.
        assert_eq!(sub("$xy '$x' \"${x}\"").unwrap(), "Xy '$x' \"${x}\"");
        assert_eq!(sub("$(2*(1+2))").unwrap(), "6");
        assert_eq!(
            sub("${nope}").unwrap_err(),
            "Substitution for illegal variable nope"
        );
        assert_eq!(sub("${a").unwrap_err(), "Invalid variable name");
        assert_eq!(sub("$(1+2").unwrap_err(), "Invalid immediate variable");
        assert_eq!(
            sub("$(1:%d)").unwrap_err(),
            "Incorrect conversion in format string"
        );
        assert_eq!(sub("$").unwrap_err(), "Substitution for illegal variable ");
        vars.define(&["at", "atom", "x"]).unwrap();
        let t = text_at(
            "${at}",
            Origin {
                file: 0,
                line: 1,
                col: 1,
                len: 1,
            },
        );
        let d = substitute(&t, &mut vars, &mut ctx, &mut |_| {}).unwrap_err();
        assert_eq!(
            d.help.as_deref(),
            Some("variable at has no single value to substitute (it is atom-style)")
        );
    }
}
