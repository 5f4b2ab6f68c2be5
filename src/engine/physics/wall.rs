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

use super::args;
use crate::command::{Command, Word};
use crate::diag::Diagnostic;
use crate::engine::physics::contact::classic as tangential;
use crate::engine::physics::contact::law::{
    self, tsuji_alpha, tsuji_alpha_pow, Damping, Kinematics, Normal, PairCoeff, Roll, Slots, Step,
    Tangential, Twist, Variant, PI,
};
use crate::engine::system::Atoms;
use crate::engine::world::{WallLaw, World};

/// The registry row of `fix wall/gran` (moved from `registry::ENTRIES`).
// Until the integrator joins it into `registry::entries` (issue #15).
#[allow(dead_code)]
pub(crate) const REGISTRY: &[crate::registry::Entry] = &[crate::registry::e(
    "wall/gran",
    crate::registry::Kind::Fix,
    crate::registry::Support::Partial,
    "granular (2021 wall bugs reproduced) and classic; planes, zcylinder, wiggle, shear; contacts refused",
)];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Classic {
    Hooke,
    HookeHistory,
    HertzHistory,
}

#[derive(Clone, Debug)]
pub(super) struct GranularWall {
    /// The model and its coefficients, as pair granular stores them.
    c: PairCoeff,
    tangential_history: bool,
    slots: Slots,
    /// The 2021 wall law, or `-wall-law corrected` (module docs).
    law: Variant,
}

#[derive(Clone, Debug)]
pub(super) enum Model {
    Classic {
        kind: Classic,
        kn: f64,
        kt: f64,
        gamman: f64,
        gammat: f64,
        xmu: f64,
        limit_damping: bool,
    },
    Granular(Box<GranularWall>),
}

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
}

const BIG: f64 = 1.0e20;

impl Model {
    /// The interaction part of `fix wall/gran` / `wall/gran/region` (the words after the
    /// group and style); returns the model and the index of the next word.
    pub(super) fn parse(
        cmd: &Command,
        world: &World,
        rest: &[Word],
    ) -> Result<(Model, usize), Diagnostic> {
        let style = rest
            .first()
            .ok_or_else(|| args::missing(cmd, "wall/gran interaction style"))?;
        let num = |k: usize, what: &str| -> Result<f64, Diagnostic> {
            let w = rest.get(k).ok_or_else(|| args::missing(cmd, what))?;
            args::float(w, what)
        };
        let mut k;
        let model = match style.text.as_str() {
            "hooke" | "hooke/history" | "hertz/history" => {
                let kind = match style.text.as_str() {
                    "hooke" => Classic::Hooke,
                    "hooke/history" => Classic::HookeHistory,
                    _ => Classic::HertzHistory,
                };
                let kn = num(1, "Kn")?;
                let kt = match rest.get(2) {
                    Some(w) if w.text == "NULL" => kn * 2.0 / 7.0,
                    _ => num(2, "Kt")?,
                };
                let gamman = num(3, "gamma_n")?;
                let mut gammat = match rest.get(4) {
                    Some(w) if w.text == "NULL" => 0.5 * gamman,
                    _ => num(4, "gamma_t")?,
                };
                let xmu = num(5, "xmu")?;
                let dw = rest.get(6).ok_or_else(|| args::missing(cmd, "dampflag"))?;
                let dampflag = args::int(dw, "dampflag")?;
                if dampflag == 0 {
                    gammat = 0.0;
                }
                if kn < 0.0
                    || kt < 0.0
                    || gamman < 0.0
                    || gammat < 0.0
                    || !(0.0..=10000.0).contains(&xmu)
                    || !(0..=1).contains(&dampflag)
                {
                    return Err(Diagnostic::error_at(
                        style.span,
                        "Illegal fix wall/gran command: coefficients out of range",
                    ));
                }
                let (mut kn, mut kt) = (kn, kt);
                if kind == Classic::HertzHistory {
                    kn /= world.units.nktv2p;
                    kt /= world.units.nktv2p;
                }
                k = 7;
                let mut limit_damping = false;
                if rest.get(k).map(|w| w.text.as_str()) == Some("limit_damping") {
                    limit_damping = true;
                    k += 1;
                }
                Model::Classic {
                    kind,
                    kn,
                    kt,
                    gamman,
                    gammat,
                    xmu,
                    limit_damping,
                }
            }
            "granular" => {
                k = 1;
                let corrected = world.wall_law == WallLaw::Corrected;
                let (g, next) = WallGran::parse_granular(cmd, rest, k, corrected)?;
                k = next;
                Model::Granular(Box::new(g))
            }
            _ => {
                return Err(args::unknown(
                    style,
                    "fix wall/gran",
                    &["hooke", "hooke/history", "hertz/history", "granular"],
                ))
            }
        };
        Ok((model, k))
    }

