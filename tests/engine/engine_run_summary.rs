//! The log text around a run against Debian's lmp, line for line: the "Neighbor list
//! info" block (printed when the neighbour requests change: first run, a new compute
//! with a list, a new pair style, other `neigh_modify one/page`), the statistics after
//! `Loop time` (Nlocal/Nghost/Neighs, total neighbours, list builds, dangerous builds
//! or "not checked"; none after `post no`), the run-init warnings (no fixes, sorting
//! disabled, communication cutoff) and `unfix` of an unknown ID.
//!
//! lmp-rs leaves out what it does not measure: the CPU-use line and the timing table
//! (and the memory estimate differs); the comparison drops those lines from both logs.

use crate::support::engine as util;

use util::*;

fn run_lmp_rs(dir: &std::path::Path, deck: &str) -> (bool, String) {
    std::fs::write(dir.join("in.deck"), deck).expect("write deck");
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir)
        .status()
        .expect("run lmp-rs");
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    (st.success(), log)
}

/// A log without what depends on the clock or the program: timings, the CPU table,
/// the banner and the thread lines, the memory estimate, LAMMPS's `(src/file.cpp:N)` suffixes; runs of
/// blank lines collapse to one.
fn comparable(log: &str) -> Vec<String> {
    let drop = |l: &str| {
        l.starts_with("Loop time of ")
            || l.contains("% CPU use with")
            || l.starts_with("MPI task timing breakdown:")
            || l.starts_with("Section |")
            || l.starts_with("-----")
            || (l.len() > 8 && l.as_bytes()[8] == b'|')
            || l.starts_with("LAMMPS (")
            || l.starts_with("lmp-rs ")
            || l.contains("OpenMP thread")
            || l.starts_with("  a pool of ")
            || l.starts_with("lmp-rs: this run uses ")
            || l.starts_with("Per MPI rank memory")
            || l.starts_with("Total wall time")
            || l.contains("CPU = ")
    };
    let mut out: Vec<String> = Vec::new();
    for l in log.lines().filter(|l| !drop(l)) {
        let l = match l.rfind(" (src/") {
            Some(p) if l.ends_with(')') => &l[..p],
            _ => l,
        };
        if l.is_empty() && out.last().is_some_and(|p| p.is_empty()) {
            continue;
        }
        out.push(l.to_string());
    }
    out
}

fn same_log_as_lmp(deck: &str) -> String {
    let theirs = tempdir();
    let mine = tempdir();
    let lmp_log = run_lmp(theirs.path(), deck);
    let (ok, our_log) = run_lmp_rs(mine.path(), deck);
    assert!(ok, "lmp-rs failed:\n{our_log}");
    let (t, o) = (comparable(&lmp_log), comparable(&our_log));
    if t != o {
        let first = t.iter().zip(&o).position(|(a, b)| a != b).unwrap_or(0);
        panic!(
            "logs differ from line {first}:\nlmp:\n{}\nlmp-rs:\n{}",
            t[first.saturating_sub(3)..].join("\n"),
            o[first.saturating_sub(3)..].join("\n")
        );
    }
    lmp_log
}

/// Two fast discs and a bystander: re-neighbouring with `delay 30` makes dangerous
/// builds; then `check no` (not checked), a new list for contact/atom, `post no`,
/// `pre no`, and a run without integrating fixes (the pair's own fix remains, so no
/// warning).
#[test]
fn moving_discs_log_matches_lmp() {
    let deck = "\
units si
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
region box block -0.005 0.005 -0.005 0.005 -0.0005 0.0005 units box
create_box 1 box
create_atoms 1 single -0.002 0.0 0.0 units box
create_atoms 1 single 0.002 0.0001 0.0 units box
create_atoms 1 single 0.0 0.003 0.0 units box
set group all diameter 0.001 density 1000.0
set atom 1 vx 0.5
set atom 2 vx -0.5
pair_style granular
pair_coeff * * hertz/material 1e6 0.6 0.45 tangential mindlin NULL 1.0 0.3
neighbor 0.0002 bin
neigh_modify delay 30 every 1 check yes
timestep 8.9e-6
fix integ all nve/sphere
fix twod all enforce2d
thermo 50
run 400
neigh_modify delay 0 every 10 check no one 500
run 100
compute ca all contact/atom
run 50 post no
run 50 pre no
unfix twod
unfix integ
run 10
";
    let log = same_log_as_lmp(deck);
    assert!(log.contains("Dangerous builds = 11"), "{log}");
    assert!(log.contains("Dangerous builds not checked"));
    assert_eq!(log.matches("Neighbor list info ...").count(), 3);
}

