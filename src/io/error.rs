//! The error of reading a data file or a dump. The message is LAMMPS-worded text naming
//! the line; callers prefix the file name (`Invalid data file NAME: ...`).

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ReadError {
    /// A `read_data` file that does not parse.
    #[error("{0}")]
    DataFile(String),
    /// A dump file that does not parse.
    #[error("{0}")]
    Dump(String),
}
