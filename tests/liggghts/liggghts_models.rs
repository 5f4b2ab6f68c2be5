//! The #18 additions beyond their goldens: `emit --dialect liggghts` of the
//! hooke/hysteresis, heat/gran, fix adapt and custom/vtk decks is run by Debian's liggghts
//! and writes the goldens' outputs byte for byte; `check` accepts a deck whose `set`
//! finds atoms only a run would have inserted, and refuses what lmp-rs lacks with
//! LIGGGHTS's words.

use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// (deck, -var words) of a golden's recorded liggghts command.
fn golden_command(case: &str) -> (String, Vec<String>) {
    let meta: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("golden").join(case).join("meta.json")).unwrap(),
    )
    .unwrap();
    let words: Vec<String> = meta["command"]
        .as_str()
        .unwrap()
        .split_whitespace()
        .map(str::to_string)
        .collect();
    let vars = words[3..]
        .iter()
        .take_while(|w| w.as_str() != "-log")
        .cloned()
        .collect();
    (words[2].clone(), vars)
}

fn lmp_rs(args: &[&str], dir: &Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn emitted_model_heat_adapt_vtk_decks_run_the_same_in_liggghts() {
    for (case, style) in [
        ("liggghts_hysteresis_nohist", "hooke/hysteresis"),
        ("liggghts_heat_source", "heat/gran"),
        ("liggghts_adapt", "adapt"),
        ("liggghts_vtk", "custom/vtk"),
    ] {
        let (deck, vars) = golden_command(case);
        let tmp = tempfile::tempdir().unwrap();
        let deck_path = repo().join(&deck);
        let mut args = vec!["emit", "--dialect", "liggghts", "-in"];
        args.push(deck_path.to_str().unwrap());
        args.extend(vars.iter().map(String::as_str));
        args.extend(["-o", "out"]);
        let emit = lmp_rs(&args, tmp.path());
        assert!(
            emit.status.success(),
            "{case}: {}",
            String::from_utf8_lossy(&emit.stderr)
        );
        let out = tmp.path().join("out");
        let text = std::fs::read_to_string(out.join("in.liggghts")).unwrap();
        assert!(text.contains(style), "{case}: emitted deck lacks {style}");
        let lig = std::process::Command::new(crate::support::LIGGGHTS)
            .args(["-in", "in.liggghts", "-log", "none", "-screen", "/dev/null"])
            .current_dir(&out)
            .output()
            .expect("Debian's liggghts is required (apt-get install liggghts)");
        assert!(
            lig.status.success(),
            "{case}: liggghts failed on the emitted deck"
        );
        let gold_dir = repo().join("golden").join(case);
        let mut compared = 0;
        for e in std::fs::read_dir(&gold_dir).unwrap().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with("dump.") || name.ends_with(".vtk") {
                let gold = std::fs::read(e.path()).unwrap();
                let ours = std::fs::read(out.join(&name)).unwrap_or_default();
                assert!(ours == gold, "{case}: {name} differs from the golden");
                compared += 1;
            }
        }
        assert!(compared > 0, "{case}: nothing compared");
    }
}

/// A deck of insert/pack, a run, `unfix`, then `set ... property/atom Temp`: `check`
/// (which inserts nothing) accepts it, and so does a real run; a property that does not
/// exist is refused with LIGGGHTS's words.
#[test]
fn check_accepts_set_after_insertion_and_refuses_unknown_properties() {
    let base =
        std::fs::read_to_string(repo().join("lammps_decks/liggghts/in.insert_pack")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let extra = "fix ftco all property/global thermalConductivity peratomtype 100. 100.\n\
                 fix ftca all property/global thermalCapacity peratomtype 10. 10.\n\
                 fix heat all heat/gran initial_temperature 300.\n";
    let deck = base.replacen("pair_coeff * *\n", &format!("pair_coeff * *\n{extra}"), 1)
        + "unfix ins\nregion half block 0 INF INF INF INF INF units box\n\
           set region half property/atom Temp 800.\nrun 10\n";
    assert!(deck.contains("heat/gran"), "the deck has a pair_coeff line");
    std::fs::write(tmp.path().join("in.deck"), &deck).unwrap();
    let check = lmp_rs(
        &["check", "-in", "in.deck", "-var", "steps", "100"],
        tmp.path(),
    );
    assert!(
        check.status.success(),
        "check: {}",
        String::from_utf8_lossy(&check.stderr)
    );
    let run = lmp_rs(
        &[
            "-in", "in.deck", "-var", "steps", "100", "-log", "none", "-screen", "none",
        ],
        tmp.path(),
    );
    assert!(
        run.status.success(),
        "run: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    std::fs::write(
        tmp.path().join("in.bad"),
        deck.replace("property/atom Temp 800.", "property/atom Tmp 800."),
    )
    .unwrap();
    let bad = lmp_rs(
        &["check", "-in", "in.bad", "-var", "steps", "100"],
        tmp.path(),
    );
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("Could not identify the per-atom property you want to set"),
        "{err}"
    );
}
