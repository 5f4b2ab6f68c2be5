//! LIGGGHTS's mesh walls: `fix ID group wall/gran model ... mesh n_meshes N meshes ID...`
//! (FixWallGran::post_force_mesh, fix_contact_history_mesh): each particle against the
//! triangles of each `fix mesh/surface` (fix/mesh_surface.rs), on the pair style's
//! contact law with the triangle as body j (R* = r_i, m* = m_i, a static mesh).
//!
//! The contact history is LIGGGHTS's per particle: slots holding a triangle id and its
//! history, the first free slot taken by a new contact, slots not touched in a step
//! freed at its end, and at each neighbour rebuild the filled slots moved to the front
//! by LIGGGHTS's swaps (sort_contacts). A new face contact is skipped when the particle
//! already touches a coplanar neighbour triangle this step, and inherits the history of
//! one it touched before (the last such slot), so a particle sliding across a flat
//! mesh keeps one contact.

use super::contact::{contact, ContactIn};
use super::materials::Materials;
use super::refuse_2d;
use super::settings::{parse_models, GranSettings};
use crate::diag::Diagnostic;
use crate::engine::physics::fix::mesh_surface::MeshSurface;
use crate::engine::physics::fix::Fix;
use crate::engine::physics::mesh::contact::{near, resolve};
use crate::engine::physics::mesh::motion::{labs, Stress};
use crate::engine::physics::mesh::{cross, dot, mag, Tri, TriMesh};
use crate::engine::physics::pair::liggghts_props::Props;
use crate::engine::state::system::Atoms;
use crate::script::command::{Command, Word};

/// One particle's contact slots with one mesh.
#[derive(Clone, Debug, Default)]
struct Slots {
    tri: Vec<i64>,
    hist: Vec<f64>,
    keep: Vec<bool>,
    npartner: usize,
}

impl Slots {
    fn swap(&mut self, a: usize, b: usize, dnum: usize) {
        self.tri.swap(a, b);
        for d in 0..dnum {
            self.hist.swap(a * dnum + d, b * dnum + d);
        }
        self.keep.swap(a, b);
    }

    /// FixContactHistoryMesh::sort_contacts (filled slots to the front by swapping the
    /// first empty with the last filled), then pre_force's copy of the first npartner.
    fn compact(&mut self, dnum: usize) {
        loop {
            let first_empty = self.tri.iter().position(|&t| t == -1);
            let last_filled = self.tri.iter().rposition(|&t| t >= 0);
            match (first_empty, last_filled) {
                (Some(e), Some(f)) if e < f => self.swap(e, f, dnum),
                _ => break,
            }
        }
        let n = self.npartner.min(self.tri.len());
        self.tri.truncate(n);
        self.hist.truncate(n * dnum);
        self.keep.truncate(n);
    }
}

/// One mesh as the wall sees it (the mesh itself stays with its fix).
#[derive(Clone, Debug)]
struct MeshState {
    id: String,
    atom_type: usize,
    /// Per local atom.
    slots: Vec<Slots>,
    /// Per triangle: local atoms near it at the last rebuild (FixNeighlistMesh).
    near: Vec<Vec<usize>>,
}

#[derive(Clone, Debug)]
pub struct MeshWall {
    pub settings: GranSettings,
    mat: Materials,
    nktv2p: f64,
    dt: f64,
    meshes: Vec<MeshState>,
    tags: Vec<i64>,
    /// The mesh IDs' words, for errors at run setup.
    id_words: Vec<Word>,
}

