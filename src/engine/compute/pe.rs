//! `compute pe`: always 0, since the pair styles lmp-rs implements (granular) tally no
//! energy.

use super::{ComputeStyle, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::setup::args::err_at;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};

pub(crate) const REGISTRY: &[Entry] = &[e(
    "pe",
    K,
    Partial,
    "0: granular pair styles tally no energy",
)];

pub(super) fn parse(_: &Engine, a: &StyleArgs) -> Result<ComputeStyle, Diagnostic> {
    a.no_args()?;
    if a.group_w.text != "all" {
        return Err(err_at(a.group_w, "Compute pe must use group all"));
    }
    Ok(ComputeStyle::Pe)
}
