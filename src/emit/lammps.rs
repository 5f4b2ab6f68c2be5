//! The deck text as LAMMPS reads it back: words requoted, implicit defaults written out,
//! the neighbour settings made explicit and, with `--data`, the atom set-up replaced by
//! `read_data`.

use super::{Line, ATOM_SETUP_COMMANDS};
use crate::script::command::{Command, Word};

/// The header line of a LAMMPS deck.
pub(super) const HEADER_NOTE: &str =
    "LAMMPS 29 Sep 2021 syntax; variables, loops and includes are resolved.";

/// Commands whose position-like arguments default to lattice units in LAMMPS.
const LATTICE_UNIT_COMMANDS: &[&str] = &["region", "velocity", "displace_atoms"];

/// The neighbour settings in force at the first `run`, written out when the deck has no
/// `neighbor` / `neigh_modify` of its own (LAMMPS's defaults differ by unit style).
pub(super) struct Neigh {
    pub skin: f64,
    pub every: i64,
    pub delay: i64,
    pub check: bool,
}

/// The deck: `header` as comments, then the recorded `lines`; `data` replaces the atom
/// set-up before the first run by `read_data data.lammps`.
pub(super) fn write_deck(header: &str, lines: &[Line], data: bool, neigh: &Neigh) -> String {
    let mut out = String::new();
    for l in header.lines() {
        out.push_str(&format!("# {l}\n"));
    }
    out.push('\n');
    let mut seen_neighbor = false;
    let mut seen_neigh_modify = false;
    let mut first_run = true;
    let mut read_data_written = false;
    for l in lines {
        if data && l.before_first_run && ATOM_SETUP_COMMANDS.contains(&l.name.as_str()) {
            if (l.name == "create_box" || l.name == "read_data") && !read_data_written {
                out.push_str("read_data data.lammps\n");
                read_data_written = true;
            }
            continue;
        }
        match l.name.as_str() {
            "neighbor" => seen_neighbor = true,
            "neigh_modify" => seen_neigh_modify = true,
            "run" if first_run => {
                first_run = false;
                if !seen_neighbor {
                    out.push_str(&format!(
                        "neighbor {} bin\n",
                        crate::io::printf::fmt_g(neigh.skin, 17)
                    ));
                }
                if !seen_neigh_modify {
                    out.push_str(&format!(
                        "neigh_modify every {} delay {} check {}\n",
                        neigh.every,
                        neigh.delay,
                        if neigh.check { "yes" } else { "no" }
                    ));
                }
            }
            _ => {}
        }
        out.push_str(&l.text);
        out.push('\n');
    }
    out
}

/// A word as LAMMPS must read it back: quoted when it was quoted or holds spaces.
fn quote(w: &Word) -> String {
    let t = &w.text;
    let needs = w.quoted || t.is_empty() || t.contains(char::is_whitespace) || t.contains('#');
    if !needs {
        t.clone()
    } else if t.contains('\n') {
        // only triple quotes span lines in LAMMPS
        format!("\"\"\"{t}\"\"\"")
    } else if !t.contains('"') {
        format!("\"{t}\"")
    } else if !t.contains('\'') {
        format!("'{t}'")
    } else {
        format!("\"\"\"{t}\"\"\"")
    }
}

/// The command with its words requoted and LAMMPS's implicit defaults made explicit.
pub(super) fn normalize(cmd: &Command) -> String {
    let mut words: Vec<String> = std::iter::once(&cmd.name)
        .chain(&cmd.args)
        .map(quote)
        .collect();
    let name = cmd.name.text.as_str();
    let has_units = cmd.args.iter().any(|w| w.text == "units");
    let lattice_default = LATTICE_UNIT_COMMANDS.contains(&name)
        || (name == "create_atoms" && cmd.args.get(1).is_some_and(|w| w.text == "single"))
        || (name == "fix" && cmd.args.get(2).is_some_and(|w| w.text == "move"));
    // `velocity ... create/ramp` keep their own keyword tails; `units` goes last either way.
    if lattice_default
        && !has_units
        && !(name == "region" && cmd.args.get(1).is_some_and(|w| w.text == "delete"))
    {
        words.push("units".into());
        words.push("lattice".into());
    }
    words.join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmd(line: &str) -> Command {
        crate::script::command::command_from_line(line)
    }

    #[test]
    fn lattice_unit_defaults_are_written_out() {
        assert_eq!(
            normalize(&cmd("region r block 0 1 0 1 0 1")),
            "region r block 0 1 0 1 0 1 units lattice"
        );
        assert_eq!(
            normalize(&cmd("region r block 0 1 0 1 0 1 units box")),
            "region r block 0 1 0 1 0 1 units box"
        );
        assert_eq!(
            normalize(&cmd("fix m top move linear 1 0 0")),
            "fix m top move linear 1 0 0 units lattice"
        );
        assert_eq!(
            normalize(&cmd("fix 1 all nve/sphere")),
            "fix 1 all nve/sphere"
        );
        assert_eq!(
            normalize(&cmd("create_atoms 1 single 0 0 0")),
            "create_atoms 1 single 0 0 0 units lattice"
        );
        assert_eq!(normalize(&cmd("create_atoms 1 box")), "create_atoms 1 box");
    }

    #[test]
    fn a_word_with_a_line_break_is_triple_quoted() {
        let mut c = cmd("print x");
        c.args[0].text = "a\nb".into();
        c.args[0].quoted = true;
        assert_eq!(normalize(&c), "print \"\"\"a\nb\"\"\"");
    }

    #[test]
    fn quoted_words_stay_quoted() {
        let mut c = cmd("print x");
        c.args[0] = Word {
            text: "a b \"c\"".into(),
            span: crate::diag::Span::default(),
            quoted: true,
        };
        assert_eq!(normalize(&c), "print 'a b \"c\"'");
    }
}
