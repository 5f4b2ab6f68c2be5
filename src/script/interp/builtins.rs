//! The interpreter's own commands other than flow control: `clear`, `echo`, `log`,
//! `next`, `quit`, `print`, `shell`, `variable`.

use super::*;

impl Interpreter {
    pub(super) fn clear(&mut self, c: &Call, exec: &mut dyn Executor) -> Result<Flow, Diagnostic> {
        if !c.args.is_empty() {
            return Err(c.illegal("clear"));
        }
        self.idle_jumps = 0;
        exec.clear();
        Ok(Flow::Continue)
    }

    pub(super) fn echo_command(&mut self, c: &Call) -> Result<Flow, Diagnostic> {
        if c.a.len() != 1 {
            return Err(c.illegal("echo"));
        }
        let (s, l) = match c.a[0].as_str() {
            "none" => (false, false),
            "screen" => (true, false),
            "log" => (false, true),
            "both" => (true, true),
            other => {
                let mut d = Diagnostic::error_at(c.aspan(0), "Illegal echo command");
                if let Some(s) = suggest(other, ["none", "screen", "log", "both"]) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
                return Err(d);
            }
        };
        self.echo_screen = s;
        self.echo_log = l;
        Ok(Flow::Continue)
    }

    pub(super) fn log(&mut self, c: &Call) -> Result<Flow, Diagnostic> {
        let a = &c.a;
        if a.is_empty() || a.len() > 2 {
            return Err(c.illegal("log"));
        }
        let append = match a.get(1).map(String::as_str) {
            None => false,
            Some("append") => true,
            Some(_) => return Err(Diagnostic::error_at(c.aspan(1), "Illegal log command")),
        };
        let path = if a[0] == "none" {
            None
        } else {
            Some(a[0].as_str())
        };
        self.env.out.set_log(path, append).map_err(|e| {
            Diagnostic::error_at(
                c.aspan(0),
                format!("Cannot open logfile {}: {}", a[0], io_reason(&e)),
            )
        })?;
        Ok(Flow::Continue)
    }

    pub(super) fn next(&mut self, c: &Call) -> Result<Flow, Diagnostic> {
        let a = &c.a;
        let names: Vec<&str> = a.iter().map(String::as_str).collect();
        let outcome = self.env.vars.next(&names).map_err(|e| {
            let e = e.to_string();
            let k = a
                .iter()
                .position(|n| e.contains(&format!("'{n}'")))
                .unwrap_or(0);
            Diagnostic::error_at(if a.is_empty() { c.nspan } else { c.aspan(k) }, e)
        })?;
        self.idle_jumps = 0;
        if let Some(m) = &outcome.message {
            self.env.out.message(m);
        }
        if outcome.exhausted {
            self.jump_skip = true;
        }
        Ok(Flow::Continue)
    }

    pub(super) fn quit(&mut self, c: &Call) -> Result<Flow, Diagnostic> {
        let status = match c.a.as_slice() {
            [] => 0,
            [s] => variables::inumeric(s)
                .map_err(|e| Diagnostic::error_at(c.aspan(0), e.to_string()))?,
            _ => return Err(c.illegal("quit")),
        };
        self.exit_status = Some(i32::try_from(status).unwrap_or(i32::MAX));
        Ok(Flow::Stop)
    }

    pub(super) fn print(
        &mut self,
        args: &[RawWord],
        nspan: Span,
        lspan: Span,
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        let Some(first) = args.first() else {
            return Err(Diagnostic::error_at(nspan, "Illegal print command"));
        };
        let text = to_string(&self.substitute(&first.chars, false, exec)?);
        exec.observe(&Command {
            name: Word {
                text: "print".into(),
                span: nspan,
                quoted: false,
            },
            args: std::iter::once(Word {
                text: text.clone(),
                span: first.span(lspan),
                quoted: true,
            })
            .chain(args[1..].iter().map(|w| w.to_word(lspan)))
            .collect(),
            span: lspan,
            text: text.clone(),
        })?;
        let a: Vec<String> = args.iter().map(RawWord::text).collect();
        let mut file: Option<std::fs::File> = None;
        let mut screen = true;
        let mut universe = false;
        let mut i = 1;
        while i < a.len() {
            let here = args[i].span(lspan);
            let bad = |help: Option<String>| {
                let d = Diagnostic::error_at(here, "Illegal print command");
                match help {
                    Some(h) => d.with_help(h),
                    None => d,
                }
            };
            let keyword = matches!(a[i].as_str(), "file" | "append" | "screen" | "universe");
            if keyword && i + 1 >= a.len() {
                return Err(bad(Some(format!("`{}` needs a value", a[i]))));
            }
            match a[i].as_str() {
                "file" | "append" => {
                    let path = &a[i + 1];
                    let f = if a[i] == "file" {
                        std::fs::File::create(path)
                    } else {
                        std::fs::OpenOptions::new()
                            .create(true)
                            .append(true)
                            .open(path)
                    };
                    file = Some(f.map_err(|e| {
                        Diagnostic::error_at(
                            args[i + 1].span(lspan),
                            format!("Cannot open print file {path}: {}", io_reason(&e)),
                        )
                    })?);
                }
                "screen" | "universe" => {
                    let v = match a[i + 1].as_str() {
                        "yes" => true,
                        "no" => false,
                        _ => {
                            return Err(Diagnostic::error_at(
                                args[i + 1].span(lspan),
                                "Illegal print command",
                            ))
                        }
                    };
                    if a[i] == "screen" {
                        screen = v;
                    } else {
                        universe = v;
                    }
                }
                other => {
                    let help = suggest(other, ["file", "append", "screen", "universe"])
                        .map(|s| format!("did you mean `{s}`?"))
                        .unwrap_or_else(|| {
                            "print takes one text argument: quote text with spaces".into()
                        });
                    return Err(bad(Some(help)));
                }
            }
            i += 2;
        }
        if screen {
            self.env.out.message(&text);
        }
        if let Some(mut f) = file {
            let _ = writeln!(f, "{text}");
        }
        // With one partition the universe screen and log are the world's.
        if universe {
            self.env.out.message(&text);
        }
        Ok(Flow::Continue)
    }

