//! The LAMMPS input interpreter: reads logical lines, substitutes variables, runs the
//! commands LAMMPS's Input class runs itself (`variable`, `next`, `print`, `if`,
//! `label`, `jump`, `include`, `log`, `echo`, `quit`, `clear`, `shell`) and hands every
//! other command, fully substituted, to an [`Executor`].
//!
//! LAMMPS 2021 behaviour reproduced here (each checked against Debian's `lmp` by the
//! decks in `lammps_decks/frontend/`):
//! * Input lines are echoed (per `echo`, default: log only) before substitution, and each
//!   substitution step is echoed again, except while scanning for a label.
//! * `print`, `if` tests and string-style values are substituted a second time when the
//!   command runs, so `$` inside their quotes is substituted then.
//! * `next` on an exhausted variable deletes it and makes the next `jump` (wherever it
//!   is) do nothing; a `jump` inside `if` skips the rest of that `if`'s commands while
//!   the label is searched; `jump SELF` without a label re-reads the file from the top.
//! * `include` and `jump FILE` paths are relative to the working directory; nesting is
//!   limited to 16 files (an include cycle stops there, with the cycle named).
//! * Non-ASCII look-alikes (non-breaking space, typographic quotes, minus sign, BOM) are
//!   replaced by ASCII with one warning.
//!
//! ```
//! use lmp_rs::command::{Env, NoSimulation};
//! use lmp_rs::output::Output;
//! use lmp_rs::script::{InterpOptions, Interpreter};
//! use lmp_rs::variables::Variables;
//!
//! let (out, screen) = Output::capture();
//! let env = Env { vars: Variables::default(), out };
//! let mut interp = Interpreter::new(env, InterpOptions::default());
//! interp.run_str("in.demo", "variable a equal 2^3^2\nprint \"a = ${a}\"\n", &mut NoSimulation)
//!     .unwrap();
//! assert_eq!(String::from_utf8(screen.lock().unwrap().clone()).unwrap(), "a = 64\n");
//! ```

pub mod subst;
pub mod syntax;

use crate::command::{Command, Env, EvalContext, Executor, Flow, Word};
use crate::diag::{suggest, Diagnostic, FileId, SourceMap, Span};
use crate::expr;
use crate::variables::{self, ALL_STYLES};
use std::io::Write as _;
use syntax::{
    ascii_substitute, read_logical, split_words, strip_comment, to_string, Ch, Lines, RawWord, Text,
};

/// Commands the interpreter runs itself.
pub const INTERPRETER_COMMANDS: &[&str] = &[
    "clear",
    "echo",
    "if",
    "include",
    "jump",
    "label",
    "log",
    "next",
    "partition",
    "print",
    "python",
    "quit",
    "shell",
    "variable",
];

/// Nested input files LAMMPS allows (the main input counts as one).
const MAX_FILES: usize = 16;

/// How the interpreter behaves.
#[derive(Clone, Debug)]
pub struct InterpOptions {
    /// Record a failing command as a diagnostic and continue with the next line.
    pub check: bool,
    /// Run `shell` commands (refused otherwise).
    pub allow_shell: bool,
    /// Echo input lines to the screen / log (LAMMPS default: log only).
    pub echo_screen: bool,
    pub echo_log: bool,
    /// `jump`s allowed in a row with no `next` and no executor command in between,
    /// before the loop is stopped as infinite.
    pub max_idle_jumps: u64,
    /// Stop after this many logical lines (a budget for untrusted input; LAMMPS has none).
    pub max_lines: u64,
}

impl Default for InterpOptions {
    fn default() -> Self {
        InterpOptions {
            check: false,
            allow_shell: false,
            echo_screen: false,
            echo_log: true,
            max_idle_jumps: 1_000_000,
            max_lines: u64::MAX,
        }
    }
}

/// One open input (a file, or a string given to [`Interpreter::run_str`]).
struct Frame {
    path: String,
    src: Lines,
    pos: usize,
}

/// The interpreter of one LAMMPS session.
pub struct Interpreter {
    env: Env,
    opts: InterpOptions,
    sources: SourceMap,
    frames: Vec<Frame>,
    /// `jump ... label`: skipping lines until `label NAME`.
    label: Option<(String, Span)>,
    /// A `next` exhausted its variable: the next `jump` is skipped.
    jump_skip: bool,
    echo_screen: bool,
    echo_log: bool,
    diagnostics: Vec<Diagnostic>,
    idle_jumps: u64,
    exit_status: Option<i32>,
    /// The non-ASCII warning was printed (LAMMPS prints it once).
    utf8_warned: bool,
    /// Logical lines processed so far (for `max_lines`).
    lines_run: u64,
    /// Nesting of `if` commands run from `if` commands.
    if_depth: usize,
    /// Variables whose definition failed (check mode does not report their later use).
    failed_vars: Vec<String>,
}

