//! `emit -lammps 2025`: a deck that means to lmp-rs what it meant to LAMMPS 2021 (its
//! commands run under 2021's semantics in the recorder), written for LAMMPS 22 Jul 2025.
//!
//! Most of what changed between the releases is the order of floating-point operations
//! (golden/lammps-2025/README.md §1–§2): LAMMPS 2025 then runs the emitted deck with the
//! numbers of `lmp-rs -lammps 2025`, and no input could ask 2025 for 2021's roundings. What
//! changed *meaning* is handled here, line by line:
//!
//! * `neigh_modify` without `delay`: the default delay went from 10 to 0 (§8), so emit
//!   writes 2021's `delay 10` out (the run-start `neigh_modify` emit adds already has it);
//! * `fix pour` defined under one timestep and first run under another: 2025 takes the
//!   run's dt for the insertion interval (§4), 2021 the dt at the fix, and no 2025 input
//!   gives the latter: refused at the fix; a `timestep` change after a run while a fix pour
//!   exists is an error in 2025 ("Cannot change timestep with fix pour"): refused there;
//! * `fix wall/gran(/region) granular` with 2021's law (the default `-wall-law 2021`):
//!   2025 has only the corrected law (§2.4): refused; with `-wall-law corrected` it is
//!   written as is, since that is what 2025 computes;
//! * `twisting marshall` with a `mindlin*` tangential model: 2025 takes the twist
//!   stiffness from the unscaled tangential coefficient (§1.11), a different torque with
//!   no 2021-equivalent input: refused at the word.

use crate::diag::Diagnostic;
use crate::engine::state::world::WallLaw;
use crate::engine::Engine;
use crate::script::command::{Command, Word};

/// The header line of a deck for LAMMPS 2025.
pub(super) const HEADER_NOTE: &str = "LAMMPS 22 Jul 2025 syntax, with LAMMPS 2021's meaning (golden/lammps-2025/README.md); variables, loops and includes are resolved.";

/// What the translation remembers between lines.
#[derive(Debug, Default)]
pub(super) struct Translate {
    /// `fix pour` lines not yet followed by a run, with the dt in force at each.
    pending_pours: Vec<(Command, f64)>,
    /// A fix pour exists (it cannot be unfixed in a way lmp-rs tracks here: conservative).
    any_pour: bool,
}

fn refuse(w: &Word, msg: String, help: &str) -> Diagnostic {
    Diagnostic::error_at(w.span, msg).with_help(help.to_string())
}

impl Translate {
    /// Check `cmd` (already executed by the 2021 dry run, `runs` runs before it) and
    /// return the text to write, or refuse.
    pub(super) fn line(
        &mut self,
        cmd: &Command,
        text: String,
        engine: &Engine,
        runs: usize,
    ) -> Result<String, Diagnostic> {
        let name = cmd.name.text.as_str();
        let style = cmd.args.get(2).map(|w| w.text.as_str());
        match (name, style) {
            ("neigh_modify", _) if !cmd.args.iter().any(|w| w.text == "delay") => {
                let d = engine.physics.neigh_settings();
                if d.delay.is_none() {
                    let delay = d.delay_in(engine.world.lammps.semantics());
                    return Ok(format!("{text} delay {delay}"));
                }
            }
            ("fix", Some("pour")) => {
                self.pending_pours.push((cmd.clone(), engine.world.dt));
                self.any_pour = true;
            }
            ("fix", Some("wall/gran" | "wall/gran/region")) => wall(cmd, engine)?,
            ("pair_coeff", _) => twist(cmd)?,
            ("run", _) => {
                let dt = engine.world.dt;
                if let Some((fix, at)) = self.pending_pours.iter().find(|(_, at)| *at != dt) {
                    // found at the run, reported at the fix (with the fix's own text)
                    let mut d = refuse(
                        &fix.name,
                        format!(
                            "emit cannot write this fix pour for LAMMPS 2025: it is defined under timestep {at}, but the first run uses {dt}; LAMMPS 2021 computes its insertion interval with the former, LAMMPS 2025 with the latter (golden/lammps-2025/README.md §4)"
                        ),
                        "put the `timestep` command before `fix pour` (then both releases insert alike)",
                    );
                    d.expanded = Some(fix.text.trim().to_string());
                    return Err(d);
                }
                self.pending_pours.clear();
            }
            ("timestep", _) if self.any_pour && runs > 0 => {
                return Err(refuse(
                    &cmd.name,
                    "emit cannot write this timestep for LAMMPS 2025: changing the timestep after a run while a fix pour is defined is an error there (\"Cannot change timestep with fix pour\", golden/lammps-2025/README.md §4)".into(),
                    "unfix the pour before changing the timestep, or keep one timestep",
                ));
            }
            _ => {}
        }
        Ok(text)
    }
}

/// fix wall/gran(/region) granular: only the corrected law exists in 2025.
fn wall(cmd: &Command, engine: &Engine) -> Result<(), Diagnostic> {
    if !crate::engine::physics::is_granular_wall(cmd) {
        return Ok(());
    }
    if engine.world.wall_law == WallLaw::Lammps2021 {
        let w = cmd.args.get(3).unwrap_or(&cmd.name);
        return Err(refuse(
            w,
            "emit cannot write this wall for LAMMPS 2025 with LAMMPS 2021's wall law: 2025's fix wall/gran granular applies the corrected law (golden/lammps-2025/README.md §2.4), and no input gives 2021's".into(),
            "emit with -wall-law corrected (the deck then means the corrected law, which 2025 runs), or keep the deck for LAMMPS 2021",
        ));
    }
    twist(cmd)
}

/// `twisting marshall` beside a mindlin tangential model (§1.11).
fn twist(cmd: &Command) -> Result<(), Diagnostic> {
    let words = &cmd.args;
    let mindlin = words.iter().any(|w| w.text.starts_with("mindlin"));
    let marshall = words
        .windows(2)
        .find(|p| p[0].text == "twisting" && p[1].text == "marshall");
    match marshall {
        Some(p) if mindlin => Err(refuse(
            &p[1],
            "emit cannot write `twisting marshall` with a mindlin tangential model for LAMMPS 2025: 2025 takes the twisting stiffness from the unscaled tangential coefficient, 2021 from the one scaled by the contact radius (golden/lammps-2025/README.md §1.11), and no 2025 input gives 2021's torque".into(),
            "use `twisting sds` with explicit coefficients, or keep the deck for LAMMPS 2021",
        )),
        _ => Ok(()),
    }
}
