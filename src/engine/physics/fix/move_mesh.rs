//! `fix ID group move/mesh mesh MESH style args...` (LIGGGHTS-PUBLIC 3.8.0,
//! fix_move_mesh.cpp, mesh_mover_linear.cpp, mesh_mover_rotation.cpp): moves a
//! `fix mesh/surface` each step and sets its node velocities, which the mesh wall reads
//! at each contact (pair/liggghts/wall_mesh.rs). Styles: linear, linear/variable,
//! wiggle, viblin, rotate, rotate/variable, riggle, vibrot. Several may act on one mesh: each step they
//! apply in the order they were defined, the first one clearing the velocities, and a
//! rotation's reference point travels with the movements of the movers before it and
//! its own (FixMesh::move/rotate pass each movement to the movers from the caller on).
//!
//! The movement itself is applied by the physics side (liggghts_mesh.rs), which owns
//! both this fix and the mesh: [`MoveMesh::step_op`] says what this step does.

use super::vars::FixVars;
use super::{fix_style_any, FixStyle, StepInfo};
use crate::diag::Diagnostic;
use crate::engine::physics::mesh::motion::MeshOp;
use crate::engine::setup::args;
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

pub(crate) const REGISTRY: &[Entry] = &[e(
    "move/mesh",
    Fix,
    Partial,
    "LIGGGHTS: linear, linear/variable, wiggle, viblin, rotate, rotate/variable, riggle, vibrot (several on one mesh superpose); the node velocities feed the mesh walls",
)];

#[derive(Clone, Debug, PartialEq)]
enum Mover {
    Linear {
        vel: [f64; 3],
    },
    LinearVar {
        names: [String; 3],
    },
    Wiggle {
        amp: [f64; 3],
        omega: f64,
    },
    Rotate {
        axis: [f64; 3],
        omega: f64,
    },
    RotateVar {
        axis: [f64; 3],
        name: String,
    },
    Riggle {
        point: [f64; 3],
        axis: [f64; 3],
        omega: f64,
        amp: f64,
    },
    /// viblin/vibrot: Σ amplitude·cos(ω t + phase) along the axis / about it.
    VibLin {
        axis: [f64; 3],
        terms: Vec<[f64; 3]>,
    },
    VibRot {
        point: [f64; 3],
        axis: [f64; 3],
        terms: Vec<[f64; 3]>,
    },
}

/// −Σ a ω sin(ω t + φ) over the terms [a, φ, ω], in LIGGGHTS's order.
fn vib_rate(terms: &[[f64; 3]], t: f64) -> f64 {
    let mut v = 0.0;
    for [a, phi, w] in terms {
        v -= a * w * (w * t + phi).sin();
    }
    v
}

#[derive(Clone, Debug)]
pub struct MoveMesh {
    pub id: String,
    pub mesh_id: String,
    mover: Mover,
    /// FixMoveMesh::time_ (from the fix's creation).
    time: f64,
    /// The variables' values for this step (linear/variable, rotate/variable).
    values: [f64; 3],
    /// The movement of this step, set by initial_integrate.
    pending: Option<MeshOp>,
    /// The rotate styles' reference point (MeshMover::add_reference_point).
    pub refpt: Option<[f64; 3]>,
}

fn norm(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let inv = if n == 0. { 0. } else { 1. / n };
    [v[0] * inv, v[1] * inv, v[2] * inv]
}

/// LIGGGHTS's warning line for excess mover arguments.
fn excess(style: &str, n: &str, file: &str, line: u32) -> String {
    format!(
        "WARNING: Movement type {style} requires only {n} arguments, excess arguments will be ignored (./src/{file}:{line})"
    )
}

