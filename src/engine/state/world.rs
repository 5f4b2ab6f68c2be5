//! Everything the setup commands build and the physics reads: units, box, atoms, groups,
//! lattice, step counter and timestep.
//!
//! Owned by the engine's setup side (`engine::mod`); the physics side (`engine::physics`)
//! reads it and moves the atoms.

use crate::diag::Diagnostic;
use crate::engine::state::system::{Atoms, Domain, Face, Units};
use crate::script::command::Command;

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
    /// `comm_modify cutoff` (LAMMPS cutghostuser; 0 = none); in mode multi the largest
    /// `cutoff/multi`.
    pub comm_cutoff: f64,
    /// LAMMPS `force->newton`: newton pair or newton bond is on.
    pub newton_any: bool,
    /// `comm_modify mode multi` (per-collection ghost cutoffs).
    pub comm_multi: bool,
    /// `comm_modify cutoff/multi`: the cutoff of each collection (-1: none given), for
    /// the number of collections defined when it was given.
    pub comm_cut_multi: Option<Vec<f64>>,
    /// `comm_modify reduce/multi`.
    pub comm_reduce_multi: bool,
    /// `comm_style tiled` (one process: the same ghosts as brick).
    pub comm_tiled: bool,
    /// Shrink-wrap margins (LAMMPS `Domain::small`: 1e-4 of each box length when the box
    /// was last set by create_box, read_data or change_box).
    pub box_small: [f64; 3],
    /// Bounds an `m` face never shrinks inside (LAMMPS minxlo, minxhi, ...).
    pub box_min_lo: [f64; 3],
    pub box_min_hi: [f64; 3],
    /// `atom_style granular` (LIGGGHTS): in 2-d, `set density` gives disc masses and
    /// `fix nve/sphere` disc inertia, as LIGGGHTS does.
    pub liggghts_atoms: bool,
    /// The regions defined (a copy of the engine's list, for fix wall/gran/region).
    pub regions: Vec<crate::engine::geometry::region::Region>,
    /// The contact law of `fix wall/gran(/region) granular` (command-line `-wall-law`).
    pub wall_law: WallLaw,
    /// `-perturb SEED` (command line): applied at the first run setup that has atoms, and
    /// then to each atom inserted later (fix pour, deposit, LIGGGHTS insertion).
    pub perturb: Option<u64>,
    /// The atoms already perturbed: all at the first perturbation, then those with IDs up
    /// to this one (None before the first).
    pub perturbed_upto: Option<i64>,
    /// The LAMMPS release whose semantics the run follows (command-line `-lammps`).
    pub lammps: crate::engine::version::LammpsVersion,
}

/// Which law `fix wall/gran granular` applies. LAMMPS 29 Sep 2021 has four wall-only
/// departures from pair granular (README, "Where LAMMPS 2021 differs"); `Corrected` treats
/// the wall as a particle of the same material with infinite radius and mass under pair
/// granular's own law.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WallLaw {
    /// LAMMPS 2021's wall law, bugs included: what Debian's `lmp` computes.
    #[default]
    Lammps2021,
    /// E* = E/(2(1−ν²)), Mindlin NULL k_t = 8G*, Tsuji conversion once, torque arm R − δ/2.
    Corrected,
}

impl WallLaw {
    /// The `-wall-law` value: `2021` or `corrected`.
    pub fn parse(s: &str) -> Option<WallLaw> {
        match s {
            "2021" | "lammps2021" => Some(WallLaw::Lammps2021),
            "corrected" => Some(WallLaw::Corrected),
            _ => None,
        }
    }
}

impl World {
    pub fn new() -> Self {
        let units = Units::lj();
        World {
            units,
            liggghts_atoms: false,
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
            newton_any: true,
            comm_multi: false,
            comm_cut_multi: None,
            comm_reduce_multi: false,
            comm_tiled: false,
            box_small: [0.0; 3],
            box_min_lo: [0.0; 3],
            box_min_hi: [0.0; 3],
            regions: Vec::new(),
            wall_law: WallLaw::Lammps2021,
            perturb: None,
            perturbed_upto: None,
            lammps: Default::default(),
        }
    }

    /// Mask bit of group `name`.
    pub fn group_bit(&self, name: &str) -> Option<u32> {
        self.groups
            .iter()
            .position(|g| g == name)
            .map(|g| 1u32 << g)
    }

