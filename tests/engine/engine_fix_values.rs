//! `f_ID` / `f_ID[i]` in thermo_style custom and in variables, against Debian's lmp:
//! fix setforce and aveforce (global vectors: the group force before the reset), fix
//! gravity (global scalar), with thermo `norm no` and `norm yes` (all four are
//! extensive, so norm divides them by the atom count, but not the variables built on
//! them), and LAMMPS's error for each kind of bad reference.

use crate::support::engine as util;

use util::*;

/// Run the lmp-rs binary on `deck` in `dir` like lmp (`-log log.lammps -screen none`);
/// returns (success, log).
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

/// Run lmp on a deck that must fail; returns its log.
fn lmp_failing(dir: &std::path::Path, deck: &str) -> String {
    assert!(std::path::Path::new(LMP).exists(), "{LMP} is missing");
    std::fs::write(dir.join("in.deck"), deck).expect("write deck");
    let st = std::process::Command::new(LMP)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir)
        .env("OMP_NUM_THREADS", "1")
        .status()
        .expect("run lmp");
    assert!(!st.success(), "lmp accepted:\n{deck}");
    std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default()
}

/// The first `ERROR...` line of a log, without LAMMPS's `(src/file.cpp:N)` suffix and
/// its ` on proc 0` (error->one, an MPI detail lmp-rs, one process, does not print).
fn error_line(log: &str) -> String {
    let l = log
        .lines()
        .find(|l| l.starts_with("ERROR"))
        .unwrap_or("")
        .replacen("ERROR on proc 0:", "ERROR:", 1);
    match l.rfind(" (src/") {
        Some(p) => l[..p].to_string(),
        None => l,
    }
}

const BASE: &str = "\
units si
dimension 3
atom_style sphere
boundary p p p
atom_modify map array
comm_modify vel yes
lattice sc 0.000999
region box block 0 4 0 4 0 6
create_box 1 box
region low block INF INF INF INF 0 2.5
create_atoms 1 region low
set group all diameter 0.001 density 1000.0
velocity all create 4e12 4928459 dist gaussian
group bottom id <= 16
group top id > 32
pair_style granular
pair_coeff * * hertz/material 1e6 0.6 0.45 damping tsuji tangential mindlin NULL 1.0 0.3
neighbor 0.0002 bin
neigh_modify delay 0 every 1 check yes
timestep 8.9e-6
fix integ all nve/sphere
fix grav all gravity 9.81 vector 0 0 -1
fix sf bottom setforce 0.0 NULL 0.0
fix af top aveforce NULL 1e-6 NULL
";

#[test]
fn fix_values_in_thermo_and_variables_match_lmp() {
    let deck = format!(
        "{BASE}variable a equal f_sf[1]+2*f_grav\nvariable b equal f_af[3]\n\
         thermo_style custom step f_sf[*] f_af[1] f_af[2] f_af[3] f_grav v_a v_b\n\
         thermo_modify format float %.17g\nthermo 5\nrun 20\n\
         print \"A $(f_sf[2]:%.17g) B $(f_grav:%.17g) C $(f_af[3]:%.17g)\"\n\
         thermo_modify norm yes\nrun 10\n"
    );
    let theirs = tempdir();
    let mine = tempdir();
    let lmp_log = run_lmp(theirs.path(), &deck);
    let (ok, our_log) = run_lmp_rs(mine.path(), &deck);
    assert!(ok, "lmp-rs failed:\n{our_log}");
    let t = thermo_block(&lmp_log);
    let o = thermo_block(&our_log);
    // two runs: header, rows (0..20 by 5; 20..30 by 5), loop marker
    assert_eq!(
        t.len(),
        (1 + 5 + 1) + (1 + 3 + 1),
        "unexpected lmp log:\n{lmp_log}"
    );
    assert!(t[0].starts_with("Step f_sf[1] f_sf[2] f_sf[3] f_af[1]"));
    assert_eq!(o, t);
    let print = |log: &str| {
        log.lines()
            .find(|l| l.starts_with("A "))
            .map(str::to_string)
    };
    assert!(print(&lmp_log).is_some());
    assert_eq!(print(&our_log), print(&lmp_log));
}

#[test]
fn bad_fix_references_fail_like_lmp() {
    let cases = [
        "print \"$(f_sf)\"\n",
        "print \"$(f_sf[4])\"\n",
        "print \"$(f_grav[1])\"\n",
        "print \"$(f_sf[1][2])\"\n",
        "print \"$(f_integ)\"\n",
        "print \"$(f_nope)\"\n",
        "variable q equal f_sf\nprint \"$(v_q)\"\n",
        "thermo_style custom step f_sf\n",
        "thermo_style custom step f_grav[1]\n",
        "thermo_style custom step f_sf[4]\n",
        "thermo_style custom step f_sf[1][1]\n",
        "thermo_style custom step f_nope\n",
        "thermo_style custom step f_sf[2]\nunfix sf\nrun 0\n",
    ];
    for tail in cases {
        let deck = format!("{BASE}{tail}");
        let theirs = tempdir();
        let mine = tempdir();
        let want = error_line(&lmp_failing(theirs.path(), &deck));
        let (ok, our_log) = run_lmp_rs(mine.path(), &deck);
        assert!(!ok, "lmp-rs accepted {tail:?}");
        assert!(!want.is_empty());
        assert_eq!(error_line(&our_log), want, "for {tail:?}");
    }
}
