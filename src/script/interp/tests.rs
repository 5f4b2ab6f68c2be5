use super::*;
use crate::io::log_streams::Output;
use crate::script::command::NoSimulation;
use crate::script::vars::variables::Variables;
use crate::script::vars::EvalError;

fn interp(opts: InterpOptions) -> (Interpreter, std::sync::Arc<std::sync::Mutex<Vec<u8>>>) {
    let (out, screen) = Output::capture();
    let env = Env {
        vars: Variables::default(),
        out,
    };
    (Interpreter::new(env, opts), screen)
}

fn screen_text(b: &std::sync::Arc<std::sync::Mutex<Vec<u8>>>) -> String {
    String::from_utf8_lossy(&b.lock().map(|b| b.clone()).unwrap_or_default()).to_string()
}

fn run(text: &str) -> (Result<Flow, Diagnostic>, String, Interpreter) {
    let (mut it, screen) = interp(InterpOptions::default());
    let r = it.run_str("in.test", text, &mut NoSimulation);
    (r, screen_text(&screen), it)
}

/// Records every command it is given; `fail` makes the named command fail.
#[derive(Default)]
struct Recorder {
    seen: Vec<Command>,
    cleared: usize,
    finished: usize,
    fail: Option<&'static str>,
}

impl EvalContext for Recorder {
    fn box_exists(&self) -> bool {
        true
    }
    fn thermo_keyword(&mut self, name: &str) -> Option<Result<f64, EvalError>> {
        match name {
            "step" => Some(Ok(250.0)),
            "vol" => Some(Ok(8.0)),
            _ => None,
        }
    }
    fn per_atom(&mut self, name: &str) -> Option<Result<Vec<f64>, EvalError>> {
        match name {
            "x" => Some(Ok(vec![1.0, 2.0, 3.0])),
            "id" => Some(Ok(vec![10.0, 20.0, 30.0])),
            "c_pe" => Some(Ok(vec![0.5, 0.25, 0.125])),
            _ => None,
        }
    }
    fn nlocal(&self) -> usize {
        3
    }
    fn compute_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        Ok(match (id, i, j) {
            ("t", 0, 0) => 1.5,
            ("s", 2, 0) => 7.0,
            _ => return Err(format!("Invalid compute ID '{id}' in variable formula").into()),
        })
    }
    fn atom_value(&mut self, name: &str, id: i64) -> Result<f64, EvalError> {
        Ok(if name == "x" { id as f64 * 0.5 } else { -1.0 })
    }
    fn group_function(&mut self, func: &str, group: &str, args: &[&str]) -> Result<f64, EvalError> {
        match (func, group, args) {
            ("count", "all", []) => Ok(3.0),
            ("xcm", "all", ["x"]) => Ok(2.0),
            _ => Err(format!("Group ID '{group}' in variable formula does not exist").into()),
        }
    }
    fn run_window(&mut self) -> Option<(i64, i64, f64)> {
        Some((0, 1000, 0.001))
    }
}

impl Executor for Recorder {
    fn execute(&mut self, cmd: &Command, _env: &mut Env) -> Result<Flow, Diagnostic> {
        if self.fail == Some(cmd.name.text.as_str()) {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                format!("{} failed", cmd.name.text),
            ));
        }
        self.seen.push(cmd.clone());
        Ok(Flow::Continue)
    }
    fn clear(&mut self) {
        self.cleared += 1;
    }
    fn finish(&mut self, _env: &mut Env) {
        self.finished += 1;
    }
}

#[test]
fn prints_with_substitution() {
    let (r, s, _) = run("variable a equal 1/3\nprint \"a=${a} $(1/3) $(1/3:%.3f)\"\n");
    assert_eq!(r, Ok(Flow::Continue));
    assert_eq!(s, "a=0.333333333333333 0.33333333333333331483 0.333\n");
}

