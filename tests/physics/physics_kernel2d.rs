//! The 2-D contact kernel (src/engine/physics/kernel/twod.rs) must give the bits of the 3-D
//! specialised kernel (LMP_RS_KERNEL_3D) and of the generic kernel
//! (LMP_RS_GENERIC_KERNEL): the dislocation deck at μ_p = 0.1 (many sliding contacts),
//! with the stress computed every 20 steps (those steps use the 3-D kernel, the others
//! the 2-D one, so the history passes between them), thermo output and a %.17g final
//! dump of x, v, ω, f and τ (all components) compared. Under `-lammps 2021` and, with
//! the kernels' 2025 operation orders (kernel/orders.rs), under `-lammps 2025`, whose
//! generic law reproduces the 2025 goldens.

use crate::support::golden as common;

/// (thermo lines of the log, final dump) of one run under `release`, with the kernel
/// switch `env` set.
fn run(release: &str, env: Option<&str>, threads: &str) -> (String, String) {
    // 4173 atoms: enough for the step to enter the thread pool with 2 threads
    let vars = [
        ("Nx", "160"),
        ("Ny", "24"),
        ("mu", "0.1"),
        ("rate", "0.2"),
        ("relax_steps", "100"),
        ("shear_steps", "300"),
        ("thermo_every", "20"),
    ];
    // a full dump of every vector component after the deck's runs
    let post = "write_dump all custom dump.all id x y z vx vy vz omegax omegay omegaz \
                fx fy fz tqx tqy tqz modify sort id format float %.17g\n";
    common::run_dislocation_as(release, &vars, threads, env, Some(post), "dump.all")
}

/// The default (2-D) kernel's thermo rows and dump under `release`, after checking that
/// the 3-D kernel, the generic kernel and two threads give the same.
fn kernels_agree(release: &str) -> (String, String) {
    let (thermo, dump) = run(release, None, "1");
    assert!(
        thermo.lines().count() > 10,
        "thermo output missing:\n{thermo}"
    );
    assert!(dump.lines().count() > 1000, "dump too short");
    for (env, threads) in [
        (Some("LMP_RS_KERNEL_3D"), "1"),
        (Some("LMP_RS_GENERIC_KERNEL"), "1"),
        (None, "2"),
    ] {
        let (t, d) = run(release, env, threads);
        assert_eq!(
            t, thermo,
            "-lammps {release}: thermo differs with {env:?}, {threads} threads"
        );
        assert_eq!(
            d, dump,
            "-lammps {release}: final dump differs with {env:?}, {threads} threads"
        );
    }
    (thermo, dump)
}

#[test]
fn two_d_kernel_matches_the_three_d_and_generic_kernels() {
    kernels_agree("2021");
}

/// Under 2025 the kernels follow 2025's orders (F_ne = (k·a)·δ, Tsuji η from F_ne/δ, the
/// Coulomb cap's scale factor), and the run really differs from 2021's: a kernel left in
/// 2021's orders would fail the comparison with the generic law.
#[test]
fn kernels_match_the_generic_law_under_lammps_2025() {
    let (thermo, dump) = kernels_agree("2025");
    let (thermo21, dump21) = run("2021", None, "1");
    assert_ne!(thermo, thermo21, "2025 and 2021 thermo rows are equal");
    assert_ne!(dump, dump21, "2025 and 2021 dumps are equal");
}
