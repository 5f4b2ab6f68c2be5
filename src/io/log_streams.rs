//! Screen and log streams, as LAMMPS keeps them: most text goes to both, and the log is
//! flushed line by line so nothing is lost when a run is interrupted.

use std::fs::File;
use std::io::{self, BufWriter, Write};

/// Where LAMMPS-style messages go.
#[derive(Default)]
pub struct Output {
    pub screen: Option<Box<dyn Write + Send>>,
    pub log: Option<BufWriter<File>>,
}

impl Output {
    /// Screen to stdout, log to `log_path` (None for `-log none`).
    pub fn new(screen: Option<Box<dyn Write + Send>>, log_path: Option<&str>) -> io::Result<Self> {
        let log = match log_path {
            Some(p) => Some(BufWriter::new(File::create(p)?)),
            None => None,
        };
        Ok(Output { screen, log })
    }

    /// An output that captures the screen into a shared buffer (for tests).
    pub fn capture() -> (Self, std::sync::Arc<std::sync::Mutex<Vec<u8>>>) {
        let buf = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let out = Output {
            screen: Some(Box::new(SharedBuf(buf.clone()))),
            log: None,
        };
        (out, buf)
    }

    /// A line to screen and log.
    pub fn message(&mut self, line: &str) {
        self.screen_line(line);
        self.log_line(line);
    }

    pub fn screen_line(&mut self, line: &str) {
        if let Some(s) = self.screen.as_mut() {
            let _ = writeln!(s, "{line}");
            let _ = s.flush();
        }
    }

    pub fn log_line(&mut self, line: &str) {
        if let Some(l) = self.log.as_mut() {
            let _ = writeln!(l, "{line}");
            let _ = l.flush();
        }
    }

    /// Replace the log file (`log file [append]`).
    pub fn set_log(&mut self, path: Option<&str>, append: bool) -> io::Result<()> {
        self.flush();
        self.log = match path {
            None => None,
            Some(p) => {
                let f = if append {
                    std::fs::OpenOptions::new()
                        .create(true)
                        .append(true)
                        .open(p)?
                } else {
                    File::create(p)?
                };
                Some(BufWriter::new(f))
            }
        };
        Ok(())
    }

    pub fn flush(&mut self) {
        if let Some(s) = self.screen.as_mut() {
            let _ = s.flush();
        }
        if let Some(l) = self.log.as_mut() {
            let _ = l.flush();
        }
    }
}

struct SharedBuf(std::sync::Arc<std::sync::Mutex<Vec<u8>>>);

impl Write for SharedBuf {
    fn write(&mut self, b: &[u8]) -> io::Result<usize> {
        self.0
            .lock()
            .map_err(|_| io::Error::other("poisoned"))?
            .extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}
