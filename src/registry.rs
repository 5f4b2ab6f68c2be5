//! The table of LAMMPS commands and styles lmp-rs knows, with their support level. It is
//! the one source for `lmp-rs styles`, the README coverage table and the checker's
//! "not supported yet" messages.

/// How far lmp-rs implements a command or style.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Support {
    /// Runs with LAMMPS's semantics.
    Full,
    /// Runs; some keywords or options are refused (the note names them).
    Partial,
    /// LAMMPS 2021 has it; lmp-rs reports it as not supported yet.
    No,
}

impl Support {
    pub fn label(self) -> &'static str {
        match self {
            Support::Full => "full",
            Support::Partial => "partial",
            Support::No => "not yet",
        }
    }
}

/// What kind of name a row is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Kind {
    Command,
    PairStyle,
    Fix,
    Compute,
    Dump,
    Region,
    Lattice,
}

impl Kind {
    pub fn label(self) -> &'static str {
        match self {
            Kind::Command => "command",
            Kind::PairStyle => "pair_style",
            Kind::Fix => "fix",
            Kind::Compute => "compute",
            Kind::Dump => "dump",
            Kind::Region => "region",
            Kind::Lattice => "lattice",
        }
    }
}

/// One row: a LAMMPS name, its kind, the support level and a note.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Entry {
    pub name: &'static str,
    pub kind: Kind,
    pub support: Support,
    pub note: &'static str,
}

const fn e(name: &'static str, kind: Kind, support: Support, note: &'static str) -> Entry {
    Entry {
        name,
        kind,
        support,
        note,
    }
}

use Kind::*;
use Support::*;

/// Every command and style lmp-rs recognises.
pub const ENTRIES: &[Entry] = &[
    // Interpreter commands.
    e("variable", Command, Partial, "index loop string format getenv equal atom internal; file/atomfile/python/world/universe/uloop/vector refused"),
    e("next", Command, Full, ""),
    e("print", Command, Full, "screen, file, append"),
    e("if", Command, Full, "then/elif/else"),
    e("label", Command, Full, ""),
    e("jump", Command, Full, "SELF or file; infinite loops are stopped"),
    e("include", Command, Full, "cycles detected"),
    e("log", Command, Full, "append"),
    e("echo", Command, Full, ""),
    e("quit", Command, Full, ""),
    e("clear", Command, Full, ""),
    e("shell", Command, Partial, "refused unless --allow-shell"),
];

/// Look a name up by kind.
pub fn find(kind: Kind, name: &str) -> Option<&'static Entry> {
    ENTRIES.iter().find(|r| r.kind == kind && r.name == name)
}

/// The table as plain text (`lmp-rs styles`) or as a Markdown table (README).
pub fn render(markdown: bool) -> String {
    let mut s = String::new();
    if markdown {
        s.push_str("| kind | name | support | note |\n|---|---|---|---|\n");
        for r in ENTRIES {
            s.push_str(&format!(
                "| {} | `{}` | {} | {} |\n",
                r.kind.label(),
                r.name,
                r.support.label(),
                r.note
            ));
        }
    } else {
        for r in ENTRIES {
            s.push_str(&format!(
                "{:<11} {:<24} {:<8} {}\n",
                r.kind.label(),
                r.name,
                r.support.label(),
                r.note
            ));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_per_kind() {
        for (i, a) in ENTRIES.iter().enumerate() {
            for b in &ENTRIES[i + 1..] {
                assert!(
                    !(a.kind == b.kind && a.name == b.name),
                    "duplicate {}",
                    a.name
                );
            }
        }
    }
}
