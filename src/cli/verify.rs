//! `lmp-rs verify -in FILE ...`: run lmp-rs and LAMMPS on the deck and diff their logs
//! and dumps.

use super::{parse_run_args, take_flag, usage_error, CliError, EXIT_ERROR};
use crate::engine::state::world::WallLaw;
use crate::verify::compare::Tolerance;
use crate::verify::run::VerifyOptions;

pub(super) fn verify(args: &[String]) -> i32 {
    let mut rest = args.to_vec();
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
