//! README.md's promises: the two commands at its top are the ones CI and users run, and
//! its table of supported commands is the registry's.

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

#[test]
fn styles_table_is_the_registry() {
    let text = readme();
    let begin = "<!-- styles:begin -->\n";
    let a = text.find(begin).expect("styles markers") + begin.len();
    let b = text.find("<!-- styles:end -->").expect("styles end marker");
    assert_eq!(
        &text[a..b],
        lmp_rs::registry::render(true),
        "README table is stale: run tools/readme-styles"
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
