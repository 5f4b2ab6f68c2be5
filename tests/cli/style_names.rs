//! The style lists of src/registry/names/ agree with what Debian's lmp and liggghts print
//! under `-h` today (tools/style-names rewrites them), `lmp-rs styles` lists each name, and
//! a misspelt style gets lmp 2021's "Unrecognized ... style" words plus a did-you-mean.

use std::collections::BTreeSet;
use std::process::Command;

use lmp_rs::registry::names::{rows, version, LISTS};

use crate::support::{LIGGGHTS, LMP, LMP_RS};

/// (kind, name) of every style `binary -h` prints, read here independently of the tool.
fn listed_by(binary: &str) -> (String, BTreeSet<(String, String)>) {
    let out = Command::new(binary)
        .arg("-h")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {binary}: {e}"));
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut set = BTreeSet::new();
    let mut kind: Option<String> = None;
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("* ") {
            kind = rest.split_once(" styles").map(|(k, _)| k.to_lowercase());
            continue;
        }
        if let Some(k) = &kind {
            for name in line.split_whitespace() {
                set.insert((k.clone(), name.to_string()));
            }
        }
    }
    (text, set)
}

#[test]
fn committed_lists_agree_with_the_binaries() {
    for ((program, text), binary) in LISTS.iter().zip([LMP, LIGGGHTS]) {
        let (help, live) = listed_by(binary);
        let ours: BTreeSet<(String, String)> = rows(text)
            .map(|(k, n)| (k.to_string(), n.to_string()))
            .collect();
        assert!(live.len() > 200, "{binary} -h listed {} styles", live.len());
        assert_eq!(ours, live, "{program}: run tools/style-names");
        assert!(help.contains(version(text)), "{program} version line");
    }
}

#[test]
fn styles_lists_lammps_and_liggghts_names_with_their_status() {
    let out = Command::new(LMP_RS).arg("styles").output().expect("styles");
    assert!(out.status.success());
    let t = String::from_utf8_lossy(&out.stdout);
    let row = |kind: &str, name: &str| {
        t.lines()
            .find(|l| {
                let w: Vec<&str> = l.split_whitespace().collect();
                w.len() > 2 && w[0] == kind && w[1] == name
            })
            .unwrap_or_else(|| panic!("no row for {kind} {name}:\n{t}"))
            .to_string()
    };
    assert!(row("fix", "ave/time").contains("partial"));
    assert!(row("fix", "nve/sphere").contains("supported"));
    // a LIGGGHTS-only style lmp-rs lacks (insert/pack landed in #18, insert/stream and
    // move/mesh in #19)
    assert!(row("fix", "move/mesh/gran").contains("unknown   LIGGGHTS"));
    assert!(row("fix", "move/mesh").contains("partial   LIGGGHTS"));
    assert!(row("fix", "insert/stream").contains("partial   LIGGGHTS"));
    assert!(row("fix", "insert/pack").contains("LIGGGHTS"));
    assert!(row("pair_style", "hybrid").contains("LAMMPS+LIGGGHTS"));
    assert!(row("compute", "msd").contains("LAMMPS"));
}

#[test]
fn misspelt_styles_are_unrecognized_like_lmp_with_a_near_name() {
    let cases = [
        ("fix 1 all nve/spehre", "nve/sphere"),
        ("compute 1 all kee", "ke"),
        ("pair_style gran/hook", "gran/hooke"),
        ("region 2 blok 0 1 0 1 0 1", "block"),
        ("dump 1 all custum 1 d.txt id", "custom"),
    ];
    for (line, near) in cases {
        let dir = tempfile::tempdir().expect("tempdir");
        let deck = format!(
            "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\n\
             create_box 1 box\n{line}\n"
        );
        std::fs::write(dir.path().join("in.deck"), deck).expect("deck");
        let run = |p: &str| {
            Command::new(p)
                .args(["-in", "in.deck", "-log", "none"])
                .current_dir(dir.path())
                .output()
                .expect("run")
        };
        let theirs = String::from_utf8_lossy(&run(LMP).stdout).into_owned();
        let words = theirs
            .lines()
            .find_map(|l| l.strip_prefix("ERROR: "))
            .and_then(|l| l.split(" (src/").next())
            .unwrap_or_else(|| panic!("lmp accepted {line}:\n{theirs}"))
            .to_string();
        let ours = run(LMP_RS);
        let err = String::from_utf8_lossy(&ours.stderr);
        assert_eq!(ours.status.code(), Some(2), "{err}");
        assert!(
            err.contains(&format!("error: {words}\n")),
            "{line}: {words:?} in\n{err}"
        );
        assert!(err.contains(&format!("did you mean `{near}`?")), "{err}");
    }
}