impl MeshWall {
    /// Parse the words after the model words: `mesh n_meshes N meshes ID...` at
    /// `rest[p]`, then the model settings.
    pub fn parse(
        cmd: &Command,
        world: &crate::engine::state::world::World,
        p: usize,
    ) -> Result<Self, Diagnostic> {
        let rest = &cmd.args[3..];
        let bad = |w: Option<&Word>, why: &str| {
            Diagnostic::error_at(
                w.map(|w| w.span).unwrap_or(cmd.name.span),
                format!("Fix wall/gran: {why}"),
            )
        };
        if rest.get(p + 1).map(|w| w.text.as_str()) != Some("n_meshes") {
            return Err(bad(rest.get(p + 1), "expecting keyword 'n_meshes'"));
        }
        let nw = rest.get(p + 2);
        let n = nw
            .map(|w| crate::engine::setup::args::int(w, "n_meshes"))
            .transpose()?
            .ok_or_else(|| bad(None, "not enough arguments"))?;
        if n < 1 {
            return Err(bad(nw, "'n_meshes' > 0 required"));
        }
        if rest.get(p + 3).map(|w| w.text.as_str()) != Some("meshes") {
            return Err(bad(rest.get(p + 3), "expecting keyword 'meshes'"));
        }
        let n = n as usize;
        let ids: Vec<Word> = rest.iter().skip(p + 4).take(n).cloned().collect();
        if ids.len() < n {
            return Err(bad(None, "not enough arguments"));
        }
        let mut model_words: Vec<Word> = rest[..p].to_vec();
        model_words.extend(rest.iter().skip(p + 4 + n).cloned());
        let (settings, used) = parse_models(&model_words, &cmd.args[2], "fix wall/gran")?;
        if let Some(w) = model_words.get(used) {
            return Err(bad(
                Some(w),
                &format!("Unknown argument or wrong keyword order: '{}'", w.text),
            ));
        }
        Ok(MeshWall {
            settings,
            mat: Materials::default(),
            nktv2p: world.units.nktv2p,
            dt: world.dt,
            meshes: Vec::new(),
            tags: Vec::new(),
            id_words: ids,
        })
    }

    /// Whether this wall reads the mesh fix `id`.
    pub fn uses_mesh(&self, id: &str) -> bool {
        self.id_words.iter().any(|w| w.text == id)
    }

    /// FixWallGran's constructor: every mesh ID names a `fix mesh/surface` defined before.
    pub fn check_meshes(&self, cmd: &Command, fixes: &[Fix]) -> Result<(), Diagnostic> {
        for w in &self.id_words {
            if !fixes
                .iter()
                .any(|f| f.id == w.text && f.get::<MeshSurface>().is_some())
            {
                let id = cmd.args.first().map_or("", |a| a.text.as_str());
                return Err(Diagnostic::error_at(
                    w.span,
                    format!("Fix wall/gran (id {id}): could not find fix mesh id you provided"),
                ));
            }
        }
        Ok(())
    }

    /// Run init: materials, and the meshes from their fixes (set up by then).
    pub fn resolve(
        &mut self,
        props: &Props,
        world: &crate::engine::state::world::World,
        fixes: &[Fix],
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
        let mut old = std::mem::take(&mut self.meshes);
        for w in &self.id_words {
            let Some(m) = fixes
                .iter()
                .find(|f| f.id == w.text)
                .and_then(|f| f.get::<MeshSurface>())
            else {
                return Err(Diagnostic::error_at(
                    w.span,
                    format!(
                        "Fix wall/gran: Fix mesh/surface with ID {} does not exist",
                        w.text
                    ),
                ));
            };
            if m.atom_type > world.ntypes {
                return Err(Diagnostic::error_at(
                    w.span,
                    format!(
                        "Fix wall/gran: mesh {} has atom type {}, beyond the box's {}",
                        w.text, m.atom_type, world.ntypes
                    ),
                ));
            }
            let slots = match old.iter().position(|o| o.id == w.text) {
                Some(k) => std::mem::take(&mut old[k].slots),
                None => Vec::new(),
            };
            self.meshes.push(MeshState {
                id: w.text.clone(),
                atom_type: m.atom_type,
                slots,
                near: Vec::new(),
            });
        }
        if self.tags != world.atoms.tag {
            for ms in &mut self.meshes {
                let mut by_tag = std::collections::HashMap::new();
                for (k, t) in self.tags.iter().enumerate() {
                    if let Some(s) = ms.slots.get_mut(k) {
                        by_tag.insert(*t, std::mem::take(s));
                    }
                }
                ms.slots = world
                    .atoms
                    .tag
                    .iter()
                    .map(|t| by_tag.remove(t).unwrap_or_default())
                    .collect();
            }
            self.tags = world.atoms.tag.clone();
        }
        Ok(())
    }

