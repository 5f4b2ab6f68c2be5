//! The 2-D contact kernel (src/engine/physics/hot/twod.rs) must give the bits of the 3-D
//! specialised kernel (LMP_RS_KERNEL_3D) and of the generic kernel
//! (LMP_RS_GENERIC_KERNEL): the dislocation deck at μ_p = 0.1 (many sliding contacts),
//! with the stress computed every 20 steps (those steps use the 3-D kernel, the others
//! the 2-D one, so the history passes between them), thermo output and a %.17g final
//! dump of x, v, ω, f and τ (all components) compared.

use std::path::{Path, PathBuf};
use std::process::Command;

fn deck() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("lammps_decks/in.dislocation")
}

fn run(env: Option<&str>, threads: &str) -> (String, String) {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lmp-rs"));
    cmd.current_dir(dir.path())
        .args(["-log", "log.t", "-screen", "none", "-threads", threads]);
    for (k, v) in [
        // 4173 atoms: enough for the step to enter the thread pool with 2 threads
        ("Nx", "160"),
        ("Ny", "24"),
        ("mu", "0.1"),
        ("rate", "0.2"),
        ("relax_steps", "100"),
        ("shear_steps", "300"),
        ("thermo_every", "20"),
    ] {
        cmd.args(["-var", k, v]);
    }
    if let Some(e) = env {
        cmd.env(e, "1");
    }
    // append a full dump of every vector component after the deck's runs
    let post = dir.path().join("post.in");
    std::fs::write(
        &post,
        "write_dump all custom dump.all id x y z vx vy vz omegax omegay omegaz \
         fx fy fz tqx tqy tqz modify sort id format float %.17g\n",
    )
    .expect("write post.in");
    let input = std::fs::read_to_string(deck()).expect("deck") + "\ninclude post.in\n";
    let inp = dir.path().join("in.t");
    std::fs::write(&inp, input).expect("write deck");
    cmd.args(["-in", inp.to_str().expect("utf-8 path")]);
    let out = cmd.output().expect("run lmp-rs");
    assert!(
        out.status.success(),
        "lmp-rs failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let log = std::fs::read_to_string(dir.path().join("log.t")).expect("log");
    let thermo: String = log
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<i64>().is_ok())
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let dump = std::fs::read_to_string(dir.path().join("dump.all")).expect("dump.all");
    (thermo, dump)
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
