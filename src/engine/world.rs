//! Everything the setup commands build and the physics reads: units, box, atoms, groups,
//! lattice, step counter and timestep.
//!
//! Owned by the engine's setup side (`engine::mod`); the physics side (`engine::physics`)
//! reads it and moves the atoms.

use super::system::{Atoms, Domain, Units};

/// The simulated world between commands.
#[derive(Clone, Debug)]
pub struct World {
    pub units: Units,
    pub dimension: usize,
    /// `None` until `create_box` / `read_data`.
    pub domain: Option<Domain>,
    pub atoms: Atoms,
    /// Group names; group g has mask bit `1 << g`. Group 0 is `all`. At most 32 groups.
    pub groups: Vec<String>,
    /// xlattice, ylattice, zlattice of the current `lattice` (1 with no lattice).
    pub lattice_spacing: [f64; 3],
    pub ntimestep: i64,
    pub dt: f64,
    /// `newton` pair setting (LAMMPS default on).
    pub newton_pair: bool,
    /// `comm_modify vel yes`.
    pub comm_vel: bool,
    /// `atom_modify map` was given (needed for `x[I]`-style references).
    pub atom_map: bool,
    /// `atom_modify sort Nfreq binsize` (LAMMPS default 1000, 0 = half the neighbour cutoff).
    pub sort_every: i64,
    pub sort_binsize: f64,
    /// Number of atom types (`create_box N`, `read_data`); 0 before the box exists.
    pub ntypes: usize,
    /// `comm_modify cutoff` (LAMMPS cutghostuser; 0 = none).
    pub comm_cutoff: f64,
    /// The regions defined (a copy of the engine's list, for fix wall/gran/region).
    pub regions: Vec<super::region::Region>,
}

impl World {
    pub fn new() -> Self {
        let units = Units::lj();
        World {
            units,
            dimension: 3,
            domain: None,
            atoms: Atoms::default(),
            groups: vec!["all".to_string()],
            lattice_spacing: [1.0; 3],
            ntimestep: 0,
            dt: units.dt,
            newton_pair: true,
            comm_vel: false,
            atom_map: false,
            sort_every: 1000,
            sort_binsize: 0.0,
            ntypes: 0,
            comm_cutoff: 0.0,
            regions: Vec::new(),
        }
    }

    /// Mask bit of group `name`.
    pub fn group_bit(&self, name: &str) -> Option<u32> {
        self.groups
            .iter()
            .position(|g| g == name)
            .map(|g| 1u32 << g)
    }
}

impl Default for World {
    fn default() -> Self {
        World::new()
    }
}
