//! Output side against Debian's lmp on static configurations (no pair style, no fixes,
//! so nothing moves in either program): thermo header and rows, the output schedule
//! over several runs, computes (ke, erotate/sphere, temp, pressure, stress/atom,
//! reduce, property/atom) and dump text, byte for byte.

use crate::support::engine as util;

use util::*;

fn static_deck(dump1: &str, dump2: &str) -> String {
    format!(
        "\
units si
dimension 2
atom_style sphere
boundary p p p
atom_modify map array
lattice hex 0.01
region box block 0 6 0 4 -0.5 0.5
create_box 2 box
create_atoms 1 box
set type 1 diameter 0.009 density 2500
set atom 1*10 type 2
velocity all set 0.3 -0.2 0 units box
set atom 5 vx 1.5 omega 0 0 20
set atom 6 vy 0.7 omega 0 0 -3
group g2 type 2
compute k all ke
compute r all erotate/sphere
compute t2 g2 temp
compute p all pressure thermo_temp
compute pv all pressure NULL virial
compute s all stress/atom NULL
compute sk g2 stress/atom NULL ke
compute red all reduce sum c_s[1] c_s[2] c_s[4]
compute mx g2 reduce max vx c_s[1]
compute av all reduce ave vy
compute mn all reduce min c_sk[2]
compute pa all property/atom mass radius id
compute rw all reduce max c_s[1*2] c_sk[*3]
thermo_style custom step elapsed elaplong dt time atoms temp ke pe etotal press pxx pyy pzz pxy pxz pyz vol lx ly lz xlo xhi ylo yhi zlo zhi epair ebond emol c_k c_r c_t2 c_p c_p[1] c_p[4] c_pv c_red[1] c_red[2] c_red[3] c_mx[1] c_mx[2] c_av c_mn xlat ylat c_rw[*] c_p[4*]
thermo 3
dump d1 all custom 4 {dump1} id type x y z vx vy mass radius diameter c_s[1] c_s[4] c_sk[2] c_pa[1] c_pa[3] omegaz ix c_sk[4*]
dump_modify d1 sort id
dump d2 g2 atom 5 {dump2}
dump_modify d2 sort id
run 10
thermo_modify format float %.17g norm yes
run 5
thermo_modify format none
thermo_modify format int %5d format 3 %10.3e
run 4 pre no
reset_timestep 100
thermo_style custom step time c_k c_red[1]
timestep 1e-3
run 2
run 105 upto
thermo 0
run 4 start 90 stop 110
"
    )
}

#[test]
fn thermo_rows_and_dumps_match_lmp_on_a_static_configuration() {
    let theirs = tempdir();
    let mine = tempdir();
    let deck_lmp = static_deck("d1.dump", "d2.dump");
    let log = run_lmp(theirs.path(), &deck_lmp);
    let deck_ours = static_deck(
        &path_str(mine.path(), "d1.dump"),
        &path_str(mine.path(), "d2.dump"),
    );
    let ours = run_ours(&deck_ours, false);
    if let Some(e) = &ours.error {
        panic!("our engine failed: {} at {:?}", e.message, e.span);
    }
    let a = thermo_block(&log);
    let b = thermo_block(&ours.screen);
    assert!(a.len() > 15, "lmp printed too few thermo lines: {a:?}");
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert_eq!(y, x, "thermo line {k} differs");
    }
    assert_eq!(a.len(), b.len(), "number of thermo lines");
    for name in ["d1.dump", "d2.dump"] {
        let t = std::fs::read_to_string(theirs.path().join(name)).expect("lmp dump");
        let o = std::fs::read_to_string(mine.path().join(name)).expect("our dump");
        let (tl, ol): (Vec<&str>, Vec<&str>) = (t.lines().collect(), o.lines().collect());
        for (k, (x, y)) in tl.iter().zip(&ol).enumerate() {
            assert_eq!(y, x, "{name} line {k} differs");
        }
        assert_eq!(tl.len(), ol.len(), "{name} line count");
    }
}

