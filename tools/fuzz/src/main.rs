//! A mutation fuzz loop (stable Rust, no libFuzzer): takes the inputs in `corpus/`,
//! mutates them with a seeded xorshift generator (byte flips, LAMMPS syntax tokens,
//! deletions, duplications, nesting) and feeds each result to three targets: the lexer
//! (logical lines, comments, words), the formula evaluator (equal- and atom-style, the
//! Boolean of `if`) and the interpreter driving the engine in check mode. A panic is
//! caught, the input saved to `crashes/` and reported; an input slower than the limit
//! is saved to `slow/`. A stack overflow cannot be caught: the input being run is always
//! in `last-input`, so the crash can be replayed.
//!
//! Usage: cargo run --release -- [--iters N] [--seed S] [--limit-ms MS] [--corpus DIR]
//! Exit status: 0 no finding, 1 a panic or a slow input was found, 2 bad arguments.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use lmp_rs::script::command::{Env, NoSimulation};
use lmp_rs::diag::Span;
use lmp_rs::engine::Engine;
use lmp_rs::script::vars::expr::{self, Mode};
use lmp_rs::io::log_streams::Output;
use lmp_rs::script::syntax::{read_logical, split_words, strip_comment, Lines};
use lmp_rs::script::{InterpOptions, Interpreter};
use lmp_rs::script::vars::variables::Variables;

/// Largest mutated input (bytes).
const MAX_LEN: usize = 1 << 21;

/// Words that steer the mutations into LAMMPS syntax.
const TOKENS: &[&str] = &[
    "\"",
    "'",
    "\"\"\"",
    "&\n",
    "#",
    "$",
    "${",
    "}",
    "$(",
    ")",
    "(",
    "\n",
    " ",
    "\t",
    "\0",
    "\u{a0}",
    "v_a",
    "c_t[1]",
    "f_1",
    "sqrt(",
    "atan2(",
    "random(",
    "1e999",
    "-1e-320",
    "9223372036854775808",
    "NaN",
    "inf",
    "*",
    "1*",
    "EDGE",
    "INF",
    "NULL",
    "label a\n",
    "jump SELF a\n",
    "next i\n",
    "variable i loop 3\n",
    "variable a equal ",
    "print ",
    "if \"1\" then \"",
    "include ",
    "run 1\n",
    "units si\n",
    "atom_style sphere\n",
    "region box block 0 1 0 1 0 1\n",
    "create_box 1 box\n",
    "create_atoms 1 single 0.5 0.5 0.5\n",
    "set atom 1 diameter ",
    "pair_style granular\n",
    "pair_coeff * * hertz/material 1e7 0.5 ",
    "fix 1 all nve/sphere\n",
    "timestep ",
    "thermo_style custom step ",
    "dump d all custom 1 /dev/null id\n",
    "write_restart /dev/null\n",
    "read_restart /dev/null\n",
    "restart 1 /dev/null\n",
];

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

fn mutate(rng: &mut Rng, input: &[u8]) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..1 + rng.below(8) {
        let at = rng.below(v.len() + 1);
        match rng.below(7) {
            0 if !v.is_empty() => {
                let k = rng.below(v.len());
                v[k] ^= 1 << rng.below(8);
            }
            1 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                v.splice(at..at, t.iter().copied());
            }
            2 if !v.is_empty() => {
                let len = rng.below(64.min(v.len() - at.min(v.len())) + 1);
                let end = (at + len).min(v.len());
                v.drain(at.min(end)..end);
            }
            3 if !v.is_empty() => {
                // duplicate a chunk many times (long lines, deep nesting)
                let s = rng.below(v.len());
                let e = (s + 1 + rng.below(16)).min(v.len());
                let chunk = v[s..e].to_vec();
                for _ in 0..rng.below(2000) {
                    v.splice(at..at, chunk.iter().copied());
                    if v.len() > MAX_LEN {
                        break;
                    }
                }
            }
            4 => v.insert(at, rng.next() as u8),
            5 => {
                let n = 1 + rng.below(500);
                let open = ["(", "${", "$(", "sqrt(", "\""][rng.below(5)];
                let close = [")", "}", ")", ")", "\""][rng.below(5)];
                let mut mid = open.repeat(n).into_bytes();
                mid.extend_from_slice(b"1");
                mid.extend_from_slice(close.repeat(n).as_bytes());
                v.splice(at..at, mid);
            }
            _ => v.truncate(at),
        }
    }
    v.truncate(MAX_LEN);
    v
}

