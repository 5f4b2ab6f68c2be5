//! Command line. The deck-running form takes LAMMPS's own single-dash flags, exactly as
//! LAMMPS users type them (`lmp-rs -in in.deck -var mu 0.1 -log none`); subcommands
//! (`check`, `styles`) come first and take the same flags.

use std::io::Read as _;

use crate::command::{Env, Executor, Flow};
use crate::diag::Diagnostic;
use crate::engine::world::WallLaw;
use crate::engine::Engine;
use crate::output::Output;
use crate::script::{InterpOptions, Interpreter};

/// Exit code for bad input, as LAMMPS users expect a non-zero status for an error.
pub const EXIT_ERROR: i32 = 2;

/// Where screen or log output goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Sink {
    Default,
    None,
    File(String),
}

/// LAMMPS's echo setting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Echo {
    None,
    Screen,
    Log,
    Both,
}

/// The flags of a deck run (LAMMPS command-line switches plus lmp-rs's own).
#[derive(Clone, Debug, PartialEq)]
pub struct RunArgs {
    pub input: Option<String>,
    pub vars: Vec<(String, Vec<String>)>,
    pub log: Sink,
    pub screen: Sink,
    pub echo: Option<Echo>,
    pub nocite: bool,
    pub help: bool,
    pub allow_shell: bool,
    pub threads: Option<usize>,
    /// `-wall-law 2021|corrected` (fix wall/gran granular's contact law).
    pub wall_law: WallLaw,
}

impl Default for RunArgs {
    fn default() -> Self {
        RunArgs {
            input: None,
            vars: Vec::new(),
            log: Sink::Default,
            screen: Sink::Default,
            echo: None,
            nocite: false,
            help: false,
            allow_shell: false,
            threads: None,
            wall_law: WallLaw::Lammps2021,
        }
    }
}

pub const USAGE: &str = "\
Usage: lmp-rs [flags]            run a LAMMPS deck (standard input when -in is absent)
       lmp-rs check -in FILE     validate a whole deck without running it (exit 0 clean, 2 otherwise)
       lmp-rs styles [--markdown]  list every command and style with its support level
       lmp-rs emit -in FILE -o DIR [--data] [--dialect lammps|liggghts]
                                 write DIR/in.lammps (and DIR/data.lammps) that real LAMMPS runs
                                 with the same results
       lmp-rs verify -in FILE [-var ...] [--lmp PATH] [--np N] [--rtol R] [--column-scaled]
                                 run lmp-rs and LAMMPS on the deck and diff their logs and dumps
       lmp-rs plot LOG --x COL --y COL[,COL] [--logy] -o OUT.png    thermo columns as a figure
       lmp-rs render DUMP --color COL [--frame STEP|last] -o OUT.png  2-D snapshot of a dump
       lmp-rs diff A B [--rtol R] [--atol A] [--cols c1,c2] [--json]
                                 compare two logs or two dumps (exit 0 agree, 1 differ, 2 error)

Flags (as LAMMPS spells them):
  -in, -i FILE               input script
  -var, -v NAME VALUE ...    set a variable before the script runs
  -log, -l FILE|none         log file (default log.lammps)
  -screen, -sc FILE|none     screen output (default standard output)
  -echo, -e none|screen|log|both
  -nocite, -nc               no citation reminder (lmp-rs prints none anyway)
  -help, -h                  this text
  -threads N                 worker threads (default: RAYON_NUM_THREADS or all cores)
  -wall-law 2021|corrected   fix wall/gran granular's law: LAMMPS 2021's, bugs included
                             (default), or corrected (README: Where LAMMPS 2021 differs)
  --allow-shell              let the deck run `shell` commands (refused otherwise)
";