    /// (history values per contact, whether history is kept): FixWallGran's layout.
    pub(super) fn history_layout(&self) -> (usize, bool) {
        match self {
            Model::Classic { kind, .. } => (3, *kind != Classic::Hooke),
            Model::Granular(g) => {
                let mut s = 3 * g.tangential_history as usize
                    + 3 * (g.c.roll != Roll::None) as usize
                    + (g.c.twist != Twist::None) as usize;
                if g.c.normal == Normal::Jkr {
                    s += 1;
                }
                if matches!(
                    g.c.tangential,
                    Tangential::MindlinRescale | Tangential::MindlinRescaleForce
                ) {
                    s += 1;
                }
                (s, true)
            }
        }
    }

    /// FixWallGran::init: the 2021 Tsuji conversion applied again at every init (the
    /// corrected law converted once, at parse time).
    pub(super) fn init(&mut self) {
        if let Model::Granular(g) = self {
            if g.c.damping == Damping::Tsuji && g.law.tsuji_every_init {
                g.c.damp = tsuji_alpha_pow(g.c.damp);
            }
        }
    }

    /// JKR: the granular model with the JKR normal law (contacts reach beyond touching).
    pub(super) fn is_jkr(&self) -> bool {
        matches!(self, Model::Granular(g) if g.c.normal == Normal::Jkr)
    }

    /// The contact reach for a sphere of this radius (radius + JKR pull-off distance).
    pub(super) fn reach(&self, radius: f64) -> f64 {
        match self {
            // 2021 adds the pull-off overlap (the contact outlives its physical end, and
            // the JKR radius solution can turn NaN); pair granular subtracts it.
            Model::Granular(g) if g.c.normal == Normal::Jkr => {
                g.law.jkr_reach(&g.c, radius, radius)
            }
            _ => radius,
        }
    }

