//! Command line. The deck-running form takes LAMMPS's own single-dash flags, exactly as
//! LAMMPS users type them (`lmp-rs -in in.deck -var mu 0.1 -log none`); subcommands
//! (`check`, `styles`) come first and take the same flags.
//!
//! This file holds the dispatch and the flag parsing the subcommands share; each
//! subcommand has its own file.

pub(crate) mod check;
mod diff;
mod diff_versions;
mod emit;
mod plot;
mod render;
mod run;
mod styles;
mod verify;

use std::io::Read as _;

use crate::diag::Diagnostic;
use crate::engine::state::world::WallLaw;
use crate::engine::version::LammpsVersion;
use crate::io::log_streams::Output;
use crate::script::command::{Env, Executor, Flow};
use crate::script::{InterpOptions, Interpreter};

/// Exit code for bad input, as LAMMPS users expect a non-zero status for an error (1 means
/// "differ" for diff and verify).
pub const EXIT_ERROR: i32 = crate::diag::EXIT_ERROR;

/// Why the command line or its files could not be used (the text is what is printed
/// after `ERROR: `).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CliError {
    /// A LAMMPS-style flag that cannot be read (the payload names flag and value).
    #[error("Invalid command-line argument: {0}")]
    InvalidArgument(String),
    /// A LAMMPS flag lmp-rs does not have.
    #[error("Command-line flag {0} is not supported by lmp-rs yet")]
    UnsupportedFlag(String),
    /// A subcommand's own flags are missing or wrong.
    #[error("{0}")]
    Usage(String),
    /// An input or output file cannot be opened.
    #[error("{0}")]
    Io(String),
}

impl From<&str> for CliError {
    fn from(s: &str) -> Self {
        CliError::Usage(s.to_string())
    }
}

impl From<String> for CliError {
    fn from(s: String) -> Self {
        CliError::Usage(s)
    }
}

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
    /// `-perturb SEED`: move every coordinate by one ulp at the first run setup (ensembles).
    pub perturb: Option<u64>,
    /// `-lammps 2021|2025`: the LAMMPS release whose semantics the run follows.
    pub lammps: LammpsVersion,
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
            perturb: None,
            lammps: LammpsVersion::default(),
        }
    }
}