/// Nested `if` commands allowed (a string variable can make `if` run itself).
const MAX_IF_DEPTH: usize = 64;

/// The span of a whole first physical line, for commands that have no better place.
fn line_span(t: &[Ch]) -> Span {
    let Some(first) = t.first() else {
        return Span::default();
    };
    let n = t
        .iter()
        .take_while(|c| c.o.line == first.o.line && c.o.file == first.o.file)
        .count();
    Span {
        file: first.o.file,
        line: first.o.line,
        col: first.o.col,
        len: n.max(1) as u32,
    }
}

fn io_reason(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(k) => s[..k].to_string(),
        None => s,
    }
}

/// "Did you mean" for an unknown thermo keyword or function in a formula.
fn formula_hint(d: Diagnostic) -> Diagnostic {
    if d.help.is_some() {
        return d;
    }
    let quoted = |m: &str| {
        m.split('\'')
            .nth(1)
            .map(|w| w.trim_end_matches("()").to_string())
    };
    let msg = d.message.clone();
    let (word, pool): (Option<String>, Vec<&str>) = if msg.contains("Invalid thermo keyword") {
        let mut pool: Vec<&str> = expr::THERMO_KEYWORDS.to_vec();
        pool.extend(["PI", "version", "yes", "no", "on", "off", "true", "false"]);
        (quoted(&msg), pool)
    } else if msg.contains("Invalid math/group/special function") {
        let mut pool: Vec<&str> = expr::MATH_FUNCTIONS.to_vec();
        pool.extend(expr::GROUP_FUNCTIONS);
        pool.extend(expr::SPECIAL_FUNCTIONS);
        (quoted(&msg), pool)
    } else {
        (None, Vec::new())
    };
    // Only names with the same first letter: short names are otherwise all "near".
    let first = word.as_deref().and_then(|w| w.chars().next());
    let pool = pool.into_iter().filter(|p| p.chars().next() == first);
    match word.as_deref().and_then(|w| suggest(w, pool)) {
        Some(s) => d.with_help(format!("did you mean `{s}`?")),
        None => d,
    }
}

impl Interpreter {
    pub fn new(env: Env, opts: InterpOptions) -> Self {
        Interpreter {
            echo_screen: opts.echo_screen,
            echo_log: opts.echo_log,
            env,
            opts,
            sources: SourceMap::default(),
            frames: Vec::new(),
            label: None,
            jump_skip: false,
            diagnostics: Vec::new(),
            idle_jumps: 0,
            exit_status: None,
            utf8_warned: false,
            lines_run: 0,
            if_depth: 0,
            failed_vars: Vec::new(),
        }
    }

    /// `-var NAME v1 v2 ...` from the command line: an index-style variable set before
    /// the script runs (a later `variable NAME index ...` keeps it).
    pub fn set_cli_variable(&mut self, name: &str, values: Vec<String>) -> Result<(), Diagnostic> {
        if values.is_empty() {
            return Err(Diagnostic::error(
                "Invalid command-line argument: -var needs a value",
            ));
        }
        self.env
            .vars
            .set_cli(name, &values)
            .map_err(Diagnostic::error)
    }

    /// All source text read so far (to render diagnostics).
    pub fn sources(&self) -> &SourceMap {
        &self.sources
    }

    pub fn env(&self) -> &Env {
        &self.env
    }

    pub fn env_mut(&mut self) -> &mut Env {
        &mut self.env
    }

    /// Every error recorded (in check mode, all failing commands; otherwise the one that
    /// stopped the run).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }

    /// The status given to `quit`, once it ran.
    pub fn exit_status(&self) -> Option<i32> {
        self.exit_status
    }

