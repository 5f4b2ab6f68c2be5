//! A dense 3-D granular pack (`lammps_decks/physics/dense3d/in.dense3d`: spheres starting
//! overlapping on a 0.98 d lattice, periodic in x and y, wall/gran floor, gravity) run live
//! in Debian's `lmp` and in lmp-rs with `-threads 1` and `-threads 2` (and once with the
//! generic serial kernel): the thermo rows and every dump frame (both printed with
//! `%.17g`, so equal text is equal bits) must be identical. Covers atom sorting every
//! 1000 steps and never, newton on and off, two consecutive runs, `pair_style granular`
//! (the specialised 3-D kernel) and `gran/hertz/history`, and a 5120-atom pack above the
//! size from which lmp-rs evaluates contacts in parallel.

use crate::support::engine as util;

use std::path::{Path, PathBuf};

use util::*;

fn deck() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("lammps_decks/physics/dense3d/in.dense3d")
}

/// Run the deck with `vars` in `dir`; returns the log. `extra` are lmp-rs-only flags,
/// `generic` selects lmp-rs's generic serial contact kernel.
fn run_in(dir: &Path, exe: &str, vars: &[(&str, &str)], extra: &[&str], generic: bool) -> String {
    let mut cmd = std::process::Command::new(exe);
    cmd.arg("-in")
        .arg(deck())
        .args(["-log", "log.lammps", "-screen", "none"])
        .args(extra)
        .current_dir(dir)
        .env("OMP_NUM_THREADS", "1");
    for (k, v) in vars {
        cmd.args(["-var", k, v]);
    }
    if generic {
        cmd.env("LMP_RS_GENERIC_KERNEL", "1");
    }
    let st = cmd.status().unwrap_or_else(|e| panic!("run {exe}: {e}"));
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    assert!(st.success(), "{exe} failed with {vars:?}:\n{log}");
    log
}

/// The first dump line that differs, as "step S, atom ID, columns [...]".
fn first_difference(a: &str, b: &str) -> String {
    let mut step = "?";
    let mut header = Vec::new();
    let mut prev = "";
    for (la, lb) in a.lines().zip(b.lines()) {
        if prev == "ITEM: TIMESTEP" {
            step = la;
        }
        if let Some(h) = la.strip_prefix("ITEM: ATOMS ") {
            header = h.split_whitespace().collect();
        }
        if la != lb {
            let (wa, wb): (Vec<&str>, Vec<&str>) = (
                la.split_whitespace().collect(),
                lb.split_whitespace().collect(),
            );
            let cols: Vec<String> = wa
                .iter()
                .zip(&wb)
                .enumerate()
                .filter(|(_, (x, y))| x != y)
                .map(|(k, (x, y))| format!("{} lmp {x} ours {y}", header.get(k).unwrap_or(&"?")))
                .collect();
            return format!("step {step}, atom {}, {cols:?}", wa.first().unwrap_or(&"?"));
        }
        prev = la;
    }
    format!("line counts {} vs {}", a.lines().count(), b.lines().count())
}

/// lmp once, lmp-rs with each thread count (and the generic kernel when asked): equal
/// thermo rows and equal dump text.
fn compare(vars: &[(&str, &str)], generic_too: bool) {
    assert!(Path::new(LMP).exists(), "{LMP} is missing");
    let theirs = tempdir();
    let lmp_log = run_in(theirs.path(), LMP, vars, &[], false);
    let t = thermo_block(&lmp_log);
    assert!(t.len() > 10, "no thermo output from lmp:\n{lmp_log}");
    let lmp_dump = std::fs::read_to_string(theirs.path().join("dump.dense3d")).expect("lmp dump");
    assert!(lmp_dump.lines().count() > 1000, "lmp dump too short");
    let mut runs = vec![("-threads 1", &["-threads", "1"][..], false)];
    runs.push(("-threads 2", &["-threads", "2"][..], false));
    if generic_too {
        runs.push(("the generic kernel", &["-threads", "1"][..], true));
    }
    for (what, extra, generic) in runs {
        let mine = tempdir();
        let our_log = run_in(
            mine.path(),
            env!("CARGO_BIN_EXE_lmp-rs"),
            vars,
            extra,
            generic,
        );
        let our_dump = std::fs::read_to_string(mine.path().join("dump.dense3d")).expect("dump");
        assert!(
            our_dump == lmp_dump,
            "{vars:?} with {what}: dump differs, first at {}",
            first_difference(&lmp_dump, &our_dump)
        );
        let o = thermo_block(&our_log);
        for (k, (a, b)) in t.iter().zip(&o).enumerate() {
            assert_eq!(b, a, "{vars:?} with {what}: thermo line {k} differs");
        }
        assert_eq!(o.len(), t.len(), "{vars:?} with {what}: thermo line count");
    }
}

