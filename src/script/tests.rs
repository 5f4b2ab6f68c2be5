use super::*;
use crate::command::NoSimulation;
use crate::output::Output;
use crate::variables::Variables;

fn run(text: &str) -> (Result<Flow, Diagnostic>, String, Interpreter) {
    let (out, screen) = Output::capture();
    let env = Env {
        vars: Variables::default(),
        out,
    };
    let mut it = Interpreter::new(env, InterpOptions::default());
    let r = it.run_str("in.test", text, &mut NoSimulation);
    let s = String::from_utf8(screen.lock().map(|b| b.clone()).unwrap_or_default()).unwrap();
    (r, s, it)
}

#[test]
fn prints_with_substitution() {
    let (r, s, _) = run("variable a equal 1/3\nprint \"a=${a} $(1/3) $(1/3:%.3f)\"\n");
    assert_eq!(r, Ok(Flow::Continue));
    assert_eq!(s, "a=0.333333333333333 0.33333333333333331483 0.333\n");
}
