//! Command line: LAMMPS's single-dash flags (`-in`, `-var`, `-log`, ...) and the lmp-rs
//! subcommands (`check`, `styles`, ...).
//!
//! STUB: filled in during integration.

/// Run the program with `args` (without the program name); returns the exit code.
pub fn run(args: Vec<String>) -> i32 {
    let _ = args;
    0
}