#[test]
fn executor_gets_substituted_words_with_spans() {
    let (mut it, _) = interp(InterpOptions::default());
    let mut rec = Recorder::default();
    let text =
        "variable r equal 0.5\nvariable s string \"a b\"\npair_coeff * * ${r} $s 'q w' # c\n";
    it.run_str("in.x", text, &mut rec).unwrap();
    assert_eq!(rec.finished, 1);
    let cmd = &rec.seen[0];
    assert_eq!(cmd.name.text, "pair_coeff");
    let words: Vec<&str> = cmd.args.iter().map(|w| w.text.as_str()).collect();
    assert_eq!(words, ["*", "*", "0.5", "a", "b", "q w"]);
    assert_eq!(cmd.text, "pair_coeff * * 0.5 a b 'q w'");
    // `${r}` at line 3, column 16, 4 characters; both words of `$s` point at `$s`.
    assert_eq!(
        cmd.args[2].span,
        Span {
            file: 0,
            line: 3,
            col: 16,
            len: 4
        }
    );
    assert_eq!(
        cmd.args[3].span,
        Span {
            file: 0,
            line: 3,
            col: 21,
            len: 2
        }
    );
    assert_eq!(cmd.args[4].span, cmd.args[3].span);
    assert!(cmd.args[5].quoted);
    assert_eq!(
        cmd.args[5].span,
        Span {
            file: 0,
            line: 3,
            col: 24,
            len: 5
        }
    );
    assert_eq!(cmd.span.line, 3);
}

#[test]
fn commands_inside_if_keep_spans_into_the_string() {
    let (mut it, _) = interp(InterpOptions::default());
    let mut rec = Recorder::default();
    it.run_str(
        "in.x",
        "if \"1 > 0\" then \"units si\" 'run 10'\n",
        &mut rec,
    )
    .unwrap();
    assert_eq!(rec.seen.len(), 2);
    assert_eq!(
        rec.seen[0].name.span,
        Span {
            file: 0,
            line: 1,
            col: 18,
            len: 5
        }
    );
    assert_eq!(rec.seen[1].args[0].text, "10");
    assert_eq!(
        rec.seen[1].args[0].span,
        Span {
            file: 0,
            line: 1,
            col: 33,
            len: 2
        }
    );
}

#[test]
fn check_mode_records_and_continues() {
    let opts = InterpOptions {
        check: true,
        ..InterpOptions::default()
    };
    let (mut it, screen) = interp(opts);
    let mut rec = Recorder {
        fail: Some("bad"),
        ..Recorder::default()
    };
    let r = it.run_str(
        "in.x",
        "bad 1\nprint $(1/0)\nprint ok\nunits si\n",
        &mut rec,
    );
    assert_eq!(r, Ok(Flow::Continue));
    assert_eq!(it.diagnostics().len(), 2);
    assert_eq!(it.diagnostics()[0].message, "bad failed");
    assert!(it.diagnostics()[1].message.contains("Divide by 0"));
    assert_eq!(it.diagnostics()[1].span.map(|s| s.line), Some(2));
    assert_eq!(screen_text(&screen), "ok\n");
    assert_eq!(rec.seen.len(), 1);
}

#[test]
fn without_check_mode_the_first_error_stops() {
    let (r, s, it) = run("print one\nprint $(1/0)\nprint two\n");
    let d = r.unwrap_err();
    assert!(d.message.contains("Divide by 0"));
    assert_eq!(s, "one\n");
    assert_eq!(it.diagnostics().len(), 1);
}

#[test]
fn quit_stops_with_status() {
    let (r, s, it) = run("print a\nif \"1 == 1\" then \"quit 3\" \"print no\"\nprint b\n");
    assert_eq!(r, Ok(Flow::Stop));
    assert_eq!(s, "a\n");
    assert_eq!(it.exit_status(), Some(3));
}

#[test]
fn misspelled_interpreter_keyword_gets_a_hint() {
    let (r, _, it) = run("varaible a equal 1\n");
    let d = r.unwrap_err();
    assert_eq!(d.help.as_deref(), Some("did you mean `variable`?"));
    let shown = it.sources().render(&d);
    assert!(shown.contains("1 | varaible a equal 1"), "{shown}");
    let (r, _, _) = run("echo scren\n");
    assert_eq!(
        r.unwrap_err().help.as_deref(),
        Some("did you mean `screen`?")
    );
    let (r, _, _) = run("if 1 than \"print x\"\n");
    assert_eq!(r.unwrap_err().help.as_deref(), Some("did you mean `then`?"));
}

