//! The time-integration and force-modifying fixes of the physics side, with LAMMPS 2021
//! semantics: `nve/sphere`, `nve`, `enforce2d`, `setforce`, `move linear|wiggle`,
//! `freeze`, `viscous`.

pub mod pour;

use std::collections::HashMap;

use rayon::prelude::*;

use super::parallel::in_pool;

/// Per-atom items of the zipped integrator loops (x, v, ω, (f, τ), (m, r), mask) etc.
type NveSphereItem<'a> = (
    (
        (
            ((&'a mut [f64; 3], &'a mut [f64; 3]), &'a mut [f64; 3]),
            (&'a [f64; 3], &'a [f64; 3]),
        ),
        (&'a f64, &'a f64),
    ),
    &'a u32,
);
type Enforce2dItem<'a> = (
    (
        ((&'a mut [f64; 3], &'a mut [f64; 3]), &'a mut [f64; 3]),
        &'a mut [f64; 3],
    ),
    &'a u32,
);
type NveSphereFinalItem<'a> = (
    (
        (
            (&'a mut [f64; 3], &'a mut [f64; 3]),
            (&'a [f64; 3], &'a [f64; 3]),
        ),
        (&'a f64, &'a f64),
    ),
    &'a u32,
);

use super::args;
use crate::command::Command;
use crate::diag::Diagnostic;
use crate::engine::system::Atoms;
use crate::engine::world::World;

/// Style of a variable a fix names (`v_name`), as the fixes' init checks need it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarStyle {
    Missing,
    /// equal (or internal) style: one value.
    Equal,
    /// atom style: one value per local atom.
    Atom,
    Other,
}

/// Variable evaluation for fixes during a run (the setup side owns the variables).
pub trait FixVars {
    fn style(&self, name: &str) -> VarStyle;
    fn equal(&mut self, world: &mut World, name: &str) -> Result<f64, String>;
    /// One value per local atom, in local order.
    fn atom(&mut self, world: &mut World, name: &str) -> Result<Vec<f64>, String>;
    /// Some dynamic group is re-evaluated at the post_integrate of `step`.
    fn post_integrate_due(&self, _step: i64) -> bool {
        false
    }
    /// Re-evaluate the dynamic groups due (all of them at `setup`): LAMMPS's fixes
    /// GROUP_ID, at their setup and post_integrate.
    fn post_integrate(&mut self, _world: &mut World, _setup: bool) -> Result<(), String> {
        Ok(())
    }
}

/// No variables (physics driven without the interpreter): every `v_` fails.
pub struct NoVars;

impl FixVars for NoVars {
    fn style(&self, _: &str) -> VarStyle {
        VarStyle::Missing
    }
    fn equal(&mut self, _: &mut World, name: &str) -> Result<f64, String> {
        Err(format!("Variable {name} is not available here"))
    }
    fn atom(&mut self, _: &mut World, name: &str) -> Result<Vec<f64>, String> {
        Err(format!("Variable {name} is not available here"))
    }
}

/// A fix argument given as `v_name`, with its values from the last evaluation.
#[derive(Clone, Debug)]
pub struct VarArg {
    pub name: String,
    pub atom: bool,
    pub value: f64,
    pub per_atom: Vec<f64>,
}

impl VarArg {
    fn new(name: &str) -> Self {
        VarArg {
            name: name.to_string(),
            atom: false,
            value: 0.0,
            per_atom: Vec::new(),
        }
    }

    /// Value for local atom i.
    fn get(&self, i: usize) -> f64 {
        if self.atom {
            self.per_atom.get(i).copied().unwrap_or(0.0)
        } else {
            self.value
        }
    }

    /// LAMMPS init's check, then compute_equal / compute_atom.
    fn evaluate(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        fix: &str,
        atom_ok: bool,
    ) -> Result<(), Diagnostic> {
        match vars.style(&self.name) {
            VarStyle::Missing => {
                return Err(Diagnostic::error(format!(
                    "Variable name {} for fix {fix} does not exist",
                    self.name
                )))
            }
            VarStyle::Equal => {
                self.atom = false;
                self.value = vars.equal(world, &self.name).map_err(Diagnostic::error)?;
            }
            VarStyle::Atom if atom_ok => {
                self.atom = true;
                self.per_atom = vars.atom(world, &self.name).map_err(Diagnostic::error)?;
            }
            _ => {
                return Err(Diagnostic::error(format!(
                    "Variable {} for fix {fix} is invalid style",
                    self.name
                )))
            }
        }
        Ok(())
    }
}

/// A constant, `NULL`, or `v_name` argument.
fn arg_or_var(
    w: &crate::command::Word,
    what: &str,
) -> Result<(Option<f64>, Option<VarArg>), Diagnostic> {
    if let Some(name) = w.text.strip_prefix("v_") {
        return Ok((None, Some(VarArg::new(name))));
    }
    xyz_or_null(w, what).map(|v| (v, None))
}

/// Per-atom loops split into rayon tasks of at least this many atoms (scheduling costs
/// microseconds; small systems stay on one thread).
const PAR_MIN_ATOMS: usize = 2048;

#[derive(Clone, Debug)]
pub enum MoveStyle {
    /// Prescribed velocity per component (None = NULL: integrated).
    Linear { v: [Option<f64>; 3] },
    /// Amplitude per component and angular frequency 2π/period.
    Wiggle { amp: [Option<f64>; 3], omega: f64 },
    /// Rigid rotation of X0 about the axis through `point` along `runit`.
    Rotate {
        point: [f64; 3],
        runit: [f64; 3],
        omega: f64,
    },
    /// `variable`: displacement from X0 and velocity per component (None = NULL).
    Variable(Box<MoveVars>),
}

