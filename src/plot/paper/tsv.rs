//! The run indexes the sweep tools write (runs.tsv, accuracy.tsv: a header line, then one
//! tab-separated run per line), read one way so every error names the file and line alike.

use crate::plot::PlotError;
use std::str::FromStr;

/// One data line of an index, with `fields` fields.
pub(super) struct Row<'a> {
    pub f: Vec<&'a str>,
    what: &'a str,
    n: usize,
    line: &'a str,
    fields: usize,
}

impl Row<'_> {
    /// "WHAT:LINE" for an error about this row.
    pub fn at(&self) -> String {
        format!("{}:{}", self.what, self.n)
    }

    /// The error for a malformed row.
    pub fn bad(&self) -> String {
        format!(
            "{}: expected {} tab-separated fields, got {:?}",
            self.at(),
            self.fields,
            self.line
        )
    }

    /// Field `i` parsed as a `T`, or [`Row::bad`].
    pub fn parse<T: FromStr>(&self, i: usize) -> Result<T, PlotError> {
        self.f[i].parse().map_err(|_| self.bad().into())
    }
}

/// The data rows of index `text` (named `what` in errors): blank lines skipped, each row
/// checked to have `fields` fields, in file order so the first bad line is reported.
pub(super) fn rows<'a>(
    text: &'a str,
    what: &'a str,
    fields: usize,
) -> impl Iterator<Item = Result<Row<'a>, PlotError>> {
    text.lines()
        .enumerate()
        .skip(1)
        .filter(|(_, line)| !line.trim().is_empty())
        .map(move |(n, line)| {
            let row = Row {
                f: line.split('\t').collect(),
                what,
                n: n + 1,
                line,
                fields,
            };
            if row.f.len() == fields {
                Ok(row)
            } else {
                Err(row.bad().into())
            }
        })
}

#[cfg(test)]
mod tests {
    use super::rows;

    #[test]
    fn rows_skip_header_and_blanks_and_name_file_and_line() {
        let text = "a\tb\n1\t2\n\n  \n3\tx\n4\n";
        let mut it = rows(text, "runs.tsv", 2);
        let r = it.next().unwrap().unwrap();
        assert_eq!((r.f.clone(), r.parse::<u32>(1)), (vec!["1", "2"], Ok(2)));
        let r = it.next().unwrap().unwrap();
        assert_eq!(r.at(), "runs.tsv:5");
        assert_eq!(
            r.parse::<f64>(1),
            Err("runs.tsv:5: expected 2 tab-separated fields, got \"3\\tx\"".into())
        );
        assert_eq!(
            it.next().unwrap().err().unwrap().to_string(),
            "runs.tsv:6: expected 2 tab-separated fields, got \"4\""
        );
        assert!(it.next().is_none());
    }
}
