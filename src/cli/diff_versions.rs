//! `lmp-rs diff-versions -in DECK [-var ...] [--json]`: run the deck under LAMMPS 2021's
//! and 2025's semantics (lmp-rs only, no LAMMPS binary) and say where the runs part and
//! which release difference causes it (exit 0 identical, 1 differ, 2 bad input).

use super::{parse_run_args, read_input, take_flag, usage_error, EXIT_ERROR};
use crate::engine::version::LammpsVersion;
use crate::io::log_streams::Output;

pub(super) fn diff_versions(args: &[String]) -> i32 {
    let mut rest = args.to_vec();
    let json = match take_flag(&mut rest, &["--json"], false) {
        Ok(j) => j.is_some(),
        Err(e) => return usage_error(&e),
    };
    let a = match parse_run_args(&rest) {
        Ok(a) if a.input.is_none() => return usage_error(&"diff-versions needs -in FILE".into()),
        Ok(_) if rest.iter().any(|w| w == "-lammps" || w == "--lammps") => {
            return usage_error(&"diff-versions runs every release; it takes no -lammps".into())
        }
        Ok(a) => a,
        Err(e) => return usage_error(&e),
    };
    let (name, text) = match read_input(&a) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
    };
    // The deck's commands, from a dry run as `check` makes; a deck lmp-rs refuses is bad
    // input: say where, as `check` does.
    let mut interp = match super::interpreter(&a, Output::default(), true) {
        Ok(i) => i,
        Err(d) => {
            eprintln!("ERROR: {}", d.message);
            return EXIT_ERROR;
        }
    };
    let cmds = crate::verify::versions::deck_commands(&mut interp, &name, &text, a.wall_law);
    let errors: Vec<_> = interp
        .diagnostics()
        .iter()
        .filter(|d| d.severity == crate::diag::Severity::Error)
        .collect();
    if !errors.is_empty() {
        for d in errors {
            eprint!("{}", interp.sources().render(d));
        }
        return EXIT_ERROR;
    }
    let Some(deck) = a.input.as_deref() else {
        return EXIT_ERROR;
    };
    let releases = [LammpsVersion::Lammps2021, LammpsVersion::Lammps2025];
    super::report_exit(
        crate::verify::versions::compare(deck.as_ref(), &a.vars, releases, &cmds),
        json,
        |r| r.render(),
        |r| r.identical(),
    )
}
