//! Reading LAMMPS logs and dumps, and comparing two runs (`lmp-rs diff`).

pub mod compare;
pub mod ensemble;
pub mod ensemble_run;
pub mod run;
pub mod stats;
pub mod versions;

use crate::io::{read_dump, read_log};
use compare::{DiffReport, Tolerance};

/// Why two runs or two files could not be compared (the text is printed after `ERROR: `).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum VerifyError {
    /// A file or directory cannot be read, created or listed.
    #[error("{0}")]
    Io(String),
    /// A log or dump holds nothing comparable, or the two are of different kinds.
    #[error("{0}")]
    Content(String),
    /// lmp-rs or LAMMPS could not be started or failed.
    #[error("{0}")]
    Run(String),
}

/// Compare two files, deciding from their content whether they are logs or dumps.
pub fn diff_files(
    a: &str,
    b: &str,
    tol: Tolerance,
    cols: Option<&[String]>,
) -> Result<DiffReport, VerifyError> {
    diff_files_with(a, b, tol, cols, compare::LogOptions::default())
}

/// [`diff_files`], logs paired as `opts` says.
pub fn diff_files_with(
    a: &str,
    b: &str,
    tol: Tolerance,
    cols: Option<&[String]>,
    opts: compare::LogOptions,
) -> Result<DiffReport, VerifyError> {
    let ta =
        std::fs::read_to_string(a).map_err(|e| VerifyError::Io(format!("cannot read {a}: {e}")))?;
    let tb =
        std::fs::read_to_string(b).map_err(|e| VerifyError::Io(format!("cannot read {b}: {e}")))?;
    let is_dump = |t: &str| t.trim_start().starts_with("ITEM: TIMESTEP");
    match (is_dump(&ta), is_dump(&tb)) {
        (true, true) => {
            let fa =
                read_dump::frames(&ta).map_err(|e| VerifyError::Content(format!("{a}: {e}")))?;
            let fb =
                read_dump::frames(&tb).map_err(|e| VerifyError::Content(format!("{b}: {e}")))?;
            Ok(compare::diff_dumps(&fa, &fb, tol, cols))
        }
        (false, false) => {
            let la = read_log::thermo_blocks(&ta);
            let lb = read_log::thermo_blocks(&tb);
            if la.is_empty() {
                return Err(VerifyError::Content(format!("{a}: no thermo output found")));
            }
            if lb.is_empty() {
                return Err(VerifyError::Content(format!("{b}: no thermo output found")));
            }
            Ok(compare::diff_logs_with(&la, &lb, tol, cols, opts))
        }
        _ => Err(VerifyError::Content(format!(
            "{a} and {b} are not both logs or both dumps"
        ))),
    }
}