/// Parse LAMMPS-style flags. A flag's values run until the next word starting with `-`,
/// as in LAMMPS's own `main`.
pub fn parse_run_args(args: &[String]) -> Result<RunArgs, String> {
    let mut out = RunArgs::default();
    let mut i = 0;
    let value = |i: usize, flag: &str| -> Result<String, String> {
        args.get(i + 1)
            .cloned()
            .ok_or_else(|| format!("Invalid command-line argument: {flag} needs a value"))
    };
    while i < args.len() {
        let flag = args[i].as_str();
        match flag {
            "-in" | "-i" => {
                out.input = Some(value(i, flag)?);
                i += 2;
            }
            "-var" | "-v" => {
                let name = value(i, flag)?;
                let mut vals = Vec::new();
                let mut k = i + 2;
                while k < args.len() && !args[k].starts_with('-') {
                    vals.push(args[k].clone());
                    k += 1;
                }
                if vals.is_empty() {
                    return Err(format!(
                        "Invalid command-line argument: -var {name} needs a value"
                    ));
                }
                out.vars.push((name, vals));
                i = k;
            }
            "-log" | "-l" => {
                let v = value(i, flag)?;
                out.log = if v == "none" {
                    Sink::None
                } else {
                    Sink::File(v)
                };
                i += 2;
            }
            "-screen" | "-sc" => {
                let v = value(i, flag)?;
                out.screen = if v == "none" {
                    Sink::None
                } else {
                    Sink::File(v)
                };
                i += 2;
            }
            "-echo" | "-e" => {
                out.echo = Some(match value(i, flag)?.as_str() {
                    "none" => Echo::None,
                    "screen" => Echo::Screen,
                    "log" => Echo::Log,
                    "both" => Echo::Both,
                    other => return Err(format!("Invalid command-line argument: -echo {other}")),
                });
                i += 2;
            }
            "-nocite" | "-nc" => {
                out.nocite = true;
                i += 1;
            }
            "-help" | "-h" | "--help" => {
                out.help = true;
                i += 1;
            }
            "--allow-shell" | "-allow-shell" => {
                out.allow_shell = true;
                i += 1;
            }
            "-threads" | "--threads" => {
                let v = value(i, flag)?;
                let n: usize = v
                    .parse()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| format!("Invalid command-line argument: -threads {v}"))?;
                out.threads = Some(n);
                i += 2;
            }
            "-wall-law" | "--wall-law" => {
                let v = value(i, flag)?;
                out.wall_law = WallLaw::parse(&v).ok_or_else(|| {
                    format!("Invalid command-line argument: -wall-law {v} (2021 or corrected)")
                })?;
                i += 2;
            }
            "-suffix" | "-sf" | "-package" | "-pk" | "-partition" | "-p" | "-restart2data"
            | "-r2data" | "-restart2dump" | "-r2dump" | "-mpicolor" | "-cite" | "-kokkos"
            | "-k" | "-reorder" | "-nonbuf" | "-nb" | "-plog" | "-pscreen" | "-skiprun" | "-sr" => {
                return Err(format!(
                    "Command-line flag {flag} is not supported by lmp-rs yet"
                ));
            }
            other => {
                let known = [
                    "-in",
                    "-var",
                    "-log",
                    "-screen",
                    "-echo",
                    "-nocite",
                    "-help",
                    "-threads",
                    "-wall-law",
                ];
                let hint = crate::diag::suggest(other, known)
                    .map(|s| format!(" (did you mean {s}?)"))
                    .unwrap_or_default();
                return Err(format!("Invalid command-line argument: {other}{hint}"));
            }
        }
    }
    Ok(out)
}

