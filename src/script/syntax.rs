//! Input syntax as LAMMPS 2021 reads it: logical lines, comments, quotes, words.
//!
//! Text is kept as a sequence of [`Ch`]: a character plus the place in a source file it
//! came from, so every word (also one produced by `$`-substitution or an `if` command
//! string) can be traced back to its file, line and column.
//!
//! Facts (from LAMMPS's input.cpp, checked with lmp):
//! * A physical line whose last non-blank character is `&` continues on the next line:
//!   the `&` and the blanks after it are dropped and the next line is appended directly
//!   (no space is inserted). This is decided before comments are stripped.
//! * A line with an odd number of `"""` continues too, keeping its newline.
//! * `#` starts a comment unless it is inside '...', "..." or """...""" (quotes count
//!   wherever they appear in the line).
//! * A word that starts with a quote extends to the matching quote, which must be
//!   followed by white space or the end of the line; the quotes are removed.

mod input;

use super::command::Word;
use crate::diag::{Diagnostic, FileId, Span};
pub use input::Src;
use nom::branch::alt;
use nom::bytes::complete::{tag, take_till, take_till1, take_until, take_while, take_while1};
use nom::combinator::opt;
use nom::multi::fold_many0;
use nom::sequence::{pair, preceded, terminated};
use nom::{IResult, Parser};

/// Where one character of a logical line came from. `len` is 1 for a character read
/// from the file and the length of the whole reference for text produced by `${x}`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Origin {
    pub file: FileId,
    pub line: u32,
    pub col: u32,
    pub len: u32,
}

/// A character with its origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ch {
    pub c: char,
    pub o: Origin,
}

pub type Text = Vec<Ch>;

pub fn to_string(t: &[Ch]) -> String {
    t.iter().map(|c| c.c).collect()
}

/// Text with every character at the same origin (for strings from outside a file).
pub fn text_at(s: &str, o: Origin) -> Text {
    s.chars().map(|c| Ch { c, o }).collect()
}

/// The span covering `t` (when it lies on one source line; else the first character).
pub fn span_of(t: &[Ch]) -> Option<Span> {
    let first = t.first()?.o;
    let last = t.last()?.o;
    let len = if first.file == last.file && first.line == last.line && last.col >= first.col {
        (last.col + last.len).saturating_sub(first.col).max(1)
    } else {
        first.len.max(1)
    };
    Some(Span {
        file: first.file,
        line: first.line,
        col: first.col,
        len,
    })
}

/// A source file split into physical lines (each with its newline, if any).
#[derive(Clone, Debug)]
pub struct Lines {
    pub file: FileId,
    pub lines: Vec<String>,
}

impl Lines {
    pub fn new(file: FileId, text: &str) -> Self {
        Lines {
            file,
            lines: text.split_inclusive('\n').map(str::to_string).collect(),
        }
    }
}

/// `"""`, the triple quote.
const TRIPLE: &str = "\"\"\"";

/// How many `"""` the text holds, counted left to right without overlap.
fn count_triple(t: &[Ch]) -> usize {
    let triples = fold_many0(
        preceded(take_until(TRIPLE), tag(TRIPLE)),
        || 0usize,
        |n, _| n + 1,
    );
    let r: IResult<Src, usize> = terminated(triples, take_while(|_| true)).parse(Src(t));
    r.map_or(0, |(_, n)| n)
}

/// Index after the last non-blank character (0 when the text is all blank), read as
/// runs of blanks and non-blanks.
fn content_end(t: &[Ch]) -> usize {
    let mut runs = fold_many0(
        pair(take_while(is_space), take_while1(|c| !is_space(c))),
        || (0usize, 0usize),
        |(read, _), (blank, word): (Src, Src)| {
            let end = read + blank.len() + word.len();
            (end, end)
        },
    );
    let r: IResult<Src, (usize, usize)> = runs.parse(Src(t));
    r.map_or(0, |(_, (_, end))| end)
}

fn is_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r')
}

/// Read the next logical line starting at physical line `*pos`; `None` at end of file.
pub fn read_logical(src: &Lines, pos: &mut usize) -> Option<Text> {
    let mut buf: Text = Vec::new();
    let mut keep = 0usize;
    loop {
        let Some(phys) = src.lines.get(*pos) else {
            // At end of file LAMMPS keeps the buffer as read, including a trailing `&`.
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
            // Last line without a newline: taken as it is.
            keep = buf.len();
            continue;
        }
        // `end` is one past the last non-blank character.
        let end = content_end(&buf);
        if end > 0 && buf[end - 1].c == '&' {
            keep = end - 1;
            continue;
        }
        if count_triple(&buf) % 2 == 1 {
            // LAMMPS keeps one character after the text: the newline, or the first blank.
            keep = (end + 1).min(buf.len());
            continue;
        }
        buf.truncate(end);
        return Some(buf);
    }
}

