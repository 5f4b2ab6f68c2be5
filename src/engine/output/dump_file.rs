//! Where a dump's snapshots go: one file, or one file per snapshot when the name holds a
//! `*` (replaced by the step, zero-padded to `dump_modify pad` digits; `dump_modify
//! maxfiles` keeps only the newest files), written plain or through a compressor.
//!
//! Compression is what each release's dump.cpp does on Debian: 2021 pipes `.gz` and
//! `.zst` names alike through `gzip -6` (a `.zst` file of 2021 holds gzip data); 2025
//! picks the program by extension (gz, bz2, zst, xz, lzma, lz4; 2025 §9). lmp-rs runs the
//! same programs, so the files match byte for byte.

use std::collections::VecDeque;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::process::{Child, ChildStdin, Command, Stdio};

use crate::diag::Diagnostic;
use crate::engine::setup::args::err_at;
use crate::engine::version::DumpCompression;
use crate::script::command::Word;

/// A compressor program and its arguments (it reads the text on stdin, writes stdout).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Compressor {
    pub program: &'static str,
    pub args: &'static [&'static str],
}

/// The compressor a file name asks for under `mode`, if any.
pub fn compressor_for(name: &str, mode: DumpCompression) -> Option<Compressor> {
    let c = |program, args| Some(Compressor { program, args });
    match mode {
        DumpCompression::GzipForGzZst => {
            if name.ends_with(".gz") || name.ends_with(".zst") {
                c("gzip", &["-6", "-c"])
            } else {
                None
            }
        }
        DumpCompression::ByExtension => {
            let ext = name.rsplit_once('.').map(|(_, e)| e)?;
            match ext {
                "gz" => c("gzip", &["-6", "-c"]),
                "bz2" => c("bzip2", &["-c"]),
                "zst" => c("zstd", &["-q", "-c"]),
                "xz" => c("xz", &["-c"]),
                "lzma" => c("xz", &["--format=lzma", "-c"]),
                "lz4" => c("lz4", &["-q", "-c"]),
                _ => None,
            }
        }
    }
}

/// An open dump file: plain, or the stdin of a program writing the file (a compressor,
/// or ffmpeg for a movie).
pub enum Sink {
    Plain(BufWriter<File>),
    Pipe {
        program: String,
        child: Child,
        stdin: Option<BufWriter<ChildStdin>>,
    },
}

impl Sink {
    /// Create `path`, through `comp` when given.
    pub fn open(path: &str, comp: Option<&Compressor>) -> std::io::Result<Sink> {
        let file = File::create(path)?;
        let Some(comp) = comp else {
            return Ok(Sink::Plain(BufWriter::new(file)));
        };
        let mut child = Command::new(comp.program)
            .args(comp.args)
            .stdin(Stdio::piped())
            .stdout(file)
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", comp.program)))?;
        let stdin = child.stdin.take().map(BufWriter::new);
        Ok(Sink::Pipe {
            program: comp.program.to_string(),
            child,
            stdin,
        })
    }

    /// Start `program args`, which reads the bytes on stdin and writes the file itself.
    /// Its messages go to lmp-rs's stderr, as they do under LAMMPS's popen.
    pub fn program(program: &str, args: &[String]) -> std::io::Result<Sink> {
        let mut child = Command::new(program)
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .spawn()
            .map_err(|e| std::io::Error::new(e.kind(), format!("{program}: {e}")))?;
        let stdin = child.stdin.take().map(BufWriter::new);
        Ok(Sink::Pipe {
            program: program.to_string(),
            child,
            stdin,
        })
    }

    pub fn write_all(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        match self {
            Sink::Plain(f) => f.write_all(bytes),
            Sink::Pipe { stdin: Some(s), .. } => s.write_all(bytes),
            Sink::Pipe { stdin: None, .. } => Err(std::io::ErrorKind::BrokenPipe.into()),
        }
    }

    pub fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Sink::Plain(f) => f.flush(),
            Sink::Pipe { stdin: Some(s), .. } => s.flush(),
            Sink::Pipe { stdin: None, .. } => Ok(()),
        }
    }

    /// Flush and, for a program, close its input and wait until it has written the file.
    pub fn finish(&mut self) -> std::io::Result<()> {
        match self {
            Sink::Plain(f) => f.flush(),
            Sink::Pipe {
                program,
                child,
                stdin,
            } => {
                // wait for the program even when it stopped reading (no zombie)
                let flushed = stdin.take().map_or(Ok(()), |mut s| s.flush());
                let status = child.wait()?;
                flushed?;
                if status.success() {
                    Ok(())
                } else {
                    Err(std::io::Error::other(format!(
                        "{program} exited with {status}"
                    )))
                }
            }
        }
    }
}

