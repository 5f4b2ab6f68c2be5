//! `lmp-rs check`: validate a whole deck without running it (exit 0 clean, 2 otherwise).

use super::{interpreter, read_input, RunArgs, EXIT_ERROR};
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::io::log_streams::Output;
use crate::script::Interpreter;

/// Check the deck `text` (called `name` in diagnostics) with a dry-run engine; the
/// interpreter returned holds the diagnostics and the sources to render them with.
/// `Err` when a `-var` flag is refused before the deck starts.
pub(crate) fn check_text(a: &RunArgs, name: &str, text: &str) -> Result<Interpreter, Diagnostic> {
    let mut interp = interpreter(a, Output::default(), true)?;
    let mut engine = Engine::new(true);
    engine.world.wall_law = a.wall_law;
    engine.world.perturb = a.perturb;
    engine.world.lammps = a.lammps;
    // A fatal error is recorded among the diagnostics too.
    let _ = interp.run_str(name, text, &mut engine);
    Ok(interp)
}

pub(super) fn check(a: &RunArgs) -> i32 {
    let (name, text) = match read_input(a) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
    };
    let interp = match check_text(a, &name, &text) {
        Ok(i) => i,
        Err(d) => {
            eprintln!("ERROR: {}", d.message);
            return EXIT_ERROR;
        }
    };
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