/// Run the program with `args` (without the program name); returns the exit code.
pub fn run(args: Vec<String>) -> i32 {
    match args.first().map(String::as_str) {
        Some("check") => match parse_run_args(&args[1..]) {
            Ok(a) => check(&a),
            Err(e) => usage_error(&e),
        },
        Some("diff") => diff(&args[1..]),
        Some("emit") => emit(&args[1..]),
        Some("verify") => verify(&args[1..]),
        Some("plot") => crate::plot::plot_main(&args[1..]),
        Some("render") => crate::plot::render_main(&args[1..]),
        Some("styles") => {
            let markdown = args.iter().any(|a| a == "--markdown");
            print!("{}", crate::registry::render(markdown));
            0
        }
        _ => match parse_run_args(&args) {
            Ok(a) if a.help => {
                print!("{USAGE}");
                0
            }
            Ok(a) => run_deck(&a),
            Err(e) => usage_error(&e),
        },
    }
}

fn usage_error(e: &str) -> i32 {
    eprintln!("ERROR: {e}\n\n{USAGE}");
    EXIT_ERROR
}

fn apply_threads(threads: Option<usize>) {
    // The main thread is worker 0 of the pool: a step's parallel loops start from it
    // directly instead of handing the step to another thread and sleeping until it is
    // done (two cross-thread wake-ups per step, and with N workers N + 1 threads on N
    // cores). 0 lets rayon read RAYON_NUM_THREADS or count the cores.
    // Only fails when a pool was already built, in which case the first setting stands.
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .use_current_thread()
        .build_global();
}

/// The deck text and the name diagnostics should call it by.
fn read_input(a: &RunArgs) -> Result<(String, String), String> {
    match &a.input {
        Some(path) => std::fs::read_to_string(path)
            .map(|t| (path.clone(), t))
            .map_err(|e| format!("Cannot open input script {path}: {e}")),
        None => {
            let mut t = String::new();
            std::io::stdin()
                .read_to_string(&mut t)
                .map_err(|e| format!("Cannot read standard input: {e}"))?;
            Ok(("<stdin>".to_string(), t))
        }
    }
}

fn make_output(a: &RunArgs) -> Result<Output, String> {
    let screen: Option<Box<dyn std::io::Write + Send>> = match &a.screen {
        Sink::Default => Some(Box::new(std::io::stdout())),
        Sink::None => None,
        Sink::File(p) => Some(Box::new(
            std::fs::File::create(p).map_err(|e| format!("Cannot open screen file {p}: {e}"))?,
        )),
    };
    let log = match &a.log {
        Sink::Default => Some("log.lammps"),
        Sink::None => None,
        Sink::File(p) => Some(p.as_str()),
    };
    Output::new(screen, log).map_err(|e| format!("Cannot open logfile: {e}"))
}

fn interpreter(a: &RunArgs, out: Output, check: bool) -> Result<Interpreter, Diagnostic> {
    let env = Env {
        vars: Default::default(),
        out,
    };
    let opts = InterpOptions {
        check,
        allow_shell: a.allow_shell,
        echo_screen: matches!(a.echo, Some(Echo::Screen | Echo::Both)),
        echo_log: !matches!(a.echo, Some(Echo::None | Echo::Screen)),
        ..InterpOptions::default()
    };
    let mut interp = Interpreter::new(env, opts);
    for (name, values) in &a.vars {
        interp.set_cli_variable(name, values.clone())?;
    }
    Ok(interp)
}

fn run_deck(a: &RunArgs) -> i32 {
    apply_threads(a.threads);
    let out = match make_output(a) {
        Ok(o) => o,
        Err(e) => return usage_error(&e),
    };
    let (name, text) = match read_input(a) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
    };
    let mut interp = match interpreter(a, out, false) {
        Ok(i) => i,
        Err(d) => {
            eprintln!("ERROR: {}", d.message);
            return EXIT_ERROR;
        }
    };
    // The second line in the place of LAMMPS's "using 1 OpenMP thread(s) per MPI task".
    interp.env_mut().out.message(&format!(
        "lmp-rs {} (LAMMPS 29 Sep 2021 - Update 2 semantics)\n  using {} thread(s)",
        env!("CARGO_PKG_VERSION"),
        rayon::current_num_threads()
    ));
    crate::signal::install();
    let mut engine = Engine::new(false);
    engine.world.wall_law = a.wall_law;
    // The interpreter calls Engine::finish at the end of the input, whatever happened, so
    // dumps and logs keep what was written.
    let result = interp.run_str(&name, &text, &mut engine);
    let code = match result {
        Ok(_) => 0,
        Err(d) => {
            let rendered = interp.sources().render(&d);
            eprint!("{rendered}");
            interp
                .env_mut()
                .out
                .log_line(&format!("ERROR: {}", d.message));
            EXIT_ERROR
        }
    };
    interp.env_mut().out.flush();
    match crate::signal::pending() {
        Some(sig) => crate::signal::exit_code(sig),
        None => code,
    }
}

