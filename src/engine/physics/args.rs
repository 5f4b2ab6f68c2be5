//! SHIM(#15): the physics commands' argument checks now live in the engine's one
//! argument parser, [`crate::engine::setup::args`]; this re-export keeps `super::args::...`
//! in physics/ compiling until the integrator switches those imports.

pub use crate::engine::setup::args::{float, group_bit, int, missing, type_range, unknown, yes_no}; // SHIM(#15)