/// The ASCII character LAMMPS 2021 substitutes for a Unicode look-alike (non-breaking
/// and other spaces, typographic quotes, minus and plus signs, byte-order mark).
pub fn ascii_equivalent(c: char) -> Option<char> {
    Some(match c {
        '\u{00a0}'
        | '\u{2000}'..='\u{200b}'
        | '\u{202f}'
        | '\u{2060}'
        | '\u{2063}'
        | '\u{feff}' => ' ',
        '\u{02d6}' | '\u{2064}' => '+',
        '\u{02d7}' | '\u{2212}' => '-',
        '\u{2018}' | '\u{2019}' => '\'',
        '\u{201c}' | '\u{201d}' => '"',
        _ => return None,
    })
}

/// Replace known Unicode look-alikes by ASCII; returns whether the text had any
/// non-ASCII character (LAMMPS then warns once).
pub fn ascii_substitute(t: &mut [Ch]) -> bool {
    let mut any = false;
    for ch in t.iter_mut() {
        if !ch.c.is_ascii() {
            any = true;
            if let Some(a) = ascii_equivalent(ch.c) {
                ch.c = a;
            }
        }
    }
    any
}

/// Tracks LAMMPS's quote state while scanning a line left to right.
#[derive(Default)]
pub struct Quotes {
    /// 0 none, 1 single, 2 double, 3 triple.
    pub flag: u8,
}