#[derive(Clone, Debug)]
pub struct MoveVars {
    disp: [Option<VarArg>; 3],
    vel: [Option<VarArg>; 3],
}

#[derive(Clone, Debug)]
pub enum FixKind {
    /// Inertia prefactor 0.4, or 0.5 with `disc`.
    NveSphere {
        inertia: f64,
    },
    Nve,
    Enforce2d,
    SetForce {
        value: [Option<f64>; 3],
        /// `v_name` components (equal- or atom-style), evaluated at each post_force.
        vars: [Option<VarArg>; 3],
        foriginal: [f64; 3],
    },
    Move {
        style: MoveStyle,
        time_origin: i64,
        /// Unwrapped position at creation, by atom tag (LAMMPS `xoriginal`).
        x0_by_tag: HashMap<i64, [f64; 3]>,
        /// The same in the current local order (rebuilt at run setup, permuted on sort).
        x0: Vec<[f64; 3]>,
    },
    Freeze {
        foriginal: [f64; 3],
    },
    /// Drag coefficient per type (index 0 unused).
    Viscous {
        gamma: Vec<f64>,
    },
    /// Sets each non-NULL component to the group average plus the value; `fsum` is the
    /// group's total force before the change (the fix's global vector).
    AveForce {
        value: [Option<f64>; 3],
        /// `v_name` components (equal-style), evaluated at each post_force.
        vars: [Option<VarArg>; 3],
        fsum: [f64; 3],
    },
    WallGran(Box<super::wall::WallGran>),
    WallGranRegion(Box<super::wall_region::WallGranRegion>),
    /// `fix balance`: moves work between MPI ranks, so nothing to do on one process;
    /// its scalar (the imbalance factor after the last rebalance) stays 0 because with
    /// one rank LAMMPS never computes one. It still forces a reneighbouring every
    /// `nevery` steps (its next_reneighbor), which moves the atom sort.
    Balance {
        nevery: i64,
    },
    /// LIGGGHTS `wall/gran model ... primitive` (built by physics.rs, see liggghts.rs).
    LiggghtsWall(Box<super::liggghts::LiggghtsWall>),
    /// Constant acceleration (xacc, yacc, zacc); `egrav` is the scalar (potential energy).
    Gravity {
        acc: [f64; 3],
        egrav: f64,
        /// With `v_` arguments: the arguments, re-evaluated at each post_force.
        spec: Option<Box<GravitySpec>>,
    },
    /// Particle insertion (built by physics.rs from the regions, see pour.rs).
    Pour(Box<pour::Pour>),
}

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
enum GravityStyle {
    Chute,
    Spherical,
    Vector,
}