pub const USAGE: &str = "\
Usage: lmp-rs [flags]            run a LAMMPS deck (standard input when -in is absent)
       lmp-rs check -in FILE [-lammps 2021|2025]
                                 validate a whole deck without running it (exit 0 clean, 2 otherwise)
       lmp-rs styles [--markdown]  list every command and style with its support level
       lmp-rs emit -in FILE -o DIR [--data] [--dialect lammps|liggghts] [-lammps 2021|2025]
                                 write DIR/in.lammps (and DIR/data.lammps) that real LAMMPS (of
                                 that release) runs with the same results, or refuse the line
       lmp-rs verify -in FILE [-var ...] [--lmp PATH] [--np N] [--rtol R] [--column-scaled]
                                 [-lammps 2021|2025]   run lmp-rs and LAMMPS on the deck and diff
                                 their logs and dumps (the release: -lammps, else lmp's banner)
       lmp-rs diff-versions -in FILE [-var ...] [--json]
                                 run the deck under 2021's and 2025's semantics: the first step,
                                 column and atom where they part, and the difference that causes
                                 it (exit 0 identical, 1 differ, 2 error)
       lmp-rs verify -in FILE --ensemble K [--ref-lmp-rs ARGS] [--vary VAR --references R]
                                 [--alpha A] [--jobs J]   chaotic runs judged statistically
       lmp-rs diff --ensemble A1,A2,... B   the same for logs on disk
       lmp-rs plot LOG --x COL --y COL[,COL] [--logy] -o OUT.png    thermo columns as a figure
       lmp-rs render DUMP --color COL [--frame STEP|last] -o OUT.png  2-D snapshot of a dump
       lmp-rs diff A B [--rtol R] [--atol A] [--cols c1,c2] [--json] [-lammps 2021|2025]
                                 compare two logs or two dumps (exit 0 agree, 1 differ, 2 error);
                                 -lammps: both logs' banners must name that release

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
  -perturb SEED              move each atom coordinate one ulp up or down (chosen by SEED
                             and the atom id) at the first run setup: one replica of an
                             ensemble (verify --ensemble)
  -lammps 2021|2025          the LAMMPS release to reproduce, numbers and log layout:
                             29 Sep 2021 (default, Debian's) or 22 Jul 2025
                             (golden/lammps-2025/README.md)
  --allow-shell              let the deck run `shell` commands (refused otherwise)
";

/// Parse LAMMPS-style flags. A flag's values run until the next word starting with `-`,
/// as in LAMMPS's own `main`.
pub fn parse_run_args(args: &[String]) -> Result<RunArgs, CliError> {
    let mut out = RunArgs::default();
    let mut i = 0;
    let value = |i: usize, flag: &str| -> Result<String, CliError> {
        args.get(i + 1)
            .cloned()
            .ok_or_else(|| CliError::InvalidArgument(format!("{flag} needs a value")))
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
                // LAMMPS takes the first value whatever it is (`-var d -0.3`), the
                // others up to the next word starting with '-'
                let mut vals: Vec<String> = args.get(i + 2).cloned().into_iter().collect();
                let mut k = i + 2 + vals.len();
                while k < args.len() && !args[k].starts_with('-') {
                    vals.push(args[k].clone());
                    k += 1;
                }
                if vals.is_empty() {
                    return Err(CliError::InvalidArgument(format!(
                        "-var {name} needs a value"
                    )));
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
                    other => return Err(CliError::InvalidArgument(format!("-echo {other}"))),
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
                    .ok_or_else(|| CliError::InvalidArgument(format!("-threads {v}")))?;
                out.threads = Some(n);
                i += 2;
            }
            "-wall-law" | "--wall-law" => {
                let v = value(i, flag)?;
                out.wall_law = WallLaw::parse(&v).ok_or_else(|| {
                    CliError::InvalidArgument(format!("-wall-law {v} (2021 or corrected)"))
                })?;
                i += 2;
            }
            "-perturb" | "--perturb" => {
                let v = value(i, flag)?;
                let seed: u64 = v.parse().map_err(|_| {
                    CliError::InvalidArgument(format!("-perturb {v} (a non-negative integer seed)"))
                })?;
                out.perturb = Some(seed);
                i += 2;
            }
            "-lammps" | "--lammps" => {
                let v = value(i, flag)?;
                out.lammps = LammpsVersion::parse(&v).ok_or_else(|| {
                    let known: Vec<&str> = LammpsVersion::ALL.iter().map(|v| v.name()).collect();
                    CliError::InvalidArgument(format!(
                        "-lammps {v} (known releases: {})",
                        known.join(", ")
                    ))
                })?;
                i += 2;
            }
            "-suffix" | "-sf" | "-package" | "-pk" | "-partition" | "-p" | "-restart2data"
            | "-r2data" | "-restart2dump" | "-r2dump" | "-mpicolor" | "-cite" | "-kokkos"
            | "-k" | "-reorder" | "-nonbuf" | "-nb" | "-plog" | "-pscreen" | "-skiprun" | "-sr" => {
                return Err(CliError::UnsupportedFlag(flag.to_string()));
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
                    "-perturb",
                    "-lammps",
                ];
                let hint = crate::diag::suggest(other, known)
                    .map(|s| format!(" (did you mean {s}?)"))
                    .unwrap_or_default();
                return Err(CliError::InvalidArgument(format!("{other}{hint}")));
            }
        }
    }
    Ok(out)
}

/// Run the program with `args` (without the program name); returns the exit code.
pub fn run(args: Vec<String>) -> i32 {
    // the subcommands without a usage of their own answer -h with the program's
    let asks_help = args
        .iter()
        .skip(1)
        .any(|a| matches!(a.as_str(), "-h" | "-help" | "--help"));
    if asks_help
        && matches!(
            args.first().map(String::as_str),
            Some("check" | "emit" | "verify" | "diff-versions" | "styles")
        )
    {
        print!("{USAGE}");
        return 0;
    }
    match args.first().map(String::as_str) {
        Some("check") => match parse_run_args(&args[1..]) {
            Ok(a) => check::check(&a),
            Err(e) => usage_error(&e),
        },
        Some("diff") => diff::diff(&args[1..]),
        Some("diff-versions") => diff_versions::diff_versions(&args[1..]),
        Some("emit") => emit::emit(&args[1..]),
        Some("verify") => verify::verify(&args[1..]),
        Some("plot") => plot::plot(&args[1..]),
        Some("render") => render::render(&args[1..]),
        Some("styles") => styles::styles(&args),
        _ => match parse_run_args(&args) {
            Ok(a) if a.help => {
                print!("{USAGE}");
                0
            }
            Ok(a) => run::run_deck(&a),
            Err(e) => usage_error(&e),
        },
    }
}

