//! The native DEM engine: executes the commands of a deck with LAMMPS's semantics.
//!
//! STUB: the engine fills this in.

pub mod physics;
pub mod system;
pub mod world;