    /// Run the input file at `path` (relative to the working directory, as LAMMPS).
    /// At the top level, [`Executor::finish`] is called when the input ends.
    pub fn run_file(&mut self, path: &str, exec: &mut dyn Executor) -> Result<Flow, Diagnostic> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            Diagnostic::error(format!(
                "Cannot open input script {path}: {}",
                io_reason(&e)
            ))
        })?;
        self.run_str(path, &text, exec)
    }

    /// Run `text` as an input named `name`.
    pub fn run_str(
        &mut self,
        name: &str,
        text: &str,
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        let top = self.frames.is_empty();
        let file = self.sources.add(name, text);
        self.frames.push(Frame {
            path: name.to_string(),
            src: Lines::new(file, text),
            pos: 0,
        });
        let r = self.run_frame(exec);
        self.frames.pop();
        if top {
            exec.finish(&mut self.env);
            self.env.out.flush();
        }
        if let Err(d) = &r {
            if !self.diagnostics.contains(d) {
                self.diagnostics.push(d.clone());
            }
        }
        r
    }

    /// Run one command line given as text (LAMMPS's `Input::one`, as `run every` and
    /// `fix print`-like callers need): echoed, substituted and executed. `name` labels it
    /// in diagnostics.
    pub fn run_line(
        &mut self,
        name: &str,
        line: &str,
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        let file = self.sources.add(name, line);
        let text: Text = line
            .chars()
            .take_while(|&c| c != '\n')
            .enumerate()
            .map(|(k, c)| Ch {
                c,
                o: syntax::Origin {
                    file,
                    line: 1,
                    col: k as u32 + 1,
                    len: 1,
                },
            })
            .collect();
        self.one(text, exec)
    }

    fn echo(&mut self, s: &str) {
        if self.echo_screen {
            self.env.out.screen_line(s);
        }
        if self.echo_log {
            self.env.out.log_line(s);
        }
    }

    /// Process the top frame until its end (or `quit`).
    fn run_frame(&mut self, exec: &mut dyn Executor) -> Result<Flow, Diagnostic> {
        loop {
            let Some(frame) = self.frames.last_mut() else {
                return Ok(Flow::Continue);
            };
            let Some(line) = read_logical(&frame.src, &mut frame.pos) else {
                if let Some((label, span)) = self.label.take() {
                    return Err(
                        Diagnostic::error_at(span, "Label wasn't found in input script")
                            .with_help(format!("no `label {label}` after this jump in the file")),
                    );
                }
                return Ok(Flow::Continue);
            };
            if self.label.is_none() {
                self.echo(&to_string(&line));
            }
            exec.line_start();
            match self.process_line(line, exec) {
                Ok(Flow::Continue) => {}
                Ok(Flow::Stop) => return Ok(Flow::Stop),
                Err(d) => {
                    let fatal = d.message.starts_with("Infinite loop")
                        || d.message.starts_with("Input stopped after");
                    if self.opts.check && !fatal {
                        self.record(d);
                    } else {
                        return Err(d);
                    }
                }
            }
        }
    }

    /// Check mode: keep a diagnostic unless it repeats one already kept (a loop runs the
    /// same line again) or follows from a variable whose definition already failed.
    fn record(&mut self, d: Diagnostic) {
        let cascade = d
            .message
            .strip_prefix("Substitution for illegal variable ")
            .is_some_and(|n| self.failed_vars.iter().any(|f| f == n));
        if !cascade && !self.diagnostics.contains(&d) {
            self.diagnostics.push(d);
        }
    }

    /// LAMMPS's `one()`: echo, parse and run a single command line (used by `if`).
    fn one(&mut self, line: Text, exec: &mut dyn Executor) -> Result<Flow, Diagnostic> {
        if self.label.is_none() {
            self.echo(&to_string(&line));
        }
        self.process_line(line, exec)
    }

    fn process_line(
        &mut self,
        mut line: Text,
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        let lspan = line_span(&line);
        self.lines_run += 1;
        if self.lines_run > self.opts.max_lines {
            return Err(Diagnostic::error_at(
                lspan,
                format!(
                    "Input stopped after {} lines (line budget)",
                    self.opts.max_lines
                ),
            ));
        }
        let raw = line.clone();
        strip_comment(&mut line);
        if ascii_substitute(&mut line) && !self.utf8_warned {
            self.utf8_warned = true;
            // Worded (and located) exactly as lmp prints it.
            self.env.out.message(
                "WARNING: Detected non-ASCII characters in input. Will try to continue by \
                 replacing with ASCII equivalents where known. (src/input.cpp:431)",
            );
        }
        let source_text = to_string(&line);
        if self.label.is_none() {
            line = self.substitute(&line, true, exec)?;
        }
        let words = split_words(&line, lspan).map_err(|d| self.expanded(d, &line, &source_text))?;
        let Some((name, args)) = words.split_first() else {
            return Ok(Flow::Continue);
        };
        let name_text = name.text();
        if let Some((label, _)) = &self.label {
            if name_text == "label" {
                if args.len() != 1 {
                    return Err(Diagnostic::error_at(lspan, "Illegal label command"));
                }
                if args[0].text() == *label {
                    self.label = None;
                }
            }
            return Ok(Flow::Continue);
        }
        let text = to_string(&line).trim().to_string();
        self.execute(name, args, lspan, &text, &raw, exec)
            .map_err(|d| self.expanded(d, &line, &source_text))
    }

    /// Attach the substituted line to a diagnostic when substitution changed it.
    fn expanded(&self, mut d: Diagnostic, line: &[Ch], source: &str) -> Diagnostic {
        let now = to_string(line);
        if d.expanded.is_none() && now.trim() != source.trim() {
            d.expanded = Some(now.trim().to_string());
        }
        d
    }

    /// `$x`, `${name}`, `$(formula)` and `$(formula:%fmt)` outside quotes; with `echo`,
    /// every step is echoed as LAMMPS does.
    fn substitute(
        &mut self,
        t: &[Ch],
        echo: bool,
        exec: &mut dyn Executor,
    ) -> Result<Text, Diagnostic> {
        let (echo_screen, echo_log) = (self.echo_screen && echo, self.echo_log && echo);
        let Env { vars, out } = &mut self.env;
        let ctx: &mut dyn EvalContext = exec;
        let mut on_step = |line: &str| {
            if echo_screen {
                out.screen_line(line);
            }
            if echo_log {
                out.log_line(line);
            }
        };
        subst::substitute(t, vars, ctx, &mut on_step).map_err(|d| self.with_definition(d))
    }

    /// For an error inside a variable's formula, say where that variable was defined, or
    /// suggest the name that was probably meant.
    fn with_definition(&self, d: Diagnostic) -> Diagnostic {
        let mut d = formula_hint(d);
        let unknown = d
            .message
            .strip_prefix("Invalid variable reference v_")
            .and_then(|r| r.split(' ').next())
            .map(str::to_string);
        // Names shorter than 3 characters are all "near" each other: no hint.
        if let (Some(u), None) = (unknown.filter(|u| u.len() >= 3), &d.help) {
            if let Some(s) = suggest(&u, self.env.vars.names()) {
                d = d.with_help(format!("did you mean `v_{s}`?"));
            }
        }
        let Some(rest) = d.message.strip_prefix("Variable ") else {
            return d;
        };
        let name = rest.split(':').next().unwrap_or("").to_string();
        match self.env.vars.origin(&name) {
            Some(sp) if d.help.is_none() => {
                let line = self
                    .sources
                    .line_text(sp.file, sp.line)
                    .unwrap_or("")
                    .trim();
                let at = format!("{}:{}", self.sources.path(sp.file), sp.line);
                d.with_help(format!("variable {name} is defined at {at}: {line}"))
            }
            _ => d,
        }
    }

    fn execute(
        &mut self,
        name: &RawWord,
        args: &[RawWord],
        lspan: Span,
        text: &str,
        raw: &[Ch],
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        let cmd = name.text();
        let nspan = name.span(lspan);
        let illegal = |what: &str| Diagnostic::error_at(nspan, format!("Illegal {what} command"));
        let a: Vec<String> = args.iter().map(RawWord::text).collect();
        let aspan = |k: usize| args.get(k).map_or(nspan, |w| w.span(lspan));
        // `print` is shown to the executor after its text is substituted (in `print`).
        if INTERPRETER_COMMANDS.contains(&cmd.as_str()) && cmd != "print" {
            // Let the executor see the interpreter's own commands too (the emitter
            // records `variable` and `print`).
            let command = Command {
                name: name.to_word(lspan),
                args: args.iter().map(|w| w.to_word(lspan)).collect::<Vec<Word>>(),
                span: lspan,
                text: text.to_string(),
            };
            exec.observe(&command)?;
        }
        match cmd.as_str() {
            "clear" => {
                if !args.is_empty() {
                    return Err(illegal("clear"));
                }
                self.idle_jumps = 0;
                exec.clear();
                Ok(Flow::Continue)
            }
            "echo" => {
                if a.len() != 1 {
                    return Err(illegal("echo"));
                }
                let (s, l) = match a[0].as_str() {
                    "none" => (false, false),
                    "screen" => (true, false),
                    "log" => (false, true),
                    "both" => (true, true),
                    other => {
                        let mut d = Diagnostic::error_at(aspan(0), "Illegal echo command");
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
            "if" => self.if_command(args, nspan, exec),
            "include" => {
                if a.len() != 1 {
                    return Err(illegal("include"));
                }
                self.include(&a[0], aspan(0), exec)
            }
            "jump" => self.jump(&a, nspan, aspan(0)),
            "label" => {
                if a.len() != 1 {
                    return Err(illegal("label"));
                }
                Ok(Flow::Continue)
            }
            "log" => {
                if a.is_empty() || a.len() > 2 {
                    return Err(illegal("log"));
                }
                let append = match a.get(1).map(String::as_str) {
                    None => false,
                    Some("append") => true,
                    Some(_) => return Err(Diagnostic::error_at(aspan(1), "Illegal log command")),
                };
                let path = if a[0] == "none" {
                    None
                } else {
                    Some(a[0].as_str())
                };
                self.env.out.set_log(path, append).map_err(|e| {
                    Diagnostic::error_at(
                        aspan(0),
                        format!("Cannot open logfile {}: {}", a[0], io_reason(&e)),
                    )
                })?;
                Ok(Flow::Continue)
            }
            "next" => {
                let names: Vec<&str> = a.iter().map(String::as_str).collect();
                let outcome = self.env.vars.next(&names).map_err(|e| {
                    let k = a
                        .iter()
                        .position(|n| e.contains(&format!("'{n}'")))
                        .unwrap_or(0);
                    Diagnostic::error_at(if a.is_empty() { nspan } else { aspan(k) }, e)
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
            "print" => self.print(args, nspan, lspan, exec),
            "quit" => {
                let status = match a.as_slice() {
                    [] => 0,
                    [s] => variables::inumeric(s).map_err(|e| Diagnostic::error_at(aspan(0), e))?,
                    _ => return Err(illegal("quit")),
                };
                self.exit_status = Some(i32::try_from(status).unwrap_or(i32::MAX));
                Ok(Flow::Stop)
            }
            "shell" => self.shell(&a, nspan),
            "variable" => self.variable(args, nspan, lspan, exec),
            "partition" => self.partition(&a, args, nspan, lspan, raw, exec),
            "python" => Err(Diagnostic::error_at(
                nspan,
                format!("The {cmd} command is not supported by lmp-rs"),
            )),
            _ => {
                self.idle_jumps = 0;
                let command = Command {
                    name: name.to_word(lspan),
                    args: args.iter().map(|w| w.to_word(lspan)).collect::<Vec<Word>>(),
                    span: lspan,
                    text: text.to_string(),
                };
                exec.execute(&command, &mut self.env).map_err(|d| {
                    if d.help.is_none() && d.message.starts_with("Unknown command") {
                        // Interpreter commands and every command the registry knows.
                        let known = INTERPRETER_COMMANDS.iter().copied().chain(
                            crate::registry::entries()
                                .into_iter()
                                .filter(|e| e.kind == crate::registry::Kind::Command)
                                .map(|e| e.name),
                        );
                        if let Some(s) = suggest(&cmd, known) {
                            return d.with_help(format!("did you mean `{s}`?"));
                        }
                    }
                    d
                })
            }
        }
    }

    /// `partition yes|no N command...` with the single partition lmp-rs runs (number 1).
    fn partition(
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
            .map_err(|e| Diagnostic::error_at(args[1].span(lspan), e))?;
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

    fn if_command(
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
                .map_err(|e| Diagnostic::error_at(w.span(nspan), e))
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

    fn open_lines(&mut self, path: &str, span: Span) -> Result<Lines, Diagnostic> {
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

    fn include(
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

    fn jump(&mut self, a: &[String], nspan: Span, fspan: Span) -> Result<Flow, Diagnostic> {
        if a.is_empty() || a.len() > 2 {
            return Err(Diagnostic::error_at(nspan, "Illegal jump command"));
        }
        if self.jump_skip {
            self.jump_skip = false;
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

    fn print(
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

    fn shell(&mut self, a: &[String], nspan: Span) -> Result<Flow, Diagnostic> {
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

    fn variable(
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

#[cfg(test)]
mod tests;