impl Quotes {
    /// Update the state at position `i`; returns how many extra characters the quote
    /// token covers (2 for `"""`, else 0).
    pub fn step(&mut self, t: &[Ch], i: usize) -> usize {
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

/// A quoted run: `"""..."""`, `"..."` or `'...'`, or `None` when it is not closed.
fn quoted(i: Src) -> IResult<Src, Option<Src>> {
    let closed = |q| opt(terminated(take_until(q), tag(q)));
    alt((
        preceded(tag(TRIPLE), closed(TRIPLE)),
        preceded(tag("\""), closed("\"")),
        preceded(tag("'"), closed("'")),
    ))
    .parse(i)
}

/// Index of the `#` that starts a comment: the first one outside quotes. Quotes count
/// wherever they appear; after an unclosed quote there is no comment.
fn comment_start(t: &[Ch]) -> Option<usize> {
    let mut rest = Src(t);
    loop {
        let r: IResult<Src, Src> = take_till(|c| matches!(c, '#' | '"' | '\'')).parse(rest);
        let (after, _) = r.ok()?;
        if after.is_empty() {
            return None;
        }
        if after.0[0].c == '#' {
            return Some(t.len() - after.len());
        }
        match quoted(after) {
            Ok((next, Some(_))) => rest = next,
            _ => return None,
        }
    }
}

/// Drop a `#` comment (outside quotes) and everything after it.
pub fn strip_comment(t: &mut Text) {
    if let Some(i) = comment_start(t) {
        t.truncate(i);
    }
}

/// One word of a command line before conversion to a [`Word`].
#[derive(Clone, Debug)]
pub struct RawWord {
    /// The characters without the quotes.
    pub chars: Text,
    /// The characters including the quotes (for the span).
    pub whole: Text,
    pub quoted: bool,
}

impl RawWord {
    pub fn text(&self) -> String {
        to_string(&self.chars)
    }

    pub fn span(&self, fallback: Span) -> Span {
        span_of(&self.whole).unwrap_or(fallback)
    }

    pub fn to_word(&self, fallback: Span) -> Word {
        Word {
            text: self.text(),
            span: self.span(fallback),
            quoted: self.quoted,
        }
    }
}

fn err_at(t: &[Ch], msg: &str, fallback: Span) -> Diagnostic {
    Diagnostic::error_at(span_of(t).unwrap_or(fallback), msg)
}

/// What the word lexer found at the start of the remaining text.
enum Lexeme<'a> {
    /// A quoted word: the text between the quotes, and what follows the closing quote.
    Quoted(Src<'a>, Src<'a>),
    /// An opening quote never closed.
    Unbalanced,
    /// A word without quotes (it ends at a blank).
    Bare(Src<'a>),
}

/// The next word of a line (leading blanks already skipped, the text not empty). A word
/// that starts with a quote runs to the matching quote, as LAMMPS's `nextword` reads it.
fn lexeme(i: Src<'_>) -> IResult<Src<'_>, Lexeme<'_>> {
    let closed = |q| {
        move |i| -> IResult<Src, Lexeme> {
            let r: IResult<Src, Src> = terminated(take_until(q), tag(q)).parse(i);
            Ok(match r {
                Ok((rest, inner)) => (rest, Lexeme::Quoted(inner, rest)),
                Err(_) => (i, Lexeme::Unbalanced),
            })
        }
    };
    alt((
        preceded(tag(TRIPLE), closed(TRIPLE)),
        preceded(tag("\""), closed("\"")),
        preceded(tag("'"), closed("'")),
        take_till1(is_space).map(Lexeme::Bare),
    ))
    .parse(i)
}

/// Split a (comment-stripped, substituted) line into words as LAMMPS's `nextword` does.
pub fn split_words(t: &[Ch], fallback: Span) -> Result<Vec<RawWord>, Diagnostic> {
    let mut words = Vec::new();
    let at = |s: Src| t.len() - s.len();
    let mut rest = Src(t);
    loop {
        let r: IResult<Src, Src> = take_while(is_space).parse(rest);
        let Ok((start, _)) = r else {
            return Ok(words);
        };
        if start.is_empty() {
            return Ok(words);
        }
        let i = at(start);
        let Ok((after, lex)) = lexeme(start) else {
            return Ok(words);
        };
        match lex {
            Lexeme::Unbalanced => {
                return Err(err_at(&t[i..], "Unbalanced quotes in input line", fallback));
            }
            Lexeme::Quoted(inner, next) => {
                let end = at(next);
                if next.0.first().is_some_and(|c| !is_space(c.c)) {
                    return Err(err_at(
                        &t[i..=end],
                        "Input line quote not followed by white-space",
                        fallback,
                    ));
                }
                words.push(RawWord {
                    chars: inner.0.to_vec(),
                    whole: t[i..end].to_vec(),
                    quoted: true,
                });
                rest = next;
            }
            Lexeme::Bare(w) => {
                words.push(RawWord {
                    chars: w.0.to_vec(),
                    whole: w.0.to_vec(),
                    quoted: false,
                });
                rest = after;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(s: &str) -> Vec<String> {
        let src = Lines::new(0, s);
        let mut pos = 0;
        let mut out = Vec::new();
        while let Some(t) = read_logical(&src, &mut pos) {
            out.push(to_string(&t));
        }
        out
    }

    fn words(s: &str) -> Result<Vec<String>, String> {
        let mut t = text_at(
            s,
            Origin {
                file: 0,
                line: 1,
                col: 1,
                len: 1,
            },
        );
        // Give each character its own column.
        for (k, c) in t.iter_mut().enumerate() {
            c.o.col = k as u32 + 1;
        }
        strip_comment(&mut t);
        split_words(&t, Span::default())
            .map(|w| w.iter().map(|w| w.text()).collect())
            .map_err(|d| d.message)
    }

    #[test]
    fn continuation_joins_without_space() {
        assert_eq!(lines("a b &\n c\nd\n"), vec!["a b  c", "d"]);
        assert_eq!(lines("ab&  \ncd\n"), vec!["abcd"]);
        // A comment does not stop continuation (it is decided first).
        assert_eq!(lines("a # x &\nb\n"), vec!["a # x b"]);
        assert_eq!(lines("last"), vec!["last"]);
        assert_eq!(lines("x   \n\n"), vec!["x", ""]);
    }

    #[test]
    fn triple_quotes_span_lines() {
        assert_eq!(
            lines("print \"\"\"a\nb\"\"\"\nnext\n"),
            vec!["print \"\"\"a\nb\"\"\"", "next"]
        );
    }

    #[test]
    fn comments_and_quotes() {
        assert_eq!(words("print 'a # b' # c").unwrap(), vec!["print", "a # b"]);
        assert_eq!(words("a \"x y\" 'z'").unwrap(), vec!["a", "x y", "z"]);
        assert_eq!(
            words("a \"\"\"x \"y\" z\"\"\"").unwrap(),
            vec!["a", "x \"y\" z"]
        );
        assert_eq!(words("a b\"c d\"").unwrap(), vec!["a", "b\"c", "d\""]);
        assert!(words("a \"x").unwrap_err().contains("Unbalanced quotes"));
        assert!(words("a \"x\"y")
            .unwrap_err()
            .contains("not followed by white-space"));
        assert_eq!(words("   ").unwrap(), Vec::<String>::new());
    }

    #[test]
    fn spans_point_at_words() {
        let src = Lines::new(3, "  units   si\nfoo \"bar baz\"\n");
        let mut pos = 0;
        let t = read_logical(&src, &mut pos).unwrap();
        let w = split_words(&t, Span::default()).unwrap();
        assert_eq!(
            w[1].span(Span::default()),
            Span {
                file: 3,
                line: 1,
                col: 11,
                len: 2
            }
        );
        let t = read_logical(&src, &mut pos).unwrap();
        let w = split_words(&t, Span::default()).unwrap();
        assert_eq!(
            w[1].span(Span::default()),
            Span {
                file: 3,
                line: 2,
                col: 5,
                len: 9
            }
        );
    }
}
