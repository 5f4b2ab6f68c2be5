//! Physics tests: contact laws against lmp bit for bit and against closed forms, the
//! kernels and thread counts, wall laws, dense 3-D packs and fix pour. One binary (one link
//! of the crate); cargo runs its tests on parallel threads.

#[path = "../support/mod.rs"]
mod support;

mod deform_lammps;
mod dense3d_lammps;
mod granular_examples;
mod multi_lammps;
mod physics_closed_form;
mod physics_commands;
mod physics_extremes;
mod physics_kernel2d;
mod physics_lammps;
mod physics_threads;
mod pour_lammps;
mod wall_2025;
mod wall_law;
