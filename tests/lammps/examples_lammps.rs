//! Debian's LAMMPS example decks (`lammps-examples`: /usr/share/lammps/examples/granular
//! and /pour) under `lmp` and lmp-rs. Each deck is copied with its directory into a
//! scratch directory, its `run N` lines are shortened and its `thermo N` made denser (in
//! the copy only), and both programs run it there; thermo columns must agree to a
//! relative 1e-6 on every printed step.
//!
//! [`DECKS`] says, for every deck, what is expected. A deck that needs commands other
//! branches are adding is `Blocked`: lmp-rs must exit 2 with an error naming one of its
//! blockers, so this test fails (and the table must be updated) when support appears.
//! A blocked deck may also carry a `variant`: the same deck with the blocking lines
//! replaced by equivalents lmp-rs has, compared with `lmp` running the same variant.

use crate::support::live_deck;

use live_deck::{compare, run_lmp, run_rs, tail};
use lmp_rs::verify::compare::Tolerance;

const EXAMPLES: &str = "/usr/share/lammps/examples";

/// Textual edits (old, new), each of which must apply once.
struct Variant {
    edits: &'static [(&'static str, &'static str)],
    why: &'static str,
}

enum Plan {
    /// Runs as shipped; thermo compared.
    Compare,
    /// Runs as shipped; every thermo value equal to the last bit.
    Exact,
    /// (text lmp-rs's error contains, what is missing) — the first blocker met stops it.
    Blocked {
        needs: &'static [(&'static str, &'static str)],
        variant: Option<Variant>,
    },
}

struct Deck {
    /// Relative to [`EXAMPLES`].
    path: &'static str,
    /// New step count of each `run` line, in order.
    runs: &'static [i64],
    /// `thermo N` in the copy.
    thermo: i64,
    plan: Plan,
}

const DECKS: &[Deck] = &[
    Deck {
        path: "pour/in.pour",
        runs: &[4000, 1000],
        thermo: 100,
        plan: Plan::Compare,
    },
    Deck {
        path: "pour/in.pour.2d",
        runs: &[6000],
        thermo: 100,
        plan: Plan::Compare,
    },
    Deck {
        path: "pour/in.pour.2d.molecule",
        runs: &[2000],
        thermo: 100,
        plan: Plan::Blocked {
            needs: &[
                (
                    "Fix style property/atom is not supported",
                    "fix property/atom mol (molecule IDs)",
                ),
                (
                    "molecule",
                    "molecule templates, fix rigid/small, fix pour mol/rigid: out of scope",
                ),
            ],
            variant: None,
        },
    },
    Deck {
        path: "granular/in.pour.flatwall",
        runs: &[1500],
        thermo: 100,
        plan: Plan::Compare,
    },
    Deck {
        path: "granular/in.pour.drum",
        runs: &[1000, 500],
        thermo: 100,
        plan: Plan::Compare,
    },
    // pair_style hybrid gran/hooke, a container redefined between runs with and
    // without `rotate v_theta` (fix wall/gran/region takes up the new region)
    Deck {
        path: "granregion/in.granregion.box",
        runs: &[1000, 1000, 1000, 1000, 1000],
        thermo: 50,
        plan: Plan::Exact,
    },
    // as shipped: neighbor multi, comm_modify mode multi group all vel yes (#20), the
    // funnel's cone and cylinder with open faces in a union, the mixer's rotating blades
    // in an intersect, fix pour, fix balance; the cpu column is left out of the comparison
    Deck {
        path: "granregion/in.granregion.funnel",
        runs: &[2000, 1000, 1000],
        thermo: 100,
        plan: Plan::Exact,
    },
    Deck {
        path: "granregion/in.granregion.mixer",
        runs: &[2000, 1000],
        thermo: 100,
        plan: Plan::Exact,
    },
];

/// The deck's directory as (name, text) files, the deck edited: runs, thermo, variant.
fn prepare(d: &Deck, variant: Option<&Variant>) -> (Vec<(String, String)>, String) {
    let path = std::path::Path::new(EXAMPLES).join(d.path);
    let deck = path.file_name().unwrap().to_string_lossy().into_owned();
    let mut files = Vec::new();
    for e in std::fs::read_dir(path.parent().unwrap())
        .unwrap_or_else(|e| panic!("{}: {e} (install Debian's lammps-examples)", path.display()))
        .flatten()
    {
        let name = e.file_name().to_string_lossy().into_owned();
        let Ok(mut text) = std::fs::read_to_string(e.path()) else {
            continue;
        };
        if name == deck {
            text = edit(d, variant, &text);
        }
        files.push((name, text));
    }
    (files, deck)
}

