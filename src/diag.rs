//! Source files, spans and rendered diagnostics.
//!
//! Every word keeps a [`Span`] back to the file it came from, through `include` and
//! `$`-substitution, so an error can name file, line, column and the offending word.

/// The exit code of every error lmp-rs reports (bad input, unreadable files); 1 is kept
/// for "differ" (diff, verify).
pub const EXIT_ERROR: i32 = 2;

use std::fmt::Write as _;

/// Index of a file in a [`SourceMap`].
pub type FileId = u32;

/// A place in a source file: 1-based line and column, length in characters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize)]
pub struct Span {
    pub file: FileId,
    pub line: u32,
    pub col: u32,
    pub len: u32,
}

/// One source file as read (the raw text is kept so diagnostics can quote it).
#[derive(Clone, Debug)]
pub struct SourceFile {
    pub path: String,
    pub text: String,
}

/// All files read during a session; spans index into it.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    pub files: Vec<SourceFile>,
}

impl SourceMap {
    pub fn add(&mut self, path: impl Into<String>, text: impl Into<String>) -> FileId {
        self.files.push(SourceFile {
            path: path.into(),
            text: text.into(),
        });
        (self.files.len() - 1) as FileId
    }

    pub fn path(&self, file: FileId) -> &str {
        self.files
            .get(file as usize)
            .map(|f| f.path.as_str())
            .unwrap_or("<unknown>")
    }

    /// The text of 1-based `line` of `file`, without its newline.
    pub fn line_text(&self, file: FileId, line: u32) -> Option<&str> {
        let f = self.files.get(file as usize)?;
        f.text.lines().nth(line.checked_sub(1)? as usize)
    }

    /// Render a diagnostic like a compiler: `error: msg`, `--> file:line:col`, the source
    /// line and a caret under the offending word, then any help.
    pub fn render(&self, d: &Diagnostic) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{}: {}", d.severity.label(), d.message);
        if let Some(sp) = d.span {
            let _ = writeln!(s, "  --> {}:{}:{}", self.path(sp.file), sp.line, sp.col);
            if let Some(text) = self.line_text(sp.file, sp.line) {
                let num = sp.line.to_string();
                let pad = " ".repeat(num.len());
                let _ = writeln!(s, "{pad} |");
                let _ = writeln!(s, "{num} | {text}");
                let lead: String = text
                    .chars()
                    .take(sp.col.saturating_sub(1) as usize)
                    .map(|c| if c == '\t' { '\t' } else { ' ' })
                    .collect();
                let carets = "^".repeat(sp.len.max(1) as usize);
                let _ = writeln!(s, "{pad} | {lead}{carets}");
            }
        }
        if let Some(expanded) = &d.expanded {
            let _ = writeln!(s, "  = after substitution: {expanded}");
        }
        if let Some(h) = &d.help {
            let _ = writeln!(s, "  = help: {h}");
        }
        if d.is_unsupported() {
            let _ = writeln!(
                s,
                "  = note: LAMMPS (or LIGGGHTS) accepts this; lmp-rs does not implement it yet"
            );
        }
        s
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Severity {
    Error,
    Warning,
}

impl Severity {
    pub fn label(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

/// A problem found in a deck or during a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Diagnostic {
    pub severity: Severity,
    pub message: String,
    pub span: Option<Span>,
    /// The command line after substitution, when it differs from the source text.
    pub expanded: Option<String>,
    pub help: Option<String>,
}

impl Diagnostic {
    pub fn error(message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            message: message.into(),
            span: None,
            expanded: None,
            help: None,
        }
    }

    pub fn error_at(span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            span: Some(span),
            ..Diagnostic::error(message)
        }
    }

    pub fn warning(message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(message)
        }
    }

    pub fn with_span(mut self, span: Span) -> Self {
        if self.span.is_none() {
            self.span = Some(span);
        }
        self
    }

    /// A refusal of something the real binaries run (a style or keyword lmp-rs lacks),
    /// as opposed to an error in the deck.
    pub fn is_unsupported(&self) -> bool {
        let m = &self.message;
        m.contains("not supported by lmp-rs") || m.contains("not supported yet")
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

impl std::fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for Diagnostic {}

/// The closest of `candidates` to `word` (edit distance at most 2, or a third of its
/// length), for "did you mean" hints.
pub fn suggest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(2);
    candidates
        .into_iter()
        .map(|c| (edit_distance(word, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_near_names() {
        assert_eq!(
            suggest("pair_stlye", ["pair_style", "pair_coeff"]),
            Some("pair_style")
        );
        assert_eq!(suggest("zzz", ["pair_style"]), None);
    }

    #[test]
    fn renders_caret_under_word() {
        let mut sm = SourceMap::default();
        let f = sm.add("in.x", "units si\npair_stlye granular\n");
        let d = Diagnostic::error_at(
            Span {
                file: f,
                line: 2,
                col: 1,
                len: 10,
            },
            "Unknown command",
        )
        .with_help("did you mean `pair_style`?");
        let r = sm.render(&d);
        assert!(r.contains("--> in.x:2:1"), "{r}");
        assert!(r.contains("2 | pair_stlye granular"), "{r}");
        assert!(r.contains("  | ^^^^^^^^^^"), "{r}");
    }
}
