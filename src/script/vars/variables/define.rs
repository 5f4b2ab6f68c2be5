//! The `variable` command: the style a definition makes, and LAMMPS 2021's rules for
//! redefinition (see the module documentation).

use super::{is_id, Style, Var, Variables};
use crate::script::vars::expr;
use crate::script::vars::variables::{inumeric, numeric};
use crate::script::vars::EvalError;

/// Styles LAMMPS has that lmp-rs does not.
const UNSUPPORTED_STYLES: &[&str] = &[
    "world", "universe", "uloop", "file", "atomfile", "vector", "python",
];

/// The values of a file-style variable file, as LAMMPS reads them.
fn file_values(text: &str) -> std::collections::VecDeque<String> {
    text.lines()
        .filter_map(|l| {
            let l = l.split('#').next().unwrap_or("");
            l.split([' ', '\t', '\r', '\x0c'])
                .find(|w| !w.is_empty())
                .map(str::to_string)
        })
        .collect()
}

/// How many values a universe/uloop variable has (0 for other styles).
fn universe_count(s: &Style) -> i64 {
    match s {
        Style::Universe { values, .. } => values.len() as i64,
        Style::Uloop { count, .. } => *count,
        _ => 0,
    }
}

/// `loop N [pad]` or `loop N1 N2 [pad]`.
fn loop_style(args: &[&str]) -> Result<Style, EvalError> {
    let padded = args.last() == Some(&"pad");
    let nums = if padded {
        &args[2..args.len() - 1]
    } else {
        &args[2..]
    };
    let (first, last) = match nums {
        [n] => {
            let n = inumeric(n)?;
            if n <= 0 {
                return illegal();
            }
            (1, n)
        }
        [a, b] => {
            let (a, b) = (inumeric(a)?, inumeric(b)?);
            if a > b || b < 0 {
                return illegal();
            }
            (a, b)
        }
        _ => return illegal(),
    };
    let pad = if padded { last.to_string().len() } else { 0 };
    Ok(Style::Loop {
        first,
        last,
        current: first,
        pad,
    })
}

/// `file NAME`: its values, the first one current.
fn file_style(path: &str) -> Result<Style, EvalError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        let why = e.to_string();
        let why = why.split(" (os error").next().unwrap_or("").to_string();
        format!("Cannot open file variable file {path}: {why}")
    })?;
    let mut rest = file_values(&text);
    let Some(current) = rest.pop_front() else {
        return Err("File variable could not read value".into());
    };
    Ok(Style::File { current, rest })
}

/// LAMMPS's answer to a malformed `variable` command.
fn illegal<T>() -> Result<T, EvalError> {
    Err("Illegal variable command".into())
}

impl Variables {
    /// The style a `variable` command (at least two words) defines; `None` when nothing
    /// is added (`delete`, or a redefinition LAMMPS ignores).
    fn new_style(&mut self, args: &[&str]) -> Result<Option<Style>, EvalError> {
        let (name, style) = (args[0], args[1]);
        let existing = self.find(name);
        match style {
            "delete" => {
                if args.len() != 2 {
                    return illegal();
                }
                if let Some(i) = existing {
                    self.vars.remove(i);
                }
                Ok(None)
            }
            "index" => {
                if args.len() < 3 {
                    return illegal();
                }
                if existing.is_some() {
                    return Ok(None);
                }
                Ok(Some(Style::Index {
                    values: args[2..].iter().map(|s| s.to_string()).collect(),
                    which: 0,
                }))
            }
            "loop" => {
                if existing.is_some() {
                    return Ok(None);
                }
                loop_style(args).map(Some)
            }
            "string" | "getenv" | "equal" | "atom" | "internal" => {
                self.replacing_style(args, existing)
            }
            "format" => {
                if args.len() != 4 {
                    return illegal();
                }
                if existing.is_some() {
                    return Ok(None);
                }
                if !expr::valid_float_format(args[3]) {
                    return Err("Incorrect conversion in format string".into());
                }
                Ok(Some(Style::Format {
                    var: args[2].to_string(),
                    fmt: args[3].to_string(),
                }))
            }
            "world" => {
                if args.len() < 3 {
                    return illegal();
                }
                if existing.is_some() {
                    return Ok(None);
                }
                // lmp-rs runs one partition.
                if args.len() != 3 {
                    return Err("World variable count doesn't match # of partitions".into());
                }
                Ok(Some(Style::World(args[2].to_string())))
            }
            "universe" | "uloop" => self.universe_style(args, existing.is_some()),
            "file" => {
                if args.len() != 3 {
                    return illegal();
                }
                if existing.is_some() {
                    return Ok(None);
                }
                file_style(args[2]).map(Some)
            }
            s if UNSUPPORTED_STYLES.contains(&s) => {
                if existing.is_some()
                    && matches!(s, "world" | "universe" | "uloop" | "file" | "atomfile")
                {
                    return Ok(None);
                }
                Err(format!("Variable style '{s}' is not supported by lmp-rs").into())
            }
            _ => illegal(),
        }
    }