fn check(a: &RunArgs) -> i32 {
    let (name, text) = match read_input(a) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
    };
    let mut interp = match interpreter(a, Output::default(), true) {
        Ok(i) => i,
        Err(d) => {
            eprintln!("ERROR: {}", d.message);
            return EXIT_ERROR;
        }
    };
    let mut engine = Engine::new(true);
    engine.world.wall_law = a.wall_law;
    // A fatal error is recorded among the diagnostics too.
    let _ = interp.run_str(&name, &text, &mut engine);
    let problems: Vec<Diagnostic> = interp.diagnostics().to_vec();
    for d in &problems {
        eprint!("{}", interp.sources().render(d));
    }
    let errors = problems
        .iter()
        .filter(|d| d.severity == crate::diag::Severity::Error)
        .count();
    if errors == 0 {
        println!("{name}: ok");
        0
    } else {
        eprintln!("{name}: {errors} error(s)");
        EXIT_ERROR
    }
}

/// Take `flag VALUE` out of `args` (emit's own flags), leaving the LAMMPS flags.
fn take_flag(
    args: &mut Vec<String>,
    names: &[&str],
    with_value: bool,
) -> Result<Option<String>, String> {
    let Some(k) = args.iter().position(|a| names.contains(&a.as_str())) else {
        return Ok(None);
    };
    let flag = args.remove(k);
    if !with_value {
        return Ok(Some(flag));
    }
    if k < args.len() {
        Ok(Some(args.remove(k)))
    } else {
        Err(format!("{flag} needs a value"))
    }
}

fn emit(args: &[String]) -> i32 {
    let mut rest = args.to_vec();
    let parsed = (|| -> Result<(String, bool, bool, RunArgs), String> {
        let dir = take_flag(&mut rest, &["-o", "--out"], true)?.ok_or("emit needs -o DIR")?;
        let data = take_flag(&mut rest, &["--data", "-data"], false)?.is_some();
        let liggghts = match take_flag(&mut rest, &["--dialect", "-dialect"], true)?.as_deref() {
            None | Some("lammps") => false,
            Some("liggghts") if data => {
                return Err("--data is not available with --dialect liggghts".into())
            }
            Some("liggghts") => true,
            Some(other) => return Err(format!("unknown dialect {other} (lammps, liggghts)")),
        };
        let a = parse_run_args(&rest)?;
        if a.input.is_none() {
            return Err("emit needs -in FILE".into());
        }
        Ok((dir, data, liggghts, a))
    })();
    let (dir, data, liggghts, a) = match parsed {
        Ok(p) => p,
        Err(e) => return usage_error(&e),
    };
    let (name, text) = match read_input(&a) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
    };
    let mut interp = match interpreter(&a, Output::default(), false) {
        Ok(i) => i,
        Err(d) => {
            eprintln!("ERROR: {}", d.message);
            return EXIT_ERROR;
        }
    };
    let mut engine = Engine::new(true);
    engine.world.wall_law = a.wall_law;
    let mut rec = crate::emit::Recorder::new(&mut engine, crate::emit::EmitOptions { data });
    let result = interp.run_str(&name, &text, &mut rec);
    for w in &rec.warnings {
        eprint!("{}", interp.sources().render(w));
    }
    if let Err(d) = result {
        eprint!("{}", interp.sources().render(&d));
        return EXIT_ERROR;
    }
    let vars: Vec<String> = a
        .vars
        .iter()
        .map(|(n, v)| format!("-var {n} {}", v.join(" ")))
        .collect();
    if liggghts {
        if let Err(d) = crate::engine::physics::liggghts::check_emit_liggghts(&rec.engine.physics) {
            eprint!("{}", interp.sources().render(&d));
            return EXIT_ERROR;
        }
    }
    let dialect_note = if liggghts {
        crate::engine::physics::liggghts::EMIT_HEADER_NOTE
    } else {
        "LAMMPS 29 Sep 2021 syntax; variables, loops and includes are resolved."
    };
    let header = format!(
        "Emitted by lmp-rs {} from {name} {}\n{dialect_note}",
        env!("CARGO_PKG_VERSION"),
        vars.join(" ")
    );
    let deck_name = if liggghts { "in.liggghts" } else { "in.lammps" };
    let (deck, datafile) = rec.finish(&header);
    let write = || -> std::io::Result<()> {
        std::fs::create_dir_all(&dir)?;
        std::fs::write(format!("{dir}/{deck_name}"), &deck)?;
        if let Some(d) = &datafile {
            crate::data::write_atomic(&format!("{dir}/data.lammps"), d)?;
        }
        Ok(())
    };
    match write() {
        Ok(()) => {
            println!(
                "wrote {dir}/{deck_name}{}",
                if datafile.is_some() {
                    " and data.lammps"
                } else {
                    ""
                }
            );
            0
        }
        Err(e) => {
            eprintln!("ERROR: cannot write to {dir}: {e}");
            EXIT_ERROR
        }
    }
}