fn edit(d: &Deck, variant: Option<&Variant>, text: &str) -> String {
    let mut text = text.to_string();
    if let Some(v) = variant {
        for (old, new) in v.edits {
            assert_eq!(
                text.matches(old).count(),
                1,
                "{}: edit '{old}' no longer applies",
                d.path
            );
            text = text.replacen(old, new, 1);
        }
    }
    let mut runs = d.runs.iter();
    let mut out = String::new();
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["run", n] if n.parse::<i64>().is_ok() => {
                let k = runs
                    .next()
                    .unwrap_or_else(|| panic!("{}: more run lines than the table has", d.path));
                out.push_str(&format!("run {k}\n"));
            }
            ["thermo", n] if n.parse::<i64>().is_ok() => {
                out.push_str(&format!("thermo {}\n", d.thermo));
            }
            _ => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    assert!(
        runs.next().is_none(),
        "{}: fewer run lines than the table has",
        d.path
    );
    out
}

fn compare_deck(d: &Deck, variant: Option<&Variant>) {
    let (files, deck) = prepare(d, variant);
    let lmp = run_lmp(&files, &deck, &[]);
    let rs = run_rs(&files, &deck, &[]);
    // the granregion decks (and their variants) to the last bit
    let tol = match d.plan {
        Plan::Exact => live_deck::EXACT,
        _ if d.path.starts_with("granregion/") => live_deck::EXACT,
        _ => Tolerance::default(),
    };
    if let Err(report) = compare(&lmp, &rs, tol) {
        let what = variant.map(|v| v.why).unwrap_or("as shipped");
        panic!("{} ({what}) differs from lmp:\n{report}", d.path);
    }
}

fn check(path: &str) {
    let d = DECKS
        .iter()
        .find(|d| d.path == path)
        .unwrap_or_else(|| panic!("{path} is not in DECKS"));
    match &d.plan {
        Plan::Compare | Plan::Exact => compare_deck(d, None),
        Plan::Blocked { needs, variant } => {
            let (files, deck) = prepare(d, None);
            let rs = run_rs(&files, &deck, &[]);
            assert_eq!(
                rs.code,
                Some(2),
                "{path} was expected to stop on one of {needs:?}; it exited with {:?} \
                 (support arrived? update DECKS):\n{}",
                rs.code,
                tail(&rs.stderr)
            );
            let first = rs.stderr.lines().next().unwrap_or_default();
            assert!(
                needs.iter().any(|(needle, _)| first.contains(needle)),
                "{path}: error names none of the known blockers {needs:?}:\n{}",
                rs.stderr
            );
            if let Some(v) = variant {
                compare_deck(d, Some(v));
            }
        }
    }
}

#[test]
fn every_example_deck_is_in_the_table() {
    let mut found = Vec::new();
    for dir in ["granular", "pour", "granregion"] {
        let p = std::path::Path::new(EXAMPLES).join(dir);
        for e in std::fs::read_dir(&p)
            .unwrap_or_else(|e| panic!("{}: {e} (install Debian's lammps-examples)", p.display()))
            .flatten()
        {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with("in.") {
                found.push(format!("{dir}/{name}"));
            }
        }
    }
    found.sort();
    let mut listed: Vec<String> = DECKS.iter().map(|d| d.path.to_string()).collect();
    listed.sort();
    assert_eq!(found, listed);
}

#[test]
fn pour_in_pour() {
    check("pour/in.pour");
}

#[test]
fn pour_in_pour_2d() {
    check("pour/in.pour.2d");
}

#[test]
fn pour_in_pour_2d_molecule() {
    check("pour/in.pour.2d.molecule");
}

#[test]
fn granular_in_pour_flatwall() {
    check("granular/in.pour.flatwall");
}

#[test]
fn granular_in_pour_drum() {
    check("granular/in.pour.drum");
}

#[test]
fn granregion_in_granregion_box() {
    check("granregion/in.granregion.box");
}

#[test]
fn granregion_in_granregion_funnel() {
    check("granregion/in.granregion.funnel");
}

#[test]
fn granregion_in_granregion_mixer() {
    check("granregion/in.granregion.mixer");
}
