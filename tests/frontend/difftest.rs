//! Issue #22's differential test in CI: 1000 seeded single-line mutations of the project's
//! decks, the LIGGGHTS decks and Debian's granular examples, each judged by lmp or liggghts
//! and by `lmp-rs check` and `lmp-rs -in` (tools/difftest). It fails on any deck the
//! reference refuses that lmp-rs accepts, on any lmp-rs panic, and on any deck only lmp-rs
//! refuses without saying that LAMMPS accepts it.

use crate::support::{repo, LMP_RS};

#[test]
fn thousand_mutations_lmp_rs_never_accepts_what_lammps_refuses() {
    let out = std::process::Command::new(repo().join("tools/difftest"))
        .args([
            "--count", "1000", "--seed", "1", "--jobs", "2", "--lmp-rs", LMP_RS,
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
