//! The force and time-integration side of the engine: pair styles, neighbour lists with
//! contact history, fixes, and one velocity-Verlet step in LAMMPS's stage order.
//!
//! STUB: the signatures below are the contract `engine::mod` codes against.

use super::world::World;
use crate::command::Command;
use crate::diag::Diagnostic;

/// What the force computation of a step must also produce (LAMMPS's vflag).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ForceFlags {
    /// Global virial (thermo `press`, `pxx`, ..., `compute pressure`).
    pub virial_global: bool,
    /// Per-atom virial (`compute stress/atom`).
    pub virial_atom: bool,
}

/// Pair style, neighbour settings, fixes, and the run loop's physics.
#[derive(Debug, Default)]
pub struct Physics {}

impl Physics {
    pub fn new() -> Self {
        Physics::default()
    }

    /// Handle a physics command: `pair_style`, `pair_coeff`, `fix` (the styles this side
    /// implements), `unfix`, `neighbor`, `neigh_modify`. Returns `Ok(false)` when `cmd` is
    /// not one of them.
    pub fn command(&mut self, cmd: &Command, world: &mut World) -> Result<bool, Diagnostic> {
        let _ = (cmd, world);
        Ok(false)
    }

    /// Whether a fix with this ID exists (for `f_ID` references and `unfix`).
    pub fn has_fix(&self, id: &str) -> bool {
        let _ = id;
        false
    }

    /// Run setup (LAMMPS `Verlet::setup`): neighbour build, forces with history frozen,
    /// fix setup hooks. Called at the start of every `run` without `pre no`.
    pub fn setup(&mut self, world: &mut World, flags: ForceFlags) -> Result<(), Diagnostic> {
        let _ = (world, flags);
        Ok(())
    }

    /// One timestep: increments `world.ntimestep`, integrates, rebuilds neighbours when
    /// due, computes forces, applies fixes. `flags` say what this step's output needs.
    pub fn step(&mut self, world: &mut World, flags: ForceFlags) -> Result<(), Diagnostic> {
        let _ = flags;
        world.ntimestep += 1;
        Ok(())
    }

    /// Global virial of the last force computation that asked for it, LAMMPS order
    /// xx yy zz xy xz yz (Σ over pairs of d_a·F_b).
    pub fn virial_global(&self) -> [f64; 6] {
        [0.0; 6]
    }

    /// Per-atom virial (local order) of the last force computation that asked for it.
    pub fn virial_atom(&self) -> &[[f64; 6]] {
        &[]
    }

    /// `compute contact/atom`: for each local atom, the number of atoms j with
    /// r_ij ≤ r_i + r_j, counted for pairs whose i is in `group_bit`.
    pub fn contact_counts(&self, world: &World, group_bit: u32) -> Vec<f64> {
        let _ = group_bit;
        vec![0.0; world.atoms.len()]
    }
}
