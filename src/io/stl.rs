//! STL triangle files, ASCII and binary, read as LIGGGHTS 3.8.0's `fix mesh/surface`
//! reads them (input_mesh_tri.cpp): which file is binary, which keywords count, what is
//! an error and its words. Where LIGGGHTS reads undefined memory or crashes (a vertex
//! line without three numbers, a word `atof` turns into 0, NaN or infinite coordinates),
//! this reader refuses the file and says what LIGGGHTS would do. Nothing here panics on
//! any bytes.
//!
//! What LIGGGHTS does and this reader reproduces:
//! * a file is binary when its first line's first word is not `solid` (a first line
//!   without words keeps the ASCII reading);
//! * lines are C lines: a `#` starts a comment, a line ending in `&` continues on the
//!   next (one logical line, counted once in LIGGGHTS's line numbers), trailing white
//!   space is dropped;
//! * words other than solid/endsolid/facet/endfacet/outer/endloop/vertex are ignored, the
//!   facet normal is never read, a missing `endsolid` at the end is accepted;
//! * a facet is kept at its `endfacet`, with the number of vertices read since the last
//!   `outer` (so a facet without a loop repeats the previous facet's vertices);
//! * binary: an 80-byte header, a little-endian u32 count, 50 bytes a facet (12 f32 and
//!   an attribute); reading stops after `count` facets, bytes after them are ignored, and
//!   a file that ends early (or says 0 facets) is "Corrupt STL file".

use std::fmt;

/// One facet: its three nodes and where it was (LIGGGHTS's line number of the `facet`
/// line in an ASCII file, the 1-based facet index in a binary one).
#[derive(Clone, Debug, PartialEq)]
pub struct StlFacet {
    pub nodes: [[f64; 3]; 3],
    pub line: usize,
}

/// The facets of one file, in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct StlFile {
    pub facets: Vec<StlFacet>,
    pub binary: bool,
}

/// An STL file that does not read: the file, where (line or facet), LIGGGHTS's words
/// when it has them, and what LIGGGHTS does when lmp-rs is stricter.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StlError {
    pub file: String,
    /// `line N` (ASCII, the physical line) or `facet N` (binary, 1-based).
    pub place: String,
    pub message: String,
    /// Set when LIGGGHTS accepts (or crashes on) what lmp-rs refuses.
    pub liggghts_note: Option<String>,
}

impl fmt::Display for StlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.file, self.place, self.message)
    }
}

impl std::error::Error for StlError {}

const CORRUPT: &str = "Corrupt or unknown STL file: ";

/// Read STL `bytes` (the contents of `file`, named in errors).
pub fn parse(bytes: &[u8], file: &str) -> Result<StlFile, StlError> {
    let lines = logical_lines(bytes);
    match lines.iter().find(|l| l.number == 1) {
        Some(first) if words(&first.text).first().is_some_and(|w| *w != "solid") => {
            read_binary(bytes, file)
        }
        _ => read_ascii(&lines, file),
    }
}

/// One line as LIGGGHTS's reader sees it: continuation lines joined, trailing white
/// space dropped, text after a NUL byte gone (`strlen`).
struct Line {
    /// LIGGGHTS's count (a continued line counts once).
    number: usize,
    /// The physical line it starts on (1-based), for messages.
    physical: usize,
    text: String,
}

fn logical_lines(bytes: &[u8]) -> Vec<Line> {
    let mut out = Vec::new();
    let mut physical = 0usize;
    let mut pending: Option<(usize, String)> = None;
    let mut rest = bytes;
    while !rest.is_empty() {
        let (raw, next) = match rest.iter().position(|&b| b == b'\n') {
            Some(k) => (&rest[..k], &rest[k + 1..]),
            None => (rest, &rest[rest.len()..]),
        };
        rest = next;
        physical += 1;
        let raw = match raw.iter().position(|&b| b == 0) {
            Some(k) => &raw[..k],
            None => raw,
        };
        let text = String::from_utf8_lossy(raw);
        let trimmed = text.trim_end_matches(|c: char| c.is_ascii_whitespace() || c == '\x0b');
        let (start, mut acc) = pending.take().unwrap_or((physical, String::new()));
        if let Some(head) = trimmed.strip_suffix('&') {
            acc.push_str(head);
            pending = Some((start, acc));
            continue;
        }
        acc.push_str(trimmed);
        out.push(Line {
            number: out.len() + 1,
            physical: start,
            text: acc,
        });
    }
    if let Some((start, acc)) = pending {
        out.push(Line {
            number: out.len() + 1,
            physical: start,
            text: acc,
        });
    }
    out
}