impl MoveMesh {
    /// Parse the command; `mesh_ok(id)` says whether a mesh fix of that ID exists and
    /// whether it has a surface velocity. Returns the fix and its warning lines.
    pub fn parse(
        cmd: &Command,
        mesh: impl Fn(&str) -> Option<bool>,
    ) -> Result<(MoveMesh, Vec<String>), Diagnostic> {
        let a = &cmd.args;
        let id = a.first().ok_or_else(|| args::missing(cmd, "fix ID"))?;
        let at = |k: usize| a.get(k).map_or(cmd.name.span, |w| w.span);
        let fail = |k: usize, why: &str| Diagnostic::error_at(at(k), why.to_string());
        if a.len() < 6 {
            return Err(fail(
                2,
                "Illegal fix move/mesh command, you need to specify a mesh",
            ));
        }
        if a[3].text != "mesh" {
            return Err(fail(
                3,
                "Illegal fix move/mesh command, expecting keyword 'mesh'",
            ));
        }
        let Some(surface_vel) = mesh(&a[4].text) else {
            return Err(fail(
                4,
                "Illegal fix move/mesh command, illegal mesh ID provided",
            ));
        };
        let m = &a[5..];
        let (mover, warning) = parse_mover(m, cmd)?;
        if surface_vel {
            return Err(fail(4, "Illegal fix move/mesh command, cannot apply move to a mesh using keywords 'velocity' or 'angular_velocity'"));
        }
        let refpt = match &mover {
            Mover::Rotate { .. } | Mover::RotateVar { .. } => Some(point(m, cmd)?),
            _ => None,
        };
        Ok((
            MoveMesh {
                id: id.text.clone(),
                mesh_id: a[4].text.clone(),
                mover,
                time: 0.0,
                values: [0.0; 3],
                pending: None,
                refpt,
            },
            warning.into_iter().collect(),
        ))
    }

    /// The movement initial_integrate computed for this step (taken once).
    pub fn step_op(&mut self) -> Option<MeshOp> {
        self.pending.take()
    }

    fn var_names(&self) -> Vec<(usize, &str)> {
        match &self.mover {
            Mover::LinearVar { names } => names.iter().map(|s| s.as_str()).enumerate().collect(),
            Mover::RotateVar { name, .. } => vec![(0, name.as_str())],
            _ => Vec::new(),
        }
    }

    fn var_error(&self, k: usize) -> Diagnostic {
        Diagnostic::error(match &self.mover {
            Mover::RotateVar { .. } => {
                "Variable name 1 for fix move/mesh rotate/variable does not exist".to_string()
            }
            _ => format!(
                "Variable name {} for fix move/mesh linear/variable does not exist",
                k + 1
            ),
        })
    }
}

fn num(w: Option<&Word>, cmd: &Command) -> Result<f64, Diagnostic> {
    let w = w.ok_or_else(|| args::missing(cmd, "number"))?;
    args::float(w, "number")
}

fn expect(m: &[Word], k: usize, kw: &str) -> Result<(), Diagnostic> {
    if m[k].text != kw {
        return Err(Diagnostic::error_at(
            m[k].span,
            format!("Expected keyword '{kw}'"),
        ));
    }
    Ok(())
}

/// The rotate styles' `origin x y z`.
fn point(m: &[Word], cmd: &Command) -> Result<[f64; 3], Diagnostic> {
    Ok([
        num(m.get(2), cmd)?,
        num(m.get(3), cmd)?,
        num(m.get(4), cmd)?,
    ])
}

/// `origin x y z axis ax ay az` of the rotate styles: the axis normalised.
fn origin_axis(m: &[Word], cmd: &Command) -> Result<[f64; 3], Diagnostic> {
    expect(m, 1, "origin")?;
    point(m, cmd)?;
    expect(m, 5, "axis")?;
    Ok(norm([
        num(m.get(6), cmd)?,
        num(m.get(7), cmd)?,
        num(m.get(8), cmd)?,
    ]))
}

