//! The table of LAMMPS commands and styles lmp-rs knows, with their support level. It is
//! the one source for `lmp-rs styles`, the README and STYLES.md coverage tables
//! (`tools/readme-styles`) and the checker's "not supported yet" messages.
//!
//! Rows live beside the code that implements a style (a `REGISTRY` const there) or, for
//! names lmp-rs does not have yet, in [`ENTRIES`]; [`entries`] joins the lists.

pub mod names;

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

/// A table row (short name: the tables here and in `engine::support` are long).
pub const fn e(name: &'static str, kind: Kind, support: Support, note: &'static str) -> Entry {
    Entry {
        name,
        kind,
        support,
        note,
    }
}

use Kind::*;
use Support::*;

/// The interpreter's commands, the physics side's styles and the LAMMPS commands lmp-rs
/// does not have; the engine's setup and output rows live beside their code in
/// `engine::support` and are joined by [`entries`].
pub const ENTRIES: &[Entry] = &[
    e("angle_coeff", Command, No, ""),
    e("angle_style", Command, No, ""),
    e("bond_coeff", Command, No, ""),
    e("bond_style", Command, No, ""),
    e("bond_write", Command, No, ""),
    e("create_bonds", Command, No, ""),
    e("delete_bonds", Command, No, ""),
    e("dielectric", Command, No, ""),
    e("dihedral_coeff", Command, No, ""),
    e("dihedral_style", Command, No, ""),
    e("group2ndx", Command, No, ""),
    e("improper_coeff", Command, No, ""),
    e("improper_style", Command, No, ""),
    e("info", Command, No, ""),
    e("kspace_modify", Command, No, ""),
    e("kspace_style", Command, No, ""),
    e("mass", Command, No, ""),
    e("min_modify", Command, No, ""),
    e("min_style", Command, No, ""),
    e("minimize", Command, No, ""),
    e("molecule", Command, No, ""),
    e("neb", Command, No, ""),
    e("package", Command, No, ""),
    e("pair_modify", Command, No, ""),
    e("pair_write", Command, No, ""),
    e("read_dump", Command, No, ""),
    e("replicate", Command, No, ""),
    e("rerun", Command, No, ""),
    e("reset_atom_ids", Command, No, ""),
    e("reset_mol_ids", Command, No, ""),
    e("run_style", Command, No, ""),
    e("special_bonds", Command, No, ""),
    e("suffix", Command, No, ""),
    e("tad", Command, No, ""),
    e("temper", Command, No, ""),
    e("timer", Command, No, ""),
    e("write_coeff", Command, No, ""),
    e("hyper", Command, No, ""),
    e("labelmap", Command, No, ""),
    e("mdi", Command, No, ""),
    e("plugin", Command, No, ""),
    e("kim", Command, No, ""),
    e("fitpod", Command, No, ""),
    e("nve/limit", Fix, No, ""),
    e("langevin", Fix, No, ""),
    e("rigid", Fix, No, ""),
    e("ke/atom", Compute, No, ""),
    e("erotate/sphere/atom", Compute, No, ""),
    e("centro/atom", Compute, No, ""),
    e("cluster/atom", Compute, No, ""),
    e("com", Compute, No, ""),
    e("rdf", Compute, No, ""),
    e("group/group", Compute, No, ""),
    e("fabric", Compute, No, ""),
    e("displace/atom", Compute, No, ""),
    e("voronoi/atom", Compute, No, ""),
    e("property/local", Compute, No, ""),
    e("reduce/region", Compute, No, ""),
    e("temp/partial", Compute, No, ""),
    e("temp/com", Compute, No, ""),
    e("temp/region", Compute, No, ""),
    e("temp/profile", Compute, No, ""),
    e("pe/atom", Compute, No, ""),
    e("vacf", Compute, No, ""),
    e("gyration", Compute, No, ""),
    e("heat/flux", Compute, No, ""),
    e("global/atom", Compute, No, ""),
    e("slice", Compute, No, ""),
    e("xyz", Dump, No, ""),
    e("cfg", Dump, No, ""),
    e("netcdf", Dump, No, ""),
    e("h5md", Dump, No, ""),
    e("yaml", Dump, No, ""),
];

