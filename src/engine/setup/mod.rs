//! The setup commands: box, lattice, atoms, groups, `set`, editing commands, data files,
//! and the one argument parser they (and physics) share.

pub mod args;
pub mod change_box;
pub mod create;
pub mod datafile;
pub mod edit;
pub mod fixvars;
pub mod group;
pub mod lattice;
pub mod set;
