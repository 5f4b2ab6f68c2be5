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
//! use lmp_rs::script::command::{Env, NoSimulation};
//! use lmp_rs::io::log_streams::Output;
//! use lmp_rs::script::{InterpOptions, Interpreter};
//! use lmp_rs::script::vars::variables::Variables;
//!
//! let (out, screen) = Output::capture();
//! let env = Env { vars: Variables::default(), out };
//! let mut interp = Interpreter::new(env, InterpOptions::default());
//! interp.run_str("in.demo", "variable a equal 2^3^2\nprint \"a = ${a}\"\n", &mut NoSimulation)
//!     .unwrap();
//! assert_eq!(String::from_utf8(screen.lock().unwrap().clone()).unwrap(), "a = 64\n");
//! ```

use super::command::{Command, Env, Executor, Flow, Word};
use super::subst;
use super::syntax;
use super::vars::context::EvalContext;
use super::vars::expr;
use super::vars::variables::{self, ALL_STYLES};
use crate::diag::{suggest, Diagnostic, FileId, SourceMap, Span};
use std::io::Write as _;
use syntax::{
    ascii_substitute, read_logical, split_words, strip_comment, to_string, Ch, Lines, RawWord, Text,
};

mod builtins;
mod control;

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
    /// Check mode: errors met so far, repeats included.
    errors_met: u64,
    /// Check mode: `errors_met` when each jump (by its span) last ran. A jump that met
    /// new errors since its last run is not followed again: the loop can never end (a
    /// failed `next`), and another pass would only repeat its errors.
    jump_marks: Vec<(Span, u64)>,
}

/// C0 control characters other than the whitespace ones (tab, line feed, vertical tab,
/// form feed, carriage return), and DEL: never meaningful in a deck.
fn is_refused_control(c: char) -> bool {
    (c.is_ascii_control() && !matches!(c, '\t' | '\n' | '\x0b' | '\x0c' | '\r')) || c == '\x7f'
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
            errors_met: 0,
            jump_marks: Vec::new(),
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
            .map_err(Diagnostic::from)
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
        self.errors_met += 1;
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
        if let Some(bad) = line.iter().find(|c| is_refused_control(c.c)) {
            let o = bad.o;
            return Err(Diagnostic::error_at(
                Span {
                    file: o.file,
                    line: o.line,
                    col: o.col,
                    len: 1,
                },
                format!("Control character U+{:04X} in input line", bad.c as u32),
            )
            .with_help(
                "LAMMPS 2021 refuses a NUL (its line ends there) but accepts other control \
                 bytes inside words; lmp-rs refuses both outside comments",
            ));
        }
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
        let call = Call {
            name,
            args,
            a: args.iter().map(RawWord::text).collect(),
            nspan: name.span(lspan),
            lspan,
            text,
            raw,
        };
        // `print` is shown to the executor after its text is substituted (in `print`).
        if INTERPRETER_COMMANDS.contains(&cmd.as_str()) && cmd != "print" {
            // Let the executor see the interpreter's own commands too (the emitter
            // records `variable` and `print`).
            exec.observe(&call.command())?;
        }
        match DISPATCH.iter().find(|(n, _)| *n == cmd) {
            Some((_, run)) => run(self, &call, exec),
            None => self.hand_to_executor(&call, &cmd, exec),
        }
    }

    /// A command the interpreter does not run itself: the executor's.
    fn hand_to_executor(
        &mut self,
        call: &Call,
        cmd: &str,
        exec: &mut dyn Executor,
    ) -> Result<Flow, Diagnostic> {
        self.idle_jumps = 0;
        exec.execute(&call.command(), &mut self.env).map_err(|d| {
            if d.help.is_none() && d.message.starts_with("Unknown command") {
                // Interpreter commands and every command the registry knows.
                let known = INTERPRETER_COMMANDS.iter().copied().chain(
                    crate::registry::entries()
                        .into_iter()
                        .filter(|e| e.kind == crate::registry::Kind::Command)
                        .map(|e| e.name),
                );
                if let Some(s) = suggest(cmd, known) {
                    return d.with_help(format!("did you mean `{s}`?"));
                }
            }
            d
        })
    }
}

