//! LIGGGHTS's primitive walls: `fix ID group wall/gran model ... primitive type N
//! xplane|...|zcylinder ...` (fix_wall_gran.cpp, primitive_wall_definitions.h), on the
//! pair style's contact law with the wall as body j.

use super::contact::{contact, ContactIn};
use super::materials::Materials;
use super::refuse_2d;
use super::settings::{parse_models, GranSettings};
use crate::diag::Diagnostic;
use crate::engine::physics::pair::liggghts_props::Props;
use crate::engine::setup::args;
use crate::script::command::{Command, Word};

/// History values per atom of a primitive wall (3 shear, 3 rolling torque).
const WALL_HIST: usize = 6;

/// A primitive wall's geometry (LIGGGHTS primitive_wall_definitions.h).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallGeom {
    /// `xplane|yplane|zplane POS`.
    Plane { axis: usize, pos: f64 },
    /// `xcylinder|ycylinder|zcylinder R C1 C2`: the axis is parallel to `axis` through
    /// (C1, C2) in the coordinates (axis+1)%3 and (axis+2)%3, as LIGGGHTS reads them; so
    /// `ycylinder R C1 C2` has its axis at z = C1, x = C2.
    Cylinder {
        axis: usize,
        radius: f64,
        c: [f64; 2],
    },
}

impl WallGeom {
    /// `resolveContact`: the gap (negative when overlapping) and the vector from the
    /// particle's centre towards the wall, in LIGGGHTS's arithmetic.
    fn resolve(&self, x: &[f64; 3], r: f64) -> (f64, [f64; 3]) {
        match *self {
            WallGeom::Plane { axis, pos } => {
                let mut delta = [0.0; 3];
                delta[axis] = pos - x[axis];
                let gap = if x[axis] > pos {
                    x[axis] - pos - r
                } else {
                    pos - x[axis] - r
                };
                (gap, delta)
            }
            WallGeom::Cylinder { axis, radius, c } => {
                let (ay, az) = ((axis + 1) % 3, (axis + 2) % 3);
                let dy = x[ay] - c[0];
                let dz = x[az] - c[1];
                let dist = (dy * dy + dz * dz).sqrt();
                let mut delta = [0.0; 3];
                // MathExtraLiggghts::compDouble(dist, 0) (precision 1e-13): on the axis
                if dist < 1e-13 && dist > -1e-13 {
                    return (0.0, delta);
                }
                let gap;
                if dist > radius {
                    gap = dist - radius - r;
                    let fact = (dist - radius) / dist;
                    delta[ay] = -dy * fact;
                    delta[az] = -dz * fact;
                } else {
                    gap = radius - dist - r;
                    let fact = (radius - dist) / dist;
                    delta[ay] = dy * fact;
                    delta[az] = dz * fact;
                }
                (gap, delta)
            }
        }
    }
}

/// LIGGGHTS `fix ID group wall/gran model ... primitive type N GEOMETRY ARGS`: a plane or
/// a cylinder of material type N, one contact per particle with its history
/// (LIGGGHTS `FixWallGran::post_force_primitive` and the wall branch of the contact
/// models: R* = r_i, m* = m_i, wall velocity 0).
#[derive(Clone, Debug)]
pub struct LiggghtsWall {
    pub settings: GranSettings,
    pub wall_type: usize,
    pub geom: WallGeom,
    pub mat: Materials,
    nktv2p: f64,
    dt: f64,
    /// 3 values per local atom, and the tags they belong to.
    history: Vec<f64>,
    history_tags: Vec<i64>,
}

impl LiggghtsWall {
    /// Whether this `fix` line is LIGGGHTS's wall/gran syntax (`... wall/gran model ...`).
    pub fn is_liggghts_syntax(cmd: &Command) -> bool {
        cmd.args.get(2).map(|w| w.text.as_str()) == Some("wall/gran")
            && cmd.args.get(3).map(|w| w.text.as_str()) == Some("model")
    }

