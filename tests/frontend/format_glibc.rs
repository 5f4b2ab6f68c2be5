//! c_format / fmt_g against the real glibc `snprintf`: a small C oracle is compiled with
//! `cc` at test time and fed every case in one batch. A missing `cc` fails the test.

// Literals are written as LAMMPS prints them; their exact double is what matters.
#![allow(clippy::excessive_precision)]

use lmp_rs::io::printf::{c_format, fmt_g, FmtArg};
use proptest::prelude::*;
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::OnceLock;

const ORACLE_C: &str = r#"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
/* Each input line: 'F' <hex bits> <format> | 'I' <int> <format> | 'L' <long> <format>.
   Output: one line per case, what snprintf printed. */
int main(void) {
    static char line[4096], buf[1 << 20];
    while (fgets(line, sizeof line, stdin)) {
        size_t n = strlen(line);
        if (n && line[n - 1] == '\n') line[--n] = 0;
        char kind = line[0];
        char *p = line + 2;
        char *sp = strchr(p, ' ');
        if (!sp) return 2;
        *sp = 0;
        const char *fmt = sp + 1;
        if (kind == 'F') {
            uint64_t bits = strtoull(p, NULL, 16);
            double d; memcpy(&d, &bits, 8);
            snprintf(buf, sizeof buf, fmt, d);
        } else if (kind == 'I') {
            long v = strtol(p, NULL, 10);
            snprintf(buf, sizeof buf, fmt, (int)v);
        } else if (kind == 'L') {
            long v = strtol(p, NULL, 10);
            snprintf(buf, sizeof buf, fmt, v);
        } else return 3;
        fputs(buf, stdout); fputc('\n', stdout);
    }
    return 0;
}
"#;

fn oracle() -> &'static PathBuf {
    static ORACLE: OnceLock<PathBuf> = OnceLock::new();
    ORACLE.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
        let src = dir.join("printf_oracle.c");
        let exe = dir.join("printf_oracle");
        std::fs::write(&src, ORACLE_C).expect("write oracle source");
        let status = Command::new("cc")
            .arg("-O1")
            .arg("-o")
            .arg(&exe)
            .arg(&src)
            .status()
            .expect("the glibc printf oracle needs a C compiler: `cc` could not be run");
        assert!(status.success(), "compiling the printf oracle failed");
        exe
    })
}

#[derive(Clone, Debug)]
struct Case {
    spec: String,
    arg: FmtArg,
}

/// A format applied to one argument; `long` says the C side gets a `long`.
fn int_case(spec: &str, v: i64) -> Case {
    Case {
        spec: spec.to_string(),
        arg: FmtArg::Int(v),
    }
}
fn float_case(spec: &str, x: f64) -> Case {
    Case {
        spec: spec.to_string(),
        arg: FmtArg::Float(x),
    }
}

/// Run all cases through glibc and through c_format; return the mismatches.
fn mismatches(cases: &[Case]) -> Vec<String> {
    let mut input = String::new();
    for c in cases {
        match c.arg {
            FmtArg::Float(x) => input.push_str(&format!("F {:x} {}\n", x.to_bits(), c.spec)),
            FmtArg::Int(v) => {
                let long = c.spec.contains('l') || c.spec.contains('j');
                input.push_str(&format!(
                    "{} {} {}\n",
                    if long { 'L' } else { 'I' },
                    v,
                    c.spec
                ));
            }
        }
    }
    let mut child = Command::new(oracle())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("run oracle");
    let mut stdin = child.stdin.take().expect("oracle stdin");
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let output = child.wait_with_output().expect("oracle output");
    writer
        .join()
        .expect("writer thread")
        .expect("write to oracle");
    assert!(
        output.status.success(),
        "oracle failed: {:?}",
        output.status
    );
    let text = String::from_utf8(output.stdout).expect("oracle output is UTF-8");
    let lines: Vec<&str> = text.split('\n').collect();
    assert_eq!(
        lines.len(),
        cases.len() + 1,
        "oracle printed a wrong number of lines"
    );
    let mut bad = Vec::new();
    for (c, want) in cases.iter().zip(lines) {
        let got = c_format(&c.spec, &[c.arg]);
        if got.as_deref() != Ok(want) {
            bad.push(format!(
                "{:?} {:?}: glibc {:?}, ours {:?}",
                c.spec, c.arg, want, got
            ));
        }
    }
    bad
}

