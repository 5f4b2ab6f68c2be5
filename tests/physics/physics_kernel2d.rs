//! The 2-D contact kernel (src/engine/physics/hot/twod.rs) must give the bits of the 3-D
//! specialised kernel (LMP_RS_KERNEL_3D) and of the generic kernel
//! (LMP_RS_GENERIC_KERNEL): the dislocation deck at μ_p = 0.1 (many sliding contacts),
//! with the stress computed every 20 steps (those steps use the 3-D kernel, the others
//! the 2-D one, so the history passes between them), thermo output and a %.17g final
//! dump of x, v, ω, f and τ (all components) compared.

use crate::support::golden as common;

/// (thermo lines of the log, final dump) of one run, with the kernel switch `env` set.
fn run(env: Option<&str>, threads: &str) -> (String, String) {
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
    common::run_dislocation(&vars, threads, env, Some(post), "dump.all")
}

#[test]
fn two_d_kernel_matches_the_three_d_and_generic_kernels() {
    let (thermo, dump) = run(None, "1");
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
        let (t, d) = run(env, threads);
        assert_eq!(t, thermo, "thermo differs with {env:?}, {threads} threads");
        assert_eq!(
            d, dump,
            "final dump differs with {env:?}, {threads} threads"
        );
    }
}
