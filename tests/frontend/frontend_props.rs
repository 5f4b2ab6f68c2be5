//! Property tests: no input makes the lexer, the formula evaluator or the interpreter
//! panic, and the interpreter always terminates (its loop guards are bounded).

use lmp_rs::diag::Span;
use lmp_rs::io::log_streams::Output;
use lmp_rs::script::command::{Env, NoSimulation};
use lmp_rs::script::syntax::{read_logical, split_words, strip_comment, Lines};
use lmp_rs::script::vars::expr::{self, Mode};
use lmp_rs::script::vars::variables::Variables;
use lmp_rs::script::{InterpOptions, Interpreter};
use proptest::prelude::*;

/// Characters that matter to LAMMPS's syntax, plus some that do not.
fn syntax_text() -> impl Strategy<Value = String> {
    proptest::collection::vec(
        prop_oneof![
            Just("\"".to_string()),
            Just("'".to_string()),
            Just("\"\"\"".to_string()),
            Just("&".to_string()),
            Just("#".to_string()),
            Just("$".to_string()),
            Just("{".to_string()),
            Just("}".to_string()),
            Just("(".to_string()),
            Just(")".to_string()),
            Just("\n".to_string()),
            Just(" ".to_string()),
            Just("\t".to_string()),
            Just("\u{a0}".to_string()),
            "[a-z0-9_:%.]{1,4}",
        ],
        0..40,
    )
    .prop_map(|v| v.concat())
}

fn formula() -> impl Strategy<Value = String> {
    proptest::collection::vec(
        prop_oneof![
            "[0-9]{1,3}",
            Just(".".to_string()),
            Just("e".to_string()),
            "[-+*/^%!<>=&|(),\\[\\] ]",
            Just("v_a".to_string()),
            Just("v_b".to_string()),
            Just("x".to_string()),
            Just("c_t[1]".to_string()),
            Just("sqrt(".to_string()),
            Just("atan2(".to_string()),
            Just("random(".to_string()),
            Just("logfreq(".to_string()),
            Just("stride2(".to_string()),
            Just("count(all)".to_string()),
            Just("PI".to_string()),
            Just("step".to_string()),
            Just("\u{e9}".to_string()),
            Just("\u{a0}".to_string()),
            Just("$".to_string()),
        ],
        0..30,
    )
    .prop_map(|v| v.concat())
}

/// Deck lines built from interpreter commands, so loops and jumps really happen.
fn deck() -> impl Strategy<Value = String> {
    let line = prop_oneof![
        Just("label a".to_string()),
        Just("label b".to_string()),
        Just("jump SELF a".to_string()),
        Just("jump SELF b".to_string()),
        Just("jump SELF".to_string()),
        Just("next i".to_string()),
        Just("next j".to_string()),
        Just("variable i loop 3".to_string()),
        Just("variable j index p q".to_string()),
        Just("variable i delete".to_string()),
        Just("variable s string \"if 1 then '${s}'\"".to_string()),
        Just("${s}".to_string()),
        Just("print \"$i ${j} $(v_i*2)\" screen no".to_string()),
        Just("if \"${i} > 1\" then \"jump SELF b\" else \"next i\"".to_string()),
        Just("include /nonexistent".to_string()),
        Just("clear".to_string()),
        Just("echo both".to_string()),
        Just("units si".to_string()),
        formula().prop_map(|f| format!("variable e equal {f}")),
        formula().prop_map(|f| format!("print \"$({f})\" screen no")),
        syntax_text(),
    ];
    proptest::collection::vec(line, 0..25).prop_map(|v| v.join("\n"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    #[test]
    fn lexer_never_panics(text in syntax_text()) {
        let src = Lines::new(0, &text);
        let mut pos = 0;
        let mut n = 0;
        while let Some(mut line) = read_logical(&src, &mut pos) {
            strip_comment(&mut line);
            let _ = split_words(&line, Span::default());
            n += 1;
            prop_assert!(n <= src.lines.len() + 1);
        }
    }

    #[test]
    fn formulas_never_panic(f in formula()) {
        let mut vars = Variables::default();
        vars.define(&["a", "equal", "v_b+1"]).unwrap();
        vars.define(&["b", "equal", "2"]).unwrap();
        let mut ctx = NoSimulation;
        let _ = expr::evaluate(&f, Mode::Equal, &mut vars, &mut ctx);
        let _ = expr::evaluate(&f, Mode::Atom, &mut vars, &mut ctx);
        let _ = expr::evaluate_boolean(&f);
    }

    #[test]
    fn interpreter_terminates_without_panic(text in deck(), check in any::<bool>()) {
        let (out, _screen) = Output::capture();
        let env = Env { vars: Variables::default(), out };
        let opts = InterpOptions {
            check,
            echo_log: false,
            max_idle_jumps: 200,
            max_lines: 20_000,
            ..InterpOptions::default()
        };
        let mut interp = Interpreter::new(env, opts);
        let _ = interp.run_str("in.prop", &text, &mut NoSimulation);
        for d in interp.diagnostics() {
            let _ = interp.sources().render(d);
        }
    }
}
