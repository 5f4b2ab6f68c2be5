//! `fix wall/gran` with LAMMPS 29 Sep 2021 semantics, bugs included (reference §8.1):
//! * material walls use E/(2(1−ν))·1.333333333333333 (not 1−ν², and a truncated 4/3);
//! * Mindlin NULL wall stiffness is (E/4)(2−ν)(1+ν) (no factor 8, multiplied);
//! * the Tsuji conversion is re-applied to the already converted value at every init;
//! * contact is r ≤ R (inclusive), R_eff = R (planes), m_eff = m_i, torque arm = R;
//! * JKR reaches R + δ_pulloff with a0 = cbrt(9πγR/(4E)) (R, not R²: reference §8.1 misses it);
//! * DMT's friction limit reads an unset surface energy, which is rsq in Debian's binary;
//! * `xplane lo hi` acts on the nearer plane only and both share one history;
//! * wiggle is lo + A − A·cos(ωΔt) with v = Aω·sin(ωΔt), time from fix creation.
//!
//! With `-wall-law corrected` (`WallLaw::Corrected`) the `granular` wall is instead a
//! particle of the same material with infinite radius and mass under pair granular's law:
//! E* = E/(2(1−ν²)) and k_n = (4/3)E*, Mindlin NULL k_t = 8G* = 8·E/(4(2−ν)(1+ν)) (both
//! with pair granular's own mixing functions, so a wall and a frozen huge sphere agree), the
//! Tsuji conversion applied once (pair granular's evaluation), the torque arm R − δ/2, and
//! JKR's pull-off reach R − δ_pulloff with a0 = cbrt(9πγR²/(4E)) (2021: R + δ_pulloff with
//! R in place of R², so a wall contact outlives its end and can turn NaN), and DMT's friction
//! limit |F_ne| (pair granular 2021 reads its unset pull-off term as 0).
//! The classic styles (hooke, hooke/history, hertz/history) have no such bugs and are the
//! same under both laws; the geometry rules above (r ≤ R, nearer plane) are kept.

mod model;

pub(super) use self::model::Model;
use crate::diag::Diagnostic;
use crate::engine::physics::contact::law::{Normal, PI};
use crate::engine::setup::args;
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;
use crate::script::command::{Command, Word};

/// The registry row of `fix wall/gran` (moved from `registry::ENTRIES`).
pub(crate) const REGISTRY: &[crate::registry::Entry] = &[crate::registry::e(
    "wall/gran",
    crate::registry::Kind::Fix,
    crate::registry::Support::Partial,
    "granular (2021 wall bugs reproduced) and classic; planes, zcylinder, wiggle, shear; contacts refused; LIGGGHTS syntax: primitive planes and cylinders, and static mesh walls (mesh n_meshes N meshes ID...: faces, edges, corners, history per triangle)",
)];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Geometry {
    /// axis 0/1/2, lo, hi (±1e20 for NULL).
    Plane(usize, f64, f64),
    ZCylinder(f64),
}

#[derive(Clone, Debug)]
pub struct WallGran {
    model: Model,
    geometry: Geometry,
    /// (axis, amplitude, ω)
    wiggle: Option<(usize, f64, f64)>,
    /// (axis, velocity)
    shear: Option<(usize, f64)>,
    time_origin: i64,
    dt: f64,
    size_history: usize,
    use_history: bool,
    /// Per-atom history in local order, and the tags it belongs to.
    history: Vec<f64>,
    history_tags: Vec<i64>,
    /// 2025 §2.5: contact needs rsq < R² (2021: rsq ≤ R²).
    touch_strict: bool,
}

const BIG: f64 = 1.0e20;

