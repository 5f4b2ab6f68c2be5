//! Multi-file and compressed dumps against the real binaries: each program runs the deck in
//! its own scratch directory and every file it leaves (names and bytes, compressed ones
//! included) must be the same. `*` is the step (`dump_modify pad`, `first`, `maxfiles`,
//! write_dump); `.gz`/`.zst`/... go through the compressor each release uses.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use crate::support::{lmp_2025, require, LIGGGHTS, LMP, LMP_RS};

/// Every file `program pre... -in in.deck` leaves besides the deck and the log.
fn files_of(program: &str, pre: &[&str], deck: &str) -> BTreeMap<String, Vec<u8>> {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("in.deck"), deck).expect("deck");
    let out = Command::new(program)
        .args(pre)
        .args(["-in", "in.deck", "-log", "log.run", "-screen", "none"])
        .current_dir(dir.path())
        .env("OMP_NUM_THREADS", "1")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    let log = std::fs::read_to_string(dir.path().join("log.run")).unwrap_or_default();
    assert!(out.status.success(), "{program} failed:\n{log}");
    collect(dir.path())
}

fn collect(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut m = BTreeMap::new();
    for e in std::fs::read_dir(dir).expect("read dir").flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name != "in.deck" && name != "log.run" && e.path().is_file() {
            m.insert(name, std::fs::read(e.path()).expect("read file"));
        }
    }
    m
}

fn same_files(theirs: &BTreeMap<String, Vec<u8>>, ours: &BTreeMap<String, Vec<u8>>) {
    let names = |m: &BTreeMap<String, Vec<u8>>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(names(ours), names(theirs), "file names");
    for (name, bytes) in theirs {
        assert!(ours[name] == *bytes, "{name} differs");
    }
}

const MOVING: &str = "\
units si
atom_style sphere
atom_modify sort 0 0
region box block 0 1 0 1 0 1 units box
create_box 1 box
create_atoms 1 single 0.5 0.5 0.5 units box
create_atoms 1 single 0.25 0.5 0.5 units box
velocity all set 0.1 -0.03 0.02 units box
fix 1 all nve/sphere
timestep 0.1
";

/// LAMMPS: names with one or two `*`, pad, first, maxfiles, write_dump, undump, and the
/// compressed suffixes (`.gz` and `.zst` are both gzip in 2021; `.xz` is plain text).
fn lammps_deck() -> String {
    format!(
        "{MOVING}\
dump a all custom 3 dump.a.*.* id x
dump b all custom 4 dump.b.*.txt id x vx
dump_modify b pad 5
dump c all atom 5 dump.c*
dump_modify c first yes pad 2
dump g all custom 2 dump.g.gz id x
dump z all custom 3 dump.z.*.zst id x
dump x all custom 2 dump.x.xz id x
dump m all custom 1 dump.m.* id x
dump_modify m maxfiles 3
run 11
write_dump all custom dump.w.* id x
run 3
undump g
run 2
"
    )
}

#[test]
fn multi_file_and_compressed_dumps_match_lmp_2021_byte_for_byte() {
    let deck = lammps_deck();
    let theirs = files_of(LMP, &[], &deck);
    assert!(theirs.contains_key("dump.b.00012.txt") && theirs.contains_key("dump.m.16"));
    assert!(
        !theirs.contains_key("dump.m.13"),
        "maxfiles keeps the newest 3"
    );
    same_files(&theirs, &files_of(LMP_RS, &[], &deck));
}

#[test]
fn compressed_dumps_match_lmp_2025_which_picks_the_program_by_suffix() {
    let lmp = lmp_2025();
    let lmp = lmp.to_str().unwrap_or("");
    require(lmp, "tools/lammps-2025 installs LAMMPS 22 Jul 2025");
    let deck = format!(
        "{}dump l all custom 2 dump.l.lzma id x\ndump f all custom 2 dump.f.*.lz4 id x\n\
         dump y all custom 2 dump.y.bz2 id x\nrun 4\n",
        lammps_deck()
    );
    let theirs = files_of(lmp, &[], &deck);
    // 2025 writes .zst with zstd (magic 28 b5 2f fd), not gzip as 2021 does
    assert_eq!(theirs["dump.z.0.zst"][..4], [0x28, 0xb5, 0x2f, 0xfd]);
    same_files(&theirs, &files_of(LMP_RS, &["-lammps", "2025"], &deck));
}

