//! README.md's promises: the two commands at its top are the ones CI and users run, and
//! its table of supported commands is the registry's.

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

/// The text between a file's `<!-- styles:begin -->` and `<!-- styles:end -->` markers.
fn styles_block(text: &str) -> &str {
    let begin = "<!-- styles:begin -->\n";
    let a = text.find(begin).expect("styles markers") + begin.len();
    let b = text.find("<!-- styles:end -->").expect("styles end marker");
    &text[a..b]
}

#[test]
fn styles_tables_are_the_registry() {
    assert_eq!(
        styles_block(&readme()),
        lmp_rs::registry::render_compact(),
        "README table is stale: run tools/readme-styles"
    );
    let styles =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/STYLES.md")).unwrap();
    assert_eq!(
        styles_block(&styles),
        lmp_rs::registry::render(true),
        "STYLES.md is stale: run tools/readme-styles"
    );
}

#[test]
fn first_commands_are_the_main_job_and_the_test_command() {
    let text = readme();
    let block = text
        .split("```sh\n")
        .nth(1)
        .expect("a sh block")
        .split("```")
        .next()
        .unwrap();
    let lines: Vec<&str> = block.lines().collect();
    assert!(lines[0].starts_with("cargo run --release -- -in lammps_decks/in.dislocation"));
    assert!(lines[1].starts_with("tools/test"));
    let ci = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/.ci/run")).unwrap();
    assert!(
        ci.contains("exec tools/test"),
        ".ci/run must run README's test command"
    );
}

/// README's "First steps" lines run as written (with this build's lmp-rs and a scratch
/// directory of the test's own): run, render, plot, emit and verify all exit 0 and leave
/// their files.
#[test]
fn first_steps_run_as_written() {
    let text = readme();
    let begin = "<!-- first-steps:begin -->\n```sh\n";
    let a = text.find(begin).expect("first-steps markers") + begin.len();
    let b = text
        .find("```\n<!-- first-steps:end -->")
        .expect("first-steps end");
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .parent()
        .expect("binary directory")
        .to_str()
        .expect("utf-8 path")
        .to_string();
    let dir = tempfile::tempdir().expect("temp dir");
    let script = text[a..b]
        .replace("$PWD/target/release", &bin)
        .replace(
            "$PWD/lammps_decks",
            concat!(env!("CARGO_MANIFEST_DIR"), "/lammps_decks"),
        )
        .replace(
            "cd \"$(mktemp -d)\"",
            &format!("cd '{}'", dir.path().display()),
        );
    assert_eq!(
        script.lines().count(),
        6,
        "the block changed shape:\n{script}"
    );
    let out = std::process::Command::new("bash")
        .args(["-euo", "pipefail", "-c", &script])
        .output()
        .expect("bash starts");
    assert!(
        out.status.success(),
        "{script}\nstdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "settle.log",
        "dump.final",
        "side.png",
        "ke.png",
        "emitted/in.lammps",
    ] {
        assert!(dir.path().join(f).exists(), "{f} missing");
    }
    assert!(String::from_utf8_lossy(&out.stdout).contains("PASS"));
}
