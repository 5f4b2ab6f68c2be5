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
use crate::engine::physics::mesh::TriMesh;
use crate::engine::physics::pair::liggghts_props::Props;
use crate::engine::state::system::Atoms;
use crate::script::command::{Command, Word};
use std::sync::Arc;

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

/// One mesh as the wall sees it.
#[derive(Clone, Debug)]
struct MeshState {
    id: String,
    mesh: Arc<TriMesh>,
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
            let mesh = Arc::new(m.mesh.clone());
            let slots = match old.iter().position(|o| o.id == w.text) {
                Some(k) => std::mem::take(&mut old[k].slots),
                None => Vec::new(),
            };
            self.meshes.push(MeshState {
                id: w.text.clone(),
                mesh,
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
    /// triangle (within skin/2 of it, FixNeighlistMesh on a static mesh).
    pub fn rebuild(&mut self, atoms: &Atoms, group_bit: u32, skin: f64) {
        let dnum = self.settings.history_size();
        let n = atoms.len();
        self.sync_len(atoms);
        for ms in &mut self.meshes {
            for s in &mut ms.slots {
                s.compact(dnum);
            }
            ms.near = ms
                .mesh
                .tris
                .iter()
                .map(|t| {
                    (0..n)
                        .filter(|&i| {
                            atoms.mask[i] & group_bit != 0
                                && near(t, atoms.radius[i], &atoms.x[i], 0.5 * skin)
                        })
                        .collect()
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

    pub fn post_force(&mut self, atoms: &mut Atoms, setup: bool) {
        let dnum = self.settings.history_size();
        let n = atoms.len();
        self.sync_len(atoms);
        for ms in &mut self.meshes {
            for s in &mut ms.slots {
                s.keep.iter_mut().for_each(|k| *k = false);
            }
            let mesh = Arc::clone(&ms.mesh);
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
                        handle_contact(&mesh, &mut ms.slots[i], it as i64, c.face, dnum)
                    else {
                        continue;
                    };
                    let overlap = -c.gap;
                    let ci = ContactIn {
                        del: [-c.delta[0], -c.delta[1], -c.delta[2]],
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
                    for d in 0..3 {
                        atoms.f[i][d] += o.fi[d];
                        atoms.torque[i][d] += o.ti[d];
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

impl crate::engine::physics::fix::FixStyle for MeshWall {
    fn post_force(
        &mut self,
        atoms: &mut Atoms,
        at: &crate::engine::physics::fix::ForceStep,
    ) -> Result<(), Diagnostic> {
        MeshWall::post_force(self, atoms, at.setup);
        Ok(())
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fn atoms_added(&mut self, atoms: &Atoms) {
        MeshWall::atoms_added(self, atoms)
    }

    fn permute(&mut self, perm: &[usize]) {
        MeshWall::permute(self, perm)
    }

    fn post_rebuild(&mut self, atoms: &Atoms, group_bit: u32, skin: f64) {
        self.rebuild(atoms, group_bit, skin)
    }

    crate::engine::physics::fix::fix_style_any!();
}