fn verify(args: &[String]) -> i32 {
    let mut rest = args.to_vec();
    let parsed = (|| -> Result<(crate::verify::run::VerifyOptions, bool), String> {
        let lmp = take_flag(&mut rest, &["--lmp"], true)?.unwrap_or_else(|| "lmp".into());
        let np = match take_flag(&mut rest, &["--np", "-np"], true)? {
            Some(n) => n
                .parse()
                .ok()
                .filter(|&n: &usize| n > 0)
                .ok_or(format!("--np {n}: not a rank count"))?,
            None => 1,
        };
        let rtol = match take_flag(&mut rest, &["--rtol"], true)? {
            Some(r) => r.parse().map_err(|_| format!("--rtol {r}: not a number"))?,
            None => 1e-6,
        };
        let atol = match take_flag(&mut rest, &["--atol"], true)? {
            Some(r) => r.parse().map_err(|_| format!("--atol {r}: not a number"))?,
            None => 0.0,
        };
        let column_scaled = take_flag(&mut rest, &["--column-scaled"], false)?.is_some();
        let json = take_flag(&mut rest, &["--json"], false)?.is_some();
        let a = parse_run_args(&rest)?;
        if a.wall_law != WallLaw::Lammps2021 {
            return Err(
                "verify compares with LAMMPS 2021, which applies its own wall law; \
                 -wall-law corrected has no lmp counterpart (use lmp-rs emit --wall-law, README)"
                    .into(),
            );
        }
        let deck = a.input.ok_or("verify needs -in FILE")?;
        Ok((
            crate::verify::run::VerifyOptions {
                deck: deck.into(),
                vars: a.vars,
                lmp,
                np,
                tolerance: crate::verify::compare::Tolerance {
                    rtol,
                    atol,
                    column_scaled,
                },
            },
            json,
        ))
    })();
    let (opts, json) = match parsed {
        Ok(p) => p,
        Err(e) => return usage_error(&e),
    };
    match crate::verify::run::verify(&opts) {
        Ok(reports) if reports.is_empty() => {
            eprintln!("ERROR: the two runs wrote no common log or dump to compare");
            EXIT_ERROR
        }
        Ok(reports) => {
            let mut pass = true;
            if json {
                let v: Vec<_> = reports
                    .iter()
                    .map(|r| serde_json::json!({"file": r.file, "report": r.report}))
                    .collect();
                println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
            }
            for r in &reports {
                pass &= r.report.passed();
                if !json {
                    print!("== {}\n{}", r.file, r.report.render());
                }
            }
            if pass {
                0
            } else {
                1
            }
        }
        Err(e) => {
            eprintln!("ERROR: {e}");
            EXIT_ERROR
        }
    }
}

