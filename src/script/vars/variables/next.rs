//! The `next` command.

use super::{Style, Variables};
use crate::script::vars::EvalError;

/// What `next` did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct NextOutcome {
    pub exhausted: bool,
    pub message: Option<String>,
}

impl Variables {
    /// The `next` command. `exhausted` when a variable ran out (it is then deleted, and
    /// LAMMPS skips the next `jump`); `message` is a line LAMMPS prints (universe styles).
    pub fn next(&mut self, names: &[&str]) -> Result<NextOutcome, EvalError> {
        if names.is_empty() {
            return Err("Illegal next command".into());
        }
        let universal = |s: &str| s == "universe" || s == "uloop";
        let mut first_style = None;
        for n in names {
            let Some(i) = self.find(n) else {
                return Err(format!("Invalid variable '{n}' in next command").into());
            };
            let s = self.vars[i].style.name();
            let f = *first_style.get_or_insert(s);
            if f != s && !(universal(f) && universal(s)) {
                return Err("All variables in next command must have same style".into());
            }
        }
        let Some(style) = first_style else {
            return Err("Illegal next command".into());
        };
        if !matches!(style, "index" | "loop" | "file" | "universe" | "uloop") {
            return Err("Invalid variable style with next command".into());
        }
        let mut out = NextOutcome::default();
        if universal(style) {
            if self
                .vars
                .iter()
                .any(|v| universal(v.style.name()) && !names.contains(&v.name.as_str()))
            {
                return Err("Next command must list all universe and uloop variables".into());
            }
            let index = self.universe_next;
            self.universe_next += 1;
            out.message = Some(format!(
                "Increment via next: value {} on partition 0",
                index + 1
            ));
            for n in names {
                let Some(i) = self.find(n) else { continue };
                let done = match &mut self.vars[i].style {
                    Style::Universe { values, which } => {
                        *which = usize::try_from(index).unwrap_or(usize::MAX);
                        *which >= values.len()
                    }
                    Style::Uloop { count, which, .. } => {
                        *which = index;
                        *which >= *count
                    }
                    _ => false,
                };
                if done {
                    out.exhausted = true;
                    self.vars.remove(i);
                }
            }
            return Ok(out);
        }
        let mut exhausted = false;
        for n in names {
            let Some(i) = self.find(n) else { continue };
            let done = match &mut self.vars[i].style {
                Style::Index { values, which } => {
                    *which += 1;
                    *which >= values.len()
                }
                Style::Loop { last, current, .. } => {
                    *current += 1;
                    *current > *last
                }
                Style::File { current, rest } => match rest.pop_front() {
                    Some(v) => {
                        *current = v;
                        false
                    }
                    None => true,
                },
                _ => false,
            };
            if done {
                exhausted = true;
                self.vars.remove(i);
            }
        }
        out.exhausted = exhausted;
        Ok(out)
    }
}