fn lexer(text: &str) {
    let src = Lines::new(0, text);
    let mut pos = 0;
    while let Some(mut line) = read_logical(&src, &mut pos) {
        strip_comment(&mut line);
        let _ = split_words(&line, Span::default());
    }
}

fn formulas(text: &str) {
    let mut vars = Variables::default();
    let _ = vars.define(&["a", "equal", "v_b+1"]);
    let _ = vars.define(&["b", "equal", "2"]);
    for line in text.lines().take(64) {
        let mut ctx = NoSimulation;
        let _ = expr::evaluate(line, Mode::Equal, &mut vars, &mut ctx);
        let _ = expr::evaluate(line, Mode::Atom, &mut vars, &mut ctx);
        let _ = expr::evaluate_boolean(line);
    }
}

fn deck(text: &str) {
    let (out, _screen) = Output::capture();
    let env = Env {
        vars: Variables::default(),
        out,
    };
    let opts = InterpOptions {
        check: true,
        echo_log: false,
        max_idle_jumps: 1000,
        max_lines: 20_000,
        ..InterpOptions::default()
    };
    let mut interp = Interpreter::new(env, opts);
    let mut engine = Engine::new(true);
    let _ = interp.run_str("in.fuzz", text, &mut engine);
    for d in interp.diagnostics() {
        let _ = interp.sources().render(d);
    }
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> Result<T, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(k) => args
            .get(k + 1)
            .and_then(|v| v.parse().ok())
            .ok_or(format!("{name} needs a value")),
    }
}

fn save(dir: &Path, name: &str, data: &[u8]) -> PathBuf {
    let _ = std::fs::create_dir_all(dir);
    let p = dir.join(name);
    let _ = std::fs::write(&p, data);
    p
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let parsed = (|| -> Result<(u64, u64, u64, PathBuf), String> {
        Ok((
            arg(&args, "--iters", 2000u64)?,
            arg(&args, "--seed", 1u64)?,
            arg(&args, "--limit-ms", 2000u64)?,
            arg(&args, "--corpus", here.join("corpus"))?,
        ))
    })();
    let (iters, seed, limit_ms, corpus) = match parsed {
        Ok(p) => p,
        Err(e) => {
            eprintln!("lmp-rs-fuzz: {e}");
            std::process::exit(2);
        }
    };
    let mut seeds: Vec<Vec<u8>> = std::fs::read_dir(&corpus)
        .map(|d| {
            d.flatten()
                .filter_map(|e| std::fs::read(e.path()).ok())
                .collect()
        })
        .unwrap_or_default();
    seeds.push(Vec::new());
    // quiet panics: each is reported once below
    std::panic::set_hook(Box::new(|_| {}));
    let mut rng = Rng(seed.max(1));
    let limit = Duration::from_millis(limit_ms);
    let (mut panics, mut slow) = (0, 0);
    let t0 = Instant::now();
    for i in 0..iters {
        let base = &seeds[rng.below(seeds.len())];
        let input = mutate(&mut rng, base);
        let _ = std::fs::write(here.join("last-input"), &input);
        let text = String::from_utf8_lossy(&input).into_owned();
        for (name, target) in [
            ("lexer", lexer as fn(&str)),
            ("expr", formulas),
            ("deck", deck),
        ] {
            let t = Instant::now();
            let r = catch_unwind(AssertUnwindSafe(|| target(&text)));
            let took = t.elapsed();
            if r.is_err() {
                panics += 1;
                let p = save(
                    &here.join("crashes"),
                    &format!("{name}-{seed}-{i}.in"),
                    &input,
                );
                eprintln!("PANIC in {name}: input saved to {}", p.display());
            } else if took > limit {
                slow += 1;
                let p = save(&here.join("slow"), &format!("{name}-{seed}-{i}.in"), &input);
                eprintln!("SLOW {name} ({took:?}): input saved to {}", p.display());
            }
        }
    }
    let _ = std::fs::remove_file(here.join("last-input"));
    println!(
        "lmp-rs-fuzz: {iters} inputs x 3 targets in {:.1} s, seed {seed}: {panics} panics, {slow} slow (> {limit_ms} ms)",
        t0.elapsed().as_secs_f64()
    );
    std::process::exit(i32::from(panics + slow > 0));
}
