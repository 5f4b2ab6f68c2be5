//! Files and streams: C printf formatting, data files, the screen/log streams, the
//! signal flags, and the readers of LAMMPS logs and dumps (shared by `verify` and tests).

pub mod data_file;
pub mod error;
pub mod log_streams;
pub mod printf;
pub mod raster;
pub mod read_dump;
pub mod read_log;
pub mod signal;

pub use error::ReadError;
