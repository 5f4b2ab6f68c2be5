//! Every command that needs a box stops, before one is defined, with LAMMPS's
//! "X command before simulation box is defined" (World::domain_or_err) at the command's
//! name, exit 2; the wording is checked against Debian's lmp run on the same deck.

use std::process::Command;

/// (command line, its name in the message). Not `dump`: lmp 2021 accepts a dump before
/// the box and writes it once there is one (the last test).
const CASES: &[(&str, &str)] = &[
    ("change_box all x final 0 1", "Change_box"),
    ("delete_atoms group all", "Delete_atoms"),
    ("displace_atoms all move 0 0 0", "Displace_atoms"),
    ("balance 1.0 shift x 10 1.1", "Balance"),
    ("thermo_style one", "Thermo_style"),
    ("create_atoms 1 single 0 0 0", "Create_atoms"),
    ("group g type 1", "Group"),
    ("set type 1 mass 1", "Set"),
    ("velocity all set 0 0 0", "Velocity"),
    ("write_data d.data", "Write_data"),
    ("write_restart r.rst", "Write_restart"),
    ("pair_coeff * *", "Pair_coeff"),
    ("fix p all pour 10 1 4767 region r", "Fix"),
];

#[test]
fn commands_before_the_box_fail_as_in_lammps() {
    for &(line, what) in CASES {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("in.t"),
            format!("units si\natom_style sphere\n{line}\n"),
        )
        .unwrap();
        let msg = format!("{what} command before simulation box is defined");
        let ours = Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
            .args(["-in", "in.t", "-log", "none"])
            .current_dir(dir.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&ours.stderr);
        assert_eq!(ours.status.code(), Some(2), "{line}: {err}");
        assert!(
            err.contains(&format!("error: {msg}\n  --> in.t:3:1\n")),
            "{line}: {err}"
        );
        let lmp = Command::new(crate::support::LMP)
            .args(["-in", "in.t", "-log", "none"])
            .current_dir(dir.path())
            .output()
            .expect("Debian's lmp is required (apt-get install lammps)");
        let out = String::from_utf8_lossy(&lmp.stdout) + String::from_utf8_lossy(&lmp.stderr);
        assert!(
            out.contains(&format!("ERROR: {msg} (")),
            "{line}: lmp printed:\n{out}"
        );
    }
}

#[test]
fn a_dump_defined_before_the_box_is_written_as_lmp_writes_it() {
    let deck = "units si\natom_style sphere\ndimension 2\n\
        dump d all custom 10 dump.t id x y vx\n\
        dump_modify d format float %.17g\n\
        region box block 0 1 0 1 -0.5 0.5 units box\ncreate_box 1 box\n\
        create_atoms 1 single 0.5 0.5 0 units box\nset atom 1 diameter 0.1 density 1\n\
        velocity all set 0.3 0 0 units box\nfix 1 all nve/sphere\nfix 2 all enforce2d\n\
        run 20\n";
    let run = |exe: &str| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.t"), deck).unwrap();
        let out = Command::new(exe)
            .args(["-in", "in.t", "-log", "none", "-screen", "none"])
            .current_dir(dir.path())
            .output()
            .unwrap_or_else(|e| panic!("run {exe}: {e}"));
        assert!(
            out.status.success(),
            "{exe}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(dir.path().join("dump.t")).unwrap_or_default()
    };
    let ours = run(env!("CARGO_BIN_EXE_lmp-rs"));
    assert_eq!(ours.matches("ITEM: TIMESTEP").count(), 3, "{ours}");
    assert_eq!(ours, run(crate::support::LMP));
}
