//! `check` after a refused command carries on with the state the command would have left,
//! so that its report holds only the deck's real problems (#24): no "before simulation
//! box", "before pair_style", "no atoms existing" or "ghost atoms store velocity" errors
//! that follow from an earlier refusal.

use std::path::Path;
use std::process::Command;

/// The `error:` lines of `lmp-rs check` on `deck` (run in `dir`).
fn check_errors(dir: &Path, deck: &str) -> Vec<String> {
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["check", "-in", deck])
        .current_dir(dir)
        .output()
        .expect("lmp-rs starts");
    assert_eq!(out.status.code(), Some(2), "{deck} should be refused");
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .filter_map(|l| l.strip_prefix("error: "))
        .map(str::to_string)
        .collect()
}

/// Each deck holds one refused line (the last, two); the lines after it need what it
/// would have made.
#[test]
fn one_refusal_gives_one_error() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "comm_modify keeps vel yes when it refuses mode multi (LAMMPS's words: \
             multi needs multi lists)",
            "atom_style sphere\nboundary p p f\ncomm_modify mode multi vel yes\n\
             region b block 0 4 0 4 0 4\ncreate_box 1 b\ncreate_atoms 1 single 1 1 1\n\
             pair_style granular\n\
             pair_coeff * * hooke 1000 50 tangential linear_history 1000 1 0.5\nrun 0\n",
            &["Cannot use comm mode 'multi' without 'multi' style neighbor lists"],
        ),
        (
            "a create_atoms keyword lmp-rs lacks still creates the atoms",
            "atom_style sphere\nlattice sc 1.0\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n\
             create_atoms 1 box subset 5 1234\nset type 1 diameter 0.5\n\
             velocity all create 1.0 4928459\n",
            &["create_atoms keyword subset is not supported by lmp-rs yet"],
        ),
        (
            "the pair_coeff lines of a refused pair style are not errors of their own",
            "atom_style sphere\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n\
             pair_style colloid 2.5\npair_coeff * * 144 1 0 0\npair_coeff 1 1 144 1 0 0\n",
            &["Pair style colloid is not supported by lmp-rs yet"],
        ),
        (
            "a triclinic data file still gives the box and the atoms",
            "atom_style sphere\nread_data data.tri\nset type 1 diameter 0.5\n\
             pair_style granular\n\
             pair_coeff * * hooke 1000 50 tangential linear_history 1000 1 0.5\n",
            &["Invalid data file data.tri: line 9: triclinic boxes are not supported by lmp-rs yet"],
        ),
        (
            "a refused neighbor style keeps its skin; comm mode multi is then the \
             unsupported feature, not an error",
            "atom_style sphere\nneighbor 0.2 multi/old\ncomm_modify mode multi/old vel yes\n\
             region b block 0 4 0 4 0 4\ncreate_box 1 b\ncreate_atoms 1 single 1 1 1\n\
             pair_style granular\n\
             pair_coeff * * hooke 1000 50 tangential linear_history 1000 1 0.5\nrun 0\n",
            &[
                "neighbor style multi/old is not supported yet (use bin)",
                "comm_modify mode multi/old is not supported by lmp-rs yet",
            ],
        ),
    ];
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(
        dir.path().join("data.tri"),
        "tilted box\n\n2 atoms\n1 atom types\n\n0 4 xlo xhi\n0 4 ylo yhi\n0 4 zlo zhi\n\
         0 0 0 xy xz yz\n\nAtoms # sphere\n\n1 1 1 1 1 1 1\n2 1 1 1 3 3 3\n",
    )
    .expect("write data file");
    for (k, (what, deck, expected)) in cases.iter().enumerate() {
        let name = format!("in.case{k}");
        std::fs::write(dir.path().join(&name), deck).expect("write deck");
        assert_eq!(check_errors(dir.path(), &name), *expected, "{what}");
    }
}

/// LAMMPS's granregion.funnel example as Debian ships it: once reported only the features
/// lmp-rs lacked (there were 13 errors, half of them knock-ons); with neighbor multi and
/// comm_modify mode multi (#20) `check` accepts it.
#[test]
fn funnel_passes_check() {
    let dir = Path::new("/usr/share/lammps/examples/granregion");
    assert!(
        dir.join("in.granregion.funnel").exists(),
        "Debian's lammps-examples is required (tools/test installs it)"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["check", "-in", "in.granregion.funnel"])
        .current_dir(dir)
        .output()
        .expect("lmp-rs starts");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
