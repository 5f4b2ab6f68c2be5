//! Flow control and input files: `partition`, `if`, `include`, `jump`.

use super::*;

impl Interpreter {
    /// `partition yes|no N command...` with the single partition lmp-rs runs (number 1).
    pub(super) fn partition(
        &mut self,
        a: &[String],
        args: &[RawWord],
        nspan: Span,
        lspan: Span,
        raw: &[Ch],
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        let illegal = |sp: Span| Diagnostic::error_at(sp, "Illegal partition command");
        if a.len() < 3 {
            return Err(illegal(nspan));
        }
        let yes = match a[0].as_str() {
            "yes" => true,
            "no" => false,
            _ => return Err(illegal(args[0].span(lspan))),
        };
        let (lo, hi) = variables::bounds(&a[1], 1, 1)
            .map_err(|e| Diagnostic::error_at(args[1].span(lspan), e.to_string()))?;
        if a[2] == "partition" {
            return Err(illegal(args[2].span(lspan)));
        }
        let mine = (lo..=hi).contains(&1);
        if yes != mine {
            return Ok(Flow::Continue);
        }
        // LAMMPS runs the raw line from the first occurrence of the command word.
        let word: Vec<char> = a[2].chars().collect();
        let start = (0..raw.len()).find(|&k| {
            raw[k..]
                .iter()
                .map(|c| c.c)
                .take(word.len())
                .eq(word.iter().copied())
        });
        let Some(start) = start else {
            return Err(illegal(args[2].span(lspan)));
        };
        self.one(raw[start..].to_vec(), exec)
    }

    pub(super) fn if_command(
        &mut self,
        args: &[RawWord],
        nspan: Span,
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        let illegal = || {
            Diagnostic::error_at(nspan, "Illegal if command").with_help(
                "usage: if \"test\" then \"command\" ... [elif \"test\" \"command\" ...] [else \"command\" ...]",
            )
        };
        if args.len() < 3 {
            return Err(illegal());
        }
        let a: Vec<String> = args.iter().map(RawWord::text).collect();
        let test = |me: &mut Self, k: usize, exec: &mut dyn Executor| -> Result<f64, Diagnostic> {
            let w = &args[k];
            let t = me.substitute(&w.chars, false, exec)?;
            expr::evaluate_boolean(&to_string(&t))
                .map_err(|e| Diagnostic::error_at(w.span(nspan), e.to_string()))
        };
        let mut btest = test(self, 0, exec)?;
        if a[1] != "then" {
            let mut d = Diagnostic::error_at(args[1].span(nspan), "Illegal if command");
            if suggest(&a[1], ["then"]).is_some() {
                d = d.with_help("did you mean `then`?");
            }
            return Err(d);
        }
        let is_branch = |s: &str| s == "elif" || s == "else";
        let n = a.len();
        let mut first = 2;
        let mut iarg = first;
        while iarg < n && !is_branch(&a[iarg]) {
            iarg += 1;
        }
        loop {
            let last = iarg; // exclusive
            if btest != 0.0 {
                if last <= first {
                    return Err(illegal());
                }
                for w in &args[first..last] {
                    if w.chars.is_empty() {
                        return Err(Diagnostic::error_at(w.span(nspan), "Illegal if command"));
                    }
                }
                if self.if_depth >= MAX_IF_DEPTH {
                    return Err(Diagnostic::error_at(nspan, "if commands nested too deeply"));
                }
                self.if_depth += 1;
                let mut flow = Ok(Flow::Continue);
                for w in &args[first..last] {
                    flow = self.one(w.chars.clone(), exec);
                    if flow != Ok(Flow::Continue) {
                        break;
                    }
                }
                self.if_depth -= 1;
                return flow;
            }
            if iarg >= n {
                return Ok(Flow::Continue);
            }
            if iarg + 2 > n {
                return Err(illegal());
            }
            if a[iarg] == "elif" {
                btest = test(self, iarg + 1, exec)?;
                first = iarg + 2;
            } else {
                btest = 1.0;
                first = iarg + 1;
            }
            iarg = first;
            while iarg < n && !is_branch(&a[iarg]) {
                iarg += 1;
            }
        }
    }

    pub(super) fn open_lines(&mut self, path: &str, span: Span) -> Result<Lines, Diagnostic> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            Diagnostic::error_at(
                span,
                format!("Cannot open input script {path}: {}", io_reason(&e)),
            )
        })?;
        // A file read again (a loop over `include`, `jump file`) keeps one copy.
        let known = self
            .sources
            .files
            .iter()
            .position(|f| f.path == path && f.text == text)
            .and_then(|k| FileId::try_from(k).ok());
        let file: FileId = match known {
            Some(k) => k,
            None => self.sources.add(path, text.as_str()),
        };
        Ok(Lines::new(file, &text))
    }

    pub(super) fn include(
        &mut self,
        path: &str,
        span: Span,
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        if self.frames.len() >= MAX_FILES {
            let chain: Vec<&str> = self.frames.iter().map(|f| f.path.as_str()).collect();
            let mut d = Diagnostic::error_at(span, "Too many nested levels of input scripts");
            if let Some(start) = chain.iter().position(|p| *p == path) {
                // The chain repeats; show one turn of it.
                let turn = chain[start + 1..]
                    .iter()
                    .position(|p| *p == path)
                    .map_or(chain.len(), |k| start + 1 + k);
                let mut cycle: Vec<&str> = chain[start..turn].to_vec();
                cycle.push(path);
                d = d.with_help(format!(
                    "include cycle: {} (LAMMPS allows {MAX_FILES} nested input files)",
                    cycle.join(" -> ")
                ));
            }
            return Err(d);
        }
        let src = self.open_lines(path, span)?;
        self.frames.push(Frame {
            path: path.to_string(),
            src,
            pos: 0,
        });
        let r = self.run_frame(exec);
        self.frames.pop();
        r
    }

    /// Check mode: whether a jump is followed (see `jump_marks`).
    fn follow_in_check_mode(&mut self, at: Span) -> bool {
        let now = self.errors_met;
        match self.jump_marks.iter_mut().find(|(s, _)| *s == at) {
            Some((_, seen)) if *seen < now => false,
            Some(_) => true,
            None => {
                self.jump_marks.push((at, now));
                true
            }
        }
    }

    pub(super) fn jump(
        &mut self,
        a: &[String],
        nspan: Span,
        fspan: Span,
    ) -> Result<Flow, Diagnostic> {
        if a.is_empty() || a.len() > 2 {
            return Err(Diagnostic::error_at(nspan, "Illegal jump command"));
        }
        if self.jump_skip {
            self.jump_skip = false;
            return Ok(Flow::Continue);
        }
        if self.opts.check && !self.follow_in_check_mode(nspan) {
            return Ok(Flow::Continue);
        }
        self.idle_jumps += 1;
        if self.idle_jumps > self.opts.max_idle_jumps {
            return Err(Diagnostic::error_at(
                nspan,
                format!(
                    "Infinite loop: this jump ran {} times with no `next` and no other command in between",
                    self.opts.max_idle_jumps
                ),
            )
            .with_help("a loop needs a `next` on its variable (or a condition that leaves it)"));
        }
        if a[0] == "SELF" {
            if let Some(f) = self.frames.last_mut() {
                f.pos = 0;
            }
        } else {
            let src = self.open_lines(&a[0], fspan)?;
            if let Some(f) = self.frames.last_mut() {
                f.path = a[0].clone();
                f.src = src;
                f.pos = 0;
            }
        }
        if let Some(l) = a.get(1) {
            self.label = Some((l.clone(), nspan));
        }
        Ok(Flow::Continue)
    }
}
