//! compute chunk/atom, fix ave/chunk and fix ave/atom against Debian's lmp 2021 (and the
//! 2025 binary under `-lammps 2025`): the files fix ave/chunk writes, per-atom dumps of the
//! chunk IDs and of fix ave/atom, and thermo rows, byte for byte, on a sheared 2-d pack
//! between particle walls, a 3-d gas, a 2-d pour (atoms appear, units lattice, bound) and a
//! shrink-wrapped 3-d compression (bins laid out every time, reduced units); and the error
//! messages.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use crate::support::{lmp_2025, repo, require, LMP, LMP_RS};

/// A deck of lammps_decks/ without its outputs and runs.
pub(super) fn base(deck: &str) -> String {
    let text = std::fs::read_to_string(repo().join(deck)).expect("deck");
    text.lines()
        .filter(|l| {
            !["dump", "thermo", "run", "compute", "write_dump"]
                .iter()
                .any(|p| l.starts_with(p))
        })
        .map(|l| format!("{l}\n"))
        .collect()
}

pub(super) struct Run {
    pub code: Option<i32>,
    pub log: String,
    pub stderr: String,
    pub files: BTreeMap<String, String>,
}

pub(super) fn run(program: &str, args: &[&str], deck: &str) -> Run {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("in.deck"), deck).expect("deck");
    let out = Command::new(program)
        .args(args)
        .args(["-in", "in.deck", "-log", "log.run", "-screen", "none"])
        .current_dir(dir.path())
        .env("OMP_NUM_THREADS", "1")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    let mut files = BTreeMap::new();
    for e in std::fs::read_dir(dir.path()).expect("dir").flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.ends_with(".txt") || name.starts_with("dump") {
            files.insert(name, std::fs::read_to_string(e.path()).expect("file"));
        }
    }
    Run {
        code: out.status.code(),
        log: std::fs::read_to_string(dir.path().join("log.run")).unwrap_or_default(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        files,
    }
}

/// Thermo rows (header to the line before "Loop time").
fn thermo_lines(log: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut inside = false;
    for l in log.lines() {
        if l.trim_start().starts_with("Step") {
            inside = true;
        } else if l.starts_with("Loop time") {
            inside = false;
        }
        if inside {
            out.push(l);
        }
    }
    out
}

/// The deck under lmp (or the 2025 binary) and lmp-rs: every .txt and dump file equal.
pub(super) fn same(deck: &str, v2025: bool) -> (Run, Run) {
    let lmp = if v2025 {
        let p = lmp_2025();
        require(
            &p.to_string_lossy(),
            "LAMMPS 2025 (tools/lammps-2025 installs it)",
        );
        p.to_string_lossy().into_owned()
    } else {
        LMP.to_string()
    };
    let theirs = run(&lmp, &[], deck);
    assert_eq!(theirs.code, Some(0), "LAMMPS failed:\n{}", theirs.log);
    let args: &[&str] = if v2025 { &["-lammps", "2025"] } else { &[] };
    let ours = run(LMP_RS, args, deck);
    assert_eq!(ours.code, Some(0), "lmp-rs failed:\n{}", ours.stderr);
    assert_eq!(thermo_lines(&ours.log), thermo_lines(&theirs.log), "thermo");
    assert!(!theirs.files.is_empty(), "{:?}", theirs.files.keys());
    assert_eq!(
        ours.files.keys().collect::<Vec<_>>(),
        theirs.files.keys().collect::<Vec<_>>()
    );
    for (name, text) in &theirs.files {
        assert!(text.lines().count() > 10, "{name} is too short:\n{text}");
        assert_eq!(&ours.files[name], text, "{name}");
    }
    (theirs, ours)
}

/// Velocity, density, temperature and mass profiles across a sheared 2-d pack.
const SHEAR: &str = "\
compute cc all chunk/atom bin/1d y lower 0.007 units box
fix ac all ave/chunk 100 5 1000 cc vx vy density/mass temp mass density/number file prof.txt
compute c2 bulk chunk/atom bin/2d x center 0.013 y 0.01 0.009 units box discard no
fix ac2 bulk ave/chunk 50 3 500 c2 vx fx norm sample ave running file prof2.txt format %.17g
compute c3 all chunk/atom bin/1d x upper 0.011 units box region inner
fix ac3 all ave/chunk 250 2 500 c3 vx vy ave window 3 norm none file prof3.txt title1 \"# mine\" title3 \"# rows\"
dump d all custom 500 dump.chunks id c_cc c_c2 c_c3
dump_modify d sort id
thermo 500
thermo_style custom step ke c_cc c_c2 c_c3
thermo_modify format float %.17g
run 3000
";