/// A 3-d pack with neighbours, newton off: three lists (the pair's, contact/atom's and
/// pair/local's), nonzero neighbour counts, then a new pair style reprints the block.
#[test]
fn pack_log_matches_lmp() {
    let deck = "\
units si
atom_style sphere
boundary p p p
newton off
comm_modify vel yes
lattice sc 0.00099
region box block 0 4 0 4 0 3
create_box 1 box
create_atoms 1 box
set group all diameter 0.001 density 1000.0
pair_style granular
pair_coeff * * hertz/material 1e6 0.6 0.45 damping tsuji tangential mindlin NULL 1.0 0.3
neighbor 0.0002 bin
neigh_modify delay 0 every 1 check yes
timestep 8.9e-6
fix integ all nve/sphere
run 20
compute ca all contact/atom
compute pl all pair/local dist
compute s all reduce sum c_ca
thermo_style custom step c_s
dump d all local 10 /dev/null c_pl
run 20
run 0
uncompute pl
undump d
pair_style granular
pair_coeff * * hooke 1e5 0.1 tangential linear_nohistory 1.0 0.3
run 10
";
    let log = same_log_as_lmp(deck);
    assert!(!log.contains("Total # of neighbors = 0"), "{log}");
    assert!(log.contains("3 neighbor lists, perpetual/occasional/extra = 1 2 0"));
    assert_eq!(log.matches("Neighbor list info ...").count(), 3);
}

/// No pair style: "No fixes defined" while there is none, the sort warning once (it
/// turns sorting off for good), the communication cutoff warning after a pair style
/// needs more than `comm_modify cutoff`.
#[test]
fn warnings_at_run_init_match_lmp() {
    let deck = "\
units si
atom_style sphere
comm_modify cutoff 0.0005 vel yes
lattice sc 0.00099
region box block 0 3 0 3 0 3
create_box 1 box
create_atoms 1 box
set group all diameter 0.001 density 1000.0
velocity all create 4e12 4928459 dist gaussian
run 0
run 0
fix n all nve/sphere
run 5
pair_style granular
pair_coeff * * hertz/material 1e6 0.6 0.45 tangential mindlin NULL 1.0 0.3
thermo_style custom step ke
thermo_modify format float %.17g
run 200
";
    let log = same_log_as_lmp(deck);
    assert_eq!(
        log.matches("WARNING: No fixes defined, atoms won't move")
            .count(),
        2
    );
    assert_eq!(log.matches("Atom sorting therefore disabled").count(), 1);
    assert!(log.contains("WARNING: Communication cutoff adjusted to 0.002"));
}

/// With a zero ghost cutoff LAMMPS images atoms lying exactly on a lower periodic face
/// (Nghost 19 here); lmp-rs makes no ghosts then, so it leaves the Nghost lines out
/// instead of printing a wrong count. Everything else matches.
#[test]
fn zero_cutoff_run_omits_only_nghost() {
    let deck = "\
units si
atom_style sphere
lattice sc 0.00099
region box block 0 2 0 2 0 2
create_box 1 box
create_atoms 1 box
run 0
";
    let theirs = tempdir();
    let mine = tempdir();
    let lmp_log = run_lmp(theirs.path(), deck);
    let (ok, our_log) = run_lmp_rs(mine.path(), deck);
    assert!(ok, "{our_log}");
    let mut t = comparable(&lmp_log);
    let k = t
        .iter()
        .position(|l| l.starts_with("Nghost:"))
        .expect("lmp prints Nghost");
    assert!(t[k].starts_with("Nghost:        19.0000 ave"), "{}", t[k]);
    t.drain(k..k + 2);
    assert_eq!(comparable(&our_log), t);
    assert!(t.contains(&"WARNING: Communication cutoff is 0.0. No ghost atoms will be generated. Atoms may get lost.".to_string()));
    assert!(t.contains(&"Neighs:         0.00000 ave           0 max           0 min".to_string()));
}

#[test]
fn unfix_of_an_unknown_id_fails_like_lmp() {
    let deck = "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\n\
                create_box 1 box\nfix n all nve/sphere\nunfix n\nunfix n\n";
    let dir = tempdir();
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let st = std::process::Command::new(LMP)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .status()
        .expect("run lmp (Debian's LAMMPS must be installed)");
    assert!(!st.success());
    let lmp_log = std::fs::read_to_string(dir.path().join("log.lammps")).unwrap();
    assert!(lmp_log.contains("ERROR: Could not find fix ID to delete"));
    let ours = run_ours(deck, false);
    let e = ours.error.expect("second unfix fails");
    assert_eq!(e.message, "Could not find fix ID to delete");
    assert_eq!(e.span.map(|s| s.line), Some(7));
    // check mode goes on after errors: a fix it could not create (a wall in a periodic
    // dimension) is unknown to unfix
    let bad = "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\n\
               create_box 1 box\nfix w all wall/gran hooke 1 NULL 1 NULL 0.5 0 zplane 0 1\n\
               unfix w\n";
    std::fs::write(dir.path().join("in.bad"), bad).unwrap();
    let check = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["check", "-in", "in.bad"])
        .current_dir(dir.path())
        .output()
        .expect("run lmp-rs check");
    let text = String::from_utf8_lossy(&check.stderr).into_owned()
        + &String::from_utf8_lossy(&check.stdout);
    assert!(text.contains("Could not find fix ID to delete"), "{text}");
    assert!(!text.contains("Command unfix is not supported"), "{text}");
}
