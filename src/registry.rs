//! The table of LAMMPS commands and styles lmp-rs knows, with their support level. It
//! feeds `lmp-rs styles`, the checker's "not supported yet" messages and the README table.

/// How far lmp-rs implements a command or style.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Support {
    /// Runs with LAMMPS's semantics.
    Full,
    /// Accepted; some keywords are refused (named in the note).
    Partial,
    /// Parsed and argument-checked, but running it is refused.
    ParseOnly,
    /// LAMMPS has it, lmp-rs does not.
    No,
}