/// The shear deck without its thermo settings and runs (for decks that add their own).
fn shear_setup() -> String {
    shear_deck()
        .lines()
        .filter(|l| !l.starts_with("thermo") && !l.starts_with("run"))
        .map(|l| format!("{l}\n"))
        .collect()
}

fn shear_deck() -> String {
    let region = "region inner block 0.0 0.06 0.01 0.05 -1 1 units box\n";
    format!(
        "{}{region}{SHEAR}",
        base("lammps_decks/physics/in.shear_newton_true")
    )
}

#[test]
fn shear_profiles_match_lmp() {
    same(&shear_deck(), false);
}

#[test]
fn shear_profiles_match_lammps_2025() {
    // 2025 prints a block's total count in shortest digits (§12): ave running shows it
    same(&shear_deck(), true);
}

/// fix ave/chunk's global array read by equal-style variables (f_ID[i][j]): counts,
/// coordinates, values, rows past the chunks (0) and a compressed chunk's columns.
#[test]
fn ave_chunk_array_in_variables_matches_lmp() {
    let tail = "\
compute cl all chunk/atom bin/2d x 0.001 0.007 y lower 0.0075 units box compress yes discard yes
fix acl all ave/chunk 25 1 500 cl vx density/mass
variable a1 equal f_ac[2][1]
variable a2 equal f_ac[3][3]
variable a3 equal f_ac[8][4]
variable a4 equal f_ac2[5][4]
variable a5 equal f_acl[3][1]
variable a6 equal f_acl[3][2]
variable a7 equal f_acl[4][5]
variable a8 equal f_ac[20][2]
thermo_style custom step v_a1 v_a2 v_a3 v_a4 v_a5 v_a6 v_a7 v_a8
thermo_modify format float %.17g
thermo 1000
run 3000
";
    let head = shear_setup();
    let (theirs, _) = same(&format!("{head}{tail}"), false);
    assert!(thermo_lines(&theirs.log).len() == 5, "{}", theirs.log);
}

/// fix ave/chunk's global array as thermo columns (f_ID[i][j]): a coordinate, the count,
/// values, a row past the chunks, a compressed chunk's columns, and `norm yes` (the array
/// is intensive, so nothing is divided).
#[test]
fn ave_chunk_array_in_thermo_matches_lmp() {
    let tail = "\
compute cl all chunk/atom bin/2d x 0.001 0.007 y lower 0.0075 units box compress yes discard yes
fix acl all ave/chunk 25 1 500 cl vx density/mass
thermo_style custom step f_ac[2][1] f_ac[3][2] f_ac[3][3] f_ac[8][4] f_ac[30][2] f_acl[3][1] f_acl[3][2] f_acl[4][5]
thermo_modify format float %.17g norm yes
thermo 1000
run 3000
";
    let head = shear_setup();
    let (theirs, _) = same(&format!("{head}{tail}"), false);
    let rows = thermo_lines(&theirs.log);
    assert_eq!(rows.len(), 5, "{}", theirs.log);
    // the averages are not all zero: the columns carry the array
    assert!(rows[4]
        .split_whitespace()
        .skip(1)
        .any(|v| v.parse::<f64>().unwrap_or(0.0) != 0.0));
}

/// bin/3d with each origin, reduced units, compress with bounds, type chunks, ave/atom,
/// per-atom compute and variable inputs, and f_ inputs from ave/atom.
const GAS3D: &str = "\
compute c3 all chunk/atom bin/3d x lower 0.01 y center 0.013 z upper 0.011 units box
fix a3 all ave/chunk 20 4 200 c3 vx vy vz temp density/number file p3.txt ave window 3
compute cr all chunk/atom bin/1d z 0.5 0.15 units reduced
fix ar all ave/chunk 50 2 100 cr vz fz mass norm none file pr.txt format \" %.17g\"
compute cl all chunk/atom bin/2d x 0.001 0.007 y lower 0.0075 units box compress yes discard yes bound x 0.004 0.03
fix acl all ave/chunk 25 1 100 cl vx density/mass file pcl.txt norm sample format \" %.15g\"
compute ct all chunk/atom type
fix at all ave/chunk 10 10 100 ct vx vy temp file pt.txt adof 2 cdof 1
variable ke atom 0.5*mass*(vx*vx+vy*vy+vz*vz)
compute s all stress/atom NULL virial
fix aa all ave/atom 10 5 100 x vx c_s[1] v_ke
fix av all ave/chunk 100 1 100 c3 c_s[2] v_ke f_aa[2] f_aa[4] file pv.txt format \" %.17g\"
dump d all custom 100 dump.out id x y z c_c3 c_cr c_cl f_aa[1] f_aa[2] f_aa[3] f_aa[4]
dump_modify d format float %.17g sort id
thermo 100
thermo_style custom step ke c_c3 c_cr c_cl c_ct
thermo_modify format float %.17g
run 1000
";

