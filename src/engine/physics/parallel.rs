//! The thread switch: whether the step running on this thread uses rayon's pool, the
//! atom count from which a step does, and the task size of the kernels' parallel passes.
//! A leaf: it imports nothing else of `physics`, so the kernels, the neighbour code, the
//! fixes and the Verlet driver can all ask it without importing one another.

use rayon::prelude::*;

thread_local! {
    /// Whether the step running on this thread uses the pool (see [`with_parallel`]).
    static PARALLEL: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether this thread runs a step whose loops are parallel: it is one of rayon's
/// workers and the step asked for threads ([`with_parallel`]).
pub fn in_pool() -> bool {
    PARALLEL.with(std::cell::Cell::get) && rayon::current_thread_index().is_some()
}

/// Runs `f` with this thread's parallel loops switched on or off, then restores the
/// previous setting.
pub fn with_parallel<R>(on: bool, f: impl FnOnce() -> R) -> R {
    let before = PARALLEL.with(|p| p.replace(on));
    let r = f();
    PARALLEL.with(|p| p.set(before));
    r
}

/// Atoms from which a step uses more than one thread (below, rayon's scheduling costs
/// more than it saves: the 427-atom deck ran slower on 2 threads than on 1).
pub const PAR_MIN_ATOMS: usize = 4096;

/// [`PAR_MIN_ATOMS`], or `LMP_RS_PAR_MIN_ATOMS` from the environment: the thread tests set
/// it to 1 so that their small decks take the parallel path, and a user can move the
/// threshold to where threads pay on their machine (README, "Speed").
pub fn par_min_atoms() -> usize {
    static MIN: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *MIN.get_or_init(|| {
        std::env::var("LMP_RS_PAR_MIN_ATOMS")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(PAR_MIN_ATOMS)
    })
}

/// Whether a step over `natoms` atoms runs its loops on the pool: only with several
/// threads and at least [`par_min_atoms`] atoms.
pub fn step_is_parallel(natoms: usize) -> bool {
    rayon::current_num_threads() > 1 && natoms >= par_min_atoms()
}

/// The log line that says how many threads a run over `natoms` atoms uses, and why
/// (the banner gives only the pool's size, which small decks do not use).
pub fn thread_plan(natoms: usize) -> String {
    let pool = rayon::current_num_threads();
    let min = par_min_atoms();
    if pool <= 1 {
        "lmp-rs: this run uses 1 thread: the pool has 1 (-threads or RAYON_NUM_THREADS)".to_string()
    } else if natoms < min {
        format!(
            "lmp-rs: this run uses 1 thread: {natoms} atoms is below the parallel threshold \
             of {min} (LMP_RS_PAR_MIN_ATOMS)"
        )
    } else {
        format!(
            "lmp-rs: this run uses {pool} threads: {natoms} atoms, parallel threshold {min} \
             (LMP_RS_PAR_MIN_ATOMS)"
        )
    }
}

/// Items per task in a parallel pass over `n` items: one contiguous piece per thread
/// (a multiple of 64, the kernel's block), so that the evaluation and the gather give
/// each thread the same range of slots and atoms every step and the data it writes
/// stay in its own core's cache. With 2048-slot pieces taken by work-stealing the force
/// computation of the paper deck took ~10% longer on two threads. (The per-atom loops
/// of the fixes keep rayon's adaptive split: forced to one piece per thread they were
/// slower, since the second thread often joins late.)
pub(crate) fn task_len(n: usize) -> usize {
    let threads = rayon::current_num_threads().max(1);
    n.div_ceil(threads).div_ceil(64).max(1) * 64
}

/// `dst.copy_from_slice(src)`, split over the pool's threads inside a parallel step (a
/// serial copy is part of the step's serial fraction).
pub fn copy_par<T: Copy + Send + Sync>(dst: &mut [T], src: &[T]) {
    const CHUNK: usize = 4096;
    if in_pool() && dst.len() > CHUNK && dst.len() == src.len() {
        dst.par_chunks_mut(CHUNK)
            .zip(src.par_chunks(CHUNK))
            .for_each(|(d, s)| d.copy_from_slice(s));
    } else {
        dst.copy_from_slice(src);
    }
}
