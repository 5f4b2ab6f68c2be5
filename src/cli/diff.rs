//! `lmp-rs diff A B`: compare two logs or two dumps (exit 0 agree, 1 differ, 2 error).

use super::EXIT_ERROR;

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