#[test]
fn gas3d_bins_types_and_ave_atom_match_lmp() {
    let deck = format!(
        "{}{GAS3D}",
        base("lammps_decks/physics/in.gas3d_newton_true")
    );
    same(&deck, false);
}

#[test]
fn gas3d_bins_types_and_ave_atom_match_lammps_2025() {
    let deck = format!(
        "{}{GAS3D}",
        base("lammps_decks/physics/in.gas3d_newton_true")
    );
    same(&deck, true);
}

/// A 2-d pour: atoms appear during the averaging, lattice units, `bound` with the lower
/// face clamped and `nchunk` given.
#[test]
fn pour_profiles_with_lattice_units_match_lmp() {
    let tail = "\
compute cy all chunk/atom bin/1d y lower 2.0 discard mixed bound y 1.0 upper
fix ay all ave/chunk 100 5 500 cy vx vy density/mass density/number temp file py.txt ave running
compute cyl all chunk/atom bin/2d x lower 5 y 3.0 4 units lattice
lattice sq 2.0
compute cyl2 all chunk/atom bin/2d x lower 5 y 3.0 4 units lattice nchunk every
fix ay2 all ave/chunk 250 2 500 cyl2 vy mass file py2.txt
fix ay3 all ave/chunk 500 1 500 cyl mass file py3.txt
fix aa all ave/atom 50 4 500 y vy
dump d all custom 500 dump.pour id f_aa[1] f_aa[2] c_cy c_cyl
dump_modify d sort id format float %.17g
run 3000
";
    let text =
        std::fs::read_to_string(repo().join("lammps_decks/physics/in.pour_2d")).expect("deck");
    let head: String = text
        .lines()
        .filter(|l| !l.starts_with("run") && !l.starts_with("dump"))
        .map(|l| format!("{l}\n"))
        .collect();
    same(&format!("{head}{tail}"), false);
}

/// A shrink-wrapped top face: bins are laid out again at every epoch, and reduced bins
/// change volume under an `ave running` lock.
fn shrink_deck() -> String {
    let text =
        std::fs::read_to_string(repo().join("lammps_decks/in.compress3d_shrink")).expect("deck");
    let mut out = String::new();
    for l in text.lines() {
        if l.starts_with("write_dump") {
            continue;
        }
        let l = l
            .replace("settle_steps index 1000", "settle_steps index 300")
            .replace("press_steps  index 5000", "press_steps index 1500");
        if l.starts_with("fix             integ") {
            out.push_str(
                "compute cz all chunk/atom bin/1d z lower 0.7\n\
                 fix az all ave/chunk 50 2 100 cz vz density/number file pz.txt format \" %.17g\"\n\
                 compute cz2 all chunk/atom bin/1d z center 0.9 nchunk once\n\
                 fix az2 all ave/chunk 50 1 100 cz2 vz file pz2.txt\n\
                 compute czr all chunk/atom bin/1d z 0 0.1 units reduced\n\
                 fix azr all ave/chunk 20 5 100 czr fz density/mass file pzr.txt ave running format \" %.17g\"\n\
                 dump dd all custom 100 dump.z id x y z c_cz c_czr\n\
                 dump_modify dd sort id format float %.17g\n",
            );
        }
        out.push_str(&l);
        out.push('\n');
    }
    out
}

#[test]
fn shrink_wrapped_profiles_match_lmp() {
    same(&shrink_deck(), false);
}

#[test]
fn shrink_wrapped_profiles_match_lammps_2025() {
    same(&shrink_deck(), true);
}