    /// At each neighbour rebuild: compact the slots and list the atoms near each
    /// triangle (FixNeighlistMesh: within skin/2 of a static mesh, within the skin of a
    /// moving one).
    /// The atoms of a triangle's list come in LIGGGHTS's order (`keys`: bins x-major,
    /// then ascending index), which orders the stress module's sums.
    pub fn rebuild(
        &mut self,
        atoms: &Atoms,
        group_bit: u32,
        skin: f64,
        keys: &[(i32, i32, i32)],
        meshes: &mut MeshFixes,
    ) {
        let dnum = self.settings.history_size();
        let n = atoms.len();
        self.sync_len(atoms);
        for ms in &mut self.meshes {
            for s in &mut ms.slots {
                s.compact(dnum);
            }
            let Some((_, surf)) = meshes.find(&ms.id) else {
                ms.near.clear();
                continue;
            };
            let threshold = if surf.motion.moving() {
                skin
            } else {
                0.5 * skin
            };
            ms.near = surf
                .mesh
                .tris
                .iter()
                .map(|t| {
                    let mut l: Vec<usize> = (0..n)
                        .filter(|&i| {
                            atoms.mask[i] & group_bit != 0
                                && near(t, atoms.radius[i], &atoms.x[i], threshold)
                        })
                        .collect();
                    l.sort_by_key(|&i| keys.get(i).copied().unwrap_or_default());
                    l
                })
                .collect();
        }
    }

    fn sync_len(&mut self, atoms: &Atoms) {
        let n = atoms.len();
        for ms in &mut self.meshes {
            ms.slots.resize_with(n, Slots::default);
        }
        if self.tags.len() != n {
            self.tags = atoms.tag.clone();
        }
    }

    pub fn post_force(&mut self, atoms: &mut Atoms, setup: bool, meshes: &mut MeshFixes) {
        let dnum = self.settings.history_size();
        let n = atoms.len();
        self.sync_len(atoms);
        for ms in &mut self.meshes {
            for s in &mut ms.slots {
                s.keep.iter_mut().for_each(|k| *k = false);
            }
            let Some((mesh_bit, surf)) = meshes.find(&ms.id) else {
                continue;
            };
            let MeshSurface {
                mesh,
                motion,
                stress,
                ..
            } = surf;
            let vmesh = motion.v.as_deref();
            for (it, t) in mesh.tris.iter().enumerate() {
                let Some(list) = ms.near.get(it) else { break };
                for &i in list {
                    if i >= n {
                        continue;
                    }
                    let radi = atoms.radius[i];
                    let c = resolve(t, radi, &atoms.x[i], mesh.precision);
                    if c.gap > 0.0 {
                        continue;
                    }
                    let Some(slot) =
                        handle_contact(mesh, &mut ms.slots[i], it as i64, c.face, dnum)
                    else {
                        continue;
                    };
                    let mut v_wall = [0.0; 3];
                    if let Some(v) = vmesh.and_then(|v| v.get(it)) {
                        let b = c.bary;
                        for d in 0..3 {
                            v_wall[d] = b[0] * v[0][d] + b[1] * v[1][d] + b[2] * v[2][d];
                        }
                    }
                    let overlap = -c.gap;
                    let ci = ContactIn {
                        del: [-c.delta[0], -c.delta[1], -c.delta[2]],
                        r: radi - overlap,
                        wall_overlap: overlap,
                        radi,
                        radj: 0.0,
                        radsum: radi,
                        vi: atoms.v[i],
                        vj: v_wall,
                        wi: atoms.omega[i],
                        wj: [0.0; 3],
                        meff: atoms.rmass[i],
                        mi: atoms.rmass[i],
                        mj: 0.0,
                        itype: atoms.type_[i],
                        jtype: ms.atom_type,
                        wall: true,
                    };
                    let h = &mut ms.slots[i].hist[slot * dnum..(slot + 1) * dnum];
                    let o = contact(
                        &self.settings,
                        &self.mat,
                        self.nktv2p,
                        &ci,
                        h,
                        self.dt,
                        !setup,
                    );
                    let f_old = atoms.f[i];
                    for d in 0..3 {
                        atoms.f[i][d] += o.fi[d];
                        atoms.torque[i][d] += o.ti[d];
                    }
                    if let Some(s) = stress.as_mut() {
                        if atoms.mask[i] & mesh_bit != 0 {
                            let f = atoms.f[i];
                            let f_pw = [f[0] - f_old[0], f[1] - f_old[1], f[2] - f_old[2]];
                            let p = Particle {
                                x: atoms.x[i],
                                v: atoms.v[i],
                                itype: atoms.type_[i],
                            };
                            add_particle_contribution(
                                s,
                                it,
                                &p,
                                f_pw,
                                c.delta,
                                v_wall,
                                t,
                                ms.atom_type,
                                self.dt,
                            );
                        }
                    }
                }
            }
            // cleanUpContacts
            for s in &mut ms.slots {
                for j in 0..s.tri.len() {
                    if !s.keep[j] {
                        if s.tri[j] > -1 {
                            s.npartner -= 1;
                        }
                        s.tri[j] = -1;
                        s.hist[j * dnum..(j + 1) * dnum].fill(0.0);
                    }
                }
            }
        }
    }

