//! `emit --dialect liggghts`: the recorder writes the commands as given, so a deck in
//! LIGGGHTS syntax goes through unchanged; what cannot be written for LIGGGHTS is refused.
//! The check reads the physics side's pair and wall state, so it lives beside them
//! (`engine::physics::liggghts`); this file is the emitter's door to it.

use crate::diag::Diagnostic;
use crate::engine::Engine;

/// The header line of a LIGGGHTS deck.
pub(super) const HEADER_NOTE: &str = crate::engine::physics::pair::liggghts::EMIT_HEADER_NOTE;

/// LAMMPS-only physics (pair_style granular or gran/*, LAMMPS's fix wall/gran) has no
/// LIGGGHTS equivalent with the same numbers: refused rather than translated.
pub(super) fn check(engine: &Engine) -> Result<(), Diagnostic> {
    crate::engine::physics::pair::liggghts::check_emit_liggghts(&engine.physics)
}