// 1000 atoms, 2000 steps: through the burst, the first contacts with the floor and the
// sort at step 1000, with ~6 long-lived contacts per sphere by the end.

#[test]
fn granular_sorted_every_1000_newton_off() {
    compare(
        &[("pair", "granular"), ("sort", "1000"), ("newton", "off")],
        true,
    );
}

#[test]
fn granular_unsorted_newton_on() {
    compare(
        &[("pair", "granular"), ("sort", "0"), ("newton", "on")],
        true,
    );
}

#[test]
fn hertz_history_sorted_every_1000_newton_on() {
    compare(
        &[("pair", "hist"), ("sort", "1000"), ("newton", "on")],
        false,
    );
}

#[test]
fn hertz_history_unsorted_newton_off() {
    compare(&[("pair", "hist"), ("sort", "0"), ("newton", "off")], false);
}

/// Two runs (700 + 1300 steps): contact history saved and restored by tags across the
/// run boundary, atoms re-sorted at the second setup.
#[test]
fn granular_two_runs_sorted_newton_on() {
    compare(
        &[
            ("pre", "700"),
            ("steps", "1300"),
            ("sort", "1000"),
            ("newton", "on"),
        ],
        false,
    );
}

/// 5120 atoms: with two threads the contacts are evaluated and gathered in parallel.
#[test]
fn granular_5120_atoms_parallel_kernel() {
    compare(
        &[
            ("nx", "16"),
            ("nz", "20"),
            ("steps", "800"),
            ("every", "100"),
            ("newton", "on"),
        ],
        false,
    );
}

/// The same 5120 atoms under `-lammps 2025`: the 3-D kernel in 2025's operation orders, on
/// one thread and in parallel on two, gives the bits of the generic law (the one the 2025
/// goldens check; this deck's wall/gran hertz/history floor is outside them), and differs
/// from the 2021 run.
#[test]
fn granular_5120_atoms_parallel_kernel_under_lammps_2025() {
    let vars = [
        ("nx", "16"),
        ("nz", "20"),
        ("steps", "800"),
        ("every", "100"),
        ("newton", "on"),
    ];
    let exe = env!("CARGO_BIN_EXE_lmp-rs");
    let one = |release: &str, threads: &str, generic: bool| {
        let dir = tempdir();
        let extra = ["-lammps", release, "-threads", threads];
        let log = run_in(dir.path(), exe, &vars, &extra, generic);
        let dump = std::fs::read_to_string(dir.path().join("dump.dense3d")).expect("dump");
        (thermo_block(&log), dump)
    };
    let (t, d) = one("2025", "1", true);
    assert!(t.len() > 5, "no thermo output");
    assert!(d.lines().count() > 5120, "dump too short");
    for threads in ["1", "2"] {
        let (t2, d2) = one("2025", threads, false);
        assert!(
            d2 == d,
            "-threads {threads}: dump differs from the generic law, first at {}",
            first_difference(&d, &d2)
        );
        assert_eq!(t2, t, "-threads {threads}: thermo differs");
    }
    let (_, d21) = one("2021", "1", false);
    assert!(d21 != d, "2021 and 2025 dumps are equal");
}
