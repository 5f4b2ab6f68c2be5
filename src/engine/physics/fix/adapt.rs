//! LIGGGHTS's `fix ID group adapt N atom diameter v_name [reset yes|no] [scale yes|no]`
//! (fix_adapt.cpp of LIGGGHTS 3.8.0, read for facts): at the run setup and every N steps
//! (N = 0: the setup only), before the forces (pre_force, after the step's neighbour
//! decision), every atom of the group gets the diameter the variable gives (an atom
//! variable is evaluated over the group; `scale yes` multiplies by the old diameter) and
//! the mass of its old density at the new size: ρ = m / (4π/3 r³), m = 4π/3 r³ ρ.
//! Ghost images take the new size at the next step's communication, as in LIGGGHTS.
//! With an equal variable and `scale yes`, LIGGGHTS carries the scaled value from one
//! atom to the next (each diameter is the product of all before it): reproduced.
//! `pair` and `kspace` adaptations and `atom charge` are refused.

use super::vars::{FixVars, VarStyle};
use super::{fix_style_any, FixStyle};
use crate::diag::Diagnostic;
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::Command;

/// Support row of the style.
pub(crate) const REGISTRY: &[Entry] = &[e(
    "adapt",
    Fix,
    Partial,
    "LIGGGHTS 3.8.0 (LIGGGHTS decks): atom diameter v_name (equal or atom variable), reset, scale; pair, kspace and atom charge refused",
)];

#[derive(Clone, Debug)]
pub struct Adapt {
    pub nevery: i64,
    pub var: String,
    pub scale: bool,
}

impl Adapt {
    /// `fix ID group adapt N atom diameter v_name [reset yes|no] [scale yes|no]`.
    pub fn parse(cmd: &Command) -> Result<Self, Diagnostic> {
        let a = &cmd.args;
        let illegal = |k: usize| {
            Diagnostic::error_at(
                a.get(k).unwrap_or(&cmd.name).span,
                "Illegal fix adapt command",
            )
        };
        if a.len() < 5 {
            return Err(illegal(a.len().min(4)));
        }
        let nevery = super::template_sphere::atol(&a[3].text);
        if nevery < 0 {
            return Err(illegal(3));
        }
        let mut k = 4;
        let mut var = None;
        while k < a.len() {
            match a[k].text.as_str() {
                "pair" | "kspace" => {
                    return Err(Diagnostic::error_at(
                        a[k].span,
                        format!("fix adapt {} is not supported by lmp-rs yet", a[k].text),
                    ))
                }
                "atom" => {
                    if k + 3 > a.len() {
                        return Err(illegal(k));
                    }
                    match a[k + 1].text.as_str() {
                        "diameter" => {}
                        "charge" => {
                            return Err(Diagnostic::error_at(
                                a[k + 1].span,
                                "fix adapt atom charge is not supported by lmp-rs yet",
                            ))
                        }
                        _ => return Err(illegal(k + 1)),
                    }
                    let Some(name) = a[k + 2].text.strip_prefix("v_") else {
                        return Err(illegal(k + 2));
                    };
                    if var.is_some() {
                        return Err(Diagnostic::error_at(
                            a[k].span,
                            "fix adapt with several atom diameter adaptations is not supported by lmp-rs yet",
                        ));
                    }
                    var = Some(name.to_string());
                    k += 3;
                }
                _ => break,
            }
        }
        let mut scale = false;
        while k < a.len() {
            let yes = match a.get(k + 1).map(|w| w.text.as_str()) {
                Some("yes") => true,
                Some("no") => false,
                _ => return Err(illegal(k)),
            };
            match a[k].text.as_str() {
                // atom diameters are not restored by reset yes
                "reset" => {}
                "scale" => scale = yes,
                _ => return Err(illegal(k)),
            }
            k += 2;
        }
        let var = var.ok_or_else(|| illegal(4))?;
        Ok(Adapt { nevery, var, scale })
    }

    /// Whether the pre_force of step `step` (or the run setup) adapts.
    pub fn due(&self, step: i64, setup: bool) -> bool {
        setup || (self.nevery > 0 && step % self.nevery == 0)
    }

    /// FixAdapt::change_settings for the atoms of `group_bit`.
    pub fn change(
        &self,
        world: &mut World,
        group_bit: u32,
        vars: &mut dyn FixVars,
    ) -> Result<(), Diagnostic> {
        let (value, per_atom) = match vars.style(&self.var) {
            VarStyle::Equal => (
                vars.equal(world, &self.var).map_err(Diagnostic::from)?,
                None,
            ),
            VarStyle::Atom => (
                0.0,
                Some(vars.atom(world, &self.var).map_err(Diagnostic::from)?),
            ),
            VarStyle::Missing => {
                return Err(Diagnostic::error(
                    "Variable name for fix adapt does not exist",
                ))
            }
            VarStyle::Other => {
                return Err(Diagnostic::error("Variable for fix adapt is invalid style"))
            }
        };
        let pi = std::f64::consts::PI;
        let a = &mut world.atoms;
        // LIGGGHTS keeps one `value` across the atoms: with an equal variable and
        // `scale yes` each atom's factor multiplies into the next one's
        let mut d = value;
        for i in 0..a.len() {
            if a.mask[i] & group_bit == 0 {
                continue;
            }
            if let Some(v) = &per_atom {
                d = v.get(i).copied().unwrap_or(0.0);
            }
            let r = a.radius[i];
            let density = a.rmass[i] / (4.0 * pi / 3.0 * r * r * r);
            if self.scale {
                d *= r * 2.0;
            }
            let r = 0.5 * d;
            a.radius[i] = r;
            a.rmass[i] = 4.0 * pi / 3.0 * r * r * r * density;
        }
        Ok(())
    }
}

impl FixStyle for Adapt {
    /// The variable is evaluated in pre_force (Physics::adapt_pre_force): the step runs
    /// with the interpreter's variables.
    fn has_vars(&self) -> bool {
        true
    }

    fn check_vars(&self, _world: &World, vars: &dyn FixVars) -> Result<(), Diagnostic> {
        match vars.style(&self.var) {
            VarStyle::Missing => Err(Diagnostic::error(
                "Variable name for fix adapt does not exist",
            )),
            VarStyle::Other => Err(Diagnostic::error("Variable for fix adapt is invalid style")),
            _ => Ok(()),
        }
    }

    fix_style_any!();
}
