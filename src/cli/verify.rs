//! `lmp-rs verify -in FILE ...`: run lmp-rs and LAMMPS on the deck and diff their logs
//! and dumps.

use super::{parse_run_args, take_flag, usage_error, CliError, EXIT_ERROR};
use crate::engine::state::world::WallLaw;
use crate::engine::version::LammpsVersion;
use crate::verify::compare::Tolerance;
use crate::verify::run::VerifyOptions;

pub(super) fn verify(args: &[String]) -> i32 {
    let mut rest = args.to_vec();
    match take_flag(&mut rest, &["--ensemble"], true) {
        Ok(Some(k)) => return verify_ensemble(&k, rest),
        Ok(None) => {}
        Err(e) => return usage_error(&e),
    }
    let parsed = (|| -> Result<(VerifyOptions, bool), CliError> {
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
        let given = rest.iter().any(|w| w == "-lammps" || w == "--lammps");
        let a = parse_run_args(&rest)?;
        if a.wall_law != WallLaw::Lammps2021 {
            return Err(
                "verify compares with LAMMPS, which applies its release's own wall law; \
                 -wall-law corrected has no lmp counterpart (use -lammps 2025, README)"
                    .into(),
            );
        }
        let deck = a.input.ok_or("verify needs -in FILE")?;
        let lammps = release_for(&lmp, given.then_some(a.lammps))?;
        Ok((
            VerifyOptions {
                deck: deck.into(),
                vars: a.vars,
                lmp,
                np,
                tolerance: Tolerance {
                    rtol,
                    atol,
                    column_scaled,
                },
                lammps,
            },
            json,
        ))
    })();
    let (opts, json) = match parsed {
        Ok(p) => p,
        Err(CliError::Io(e)) => {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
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

/// The release lmp-rs follows against `lmp`: `-lammps` when given (a note on stderr when
/// the binary's banner names another), else the one the banner names; an unknown banner
/// without `-lammps` is an error.
fn release_for(lmp: &str, given: Option<LammpsVersion>) -> Result<LammpsVersion, CliError> {
    let banner = crate::verify::run::lammps_release(lmp);
    match (given, banner) {
        (Some(v), Ok(b)) if b != v => {
            eprintln!(
                "note: {lmp} is LAMMPS {}, but -lammps {} asks for {} semantics",
                b.banner_date(),
                v.name(),
                v.banner_date()
            );
            Ok(v)
        }
        (Some(v), _) => Ok(v),
        (None, Ok(b)) => Ok(b),
        (None, Err(e)) => Err(CliError::Io(e.to_string())),
    }
}

fn parse_number<T: std::str::FromStr>(flag: &str, v: &str) -> Result<T, CliError> {
    v.parse()
        .map_err(|_| CliError::InvalidArgument(format!("{flag} {v}: not a number")))
}

/// `verify --ensemble K`: K perturbed lmp-rs replicas against LAMMPS (or against lmp-rs with
/// `--ref-lmp-rs "ARGS"`), judged column by column (README, "Statistical verification").
fn verify_ensemble(k: &str, mut rest: Vec<String>) -> i32 {
    use crate::verify::ensemble::EnsembleOptions;
    use crate::verify::ensemble_run::{EnsembleRun, Reference};
    let parsed = (|| -> Result<(EnsembleRun, bool), CliError> {
        let replicas: usize = parse_number("--ensemble", k)?;
        if replicas < 2 {
            return Err(CliError::InvalidArgument(format!(
                "--ensemble {k}: an ensemble needs at least 2 replicas"
            )));
        }
        let lmp = take_flag(&mut rest, &["--lmp"], true)?.unwrap_or_else(|| "lmp".into());
        let np: usize = match take_flag(&mut rest, &["--np", "-np"], true)? {
            Some(n) => parse_number("--np", &n)?,
            None => 1,
        };
        let mut options = EnsembleOptions::default();
        if let Some(a) = take_flag(&mut rest, &["--alpha"], true)? {
            options.alpha = parse_number("--alpha", &a)?;
            if !(options.alpha > 0.0 && options.alpha < 1.0) {
                return Err(CliError::InvalidArgument(format!(
                    "--alpha {a}: a probability between 0 and 1"
                )));
            }
        }
        if let Some(r) = take_flag(&mut rest, &["--rtol"], true)? {
            options.rtol = parse_number("--rtol", &r)?;
        }
        let jobs = match take_flag(&mut rest, &["--jobs", "-j"], true)? {
            Some(j) => parse_number("--jobs", &j)?,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        let runs: usize = match take_flag(&mut rest, &["--references"], true)? {
            Some(r) => parse_number("--references", &r)?,
            None => 1,
        };
        let vary = take_flag(&mut rest, &["--vary"], true)?;
        let reference = match take_flag(&mut rest, &["--ref-lmp-rs"], true)? {
            Some(a) => Reference::LmpRs {
                args: a.split_whitespace().map(String::from).collect(),
                runs: runs.max(1),
            },
            None if runs > 1 && vary.is_none() => {
                return Err(CliError::InvalidArgument(
                    "--references R: LAMMPS cannot be perturbed, so R > 1 needs --vary VAR \
                     (other seeds) or --ref-lmp-rs"
                        .into(),
                ))
            }
            None => Reference::Lammps {
                lmp,
                np,
                runs: runs.max(1),
            },
        };
        let json = take_flag(&mut rest, &["--json"], false)?.is_some();
        let given = rest.iter().any(|w| w == "-lammps" || w == "--lammps");
        let a = parse_run_args(&rest)?;
        let deck = a.input.ok_or("verify needs -in FILE")?;
        Ok((
            EnsembleRun {
                lammps: given.then_some(a.lammps),
                deck: deck.into(),
                vars: a.vars,
                replicas,
                jobs,
                reference,
                options,
                vary,
            },
            json,
        ))
    })();
    let (spec, json) = match parsed {
        Ok(p) => p,
        Err(e) => return usage_error(&e),
    };
    super::report_exit(
        crate::verify::ensemble_run::run(&spec),
        json,
        |r| r.render(),
        |r| r.passed(),
    )
}
