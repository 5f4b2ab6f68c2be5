//! `compute pe`: always 0, since the pair styles lmp-rs implements (granular) tally no
//! energy.

use super::{compute_style_any, ComputeStyle, Invocation, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::setup::args::err_at;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};
use crate::script::vars::variables::Variables;

pub(crate) const REGISTRY: &[Entry] = &[e(
    "pe",
    K,
    Partial,
    "0: granular pair styles tally no energy",
)];

/// `compute pe`.
#[derive(Clone, Debug)]
pub(crate) struct Pe;

pub(super) fn parse(_: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    a.no_args()?;
    if a.group_w.text != "all" {
        return Err(err_at(a.group_w, "Compute pe must use group all"));
    }
    Ok(Box::new(Pe))
}

impl ComputeStyle for Pe {
    fn name(&self) -> &'static str {
        "pe"
    }
    fn has_scalar(&self) -> bool {
        true
    }
    fn extensive_scalar(&self) -> bool {
        true
    }
    fn scalar(
        &self,
        _: &mut Engine,
        _: Invocation,
        _: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        Ok(Some(0.0))
    }
    compute_style_any!();
}