/// `FixGravity::set_acceleration`: magnitude and direction to (xacc, yacc, zacc).
fn gravity_acc(style: GravityStyle, a: [f64; 4], three_d: bool) -> [f64; 3] {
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

#[derive(Clone, Debug)]
pub struct Fix {
    pub id: String,
    pub group_bit: u32,
    pub style: String,
    pub kind: FixKind,
}

/// Styles this side implements.
pub const STYLES: &[&str] = &[
    "nve/sphere",
    "nve",
    "enforce2d",
    "setforce",
    "move",
    "freeze",
    "viscous",
    "gravity",
    "aveforce",
    "wall/gran",
    "wall/gran/region",
    "balance",
];

fn xyz_or_null(w: &crate::command::Word, what: &str) -> Result<Option<f64>, Diagnostic> {
    if w.text == "NULL" {
        return Ok(None);
    }
    if w.text.starts_with("v_") {
        return Err(Diagnostic::error_at(
            w.span,
            format!(
                "{what}: variable references ('{}') are not supported yet",
                w.text
            ),
        )
        .with_help("give a constant or NULL"));
    }
    args::float(w, what).map(Some)
}

/// Unwrapped coordinates (LAMMPS `Domain::unmap`).
fn unmap(world: &World, i: usize) -> [f64; 3] {
    let x = world.atoms.x[i];
    let img = world.atoms.image[i];
    match &world.domain {
        Some(d) => [
            x[0] + img[0] as f64 * d.len(0),
            x[1] + img[1] as f64 * d.len(1),
            x[2] + img[2] as f64 * d.len(2),
        ],
        None => x,
    }
}

impl Fix {
    /// Parse `fix ID group style args...` for one of [`STYLES`].
    pub fn parse(cmd: &Command, world: &World) -> Result<Fix, Diagnostic> {
        let a = &cmd.args;
        let id = a.first().ok_or_else(|| args::missing(cmd, "fix ID"))?;
        let group = a.get(1).ok_or_else(|| args::missing(cmd, "group ID"))?;
        let style = a.get(2).ok_or_else(|| args::missing(cmd, "fix style"))?;
        if !id.text.chars().all(|c| c.is_alphanumeric() || c == '_') {
            return Err(Diagnostic::error_at(
                id.span,
                "Fix ID must be alphanumeric or underscore characters",
            ));
        }
        let group_bit = args::group_bit(world, group)?;
        let rest = &a[3..];
        let need_box = || -> Result<(), Diagnostic> {
            if world.domain.is_none() {
                Err(Diagnostic::error_at(
                    cmd.name.span,
                    "Fix command before simulation box is defined",
                ))
            } else {
                Ok(())
            }
        };
        need_box()?;
        let no_more = |k: usize| -> Result<(), Diagnostic> {
            match rest.get(k) {
                Some(w) => Err(Diagnostic::error_at(
                    w.span,
                    format!(
                        "Illegal fix {} command: unexpected argument '{}'",
                        style.text, w.text
                    ),
                )),
                None => Ok(()),
            }
        };
        let kind = match style.text.as_str() {
            "nve/sphere" => {
                // LIGGGHTS integrates 2-d granular atoms as discs by itself
                let lig2d = world.liggghts_atoms && world.dimension == 2;
                let mut inertia = if lig2d { 0.5 } else { 0.4 };
                let mut k = 0;
                while k < rest.len() {
                    let w = &rest[k];
                    match w.text.as_str() {
                        "disc" => {
                            if world.dimension != 2 {
                                return Err(Diagnostic::error_at(
                                    w.span,
                                    "Fix nve/sphere disc requires 2d simulation",
                                ));
                            }
                            inertia = 0.5;
                            k += 1;
                        }
                        "update" => {
                            return Err(Diagnostic::error_at(
                                w.span,
                                "fix nve/sphere update dipole is not supported (atom style sphere has no dipole)",
                            ))
                        }
                        _ => return Err(args::unknown(w, "fix nve/sphere", &["disc", "update"])),
                    }
                }
                FixKind::NveSphere { inertia }
            }
            "nve" => {
                no_more(0)?;
                FixKind::Nve
            }
            "enforce2d" => {
                no_more(0)?;
                if world.dimension != 2 {
                    return Err(Diagnostic::error_at(
                        style.span,
                        "Cannot use fix enforce2d with 3d simulation",
                    ));
                }
                FixKind::Enforce2d
            }
            "setforce" => {
                if rest.len() < 3 {
                    return Err(args::missing(cmd, "fx fy fz"));
                }
                let (x, y, z) = (
                    arg_or_var(&rest[0], "fix setforce fx")?,
                    arg_or_var(&rest[1], "fix setforce fy")?,
                    arg_or_var(&rest[2], "fix setforce fz")?,
                );
                let value = [x.0, y.0, z.0];
                let vars = [x.1, y.1, z.1];
                if let Some(w) = rest.get(3) {
                    if w.text == "region" {
                        return Err(Diagnostic::error_at(
                            w.span,
                            "fix setforce region is not supported yet",
                        ));
                    }
                    return Err(args::unknown(w, "fix setforce", &["region"]));
                }
                FixKind::SetForce {
                    value,
                    vars,
                    foriginal: [0.0; 3],
                }
            }
            "aveforce" => {
                if rest.len() < 3 {
                    return Err(args::missing(cmd, "fx fy fz"));
                }
                let (x, y, z) = (
                    arg_or_var(&rest[0], "fix aveforce fx")?,
                    arg_or_var(&rest[1], "fix aveforce fy")?,
                    arg_or_var(&rest[2], "fix aveforce fz")?,
                );
                let value = [x.0, y.0, z.0];
                let vars = [x.1, y.1, z.1];
                if let Some(w) = rest.get(3) {
                    if w.text == "region" {
                        return Err(Diagnostic::error_at(
                            w.span,
                            "fix aveforce region is not supported yet",
                        ));
                    }
                    return Err(args::unknown(w, "fix aveforce", &["region"]));
                }
                FixKind::AveForce {
                    value,
                    vars,
                    fsum: [0.0; 3],
                }
            }
            "freeze" => {
                no_more(0)?;
                FixKind::Freeze {
                    foriginal: [0.0; 3],
                }
            }
            "viscous" => {
                let g = rest.first().ok_or_else(|| args::missing(cmd, "gamma"))?;
                let gamma_one = args::float(g, "fix viscous gamma")?;
                let ntypes = world.ntypes.max(1);
                let mut gamma = vec![gamma_one; ntypes + 1];
                let mut k = 1;
                while k < rest.len() {
                    let w = &rest[k];
                    if w.text != "scale" {
                        return Err(args::unknown(w, "fix viscous", &["scale"]));
                    }
                    if k + 2 >= rest.len() {
                        return Err(args::missing(cmd, "scale type factor"));
                    }
                    let t = args::int(&rest[k + 1], "fix viscous scale type")?;
                    if t <= 0 || t as usize > ntypes {
                        return Err(Diagnostic::error_at(
                            rest[k + 1].span,
                            format!(
                                "Illegal fix viscous command: type {t} out of range 1-{ntypes}"
                            ),
                        ));
                    }
                    let s = args::float(&rest[k + 2], "fix viscous scale factor")?;
                    gamma[t as usize] = gamma_one * s;
                    k += 3;
                }
                FixKind::Viscous { gamma }
            }
            "move" => Self::parse_move(cmd, world, rest, group_bit)?,
            "gravity" => Self::parse_gravity(cmd, world, rest)?,
            "wall/gran" => {
                FixKind::WallGran(Box::new(super::wall::WallGran::parse(cmd, world, rest)?))
            }
            "balance" => {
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
            }
            "wall/gran/region" => FixKind::WallGranRegion(Box::new(
                super::wall_region::WallGranRegion::parse(cmd, world, rest)?,
            )),
            _ => unreachable_style(style)?,
        };
        Ok(Fix {
            id: id.text.clone(),
            group_bit,
            style: style.text.clone(),
            kind,
        })
    }

    fn parse_move(
        cmd: &Command,
        world: &World,
        rest: &[crate::command::Word],
        group_bit: u32,
    ) -> Result<FixKind, Diagnostic> {
        let m = rest
            .first()
            .ok_or_else(|| args::missing(cmd, "move style"))?;
        let (mut style, mut k) = match m.text.as_str() {
            "linear" => {
                if rest.len() < 4 {
                    return Err(args::missing(cmd, "Vx Vy Vz"));
                }
                let v = [
                    xyz_or_null(&rest[1], "fix move linear Vx")?,
                    xyz_or_null(&rest[2], "fix move linear Vy")?,
                    xyz_or_null(&rest[3], "fix move linear Vz")?,
                ];
                (MoveStyle::Linear { v }, 4)
            }
            "wiggle" => {
                if rest.len() < 5 {
                    return Err(args::missing(cmd, "Ax Ay Az period"));
                }
                let amp = [
                    xyz_or_null(&rest[1], "fix move wiggle Ax")?,
                    xyz_or_null(&rest[2], "fix move wiggle Ay")?,
                    xyz_or_null(&rest[3], "fix move wiggle Az")?,
                ];
                let period = args::float(&rest[4], "fix move wiggle period")?;
                if period <= 0.0 {
                    return Err(Diagnostic::error_at(
                        rest[4].span,
                        "Illegal fix move command: period must be > 0",
                    ));
                }
                (
                    MoveStyle::Wiggle {
                        amp,
                        omega: std::f64::consts::TAU / period,
                    },
                    5,
                )
            }
            "rotate" => {
                if rest.len() < 8 {
                    return Err(args::missing(cmd, "Px Py Pz Rx Ry Rz period"));
                }
                let mut v = [0.0; 6];
                for (k, x) in v.iter_mut().enumerate() {
                    *x = args::float(&rest[1 + k], "fix move rotate point/axis")?;
                }
                let period = args::float(&rest[7], "fix move rotate period")?;
                if period <= 0.0 {
                    return Err(Diagnostic::error_at(
                        rest[7].span,
                        "Illegal fix move command: period must be > 0",
                    ));
                }
                let axis = [v[3], v[4], v[5]];
                let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
                if len == 0.0 {
                    return Err(Diagnostic::error_at(
                        rest[4].span,
                        "Zero length rotation vector with fix move",
                    ));
                }
                if world.dimension == 2 && (axis[0] != 0.0 || axis[1] != 0.0) {
                    return Err(Diagnostic::error_at(
                        rest[4].span,
                        "Fix move cannot rotate around non z-axis for 2d problem",
                    ));
                }
                (
                    MoveStyle::Rotate {
                        point: [v[0], v[1], v[2]],
                        runit: [axis[0] / len, axis[1] / len, axis[2] / len],
                        omega: std::f64::consts::TAU / period,
                    },
                    8,
                )
            }
            "variable" => {
                if rest.len() < 7 {
                    return Err(args::missing(cmd, "x y z vx vy vz (v_name or NULL)"));
                }
                let mut v: [Option<VarArg>; 6] = Default::default();
                for (k, slot) in v.iter_mut().enumerate() {
                    let w = &rest[1 + k];
                    if w.text == "NULL" {
                        continue;
                    }
                    match w.text.strip_prefix("v_") {
                        Some(name) if !name.is_empty() => *slot = Some(VarArg::new(name)),
                        _ => {
                            return Err(Diagnostic::error_at(
                                w.span,
                                "Illegal fix move command: expected v_name or NULL",
                            ))
                        }
                    }
                }
                if world.dimension == 2 && (v[2].is_some() || v[5].is_some()) {
                    return Err(Diagnostic::error_at(
                        m.span,
                        "Fix move cannot define z or vz variable for 2d problem",
                    ));
                }
                let [x, y, z, vx, vy, vz] = v;
                (
                    MoveStyle::Variable(Box::new(MoveVars {
                        disp: [x, y, z],
                        vel: [vx, vy, vz],
                    })),
                    7,
                )
            }
            _ => {
                return Err(args::unknown(
                    m,
                    "fix move",
                    &["linear", "wiggle", "rotate", "variable"],
                ))
            }
        };
        let mut scale = true;
        while k < rest.len() {
            let w = &rest[k];
            if w.text != "units" {
                return Err(args::unknown(w, "fix move", &["units"]));
            }
            let u = rest
                .get(k + 1)
                .ok_or_else(|| args::missing(cmd, "box or lattice"))?;
            scale = match u.text.as_str() {
                "box" => false,
                "lattice" => true,
                _ => return Err(args::unknown(u, "fix move units", &["box", "lattice"])),
            };
            k += 2;
        }
        if world.dimension == 2 {
            let z = match &style {
                MoveStyle::Linear { v } => v[2],
                MoveStyle::Wiggle { amp, .. } => amp[2],
                MoveStyle::Rotate { .. } | MoveStyle::Variable(_) => None,
            };
            if matches!(z, Some(z) if z != 0.0) {
                let which = if matches!(style, MoveStyle::Linear { .. }) {
                    "linear"
                } else {
                    "wiggle"
                };
                return Err(Diagnostic::error_at(
                    rest.get(3).map(|w| w.span).unwrap_or(m.span),
                    format!("Fix move cannot set {which} z motion for 2d problem"),
                ));
            }
        }
        if scale {
            let s = world.lattice_spacing;
            match &mut style {
                MoveStyle::Linear { v: vals } | MoveStyle::Wiggle { amp: vals, .. } => {
                    for d in 0..3 {
                        if let Some(x) = vals[d].as_mut() {
                            *x *= s[d];
                        }
                    }
                }
                MoveStyle::Rotate { point, .. } => {
                    for d in 0..3 {
                        point[d] *= s[d];
                    }
                }
                // LAMMPS scales only linear, wiggle and rotate
                MoveStyle::Variable(_) => {}
            }
        }
        let mut x0_by_tag = HashMap::new();
        for i in 0..world.atoms.len() {
            if world.atoms.mask[i] & group_bit != 0 {
                x0_by_tag.insert(world.atoms.tag[i], unmap(world, i));
            }
        }
        Ok(FixKind::Move {
            style,
            time_origin: world.ntimestep,
            x0_by_tag,
            x0: Vec::new(),
        })
    }

    /// `fix ID g gravity magnitude chute|spherical|vector ... [disable]`; each number
    /// may be an equal-style `v_name` (then re-evaluated at every post_force).
    fn parse_gravity(
        cmd: &Command,
        world: &World,
        rest: &[crate::command::Word],
    ) -> Result<FixKind, Diagnostic> {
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
            return Ok(FixKind::Gravity {
                acc: [0.0; 3],
                egrav: 0.0,
                spec: Some(Box::new(spec)),
            });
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
            ));
        }
        Ok(FixKind::Gravity {
            acc,
            egrav: 0.0,
            spec: None,
        })
    }

    /// Evaluate the fix's `v_` arguments for the hook about to run (`initial`: the
    /// initial_integrate of fix move; otherwise post_force), as LAMMPS does inside it.
    pub fn update_vars(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        initial: bool,
    ) -> Result<(), Diagnostic> {
        match &mut self.kind {
            FixKind::SetForce { vars: v, .. } if !initial => {
                for a in v.iter_mut().flatten() {
                    a.evaluate(world, vars, "setforce", true)?;
                }
            }
            FixKind::AveForce { vars: v, .. } if !initial => {
                for a in v.iter_mut().flatten() {
                    a.evaluate(world, vars, "aveforce", false)?;
                }
            }
            FixKind::Gravity {
                acc,
                spec: Some(spec),
                ..
            } if !initial => {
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
            }
            FixKind::Move {
                style: MoveStyle::Variable(mv),
                ..
            } if initial => {
                let mv = &mut **mv;
                for a in mv.disp.iter_mut().chain(mv.vel.iter_mut()).flatten() {
                    a.evaluate(world, vars, "move", true)?;
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Whether [`Fix::update_vars`] has anything to do (a fix with `v_` arguments).
    pub fn has_vars(&self) -> bool {
        match &self.kind {
            FixKind::SetForce { vars, .. } | FixKind::AveForce { vars, .. } => {
                vars.iter().any(Option::is_some)
            }
            FixKind::Gravity { spec, .. } => spec.is_some(),
            FixKind::Move { style, .. } => matches!(style, MoveStyle::Variable(_)),
            _ => false,
        }
    }

    /// Per-run init: re-derive local-order data.
    pub fn init(&mut self, world: &World) -> Result<(), Diagnostic> {
        match &mut self.kind {
            FixKind::WallGran(w) => w.init(world),
            FixKind::WallGranRegion(w) => w.init(world)?,
            FixKind::NveSphere { .. } => {
                for i in 0..world.atoms.len() {
                    if world.atoms.mask[i] & self.group_bit != 0 && world.atoms.radius[i] == 0.0 {
                        return Err(Diagnostic::error(format!(
                            "Fix nve/sphere requires extended particles (atom {} has radius 0)",
                            world.atoms.tag[i]
                        )));
                    }
                }
            }
            FixKind::Move { x0_by_tag, x0, .. } => {
                x0.clear();
                for i in 0..world.atoms.len() {
                    // Atoms created after the fix get their current position (LAMMPS
                    // set_arrays); others outside the group never use theirs.
                    let v = x0_by_tag
                        .get(&world.atoms.tag[i])
                        .copied()
                        .unwrap_or_else(|| unmap(world, i));
                    x0.push(v);
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Atoms were appended to `atoms` (fix pour): extend local-order data with what
    /// LAMMPS's `create_attribute` gives a new atom (zero wall history, x as xoriginal).
    pub fn atoms_added(&mut self, atoms: &Atoms) {
        match &mut self.kind {
            FixKind::WallGran(w) => w.atoms_added(&atoms.tag),
            FixKind::LiggghtsWall(w) => w.atoms_added(&atoms.tag),
            FixKind::Move { x0, .. } if x0.len() <= atoms.len() => {
                let from = x0.len();
                x0.extend_from_slice(&atoms.x[from..]);
            }
            _ => {}
        }
    }

    /// Reorder local-order data after atoms were permuted (new k = old `perm[k]`).
    pub fn permute(&mut self, perm: &[usize]) {
        if let FixKind::WallGran(w) = &mut self.kind {
            w.permute(perm);
        }
        if let FixKind::LiggghtsWall(w) = &mut self.kind {
            w.permute(perm);
        }
        if let FixKind::WallGranRegion(w) = &mut self.kind {
            w.permute(perm);
        }
        if let FixKind::Move { x0, .. } = &mut self.kind {
            let old = std::mem::take(x0);
            x0.extend(
                perm.iter()
                    .map(|&i| old.get(i).copied().unwrap_or([0.0; 3])),
            );
        }
    }

    pub fn initial_integrate(
        &mut self,
        atoms: &mut Atoms,
        ntimestep: i64,
        dt: f64,
        ftm2v: f64,
        domain: Option<&crate::engine::system::Domain>,
    ) {
        let dtv = dt;
        let dtf = 0.5 * dt * ftm2v;
        let bit = self.group_bit;
        let n = atoms.len();
        match &mut self.kind {
            FixKind::NveSphere { inertia } => {
                let dtfrotate = dtf / *inertia;
                // Zipped iterators (no bounds checks), atoms in parallel: each atom's
                // update is independent, so every thread count gives the same bits.
                let a = &mut *atoms;
                let per_atom = |(((((x, v), w), (f, t)), (&m, &r)), &mask): NveSphereItem<'_>| {
                    if mask & bit == 0 {
                        return;
                    }
                    let dtfm = dtf / m;
                    for d in 0..3 {
                        v[d] += dtfm * f[d];
                    }
                    for d in 0..3 {
                        x[d] += dtv * v[d];
                    }
                    let dtirotate = dtfrotate / (r * r * m);
                    for d in 0..3 {
                        w[d] += dtirotate * t[d];
                    }
                };
                if in_pool() {
                    a.x.par_iter_mut()
                        .zip(a.v.par_iter_mut())
                        .zip(a.omega.par_iter_mut())
                        .zip(a.f.par_iter().zip(a.torque.par_iter()))
                        .zip(a.rmass.par_iter().zip(a.radius.par_iter()))
                        .zip(a.mask.par_iter())
                        .with_min_len(PAR_MIN_ATOMS)
                        .for_each(per_atom);
                } else {
                    a.x.iter_mut()
                        .zip(a.v.iter_mut())
                        .zip(a.omega.iter_mut())
                        .zip(a.f.iter().zip(a.torque.iter()))
                        .zip(a.rmass.iter().zip(a.radius.iter()))
                        .zip(a.mask.iter())
                        .for_each(per_atom);
                }
            }
            FixKind::Nve => {
                for i in 0..n {
                    if atoms.mask[i] & bit == 0 {
                        continue;
                    }
                    let dtfm = dtf / atoms.rmass[i];
                    for d in 0..3 {
                        atoms.v[i][d] += dtfm * atoms.f[i][d];
                    }
                    for d in 0..3 {
                        atoms.x[i][d] += dtv * atoms.v[i][d];
                    }
                }
            }
            FixKind::Move {
                style,
                time_origin,
                x0,
                ..
            } => {
                let delta = (ntimestep - *time_origin) as f64 * dt;
                if let MoveStyle::Rotate {
                    point,
                    runit,
                    omega,
                } = style
                {
                    let arg = *omega * delta;
                    let cosine = arg.cos();
                    let sine = arg.sin();
                    let (p, r, om) = (*point, *runit, *omega);
                    for i in 0..n {
                        if atoms.mask[i] & bit == 0 {
                            continue;
                        }
                        let xold = atoms.x[i];
                        let x0i = x0.get(i).copied().unwrap_or(xold);
                        let d = [x0i[0] - p[0], x0i[1] - p[1], x0i[2] - p[2]];
                        let ddotr = d[0] * r[0] + d[1] * r[1] + d[2] * r[2];
                        let c = [ddotr * r[0], ddotr * r[1], ddotr * r[2]];
                        let a = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
                        let b = [
                            r[1] * a[2] - r[2] * a[1],
                            r[2] * a[0] - r[0] * a[2],
                            r[0] * a[1] - r[1] * a[0],
                        ];
                        let disp = [
                            a[0] * cosine + b[0] * sine,
                            a[1] * cosine + b[1] * sine,
                            a[2] * cosine + b[2] * sine,
                        ];
                        for k in 0..3 {
                            atoms.x[i][k] = p[k] + c[k] + disp[k];
                        }
                        atoms.v[i] = [
                            om * (r[1] * disp[2] - r[2] * disp[1]),
                            om * (r[2] * disp[0] - r[0] * disp[2]),
                            om * (r[0] * disp[1] - r[1] * disp[0]),
                        ];
                        // Spheres also spin with the rotation.
                        if atoms.radius[i] > 0.0 {
                            atoms.omega[i] = [om * r[0], om * r[1], om * r[2]];
                        }
                        if let Some(dom) = domain {
                            remap_near(&mut atoms.x[i], &xold, dom);
                        }
                    }
                    return;
                }
                if let MoveStyle::Variable(mv) = style {
                    let (disp, vel) = (&mv.disp, &mv.vel);
                    for i in 0..n {
                        if atoms.mask[i] & bit == 0 {
                            continue;
                        }
                        let xold = atoms.x[i];
                        let x0i = x0.get(i).copied().unwrap_or(xold);
                        for d in 0..3 {
                            match (&disp[d], &vel[d]) {
                                (Some(dx), Some(vx)) => {
                                    atoms.v[i][d] = vx.get(i);
                                    atoms.x[i][d] = x0i[d] + dx.get(i);
                                }
                                // the velocity is left as it is
                                (Some(dx), None) => atoms.x[i][d] = x0i[d] + dx.get(i),
                                (None, Some(vx)) => {
                                    atoms.v[i][d] = vx.get(i);
                                    atoms.x[i][d] += dtv * atoms.v[i][d];
                                }
                                (None, None) => {
                                    let dtfm = dtf / atoms.rmass[i];
                                    atoms.v[i][d] += dtfm * atoms.f[i][d];
                                    atoms.x[i][d] += dtv * atoms.v[i][d];
                                }
                            }
                        }
                        if let Some(dom) = domain {
                            remap_near(&mut atoms.x[i], &xold, dom);
                        }
                    }
                    return;
                }
                let (vals, wiggle) = match style {
                    MoveStyle::Linear { v } => (*v, None),
                    MoveStyle::Wiggle { amp, omega } => {
                        let arg = *omega * delta;
                        (*amp, Some((*omega, arg.sin(), arg.cos())))
                    }
                    MoveStyle::Rotate { .. } | MoveStyle::Variable(_) => return,
                };
                for i in 0..n {
                    if atoms.mask[i] & bit == 0 {
                        continue;
                    }
                    let xold = atoms.x[i];
                    let x0i = x0.get(i).copied().unwrap_or(xold);
                    for d in 0..3 {
                        match (vals[d], wiggle) {
                            (Some(vd), None) => {
                                atoms.v[i][d] = vd;
                                atoms.x[i][d] = x0i[d] + vd * delta;
                            }
                            (Some(ad), Some((om, sine, cosine))) => {
                                atoms.v[i][d] = ad * om * cosine;
                                atoms.x[i][d] = x0i[d] + ad * sine;
                            }
                            (None, _) => {
                                let dtfm = dtf / atoms.rmass[i];
                                atoms.v[i][d] += dtfm * atoms.f[i][d];
                                atoms.x[i][d] += dtv * atoms.v[i][d];
                            }
                        }
                    }
                    if let Some(dom) = domain {
                        remap_near(&mut atoms.x[i], &xold, dom);
                    }
                }
            }
            _ => {}
        }
    }

    /// post_force (also run by the setup of each run, `setup` = true: no history
    /// increments).
    pub fn post_force(
        &mut self,
        atoms: &mut Atoms,
        ntimestep: i64,
        setup: bool,
    ) -> Result<(), Diagnostic> {
        let bit = self.group_bit;
        let n = atoms.len();
        match &mut self.kind {
            FixKind::WallGran(w) => w.post_force(atoms, bit, ntimestep, setup),
            FixKind::WallGranRegion(w) => w.post_force(atoms, bit, ntimestep, setup)?,
            FixKind::LiggghtsWall(w) => w.post_force(atoms, bit, setup),
            FixKind::Enforce2d => {
                let a = &mut *atoms;
                let per_atom = |((((v, f), w), t), &mask): Enforce2dItem<'_>| {
                    if mask & bit != 0 {
                        v[2] = 0.0;
                        f[2] = 0.0;
                        w[0] = 0.0;
                        w[1] = 0.0;
                        t[0] = 0.0;
                        t[1] = 0.0;
                    }
                };
                if in_pool() {
                    a.v.par_iter_mut()
                        .zip(a.f.par_iter_mut())
                        .zip(a.omega.par_iter_mut())
                        .zip(a.torque.par_iter_mut())
                        .zip(a.mask.par_iter())
                        .with_min_len(PAR_MIN_ATOMS)
                        .for_each(per_atom);
                } else {
                    a.v.iter_mut()
                        .zip(a.f.iter_mut())
                        .zip(a.omega.iter_mut())
                        .zip(a.torque.iter_mut())
                        .zip(a.mask.iter())
                        .for_each(per_atom);
                }
            }
            FixKind::SetForce {
                value,
                vars,
                foriginal,
            } => {
                *foriginal = [0.0; 3];
                for i in 0..n {
                    if atoms.mask[i] & bit != 0 {
                        for d in 0..3 {
                            foriginal[d] += atoms.f[i][d];
                        }
                        for d in 0..3 {
                            if let Some(var) = &vars[d] {
                                atoms.f[i][d] = var.get(i);
                            } else if let Some(v) = value[d] {
                                atoms.f[i][d] = v;
                            }
                        }
                    }
                }
            }
            FixKind::Freeze { foriginal } => {
                *foriginal = [0.0; 3];
                for i in 0..n {
                    if atoms.mask[i] & bit != 0 {
                        for d in 0..3 {
                            foriginal[d] += atoms.f[i][d];
                        }
                        atoms.f[i] = [0.0; 3];
                        atoms.torque[i] = [0.0; 3];
                    }
                }
            }
            FixKind::AveForce { value, vars, fsum } => {
                for d in 0..3 {
                    if let Some(var) = &vars[d] {
                        value[d] = Some(var.value);
                    }
                }
                let mut sum = [0.0f64; 4];
                for i in 0..n {
                    if atoms.mask[i] & bit != 0 {
                        for d in 0..3 {
                            sum[d] += atoms.f[i][d];
                        }
                        sum[3] += 1.0;
                    }
                }
                *fsum = [sum[0], sum[1], sum[2]];
                let ncount = sum[3] as i64;
                if ncount == 0 {
                    return Ok(());
                }
                let mut fave = [0.0; 3];
                for d in 0..3 {
                    fave[d] = sum[d] / ncount as f64 + value[d].unwrap_or(0.0);
                }
                for i in 0..n {
                    if atoms.mask[i] & bit != 0 {
                        for d in 0..3 {
                            if value[d].is_some() {
                                atoms.f[i][d] = fave[d];
                            }
                        }
                    }
                }
            }
            FixKind::Gravity { acc, egrav, .. } => {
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
            FixKind::Viscous { gamma } => {
                for i in 0..n {
                    if atoms.mask[i] & bit != 0 {
                        let drag = gamma.get(atoms.type_[i]).copied().unwrap_or(0.0);
                        for d in 0..3 {
                            atoms.f[i][d] -= drag * atoms.v[i][d];
                        }
                    }
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Whether this fix has a setup() that re-runs post_force.
    pub fn post_force_in_setup(&self) -> bool {
        matches!(
            self.kind,
            FixKind::Enforce2d
                | FixKind::SetForce { .. }
                | FixKind::Freeze { .. }
                | FixKind::Viscous { .. }
                | FixKind::Gravity { .. }
                | FixKind::AveForce { .. }
                | FixKind::WallGran(_)
                | FixKind::WallGranRegion(_)
                | FixKind::LiggghtsWall(_)
        )
    }

    pub fn final_integrate(&mut self, atoms: &mut Atoms, dt: f64, ftm2v: f64) {
        let dtf = 0.5 * dt * ftm2v;
        let bit = self.group_bit;
        let n = atoms.len();
        match &self.kind {
            FixKind::NveSphere { inertia } => {
                let dtfrotate = dtf / *inertia;
                let a = &mut *atoms;
                let per_atom = |((((v, w), (f, t)), (&m, &r)), &mask): NveSphereFinalItem<'_>| {
                    if mask & bit == 0 {
                        return;
                    }
                    let dtfm = dtf / m;
                    for d in 0..3 {
                        v[d] += dtfm * f[d];
                    }
                    let dtirotate = dtfrotate / (r * r * m);
                    for d in 0..3 {
                        w[d] += dtirotate * t[d];
                    }
                };
                if in_pool() {
                    a.v.par_iter_mut()
                        .zip(a.omega.par_iter_mut())
                        .zip(a.f.par_iter().zip(a.torque.par_iter()))
                        .zip(a.rmass.par_iter().zip(a.radius.par_iter()))
                        .zip(a.mask.par_iter())
                        .with_min_len(PAR_MIN_ATOMS)
                        .for_each(per_atom);
                } else {
                    a.v.iter_mut()
                        .zip(a.omega.iter_mut())
                        .zip(a.f.iter().zip(a.torque.iter()))
                        .zip(a.rmass.iter().zip(a.radius.iter()))
                        .zip(a.mask.iter())
                        .for_each(per_atom);
                }
            }
            FixKind::Nve => {
                for i in 0..n {
                    if atoms.mask[i] & bit == 0 {
                        continue;
                    }
                    let dtfm = dtf / atoms.rmass[i];
                    for d in 0..3 {
                        atoms.v[i][d] += dtfm * atoms.f[i][d];
                    }
                }
            }
            FixKind::Move { style, .. } => {
                let vals = match style {
                    MoveStyle::Linear { v } => *v,
                    MoveStyle::Wiggle { amp, .. } => *amp,
                    // Every component is prescribed.
                    MoveStyle::Rotate { .. } => return,
                    // a component with either variable is not integrated
                    MoveStyle::Variable(mv) => {
                        let (disp, vel) = (&mv.disp, &mv.vel);
                        let set = |d: usize| (disp[d].is_some() || vel[d].is_some()).then_some(0.0);
                        [set(0), set(1), set(2)]
                    }
                };
                for i in 0..n {
                    if atoms.mask[i] & bit == 0 {
                        continue;
                    }
                    for d in 0..3 {
                        if vals[d].is_none() {
                            let dtfm = dtf / atoms.rmass[i];
                            atoms.v[i][d] += dtfm * atoms.f[i][d];
                        }
                    }
                }
            }
            _ => {}
        }
    }

    /// Global scalar of the fix (`f_ID`), where LAMMPS defines one.
    pub fn scalar(&self) -> Option<f64> {
        match &self.kind {
            FixKind::Gravity { egrav, .. } => Some(*egrav),
            FixKind::Balance { .. } => Some(0.0),
            _ => None,
        }
    }

    /// Global vector of the fix (`f_ID[i]`, 1-based), where LAMMPS defines one.
    pub fn vector(&self, i: usize) -> Option<f64> {
        match &self.kind {
            FixKind::SetForce { foriginal, .. }
            | FixKind::Freeze { foriginal }
            | FixKind::AveForce {
                fsum: foriginal, ..
            } => foriginal.get(i.checked_sub(1)?).copied(),
            _ => None,
        }
    }
}

fn unreachable_style(style: &crate::command::Word) -> Result<FixKind, Diagnostic> {
    Err(args::unknown(style, "fix (physics)", STYLES))
}

/// LAMMPS `Domain::remap_near`: move `xnew` to the periodic image closest to `xold`.
fn remap_near(xnew: &mut [f64; 3], xold: &[f64; 3], dom: &crate::engine::system::Domain) {
    for d in 0..3 {
        if !dom.periodic(d) {
            continue;
        }
        let period = dom.len(d);
        let half = 0.5 * period;
        if xnew[d] - xold[d] > period {
            let n = ((xnew[d] - xold[d]) / period) as i64;
            xnew[d] -= n as f64 * period;
        }
        while xnew[d] - xold[d] > half {
            xnew[d] -= period;
        }
        if xold[d] - xnew[d] > period {
            let n = ((xold[d] - xnew[d]) / period) as i64;
            xnew[d] += n as f64 * period;
        }
        while xold[d] - xnew[d] > half {
            xnew[d] += period;
        }
    }
}

impl Fix {
    /// The equal-style variables this fix needs each step (dynamic regions).
    pub fn step_variables(&self) -> Vec<String> {
        match &self.kind {
            FixKind::WallGranRegion(w) => w.variables(),
            _ => Vec::new(),
        }
    }

    /// New atom IDs in the current local order (delete_atoms compress).
    pub fn retag(&mut self, tags: &[i64]) {
        match &mut self.kind {
            FixKind::WallGran(w) => w.retag(tags),
            FixKind::WallGranRegion(w) => w.retag(tags),
            _ => {}
        }
    }

    /// Values of [`Fix::step_variables`] for the step about to be computed.
    pub fn set_step_variables(&mut self, values: &[(String, f64)]) {
        if let FixKind::WallGranRegion(w) = &mut self.kind {
            w.set_values(values);
        }
    }
}
