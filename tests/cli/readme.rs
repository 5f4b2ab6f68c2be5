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
