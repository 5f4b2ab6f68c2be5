//! `lmp-rs diff A B`: compare two logs or two dumps (exit 0 agree, 1 differ, 2 error).

use super::EXIT_ERROR;

/// `lmp-rs diff A B`: the only subcommand with GNU-style options, so clap parses it.
#[derive(clap::Parser, Debug)]
#[command(
    name = "lmp-rs diff",
    about = "Compare two LAMMPS logs (thermo, by column name) or two dumps (frames by timestep, atoms by id)"
)]
struct DiffArgs {
    /// The first file; with --ensemble, the reference log(s), comma-separated.
    a: String,
    /// The second file (not with --ensemble).
    b: Option<String>,
    /// Replica logs (comma-separated): judge A statistically against them (README,
    /// "Statistical verification").
    #[arg(long, value_delimiter = ',')]
    ensemble: Option<Vec<String>>,
    /// Family-wise false-alarm rate of --ensemble.
    #[arg(long, default_value_t = 0.01)]
    alpha: f64,
    /// Relative tolerance.
    #[arg(long, default_value_t = 1e-6)]
    rtol: f64,
    /// Absolute tolerance.
    #[arg(long, default_value_t = 0.0)]
    atol: f64,
    /// Only these columns (comma-separated names). Without it every column but the
    /// timing ones (CPU, T/CPU, S/CPU, CPULeft) is compared.
    #[arg(long, value_delimiter = ',')]
    cols: Option<Vec<String>>,
    /// Logs: compare only the steps both have (e.g. a resumed run against the whole one).
    #[arg(long)]
    common_steps: bool,
    /// Also accept deviations up to rtol times the column's largest reference magnitude.
    #[arg(long)]
    column_scaled: bool,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// The LAMMPS release (2021, 2025) both logs must have been written under: each log's
    /// banner (LAMMPS's, or lmp-rs's `-lammps` line) is checked first.
    #[arg(long)]
    lammps: Option<String>,
}

pub(super) fn diff(args: &[String]) -> i32 {
    use clap::Parser as _;
    // `-lammps` is spelt as on every other subcommand
    let args = args.iter().map(|a| {
        if a == "-lammps" {
            "--lammps".to_string()
        } else {
            a.clone()
        }
    });
    let parsed =
        match DiffArgs::try_parse_from(std::iter::once("lmp-rs diff".to_string()).chain(args)) {
            Ok(p) => p,
            Err(e) => {
                let _ = e.print();
                return if e.use_stderr() { EXIT_ERROR } else { 0 };
            }
        };
    if let Some(v) = &parsed.lammps {
        if let Err(e) = check_releases(&parsed, v) {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
    }
    if let Some(replicas) = &parsed.ensemble {
        return diff_ensemble(&parsed, replicas);
    }
    let Some(b) = &parsed.b else {
        eprintln!("ERROR: lmp-rs diff needs two files (or --ensemble A1,A2,... B)");
        return EXIT_ERROR;
    };
    let tol = crate::verify::compare::Tolerance {
        rtol: parsed.rtol,
        atol: parsed.atol,
        column_scaled: parsed.column_scaled,
    };
    super::report_exit(
        crate::verify::diff_files_with(
            &parsed.a,
            b,
            tol,
            parsed.cols.as_deref(),
            crate::verify::compare::LogOptions {
                common_steps: parsed.common_steps,
            },
        ),
        parsed.json,
        |r| r.render(),
        |r| r.passed(),
    )
}

/// `--lammps V`: every log among the files names release V in its banner (dumps carry
/// none and are not checked).
fn check_releases(parsed: &DiffArgs, v: &str) -> Result<(), String> {
    use crate::engine::version::LammpsVersion;
    let want = LammpsVersion::parse(v).ok_or_else(|| {
        let known: Vec<&str> = LammpsVersion::ALL.iter().map(|v| v.name()).collect();
        format!("-lammps {v} (known releases: {})", known.join(", "))
    })?;
    let mut files: Vec<String> = parsed.a.split(',').map(String::from).collect();
    files.extend(parsed.b.iter().cloned());
    files.extend(parsed.ensemble.iter().flatten().cloned());
    for f in files {
        let text = std::fs::read_to_string(&f).map_err(|e| format!("cannot read {f}: {e}"))?;
        if text.trim_start().starts_with("ITEM: TIMESTEP") {
            continue;
        }
        match crate::verify::run::release_in_banner(&text) {
            Some(r) if r == want => {}
            Some(r) => {
                return Err(format!(
                    "{f} was written under LAMMPS {} semantics, not {} (-lammps {v})",
                    r.banner_date(),
                    want.banner_date()
                ))
            }
            None => {
                return Err(format!(
                    "{f}: no LAMMPS banner lmp-rs knows, so its release cannot be checked (-lammps {v})"
                ))
            }
        }
    }
    Ok(())
}

/// Read a log's thermo, or say why not.
fn thermo_of(path: &str) -> Result<Vec<crate::io::read_log::ThermoBlock>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let blocks = crate::io::read_log::thermo_blocks(&text);
    if blocks.is_empty() {
        return Err(format!("{path}: no thermo output found"));
    }
    Ok(blocks)
}

/// `diff --ensemble A1,A2,... B`: the logs on disk, judged as `verify --ensemble` does.
fn diff_ensemble(parsed: &DiffArgs, replicas: &[String]) -> i32 {
    if parsed.b.is_some() {
        eprintln!(
            "ERROR: with --ensemble, give one file (or a comma-separated list): the reference"
        );
        return EXIT_ERROR;
    }
    if !(parsed.alpha > 0.0 && parsed.alpha < 1.0) {
        eprintln!(
            "ERROR: --alpha {}: a probability between 0 and 1",
            parsed.alpha
        );
        return EXIT_ERROR;
    }
    let read_all = |paths: &[String]| -> Result<Vec<_>, String> {
        paths.iter().map(|p| thermo_of(p)).collect()
    };
    let refs: Vec<String> = parsed.a.split(',').map(String::from).collect();
    let (ens, refs) = match (read_all(replicas), read_all(&refs)) {
        (Ok(e), Ok(r)) => (e, r),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
    };
    let options = crate::verify::ensemble::EnsembleOptions {
        alpha: parsed.alpha,
        rtol: parsed.rtol,
    };
    super::report_exit(
        crate::verify::ensemble::compare(&ens, &refs, options),
        parsed.json,
        |r| r.render(),
        |r| r.passed(),
    )
}
