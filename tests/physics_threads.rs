//! The parallel contact kernel must give the same bits for every thread count (issue #5):
//! the dislocation deck, large enough that the pair list spans several rayon chunks, run
//! with -threads 1, 2 and 3 must print identical thermo output and an identical
//! full-precision final dump; the generic serial kernel (LMP_RS_GENERIC_KERNEL) must
//! agree too, since it is the one that reproduces LAMMPS's loop literally.
//! (tests/dense3d_lammps.rs covers a deck above the parallel threshold with lmp itself.)

mod common;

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