    /// Parse `fix ID g wall/gran model ... primitive type N xplane|yplane|zplane POS`.
    pub fn parse(
        cmd: &Command,
        world: &crate::engine::state::world::World,
    ) -> Result<Self, Diagnostic> {
        let rest = &cmd.args[3..];
        // LIGGGHTS reads the model words, then the wall (`primitive ...`), then the model
        // settings (`limitForce on` ...) from the words after the wall's.
        let p = rest
            .iter()
            .position(|w| w.text == "primitive" || w.text == "mesh")
            .unwrap_or(rest.len());
        let (_, used_models) = parse_models(&rest[..p], &cmd.args[2], "fix wall/gran")?;
        let model_keys = [
            "model",
            "tangential",
            "cohesion",
            "rolling_friction",
            "surface",
        ];
        let settings_first = rest[..p]
            .iter()
            .step_by(2)
            .any(|w| !model_keys.contains(&w.text.as_str()));
        if used_models < p || settings_first {
            return Err(Diagnostic::error_at(
                rest.get(p).map(|w| w.span).unwrap_or(cmd.name.span),
                format!(
                    "Fix wall/gran: Unknown argument or wrong keyword order: '{}'",
                    rest.get(p).map(|w| w.text.as_str()).unwrap_or("")
                ),
            )
            .with_help("LIGGGHTS takes the wall's model settings (limitForce on ...) after the wall geometry"));
        }
        let nparam = match rest.get(p + 3).map(|w| w.text.as_str()) {
            Some(g) if g.ends_with("cylinder") => 3,
            _ => 1,
        };
        let mut model_words: Vec<Word> = rest[..p].to_vec();
        model_words.extend(rest.iter().skip(p + 4 + nparam).cloned());
        let (settings, used) = parse_models(&model_words, &cmd.args[2], "fix wall/gran")?;
        if settings.normal == super::NormalModel::HookeHysteresis {
            return Err(Diagnostic::error_at(
                model_words[1].span,
                "LIGGGHTS wall model hooke/hysteresis is not supported by lmp-rs yet",
            )
            .with_help("pair_style gran takes hooke/hysteresis; the wall takes hertz or hooke"));
        }
        if let Some(w) = model_words.get(used) {
            return Err(Diagnostic::error_at(
                w.span,
                format!(
                    "Fix wall/gran: Unknown argument or wrong keyword order: '{}'",
                    w.text
                ),
            ));
        }
        let (wall_type, geom) = parse_primitive(cmd, rest, p, world)?;
        Ok(LiggghtsWall {
            settings,
            wall_type: wall_type as usize,
            geom,
            mat: Materials::default(),
            nktv2p: world.units.nktv2p,
            dt: world.dt,
            history: Vec::new(),
            history_tags: Vec::new(),
        })
    }

    /// Run init: materials from the property/global fixes; history carried by tag.
    pub fn resolve(
        &mut self,
        props: &Props,
        world: &crate::engine::state::world::World,
    ) -> Result<(), Diagnostic> {
        refuse_2d(world)?;
        self.mat = Materials::from_props(
            props,
            world.ntypes,
            world.units.name,
            &self.settings,
            "fix wall/gran",
        )?;
        self.mat.dim2 = world.dimension == 2;
        self.dt = world.dt;
        if self.history_tags != world.atoms.tag {
            let mut by_tag = std::collections::HashMap::new();
            for (k, t) in self.history_tags.iter().enumerate() {
                if let Some(h) = self.history.get(WALL_HIST * k..WALL_HIST * (k + 1)) {
                    by_tag.insert(*t, h.to_vec());
                }
            }
            self.history.clear();
            for t in &world.atoms.tag {
                match by_tag.get(t) {
                    Some(h) => self.history.extend_from_slice(h),
                    None => self.history.extend_from_slice(&[0.0; WALL_HIST]),
                }
            }
            self.history_tags = world.atoms.tag.clone();
        }
        Ok(())
    }

    /// (per-atom history, its tags) for a restart file (restart.rs).
    pub(crate) fn restart_state(&self) -> (&[f64], &[i64]) {
        (&self.history, &self.history_tags)
    }

    /// Restore [`LiggghtsWall::restart_state`]; `init` remaps the history by tags.
    pub(crate) fn set_restart_state(&mut self, h: &[f64], tags: &[i64]) {
        self.history = h.to_vec();
        self.history_tags = tags.to_vec();
    }