    pub fn atoms_added(&mut self, atoms: &Atoms) {
        self.sync_len(atoms);
        self.tags = atoms.tag.clone();
    }

    pub fn permute(&mut self, perm: &[usize]) {
        for ms in &mut self.meshes {
            let old = std::mem::take(&mut ms.slots);
            ms.slots = perm
                .iter()
                .map(|&i| old.get(i).cloned().unwrap_or_default())
                .collect();
            ms.near.clear();
        }
        let old = std::mem::take(&mut self.tags);
        self.tags = perm
            .iter()
            .map(|&i| old.get(i).copied().unwrap_or(0))
            .collect();
    }
}

/// FixContactHistoryMesh::handleContact: the slot of this contact, or None when a
/// coplanar neighbour's contact was already handled this step.
fn handle_contact(
    mesh: &TriMesh,
    s: &mut Slots,
    id: i64,
    face: bool,
    dnum: usize,
) -> Option<usize> {
    if let Some(k) = s.tri.iter().position(|&t| t == id) {
        s.keep[k] = true;
        return Some(k);
    }
    let coplanar = |t: i64| t >= 0 && t != id && mesh.coplanar_node_neighs(t as usize, id as usize);
    if face && (0..s.tri.len()).any(|k| s.keep[k] && coplanar(s.tri[k])) {
        return None;
    }
    let k = match s.tri.iter().position(|&t| t == -1) {
        Some(k) => k,
        None => {
            s.tri.push(-1);
            s.keep.push(false);
            s.hist.extend(std::iter::repeat_n(0.0, dnum));
            s.tri.len() - 1
        }
    };
    s.tri[k] = id;
    s.keep[k] = true;
    s.hist[k * dnum..(k + 1) * dnum].fill(0.0);
    s.npartner += 1;
    if face {
        for j in 0..s.tri.len() {
            if coplanar(s.tri[j]) {
                let src: Vec<f64> = s.hist[j * dnum..(j + 1) * dnum].to_vec();
                s.hist[k * dnum..(k + 1) * dnum].copy_from_slice(&src);
            }
        }
    }
    Some(k)
}

/// The particle side of a contact the stress module reads.
struct Particle {
    x: [f64; 3],
    v: [f64; 3],
    itype: usize,
}

