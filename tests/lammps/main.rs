//! LAMMPS agreement: the recorded goldens (golden/) and Debian's example decks run live.
//! One binary (one link of the crate); cargo runs its tests on parallel threads.

#[path = "../support/mod.rs"]
mod support;

mod examples_lammps;
mod golden;
mod golden_2025;
