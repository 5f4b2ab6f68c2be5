//! Lexing time of the 621 Debian example decks (/usr/share/lammps/examples/**/in.*):
//! today's nom lexer (lmp_rs::script::syntax) against the hand-written one it replaced
//! (kept below, verbatim, as `old`). Both must give the same words, spans and errors.
//!
//! `cargo bench --bench lexer [-- RUNS]` (release profile; prints the median of RUNS,
//! default 21, per lexer, in ms for all decks: logical lines, comments, words).

use lmp_rs::diag::Span;
use lmp_rs::script::syntax::{self, Lines, RawWord};
use std::time::Instant;

mod old {
    use lmp_rs::diag::{Diagnostic, Span};
    use lmp_rs::script::syntax::{span_of, Ch, Lines, Origin, RawWord, Text};

    fn count_triple(t: &[Ch]) -> usize {
        let mut n = 0;
        let mut i = 0;
        while i + 3 <= t.len() {
            if t[i].c == '"' && t[i + 1].c == '"' && t[i + 2].c == '"' {
                n += 1;
                i += 3;
            } else {
                i += 1;
            }
        }
        n
    }

    fn is_space(c: char) -> bool {
        matches!(c, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r')
    }

    pub fn read_logical(src: &Lines, pos: &mut usize) -> Option<Text> {
        let mut buf: Text = Vec::new();
        let mut keep = 0usize;
        loop {
            let Some(phys) = src.lines.get(*pos) else {
                return if keep > 0 { Some(buf) } else { None };
            };
            let lineno = (*pos + 1) as u32;
            *pos += 1;
            buf.truncate(keep);
            for (k, c) in phys.chars().enumerate() {
                buf.push(Ch {
                    c,
                    o: Origin {
                        file: src.file,
                        line: lineno,
                        col: k as u32 + 1,
                        len: 1,
                    },
                });
            }
            if buf.last().map(|c| c.c) != Some('\n') {
                keep = buf.len();
                continue;
            }
            let mut m = buf.len() as isize - 1;
            while m >= 0 && is_space(buf[m as usize].c) {
                m -= 1;
            }
            if m >= 0 && buf[m as usize].c == '&' {
                keep = m as usize;
                continue;
            }
            if count_triple(&buf) % 2 == 1 {
                keep = ((m + 2) as usize).min(buf.len());
                continue;
            }
            buf.truncate((m + 1) as usize);
            return Some(buf);
        }
    }

    #[derive(Default)]
    struct Quotes {
        flag: u8,
    }

    impl Quotes {
        fn step(&mut self, t: &[Ch], i: usize) -> usize {
            let triple = i + 2 < t.len() && t[i].c == '"' && t[i + 1].c == '"' && t[i + 2].c == '"';
            match self.flag {
                0 => {
                    if triple {
                        self.flag = 3;
                        return 2;
                    } else if t[i].c == '"' {
                        self.flag = 2;
                    } else if t[i].c == '\'' {
                        self.flag = 1;
                    }
                }
                3 if triple => {
                    self.flag = 0;
                    return 2;
                }
                2 if t[i].c == '"' => self.flag = 0,
                1 if t[i].c == '\'' => self.flag = 0,
                _ => {}
            }
            0
        }
    }

    pub fn strip_comment(t: &mut Text) {
        let mut q = Quotes::default();
        let mut i = 0;
        while i < t.len() {
            if t[i].c == '#' && q.flag == 0 {
                t.truncate(i);
                return;
            }
            i += q.step(t, i) + 1;
        }
    }

    fn err_at(t: &[Ch], msg: &str, fallback: Span) -> Diagnostic {
        Diagnostic::error_at(span_of(t).unwrap_or(fallback), msg)
    }

    pub fn split_words(t: &[Ch], fallback: Span) -> Result<Vec<RawWord>, Diagnostic> {
        let mut words = Vec::new();
        let mut i = 0;
        let n = t.len();
        loop {
            while i < n && is_space(t[i].c) {
                i += 1;
            }
            if i >= n {
                return Ok(words);
            }
            let triple = i + 2 < n && t[i].c == '"' && t[i + 1].c == '"' && t[i + 2].c == '"';
            let (qlen, quote) = if triple {
                (3, Some('"'))
            } else if t[i].c == '"' || t[i].c == '\'' {
                (1, Some(t[i].c))
            } else {
                (0, None)
            };
            match quote {
                Some(q) => {
                    let start = i + qlen;
                    let mut j = start;
                    let stop = loop {
                        if j + qlen > n {
                            break None;
                        }
                        if (0..qlen).all(|k| t[j + k].c == q) {
                            break Some(j);
                        }
                        j += 1;
                    };
                    let Some(stop) = stop else {
                        return Err(err_at(&t[i..], "Unbalanced quotes in input line", fallback));
                    };
                    let after = stop + qlen;
                    if after < n && !is_space(t[after].c) {
                        return Err(err_at(
                            &t[i..=after],
                            "Input line quote not followed by white-space",
                            fallback,
                        ));
                    }
                    words.push(RawWord {
                        chars: t[start..stop].to_vec(),
                        whole: t[i..after].to_vec(),
                        quoted: true,
                    });
                    i = after + 1;
                }
                None => {
                    let start = i;
                    while i < n && !is_space(t[i].c) {
                        i += 1;
                    }
                    words.push(RawWord {
                        chars: t[start..i].to_vec(),
                        whole: t[start..i].to_vec(),
                        quoted: false,
                    });
                    i += 1;
                }
            }
        }
    }
}

/// What a lexer made of one deck: per logical line, the words (text, span, quoted) or
/// the error (message, span).
type Lexed = Vec<LineWords>;

/// One logical line's words (text, span, quoted), or its error (message, span).
type LineWords = Result<Vec<(String, Span, bool)>, (String, Option<Span>)>;

fn summarise(r: Result<Vec<RawWord>, lmp_rs::diag::Diagnostic>) -> LineWords {
    r.map(|ws| {
        ws.iter()
            .map(|w| (w.text(), w.span(Span::default()), w.quoted))
            .collect()
    })
    .map_err(|d| (d.message.clone(), d.span))
}

fn lex_new(src: &Lines) -> Lexed {
    let mut out = Vec::new();
    let mut pos = 0;
    while let Some(mut line) = syntax::read_logical(src, &mut pos) {
        syntax::strip_comment(&mut line);
        out.push(summarise(syntax::split_words(&line, Span::default())));
    }
    out
}

fn lex_old(src: &Lines) -> Lexed {
    let mut out = Vec::new();
    let mut pos = 0;
    while let Some(mut line) = old::read_logical(src, &mut pos) {
        old::strip_comment(&mut line);
        out.push(summarise(old::split_words(&line, Span::default())));
    }
    out
}

/// Only the lexing, for timing (the words are counted so nothing is optimised away).
fn time(decks: &[Lines], new: bool) -> f64 {
    let t0 = Instant::now();
    let mut n = 0usize;
    for src in decks {
        let mut pos = 0;
        if new {
            while let Some(mut line) = syntax::read_logical(src, &mut pos) {
                syntax::strip_comment(&mut line);
                n += syntax::split_words(&line, Span::default()).map_or(1, |w| w.len());
            }
        } else {
            while let Some(mut line) = old::read_logical(src, &mut pos) {
                old::strip_comment(&mut line);
                n += old::split_words(&line, Span::default()).map_or(1, |w| w.len());
            }
        }
    }
    std::hint::black_box(n);
    t0.elapsed().as_secs_f64() * 1e3
}

fn decks(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            decks(&p, out);
        } else if p
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with("in."))
        {
            out.push(p);
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let runs: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(21);
    let mut paths = Vec::new();
    decks(
        std::path::Path::new("/usr/share/lammps/examples"),
        &mut paths,
    );
    paths.sort();
    let decks: Vec<Lines> = paths
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            let b = std::fs::read(p).ok()?;
            Some(Lines::new(k as u32, &String::from_utf8_lossy(&b)))
        })
        .collect();
    let lines: usize = decks.iter().map(|d| d.lines.len()).sum();
    let bytes: usize = decks.iter().flat_map(|d| &d.lines).map(String::len).sum();
    for (d, p) in decks.iter().zip(&paths) {
        assert!(lex_new(d) == lex_old(d), "lexers differ on {}", p.display());
    }
    println!(
        "{} decks, {lines} physical lines, {bytes} bytes: both lexers agree on every word, span and error",
        decks.len()
    );
    let (mut old, mut new) = (Vec::new(), Vec::new());
    for _ in 0..runs {
        old.push(time(&decks, false));
        new.push(time(&decks, true));
    }
    println!(
        "median of {runs} runs: hand-written {:.2} ms, nom {:.2} ms",
        median(old),
        median(new)
    );
}