/// `Loop time of ... on 1 procs for N steps with M atoms` and the blank line after it.
#[test]
fn loop_time_line_has_lammps_layout() {
    let deck = "\
units si
atom_style sphere
region box block 0 1 0 1 0 1 units box
create_box 1 box
create_atoms 1 single 0.5 0.5 0.5 units box
run 7
";
    let ours = run_ours(deck, false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    let lines: Vec<&str> = ours.screen.lines().collect();
    let k = lines
        .iter()
        .position(|l| l.starts_with("Loop time of "))
        .expect("loop line");
    let l = lines[k];
    assert!(l.ends_with(" on 1 procs for 7 steps with 1 atoms"), "{l}");
    assert_eq!(lines.get(k + 1), Some(&""), "blank line after Loop time");
    // thermo_style one by default: header with trailing space, rows at 0 and 7
    let h = lines
        .iter()
        .position(|l| l.starts_with("Step "))
        .expect("header");
    assert_eq!(lines[h], "Step Temp E_pair E_mol TotEng Press ");
    assert!(lines[h + 1].starts_with("       0 "), "{}", lines[h + 1]);
    assert!(lines[h + 2].starts_with("       7 "), "{}", lines[h + 2]);
    assert!(lines[h - 1].starts_with("Per MPI rank memory allocation (min/avg/max) = "));
}

#[test]
fn check_mode_does_not_integrate_or_write() {
    let dir = tempdir();
    let dump = path_str(dir.path(), "never.dump");
    let deck = format!(
        "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\ncreate_box 1 box\n\
         create_atoms 1 single 0.5 0.5 0.5 units box\ndump d all custom 1 {dump} id x\nrun 10\n"
    );
    let ours = run_ours(&deck, true);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    assert!(
        !std::path::Path::new(&dump).exists(),
        "check mode wrote a dump"
    );
    assert!(!ours.screen.contains("Loop time"), "check mode ran");
    assert_eq!(
        ours.engine.world.ntimestep, 10,
        "the step counter still advances"
    );
}

#[test]
fn write_dump_matches_lmp() {
    let theirs = tempdir();
    let mine = tempdir();
    let deck = |f: &str| {
        format!(
            "units si\ndimension 2\natom_style sphere\nlattice sq 0.01\nregion box block 0 4 0 3 -0.5 0.5\n\
             create_box 2 box\ncreate_atoms 1 box\nset atom 2*5 type 2 diameter 0.004 density 1000\n\
             velocity all set 0.1 0.2 0\n\
             write_dump all custom {f} id type x y vx vy mass diameter modify sort id format float %.17g\n"
        )
    };
    run_lmp(theirs.path(), &deck("w.dump"));
    let ours = run_ours(&deck(&path_str(mine.path(), "w.dump")), false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    let t = std::fs::read_to_string(theirs.path().join("w.dump")).unwrap();
    let o = std::fs::read_to_string(mine.path().join("w.dump")).unwrap();
    assert_eq!(o, t);
    assert!(
        ours.engine.dumps.is_empty(),
        "write_dump leaves no dump behind"
    );
}

/// Thermo keywords in variables need a current compute between runs, like LAMMPS.
#[test]
fn thermo_keywords_between_runs_follow_lammps() {
    use lmp_rs::script::vars::context::EvalContext;
    let deck =
        "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\ncreate_box 1 box\n\
                create_atoms 1 single 0.5 0.5 0.5 units box\nvelocity all set 1 0 0\n";
    let mut ours = run_ours(deck, false);
    let err = ours.engine.thermo_keyword("temp").unwrap().unwrap_err();
    assert_eq!(
        err.message(),
        "Thermo keyword in variable requires thermo to use/init temp"
    );
    let dir = tempdir();
    std::fs::write(
        dir.path().join("in.deck"),
        format!("{deck}print \"$(temp)\"\n"),
    )
    .unwrap();
    let st = std::process::Command::new(LMP)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .status()
        .expect("run lmp");
    assert!(!st.success(), "lmp accepted $(temp) between runs");
    let log = std::fs::read_to_string(dir.path().join("log.lammps")).unwrap_or_default();
    assert!(log.contains("requires thermo to use/init temp"), "{log}");
    // after a run that printed temp, the value is current
    let mut after = run_ours(
        &format!("{deck}thermo_style custom step temp\nrun 0\n"),
        false,
    );
    assert!(after.error.is_none(), "{:?}", after.error);
    assert!(after.engine.thermo_keyword("temp").unwrap().is_ok());
    // a thermo style without temp: lmp refuses $(temp) even after a run
    let mut none = run_ours(&format!("{deck}thermo_style custom step\nrun 0\n"), false);
    let err = none.engine.thermo_keyword("temp").unwrap().unwrap_err();
    assert_eq!(
        err.message(),
        "Thermo keyword in variable requires thermo to use/init temp"
    );
    let dir = tempdir();
    let d2 = format!("{deck}thermo_style custom step\nrun 0\nprint \"$(temp)\"\n");
    std::fs::write(dir.path().join("in.deck"), d2).unwrap();
    let st = std::process::Command::new(LMP)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .status()
        .expect("run lmp");
    assert!(!st.success(), "lmp accepted $(temp) without temp in thermo");
}

#[test]
fn changing_units_after_timestep_warns_like_lmp() {
    let deck = "timestep 0.1\nunits si\n";
    let ours = run_ours(deck, false);
    let dir = tempdir();
    let log = run_lmp(dir.path(), deck);
    let theirs = log
        .lines()
        .find(|l| l.starts_with("WARNING: Changing timestep"))
        .expect("lmp warning");
    // LAMMPS appends the C++ source location; the message itself must match
    let theirs = theirs.split(" (src/").next().unwrap_or(theirs);
    assert!(
        ours.screen.lines().any(|l| l == theirs),
        "ours:\n{}\nlmp: {theirs}",
        ours.screen
    );
    assert_eq!(ours.engine.world.dt, 1e-8);
}

/// A dump already written at a step number is not written again at the next run's setup,
/// even across reset_timestep; `dump_modify first yes` forces the first snapshot.
#[test]
fn dump_schedule_across_reset_timestep_matches_lmp() {
    let theirs = tempdir();
    let mine = tempdir();
    let deck = |a: &str, b: &str| {
        format!(
            "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\ncreate_box 1 box\n\
             create_atoms 1 single 0.5 0.5 0.5 units box\n\
             dump a all custom 3 {a} id x\ndump b all custom 4 {b} id x\ndump_modify b first yes\n\
             run 0\nreset_timestep 0\nrun 5\nreset_timestep 3\nrun 2\nreset_timestep 7\nrun 0\n"
        )
    };
    run_lmp(theirs.path(), &deck("a.dump", "b.dump"));
    let ours = run_ours(
        &deck(
            &path_str(mine.path(), "a.dump"),
            &path_str(mine.path(), "b.dump"),
        ),
        false,
    );
    assert!(ours.error.is_none(), "{:?}", ours.error);
    for f in ["a.dump", "b.dump"] {
        let t = std::fs::read_to_string(theirs.path().join(f)).unwrap();
        let o = std::fs::read_to_string(mine.path().join(f)).unwrap();
        let steps = |s: &str| parse_dump(s).iter().map(|x| x.timestep).collect::<Vec<_>>();
        assert_eq!(steps(&o), steps(&t), "{f} steps");
        assert_eq!(o, t, "{f}");
    }
}

/// compute_modify extra/dof and dynamic/dof change temp, ke and press like in lmp.
#[test]
fn compute_modify_dof_matches_lmp() {
    let deck = "\
processors * * 1
units si
dimension 2
atom_style sphere
lattice sq 0.01
region box block 0 4 0 3 -0.5 0.5
create_box 1 box
create_atoms 1 box
set type 1 diameter 0.009 density 2500
velocity all set 0.3 -0.2 0 units box
set atom 3 vx 1.1
compute_modify thermo_temp extra/dof 0
compute t2 all temp
compute_modify t2 extra 1 dynamic/dof yes
thermo_style custom step temp ke etotal press c_t2
thermo_modify format float %.17g
run 0
";
    let dir = tempdir();
    let log = run_lmp(dir.path(), deck);
    let ours = run_ours(deck, false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    assert_eq!(thermo_block(&ours.screen), thermo_block(&log));
}

/// write_dump of a per-atom compute needs it current (invoked on this step), as in lmp.
#[test]
fn write_dump_of_a_stale_compute_is_an_error_like_lmp() {
    let base =
        "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\ncreate_box 1 box\n\
                create_atoms 1 single 0.5 0.5 0.5 units box\ncompute pa all property/atom mass\n";
    let stale = format!("{base}write_dump all custom /dev/null id c_pa\n");
    let ours = run_ours(&stale, false);
    assert_eq!(
        ours.error.map(|e| e.message),
        Some("Compute used in dump between runs is not current".to_string())
    );
    let dir = tempdir();
    std::fs::write(dir.path().join("in.deck"), &stale).unwrap();
    let st = std::process::Command::new(LMP)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .status()
        .expect("run lmp");
    assert!(!st.success());
    let log = std::fs::read_to_string(dir.path().join("log.lammps")).unwrap_or_default();
    assert!(
        log.contains("Compute used in dump between runs is not current"),
        "{log}"
    );
    // current after a run whose output used it
    let ok = format!(
        "{base}compute r all reduce sum c_pa\nthermo_style custom step c_r\nrun 0\n\
         write_dump all custom /dev/null id c_pa\n"
    );
    assert!(run_ours(&ok, false).error.is_none());
    let dir = tempdir();
    run_lmp(dir.path(), &ok);
}

/// compute temp/sphere (dof all and rotate) and thermo_modify temp, 2-d and 3-d.
#[test]
fn temp_sphere_and_thermo_modify_temp_match_lmp() {
    for (dim, lat, z) in [("2", "hex", "-0.5 0.5"), ("3", "fcc", "0 1")] {
        let deck = format!(
            "\
units si
dimension {dim}
atom_style sphere
lattice {lat} 0.01
region box block 0 3 0 3 {z}
create_box 1 box
create_atoms 1 box
set type 1 diameter 0.009 density 2500
set atom 2 diameter 0
velocity all create 1e18 4321 dist gaussian
set atom 1*5 omega 0 0 3
set atom 6*9 omega 1 -2 0.5
group some id 1:10
compute ts all temp/sphere
compute tr some temp/sphere dof rotate
compute_modify tr extra/dof 1
thermo_style custom step temp ke etotal press pxx pyy pxy c_ts c_ts[1] c_ts[4] c_tr c_tr[2]
thermo_modify temp ts format float %.17g
run 0
thermo_modify temp tr
run 0
"
        );
        let dir = tempdir();
        let log = run_lmp(dir.path(), &deck);
        let ours = run_ours(&deck, false);
        assert!(ours.error.is_none(), "{:?}", ours.error);
        assert_eq!(
            thermo_block(&ours.screen),
            thermo_block(&log),
            "dimension {dim}"
        );
        let warn = "WARNING: Temperature for thermo pressure is not for group all";
        assert!(log.contains(warn) && ours.screen.contains(warn));
    }
}
