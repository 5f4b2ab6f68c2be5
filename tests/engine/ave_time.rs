//! fix ave/time against Debian's lmp 2021 on a colliding 2-D gas (pair gran/hooke/history,
//! so pressure has a virial part): the thermo columns that read it (f_ID, f_ID[i], through
//! a variable) and the files it writes, byte for byte, over runs with `pre no`, a fix
//! defined between runs, every averaging mode, `off`, `start`, titles and formats; and
//! its error messages.

use std::collections::BTreeMap;
use std::process::Command;

use crate::support::{repo, LMP, LMP_RS};

/// The gas deck up to its outputs.
fn gas() -> String {
    let text =
        std::fs::read_to_string(repo().join("lammps_decks/physics/in.classic_gas_hooke_history"))
            .expect("gas deck");
    text.lines()
        .filter(|l| !["dump", "thermo", "run"].iter().any(|p| l.starts_with(p)))
        .map(|l| format!("{l}\n"))
        .collect()
}

struct Run {
    code: Option<i32>,
    log: String,
    stderr: String,
    files: BTreeMap<String, String>,
}

fn run(program: &str, deck: &str) -> Run {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("in.deck"), deck).expect("deck");
    let out = Command::new(program)
        .args(["-in", "in.deck", "-log", "log.run", "-screen", "none"])
        .current_dir(dir.path())
        .env("OMP_NUM_THREADS", "1")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    let mut files = BTreeMap::new();
    for e in std::fs::read_dir(dir.path()).expect("dir").flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.ends_with(".txt") {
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

/// The thermo header and rows of every run, and printed `w=` lines.
fn thermo_lines(log: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut inside = false;
    for l in log.lines() {
        if l.starts_with("Step ") {
            inside = true;
        } else if l.starts_with("Loop time") {
            inside = false;
        }
        if inside || l.starts_with("w=") {
            out.push(l);
        }
    }
    out
}

fn same_as_lmp(tail: &str) {
    let deck = format!("{}{tail}", gas());
    let theirs = run(LMP, &deck);
    assert_eq!(theirs.code, Some(0), "lmp failed:\n{}", theirs.log);
    let ours = run(LMP_RS, &deck);
    assert_eq!(ours.code, Some(0), "lmp-rs failed:\n{}", ours.stderr);
    let (a, b) = (thermo_lines(&theirs.log), thermo_lines(&ours.log));
    assert!(a.len() > 8, "too few thermo lines: {a:?}");
    assert_eq!(b, a, "thermo");
    assert!(!theirs.files.is_empty());
    assert_eq!(
        ours.files.keys().collect::<Vec<_>>(),
        theirs.files.keys().collect::<Vec<_>>()
    );
    for (name, text) in &theirs.files {
        assert_eq!(&ours.files[name], text, "{name}");
    }
}

#[test]
fn scalar_and_vector_modes_match_lmp_in_thermo_and_files() {
    same_as_lmp(
        "\
compute p all pressure thermo_temp
compute k all ke
compute r all reduce max vx vy
variable e equal ke*2
fix a4 all ave/time 5 2 10 c_k
fix a1 all ave/time 10 5 100 c_k c_p[1] v_e c_p[*] f_a4 file a1.txt
fix a2 all ave/time 10 5 100 c_p mode vector ave running file a2.txt format %.17g
fix a3 all ave/time 20 1 20 c_k c_r[2] ave window 3 off 2 title1 \"hello there\" file a3.txt start 100
thermo_style custom step ke f_a1[1] f_a1[2] f_a2[1] f_a3[1] f_a3[2] f_a4
thermo_modify format float %.17g
thermo 100
run 500
run 200
",
    );
}

#[test]
fn windows_pre_no_and_a_fix_defined_between_runs_match_lmp() {
    same_as_lmp(
        "\
compute k all ke
compute t all temp
variable e equal c_k*2
fix a4 all ave/time 5 2 10 c_k c_t[1] c_t[4] ave window 4 off 1
fix a5 all ave/time 10 3 50 c_t mode vector ave window 2 file a5.txt title2 \"# two\" title3 \"# three\" format \" %.10e\"
variable w equal f_a4[2]*3
thermo_style custom step ke f_a4[1] f_a4[2] f_a4[3] f_a5[2] f_a5[6]
thermo_modify format float %.17g
thermo 50
run 300
fix a6 all ave/time 100 1 100 c_k v_e file a6.txt
run 200 pre no
thermo_style custom step f_a6[1] f_a6[2]
thermo 100
run 200
print \"w=${w}\"
",
    );
}

#[test]
fn errors_carry_lmp_words() {
    let cases = [
        ("fix a all ave/time 10 3 25 c_k", "Illegal fix ave/time command"),
        ("fix a all ave/time 10 1 20 c_nope", "Compute ID for fix ave/time does not exist"),
        ("fix a all ave/time 10 1 20 c_t[7]", "Fix ave/time compute vector is accessed out-of-range"),
        ("fix a all ave/time 10 1 20 c_k mode vector", "Fix ave/time compute does not calculate a vector"),
        ("fix a all ave/time 10 1 20 v_nope", "Variable name for fix ave/time does not exist"),
        ("fix a all ave/time 10 1 20 f_2", "Fix ave/time fix does not calculate a scalar"),
        ("fix a all ave/time 10 1 20 c_k off 2", "Invalid fix ave/time off column"),
        ("fix a all ave/time 10 1 20 c_k overwrite", "Illegal fix ave/time command"),
        ("fix a all ave/time 10 1 20 c_k\nthermo 15\nthermo_style custom step f_a", "Thermo and fix not computed at compatible times"),
        ("fix a all ave/time 10 1 20 c_k c_t\nthermo_style custom step f_a", "Thermo fix does not compute scalar"),
        ("fix a all ave/time 10 1 20 c_k\nthermo_style custom step f_a[1]", "Thermo fix does not compute vector"),
        ("fix a all ave/time 10 1 20 c_k\nvariable q equal f_a\nthermo_style custom step v_q\nthermo 5", "Variable q: Fix in variable not computed at a compatible time"),
        ("fix a all ave/time 10 1 20 c_k\nrun 20\nreset_timestep 5", "Invalid timestep reset for fix ave/time"),
    ];
    for (edit, words) in cases {
        let deck = format!(
            "{}compute t all temp\ncompute k all ke\n{edit}\nrun 20\n",
            gas()
        );
        let theirs = run(LMP, &deck);
        assert!(
            theirs.log.contains(&format!("ERROR: {words}")),
            "lmp on {edit:?}:\n{}",
            theirs.log
        );
        let ours = run(LMP_RS, &deck);
        assert_eq!(ours.code, Some(2), "{edit:?}: {}", ours.stderr);
        assert!(ours.stderr.contains(words), "{edit:?}: {}", ours.stderr);
    }
}
