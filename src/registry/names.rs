//! Every style name the reference binaries have, as `lmp -h` and `liggghts -h` print them
//! (src/registry/names/*.txt, written by tools/style-names with the binary, command and
//! version): `lmp-rs styles` lists them all with lmp-rs's support, and a style in neither
//! list is a misspelling, reported with LAMMPS's "Unrecognized ... style" and a
//! did-you-mean rather than as a style lmp-rs lacks.

use super::{entries, Kind, Support};

/// (program, the file tools/style-names wrote for it).
pub const LISTS: &[(&str, &str)] = &[
    ("LAMMPS", include_str!("names/lammps-2021.txt")),
    ("LIGGGHTS", include_str!("names/liggghts-3.8.0.txt")),
];

/// The (kind, name) rows of one list (kinds as `-h` heads them, lower case: pair, fix,
/// compute, region, dump, command, atom, bond, kspace, ...).
pub fn rows(text: &'static str) -> impl Iterator<Item = (&'static str, &'static str)> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| l.split_once(' '))
}

/// The `# version:` line of a list.
pub fn version(text: &'static str) -> &'static str {
    text.lines()
        .find_map(|l| l.strip_prefix("# version: "))
        .unwrap_or("")
}

/// The `-h` section of a registry kind (lattices have none).
pub fn list_kind(k: Kind) -> Option<&'static str> {
    match k {
        Kind::Command => Some("command"),
        Kind::PairStyle => Some("pair"),
        Kind::Fix => Some("fix"),
        Kind::Compute => Some("compute"),
        Kind::Dump => Some("dump"),
        Kind::Region => Some("region"),
        Kind::Lattice => None,
    }
}

/// The programs whose `-h` lists `name` under `kind`.
pub fn programs_with(kind: &str, name: &str) -> Vec<&'static str> {
    LISTS
        .iter()
        .filter(|(_, text)| rows(text).any(|(k, n)| k == kind && n == name))
        .map(|(p, _)| *p)
        .collect()
}

/// A style lmp-rs does not run: (message, did-you-mean). A name neither binary has gets
/// LAMMPS 2021's "Unrecognized fix style 'nve/spehre'" and the closest known name of that
/// kind; a real one is "not supported by lmp-rs yet" in the words of `known` (e.g. "Fix
/// style ave/chunk is not supported by lmp-rs yet").
pub fn style_error(kind: Kind, name: &str, known: String) -> (String, Option<String>) {
    let Some(section) = list_kind(kind) else {
        return (known, None);
    };
    if !programs_with(section, name).is_empty() {
        return (known, None);
    }
    let label = match kind {
        Kind::PairStyle => "pair",
        other => other.label(),
    };
    let mut candidates: Vec<&str> = LISTS
        .iter()
        .flat_map(|(_, t)| rows(t))
        .filter(|(k, _)| *k == section)
        .map(|(_, n)| n)
        .collect();
    candidates.extend(entries().iter().filter(|r| r.kind == kind).map(|r| r.name));
    let hint = crate::diag::suggest(name, candidates).map(|s| format!("did you mean `{s}`?"));
    (format!("Unrecognized {label} style '{name}'"), hint)
}

/// [`style_error`] as a diagnostic at `span`.
pub fn style_diagnostic(
    span: crate::diag::Span,
    kind: Kind,
    name: &str,
    known: String,
) -> crate::diag::Diagnostic {
    let (msg, hint) = style_error(kind, name, known);
    let d = crate::diag::Diagnostic::error_at(span, msg);
    match hint {
        Some(h) => d.with_help(h),
        None => d,
    }
}

/// The status word of `lmp-rs styles`.
fn status(s: Support) -> &'static str {
    match s {
        Support::Full => "supported",
        Support::Partial => "partial",
        Support::No => "refused",
    }
}