impl Drop for Sink {
    fn drop(&mut self) {
        // a compressor left running would leave a truncated file behind
        let _ = self.finish();
    }
}

/// A dump's file name and the per-snapshot state of a multi-file dump.
#[derive(Debug)]
pub struct DumpTarget {
    /// The name as given.
    pub pattern: String,
    /// The name has a `*` (its first one is the step).
    pub multifile: bool,
    /// `dump_modify pad`: digits of the step, zero-padded (0: as printed).
    pub pad: usize,
    /// `dump_modify maxfiles` (None: keep every file).
    pub maxfiles: Option<usize>,
    pub compressor: Option<Compressor>,
    /// Files written so far, oldest first (kept only under maxfiles).
    pub written: VecDeque<String>,
}

impl DumpTarget {
    /// Check a dump file name and say how its snapshots are written.
    pub fn parse(w: &Word, mode: DumpCompression) -> Result<DumpTarget, Diagnostic> {
        let name = &w.text;
        if name.contains('%') {
            return Err(err_at(
                w,
                format!(
                    "Dump file name {name} has a %, which asks LAMMPS for one file per MPI \
                     process; lmp-rs runs as one process, so name the file without % \
                     (on one process LAMMPS writes {})",
                    name.replacen('%', "0", 1)
                ),
            ));
        }
        if name.ends_with(".bin") {
            return Err(err_at(
                w,
                "Binary dump files (.bin) are not supported by lmp-rs yet",
            ));
        }
        Ok(DumpTarget {
            pattern: name.clone(),
            multifile: name.contains('*'),
            pad: 0,
            maxfiles: None,
            compressor: compressor_for(name, mode),
            written: VecDeque::new(),
        })
    }

    /// The file of the snapshot at `step`: the first `*` becomes the step.
    pub fn file_name(&self, step: i64) -> String {
        if !self.multifile {
            return self.pattern.clone();
        }
        let n = if self.pad > 0 {
            format!("{step:0width$}", width = self.pad)
        } else {
            step.to_string()
        };
        self.pattern.replacen('*', &n, 1)
    }

    /// LIGGGHTS 3.8.0 (Debian's, built without gzip) fails on a `.gz` name and treats
    /// every other suffix as plain text; `file` is the open single file, if any, reopened
    /// plain. Known only at the first run (the deck is LIGGGHTS's by its pair style).
    pub fn as_liggghts(&mut self, file: &mut Option<Sink>) -> Result<(), String> {
        if self.compressor.is_none() {
            return Ok(());
        }
        if self.pattern.ends_with(".gz") {
            return Err("Cannot open gzipped file".into());
        }
        self.compressor = None;
        if file.take().is_some() {
            // the compressor has finished with the file before it is truncated
            *file = Some(Sink::open(&self.pattern, None).map_err(|e| e.to_string())?);
        }
        Ok(())
    }

    /// Open the file of one snapshot of a multi-file dump, removing the oldest file when
    /// `maxfiles` is exceeded (as LAMMPS does when it opens the next one).
    pub fn open_snapshot(&mut self, step: i64) -> std::io::Result<(String, Sink)> {
        let name = self.file_name(step);
        if let Some(max) = self.maxfiles {
            self.written.push_back(name.clone());
            while self.written.len() > max {
                if let Some(old) = self.written.pop_front() {
                    let _ = std::fs::remove_file(old);
                }
            }
        }
        let sink = Sink::open(&name, self.compressor.as_ref())?;
        Ok((name, sink))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn target(name: &str) -> DumpTarget {
        let w = Word {
            text: name.into(),
            span: Default::default(),
            quoted: false,
        };
        DumpTarget::parse(&w, DumpCompression::GzipForGzZst).expect("valid name")
    }

    #[test]
    fn the_first_star_is_the_step_padded_to_pad_digits() {
        let mut t = target("d.*.*.txt");
        assert_eq!(t.file_name(12), "d.12.*.txt");
        t.pad = 5;
        assert_eq!(t.file_name(12), "d.00012.*.txt");
        assert_eq!(t.file_name(1234567), "d.1234567.*.txt");
        assert_eq!(target("plain.txt").file_name(4), "plain.txt");
    }

    #[test]
    fn compressors_follow_each_release() {
        let g = |n, m| compressor_for(n, m).map(|c| c.program);
        use DumpCompression::*;
        assert_eq!(g("a.zst", GzipForGzZst), Some("gzip"));
        assert_eq!(g("a.bz2", GzipForGzZst), None);
        assert_eq!(g("a.zst", ByExtension), Some("zstd"));
        assert_eq!(g("a.bz2", ByExtension), Some("bzip2"));
        assert_eq!(g("a.txt", ByExtension), None);
    }
}
