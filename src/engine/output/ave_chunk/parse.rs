//! fix ave/chunk's words: the keywords after the values and the file's header.

use std::fs::File;
use std::io::{BufWriter, Write};

use super::{Ave, Input, Norm};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, parse_f64, parse_i64};
use crate::script::command::Word;

pub(super) fn illegal(w: &Word) -> Diagnostic {
    err_at(w, "Illegal fix ave/chunk command")
}

/// The keywords after the values.
pub(super) struct Options {
    pub(super) norm: Norm,
    pub(super) ave: Ave,
    pub(super) adof: Option<f64>,
    pub(super) cdof: f64,
    pub(super) file: Option<Word>,
    pub(super) format: String,
    pub(super) titles: [Option<String>; 3],
}

pub(super) fn parse_options(words: &[Word]) -> Result<Options, Diagnostic> {
    let mut o = Options {
        norm: Norm::All,
        ave: Ave::One,
        adof: None,
        cdof: 0.0,
        file: None,
        format: " %g".into(),
        titles: [None, None, None],
    };
    let mut i = 0;
    while i < words.len() {
        let kw = &words[i];
        let v = |k: usize| words.get(i + k).ok_or_else(|| illegal(kw));
        match kw.text.as_str() {
            "norm" => {
                o.norm = match v(1)?.text.as_str() {
                    "all" => Norm::All,
                    "sample" => Norm::Sample,
                    "none" => Norm::None,
                    _ => return Err(illegal(v(1)?)),
                };
                i += 2;
            }
            "ave" => {
                o.ave = match v(1)?.text.as_str() {
                    "one" => Ave::One,
                    "running" => Ave::Running,
                    "window" => {
                        let m = parse_i64(v(2)?)?;
                        if m <= 0 {
                            return Err(illegal(v(2)?));
                        }
                        i += 1;
                        Ave::Window(m as usize)
                    }
                    _ => return Err(illegal(v(1)?)),
                };
                i += 2;
            }
            "adof" => {
                o.adof = Some(parse_f64(v(1)?)?);
                i += 2;
            }
            "cdof" => {
                o.cdof = parse_f64(v(1)?)?;
                i += 2;
            }
            "file" => {
                o.file = Some(v(1)?.clone());
                i += 2;
            }
            "format" => {
                // 2021 prints the user's format as given (no leading space)
                o.format = v(1)?.text.clone();
                i += 2;
            }
            t @ ("title1" | "title2" | "title3") => {
                let k = usize::from(t.as_bytes()[5] - b'1');
                o.titles[k] = Some(v(1)?.text.clone());
                i += 2;
            }
            "bias" | "overwrite" => {
                return Err(err_at(
                    kw,
                    format!("fix ave/chunk {} is not supported by lmp-rs yet", kw.text),
                ))
            }
            _ => return Err(illegal(kw)),
        }
    }
    Ok(o)
}

pub(super) const KEYWORDS: &[(&str, Input)] = &[
    ("vx", Input::V(0)),
    ("vy", Input::V(1)),
    ("vz", Input::V(2)),
    ("fx", Input::F(0)),
    ("fy", Input::F(1)),
    ("fz", Input::F(2)),
    ("density/number", Input::DensityNumber),
    ("density/mass", Input::DensityMass),
    ("mass", Input::Mass),
    ("temp", Input::Temp),
];

/// The three comment lines fix_ave_chunk.cpp writes at the fix command.
pub(super) fn header(
    id: &str,
    group: &str,
    o: &Options,
    chunk: &crate::engine::compute::ChunkAtom,
    words: &[Word],
) -> String {
    let mut s = match &o.titles[0] {
        Some(t) => format!("{t}\n"),
        None => format!("# Chunk-averaged data for fix {id} and group {group}\n"),
    };
    match &o.titles[1] {
        Some(t) => s.push_str(&format!("{t}\n")),
        None => s.push_str("# Timestep Number-of-chunks Total-count\n"),
    }
    match &o.titles[2] {
        Some(t) => s.push_str(&format!("{t}\n")),
        None => {
            s.push_str("# Chunk");
            if chunk.compress {
                s.push_str(" OrigID");
            }
            for k in 0..chunk.ncoord() {
                s.push_str(&format!(" Coord{}", k + 1));
            }
            s.push_str(" Ncount");
            for w in words {
                s.push_str(&format!(" {}", w.text));
            }
            s.push('\n');
        }
    }
    s
}

pub(super) fn open_file(w: &Word, header: &str) -> Result<BufWriter<File>, Diagnostic> {
    let fail =
        |e: std::io::Error| err_at(w, format!("Cannot open fix ave/chunk file {}: {e}", w.text));
    let mut f = BufWriter::new(File::create(&w.text).map_err(fail)?);
    f.write_all(header.as_bytes())
        .and_then(|_| f.flush())
        .map_err(fail)?;
    Ok(f)
}
