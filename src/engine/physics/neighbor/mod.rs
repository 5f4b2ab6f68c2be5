//! Binning, stencils, half "size" neighbour lists and the atom sort, reproducing the
//! single-process paths of LAMMPS (`NBinStandard`, `NStencil{Half,Full}Bin{2d,3d}`,
//! `NPairHalfSizeBin{Newton,Newtoff}`, `Atom::sort`). The order in which these list
//! neighbours decides the order in which forces are summed, which is what makes long runs
//! bit-identical. The particles and the ghost communication are `physics::particles` and
//! `physics::comm`.

mod bins;
mod collections;
mod list;
mod multi;
mod sort;
mod stencil;

pub use self::bins::Bins;
pub use self::collections::{CollectionSpec, Collections};
pub use self::list::NeighList;
pub use self::sort::sort_permutation;

/// A neighbour build or ghost exchange that cannot go on (LAMMPS's message, or lmp-rs's
/// where LAMMPS would run into trouble); the run stops with it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct NeighborError(String);

impl From<String> for NeighborError {
    fn from(message: String) -> Self {
        NeighborError(message)
    }
}

impl From<&str> for NeighborError {
    fn from(message: &str) -> Self {
        NeighborError(message.to_string())
    }
}

/// The run stops with LAMMPS's message.
impl From<NeighborError> for crate::diag::Diagnostic {
    fn from(e: NeighborError) -> Self {
        crate::diag::Diagnostic::error(e.0)
    }
}
