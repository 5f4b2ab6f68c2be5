//! `fix gravity`: constant acceleration (chute, spherical, vector); each number may be an
//! equal-style `v_name`. Its scalar is the potential energy.

use super::{args, fix_style_any, Args, FixStyle, FixVars, ForceStep, VarArg};
use crate::diag::Diagnostic;
use crate::engine::physics::restart::FixState;
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "gravity",
    Fix,
    Full,
    "chute, spherical, vector; constants or equal-style v_",
)];

/// `fix gravity` arguments when some are variables: magnitude, then the style's angles
/// (chute: vert; spherical: phi theta) or vector components; constants as given.
#[derive(Clone, Debug)]
pub struct GravitySpec {
    style: GravityStyle,
    consts: [f64; 4],
    vars: [Option<VarArg>; 4],
    three_d: bool,
    disable: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum GravityStyle {
    Chute,
    Spherical,
    Vector,
}

/// `FixGravity::set_acceleration`: magnitude and direction to (xacc, yacc, zacc).
pub(super) fn gravity_acc(style: GravityStyle, a: [f64; 4], three_d: bool) -> [f64; 3] {
    let degree2rad = std::f64::consts::PI / 180.0;
    let magnitude = a[0];
    let grav = match style {
        GravityStyle::Chute | GravityStyle::Spherical => {
            let (phi, theta) = if style == GravityStyle::Chute {
                (0.0, 180.0 - a[1])
            } else {
                (a[1], a[2])
            };
            if three_d {
                [
                    (degree2rad * theta).sin() * (degree2rad * phi).cos(),
                    (degree2rad * theta).sin() * (degree2rad * phi).sin(),
                    (degree2rad * theta).cos(),
                ]
            } else {
                [(degree2rad * theta).sin(), (degree2rad * theta).cos(), 0.0]
            }
        }
        GravityStyle::Vector => {
            let (x, y, z) = (a[1], a[2], a[3]);
            if three_d {
                let length = (x * x + y * y + z * z).sqrt();
                [x / length, y / length, z / length]
            } else {
                let length = (x * x + y * y).sqrt();
                [x / length, y / length, 0.0]
            }
        }
    };
    [
        magnitude * grav[0],
        magnitude * grav[1],
        magnitude * grav[2],
    ]
}

/// Constant acceleration (xacc, yacc, zacc); `egrav` is the scalar (potential energy).
#[derive(Clone, Debug)]
pub struct Gravity {
    pub acc: [f64; 3],
    egrav: f64,
    /// With `v_` arguments: the arguments, re-evaluated at each post_force.
    spec: Option<Box<GravitySpec>>,
}

impl FixStyle for Gravity {
    fn post_force(&mut self, atoms: &mut Atoms, at: &ForceStep) -> Result<(), Diagnostic> {
        let n = atoms.len();
        post_force(&self.acc, &mut self.egrav, atoms, at.group_bit, n);
        Ok(())
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fn scalar(&self) -> Option<f64> {
        Some(self.egrav)
    }

    fn has_vars(&self) -> bool {
        self.spec.is_some()
    }

    fn update_vars(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        initial: bool,
    ) -> Result<(), Diagnostic> {
        match &mut self.spec {
            Some(spec) if !initial => update_vars(&mut self.acc, spec, world, vars),
            _ => Ok(()),
        }
    }

    fn save_restart(&self, s: &mut FixState) {
        s.values = vec![self.egrav];
    }

    fn load_restart(&mut self, s: &FixState) {
        if let Some(&v) = s.values.first() {
            self.egrav = v;
        }
    }

    fix_style_any!();
}

/// `fix ID g gravity magnitude chute|spherical|vector ... [disable]`; each number
/// may be an equal-style `v_name` (then re-evaluated at every post_force).
pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    let (cmd, world, rest) = (a.cmd, a.world, a.rest);
    let num = |k: usize, what: &str| -> Result<(f64, Option<VarArg>), Diagnostic> {
        let w = rest.get(k).ok_or_else(|| args::missing(cmd, what))?;
        if let Some(name) = w.text.strip_prefix("v_") {
            return Ok((0.0, Some(VarArg::new(name))));
        }
        args::float(w, &format!("fix gravity {what}")).map(|x| (x, None))
    };
    let mut consts = [0.0; 4];
    let mut vars: [Option<VarArg>; 4] = Default::default();
    (consts[0], vars[0]) = num(0, "magnitude")?;
    let style_w = rest
        .get(1)
        .ok_or_else(|| args::missing(cmd, "chute, spherical or vector"))?;
    let (style, next) = match style_w.text.as_str() {
        "chute" => {
            (consts[1], vars[1]) = num(2, "vertical angle")?;
            (GravityStyle::Chute, 3)
        }
        "spherical" => {
            (consts[1], vars[1]) = num(2, "phi")?;
            (consts[2], vars[2]) = num(3, "theta")?;
            (GravityStyle::Spherical, 4)
        }
        "vector" => {
            (consts[1], vars[1]) = num(2, "x")?;
            (consts[2], vars[2]) = num(3, "y")?;
            (consts[3], vars[3]) = num(4, "z")?;
            (GravityStyle::Vector, 5)
        }
        _ => {
            return Err(args::unknown(
                style_w,
                "fix gravity",
                &["chute", "spherical", "vector"],
            ))
        }
    };
    let mut disable = false;
    for w in &rest[next.min(rest.len())..] {
        if w.text == "disable" {
            disable = true;
        } else {
            return Err(args::unknown(w, "fix gravity", &["disable"]));
        }
    }
    let three_d = world.dimension == 3;
    if vars.iter().any(Option::is_some) {
        let spec = GravitySpec {
            style,
            consts,
            vars,
            three_d,
            disable,
        };
        return Ok(Box::new(Gravity {
            acc: [0.0; 3],
            egrav: 0.0,
            spec: Some(Box::new(spec)),
        }));
    }
    let acc = if disable {
        [0.0; 3]
    } else {
        gravity_acc(style, consts, three_d)
    };
    if acc.iter().any(|a| !a.is_finite()) {
        return Err(Diagnostic::error_at(
            style_w.span,
            "fix gravity: the direction vector has zero length",
        )
        .with_help(
            "LAMMPS accepts this and divides by the zero length: every acceleration is NaN",
        ));
    }
    Ok(Box::new(Gravity {
        acc,
        egrav: 0.0,
        spec: None,
    }))
}

/// Re-evaluate the `v_` arguments and the acceleration (before each post_force).
fn update_vars(
    acc: &mut [f64; 3],
    spec: &mut GravitySpec,
    world: &mut World,
    vars: &mut dyn FixVars,
) -> Result<(), Diagnostic> {
    let mut vals = spec.consts;
    for (k, a) in spec.vars.iter_mut().enumerate() {
        if let Some(a) = a {
            a.evaluate(world, vars, "gravity", false)?;
            vals[k] = a.value;
        }
    }
    *acc = if spec.disable {
        [0.0; 3]
    } else {
        gravity_acc(spec.style, vals, spec.three_d)
    };
    Ok(())
}

fn post_force(acc: &[f64; 3], egrav: &mut f64, atoms: &mut Atoms, bit: u32, n: usize) {
    // `disable` is folded into acc = 0 (LAMMPS skips the loop; adding 0 is the same).
    *egrav = 0.0;
    for i in 0..n {
        if atoms.mask[i] & bit != 0 {
            let massone = atoms.rmass[i];
            atoms.f[i][0] += massone * acc[0];
            atoms.f[i][1] += massone * acc[1];
            atoms.f[i][2] += massone * acc[2];
            let x = atoms.x[i];
            *egrav -= massone * (acc[0] * x[0] + acc[1] * x[1] + acc[2] * x[2]);
        }
    }
}