#[test]
fn errors_carry_lmp_words() {
    let cases = [
        (
            "fix a all ave/chunk 10 3 25 cc vx",
            "Illegal fix ave/chunk command",
        ),
        (
            "fix a all ave/chunk 10 1 20 nope vx",
            "Chunk/atom compute does not exist for fix ave/chunk",
        ),
        (
            "fix a all ave/chunk 10 1 20 k vx",
            "Fix ave/chunk does not use chunk/atom compute",
        ),
        (
            "fix a all ave/chunk 10 1 20 cc c_nope",
            "Compute ID for fix ave/chunk does not exist",
        ),
        (
            "fix a all ave/chunk 10 1 20 cc c_k",
            "Fix ave/chunk compute does not calculate per-atom values",
        ),
        (
            "fix a all ave/chunk 10 1 20 cc v_e",
            "Fix ave/chunk variable is not atom-style variable",
        ),
        (
            "fix a all ave/chunk 10 1 20 cc norm all",
            "No values in fix ave/chunk command",
        ),
        (
            "fix a all ave/chunk 10 1 20 cc vx norm some",
            "Illegal fix ave/chunk command",
        ),
        (
            "compute c2 all chunk/atom bin/1d z lower 0.01",
            "Cannot use compute chunk/atom bin z for 2d model",
        ),
        (
            "compute c2 all chunk/atom bin/1d q lower 0.01",
            "Illegal compute chunk/atom command",
        ),
        (
            "compute c2 all chunk/atom bin/1d x lower -0.01",
            "Illegal compute chunk/atom command",
        ),
        (
            "compute c2 all chunk/atom bin/2d x lower 0.01 x lower 0.02",
            "Illegal compute chunk/atom command",
        ),
        (
            "compute c2 all chunk/atom type discard mixed",
            "Compute chunk/atom without bins cannot use discard mixed",
        ),
        (
            "compute c2 all chunk/atom bin/1d x lower 0.01 region nope",
            "Region ID for compute chunk/atom does not exist",
        ),
        (
            "fix a all ave/atom 10 3 25 vx",
            "Illegal fix ave/atom command",
        ),
        (
            "fix a all ave/atom 10 1 20 c_k",
            "Fix ave/atom compute does not calculate per-atom values",
        ),
        (
            "fix a all ave/atom 10 1 20 v_nope",
            "Variable name for fix ave/atom does not exist",
        ),
        (
            "fix a all ave/chunk 10 2 20 cc vx\nfix b all ave/chunk 10 3 30 cc vy",
            "Two fix commands using same compute chunk/atom command in incompatible ways",
        ),
        (
            "fix a all ave/chunk 10 1 20 cc vx\nrun 20\nreset_timestep 5",
            "Invalid timestep reset for fix ave/chunk",
        ),
        (
            "fix a all ave/chunk 10 1 20 cc vx\nthermo_style custom step f_a[1][4]",
            "Thermo fix array is accessed out-of-range",
        ),
        (
            "fix a all ave/chunk 10 1 20 cc vx\nthermo_style custom step f_a[0][2]",
            "Thermo fix does not compute scalar",
        ),
        (
            "thermo_style custom step f_k[1][1]",
            "Could not find thermo custom fix ID",
        ),
        (
            "thermo_style custom step c_k[1][1]",
            "Thermo compute does not compute array",
        ),
        (
            "thermo_style custom step c_cc[2][1]",
            "Thermo compute does not compute array",
        ),
        (
            "thermo_style custom step v_e[1][1]",
            "Thermo custom variable is not vector-style variable",
        ),
        (
            "thermo_style custom step v_e[2]",
            "Thermo custom variable is not vector-style variable",
        ),
        (
            "fix a all ave/chunk 10 1 20 cc vx\nthermo_style custom step f_a[1][x]",
            "Unknown keyword 'f_a[1][x]' in thermo_style custom command",
        ),
        (
            "thermo_style custom step c_k[1]x",
            "Unknown keyword 'c_k[1]x' in thermo_style custom command",
        ),
    ];
    let head = base("lammps_decks/physics/in.shear_newton_true");
    for (edit, words) in cases {
        let deck = format!(
            "{head}compute k all ke\nvariable e equal 1\ncompute cc all chunk/atom bin/1d y lower 0.01 units box\n{edit}\nrun 20\n",
        );
        let theirs = run(LMP, &[], &deck);
        assert!(
            theirs.log.contains(&format!("ERROR: {words}")),
            "lmp on {edit:?}:\n{}",
            theirs.log
        );
        let ours = run(LMP_RS, &[], &deck);
        assert_eq!(ours.code, Some(2), "{edit:?}: {}", ours.stderr);
        assert!(ours.stderr.contains(words), "{edit:?}: {}", ours.stderr);
    }
    assert!(Path::new(LMP).exists());
}