/// The row lists [`entries`] joins: the central list and the rows kept beside the code
/// that implements them (LAYOUT rule 4). A module that registers its styles adds its
/// `REGISTRY` const here.
const SOURCES: &[&[&[Entry]]] = {
    use crate::engine::geometry::region;
    use crate::engine::output::{
        ave_atom, ave_chunk, ave_time, dump, dump_image, dump_mesh_vtk, dump_movie, dump_stl,
        dump_vtk, restart, thermo,
    };
    use crate::engine::physics::fix::{wall_gran, wall_gran_region};
    use crate::engine::physics::{self, pair};
    use crate::engine::setup::{
        change_box, comm, create, datafile, edit, group, lattice, set, settings,
    };
    use crate::engine::{compute, run};
    &[
        &[
            crate::script::interp::REGISTRY,
            settings::REGISTRY,
            comm::REGISTRY,
            change_box::REGISTRY,
            lattice::REGISTRY,
            region::REGISTRY,
            region::cone::REGISTRY,
            create::REGISTRY,
            set::REGISTRY,
            group::REGISTRY,
            edit::REGISTRY,
            datafile::REGISTRY,
            physics::REGISTRY,
            physics::NEIGH_REGISTRY,
            run::REGISTRY,
            thermo::commands::REGISTRY,
            compute::COMMANDS,
            dump::REGISTRY,
            dump_image::REGISTRY,
            dump_movie::REGISTRY,
            dump_vtk::REGISTRY,
            dump_stl::REGISTRY,
            dump_mesh_vtk::REGISTRY,
            ave_time::REGISTRY,
            ave_chunk::REGISTRY,
            ave_atom::REGISTRY,
            restart::REGISTRY,
        ],
        pair::REGISTRIES,
        physics::fix::REGISTRIES,
        &[
            wall_gran::REGISTRY,
            wall_gran_region::REGISTRY,
            pair::liggghts_props::REGISTRY,
        ],
        compute::REGISTRY,
        &[ENTRIES],
    ]
};

/// Every command and style lmp-rs recognises, grouped by kind.
pub fn entries() -> Vec<&'static Entry> {
    let mut all: Vec<&'static Entry> = SOURCES
        .iter()
        .flat_map(|group| group.iter())
        .flat_map(|rows| rows.iter())
        .collect();
    all.sort_by_key(|r| r.kind as u8);
    all
}

/// Look a name up by kind.
pub fn find(kind: Kind, name: &str) -> Option<&'static Entry> {
    entries()
        .into_iter()
        .find(|r| r.kind == kind && r.name == name)
}

