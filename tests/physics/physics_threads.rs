//! The parallel contact kernel must give the same bits for every thread count (issue #5):
//! the dislocation deck, large enough that the pair list spans several rayon chunks, run
//! with -threads 1, 2 and 3 must print identical thermo output and an identical
//! full-precision final dump; the generic serial kernel (LMP_RS_GENERIC_KERNEL) must
//! agree too, since it is the one that reproduces LAMMPS's loop literally.
//! (tests/dense3d_lammps.rs covers a deck above the parallel threshold with lmp itself.)

use crate::support::golden as common;

/// (thermo lines of the log, final dump) of one run.
fn run(threads: &str, generic: bool) -> (String, String) {
    // 2211 atoms, ~6500 list slots: 4 evaluation chunks, 3 gather chunks.
    let vars = [
        ("Nx", "100"),
        ("Ny", "20"),
        ("mu", "0.1"),
        ("rate", "0.05"),
        ("relax_steps", "150"),
        ("shear_steps", "250"),
        ("thermo_every", "50"),
        ("final_dump", "1"),
    ];
    // The deck is below the atom count from which a step goes parallel (4096): lower the
    // threshold so that -threads 2 and 3 really run the parallel path.
    let env = Some(if generic {
        "LMP_RS_GENERIC_KERNEL"
    } else {
        "LMP_RS_PAR_MIN_ATOMS"
    });
    common::run_dislocation(&vars, threads, env, None, "dump.final")
}

#[test]
fn every_thread_count_gives_the_same_bits() {
    let (thermo1, dump1) = run("1", false);
    assert!(
        thermo1.lines().count() >= 10,
        "expected thermo lines, got:\n{thermo1}"
    );
    assert!(dump1.lines().count() > 2211, "dump too short");
    for threads in ["2", "3"] {
        let (thermo, dump) = run(threads, false);
        assert_eq!(thermo, thermo1, "thermo differs with {threads} threads");
        assert!(dump == dump1, "final dump differs with {threads} threads");
    }
    let (thermo, dump) = run("2", true);
    assert_eq!(thermo, thermo1, "generic kernel thermo differs");
    assert!(dump == dump1, "generic kernel final dump differs");
}

/// The thread count comes from -threads, else from RAYON_NUM_THREADS, else the cores;
/// the log says which was used.
#[test]
fn thread_count_from_the_flag_or_the_environment() {
    let deck = "print ok\n";
    let threads_line = |env: Option<&str>, flag: Option<&str>| {
        let dir = tempfile::tempdir().expect("temp dir");
        std::fs::write(dir.path().join("in.t"), deck).expect("write deck");
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"));
        cmd.current_dir(dir.path())
            .args(["-in", "in.t", "-log", "log.t", "-screen", "none"])
            .env_remove("RAYON_NUM_THREADS");
        if let Some(n) = env {
            cmd.env("RAYON_NUM_THREADS", n);
        }
        if let Some(n) = flag {
            cmd.args(["-threads", n]);
        }
        let out = cmd.output().expect("run lmp-rs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let log = std::fs::read_to_string(dir.path().join("log.t")).expect("log");
        log.lines()
            .find(|l| l.contains("thread(s)"))
            .unwrap_or("(no thread line)")
            .trim()
            .to_string()
    };
    let pool = |n| format!("a pool of {n} thread(s); each run says how many it uses");
    assert_eq!(threads_line(Some("3"), None), pool(3));
    assert_eq!(threads_line(Some("3"), Some("2")), pool(2));
    assert_eq!(threads_line(None, Some("1")), pool(1));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert_eq!(threads_line(None, None), pool(cores));
}

/// Each run's setup says how many threads it uses and why (#24): a small deck on a pool
/// of two runs on one thread, below the parallel threshold, unless the threshold is moved.
#[test]
fn each_run_says_how_many_threads_it_uses() {
    let deck = "atom_style sphere\nlattice sc 1.0\nregion b block 0 3 0 3 0 3\n\
                create_box 1 b\ncreate_atoms 1 box\nrun 0\n";
    let plan = |threads: &str, min: Option<&str>| {
        let dir = tempfile::tempdir().expect("temp dir");
        std::fs::write(dir.path().join("in.t"), deck).expect("write deck");
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"));
        cmd.current_dir(dir.path())
            .args([
                "-in", "in.t", "-log", "log.t", "-screen", "none", "-threads", threads,
            ])
            .env_remove("LMP_RS_PAR_MIN_ATOMS");
        if let Some(m) = min {
            cmd.env("LMP_RS_PAR_MIN_ATOMS", m);
        }
        let out = cmd.output().expect("run lmp-rs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let log = std::fs::read_to_string(dir.path().join("log.t")).expect("log");
        log.lines()
            .filter(|l| l.starts_with("lmp-rs: this run uses"))
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    assert_eq!(
        plan("2", None),
        [
            "lmp-rs: this run uses 1 thread: 27 atoms is below the parallel threshold of 4096 \
          (LMP_RS_PAR_MIN_ATOMS)"
        ]
    );
    assert_eq!(
        plan("2", Some("10")),
        ["lmp-rs: this run uses 2 threads: 27 atoms, parallel threshold 10 (LMP_RS_PAR_MIN_ATOMS)"]
    );
    assert_eq!(
        plan("1", Some("10")),
        ["lmp-rs: this run uses 1 thread: the pool has 1 (-threads or RAYON_NUM_THREADS)"]
    );
}
