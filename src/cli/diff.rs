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

pub(super) fn diff(args: &[String]) -> i32 {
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
        crate::verify::diff_files(&parsed.a, b, tol, parsed.cols.as_deref()),
        parsed.json,
        |r| r.render(),
        |r| r.passed(),
    )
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