    /// The box, or LAMMPS's "`what` command before simulation box is defined" at the
    /// command's name (the prologue of every command that needs a box).
    pub fn domain_or_err(&self, cmd: &Command, what: &str) -> Result<&Domain, Diagnostic> {
        self.domain.as_ref().ok_or_else(|| {
            Diagnostic::error_at(
                cmd.name.span,
                format!("{what} command before simulation box is defined"),
            )
        })
    }
}

/// LAMMPS domain.cpp `SMALL`: the shrink-wrap margin as a fraction of the box length.
const SHRINK_SMALL: f64 = 1.0e-4;

impl World {
    /// LAMMPS `Domain::set_initial_box(1)` (create_box, read_data, each change_box step):
    /// margins from the current box lengths; `s` faces move out by the margin, `m` faces
    /// remember the current bound as their minimum extent.
    pub fn set_initial_box(&mut self) {
        let Some(d) = self.domain.as_mut() else {
            return;
        };
        for k in 0..3 {
            self.box_small[k] = SHRINK_SMALL * (d.hi[k] - d.lo[k]);
            match d.boundary[k][0] {
                Face::Shrink => d.lo[k] -= self.box_small[k],
                Face::ShrinkMin => self.box_min_lo[k] = d.lo[k],
                _ => {}
            }
            match d.boundary[k][1] {
                Face::Shrink => d.hi[k] += self.box_small[k],
                Face::ShrinkMin => self.box_min_hi[k] = d.hi[k],
                _ => {}
            }
        }
    }

    /// LAMMPS `Domain::reset_box` (run setup, every reneighbouring, change_box): each
    /// shrink-wrapped face goes to the atom extent plus the margin (`m`: never inside its
    /// minimum). Does nothing without shrink-wrapped faces or atoms.
    pub fn reset_box(&mut self) -> Result<(), BoxError> {
        self.reset_box_with(None)
    }

    /// [`World::reset_box`] with an extent the box must also hold (LIGGGHTS's
    /// Modify::box_extent: the nodes of its meshes).
    pub fn reset_box_with(&mut self, extra: Option<([f64; 3], [f64; 3])>) -> Result<(), BoxError> {
        if let Some(d) = self.shrunk_box(extra)? {
            self.domain = Some(d);
        }
        Ok(())
    }

    /// The box Domain::reset_box would set (None when it keeps the current one).
    pub fn shrunk_box(
        &self,
        extra: Option<([f64; 3], [f64; 3])>,
    ) -> Result<Option<Domain>, BoxError> {
        let Some(d) = self.domain.as_ref() else {
            return Ok(None);
        };
        if !d.shrink_wrapped() || (self.atoms.is_empty() && extra.is_none()) {
            return Ok(None);
        }
        let mut d = d.clone();
        const BIG: f64 = 1.0e20;
        let mut lo = [BIG; 3];
        let mut hi = [-BIG; 3];
        for x in &self.atoms.x {
            for k in 0..3 {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        if let Some((elo, ehi)) = extra {
            for k in 0..3 {
                lo[k] = lo[k].min(elo[k]);
                hi[k] = hi[k].max(ehi[k]);
            }
        }
        for k in 0..3 {
            if d.periodic(k) {
                continue;
            }
            let s = self.box_small[k];
            match d.boundary[k][0] {
                Face::Shrink => d.lo[k] = lo[k] - s,
                Face::ShrinkMin => d.lo[k] = (lo[k] - s).min(self.box_min_lo[k]),
                _ => {}
            }
            match d.boundary[k][1] {
                Face::Shrink => d.hi[k] = hi[k] + s,
                Face::ShrinkMin => d.hi[k] = (hi[k] + s).max(self.box_min_hi[k]),
                _ => {}
            }
            if d.lo[k] > d.hi[k] {
                return Err(BoxError::Illegal);
            }
        }
        Ok(Some(d))
    }
}

/// The box went wrong (LAMMPS's message, placed by the caller on its command).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum BoxError {
    /// Shrink-wrapping left a face beyond the opposite one.
    #[error("Illegal simulation box")]
    Illegal,
}

/// The box error as the run reports it (callers with a command place it there instead).
impl From<BoxError> for crate::diag::Diagnostic {
    fn from(e: BoxError) -> Self {
        crate::diag::Diagnostic::error(e.to_string())
    }
}

impl Default for World {
    fn default() -> Self {
        World::new()
    }
}
