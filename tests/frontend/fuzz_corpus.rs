//! Replays the fuzz corpus (tools/fuzz/corpus: deep nesting, megabyte lines, NUL bytes,
//! invalid UTF-8, numbers out of range, include and jump recursion) through the real
//! binary, in run and in check mode: every input must end, within a time bound, with a
//! message on stderr and exit code 2 — no panic, no crash (a stack overflow would show as
//! a signal), no hang.

use std::path::Path;
use std::process::{Command, Stdio};

use std::time::{Duration, Instant};

/// Wall-clock bound per input (the slowest, an idle jump loop stopped after 10⁶ jumps,
/// takes about 6 s alone on the shared build machine).
const BOUND: Duration = Duration::from_secs(90);

fn replay(dir: &Path, file: &str, check: bool) -> Result<(), String> {
    // stderr to a file: a long message must not fill a pipe nobody reads yet
    let errf = tempfile::NamedTempFile::new().map_err(|e| e.to_string())?;
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lmp-rs"));
    if check {
        cmd.arg("check");
    }
    let mut child = cmd
        .args(["-in", file])
        .args(if check {
            &[][..]
        } else {
            &["-log", "none", "-screen", "none"][..]
        })
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(errf.reopen().map_err(|e| e.to_string())?)
        .spawn()
        .map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        if t0.elapsed() > BOUND {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("{file}: no result after {BOUND:?}"));
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let err = String::from_utf8_lossy(&std::fs::read(errf.path()).unwrap_or_default()).into_owned();
    let mode = if check { "check" } else { "run" };
    if err.contains("panicked") {
        return Err(format!("{file} ({mode}): panic: {err}"));
    }
    if status.code() != Some(2) {
        return Err(format!(
            "{file} ({mode}): exit {status:?}, stderr: {err:.400}"
        ));
    }
    if !err.to_lowercase().contains("error") {
        return Err(format!("{file} ({mode}): exit 2 without a message"));
    }
    Ok(())
}

#[test]
fn every_corpus_input_ends_with_a_message_and_exit_code_2() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/fuzz/corpus");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".in"))
        .collect();
    files.sort();
    assert!(files.len() >= 30, "{files:?}");
    // two workers: the machine has two cores
    let chunks: Vec<Vec<String>> = [0, 1]
        .iter()
        .map(|&k| files.iter().skip(k).step_by(2).cloned().collect())
        .collect();
    let failures: Vec<String> = std::thread::scope(|s| {
        let hs: Vec<_> = chunks
            .iter()
            .map(|chunk| {
                let dir = &dir;
                s.spawn(move || {
                    let mut bad = Vec::new();
                    for f in chunk {
                        for check in [false, true] {
                            if let Err(e) = replay(dir, f, check) {
                                bad.push(e);
                            }
                        }
                    }
                    bad
                })
            })
            .collect();
        hs.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