    /// Atoms were re-ordered (new k = old `perm[k]`).
    /// Atoms appended after the known ones start with zero history.
    pub fn atoms_added(&mut self, tags: &[i64]) {
        let from = self.history_tags.len().min(tags.len());
        self.history_tags.extend_from_slice(&tags[from..]);
        self.history
            .resize(self.history_tags.len() * WALL_HIST, 0.0);
    }

    pub fn permute(&mut self, perm: &[usize]) {
        let old = std::mem::take(&mut self.history);
        let old_tags = std::mem::take(&mut self.history_tags);
        for &i in perm {
            match old.get(WALL_HIST * i..WALL_HIST * (i + 1)) {
                Some(h) => self.history.extend_from_slice(h),
                None => self.history.extend_from_slice(&[0.0; WALL_HIST]),
            }
            self.history_tags
                .push(old_tags.get(i).copied().unwrap_or(0));
        }
    }

    /// post_force (and its run-setup call, `setup` = true: no shear increment).
    pub fn post_force(
        &mut self,
        atoms: &mut crate::engine::state::system::Atoms,
        group_bit: u32,
        setup: bool,
    ) {
        let n = atoms.len();
        if self.history.len() != WALL_HIST * n {
            self.history.resize(WALL_HIST * n, 0.0);
            self.history_tags = atoms.tag.clone();
        }
        let hs = self.settings.history_size();
        for i in 0..n {
            if atoms.mask[i] & group_bit == 0 {
                continue;
            }
            let radi = atoms.radius[i];
            let (gap, delta) = self.geom.resolve(&atoms.x[i], radi);
            let shear = &mut self.history[WALL_HIST * i..WALL_HIST * i + hs];
            if gap > 0.0 {
                shear.fill(0.0);
                continue;
            }
            let overlap = -gap;
            // sidata.delta = −delta (its untouched components are −0.0)
            let del = [-delta[0], -delta[1], -delta[2]];
            let c = ContactIn {
                del,
                r: radi - overlap,
                wall_overlap: overlap,
                radi,
                radj: 0.0,
                radsum: radi,
                vi: atoms.v[i],
                vj: [0.0; 3],
                wi: atoms.omega[i],
                wj: [0.0; 3],
                meff: atoms.rmass[i],
                mi: atoms.rmass[i],
                mj: 0.0,
                itype: atoms.type_[i],
                jtype: self.wall_type,
                wall: true,
            };
            let o = contact(
                &self.settings,
                &self.mat,
                self.nktv2p,
                &c,
                shear,
                self.dt,
                !setup,
            );
            for d in 0..3 {
                atoms.f[i][d] += o.fi[d];
                atoms.torque[i][d] += o.ti[d];
            }
        }
    }
}

/// `fix ID g wall/gran model ...` (LIGGGHTS syntax; physics.rs forwards it here).
pub fn add_wall(
    phys: &mut crate::engine::physics::Physics,
    cmd: &Command,
    world: &crate::engine::state::world::World,
) -> Result<bool, Diagnostic> {
    let rest = &cmd.args[3..];
    let mesh_at = rest
        .iter()
        .position(|w| w.text == "primitive" || w.text == "mesh")
        .filter(|&p| rest[p].text == "mesh");
    let imp: Box<dyn crate::engine::physics::fix::FixStyle> = match mesh_at {
        Some(p) => {
            let w = super::wall_mesh::MeshWall::parse(cmd, world, p)?;
            w.check_meshes(cmd, &phys.fixes)?;
            Box::new(w)
        }
        None => Box::new(LiggghtsWall::parse(cmd, world)?),
    };
    let group = cmd.args.get(1).ok_or_else(|| args::missing(cmd, "group"))?;
    let fix = crate::engine::physics::fix::Fix {
        id: cmd.args[0].text.clone(),
        group_bit: args::group_bit(world, group)?,
        style: "wall/gran".into(),
        imp,
    };
    match phys.fixes.iter().position(|f| f.id == fix.id) {
        Some(k) => phys.fixes[k] = fix,
        None => phys.fixes.push(fix),
    }
    Ok(true)
}