/// One command line as the interpreter's handlers see it.
struct Call<'a> {
    name: &'a RawWord,
    args: &'a [RawWord],
    /// The arguments' text.
    a: Vec<String>,
    /// Span of the command name.
    nspan: Span,
    /// Span of the whole line.
    lspan: Span,
    text: &'a str,
    raw: &'a [Ch],
}

impl Call<'_> {
    /// Span of argument `k` (the name's when there is none).
    fn aspan(&self, k: usize) -> Span {
        self.args.get(k).map_or(self.nspan, |w| w.span(self.lspan))
    }

    fn illegal(&self, what: &str) -> Diagnostic {
        Diagnostic::error_at(self.nspan, format!("Illegal {what} command"))
    }

    fn command(&self) -> Command {
        Command {
            name: self.name.to_word(self.lspan),
            args: self
                .args
                .iter()
                .map(|w| w.to_word(self.lspan))
                .collect::<Vec<Word>>(),
            span: self.lspan,
            text: self.text.to_string(),
        }
    }
}

type Handler = fn(&mut Interpreter, &Call, &mut dyn Executor) -> Result<Flow, Diagnostic>;

/// The commands the interpreter runs itself, each with its handler (the names are
/// [`INTERPRETER_COMMANDS`]; the support rows are [`REGISTRY`]).
const DISPATCH: &[(&str, Handler)] = &[
    ("clear", |it, c, ex| it.clear(c, ex)),
    ("echo", |it, c, _| it.echo_command(c)),
    ("if", |it, c, ex| it.if_command(c.args, c.nspan, ex)),
    ("include", |it, c, ex| {
        if c.a.len() != 1 {
            return Err(c.illegal("include"));
        }
        it.include(&c.a[0], c.aspan(0), ex)
    }),
    ("jump", |it, c, _| it.jump(&c.a, c.nspan, c.aspan(0))),
    ("label", |_, c, _| {
        if c.a.len() != 1 {
            return Err(c.illegal("label"));
        }
        Ok(Flow::Continue)
    }),
    ("log", |it, c, _| it.log(c)),
    ("next", |it, c, _| it.next(c)),
    ("print", |it, c, ex| it.print(c.args, c.nspan, c.lspan, ex)),
    ("quit", |it, c, _| it.quit(c)),
    ("shell", |it, c, _| it.shell(&c.a, c.nspan)),
    ("variable", |it, c, ex| {
        it.variable(c.args, c.nspan, c.lspan, ex)
    }),
    ("partition", |it, c, ex| {
        it.partition(&c.a, c.args, c.nspan, c.lspan, c.raw, ex)
    }),
    ("python", |_, c, _| {
        Err(Diagnostic::error_at(
            c.nspan,
            "The python command is not supported by lmp-rs",
        ))
    }),
];

use crate::registry::{e, Entry, Kind::Command as Cmd, Support::*};

/// Support rows of the interpreter's commands (`python` has none: it is refused).
pub(crate) const REGISTRY: &[Entry] = &[
    e("variable", Cmd, Partial, "index loop world universe uloop string getenv file format equal atom internal; atomfile/vector/python refused"),
    e("next", Cmd, Full, ""),
    e("label", Cmd, Full, ""),
    e("include", Cmd, Full, ""),
    e("log", Cmd, Full, ""),
    e("echo", Cmd, Full, ""),
    e("quit", Cmd, Full, ""),
    e("clear", Cmd, Full, ""),
    e("partition", Cmd, Full, ""),
    e("print", Cmd, Full, "screen, file, append, universe"),
    e("if", Cmd, Full, "then/elif/else"),
    e("jump", Cmd, Full, "SELF or file; a loop with no next or command is stopped"),
    e("shell", Cmd, Partial, "refused unless --allow-shell"),
];

#[cfg(test)]
mod tests;