#[test]
fn cli_variable_wins_over_index_but_not_equal() {
    let (mut it, screen) = interp(InterpOptions::default());
    it.set_cli_variable("t", vec!["300".into(), "400".into()])
        .unwrap();
    let text = "variable t index 1\nprint $t\nnext t\nprint $t\nvariable t equal 5\n";
    let r = it.run_str("in.x", text, &mut NoSimulation);
    assert_eq!(screen_text(&screen), "300\n400\n");
    assert!(r
        .unwrap_err()
        .message
        .contains("Cannot redefine variable as a different style"));
}

#[test]
fn infinite_jump_loop_is_stopped_at_the_jump() {
    let opts = InterpOptions {
        max_idle_jumps: 50,
        ..InterpOptions::default()
    };
    let (mut it, _) = interp(opts);
    let r = it.run_str(
        "in.x",
        "label a\nprint x screen no\njump SELF a\n",
        &mut NoSimulation,
    );
    let d = r.unwrap_err();
    assert!(d.message.starts_with("Infinite loop"), "{}", d.message);
    assert_eq!(d.span.map(|s| s.line), Some(3));
    // A loop that calls the executor is not idle.
    let (mut it, _) = interp(InterpOptions {
        max_idle_jumps: 5,
        ..InterpOptions::default()
    });
    let mut rec = Recorder::default();
    let text = "variable i loop 20\nlabel a\nrun 1\nnext i\njump SELF a\n";
    it.run_str("in.x", text, &mut rec).unwrap();
    assert_eq!(rec.seen.len(), 20);
}

#[test]
fn line_budget_stops_any_loop() {
    let opts = InterpOptions {
        max_lines: 100,
        check: true,
        ..InterpOptions::default()
    };
    let (mut it, _) = interp(opts);
    let mut rec = Recorder::default();
    let r = it.run_str("in.x", "label a\nrun 1\njump SELF a\n", &mut rec);
    assert!(r.unwrap_err().message.contains("line budget"));
}

#[test]
fn self_recursive_if_is_bounded() {
    let text = "variable s string \"if 1 then '${s}'\"\n${s}\n";
    let (r, _, _) = run(text);
    assert!(r.unwrap_err().message.contains("nested too deeply"));
}

#[test]
fn label_scan_skips_substitution_and_commands() {
    let (r, s, _) = run("jump SELF there\nprint ${undefined}\nlabel there\nprint here\n");
    assert_eq!(r, Ok(Flow::Continue));
    assert_eq!(s, "here\n");
}

#[test]
fn clear_and_finish_reach_the_executor() {
    let (mut it, _) = interp(InterpOptions::default());
    let mut rec = Recorder::default();
    it.run_str("in.x", "variable a equal 1\nclear\nprint ${a}\n", &mut rec)
        .unwrap();
    assert_eq!(rec.cleared, 1);
    assert_eq!(rec.finished, 1);
    assert!(it.env().vars.exists("a"), "clear keeps variables");
}

#[test]
fn formulas_reach_the_eval_context() {
    let (mut it, screen) = interp(InterpOptions::default());
    let mut rec = Recorder::default();
    let text = "print \"$(step) $(vol) $(c_t) $(c_s[2]) $(x[4]) $(count(all)) $(xcm(all,x))\"\n\
                print \"$(ramp(0,10)) $(vdisplace(1,2)) $(swiggle(0,1,1))\"\n\
                variable a atom x*2+c_pe\n\
                variable b atom v_a-1\n\
                print \"$(v_b[20])\"\n";
    it.run_str("in.x", text, &mut rec).unwrap();
    let want = "250 8 1.5 7 2 3 2\n2.5 1.5 1\n3.25\n";
    // swiggle(0,1,1) at step 250, dt 0.001: sin(2 pi 0.25) = 1.
    assert_eq!(screen_text(&screen), want);
    let v = it.env_mut().vars.evaluate_atom("b", &mut rec).unwrap();
    assert_eq!(v, vec![1.5, 3.25, 5.125]);
    assert!(it.env().vars.is_atom_style("a"));
    let e = it.env_mut().vars.evaluate_equal("a", &mut rec).unwrap_err();
    assert!(e.message().contains("not equal-style"), "{e}");
}

