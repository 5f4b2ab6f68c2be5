//! LIGGGHTS insertion decks that Debian's liggghts 3.8.0 refuses are refused by lmp-rs
//! with the same words, exit code 2 and the place in the deck. Each expected text was
//! copied from the binary's `ERROR:` line for lammps_decks/liggghts/in.insert_pack with
//! the one edit shown (liggghts appends its source file and line, lmp-rs the deck's).

use std::path::PathBuf;

/// Run lmp-rs on in.insert_pack with `from` replaced by `to`; (exit code, stderr).
fn run_edited(from: &str, to: &str) -> (Option<i32>, String) {
    run_edited_deck("in.insert_pack", from, to)
}

/// The same on lammps_decks/liggghts/`name`.
fn run_edited_deck(name: &str, from: &str, to: &str) -> (Option<i32>, String) {
    let deck = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("lammps_decks/liggghts")
        .join(name);
    let text = std::fs::read_to_string(&deck).expect("deck");
    assert!(text.contains(from), "edit anchor {from:?} not in the deck");
    let tmp = tempfile::tempdir().expect("tempdir");
    let path = tmp.path().join("in.edited");
    std::fs::write(&path, text.replacen(from, to, 1)).expect("write deck");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-in", path.to_str().expect("utf-8 path")])
        .args(["-var", "steps", "10", "-screen", "none", "-log", "none"])
        .current_dir(tmp.path())
        .output()
        .expect("run lmp-rs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Refused with `message`, exit 2, pointing at `in.edited:LINE:` (the offending word's
/// line of a continued command; the command's first line for the run-time checks).
fn refused(from: &str, to: &str, message: &str, line: usize) {
    refused_in("in.insert_pack", from, to, message, line)
}

fn refused_in(deck: &str, from: &str, to: &str, message: &str, line: usize) {
    let (code, stderr) = run_edited_deck(deck, from, to);
    assert_eq!(code, Some(2), "exit code for {from:?} -> {to:?}:\n{stderr}");
    assert!(
        stderr.contains(message),
        "expected {message:?} in:\n{stderr}"
    );
    let place = format!("in.edited:{line}:");
    assert!(stderr.contains(&place), "expected {place} in:\n{stderr}");
}

const PTS1: &str = "radius constant 0.0025";
/// The first line of the `vel constant` insert command.
const INS: &str = "fix ins all insert/pack seed 32452867 distributiontemplate pdd vel constant";

/// The 1-based line of lammps_decks/liggghts/`deck` that starts with `start` (so the
/// expected places follow the deck's edits).
fn line_in(deck: &str, start: &str) -> usize {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("lammps_decks/liggghts")
        .join(deck);
    let text = std::fs::read_to_string(path).expect("deck");
    1 + text
        .lines()
        .position(|l| l.starts_with(start))
        .unwrap_or_else(|| panic!("no line starting with {start:?} in {deck}"))
}

fn line(start: &str) -> usize {
    line_in("in.insert_pack", start)
}

#[test]
fn unedited_deck_runs() {
    let (code, stderr) = run_edited("run ${steps}", "run ${steps}");
    assert_eq!(code, Some(0), "{stderr}");
}

#[test]
fn radius_random_styles_other_than_constant_refused() {
    for style in [
        "uniform 0.002 0.003",
        "gaussian 0.0025 0.0001",
        "lognormal 1 2",
    ] {
        refused(
            PTS1,
            &format!("radius {style}"),
            "Fix particletemplate/sphere (id pts1): invalid radius random style",
            line("fix pts1 "),
        );
    }
}

#[test]
fn density_random_styles_other_than_constant_refused() {
    refused(
        "density constant 2500",
        "density uniform 2000 2500",
        "Fix particletemplate/sphere (id pts1): invalid density random style",
        line("fix pts1 "),
    );
}

#[test]
fn template_unknown_keyword_refused() {
    refused(
        PTS1,
        "radius constant 0.0025 foo bar",
        "Fix particletemplate/sphere (id pts1): unrecognized keyword",
        line("fix pts1 "),
    );
}

#[test]
fn too_small_template_volume_refused() {
    refused(
        "radius constant ${r2} volume_limit 1e-14",
        "radius constant 0.00001",
        "Fix particletemplate/sphere (id pts2): Volume expectancy too small. Change 'volume_limit' if you are sure you know what you're doing",
        line("fix pdd "),
    );
}

#[test]
fn seeds_must_be_primes_above_10000() {
    refused(
        "particletemplate/sphere 15485863",
        "particletemplate/sphere 15485862",
        "Random number generation: It is required that the random seed value is > 10000 and a prime number.\nThe random seed used was 15485862",
        line("fix pts1 "),
    );
}

#[test]
fn a_template_used_twice_refused() {
    refused(
        "pts2 0.7",
        "pts1 0.7",
        "Fix particledistribution/discrete (id pdd): cannot use the same template twice",
        line("fix pdd "),
    );
}

#[test]
fn insert_pack_keyword_checks() {
    refused(
        "ntry_mc 10000\njump SELF vel_done",
        "ntry_mc 100\njump SELF vel_done",
        "Fix insert/pack (id ins): ntry_mc must be > 1000",
        line(INS) + 2,
    );
    refused(
        "vel constant 0.0 0.0 -0.5",
        "vel foo 0.0 0.0 -0.5",
        "Fix insert/pack (id ins): expecting keyword 'constant' or 'uniform' or 'gaussian' after keyword 'vel'",
        line(INS),
    );
    refused(
        "omega constant 0.0 5.0 0.0 insert_every ${every} overlapcheck ${olap} all_in ${allin} &\n    random_distribute ${split} orientation ${orient} ${target} ${amount} region ins ntry_mc 10000\njump SELF vel_done\nlabel vel_uniform",
        "omega uniform 0.0 5.0 0.0 insert_every ${every} overlapcheck ${olap} all_in ${allin} &\n    random_distribute ${split} orientation ${orient} ${target} ${amount} region ins ntry_mc 10000\njump SELF vel_done\nlabel vel_uniform",
        "Fix insert/pack (id ins): expecting keyword 'constant' after keyword 'omega'",
        line(INS) + 1,
    );
    // FixInsert's keywords come first: one after insert/pack's own is unknown to it
    refused(
        "region ins ntry_mc 10000\njump SELF vel_done",
        "region ins ntry_mc 10000 vel constant 0 0 0\njump SELF vel_done",
        "Fix insert/pack (id ins): unknown keyword",
        line(INS) + 2,
    );
}

#[test]
fn insert_pack_setup_checks_at_the_run() {
    // checked by FixInsert::setup at the first run, pointing at the fix
    refused(
        " region ins ntry_mc 10000\njump SELF vel_done",
        " ntry_mc 10000\njump SELF vel_done",
        "Fix insert/pack (id ins): must define an insertion region",
        line(INS),
    );
    refused(
        "omega constant 0.0 5.0 0.0 insert_every ${every} overlapcheck ${olap} all_in ${allin} &\n    random_distribute ${split} orientation ${orient} ${target} ${amount} region ins ntry_mc 10000\njump SELF vel_done\nlabel vel_uniform",
        "omega constant 0.0 5.0 0.0 overlapcheck ${olap} all_in ${allin} &\n    random_distribute ${split} orientation ${orient} ${target} ${amount} region ins ntry_mc 10000\njump SELF vel_done\nlabel vel_uniform",
        "Fix insert/pack (id ins): must define 'insert_every'",
        line(INS),
    );
    refused(
        "${target} ${amount} region ins ntry_mc 10000\njump SELF vel_done\nlabel vel_uniform",
        "particles_in_region 10 mass_in_region 0.1 region ins ntry_mc 10000\njump SELF vel_done\nlabel vel_uniform",
        "Fix insert/pack (id ins): must define exactly one keyword out of 'volumefraction_region', 'particles_in_region', and 'mass_in_region'",
        line(INS),
    );
}

/// `emit --dialect liggghts` writes the insertion commands back (jumps and variables
/// resolved, continued lines joined) and Debian's liggghts, run on the emitted deck,
/// writes the golden's dump byte for byte.
#[test]
fn emitted_insertion_decks_run_the_same_in_liggghts() {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    for case in ["liggghts_insert_pack", "liggghts_insert_pack_allin_no"] {
        let gold_dir = repo.join("golden").join(case);
        let meta: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(gold_dir.join("meta.json")).unwrap())
                .unwrap();
        let words: Vec<String> = meta["command"]
            .as_str()
            .unwrap()
            .split_whitespace()
            .map(str::to_string)
            .collect();
        // liggghts -in DECK -var ... -log log.liggghts -screen /dev/null
        let vars: Vec<&String> = words[3..]
            .iter()
            .take_while(|w| w.as_str() != "-log")
            .collect();
        let tmp = tempfile::tempdir().unwrap();
        let emit = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
            .args(["emit", "--dialect", "liggghts", "-in"])
            .arg(repo.join(&words[2]))
            .args(&vars)
            .args(["-o", "out"])
            .current_dir(tmp.path())
            .output()
            .unwrap();
        assert!(
            emit.status.success(),
            "{case}: {}",
            String::from_utf8_lossy(&emit.stderr)
        );
        let out = tmp.path().join("out");
        let deck = std::fs::read_to_string(out.join("in.liggghts")).unwrap();
        for style in [
            "particletemplate/sphere",
            "particledistribution/discrete",
            "insert/pack",
        ] {
            assert!(deck.contains(style), "{case}: emitted deck lacks {style}");
        }
        // liggghts 3.8.0 crashes under -screen none once a region's generator is reset
        let lig = std::process::Command::new(crate::support::LIGGGHTS)
            .args(["-in", "in.liggghts", "-log", "none", "-screen", "/dev/null"])
            .current_dir(&out)
            .output()
            .expect("Debian's liggghts is required (apt-get install liggghts)");
        assert!(
            lig.status.success(),
            "{case}: liggghts failed on the emitted deck"
        );
        let ours = std::fs::read(out.join("dump.insert")).unwrap();
        let gold = std::fs::read(gold_dir.join("dump.insert")).unwrap();
        assert!(!gold.is_empty());
        assert!(ours == gold, "{case}: dump differs from the golden");
    }
}

#[test]
fn insert_rate_region_checks() {
    let deck = "in.insert_rate";
    let (code, stderr) = run_edited_deck(deck, "run ${steps}", "run ${steps}");
    assert_eq!(code, Some(0), "{stderr}");
    refused_in(
        deck,
        "insert_every ${every}",
        "insert_every once",
        "Fix insert/rate/region (id ins): must not define 'particlerate' or 'massrate' for 'insert_every' = 0",
        line_in(deck, "fix ins "),
    );
    refused_in(
        deck,
        "${total} ${amount} ",
        "",
        "Fix insert/rate/region (id ins): must define either 'nparticles' or 'mass'",
        line_in(deck, "fix ins "),
    );
    refused_in(
        deck,
        "${ratekw} ${rate} ",
        "",
        "Fix insert/rate/region (id ins): must define either 'massrate' or 'particlerate'",
        line_in(deck, "fix ins "),
    );
    refused_in(
        deck,
        "region ins ntry_mc 10000",
        "region ins ntry_mc 10000 foo 1",
        "Fix insert/rate/region (id ins): unknown keyword or wrong keyword order",
        line_in(deck, "fix ins ") + 2,
    );
}

/// fix check/timestep/gran with `error yes` stops the run at its first check with
/// LIGGGHTS's words.
#[test]
fn check_timestep_gran_error_yes() {
    refused_in(
        "in.insert_rate",
        "check/timestep/gran 500 ${frac_r} ${frac_h} warn ${tswarn}",
        "check/timestep/gran 5 ${frac_r} ${frac_h} warn ${tswarn} error yes",
        "Fix check/timestep/gran (id ts): time-step is 9.234152 % of rayleigh time",
        line_in("in.insert_rate", "fix ts "),
    );
}

/// Run `program` with `args` in `dir`; panics with its stderr when it fails.
fn run_in(dir: &std::path::Path, program: &str, args: &[&str]) {
    let out = std::process::Command::new(program)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("{program}: {e} (Debian's liggghts: apt-get install liggghts)"));
    assert!(
        out.status.success(),
        "{program} {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// write_restart / read_restart keeps the insertion's generators: in.insert_pack (vel
/// uniform) runs 3000 steps and writes a restart file, in.insert_pack_restart reads it, defines the
/// fixes again and runs on through the insertion at step 5001. liggghts (with its
/// restart files) and lmp-rs (with its own) dump the same values bit for bit; without the
/// saved states (or with the region's generator reset from the original seed, not from
/// the saved state + 12, as LIGGGHTS does) the spheres of step 5001 land elsewhere.
#[test]
fn insertion_continues_across_a_restart_as_in_liggghts() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("lammps_decks/liggghts");
    let first = std::fs::read_to_string(dir.join("in.insert_pack")).expect("deck")
        + "write_restart restart.ins\n";
    let second = dir.join("in.insert_pack_restart");
    let second = second.to_str().expect("utf-8 path");
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut dumps = Vec::new();
    for (program, screen) in [
        (crate::support::LIGGGHTS, "/dev/null"),
        (env!("CARGO_BIN_EXE_lmp-rs"), "none"),
    ] {
        let d = tmp.path().join(dumps.len().to_string());
        std::fs::create_dir(&d).unwrap();
        std::fs::write(d.join("in.first"), &first).unwrap();
        let common = ["-log", "log.run", "-screen", screen];
        // vel uniform: the insert's generator has moved on when the restart is written
        let mut a = vec![
            "-in", "in.first", "-var", "steps", "3000", "-var", "vel", "uniform",
        ];
        a.extend(common);
        run_in(&d, program, &a);
        let mut b = vec!["-in", second];
        b.extend(common);
        run_in(&d, program, &b);
        dumps.push(
            crate::support::golden::read_frames(&d.join("dump.insert"), "dump.insert").unwrap(),
        );
    }
    let (gold, ours) = (&dumps[0], &dumps[1]);
    assert_eq!(gold.len(), 4, "frames 3000..6000");
    assert_eq!(gold.len(), ours.len());
    let mut n = 0;
    for (g, o) in gold.iter().zip(ours) {
        assert_eq!(g.rows.len(), o.rows.len(), "atoms at step {}", g.timestep);
        for (gr, or) in g.rows.iter().zip(&o.rows) {
            for (a, b) in gr.iter().zip(or) {
                assert_eq!(
                    a.to_bits(),
                    b.to_bits(),
                    "step {} atom {}",
                    g.timestep,
                    gr[0]
                );
                n += 1;
            }
        }
    }
    // frames 3000, 4000, 5000, 6000: the step-5001 insertion is in the last one
    assert!(
        gold[3].rows.len() > gold[2].rows.len(),
        "no insertion after the restart"
    );
    eprintln!("{n} dump values bit-identical across the restart");
}

#[test]
fn template_type_beyond_the_box_refused_at_the_run() {
    refused(
        "atom_type 2 density constant 2000",
        "atom_type 3 density constant 2000",
        "Please increase the number of atom types in the 'create_box' command to match the number of atom types you use in the simulation",
        line("run ${steps}"),
    );
}

/// `reset_timestep` between two runs moves the next insertion with it (LIGGGHTS's
/// FixInsert::reset_timestep): in.insert_pack runs 3000 steps, resets the step to 10000
/// and runs 3000 more; the insertion due at 5001 comes at 12001, and liggghts and lmp-rs
/// dump the same values bit for bit (live run of both).
#[test]
fn reset_timestep_moves_the_next_insertion() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("lammps_decks/liggghts");
    let deck = std::fs::read_to_string(dir.join("in.insert_pack"))
        .expect("deck")
        .replace("run ${steps}", "run 3000\nreset_timestep 10000\nrun 3000");
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut dumps = Vec::new();
    for (program, screen) in [
        (crate::support::LIGGGHTS, "/dev/null"),
        (env!("CARGO_BIN_EXE_lmp-rs"), "none"),
    ] {
        let d = tmp.path().join(dumps.len().to_string());
        std::fs::create_dir(&d).unwrap();
        std::fs::write(d.join("in.reset"), &deck).unwrap();
        run_in(
            &d,
            program,
            &["-in", "in.reset", "-log", "log.run", "-screen", screen],
        );
        let log = std::fs::read_to_string(d.join("log.run")).unwrap();
        assert!(
            log.contains("at step 12001"),
            "{program}: no insertion at step 12001"
        );
        dumps.push(
            crate::support::golden::read_frames(&d.join("dump.insert"), "dump.insert").unwrap(),
        );
    }
    let (gold, ours) = (&dumps[0], &dumps[1]);
    assert!(gold.len() > 4 && gold.len() == ours.len(), "frames");
    for (g, o) in gold.iter().zip(ours) {
        assert_eq!(g.timestep, o.timestep);
        assert_eq!(g.rows.len(), o.rows.len(), "atoms at step {}", g.timestep);
        for (gr, or) in g.rows.iter().zip(&o.rows) {
            for (a, b) in gr.iter().zip(or) {
                assert_eq!(
                    a.to_bits(),
                    b.to_bits(),
                    "step {} atom {}",
                    g.timestep,
                    gr[0]
                );
            }
        }
    }
}
