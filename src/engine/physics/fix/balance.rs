//! `fix balance`: checked and kept; on one process there is nothing to redistribute.

use super::{args, fix_style_any, Args, FixStyle};
use crate::diag::Diagnostic;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "balance",
    Fix,
    Full,
    "one process: nothing to redistribute; scalar 0 as lmp on 1 rank",
)];

/// `fix balance`: moves work between MPI ranks, so nothing to do on one process; its
/// scalar (the imbalance factor after the last rebalance) stays 0 because with one rank
/// LAMMPS never computes one. It still forces a reneighbouring every `nevery` steps (its
/// next_reneighbor), which moves the atom sort.
#[derive(Clone, Debug)]
pub(super) struct Balance {
    nevery: i64,
}

impl FixStyle for Balance {
    fn scalar(&self) -> Option<f64> {
        Some(0.0)
    }

    /// Its next_reneighbor is the next multiple of nevery after the setup step.
    fn forces_reneighbor(&self, ntimestep: i64) -> bool {
        self.nevery > 0 && ntimestep % self.nevery == 0
    }

    fix_style_any!();
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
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
        let style = rest
            .get(2)
            .ok_or_else(|| args::missing(cmd, "balance style (shift or rcb)"))?;
        // FixBalance's own checks of its style words (it balances nothing on one process)
        let illegal = |w: &crate::script::command::Word| {
            Diagnostic::error_at(w.span, "Illegal fix balance command")
        };
        match style.text.as_str() {
            "shift" => {
                let last = rest.get(5).ok_or_else(|| illegal(style))?;
                if args::int(&rest[4], "Niter")? <= 0 {
                    return Err(illegal(&rest[4]));
                }
                if args::float(last, "stopthresh")? < 1.0 {
                    return Err(illegal(last));
                }
            }
            "rcb" => {}
            _ => return Err(illegal(style)),
        }
        Box::new(Balance {
            nevery: nevery_value,
        })
    })
}
