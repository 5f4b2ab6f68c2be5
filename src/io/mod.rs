//! Files and streams: C printf formatting, data files, the screen/log streams, the
//! signal flags, the readers of LAMMPS logs and dumps (shared by `verify` and tests) and
//! of STL triangle files (LIGGGHTS meshes).

pub mod data_file;
pub mod error;
pub mod log_streams;
pub mod printf;
pub mod raster;
pub mod read_dump;
pub mod read_log;
pub mod signal;
pub mod stl;

pub use error::ReadError;