/// The words of a line, a `#` comment cut off (outside quotes, as LIGGGHTS's
/// `parse_nonlammps`).
fn words(text: &str) -> Vec<&str> {
    let mut quote: Option<char> = None;
    let mut end = text.len();
    for (k, c) in text.char_indices() {
        if c == '#' && quote.is_none() {
            end = k;
            break;
        }
        if Some(c) == quote {
            quote = None;
        } else if quote.is_none() && (c == '"' || c == '\'') {
            quote = Some(c);
        }
    }
    text[..end]
        .split(|c: char| c.is_ascii_whitespace() || c == '\x0b')
        .filter(|w| !w.is_empty())
        .collect()
}

fn read_ascii(lines: &[Line], file: &str) -> Result<StlFile, StlError> {
    let mut facets = Vec::new();
    let (mut in_solid, mut in_facet, mut in_loop) = (false, false, false);
    let mut vertices = [[0.0f64; 3]; 3];
    let mut n_vertex = 0usize;
    let mut facet_line = 0usize;
    for line in lines {
        let w = words(&line.text);
        let Some(&key) = w.first() else { continue };
        let err = |what: &str| StlError {
            file: file.to_string(),
            place: format!("line {}", line.physical),
            message: format!("{CORRUPT}{what}"),
            liggghts_note: None,
        };
        match key {
            "solid" => {
                if in_solid {
                    return Err(err(
                        "New solid object begins without closing prior solid object.",
                    ));
                }
                in_solid = true;
            }
            "endsolid" => {
                if !in_solid {
                    return Err(err("End of solid object found, but no begin."));
                }
                in_solid = false;
            }
            "facet" => {
                if in_facet {
                    return Err(err("New facet begins without closing prior facet."));
                }
                if !in_solid {
                    return Err(err("New facet begins outside solid object."));
                }
                in_facet = true;
                facet_line = line.number;
                if w.get(1) != Some(&"normal") {
                    let mut e = err("Facet normal not defined.");
                    if w.len() < 2 {
                        e.liggghts_note = Some(
                            "LIGGGHTS 3.8.0 crashes on a facet line without a second word".into(),
                        );
                    }
                    return Err(e);
                }
            }
            "endfacet" => {
                if !in_facet {
                    return Err(err("End of facet found, but no begin."));
                }
                in_facet = false;
                if n_vertex != 3 {
                    return Err(err("Number of vertices not equal to three (no triangle)."));
                }
                facets.push(StlFacet {
                    nodes: vertices,
                    line: facet_line,
                });
            }
            "outer" => {
                if in_loop {
                    return Err(err(
                        "New outer loop begins without closing prior outer loop.",
                    ));
                }
                if !in_facet {
                    return Err(err("New outer loop begins outside facet."));
                }
                in_loop = true;
                n_vertex = 0;
            }
            "endloop" => {
                if !in_loop {
                    return Err(err("End of outer loop found, but no begin."));
                }
                in_loop = false;
            }
            "vertex" => {
                if !in_loop {
                    return Err(err("Vertex found outside a loop."));
                }
                if n_vertex >= 3 {
                    return Err(err("Can not have more than 3 vertices in a facet (only triangular meshes supported)."));
                }
                vertices[n_vertex] = vertex(&w, file, line.physical)?;
                n_vertex += 1;
            }
            _ => {}
        }
    }
    Ok(StlFile {
        facets,
        binary: false,
    })
}

/// The three coordinates of a `vertex x y z` line: finite numbers, each a whole word.
fn vertex(w: &[&str], file: &str, physical: usize) -> Result<[f64; 3], StlError> {
    let mut v = [0.0; 3];
    for (d, c) in v.iter_mut().enumerate() {
        let bad = |message: String, note: &str| StlError {
            file: file.to_string(),
            place: format!("line {physical}"),
            message,
            liggghts_note: Some(note.to_string()),
        };
        let Some(word) = w.get(1 + d) else {
            return Err(bad(
                format!("vertex needs 3 coordinates, found {}", w.len() - 1),
                "LIGGGHTS 3.8.0 reads past the end of the line's words (it crashes)",
            ));
        };
        let x: f64 = word.parse().map_err(|_| {
            bad(
                format!("vertex coordinate '{word}' is not a number"),
                "LIGGGHTS 3.8.0 reads it with atof: its numeric prefix, or 0",
            )
        })?;
        if !x.is_finite() {
            return Err(bad(
                format!("vertex coordinate '{word}' is not finite"),
                "LIGGGHTS 3.8.0 takes it and computes with it",
            ));
        }
        *c = x;
    }
    Ok(v)
}

