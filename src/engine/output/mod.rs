//! What a run writes besides the physics: the thermo lines (in the layout of the program
//! being reproduced), dump files, restart files and the end-of-run summary.

pub mod ave_atom;
pub mod ave_chunk;
pub mod ave_time;
pub mod dump;
mod dump_columns;
pub mod dump_file;
pub mod dump_image;
pub mod dump_mesh_vtk;
mod dump_modify;
pub mod dump_movie;
pub mod dump_stl;
pub mod dump_vtk;
pub mod restart;
pub mod run_summary;
pub mod thermo;