/// `lmp-rs styles`: every registry row, then every name of the binaries' lists that has no
/// row, each with its status and the programs that have it.
pub fn render_all() -> String {
    let mut s = format!(
        "{:<11} {:<28} {:<9} {:<16} note\n",
        "kind", "name", "status", "in"
    );
    let has = |kind: Kind, name: &str| {
        let p = list_kind(kind).map_or_else(Vec::new, |k| programs_with(k, name));
        if p.is_empty() {
            "-".to_string()
        } else {
            p.join("+")
        }
    };
    let all = entries();
    for r in &all {
        let note = match (r.support, r.note) {
            (Support::No, "") => "not supported by lmp-rs yet",
            (_, n) => n,
        };
        s.push_str(&format!(
            "{:<11} {:<28} {:<9} {:<16} {}\n",
            r.kind.label(),
            r.name,
            status(r.support),
            has(r.kind, r.name),
            note
        ));
    }
    // names of the lists with no row: by section, in the order `-h` prints them
    let mut seen: Vec<(&str, &str)> = Vec::new();
    for (_, text) in LISTS {
        for (k, n) in rows(text) {
            let in_registry = all
                .iter()
                .any(|r| list_kind(r.kind) == Some(k) && r.name == n);
            if in_registry || seen.contains(&(k, n)) {
                continue;
            }
            seen.push((k, n));
        }
    }
    seen.sort_by_key(|(k, _)| section_order(k));
    for (k, n) in seen {
        let p = programs_with(k, n).join("+");
        let label = if k == "pair" { "pair_style" } else { k };
        s.push_str(&format!(
            "{:<11} {:<28} {:<9} {:<16} {}\n",
            label, n, "unknown", p, "unknown to lmp-rs"
        ));
    }
    for (p, text) in LISTS {
        s.push_str(&format!("# {p} names from {}\n", version(text)));
    }
    s
}

fn section_order(k: &str) -> usize {
    const ORDER: &[&str] = &[
        "command",
        "pair",
        "fix",
        "compute",
        "dump",
        "region",
        "atom",
        "integrate",
        "minimize",
        "bond",
        "angle",
        "dihedral",
        "improper",
        "kspace",
    ];
    ORDER.iter().position(|o| *o == k).unwrap_or(ORDER.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_hold_the_styles_each_binary_has() {
        let (lmp, lig) = (LISTS[0].1, LISTS[1].1);
        assert!(version(lmp).contains("29 Sep 2021"));
        assert!(version(lig).contains("LIGGGHTS-PUBLIC 3.8.0"));
        assert_eq!(programs_with("fix", "ave/time"), ["LAMMPS", "LIGGGHTS"]);
        assert_eq!(programs_with("fix", "insert/pack"), ["LIGGGHTS"]);
        assert_eq!(programs_with("pair", "granular"), ["LAMMPS"]);
        assert!(programs_with("fix", "nve/spehre").is_empty());
        assert!(rows(lmp).count() > 500 && rows(lig).count() > 200);
    }

    #[test]
    fn a_misspelt_style_is_unrecognized_with_a_suggestion() {
        let (m, hint) = style_error(Kind::Fix, "nve/spehre", "known".into());
        assert_eq!(m, "Unrecognized fix style 'nve/spehre'");
        assert_eq!(hint.as_deref(), Some("did you mean `nve/sphere`?"));
        let (m, _) = style_error(Kind::PairStyle, "gran/hook", "known".into());
        assert_eq!(m, "Unrecognized pair style 'gran/hook'");
        let (m, hint) = style_error(Kind::Fix, "ave/chunk", "known".into());
        assert_eq!((m.as_str(), hint), ("known", None));
    }

    #[test]
    fn styles_lists_every_name_once() {
        let t = render_all();
        for (_, text) in LISTS {
            for (k, n) in rows(text) {
                let label = if k == "pair" { "pair_style" } else { k };
                let hits = t
                    .lines()
                    .filter(|l| {
                        let w: Vec<&str> = l.split_whitespace().collect();
                        w.len() > 1 && w[0] == label && w[1] == n
                    })
                    .count();
                assert_eq!(hits, 1, "{k} {n}");
            }
        }
    }
}