#[test]
fn log_and_print_files() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("log.test");
    let out = dir.path().join("out.txt");
    let text = format!(
        "log {}\nprint to_log_and_screen\nprint quiet screen no\nprint f file {}\nprint g append {} screen no\nlog none\nprint after\n",
        log.display(),
        out.display(),
        out.display()
    );
    let (r, s, _) = run(&text);
    assert_eq!(r, Ok(Flow::Continue));
    assert_eq!(s, "to_log_and_screen\nf\nafter\n");
    let logged = std::fs::read_to_string(&log).unwrap();
    // echo log (the default) writes input lines to the log, then the printed text.
    assert!(
        logged.contains("print to_log_and_screen\nto_log_and_screen\n"),
        "{logged}"
    );
    assert!(!logged.contains("quiet\n"), "{logged}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "f\ng\n");
}

#[test]
fn echo_both_shows_substitution_steps() {
    let opts = InterpOptions {
        echo_screen: true,
        ..InterpOptions::default()
    };
    let (mut it, screen) = interp(opts);
    let text = "variable a index 1\nprint \"$a\" # c\nprint ${a}-$a\necho none\nprint x\n";
    it.run_str("in.x", text, &mut NoSimulation).unwrap();
    // Each substitution step is echoed (as LAMMPS does), not inside quotes.
    assert_eq!(
        screen_text(&screen),
        "variable a index 1\nprint \"$a\" # c\n1\nprint ${a}-$a\nprint 1-$a\nprint 1-1\n1-1\necho none\nx\n"
    );
}

#[test]
fn shell_runs_only_when_allowed() {
    let (r, _, _) = run("shell mkdir nowhere\n");
    assert!(r.unwrap_err().message.contains("disabled"));
    let dir = tempfile::tempdir().unwrap();
    let made = dir.path().join("made");
    let (mut it, _) = interp(InterpOptions {
        allow_shell: true,
        ..InterpOptions::default()
    });
    it.run_str(
        "in.x",
        &format!("shell mkdir {}\n", made.display()),
        &mut NoSimulation,
    )
    .unwrap();
    assert!(made.is_dir());
}

#[test]
fn missing_input_file_is_reported() {
    let (mut it, _) = interp(InterpOptions::default());
    let e = it
        .run_file("/nonexistent/in.deck", &mut NoSimulation)
        .unwrap_err();
    assert_eq!(
        e.message,
        "Cannot open input script /nonexistent/in.deck: No such file or directory"
    );
}

#[test]
fn run_line_runs_one_command() {
    let (mut it, screen) = interp(InterpOptions::default());
    let mut rec = Recorder::default();
    it.run_str("in.x", "variable n equal 4\n", &mut rec)
        .unwrap();
    it.run_line("run every", "print \"n=${n}\" # c", &mut rec)
        .unwrap();
    it.run_line("run every", "fix 1 all move ${n}", &mut rec)
        .unwrap();
    assert_eq!(screen_text(&screen), "n=4\n");
    assert_eq!(rec.seen[0].text, "fix 1 all move 4");
    let e = it.run_line("cmd", "print ${zz}", &mut rec).unwrap_err();
    assert!(
        it.sources().render(&e).contains("--> cmd:1:7"),
        "{}",
        it.sources().render(&e)
    );
}

#[test]
fn check_mode_skips_repeats_and_cascades() {
    let (mut it, _) = interp(InterpOptions {
        check: true,
        ..InterpOptions::default()
    });
    let text = "variable a equal 1 + 2\nprint ${a}\nprint x${a}y\n\
                variable i loop 3\nlabel l\nprint $(1/0)\nnext i\njump SELF l\n";
    it.run_str("in.x", text, &mut NoSimulation).unwrap();
    let msgs: Vec<&str> = it
        .diagnostics()
        .iter()
        .map(|d| d.message.as_str())
        .collect();
    assert_eq!(
        msgs,
        [
            "Illegal variable command",
            "Divide by 0 in variable formula"
        ]
    );
}

