//! LIGGGHTS agreement: the recorded LIGGGHTS goldens and the LIGGGHTS decks and refusals.
//! One binary (one link of the crate); cargo runs its tests on parallel threads.

#[path = "../support/mod.rs"]
mod support;

mod liggghts_decks;
mod liggghts_dump_stl;
mod liggghts_emit_lammps;
mod liggghts_golden;
mod liggghts_insert;
mod liggghts_mesh;
mod liggghts_models;
mod liggghts_move_mesh;
mod liggghts_stl;
mod liggghts_stream;
mod liggghts_vtk;
