//! `fix move`: prescribed motion (linear, wiggle, rotate, variable) of the group from its
//! positions at creation (`xoriginal`); NULL components are integrated.

use std::collections::HashMap;

use super::{
    args, fix_style_any, xyz_or_null, Args, FixStyle, FixVars, StepInfo, StepRole, VarArg,
};
use crate::diag::Diagnostic;
use crate::engine::physics::restart::FixState;
use crate::engine::state::system::{Atoms, Domain};
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

/// Support rows of the styles this file implements (LAYOUT rule 4).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "move",
    Fix,
    Full,
    "linear, wiggle, rotate, variable (equal- or atom-style v_, NULL)",
)];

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
    pub(super) disp: [Option<VarArg>; 3],
    pub(super) vel: [Option<VarArg>; 3],
}

/// `fix move` itself: the style, the step it was defined at, and the creation positions.
#[derive(Clone, Debug)]
pub(super) struct Move {
    style: MoveStyle,
    time_origin: i64,
    /// Unwrapped position at creation, by atom tag (LAMMPS `xoriginal`).
    x0_by_tag: HashMap<i64, [f64; 3]>,
    /// The same in the current local order (rebuilt at run setup, permuted on sort).
    x0: Vec<[f64; 3]>,
}

impl FixStyle for Move {
    fn init(&mut self, world: &World, _group_bit: u32) -> Result<(), Diagnostic> {
        init(&self.x0_by_tag, &mut self.x0, world);
        Ok(())
    }

    fn initial_integrate(&mut self, atoms: &mut Atoms, bit: u32, step: &StepInfo) {
        initial_integrate(
            &self.style,
            self.time_origin,
            &self.x0,
            atoms,
            step.ntimestep,
            (step.dt, step.dt, step.dtf()),
            bit,
            step.domain,
        )
    }

    fn final_integrate(&mut self, atoms: &mut Atoms, bit: u32, dtf: f64) {
        let n = atoms.len();
        final_integrate(&self.style, atoms, bit, n, dtf)
    }

    fn atoms_added(&mut self, atoms: &Atoms) {
        if self.x0.len() <= atoms.len() {
            let from = self.x0.len();
            self.x0.extend_from_slice(&atoms.x[from..]);
        }
    }

    fn permute(&mut self, perm: &[usize]) {
        let old = std::mem::take(&mut self.x0);
        self.x0.extend(
            perm.iter()
                .map(|&i| old.get(i).copied().unwrap_or([0.0; 3])),
        );
    }

    fn has_vars(&self) -> bool {
        matches!(self.style, MoveStyle::Variable(_))
    }

    fn check_vars(&self, world: &World, vars: &dyn FixVars) -> Result<(), Diagnostic> {
        if let MoveStyle::Variable(mv) = &self.style {
            for a in mv.disp.iter().chain(mv.vel.iter()).flatten() {
                a.check(world, vars, "move", true)?;
            }
        }
        Ok(())
    }

    fn update_vars(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        initial: bool,
    ) -> Result<(), Diagnostic> {
        match &mut self.style {
            MoveStyle::Variable(mv) if initial => update_vars(mv, world, vars),
            _ => Ok(()),
        }
    }

    fn save_restart(&self, s: &mut FixState) {
        s.time_origin = Some(self.time_origin);
        s.x0_by_tag = self.x0_by_tag.iter().map(|(t, x)| (*t, *x)).collect();
        s.x0_by_tag.sort_by_key(|e| e.0);
    }

    fn load_restart(&mut self, s: &FixState) {
        if let Some(t) = s.time_origin {
            self.time_origin = t;
        }
        self.x0_by_tag = s.x0_by_tag.iter().copied().collect();
    }

    fn step_role(&self) -> StepRole {
        StepRole::Integrator
    }

    fix_style_any!();
}

pub(super) fn parse(a: &Args) -> Result<Box<dyn FixStyle>, Diagnostic> {
    let (cmd, world, rest, group_bit) = (a.cmd, a.world, a.rest, a.group_bit);
    let m = rest
        .first()
        .ok_or_else(|| args::missing(cmd, "move style"))?;
    let (mut style, mut k) = parse_style(cmd, world, rest, m)?;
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
    Ok(Box::new(Move {
        style,
        time_origin: world.ntimestep,
        x0_by_tag,
        x0: Vec::new(),
    }))
}

/// The motion style and its arguments; returns it and the index of the next keyword.
fn parse_style(
    cmd: &Command,
    world: &World,
    rest: &[Word],
    m: &Word,
) -> Result<(MoveStyle, usize), Diagnostic> {
    Ok(match m.text.as_str() {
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
    })
}

/// Per-run init: the creation positions in the current local order.
fn init(x0_by_tag: &HashMap<i64, [f64; 3]>, x0: &mut Vec<[f64; 3]>, world: &World) {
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

/// Evaluate the `variable` style's arguments (before each initial_integrate).
fn update_vars(
    mv: &mut MoveVars,
    world: &mut World,
    vars: &mut dyn FixVars,
) -> Result<(), Diagnostic> {
    for a in mv.disp.iter_mut().chain(mv.vel.iter_mut()).flatten() {
        a.evaluate(world, vars, "move", true)?;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn initial_integrate(
    style: &MoveStyle,
    time_origin: i64,
    x0: &[[f64; 3]],
    atoms: &mut Atoms,
    ntimestep: i64,
    (dt, dtv, dtf): (f64, f64, f64),
    bit: u32,
    domain: Option<&Domain>,
) {
    let n = atoms.len();
    let delta = (ntimestep - time_origin) as f64 * dt;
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

fn final_integrate(style: &MoveStyle, atoms: &mut Atoms, bit: u32, n: usize, dtf: f64) {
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

/// LAMMPS `Domain::remap_near`: move `xnew` to the periodic image closest to `xold`.
fn remap_near(xnew: &mut [f64; 3], xold: &[f64; 3], dom: &Domain) {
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