/// The mover's words (`m[0]` its style), as each MeshMover constructor reads them.
fn parse_mover(m: &[Word], cmd: &Command) -> Result<(Mover, Option<String>), Diagnostic> {
    let style = m[0].text.as_str();
    let short = |what: &str| {
        Diagnostic::error_at(
            m[0].span,
            format!("Not enough arguments for movement type {what}"),
        )
    };
    let two_pi = 2. * std::f64::consts::PI;
    let strip = |w: &Word| w.text.get(2..).unwrap_or("").to_string();
    let (need, file, line) = match style {
        "linear" => (4, "mesh_mover_linear.cpp", 73),
        "linear/variable" => (4, "mesh_mover_linear.cpp", 125),
        "wiggle" => (7, "mesh_mover_linear.cpp", 236),
        "rotate" => (11, "mesh_mover_rotation.cpp", 73),
        "rotate/variable" => (11, "mesh_mover_rotation.cpp", 151),
        "riggle" => (13, "mesh_mover_rotation.cpp", 259),
        "viblin" | "vibrot" => return parse_vib(m, cmd),
        _ => {
            return Err(Diagnostic::error_at(
                m[0].span,
                "Mesh movement type not available",
            ))
        }
    };
    if m.len() < need {
        return Err(short(style));
    }
    let warning = (m.len() > need).then(|| excess(style, &need.to_string(), file, line));
    let mover = match style {
        "linear" => Mover::Linear {
            vel: [
                num(m.get(1), cmd)?,
                num(m.get(2), cmd)?,
                num(m.get(3), cmd)?,
            ],
        },
        "linear/variable" => Mover::LinearVar {
            names: [strip(&m[1]), strip(&m[2]), strip(&m[3])],
        },
        "wiggle" => {
            expect(m, 1, "amplitude")?;
            let amp = [
                num(m.get(2), cmd)?,
                num(m.get(3), cmd)?,
                num(m.get(4), cmd)?,
            ];
            expect(m, 5, "period")?;
            Mover::Wiggle {
                amp,
                omega: two_pi / num(m.get(6), cmd)?,
            }
        }
        "rotate" => {
            let axis = origin_axis(m, cmd)?;
            expect(m, 9, "period")?;
            Mover::Rotate {
                axis,
                omega: two_pi / num(m.get(10), cmd)?,
            }
        }
        "rotate/variable" => {
            let axis = origin_axis(m, cmd)?;
            expect(m, 9, "omega")?;
            Mover::RotateVar {
                axis,
                name: strip(&m[10]),
            }
        }
        _ => {
            let axis = origin_axis(m, cmd)?;
            expect(m, 9, "period")?;
            let omega = two_pi / num(m.get(10), cmd)?;
            expect(m, 11, "amplitude")?;
            Mover::Riggle {
                point: point(m, cmd)?,
                axis,
                omega,
                amp: std::f64::consts::PI * num(m.get(12), cmd)? / 180.,
            }
        }
    };
    Ok((mover, warning))
}

/// MeshMoverVibLin / MeshMoverVibRot: `viblin axis ax ay az order n amplitude a.. phase
/// p.. period T..` and `vibrot origin x y z axis ax ay az order n ...`. LIGGGHTS checks
/// the length against 10 + 2n (14 + 2n) words, so a complete command warns.
fn parse_vib(m: &[Word], cmd: &Command) -> Result<(Mover, Option<String>), Diagnostic> {
    let rot = m[0].text == "vibrot";
    let style = m[0].text.as_str();
    let short = || {
        Diagnostic::error_at(
            m[0].span,
            format!("Not enough arguments for movement type {style}"),
        )
    };
    let base = if rot { 14 } else { 10 };
    let ko = if rot { 9 } else { 5 };
    if m.len() < if rot { 11 } else { 7 } {
        return Err(short());
    }
    expect(m, ko, "order")?;
    let ord = args::int(&m[ko + 1], "order")?;
    let order_err = || {
        Diagnostic::error_at(
            m[ko + 1].span,
            "order can be at most 30 and must be greater 0",
        )
    };
    if rot && !(1..=30).contains(&ord) {
        return Err(order_err());
    }
    let n = usize::try_from(ord).unwrap_or(0);
    if m.len() < base + 2 * n {
        return Err(short());
    }
    let warning = (m.len() > base + 2 * n).then(|| {
        let (name, file, line) = if rot {
            ("vibrot", "mesh_mover_rotation.cpp", 347)
        } else {
            ("wiggle", "mesh_mover_linear.cpp", 303)
        };
        excess(name, &format!("({base} + 2*$order)"), file, line)
    });
    if !rot && !(1..=30).contains(&ord) {
        return Err(order_err());
    }
    let (point, ka) = if rot {
        expect(m, 1, "origin")?;
        (point(m, cmd)?, 5)
    } else {
        ([0.0; 3], 1)
    };
    expect(m, ka, "axis")?;
    let axis = norm([
        num(m.get(ka + 1), cmd)?,
        num(m.get(ka + 2), cmd)?,
        num(m.get(ka + 3), cmd)?,
    ]);
    let k0 = ko + 2;
    expect(m, k0, "amplitude")?;
    if m.len() <= k0 + 2 + 2 * n {
        return Err(short());
    }
    expect(m, k0 + 1 + n, "phase")?;
    expect(m, k0 + 2 + 2 * n, "period")?;
    let mut terms = Vec::with_capacity(n);
    for j in 0..n {
        let a = num(m.get(k0 + 1 + j), cmd)?;
        let phi = num(m.get(k0 + 2 + n + j), cmd)?;
        let w = 2. * std::f64::consts::PI / num(m.get(k0 + 3 + 2 * n + j), cmd)?;
        terms.push([a, phi, w]);
    }
    let mover = if rot {
        Mover::VibRot { point, axis, terms }
    } else {
        Mover::VibLin { axis, terms }
    };
    Ok((mover, warning))
}