fn read_binary(bytes: &[u8], file: &str) -> Result<StlFile, StlError> {
    let corrupt = |facet: usize| StlError {
        file: file.to_string(),
        place: format!("facet {facet}"),
        message: "Corrupt STL file: Error in reading binary STL file.".into(),
        liggghts_note: None,
    };
    let count = bytes
        .get(80..84)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .ok_or_else(|| corrupt(1))? as usize;
    let mut facets = Vec::new();
    let mut at = 84usize;
    let mut k = 0usize;
    loop {
        k += 1;
        let Some(rec) = bytes.get(at..at + 50) else {
            return Err(corrupt(k));
        };
        at += 50;
        let mut nodes = [[0.0f64; 3]; 3];
        for (n, node) in nodes.iter_mut().enumerate() {
            for (d, c) in node.iter_mut().enumerate() {
                let o = 12 + 12 * n + 4 * d;
                let x = f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]);
                if !x.is_finite() {
                    return Err(StlError {
                        file: file.to_string(),
                        place: format!("facet {k}"),
                        message: format!("vertex {} coordinate {} is {x}", n + 1, d + 1),
                        liggghts_note: Some("LIGGGHTS 3.8.0 takes it and computes with it".into()),
                    });
                }
                *c = f64::from(x);
            }
        }
        facets.push(StlFacet { nodes, line: k });
        if k == count {
            break;
        }
    }
    Ok(StlFile {
        facets,
        binary: true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO: &str = "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";

    #[test]
    fn ascii_facets_and_lines() {
        let s = parse(TWO.as_bytes(), "t.stl").unwrap();
        assert!(!s.binary);
        assert_eq!(s.facets.len(), 2);
        assert_eq!(s.facets[0].line, 2);
        assert_eq!(s.facets[1].line, 9);
        assert_eq!(s.facets[1].nodes[1], [1.0, 1.0, 0.0]);
    }

    fn binary(facets: &[[f32; 9]], count: u32) -> Vec<u8> {
        let mut b = vec![b'x'; 80];
        b.extend_from_slice(&count.to_le_bytes());
        for f in facets {
            b.extend_from_slice(&[0u8; 12]);
            for x in f {
                b.extend_from_slice(&x.to_le_bytes());
            }
            b.extend_from_slice(&[0u8; 2]);
        }
        b
    }

    #[test]
    fn binary_facets_and_errors() {
        let f = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.5, 0.0];
        let s = parse(&binary(&[f, f], 2), "b.stl").unwrap();
        assert!(s.binary);
        assert_eq!(s.facets.len(), 2);
        assert_eq!(s.facets[1].line, 2);
        assert_eq!(s.facets[0].nodes[2], [0.0, 1.5, 0.0]);
        let e = parse(&binary(&[f], 2), "b.stl").unwrap_err();
        assert_eq!(e.place, "facet 2");
        assert!(e.message.starts_with("Corrupt STL file"));
        let e = parse(&binary(&[f], 0), "b.stl").unwrap_err();
        assert_eq!(e.place, "facet 2");
        let mut nan = f;
        nan[4] = f32::NAN;
        let e = parse(&binary(&[f, nan], 2), "b.stl").unwrap_err();
        assert_eq!(e.place, "facet 2");
    }

    #[test]
    fn ascii_errors_name_the_line() {
        let bad = TWO.replace("   vertex 1 1 0\n", "   vertex 1 nan 0\n");
        let e = parse(bad.as_bytes(), "t.stl").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.stl: line 12: vertex coordinate 'nan' is not finite"
        );
        let bad = TWO.replace("   vertex 1 1 0\n", "");
        let e = parse(bad.as_bytes(), "t.stl").unwrap_err();
        assert_eq!(e.place, "line 14");
        assert!(e.message.contains("Number of vertices not equal to three"));
        let bad = TWO.replace("endsolid t\n", "endsolid t\nendsolid\n");
        let e = parse(bad.as_bytes(), "t.stl").unwrap_err();
        assert!(e
            .message
            .contains("End of solid object found, but no begin."));
    }

    #[test]
    fn continuation_counts_one_line() {
        let s = "solid t\nfacet &\nnormal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
        let f = parse(s.as_bytes(), "c.stl").unwrap();
        assert_eq!(f.facets[0].line, 2);
        assert_eq!(f.facets[1].line, 9);
    }
}