/// `lmp-rs diff A B`: the only subcommand with GNU-style options, so clap parses it.
#[derive(clap::Parser, Debug)]
#[command(
    name = "lmp-rs diff",
    about = "Compare two LAMMPS logs (thermo, by column name) or two dumps (frames by timestep, atoms by id)"
)]
struct DiffArgs {
    a: String,
    b: String,
    /// Relative tolerance.
    #[arg(long, default_value_t = 1e-6)]
    rtol: f64,
    /// Absolute tolerance.
    #[arg(long, default_value_t = 0.0)]
    atol: f64,
    /// Only these columns (comma-separated names).
    #[arg(long, value_delimiter = ',')]
    cols: Option<Vec<String>>,
    /// Also accept deviations up to rtol times the column's largest reference magnitude.
    #[arg(long)]
    column_scaled: bool,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

fn diff(args: &[String]) -> i32 {
    use clap::Parser as _;
    let parsed = match DiffArgs::try_parse_from(
        std::iter::once("lmp-rs diff".to_string()).chain(args.iter().cloned()),
    ) {
        Ok(p) => p,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { EXIT_ERROR } else { 0 };
        }
    };
    let tol = crate::verify::compare::Tolerance {
        rtol: parsed.rtol,
        atol: parsed.atol,
        column_scaled: parsed.column_scaled,
    };
    match crate::verify::diff_files(&parsed.a, &parsed.b, tol, parsed.cols.as_deref()) {
        Ok(report) => {
            if parsed.json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&report).unwrap_or_default()
                );
            } else {
                print!("{}", report.render());
            }
            if report.passed() {
                0
            } else {
                1
            }
        }
        Err(e) => {
            eprintln!("ERROR: {e}");
            EXIT_ERROR
        }
    }
}

/// Keep `Flow` and `Executor` in the public signature set used by the binary.
#[allow(dead_code)]
fn _contract(_: Flow, _: &dyn Executor) {}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(v: &[&str]) -> Vec<String> {
        v.iter().map(|x| x.to_string()).collect()
    }

    #[test]
    fn lammps_flags_parse_as_lammps_reads_them() {
        let a = parse_run_args(&s(&[
            "-in", "in.x", "-var", "mu", "0.1", "-v", "list", "a", "b", "-log", "none", "-sc",
            "none", "-echo", "both", "-nc",
        ]))
        .unwrap();
        assert_eq!(a.input.as_deref(), Some("in.x"));
        assert_eq!(
            a.vars,
            vec![
                ("mu".to_string(), s(&["0.1"])),
                ("list".to_string(), s(&["a", "b"]))
            ]
        );
        assert_eq!(a.log, Sink::None);
        assert_eq!(a.screen, Sink::None);
        assert_eq!(a.echo, Some(Echo::Both));
        assert!(a.nocite);
    }

    #[test]
    fn bad_flags_are_errors_with_hints() {
        let e = parse_run_args(&s(&["-inn", "x"])).unwrap_err();
        assert!(e.contains("did you mean -in"), "{e}");
        assert!(parse_run_args(&s(&["-var", "x"])).is_err());
        assert!(parse_run_args(&s(&["-echo", "loud"])).is_err());
        assert!(parse_run_args(&s(&["-threads", "0"])).is_err());
        assert!(parse_run_args(&s(&["-sf", "omp"]))
            .unwrap_err()
            .contains("not supported"));
    }
}
