//! Binning, stencils, half "size" neighbour lists and the atom sort, reproducing the
//! single-process paths of LAMMPS (`NBinStandard`, `NStencil{Half,Full}Bin{2d,3d}`,
//! `NPairHalfSizeBin{Newton,Newtoff}`, `Atom::sort`). The order in which these list
//! neighbours decides the order in which forces are summed, which is what makes long runs
//! bit-identical. The particles and the ghost communication are `physics::particles` and
//! `physics::comm`.

mod bins;
mod list;
mod sort;
mod stencil;

pub use self::bins::Bins;
pub use self::list::NeighList;
pub use self::sort::sort_permutation;
