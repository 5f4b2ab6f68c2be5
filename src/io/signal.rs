//! SIGINT / SIGTERM: a run finishes its current step, flushes logs and dumps, writes what
//! it must and exits with 128 + the signal number, instead of dying mid-write.
//!
//! The handlers only set a flag (through signal-hook, which keeps the handler
//! async-signal-safe); the run loop polls [`pending`] once per step. Outside a run
//! (the interpreter looping through `jump`s, a long `variable` evaluation) nothing polls
//! the flag, so there the signal ends the process at once, as it would LAMMPS (the log
//! is flushed line by line already).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

static INSTALLED: std::sync::Once = std::sync::Once::new();
static FLAG: std::sync::OnceLock<Arc<AtomicUsize>> = std::sync::OnceLock::new();
/// True while no run loop is polling [`pending`].
static IDLE: std::sync::OnceLock<Arc<AtomicBool>> = std::sync::OnceLock::new();

fn idle() -> &'static Arc<AtomicBool> {
    IDLE.get_or_init(|| Arc::new(AtomicBool::new(true)))
}

/// The run loop starts (true) or stops (false) polling [`pending`].
pub fn set_in_run(in_run: bool) {
    idle().store(!in_run, Ordering::SeqCst);
}

/// Install the handlers (idempotent). A second signal of the same kind while the first is
/// being handled terminates at once, so a stuck run can still be killed.
pub fn install() {
    INSTALLED.call_once(|| {
        let flag = FLAG.get_or_init(|| Arc::new(AtomicUsize::new(0))).clone();
        for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
            let _ =
                signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, idle().clone());
            // Registration order is call order: the shutdown check sees `armed` as it was
            // before this signal, so only a repeated signal exits at once.
            let armed = Arc::new(AtomicBool::new(false));
            let _ = signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, armed.clone());
            let _ = signal_hook::flag::register(sig, armed);
            let _ = signal_hook::flag::register_usize(sig, flag.clone(), sig as usize);
        }
    });
}

/// The signal number received since the last [`clear`], if any.
pub fn pending() -> Option<i32> {
    let v = FLAG.get()?.load(Ordering::Relaxed);
    (v != 0).then_some(v as i32)
}

/// Forget a received signal (tests).
pub fn clear() {
    if let Some(f) = FLAG.get() {
        f.store(0, Ordering::Relaxed);
    }
}

/// Exit code for a run stopped by `sig` (130 for SIGINT, 143 for SIGTERM).
pub fn exit_code(sig: i32) -> i32 {
    128 + sig
}