impl FixStyle for MoveMesh {
    fn initial_integrate(&mut self, _atoms: &mut Atoms, _group_bit: u32, step: &StepInfo) {
        let dt = step.dt;
        self.time += dt;
        let t = self.time;
        let scale = |v: &[f64; 3], s: f64| [v[0] * s, v[1] * s, v[2] * s];
        self.pending = Some(match &self.mover {
            Mover::Linear { vel } => MeshOp::Translate {
                dx: scale(vel, dt),
                vel: *vel,
            },
            Mover::LinearVar { .. } => MeshOp::Translate {
                dx: scale(&self.values, dt),
                vel: self.values,
            },
            Mover::Wiggle { amp, omega } => {
                let v = scale(amp, omega * (omega * t).cos());
                MeshOp::Translate {
                    dx: scale(&v, dt),
                    vel: v,
                }
            }
            Mover::Rotate { axis, omega } => MeshOp::Rotate {
                dphi: omega * dt,
                axis: *axis,
                omega: *omega,
                center: None,
            },
            Mover::RotateVar { axis, .. } => MeshOp::Rotate {
                dphi: self.values[0] * dt,
                axis: *axis,
                omega: self.values[0],
                center: None,
            },
            Mover::Riggle {
                point,
                axis,
                omega,
                amp,
            } => {
                let pre = omega * amp * (omega * t).cos();
                MeshOp::Rotate {
                    dphi: pre * dt,
                    axis: *axis,
                    omega: pre,
                    center: Some(*point),
                }
            }
            Mover::VibLin { axis, terms } => {
                let v = scale(axis, vib_rate(terms, t));
                MeshOp::Translate {
                    dx: scale(&v, dt),
                    vel: v,
                }
            }
            Mover::VibRot { point, axis, terms } => {
                let w = vib_rate(terms, t);
                MeshOp::Rotate {
                    dphi: w * dt,
                    axis: *axis,
                    omega: w,
                    center: Some(*point),
                }
            }
        });
    }

    fn has_vars(&self) -> bool {
        !self.var_names().is_empty()
    }

    /// MeshMover*Variable::setup: each variable still exists.
    fn check_vars(&self, _world: &World, vars: &dyn FixVars) -> Result<(), Diagnostic> {
        for (k, name) in self.var_names() {
            if vars.style(name) == super::VarStyle::Missing {
                return Err(self.var_error(k));
            }
        }
        Ok(())
    }

    /// The variables, evaluated in initial_integrate as LIGGGHTS does.
    fn update_vars(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        initial: bool,
    ) -> Result<(), Diagnostic> {
        if !initial {
            return Ok(());
        }
        let names: Vec<(usize, String)> = self
            .var_names()
            .into_iter()
            .map(|(k, s)| (k, s.to_string()))
            .collect();
        for (k, name) in names {
            if vars.style(&name) == super::VarStyle::Missing {
                return Err(self.var_error(k));
            }
            self.values[k] = vars.equal(world, &name).map_err(Diagnostic::from)?;
        }
        Ok(())
    }

    fix_style_any!();
}
