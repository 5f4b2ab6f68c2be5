//! The deck-running form: `lmp-rs -in in.deck ...` runs the deck with the engine.

use super::{interpreter, make_output, read_input, usage_error, RunArgs, EXIT_ERROR};
use crate::engine::Engine;

fn apply_threads(threads: Option<usize>) {
    // The main thread is worker 0 of the pool: a step's parallel loops start from it
    // directly instead of handing the step to another thread and sleeping until it is
    // done (two cross-thread wake-ups per step, and with N workers N + 1 threads on N
    // cores). 0 lets rayon read RAYON_NUM_THREADS or count the cores.
    // Only fails when a pool was already built, in which case the first setting stands.
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .use_current_thread()
        .build_global();
}

pub(super) fn run_deck(a: &RunArgs) -> i32 {
    apply_threads(a.threads);
    let out = match make_output(a) {
        Ok(o) => o,
        Err(e) => return usage_error(&e),
    };
    let (name, text) = match read_input(a) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("ERROR: {e}");
            return EXIT_ERROR;
        }
    };
    let mut interp = match interpreter(a, out, false) {
        Ok(i) => i,
        Err(d) => {
            eprintln!("ERROR: {}", d.message);
            return EXIT_ERROR;
        }
    };
    // The second line in the place of LAMMPS's "using 1 OpenMP thread(s) per MPI task".
    interp.env_mut().out.message(&format!(
        "lmp-rs {} (LAMMPS {} semantics)\n  a pool of {} thread(s); each run says how many it uses",
        env!("CARGO_PKG_VERSION"),
        a.lammps.banner_date(),
        rayon::current_num_threads()
    ));
    crate::io::signal::install();
    let mut engine = Engine::new(false);
    engine.world.wall_law = a.wall_law;
    engine.world.perturb = a.perturb;
    engine.world.lammps = a.lammps;
    // The interpreter calls Engine::finish at the end of the input, whatever happened, so
    // dumps and logs keep what was written.
    let result = interp.run_str(&name, &text, &mut engine);
    let code = match result {
        Ok(_) => 0,
        Err(d) => {
            let rendered = interp.sources().render(&d);
            eprint!("{rendered}");
            interp
                .env_mut()
                .out
                .log_line(&format!("ERROR: {}", d.message));
            EXIT_ERROR
        }
    };
    interp.env_mut().out.flush();
    match crate::io::signal::pending() {
        Some(sig) => crate::io::signal::exit_code(sig),
        None => code,
    }
}