/// MeshModuleStress::add_particle_contribution: the contact's force on the particle
/// (`frc`, the change of its force) reversed onto the mesh: the element's force, the
/// totals, the torque about p_ref at the contact point x + `delta`; and Finnie wear.
#[allow(clippy::too_many_arguments)]
fn add_particle_contribution(
    s: &mut Stress,
    it: usize,
    p: &Particle,
    frc: [f64; 3],
    delta: [f64; 3],
    v_wall: [f64; 3],
    t: &Tri,
    mesh_type: usize,
    dt: f64,
) {
    let frc = [-frc[0], -frc[1], -frc[2]];
    let x = p.x;
    let cp = [x[0] + delta[0], x[1] + delta[1], x[2] + delta[2]];
    if let Some(f) = s.f.get_mut(it) {
        *f = [f[0] + frc[0], f[1] + frc[1], f[2] + frc[2]];
    }
    let ft = s.f_total;
    s.f_total = [ft[0] + frc[0], ft[1] + frc[1], ft[2] + frc[2]];
    let tmp = [cp[0] - s.p_ref[0], cp[1] - s.p_ref[1], cp[2] - s.p_ref[2]];
    let tq = cross(&tmp, &frc);
    let tt = s.t_total;
    s.t_total = [tt[0] + tq[0], tt[1] + tq[1], tt[2] + tq[2]];
    let Some(w) = s.wear.as_mut() else {
        return;
    };
    let c = [cp[0] - x[0], cp[1] - x[1], cp[2] - x[2]];
    let v_rel = [p.v[0] - v_wall[0], p.v[1] - v_wall[1], p.v[2] - v_wall[2]];
    if dot(&c, &v_rel) < 0. {
        return;
    }
    let v_rel_mag = mag(&v_rel);
    let n = t.surface_norm;
    if 0.0000001 > v_rel_mag {
        return;
    }
    let mut sin_g = labs(dot(&v_rel, &n)) / v_rel_mag;
    let mut cos_g = labs(mag(&cross(&v_rel, &n))) / v_rel_mag;
    cos_g = cos_g.min(1.);
    sin_g = sin_g.min(1.);
    let mut e = if cos_g < 0.0001 || 3. * sin_g > cos_g {
        0.33333 * cos_g * cos_g
    } else {
        let sin_2g = 2. * sin_g * cos_g;
        sin_2g - 3. * sin_g * sin_g
    };
    let k = w.k.get(mesh_type * w.n1 + p.itype).copied().unwrap_or(0.0);
    e *= 2. * k * v_rel_mag * mag(&frc);
    if let Some(step) = w.step.get_mut(it) {
        *step += e * dt / t.area;
    }
}

/// The fixes a mesh wall reads its meshes from: those before it and after it in the
/// fix list (the physics side splits the list around the wall).
pub struct MeshFixes<'a> {
    pub before: &'a mut [Fix],
    pub after: &'a mut [Fix],
}

impl MeshFixes<'_> {
    /// The mesh fix `id`: its group bit and its state.
    fn find(&mut self, id: &str) -> Option<(u32, &mut MeshSurface)> {
        self.before
            .iter_mut()
            .chain(self.after.iter_mut())
            .filter(|f| f.id == id)
            .find_map(|f| {
                let bit = f.group_bit;
                f.get_mut::<MeshSurface>().map(|m| (bit, m))
            })
    }
}

impl crate::engine::physics::fix::FixStyle for MeshWall {
    // post_force and the rebuild's lists need the meshes: the physics side calls
    // MeshWall::post_force and MeshWall::rebuild with them (liggghts_mesh.rs)

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fn atoms_added(&mut self, atoms: &Atoms) {
        MeshWall::atoms_added(self, atoms)
    }

    fn permute(&mut self, perm: &[usize]) {
        MeshWall::permute(self, perm)
    }

    crate::engine::physics::fix::fix_style_any!();
}
