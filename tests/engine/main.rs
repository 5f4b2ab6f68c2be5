//! Engine tests: setup, evaluation, output, regions, run summaries, robustness, restart
//! and the domain decks, mostly against Debian's lmp. One binary (one link of the crate);
//! cargo runs its tests on parallel threads.

#[path = "../support/mod.rs"]
mod support;

mod ave_chunk;
mod ave_time;
mod before_box;
mod coord_msd;
mod deposit;
mod domain_lammps;
mod dump_files;
mod dump_image;
mod engine_eval;
mod engine_fix_values;
mod engine_local;
mod engine_output;
mod engine_physics;
mod engine_regions;
mod engine_robust;
mod engine_run_summary;
mod engine_setup;
mod restart;