#[test]
fn multi_file_dumps_match_liggghts_byte_for_byte() {
    let deck = "\
units si
atom_style granular
atom_modify map array sort 0 0
boundary p p f
newton off
communicate single vel yes
region box block -0.05 0.05 -0.05 0.05 0.0 0.1 units box
create_box 2 box
create_atoms 1 single 0.0 0.0 0.005 units box
create_atoms 1 single 0.002 0.001 0.0155 units box
set type 1 diameter 0.01 density 2500
set atom 2 vx -0.05 vz -0.1 omegax 20 omegay -30
fix m1 all property/global youngsModulus peratomtype 1e7 1e8
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.9 0.3 0.3 0.3
fix m4 all property/global coefficientFriction peratomtypepair 2 0.6 0.8 0.8 0.8
pair_style gran model hertz tangential history
pair_coeff * *
neighbor 0.01 bin
neigh_modify delay 0 every 1 check yes
timestep 2e-6
fix grav all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history primitive type 2 zplane 0.0
fix 1 all nve/sphere
dump d1 all custom 400 post/dump*.txt id type x y z vx vy vz omegax fx fz
dump_modify d1 format \"%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\" sort id
dump d2 all custom 700 dump.pad.* id x z
dump_modify d2 pad 6 first yes
dump d3 all custom 700 dump.plain.zst id vz
run 1500
run 500
";
    require(LIGGGHTS, "apt-get install liggghts");
    let run = |program: &str| {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::create_dir(dir.path().join("post")).expect("post/");
        std::fs::write(dir.path().join("in.deck"), deck).expect("deck");
        let out = Command::new(program)
            .args(["-in", "in.deck", "-log", "log.run", "-screen", "none"])
            .current_dir(dir.path())
            .output()
            .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
        assert!(out.status.success(), "{program} failed");
        let mut m = collect(&dir.path().join("post"));
        m.extend(collect(dir.path()));
        m
    };
    let theirs = run(LIGGGHTS);
    assert!(theirs.contains_key("dump1600.txt") && theirs.contains_key("dump.pad.001400"));
    // LIGGGHTS compresses nothing: its .zst is the text itself
    assert!(theirs["dump.plain.zst"].starts_with(b"ITEM: TIMESTEP"));
    same_files(&theirs, &run(LMP_RS));
    // and a .gz name is an error (Debian's liggghts was built without gzip)
    let gz = deck.replace("dump.plain.zst", "dump.gz");
    let run_gz = |program: &str| {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::create_dir(dir.path().join("post")).expect("post/");
        std::fs::write(dir.path().join("in.deck"), &gz).expect("deck");
        Command::new(program)
            .args(["-in", "in.deck", "-log", "none"])
            .current_dir(dir.path())
            .output()
            .unwrap_or_else(|e| panic!("cannot run {program}: {e}"))
    };
    assert!(
        !run_gz(LIGGGHTS).status.success(),
        "liggghts wrote a .gz dump"
    );
    let ours = run_gz(LMP_RS);
    let err = String::from_utf8_lossy(&ours.stderr);
    assert_eq!(ours.status.code(), Some(2), "{err}");
    assert!(err.contains("Cannot open gzipped file"), "{err}");
}

#[test]
fn per_processor_and_binary_dump_names_are_refused_with_the_reason() {
    let run = |name: &str| {
        let deck = format!("{MOVING}dump d all custom 1 {name} id x\nrun 1\n");
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join("in.deck"), deck).expect("deck");
        let out = Command::new(LMP_RS)
            .args(["-in", "in.deck", "-log", "none", "-screen", "none"])
            .current_dir(dir.path())
            .output()
            .expect("run lmp-rs");
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, err) = run("dump.%.txt");
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("one file per MPI process") && err.contains("LAMMPS writes dump.0.txt"),
        "{err}"
    );
    let (code, err) = run("dump.bin");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("Binary dump files"), "{err}");
}