fn assert_all_match(cases: &[Case]) {
    let bad = mismatches(cases);
    assert!(
        bad.is_empty(),
        "{} of {} cases differ from glibc, first ones:\n{}",
        bad.len(),
        cases.len(),
        bad.iter().take(30).cloned().collect::<Vec<_>>().join("\n")
    );
}

/// The formats LAMMPS uses, plus flag/width/precision combinations.
const FLOAT_SPECS: &[&str] = &[
    "%12.8g",
    "%g",
    "%.17g",
    "%-1.16e",
    "%.15g",
    "%.20g",
    "%10.6f",
    "%.6g",
    "%e",
    "%f",
    "%E",
    "%G",
    "%F",
    "%.0f",
    "%.0e",
    "%.0g",
    "%.f",
    "%.e",
    "%.g",
    "%#.0f",
    "%#.0e",
    "%#g",
    "%#.3g",
    "%#.0g",
    "%#.1g",
    "%#.2g",
    "%#.10g",
    "%#.17g",
    "%+g",
    "% g",
    "%+.3e",
    "% 12.4f",
    "%012.4f",
    "%-12.4f|",
    "%+015.6e",
    "%-+15.6e|",
    "%020.10g",
    "%.1g",
    "%.2g",
    "%.3f",
    "%.2f",
    "%.1f",
    "%.10e",
    "%.16e",
    "%.30e",
    "%.40f",
    "%.25g",
    "%8.3G",
    "%lf",
    "%le",
    "%lg",
    "x = %.17g!",
    "%5g",
    "%1.1e",
    "%.99g",
];

const INT_SPECS: &[&str] = &[
    "%8ld", "%8d", "%d", "%i", "%ld", "%lld", "%5d", "%-5d|", "%05d", "%+d", "% d", "%.3d",
    "%8.3d", "%08.3d", "%.0d", "%.d", "%x", "%X", "%#x", "%#X", "%o", "%#o", "%#.0o", "%u", "%lu",
    "%lx", "%08lX", "%-#10x|", "%hd", "%+5ld", "%+.0ld", "%%%d%%",
];

fn special_doubles() -> Vec<f64> {
    let mut v = vec![
        0.0,
        -0.0,
        0.5,
        1.5,
        2.5,
        -2.5,
        0.125,
        0.375,
        1.0000005,
        0.0086602540378,
        1.0,
        9.5,
        99.5,
        0.05,
        0.15,
        0.25,
        0.35,
        1e-4,
        9.9999e-5,
        0.000099999995,
        123456.5,
        999999.5,
        9999995.0,
        0.0013089969389957472,
        1.308996938995747e-3,
        -0.0047265889114482488,
        0.05000000000000000277,
        1e15,
        1e16,
        1e17,
        1e21,
        1e22,
        1e23,
        1.7976931348623157e308,
        5e-324,
        2.2250738585072014e-308,
        2.225073858507201e-308,
        1e-310,
        -4.9406564584124654e-324,
        1e300,
        1e-300,
        123.456,
        0.1,
        0.2,
        0.3,
        1.0 / 3.0,
        2.0 / 3.0,
        9.999999999999999e22,
        4503599627370496.5,
        9007199254740993.0,
        1e100,
        99.99999,
        999.9999,
        9.9999999,
        999999.9,
        0.099999999,
        9.9999999e-5,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
        6.02214076e23,
        1.380649e-23,
    ];
    // Halfway cases at each decimal place: k + 0.5 scaled by powers of two are exact.
    for k in 0..40 {
        let base = (k as f64) + 0.5;
        v.push(base);
        v.push(base / 8.0);
        v.push(base / 1024.0);
        v.push(-base * 1e-3);
    }
    for e in -320..=308 {
        v.push(10f64.powi(e));
        v.push(-1.5 * 10f64.powi(e));
        v.push(9.999999 * 10f64.powi(e));
    }
    v
}