impl WallGran {
    pub fn parse(cmd: &Command, world: &World, rest: &[Word]) -> Result<WallGran, Diagnostic> {
        let (model, mut k) = Model::parse(cmd, world, rest)?;
        let num = |k: usize, what: &str| -> Result<f64, Diagnostic> {
            let w = rest.get(k).ok_or_else(|| args::missing(cmd, what))?;
            args::float(w, what)
        };
        let wsw = rest
            .get(k)
            .ok_or_else(|| args::missing(cmd, "wall style (xplane, yplane, zplane, zcylinder)"))?;
        let bound = |k: usize, what: &str, null: f64| -> Result<f64, Diagnostic> {
            match rest.get(k) {
                Some(w) if w.text == "NULL" => Ok(null),
                _ => num(k, what),
            }
        };
        let geometry = match wsw.text.as_str() {
            "xplane" | "yplane" | "zplane" => {
                let axis = (wsw.text.as_bytes()[0] - b'x') as usize;
                let lo = bound(k + 1, "lo", -BIG)?;
                let hi = bound(k + 2, "hi", BIG)?;
                k += 3;
                Geometry::Plane(axis, lo, hi)
            }
            "zcylinder" => {
                let r = num(k + 1, "cylinder radius")?;
                k += 2;
                Geometry::ZCylinder(r)
            }
            "region" => {
                return Err(Diagnostic::error_at(
                    wsw.span,
                    "fix wall/gran region is not supported yet",
                ))
            }
            _ => {
                return Err(args::unknown(
                    wsw,
                    "fix wall/gran",
                    &["xplane", "yplane", "zplane", "zcylinder", "region"],
                ))
            }
        };
        let axis_of = |w: Option<&Word>| -> Result<usize, Diagnostic> {
            let w = w.ok_or_else(|| args::missing(cmd, "x, y or z"))?;
            match w.text.as_str() {
                "x" => Ok(0),
                "y" => Ok(1),
                "z" => Ok(2),
                _ => Err(args::unknown(w, "fix wall/gran", &["x", "y", "z"])),
            }
        };
        let mut wiggle = None;
        let mut shear = None;
        while k < rest.len() {
            let w = &rest[k];
            match w.text.as_str() {
                "wiggle" => {
                    let axis = axis_of(rest.get(k + 1))?;
                    let amp = num(k + 2, "wiggle amplitude")?;
                    let period = num(k + 3, "wiggle period")?;
                    wiggle = Some((axis, amp, 2.0 * PI / period));
                    k += 4;
                }
                "shear" => {
                    let axis = axis_of(rest.get(k + 1))?;
                    let v = num(k + 2, "shear velocity")?;
                    shear = Some((axis, v));
                    k += 3;
                }
                "contacts" => {
                    return Err(Diagnostic::error_at(
                        w.span,
                        "fix wall/gran contacts (per-atom output) is not supported yet",
                    ))
                }
                _ => {
                    return Err(args::unknown(
                        w,
                        "fix wall/gran",
                        &["wiggle", "shear", "contacts"],
                    ))
                }
            }
        }
        let dom = world.domain.as_ref().ok_or_else(|| {
            Diagnostic::error_at(
                cmd.name.span,
                "Fix command before simulation box is defined",
            )
        })?;
        let periodic_bad = match geometry {
            Geometry::Plane(a, _, _) => dom.periodic(a),
            Geometry::ZCylinder(_) => dom.periodic(0) || dom.periodic(1),
        };
        if periodic_bad {
            return Err(Diagnostic::error_at(
                wsw.span,
                "Cannot use wall in periodic dimension",
            ));
        }
        if wiggle.is_some() && shear.is_some() {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Cannot wiggle and shear fix wall/gran",
            ));
        }
        if let (Some((a, _, _)), Geometry::ZCylinder(_)) = (wiggle, geometry) {
            if a != 2 {
                return Err(Diagnostic::error_at(
                    cmd.name.span,
                    "Invalid wiggle direction for fix wall/gran",
                ));
            }
        }
        if let (Some((a, _)), Geometry::Plane(p, _, _)) = (shear, geometry) {
            if a == p {
                return Err(Diagnostic::error_at(
                    cmd.name.span,
                    "Invalid shear direction for fix wall/gran",
                ));
            }
        }
        let (size_history, use_history) = model.history_layout();
        Ok(WallGran {
            model,
            geometry,
            wiggle,
            shear,
            time_origin: world.ntimestep,
            dt: world.dt,
            size_history,
            use_history,
            history: vec![0.0; size_history * world.atoms.len()],
            history_tags: world.atoms.tag.clone(),
            touch_strict: world.lammps.semantics().wall_touch_strict,
        })
    }

    /// `FixWallGran::init`: dt, and the 2021 Tsuji conversion applied again.
    pub fn init(&mut self, world: &World) {
        self.dt = world.dt;
        self.model.init();
        // Carry per-atom history across changes of the atom set by tag.
        if self.history_tags != world.atoms.tag {
            let n = self.size_history;
            let mut by_tag = std::collections::HashMap::new();
            for (k, t) in self.history_tags.iter().enumerate() {
                if let Some(h) = self.history.get(k * n..k * n + n) {
                    by_tag.insert(*t, h.to_vec());
                }
            }
            self.history.clear();
            for t in &world.atoms.tag {
                match by_tag.get(t) {
                    Some(h) => self.history.extend_from_slice(h),
                    None => self.history.extend(std::iter::repeat_n(0.0, n)),
                }
            }
            self.history_tags = world.atoms.tag.clone();
        }
    }

    /// Atoms appended after the known ones start with zero history.
    pub fn atoms_added(&mut self, tags: &[i64]) {
        let from = self.history_tags.len().min(tags.len());
        self.history_tags.extend_from_slice(&tags[from..]);
        self.history
            .resize(self.history_tags.len() * self.size_history, 0.0);
    }

    /// (time origin, per-atom history, its tags) for a restart file (restart.rs).
    pub(crate) fn restart_state(&self) -> (i64, &[f64], &[i64]) {
        (self.time_origin, &self.history, &self.history_tags)
    }

    /// Restore [`WallGran::restart_state`]; `init` remaps the history by tags.
    pub(crate) fn set_restart_state(&mut self, origin: Option<i64>, h: &[f64], tags: &[i64]) {
        if let Some(t) = origin {
            self.time_origin = t;
        }
        self.history = h.to_vec();
        self.history_tags = tags.to_vec();
    }

    /// New atom IDs in the current local order: the history stays with the atoms.
    pub fn retag(&mut self, tags: &[i64]) {
        if self.history_tags.len() == tags.len() {
            self.history_tags = tags.to_vec();
        }
    }

    pub fn permute(&mut self, perm: &[usize]) {
        let n = self.size_history;
        let old = std::mem::take(&mut self.history);
        let old_tags = std::mem::take(&mut self.history_tags);
        for &i in perm {
            match old.get(i * n..i * n + n) {
                Some(h) => self.history.extend_from_slice(h),
                None => self.history.extend(std::iter::repeat_n(0.0, n)),
            }
            self.history_tags
                .push(old_tags.get(i).copied().unwrap_or(0));
        }
    }

    /// post_force (and setup): wall forces on the group's atoms.
    pub fn post_force(&mut self, atoms: &mut Atoms, group_bit: u32, ntimestep: i64, setup: bool) {
        let history_update = !setup;
        let n = atoms.len();
        let nh = self.size_history;
        if self.history.len() != n * nh {
            self.history.resize(n * nh, 0.0);
            self.history_tags = atoms.tag.clone();
        }
        let (mut wlo, mut whi, cylradius, wallaxis) = match self.geometry {
            Geometry::Plane(a, lo, hi) => (lo, hi, 0.0, Some(a)),
            Geometry::ZCylinder(r) => (0.0, 0.0, r, None),
        };
        let mut vwall0 = [0.0f64; 3];
        if let Some((axis, amplitude, omega)) = self.wiggle {
            let arg = omega * (ntimestep - self.time_origin) as f64 * self.dt;
            if wallaxis == Some(axis) {
                wlo = wlo + amplitude - amplitude * arg.cos();
                whi = whi + amplitude - amplitude * arg.cos();
            }
            vwall0[axis] = amplitude * omega * arg.sin();
        } else if let Some((axis, v)) = self.shear {
            vwall0[axis] = v;
        }
        let mut rwall = 0.0;
        for i in 0..n {
            if atoms.mask[i] & group_bit == 0 {
                continue;
            }
            let x = atoms.x[i];
            let radius = atoms.radius[i];
            let (mut dx, mut dy, mut dz) = (0.0, 0.0, 0.0);
            let mut vwall = vwall0;
            match self.geometry {
                Geometry::Plane(a, _, _) => {
                    let del1 = x[a] - wlo;
                    let del2 = whi - x[a];
                    let d = if del1 < del2 { del1 } else { -del2 };
                    match a {
                        0 => dx = d,
                        1 => dy = d,
                        _ => dz = d,
                    }
                }
                Geometry::ZCylinder(_) => {
                    let delxy = (x[0] * x[0] + x[1] * x[1]).sqrt();
                    let delr = cylradius - delxy;
                    if delr > radius {
                        dz = cylradius;
                        rwall = 0.0;
                    } else {
                        dx = -delr / delxy * x[0];
                        dy = -delr / delxy * x[1];
                        rwall = if delxy < cylradius {
                            -2.0 * cylradius
                        } else {
                            2.0 * cylradius
                        };
                        if let Some((axis, vshear)) = self.shear {
                            if axis != 2 {
                                // LAMMPS accumulates into the shared wall velocity.
                                vwall0[0] += vshear * x[1] / delxy;
                                vwall0[1] += -vshear * x[0] / delxy;
                                vwall0[2] = 0.0;
                                vwall = vwall0;
                            }
                        }
                    }
                }
            }
            let rsq = dx * dx + dy * dy + dz * dz;
            let h = &mut self.history[i * nh..i * nh + nh];
            let rad = self.model.reach(radius, rwall);
            if rsq > rad * rad || (self.touch_strict && rsq == rad * rad) {
                if self.use_history {
                    h.fill(0.0);
                }
                continue;
            }
            if let Model::Granular(g) = &self.model {
                if g.c.normal == Normal::Jkr
                    && h.first().copied() == Some(0.0)
                    && (rsq > radius * radius || (self.touch_strict && rsq == radius * radius))
                {
                    h.fill(0.0);
                    continue;
                }
            }
            let meff = atoms.rmass[i];
            let d = [dx, dy, dz];
            let (v, omega) = (atoms.v[i], atoms.omega[i]);
            let (f, t) = self.model.force(
                rsq,
                d,
                vwall,
                rwall,
                v,
                omega,
                radius,
                meff,
                h,
                history_update,
                self.dt,
            );
            for c in 0..3 {
                atoms.f[i][c] += f[c];
            }
            // Torque contributions are applied in LAMMPS's order inside the model
            // functions; `t` holds the sequence of additions.
            for add in t.iter().flatten() {
                for c in 0..3 {
                    atoms.torque[i][c] += add[c];
                }
            }
        }
    }
}