    /// One sphere/wall interaction (FixWallGran's hooke, hooke_history, hertz_history or
    /// granular): the force and the torque additions in LAMMPS's order.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn force(
        &self,
        rsq: f64,
        d: [f64; 3],
        vwall: [f64; 3],
        rwall: f64,
        v: [f64; 3],
        omega: [f64; 3],
        radius: f64,
        meff: f64,
        history: &mut [f64],
        history_update: bool,
        dt: f64,
    ) -> ([f64; 3], Torques) {
        match self {
            Model::Classic {
                kind,
                kn,
                kt,
                gamman,
                gammat,
                xmu,
                limit_damping,
            } => classic_force(
                *kind,
                *kn,
                *kt,
                *gamman,
                *gammat,
                *xmu,
                *limit_damping,
                rsq,
                d,
                vwall,
                rwall,
                v,
                omega,
                radius,
                meff,
                history,
                history_update,
                dt,
            ),
            Model::Granular(g) => granular_force(
                g,
                rsq,
                d,
                vwall,
                rwall,
                v,
                omega,
                radius,
                meff,
                history,
                history_update,
                dt,
            ),
        }
    }
}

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
        })
    }

    /// `granular <model blocks>`: the keyword loop; stops at the wall style word.
    fn parse_granular(
        cmd: &Command,
        rest: &[Word],
        mut k: usize,
        corrected: bool,
    ) -> Result<(GranularWall, usize), Diagnostic> {
        let mut g = GranularWall {
            c: PairCoeff {
                normal: Normal::Hooke,
                damping: Damping::Viscoelastic,
                tangential: Tangential::LinearNoHistory,
                roll: Roll::None,
                twist: Twist::None,
                limit_damping: false,
                kn: 0.0,
                damp: 0.0,
                cohesion: 0.0,
                emod: 0.0,
                poiss: 0.0,
                kt: 0.0,
                xgammat: 0.0,
                mu: 0.0,
                roll_coeffs: [0.0; 3],
                twist_coeffs: [0.0; 3],
                cutoff: -1.0,
            },
            tangential_history: false,
            slots: Slots::default(),
            law: if corrected {
                Variant::WALL_CORRECTED
            } else {
                Variant::WALL_2021
            },
        };
        let mut p = WallParse {
            cmd,
            rest,
            have_normal: false,
            have_tangential: false,
            material: None,
        };
        while k < rest.len() {
            let w = &rest[k];
            k = match w.text.as_str() {
                "hooke" | "hertz" | "hertz/material" | "dmt" | "jkr" => p.normal(&mut g, k)?,
                "damping" => p.damping(&mut g, k)?,
                "tangential" => p.tangential(&mut g, k)?,
                "rolling" => p.rolling(&mut g, k)?,
                "twisting" => p.twisting(&mut g, k)?,
                "limit_damping" => {
                    g.c.limit_damping = true;
                    k + 1
                }
                "xplane" | "yplane" | "zplane" | "zcylinder" | "region" => break,
                _ => {
                    return Err(args::unknown(
                        w,
                        "fix wall/gran granular",
                        &[
                            "hooke",
                            "hertz",
                            "hertz/material",
                            "dmt",
                            "jkr",
                            "damping",
                            "tangential",
                            "rolling",
                            "twisting",
                            "limit_damping",
                            "xplane",
                            "yplane",
                            "zplane",
                            "zcylinder",
                        ],
                    ))
                }
            };
        }
        if !p.have_normal || !p.have_tangential {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "fix wall/gran granular needs a normal model and a tangential model",
            ));
        }
        if g.c.limit_damping && matches!(g.c.normal, Normal::Jkr | Normal::Dmt) {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Illegal fix wall/gran command, cannot limit damping with JKR or DMT model",
            ));
        }
        if !g.law.tsuji_every_init && g.c.damping == Damping::Tsuji {
            g.c.damp = tsuji_alpha(g.c.damp);
        }
        g.slots = wall_slots(&g);
        Ok((g, k))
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
            let rad = self.model.reach(radius);
            if rsq > rad * rad {
                if self.use_history {
                    h.fill(0.0);
                }
                continue;
            }
            if let Model::Granular(g) = &self.model {
                if g.c.normal == Normal::Jkr
                    && h.first().copied() == Some(0.0)
                    && rsq > radius * radius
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

pub(super) type Torques = [Option<[f64; 3]>; 3];

#[allow(clippy::too_many_arguments)]
fn classic_force(
    kind: Classic,
    kn: f64,
    kt: f64,
    gamman: f64,
    gammat: f64,
    xmu: f64,
    limit_damping: bool,
    rsq: f64,
    d: [f64; 3],
    vwall: [f64; 3],
    rwall: f64,
    v: [f64; 3],
    omega: [f64; 3],
    radius: f64,
    meff: f64,
    history: &mut [f64],
    history_update: bool,
    dt: f64,
) -> ([f64; 3], Torques) {
    let [dx, dy, dz] = d;
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / rsq;
    let vr1 = v[0] - vwall[0];
    let vr2 = v[1] - vwall[1];
    let vr3 = v[2] - vwall[2];
    let vnnr = vr1 * dx + vr2 * dy + vr3 * dz;
    let (vn1, vn2, vn3) = if kind == Classic::HertzHistory {
        (dx * vnnr / rsq, dy * vnnr / rsq, dz * vnnr / rsq)
    } else {
        (dx * vnnr * rsqinv, dy * vnnr * rsqinv, dz * vnnr * rsqinv)
    };
    let vt1 = vr1 - vn1;
    let vt2 = vr2 - vn2;
    let vt3 = vr3 - vn3;
    let wr1 = radius * omega[0] * rinv;
    let wr2 = radius * omega[1] * rinv;
    let wr3 = radius * omega[2] * rinv;
    let damp = meff * gamman * vnnr * rsqinv;
    let mut ccel = kn * (radius - r) * rinv - damp;
    let mut polyhertz = 1.0;
    if kind == Classic::HertzHistory {
        polyhertz = if rwall == 0.0 {
            ((radius - r) * radius).sqrt()
        } else {
            ((radius - r) * radius * rwall / (rwall + radius)).sqrt()
        };
        ccel *= polyhertz;
    }
    if limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }
    let vtr1 = vt1 - (dz * wr2 - dy * wr3);
    let vtr2 = vt2 - (dx * wr3 - dz * wr1);
    let vtr3 = vt3 - (dy * wr1 - dx * wr2);
    let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();
    let fnc = xmu * (ccel * r).abs();
    let vtr = [vtr1, vtr2, vtr3];
    let [fs1, fs2, fs3] = if kind == Classic::Hooke {
        tangential::no_history(vtr, vrel, meff, gammat, fnc)
    } else {
        tangential::history(
            history,
            d,
            rsqinv,
            vtr,
            kt,
            meff,
            gammat,
            (kind == Classic::HertzHistory).then_some(polyhertz),
            fnc,
            history_update,
            dt,
        )
    };
    let f = [dx * ccel + fs1, dy * ccel + fs2, dz * ccel + fs3];
    let tor1 = rinv * (dy * fs3 - dz * fs2);
    let tor2 = rinv * (dz * fs1 - dx * fs3);
    let tor3 = rinv * (dx * fs2 - dy * fs1);
    (
        f,
        [
            Some([-(radius * tor1), -(radius * tor2), -(radius * tor3)]),
            None,
            None,
        ],
    )
}