#[test]
fn lammps_and_edge_float_formats_match_glibc() {
    let mut cases = Vec::new();
    for spec in FLOAT_SPECS {
        for &x in &special_doubles() {
            cases.push(float_case(spec, x));
        }
    }
    assert_all_match(&cases);
}

#[test]
fn random_doubles_match_glibc() {
    // splitmix64: deterministic, covers every exponent and mantissa pattern.
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let mut cases = Vec::new();
    for i in 0..20_000 {
        let bits = next();
        // Half raw bit patterns (all magnitudes, NaN payloads), half moderate values.
        let x = if i % 2 == 0 {
            f64::from_bits(bits)
        } else {
            let m = (bits >> 11) as f64 / (1u64 << 53) as f64;
            let e = (bits % 41) as i32 - 20;
            (m - 0.5) * 10f64.powi(e)
        };
        let spec = FLOAT_SPECS[(next() as usize) % FLOAT_SPECS.len()];
        cases.push(float_case(spec, x));
        cases.push(float_case("%12.8g", x));
        cases.push(float_case("%g", x));
    }
    assert_all_match(&cases);
}

#[test]
fn ints_match_glibc() {
    let values: &[i64] = &[
        0,
        1,
        -1,
        7,
        8,
        9,
        10,
        -10,
        99,
        100,
        12345678,
        123456789,
        -123456789,
        2147483647,
        -2147483648,
        255,
        4096,
        -4096,
        65535,
        32767,
        -32768,
    ];
    let longs: &[i64] = &[
        i64::MAX,
        i64::MIN,
        1 << 40,
        -(1 << 40),
        4294967296,
        4294967295,
    ];
    let mut cases = Vec::new();
    for spec in INT_SPECS {
        for &v in values {
            if spec.contains('h') && !(-32768..=32767).contains(&v) {
                continue; // %hd truncates in C; callers pass shorts there
            }
            cases.push(int_case(spec, v));
        }
        if spec.contains('l') {
            for &v in longs {
                cases.push(int_case(spec, v));
            }
        }
    }
    assert_all_match(&cases);
}

#[test]
fn fmt_g_is_percent_dot_g() {
    let mut cases = Vec::new();
    for p in 0..=20 {
        for &x in &special_doubles() {
            let spec = format!("%.{p}g");
            cases.push(float_case(&spec, x));
            assert_eq!(c_format(&spec, &[FmtArg::Float(x)]).ok(), Some(fmt_g(x, p)));
        }
    }
    assert_all_match(&cases);
}

#[test]
fn int_to_float_conversion_is_the_double() {
    assert_eq!(c_format("%g", &[FmtArg::Int(3)]).as_deref(), Ok("3"));
    assert_eq!(
        c_format("%12.8g", &[FmtArg::Int(-1234567890)]).as_deref(),
        Ok("-1.2345679e+09")
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn proptest_batches_match_glibc(
        xs in proptest::collection::vec(any::<f64>(), 200),
        widths in proptest::collection::vec((0usize..25, proptest::option::of(0usize..25), 0usize..4, 0usize..6), 200),
    ) {
        let mut cases = Vec::new();
        for (x, (w, p, flag, kind)) in xs.iter().zip(&widths) {
            let flag = ["", "-", "+", "0"][*flag];
            let kind = ["e", "f", "g", "E", "G", "F"][*kind];
            let prec = p.map(|p| format!(".{p}")).unwrap_or_default();
            // %f of huge values is long but fine; keep it anyway.
            cases.push(float_case(&format!("%{flag}{w}{prec}{kind}|"), *x));
        }
        let bad = mismatches(&cases);
        prop_assert!(bad.is_empty(), "{}", bad.join("\n"));
    }
}