/// `fix ID group wall/gran ...` (the fix table's parser).
pub(super) fn parse(a: &super::Args) -> Result<Box<dyn super::FixStyle>, Diagnostic> {
    Ok(Box::new(WallGran::parse(a.cmd, a.world, a.rest)?))
}

impl super::FixStyle for WallGran {
    fn init(&mut self, world: &World, _group_bit: u32) -> Result<(), Diagnostic> {
        WallGran::init(self, world);
        Ok(())
    }

    fn post_force(&mut self, atoms: &mut Atoms, at: &super::ForceStep) -> Result<(), Diagnostic> {
        WallGran::post_force(self, atoms, at.group_bit, at.ntimestep, at.setup);
        Ok(())
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fn atoms_added(&mut self, atoms: &Atoms) {
        WallGran::atoms_added(self, &atoms.tag)
    }

    fn permute(&mut self, perm: &[usize]) {
        WallGran::permute(self, perm)
    }

    fn retag(&mut self, tags: &[i64]) {
        WallGran::retag(self, tags)
    }

    fn save_restart(&self, s: &mut crate::engine::physics::restart::FixState) {
        let (origin, hist, tags) = self.restart_state();
        s.time_origin = Some(origin);
        s.history = hist.to_vec();
        s.history_tags = tags.to_vec();
    }

    fn load_restart(&mut self, s: &crate::engine::physics::restart::FixState) {
        self.set_restart_state(s.time_origin, &s.history, &s.history_tags);
    }

    super::fix_style_any!();
}