    pub(super) fn shell(&mut self, a: &[String], nspan: Span) -> Result<Flow, Diagnostic> {
        if !self.opts.allow_shell {
            return Err(
                Diagnostic::error_at(nspan, "The shell command is disabled").with_help(
                    "lmp-rs runs shell commands only when allowed (InterpOptions::allow_shell)",
                ),
            );
        }
        if a.is_empty() {
            return Err(Diagnostic::error_at(nspan, "Illegal shell command"));
        }
        let warn = |me: &mut Self, what: &str, e: std::io::Error| {
            me.env.out.message(&format!(
                "WARNING: Shell command '{what}' failed with error '{}'",
                io_reason(&e)
            ));
        };
        match a[0].as_str() {
            "cd" => {
                if a.len() != 2 {
                    return Err(Diagnostic::error_at(nspan, "Illegal shell cd command"));
                }
                if let Err(e) = std::env::set_current_dir(&a[1]) {
                    warn(self, "cd", e);
                }
            }
            "mkdir" | "rm" | "rmdir" => {
                if a.len() < 2 {
                    return Err(Diagnostic::error_at(
                        nspan,
                        format!("Illegal shell {} command", a[0]),
                    ));
                }
                for p in &a[1..] {
                    let r = match a[0].as_str() {
                        "mkdir" => std::fs::create_dir(p),
                        "rm" => std::fs::remove_file(p),
                        _ => std::fs::remove_dir(p),
                    };
                    if let Err(e) = r {
                        warn(self, &a[0], e);
                    }
                }
            }
            "mv" => {
                if a.len() != 3 {
                    return Err(Diagnostic::error_at(nspan, "Illegal shell mv command"));
                }
                if let Err(e) = std::fs::rename(&a[1], &a[2]) {
                    warn(self, "mv", e);
                }
            }
            "putenv" => {
                if a.len() < 2 {
                    return Err(Diagnostic::error_at(nspan, "Illegal shell putenv command"));
                }
                for kv in &a[1..] {
                    let (k, v) = kv.split_once('=').unwrap_or((kv.as_str(), ""));
                    if !k.is_empty() && !k.contains('\0') && !v.contains('\0') {
                        std::env::set_var(k, v);
                    }
                }
            }
            _ => {
                let status = std::process::Command::new("sh")
                    .arg("-c")
                    .arg(a.join(" "))
                    .status();
                if !status.map(|s| s.success()).unwrap_or(false) {
                    self.env
                        .out
                        .message("WARNING: Shell command returned with non-zero status");
                }
            }
        }
        Ok(Flow::Continue)
    }

    pub(super) fn variable(
        &mut self,
        args: &[RawWord],
        nspan: Span,
        lspan: Span,
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        let mut a: Vec<String> = args.iter().map(RawWord::text).collect();
        // A string-style value is substituted once more when it is defined.
        if a.len() == 3 && a[1] == "string" {
            a[2] = to_string(&self.substitute(&args[2].chars, true, exec)?);
        }
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        let existed = refs.first().is_some_and(|n| self.env.vars.exists(n));
        let defined = self.env.vars.define(&refs);
        if let Some(name) = refs.first() {
            if defined.is_err() {
                self.failed_vars.push(name.to_string());
            } else {
                self.failed_vars.retain(|f| f != name);
            }
        }
        // index, loop, format and internal keep an existing definition.
        let replaces = matches!(refs.get(1), Some(&("string" | "equal" | "atom" | "getenv")));
        if defined.is_ok() && a.len() >= 3 && (!existed || replaces) {
            if let Some(w) = args.first() {
                self.env.vars.set_origin(&a[0], w.span(lspan));
            }
        }
        defined.map_err(|e| {
            // The message decides which word the error points at.
            let e = e.to_string();
            let span_at = |k: usize| args.get(k).map_or(nspan, |w| w.span(lspan));
            let mut d;
            if e == "Illegal variable command" && a.len() >= 2 && !ALL_STYLES.contains(&refs[1]) {
                d = Diagnostic::error_at(span_at(1), e);
                if let Some(s) = suggest(refs[1], ALL_STYLES.iter().copied()) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
            } else if e == "Illegal variable command"
                && a.len() > 3
                && matches!(refs[1], "equal" | "atom" | "string" | "getenv" | "internal")
            {
                // The usual cause: a formula with spaces, not quoted.
                d = Diagnostic::error_at(span_at(3), e).with_help(format!(
                    "{} style takes one value; quote it: variable {} {} \"{}\"",
                    refs[1],
                    refs[0],
                    refs[1],
                    refs[2..].join(" ")
                ));
            } else if e.starts_with("Variable name") || e.starts_with("Cannot redefine") {
                d = Diagnostic::error_at(span_at(0), e);
            } else if e.starts_with("Cannot open") {
                d = Diagnostic::error_at(span_at(2), e);
            } else if e.starts_with("Expected") || e.starts_with("Incorrect") {
                d = Diagnostic::error_at(span_at(a.len().saturating_sub(1)), e);
            } else if a.len() >= 2 {
                d = Diagnostic::error_at(span_at(1), e);
            } else {
                d = Diagnostic::error_at(nspan, e);
            }
            d
        })?;
        Ok(Flow::Continue)
    }
}
