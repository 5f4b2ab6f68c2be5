//! The binary as users call it: exit codes, emit (insta snapshots in snapshots/), verify,
//! diff, plot and render, and the README's generated parts. One binary (one link of the
//! crate); cargo runs its tests on parallel threads.

#[path = "../support/mod.rs"]
mod support;

mod cli;
mod diff_logs;
mod emit_snapshots;
mod ensemble;
mod knock_on;
mod lammps2025;
mod layers;
mod plot;
mod plot_accuracy;
mod plot_sweep;
mod readme;
mod style_names;
