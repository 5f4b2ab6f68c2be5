//! `dump ID group movie N file color diameter [dump image keywords]`: the pictures of
//! `dump image`, piped frame by frame as PPM into ffmpeg, which encodes the movie. The
//! command line is the one LAMMPS runs when it is built with FFmpeg. Debian's lmp and the
//! PyPI 2025 build are not: at the first snapshot they stop with "Support for writing
//! movies not included", so a deck with a movie runs in lmp-rs only.

use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal, parse_f64, parse_i64};
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

use super::dump_file::{DumpTarget, Sink};

pub(crate) const REGISTRY: &[Entry] = &[e(
    "movie",
    Dump,
    Partial,
    "dump image's scene piped into ffmpeg (which must be on PATH) as LAMMPS built with \
     FFmpeg does; dump_modify framerate, bitrate. Debian's lmp and the PyPI 2025 build have \
     no FFmpeg and refuse it at the first snapshot",
)];

/// `dump_modify framerate` and `bitrate` of a movie.
#[derive(Clone, Debug, PartialEq)]
pub struct MovieSettings {
    /// Frames per second of the input (0.1 < f ≤ 24); ffmpeg writes 24 per second.
    pub framerate: f64,
    /// kbit/s.
    pub bitrate: i64,
}

impl Default for MovieSettings {
    fn default() -> Self {
        MovieSettings {
            framerate: 24.0,
            bitrate: 2000,
        }
    }
}

/// LAMMPS's DumpMovie constructor: one file, written by one process, uncompressed.
pub(super) fn check_file(file: &Word, target: &DumpTarget) -> Result<(), Diagnostic> {
    if target.multifile || target.compressor.is_some() {
        return Err(err_at(file, "Invalid dump movie filename"));
    }
    Ok(())
}

/// The `dump_modify` keyword of a movie at word `i`: the words it used, or None when it
/// is not one.
pub(super) fn modify(
    movie: &mut MovieSettings,
    cmd: &Command,
    i: usize,
) -> Result<Option<usize>, Diagnostic> {
    let kw = &cmd.args[i];
    match kw.text.as_str() {
        "bitrate" => {
            let w = cmd
                .args
                .get(i + 1)
                .ok_or_else(|| illegal(cmd, kw, "bitrate needs a value"))?;
            let rate = parse_i64(w)?;
            if rate <= 0 {
                return Err(illegal(cmd, w, "bitrate must be > 0"));
            }
            movie.bitrate = rate;
        }
        "framerate" => {
            let w = cmd
                .args
                .get(i + 1)
                .ok_or_else(|| illegal(cmd, kw, "framerate needs a value"))?;
            let rate = parse_f64(w)?;
            if rate <= 0.1 || rate > 24.0 {
                return Err(err_at(w, "Illegal dump_modify framerate command")
                    .with_help("the frame rate must be above 0.1 and at most 24"));
            }
            movie.framerate = rate;
        }
        _ => return Ok(None),
    }
    Ok(Some(2))
}

/// Start ffmpeg writing `path` (LAMMPS opens the pipeline at the first snapshot).
pub(super) fn open_pipeline(path: &str, movie: &MovieSettings) -> Result<Sink, Diagnostic> {
    let args = [
        "-v".to_string(),
        "error".into(),
        "-y".into(),
        "-r".into(),
        format!("{:.2}", movie.framerate),
        "-f".into(),
        "image2pipe".into(),
        "-c:v".into(),
        "ppm".into(),
        "-i".into(),
        "-".into(),
        "-r".into(),
        "24.0".into(),
        "-b:v".into(),
        format!("{}k", movie.bitrate),
        path.to_string(),
    ];
    Sink::program("ffmpeg", &args).map_err(|e| {
        Diagnostic::error(format!("Failed to open FFmpeg pipeline to file {path}")).with_help(
            format!(
                "{e}; dump movie needs the ffmpeg program on PATH (Debian: apt-get install \
                 ffmpeg)"
            ),
        )
    })
}
