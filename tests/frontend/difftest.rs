//! Issue #22's differential test in CI: 1000 seeded single-line mutations of the project's
//! decks, the LIGGGHTS decks and Debian's granular examples, each judged by lmp or liggghts
//! and by `lmp-rs check` and `lmp-rs -in` (tools/difftest). It fails on any deck the
//! reference refuses that lmp-rs accepts, on any lmp-rs panic, and on any deck only lmp-rs
//! refuses without saying that LAMMPS accepts it; and (`--emit`) on any deck both accept
//! whose emitted deck (`lmp-rs emit`) the reference refuses.

use crate::support::{repo, LMP_RS};

#[test]
fn thousand_mutations_lmp_rs_never_accepts_what_lammps_refuses() {
    let out = std::process::Command::new(repo().join("tools/difftest"))
        .args([
            "--count", "1000", "--seed", "1", "--jobs", "2", "--emit", "--lmp-rs", LMP_RS,
        ])
        .output()
        .expect("tools/difftest runs");
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{report}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // the run really judged 1000 mutations of a real source set
    assert!(report.contains("mutations: 1000 (seed 1)"), "{report}");
    let sources: usize = report
        .lines()
        .find_map(|l| l.strip_prefix("sources: "))
        .and_then(|l| l.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    assert!(sources >= 100, "{report}");
}

/// Runs `deck` (in a scratch directory) with `program args...`; true when it is accepted.
fn accepts(program: &std::path::Path, args: &[&str], deck: &str) -> bool {
    let dir = tempfile::tempdir().expect("scratch dir");
    std::fs::write(dir.path().join("in.deck"), deck).expect("deck written");
    let out = std::process::Command::new(program)
        .args(args)
        .args(["-in", "in.deck", "-log", "none"])
        .current_dir(dir.path())
        .output()
        .expect("binary runs");
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    out.status.success() && !text.lines().any(|l| l.starts_with("ERROR"))
}

#[test]
fn granular_pair_style_before_the_box_follows_each_release() {
    let deck = "units lj\natom_style sphere\npair_style granular\n\
                region b block 0 1 0 1 0 1\ncreate_box 1 b\nprint done\n";
    let lmp_rs = std::path::Path::new(LMP_RS);
    let lmp = std::path::Path::new(crate::support::LMP);
    assert!(!accepts(lmp, &[], deck), "lmp 2021 refuses it");
    assert!(!accepts(lmp_rs, &[], deck));
    assert!(
        accepts(&crate::support::lmp_2025(), &[], deck),
        "lmp 2025 accepts it"
    );
    assert!(accepts(lmp_rs, &["-lammps", "2025"], deck));
}
