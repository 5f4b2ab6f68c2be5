//! `fix balance`: checked and kept; on one process there is nothing to redistribute.

use super::{args, Args, FixKind};
use crate::diag::Diagnostic;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "balance",
    Fix,
    Full,
    "one process: nothing to redistribute; scalar 0 as lmp on 1 rank",
)];

pub(super) fn parse(a: &Args) -> Result<FixKind, Diagnostic> {
    let (cmd, rest) = (a.cmd, a.rest);
    Ok({
        let nevery = rest.first().ok_or_else(|| args::missing(cmd, "Nevery"))?;
        let nevery_value = args::int(nevery, "Nevery")?;
        if nevery_value < 0 {
            return Err(Diagnostic::error_at(
                nevery.span,
                "Illegal fix balance command",
            ));
        }
        let th = rest.get(1).ok_or_else(|| args::missing(cmd, "thresh"))?;
        args::float(th, "thresh")?;
        rest.get(2)
            .ok_or_else(|| args::missing(cmd, "balance style (shift or rcb)"))?;
        FixKind::Balance {
            nevery: nevery_value,
        }
    })
}