/// The wall after the model words: `primitive type N GEOMETRY ARGS` at `rest[p]`;
/// returns the wall's atom type and its geometry.
fn parse_primitive(
    cmd: &Command,
    rest: &[Word],
    p: usize,
    world: &crate::engine::state::world::World,
) -> Result<(i64, WallGeom), Diagnostic> {
    let a = &rest[p..rest.len().min(p + 4)];
    let help = "fix ID group wall/gran model hertz|hooke [tangential history|no_history] primitive type N xplane|yplane|zplane POS | xcylinder|ycylinder|zcylinder R C1 C2";
    let bad = |w: Option<&Word>, what: &str| {
        Diagnostic::error_at(
            w.map(|w| w.span).unwrap_or(cmd.name.span),
            format!("Illegal fix wall/gran command: {what}"),
        )
        .with_help(help)
    };
    match a.first().map(|w| w.text.as_str()) {
        Some("primitive") => {}
        Some("mesh") => {
            return Err(Diagnostic::error_at(
                a[0].span,
                "LIGGGHTS mesh walls (fix wall/gran ... mesh n_meshes N meshes ...) are not supported by lmp-rs yet",
            )
            .with_help("use primitive walls: xplane|yplane|zplane|xcylinder|ycylinder|zcylinder"))
        }
        _ => return Err(bad(a.first(), "expected `primitive type N ...`")),
    }
    if a.get(1).map(|w| w.text.as_str()) != Some("type") {
        return Err(bad(a.get(1), "expected `type N` after primitive"));
    }
    let tw = a
        .get(2)
        .ok_or_else(|| bad(None, "missing the wall's atom type"))?;
    let wall_type = args::int(tw, "wall atom type")?;
    if wall_type < 1 || wall_type as usize > world.ntypes {
        return Err(Diagnostic::error_at(
            tw.span,
            format!("wall atom type {wall_type} out of range 1-{}", world.ntypes),
        ));
    }
    let geom = a
        .get(3)
        .ok_or_else(|| bad(None, "missing the wall geometry"))?;
    let (cyl, axis) = match geom.text.as_str() {
        "xplane" => (false, 0),
        "yplane" => (false, 1),
        "zplane" => (false, 2),
        "xcylinder" => (true, 0),
        "ycylinder" => (true, 1),
        "zcylinder" => (true, 2),
        _ => {
            return Err(args::unknown(
                geom,
                "primitive wall",
                &[
                    "xplane",
                    "yplane",
                    "zplane",
                    "xcylinder",
                    "ycylinder",
                    "zcylinder",
                ],
            ))
        }
    };
    let nparam = if cyl { 3 } else { 1 };
    let mut param = [0.0; 3];
    for (q, v) in param.iter_mut().enumerate().take(nparam) {
        let what = match (cyl, q) {
            (false, _) => "plane position",
            (true, 0) => "cylinder radius",
            _ => "cylinder axis coordinate",
        };
        let w = rest
            .get(p + 4 + q)
            .ok_or_else(|| bad(None, &format!("missing the {what}")))?;
        *v = args::float(w, what)?;
    }
    let geom = if cyl {
        WallGeom::Cylinder {
            axis,
            radius: param[0],
            c: [param[1], param[2]],
        }
    } else {
        WallGeom::Plane {
            axis,
            pos: param[0],
        }
    };
    Ok((wall_type, geom))
}

impl crate::engine::physics::fix::FixStyle for LiggghtsWall {
    fn post_force(
        &mut self,
        atoms: &mut crate::engine::state::system::Atoms,
        at: &crate::engine::physics::fix::ForceStep,
    ) -> Result<(), Diagnostic> {
        LiggghtsWall::post_force(self, atoms, at.group_bit, at.setup);
        Ok(())
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fn atoms_added(&mut self, atoms: &crate::engine::state::system::Atoms) {
        LiggghtsWall::atoms_added(self, &atoms.tag)
    }

    fn permute(&mut self, perm: &[usize]) {
        LiggghtsWall::permute(self, perm)
    }

    fn save_restart(&self, s: &mut crate::engine::physics::restart::FixState) {
        let (hist, tags) = self.restart_state();
        s.history = hist.to_vec();
        s.history_tags = tags.to_vec();
    }

    fn load_restart(&mut self, s: &crate::engine::physics::restart::FixState) {
        self.set_restart_state(&s.history, &s.history_tags);
    }

    crate::engine::physics::fix::fix_style_any!();
}
