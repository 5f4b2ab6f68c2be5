//! The simulation state setup commands build and physics advances: the world (atoms,
//! box, groups, regions as copied for physics), the box and unit types, and per-atom
//! field access by name.

pub mod atomfield;
pub mod system;
pub mod world;