fn usage_error(e: &CliError) -> i32 {
    eprintln!("ERROR: {e}\n\n{USAGE}");
    EXIT_ERROR
}

/// The deck text and the name diagnostics should call it by.
pub(crate) fn read_input(a: &RunArgs) -> Result<(String, String), CliError> {
    match &a.input {
        Some(path) => std::fs::read_to_string(path)
            .map(|t| (path.clone(), t))
            .map_err(|e| CliError::Io(format!("Cannot open input script {path}: {e}"))),
        None => {
            let mut t = String::new();
            std::io::stdin()
                .read_to_string(&mut t)
                .map_err(|e| CliError::Io(format!("Cannot read standard input: {e}")))?;
            Ok(("<stdin>".to_string(), t))
        }
    }
}

fn make_output(a: &RunArgs) -> Result<Output, CliError> {
    let screen: Option<Box<dyn std::io::Write + Send>> = match &a.screen {
        Sink::Default => Some(Box::new(std::io::stdout())),
        Sink::None => None,
        Sink::File(p) => {
            Some(Box::new(std::fs::File::create(p).map_err(|e| {
                CliError::Io(format!("Cannot open screen file {p}: {e}"))
            })?))
        }
    };
    let log = match &a.log {
        Sink::Default => Some("log.lammps"),
        Sink::None => None,
        Sink::File(p) => Some(p.as_str()),
    };
    Output::new(screen, log).map_err(|e| CliError::Io(format!("Cannot open logfile: {e}")))
}

pub(crate) fn interpreter(
    a: &RunArgs,
    out: Output,
    check: bool,
) -> Result<Interpreter, Diagnostic> {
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

/// Take `flag VALUE` out of `args` (emit's own flags), leaving the LAMMPS flags.
/// Print a comparison's outcome (JSON or its table) and give the exit code: 0 agree,
/// 1 differ, 2 error.
fn report_exit<R: serde::Serialize>(
    outcome: Result<R, crate::verify::VerifyError>,
    json: bool,
    render: impl Fn(&R) -> String,
    passed: impl Fn(&R) -> bool,
) -> i32 {
    match outcome {
        Ok(report) => {
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&report).unwrap_or_default()
                );
            } else {
                print!("{}", render(&report));
            }
            if passed(&report) {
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

fn take_flag(
    args: &mut Vec<String>,
    names: &[&str],
    with_value: bool,
) -> Result<Option<String>, CliError> {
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
        Err(CliError::Usage(format!("{flag} needs a value")))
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
        assert_eq!(a.lammps, LammpsVersion::Lammps2021);
        let a = parse_run_args(&s(&["-lammps", "2025"])).unwrap();
        assert_eq!(a.lammps, LammpsVersion::Lammps2025);
    }

    /// LAMMPS takes `-var`'s first value whatever it starts with (lammps.cpp), the
    /// others up to the next word starting with '-'.
    #[test]
    fn var_first_value_may_start_with_a_minus() {
        let a = parse_run_args(&s(&[
            "-var", "q", "-0.3", "-var", "l", "-1", "2", "-in", "x",
        ]))
        .unwrap();
        assert_eq!(
            a.vars,
            vec![
                ("q".to_string(), s(&["-0.3"])),
                ("l".to_string(), s(&["-1", "2"]))
            ]
        );
    }

    #[test]
    fn bad_flags_are_errors_with_hints() {
        let e = parse_run_args(&s(&["-inn", "x"])).unwrap_err().to_string();
        assert!(e.contains("did you mean -in"), "{e}");
        assert!(parse_run_args(&s(&["-var", "x"])).is_err());
        assert!(parse_run_args(&s(&["-echo", "loud"])).is_err());
        assert!(parse_run_args(&s(&["-threads", "0"])).is_err());
        let e = parse_run_args(&s(&["-lammps", "2023"]))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("-lammps 2023") && e.contains("2021, 2025"),
            "{e}"
        );
        assert!(parse_run_args(&s(&["-sf", "omp"]))
            .unwrap_err()
            .to_string()
            .contains("not supported"));
    }
}