/// The table as plain text (`lmp-rs styles`) or as a Markdown table (STYLES.md).
pub fn render(markdown: bool) -> String {
    let mut s = String::new();
    if markdown {
        s.push_str("| kind | name | support | note |\n|---|---|---|---|\n");
        for r in entries() {
            s.push_str(&format!(
                "| {} | `{}` | {} | {} |\n",
                r.kind.label(),
                r.name,
                r.support.label(),
                r.note
            ));
        }
    } else {
        for r in entries() {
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

/// The compact Markdown table README shows: one row per kind, the names of each support
/// level comma-separated in registry order (the notes are in STYLES.md, [`render`]).
pub fn render_compact() -> String {
    let all = entries();
    let mut s = String::from("| kind | full | partial | not yet |\n|---|---|---|---|\n");
    let mut kinds: Vec<Kind> = all.iter().map(|r| r.kind).collect();
    kinds.dedup();
    for kind in kinds {
        let names = |support: Support| {
            all.iter()
                .filter(|r| r.kind == kind && r.support == support)
                .map(|r| format!("`{}`", r.name))
                .collect::<Vec<_>>()
                .join(", ")
        };
        s.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            kind.label(),
            names(Full),
            names(Partial),
            names(No)
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_per_kind() {
        let all = entries();
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                assert!(
                    !(a.kind == b.kind && a.name == b.name),
                    "duplicate {} {}",
                    a.kind.label(),
                    a.name
                );
            }
        }
    }

    #[test]
    fn compact_table_has_every_name_once() {
        let t = render_compact();
        for r in entries() {
            assert_eq!(
                t.matches(&format!("`{}`", r.name)).count(),
                entries().iter().filter(|o| o.name == r.name).count(),
                "{}",
                r.name
            );
        }
        // header, rule and one row per kind
        assert_eq!(t.lines().count(), 2 + 7);
    }
}

#[cfg(test)]
mod engine_agreement {
    use super::*;

    /// Every command the interpreter handles itself has a row, and says what it supports.
    #[test]
    fn interpreter_commands_have_rows() {
        for c in crate::script::INTERPRETER_COMMANDS {
            if *c == "python" {
                continue;
            }
            assert!(
                find(Kind::Command, c).is_some(),
                "no registry row for `{c}`"
            );
        }
    }

    /// The names the engine dispatches today, read off its dispatch code (`Engine::execute`,
    /// `Physics::command` and `pair_style`, `Region::parse`, `Engine::cmd_compute`,
    /// `cmd_dump`, `Lattice::from_command`). Where a const table exists it is used; the
    /// rest are copied from the `match` arms, until each module dispatches from its
    /// `REGISTRY` (issue #15).
    fn dispatched() -> Vec<(Kind, &'static str)> {
        use crate::engine::physics::{fix, pair::liggghts_props};
        let commands: &[&str] = &[
            "units",
            "dimension",
            "boundary",
            "atom_style",
            "atom_modify",
            "comm_modify",
            "comm_style",
            "communicate",
            "newton",
            "timestep",
            "lattice",
            "region",
            "create_box",
            "change_box",
            "create_atoms",
            "set",
            "group",
            "velocity",
            "reset_timestep",
            "thermo",
            "thermo_style",
            "thermo_modify",
            "compute",
            "uncompute",
            "compute_modify",
            "processors",
            "dump",
            "dump_modify",
            "undump",
            "write_dump",
            "read_data",
            "write_data",
            "write_restart",
            "read_restart",
            "restart",
            "run",
            "delete_atoms",
            "displace_atoms",
            "balance",
            "pair_style",
            "pair_coeff",
            "neighbor",
            "neigh_modify",
            "fix",
            "unfix",
        ];
        let pair_styles: &[&str] = &[
            "granular",
            "gran",
            "none",
            "gran/hooke",
            "gran/hooke/history",
            "gran/hertz/history",
            "hybrid",
            "hybrid/overlay",
        ];
        let regions: &[&str] = &[
            "block",
            "sphere",
            "cylinder",
            "cone",
            "plane",
            "union",
            "intersect",
        ];
        let computes: &[&str] = &[
            "temp",
            "ke",
            "erotate/sphere",
            "pe",
            "contact/atom",
            "pressure",
            "stress/atom",
            "property/atom",
            "reduce",
            "pair/local",
            "temp/sphere",
            "chunk/atom",
            "coord/atom",
            "msd",
        ];
        let dumps: &[&str] = &[
            "atom",
            "custom",
            "local",
            "image",
            "movie",
            "custom/vtk",
            "mesh/stl",
            "mesh/vtk",
            "mesh/gran/VTK",
        ];
        let lattices: &[&str] = &[
            "none", "sc", "bcc", "fcc", "hcp", "diamond", "sq", "sq2", "hex", "custom",
        ];
        let mut v: Vec<(Kind, &'static str)> = Vec::new();
        let mut add = |k: Kind, names: &[&'static str]| v.extend(names.iter().map(|n| (k, *n)));
        add(Kind::Command, commands);
        add(
            Kind::Command,
            &crate::script::INTERPRETER_COMMANDS
                .iter()
                .copied()
                .filter(|c| *c != "python")
                .collect::<Vec<_>>(),
        );
        add(Kind::Fix, fix::STYLES);
        add(Kind::Fix, liggghts_props::STYLES);
        add(
            Kind::Fix,
            &["pour", "deposit", "ave/time", "ave/chunk", "ave/atom"],
        );
        add(Kind::Fix, crate::engine::physics::liggghts_insert::STYLES);
        add(Kind::Fix, crate::engine::physics::MESH_STYLES);
        add(Kind::Fix, crate::engine::physics::MESH_MOVE_STYLES);
        add(Kind::PairStyle, pair_styles);
        add(Kind::Region, regions);
        add(Kind::Compute, computes);
        add(Kind::Dump, dumps);
        add(Kind::Lattice, lattices);
        v
    }

    /// Every name the engine dispatches has a row, and no row says "not yet" for it.
    #[test]
    fn every_dispatched_name_has_a_row() {
        let mut missing = Vec::new();
        for (kind, name) in dispatched() {
            match find(kind, name) {
                None => missing.push(format!("{} {name}: no row", kind.label())),
                Some(r) if r.support == Support::No => missing.push(format!(
                    "{} {name}: dispatched but its row says not yet",
                    kind.label()
                )),
                Some(_) => {}
            }
        }
        assert!(missing.is_empty(), "{}", missing.join("\n"));
    }

    /// Every row with support full or partial is dispatched.
    #[test]
    fn every_supported_row_is_dispatched() {
        let d = dispatched();
        let stray: Vec<String> = entries()
            .into_iter()
            .filter(|r| r.support != Support::No && !d.contains(&(r.kind, r.name)))
            .map(|r| format!("{} {}", r.kind.label(), r.name))
            .collect();
        assert!(
            stray.is_empty(),
            "rows not dispatched:\n{}",
            stray.join("\n")
        );
    }

    /// A minimal deck naming `r` in the place its kind takes, after a box exists (a style
    /// needs one before its arguments are read).
    fn deck_for(r: &Entry) -> String {
        let line = match r.kind {
            Kind::Command => r.name.to_string(),
            Kind::Fix => format!("fix 1 all {}", r.name),
            Kind::Compute => format!("compute 1 all {}", r.name),
            Kind::PairStyle => format!("pair_style {}", r.name),
            Kind::Region => format!("region r {}", r.name),
            Kind::Dump => format!("dump d all {} 1 f", r.name),
            Kind::Lattice => format!("lattice {} 1.0", r.name),
        };
        format!("atom_style sphere\nregion box block 0 1 0 1 0 1\ncreate_box 1 box\n{line}\n")
    }

    /// The checker's words for a name it does not know.
    fn is_unknown(msg: &str) -> bool {
        msg.starts_with("Unrecognized")
            || msg.starts_with("Unknown command")
            || msg.contains("unknown lattice style")
    }

    /// The checker's words for a name it knows and refuses: "<Kind> style NAME is not
    /// supported by lmp-rs yet", "Command NAME is not supported by lmp-rs yet".
    fn is_not_yet(msg: &str, name: &str) -> bool {
        msg.contains(&format!(" {name} is not supported by lmp-rs yet"))
    }

    /// `lmp-rs check` agrees with each row: full and partial names are never unknown or
    /// "not supported yet"; "not yet" names always get the "not supported yet" message.
    #[test]
    fn check_agrees_with_every_row() {
        let args = crate::cli::RunArgs::default();
        let mut wrong = Vec::new();
        for r in entries() {
            let deck = deck_for(r);
            let messages: Vec<String> =
                match crate::cli::check::check_text(&args, "<registry>", &deck) {
                    Ok(interp) => interp
                        .diagnostics()
                        .iter()
                        .filter(|d| d.severity == crate::diag::Severity::Error)
                        .map(|d| d.message.clone())
                        .collect(),
                    Err(d) => vec![d.message],
                };
            let unknown = messages.iter().any(|m| is_unknown(m));
            let not_yet = messages.iter().any(|m| is_not_yet(m, r.name));
            let ok = match r.support {
                Support::Full | Support::Partial => !unknown && !not_yet,
                Support::No => not_yet,
            };
            if !ok {
                wrong.push(format!(
                    "{} {} ({}): {}",
                    r.kind.label(),
                    r.name,
                    r.support.label(),
                    if messages.is_empty() {
                        "ok".to_string()
                    } else {
                        messages.join(" | ")
                    }
                ));
            }
        }
        assert!(
            wrong.is_empty(),
            "check disagrees with the registry:\n{}",
            wrong.join("\n")
        );
    }
}