/// FixWallGran's granular model: the one contact law with the wall as body j (no
/// velocity but the wall's, no spin, R_eff = R or R·R_wall/(R + R_wall)).
#[allow(clippy::too_many_arguments)]
fn granular_force(
    g: &GranularWall,
    rsq: f64,
    d: [f64; 3],
    vwall: [f64; 3],
    rwall: f64,
    v: [f64; 3],
    omega: [f64; 3],
    radius: f64,
    meff: f64,
    history: &mut [f64],
    history_update: bool,
    dt: f64,
) -> ([f64; 3], Torques) {
    let h = history;
    let c = &g.c;
    let r = rsq.sqrt();
    let reff = if rwall == 0.0 {
        radius
    } else {
        radius * rwall / (radius + rwall)
    };
    let rinv = 1.0 / r;
    let n = [d[0] * rinv, d[1] * rinv, d[2] * rinv];
    let vr = [v[0] - vwall[0], v[1] - vwall[1], v[2] - vwall[2]];
    let wr = [radius * omega[0], radius * omega[1], radius * omega[2]];
    let (vnnr, vtr, vrel) = law::relative_velocity(n, vr, wr);
    let delta = radius - r;
    let mut coh = g.law.dmt_coh(c, rsq);
    if c.normal == Normal::Jkr {
        // slot 0 marks a JKR contact that has touched (post_force's pull-off rule)
        h[0] = 1.0;
    }
    let k = Kinematics {
        n,
        rinv,
        delta,
        reff,
        meff,
        vnnr,
        vtr,
        vrel,
        relrot: omega,
    };
    let step = Step {
        dt,
        update: history_update,
        probe: false,
    };
    let out = law::contact(
        &g.law,
        c,
        g.tangential_history,
        g.slots,
        &k,
        h,
        &mut coh,
        step,
    );
    let f = out.force(n);
    let [tor1, tor2, tor3] = out.tangential_torque(n);
    let arm = g.law.arm(radius, delta);
    let twist = (c.twist != Twist::None).then(|| out.twist_torque(n));
    let roll = (c.roll != Roll::None).then(|| out.roll_torque(n, reff));
    (
        f,
        [
            Some([-(arm * tor1), -(arm * tor2), -(arm * tor3)]),
            twist,
            roll,
        ],
    )
}

/// History layout of a granular wall (FixWallGran::init): JKR's touch flag first, then
/// tangential, rolling, the rescale contact radius, twisting.
fn wall_slots(g: &GranularWall) -> Slots {
    let (th, rh, twh) = (
        g.tangential_history,
        g.c.roll != Roll::None,
        g.c.twist != Twist::None,
    );
    let mut slots = Slots {
        tangential: 0,
        roll: if rh && th { 3 } else { 0 },
        twist: if twh {
            3 * th as usize + 3 * rh as usize
        } else {
            0
        },
    };
    if g.c.normal == Normal::Jkr {
        slots.tangential += 1;
        slots.roll += 1;
        slots.twist += 1;
    }
    if g.c.tangential.rescale() {
        slots.roll += 1;
        slots.twist += 1;
    }
    slots
}

/// The `fix wall/gran ... granular` keyword handlers; each returns the next word index.
struct WallParse<'a> {
    cmd: &'a Command,
    rest: &'a [Word],
    have_normal: bool,
    have_tangential: bool,
    /// (E, ν) of a material normal model, for Mindlin's `NULL` stiffness.
    material: Option<(f64, f64)>,
}