#[test]
fn formula_typos_get_hints() {
    let (mut it, _) = interp(InterpOptions::default());
    let mut rec = Recorder::default();
    let e = it
        .run_str("in.x", "print $(tmep*2)\n", &mut rec)
        .unwrap_err();
    assert_eq!(
        e.message,
        "Invalid thermo keyword 'tmep' in variable formula"
    );
    assert_eq!(e.help.as_deref(), Some("did you mean `temp`?"));
    let e = it
        .run_str("in.y", "print $(sqr(2))\n", &mut rec)
        .unwrap_err();
    assert_eq!(e.help.as_deref(), Some("did you mean `sqrt`?"));
    let e = it
        .run_str(
            "in.z",
            "variable speed equal 2\nprint $(v_sped*2)\n",
            &mut rec,
        )
        .unwrap_err();
    assert_eq!(e.help.as_deref(), Some("did you mean `v_speed`?"));
    // Without a box, LAMMPS (and lmp-rs) stop at the box first.
    let (r, _, _) = run("print $(temp)\n");
    assert_eq!(
        r.unwrap_err().message,
        "Variable evaluation before simulation box is defined"
    );
}

/// Every dispatched command is an interpreter command and has a support row (but
/// `python`, which is refused), and each row matches the central registry's.
#[test]
fn dispatch_table_and_registry_rows_agree() {
    let names: Vec<&str> = DISPATCH.iter().map(|(n, _)| *n).collect();
    let mut sorted = names.clone();
    sorted.sort_unstable();
    let mut want = INTERPRETER_COMMANDS.to_vec();
    want.sort_unstable();
    assert_eq!(sorted, want);
    for n in names.iter().filter(|n| **n != "python") {
        assert!(REGISTRY.iter().any(|r| r.name == *n), "no row for {n}");
    }
    for r in REGISTRY {
        assert!(names.contains(&r.name), "{} is not dispatched", r.name);
        let c = crate::registry::find(r.kind, r.name).expect("central row");
        assert_eq!((c.support, c.note), (r.support, r.note), "{}", r.name);
    }
}

#[test]
fn check_mode_leaves_a_loop_whose_next_fails() {
    // `next i` of an undefined variable can never end the loop: check reports the body's
    // errors once and carries on after the jump (it used to spin a million times)
    let (mut it, _) = interp(InterpOptions {
        check: true,
        ..InterpOptions::default()
    });
    let text = "label lp\nprint \"i=$i\"\nnext i\njump SELF lp\nprint ${undefined_after}\n";
    it.run_str("in.x", text, &mut NoSimulation).unwrap();
    let msgs: Vec<&str> = it
        .diagnostics()
        .iter()
        .map(|d| d.message.as_str())
        .collect();
    assert_eq!(
        msgs,
        [
            "Substitution for illegal variable i",
            "Invalid variable 'i' in next command",
            "Substitution for illegal variable undefined_after"
        ]
    );
}

#[test]
fn control_characters_are_errors_with_their_place() {
    let (mut it, _) = interp(InterpOptions::default());
    let e = it
        .run_str(
            "in.x",
            "# a\u{1}b is fine here\nprint \"a\u{0}b\"\n",
            &mut NoSimulation,
        )
        .unwrap_err();
    assert_eq!(e.message, "Control character U+0000 in input line");
    let sp = e.span.unwrap();
    assert_eq!((sp.line, sp.col), (2, 9));
    let e = it
        .run_str("in.y", "print x\u{7}y\n", &mut NoSimulation)
        .unwrap_err();
    assert_eq!(e.message, "Control character U+0007 in input line");
    assert!(e.help.unwrap().contains("accepts other control bytes"));
    // tabs, form feeds and carriage returns are whitespace
    it.run_str("in.z", "print\tx\u{c}\r\n", &mut NoSimulation)
        .unwrap();
}
