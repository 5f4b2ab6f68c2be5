//! Physical range checks of granular model coefficients, at the command that sets them
//! (`pair_coeff` of pair granular, `fix wall/gran granular`): a negative stiffness,
//! modulus or friction, ν outside (-1, 0.5] or a Tsuji restitution coefficient outside
//! [0, 1] is an error pointing at the word, instead of NaN forces steps later.
//! Words that are not numbers are left to the command's own parser.

use crate::diag::Diagnostic;
use crate::script::command::Word;

enum Range {
    NonNegative,
    Positive,
    Poisson,
    Restitution,
}

fn check(w: Option<&Word>, what: &str, range: Range, cmd: &str) -> Result<(), Diagnostic> {
    let Some(w) = w else { return Ok(()) };
    let Ok(v) = w.text.parse::<f64>() else {
        return Ok(());
    };
    let (ok, need) = match range {
        Range::NonNegative => (v >= 0.0, "must be >= 0"),
        Range::Positive => (v > 0.0, "must be > 0"),
        Range::Poisson => (v > -1.0 && v <= 0.5, "must lie in (-1, 0.5]"),
        Range::Restitution => ((0.0..=1.0).contains(&v), "must lie in [0, 1]"),
    };
    if ok {
        Ok(())
    } else {
        Err(Diagnostic::error_at(
            w.span,
            format!("Illegal {cmd} command: {what} {} {need}", w.text),
        )
        .with_help(
            "LAMMPS 2021 accepts this value (it checks no granular coefficient's range); \
             lmp-rs refuses it, since it gives NaN or unphysical forces steps later",
        ))
    }
}

/// Check the model blocks in `a` (the words after the type pair or the wall style).
pub fn granular_models(a: &[Word], cmd: &str) -> Result<(), Diagnostic> {
    use Range::*;
    let tsuji = a
        .windows(2)
        .any(|p| p[0].text == "damping" && p[1].text == "tsuji");
    let damp_what = if tsuji {
        "the restitution coefficient (damping tsuji)"
    } else {
        "the normal damping"
    };
    let at = |k: usize| a.get(k);
    for (k, w) in a.iter().enumerate() {
        match w.text.as_str() {
            "hooke" | "hertz" => {
                check(at(k + 1), "the normal stiffness kn", NonNegative, cmd)?;
                check(at(k + 2), damp_what, damp_range(tsuji), cmd)?;
            }
            "hertz/material" | "dmt" | "jkr" => {
                check(at(k + 1), "Young's modulus E", Positive, cmd)?;
                check(at(k + 2), damp_what, damp_range(tsuji), cmd)?;
                check(at(k + 3), "Poisson's ratio", Poisson, cmd)?;
                if w.text != "hertz/material" {
                    check(at(k + 4), "the surface energy", NonNegative, cmd)?;
                }
            }
            "tangential" => {
                let model = at(k + 1).map(|m| m.text.as_str()).unwrap_or("");
                let first = if model == "linear_nohistory" {
                    k + 2
                } else {
                    if at(k + 2).is_some_and(|w| w.text != "NULL") {
                        check(at(k + 2), "the tangential stiffness kt", NonNegative, cmd)?;
                    }
                    k + 3
                };
                check(at(first), "the tangential damping", NonNegative, cmd)?;
                check(at(first + 1), "the friction coefficient", NonNegative, cmd)?;
            }
            "rolling" | "twisting" if at(k + 1).is_some_and(|m| m.text == "sds") => {
                check(at(k + 2), "the stiffness", NonNegative, cmd)?;
                check(at(k + 3), "the damping", NonNegative, cmd)?;
                check(at(k + 4), "the friction coefficient", NonNegative, cmd)?;
            }
            _ => {}
        }
    }
    Ok(())
}

fn damp_range(tsuji: bool) -> Range {
    if tsuji {
        Range::Restitution
    } else {
        Range::NonNegative
    }
}