impl WallParse<'_> {
    fn num(&self, k: usize, what: &str) -> Result<f64, Diagnostic> {
        let w = self
            .rest
            .get(k)
            .ok_or_else(|| args::missing(self.cmd, what))?;
        args::float(w, what)
    }

    fn model_word(&self, k: usize, what: &str) -> Result<&Word, Diagnostic> {
        self.rest
            .get(k + 1)
            .ok_or_else(|| args::missing(self.cmd, what))
    }

    fn normal(&mut self, g: &mut GranularWall, k: usize) -> Result<usize, Diagnostic> {
        let w = &self.rest[k];
        if w.text == "hooke" || w.text == "hertz" {
            g.c.normal = if w.text == "hooke" {
                Normal::Hooke
            } else {
                Normal::Hertz
            };
            g.c.kn = self.num(k + 1, "kn")?;
            g.c.damp = self.num(k + 2, "the normal damping")?;
            self.have_normal = true;
            return Ok(k + 3);
        }
        g.c.normal = match w.text.as_str() {
            "hertz/material" => Normal::HertzMaterial,
            "dmt" => Normal::Dmt,
            _ => Normal::Jkr,
        };
        let e = self.num(k + 1, "Young's modulus E")?;
        g.c.damp = self.num(k + 2, "the normal damping")?;
        let nu = self.num(k + 3, "Poisson's ratio")?;
        g.c.kn = (g.law.kn_material)(e, nu);
        g.c.poiss = nu;
        self.material = Some((e, nu));
        let mut k = k + 4;
        if g.c.normal != Normal::HertzMaterial {
            g.c.cohesion = self.num(k, "the surface energy")?;
            k += 1;
        }
        self.have_normal = true;
        Ok(k)
    }

    fn damping(&mut self, g: &mut GranularWall, k: usize) -> Result<usize, Diagnostic> {
        let m = self.model_word(k, "damping model")?;
        g.c.damping = Damping::from_name(&m.text)
            .ok_or_else(|| args::unknown(m, "fix wall/gran (damping model)", Damping::NAMES))?;
        Ok(k + 2)
    }

    fn tangential(&mut self, g: &mut GranularWall, k: usize) -> Result<usize, Diagnostic> {
        let m = self.model_word(k, "tangential model")?;
        g.c.tangential = Tangential::from_name(&m.text).ok_or_else(|| {
            args::unknown(m, "fix wall/gran (tangential model)", Tangential::NAMES)
        })?;
        self.have_tangential = true;
        if g.c.tangential == Tangential::LinearNoHistory {
            g.c.kt = 0.0;
            g.c.xgammat = self.num(k + 2, "x_gammat")?;
            g.c.mu = self.num(k + 3, "the friction coefficient")?;
            return Ok(k + 4);
        }
        let ktw = self
            .rest
            .get(k + 2)
            .ok_or_else(|| args::missing(self.cmd, "kt"))?;
        let mindlin = !matches!(g.c.tangential, Tangential::LinearHistory);
        if mindlin && ktw.text == "NULL" {
            if matches!(g.c.normal, Normal::Hooke | Normal::Hertz) && self.have_normal {
                return Err(Diagnostic::error_at(ktw.span, "NULL setting for Mindlin tangential stiffness requires a normal contact model that specifies material properties"));
            }
            let Some((e, nu)) = self.material else {
                return Err(Diagnostic::error_at(ktw.span, "fix wall/gran: give the material normal model before `tangential ... NULL` (LAMMPS would read an unset modulus)"));
            };
            g.c.kt = (g.law.kt_mindlin_null)(e, nu);
        } else {
            g.c.kt = args::float(ktw, "kt")?;
        }
        g.tangential_history = true;
        g.c.xgammat = self.num(k + 3, "x_gammat")?;
        g.c.mu = self.num(k + 4, "the friction coefficient")?;
        Ok(k + 5)
    }

    fn rolling(&mut self, g: &mut GranularWall, k: usize) -> Result<usize, Diagnostic> {
        let m = self.model_word(k, "rolling model")?;
        match m.text.as_str() {
            "none" => {
                g.c.roll = Roll::None;
                Ok(k + 2)
            }
            "sds" => {
                g.c.roll = Roll::Sds;
                for c in 0..3 {
                    g.c.roll_coeffs[c] = self.num(k + 2 + c, "rolling coefficient")?;
                }
                Ok(k + 5)
            }
            _ => Err(args::unknown(
                m,
                "fix wall/gran (rolling model)",
                &["none", "sds"],
            )),
        }
    }

    fn twisting(&mut self, g: &mut GranularWall, k: usize) -> Result<usize, Diagnostic> {
        let m = self.model_word(k, "twisting model")?;
        match m.text.as_str() {
            "none" => {
                g.c.twist = Twist::None;
                Ok(k + 2)
            }
            "marshall" => {
                g.c.twist = Twist::Marshall;
                Ok(k + 2)
            }
            "sds" => {
                g.c.twist = Twist::Sds;
                for c in 0..3 {
                    g.c.twist_coeffs[c] = self.num(k + 2 + c, "twisting coefficient")?;
                }
                Ok(k + 5)
            }
            _ => Err(args::unknown(
                m,
                "fix wall/gran (twisting model)",
                &["none", "marshall", "sds"],
            )),
        }
    }
}