    /// `string`, `getenv`, `equal`, `atom`, `internal`: a redefinition of the same style
    /// replaces the value in place (except `internal`, see the module documentation).
    fn replacing_style(
        &mut self,
        args: &[&str],
        existing: Option<usize>,
    ) -> Result<Option<Style>, EvalError> {
        if args.len() != 3 {
            return illegal();
        }
        let text = args[2].to_string();
        let st = match args[1] {
            "string" => Style::Str(text),
            "getenv" => Style::Getenv(text),
            "equal" => Style::Equal(text),
            "atom" => Style::Atom(text),
            _ => Style::Internal(numeric(&text)?),
        };
        if let Some(i) = existing {
            if self.vars[i].style.name() != st.name() {
                return Err("Cannot redefine variable as a different style".into());
            }
            if !matches!(st, Style::Internal(_)) {
                self.vars[i].style = st;
            }
            return Ok(None);
        }
        Ok(Some(st))
    }

    /// `universe V1 V2 ...` and `uloop N [pad]` with one partition; all of them must
    /// have the same number of values, and a definition restarts the shared counter.
    fn universe_style(&mut self, args: &[&str], exists: bool) -> Result<Option<Style>, EvalError> {
        let st = if args[1] == "universe" {
            if args.len() < 3 {
                return illegal();
            }
            if exists {
                return Ok(None);
            }
            Style::Universe {
                values: args[2..].iter().map(|s| s.to_string()).collect(),
                which: 0,
            }
        } else {
            if args.len() < 3 || args.len() > 4 || (args.len() == 4 && args[3] != "pad") {
                return illegal();
            }
            if exists {
                return Ok(None);
            }
            let count = inumeric(args[2])?;
            let pad = if args.len() == 4 {
                count.to_string().len()
            } else {
                0
            };
            Style::Uloop {
                count,
                which: 0,
                pad,
            }
        };
        let n = universe_count(&st);
        if n < 1 {
            return Err("Universe/uloop variable count < # of partitions".into());
        }
        self.universe_next = 1;
        let mismatch = self.vars.iter().any(|v| {
            let m = universe_count(&v.style);
            m > 0 && m != n
        });
        if mismatch {
            return Err("All universe/uloop variables must have same # of values".into());
        }
        Ok(Some(st))
    }

    /// The `variable` command. `args` are the words after `variable`, with a string-style
    /// value already substituted by the caller. Errors use LAMMPS's wording.
    pub fn define(&mut self, args: &[&str]) -> Result<(), EvalError> {
        if args.len() < 2 {
            return Err("Illegal variable command".into());
        }
        let name = args[0];
        let Some(new_style) = self.new_style(args)? else {
            return Ok(());
        };
        if !is_id(name) {
            return Err(format!(
                "Variable name '{name}' must have only alphanumeric characters or underscores"
            )
            .into());
        }
        self.vars.push(Var {
            name: name.to_string(),
            style: new_style,
            busy: false,
            origin: None,
        });
        Ok(())
    }

    /// A command-line `-var NAME v1 v2 ...`: an index-style variable, so that a later
    /// `variable NAME index ...` in the script keeps it.
    pub fn set_cli(&mut self, name: &str, values: &[String]) -> Result<(), EvalError> {
        let mut args = vec![name, "index"];
        args.extend(values.iter().map(|s| s.as_str()));
        self.define(&args)
    }
}
