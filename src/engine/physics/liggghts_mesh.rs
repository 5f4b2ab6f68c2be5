//! The physics side's door to LIGGGHTS's meshes (fix/mesh_surface.rs, mesh/): defining
//! `fix mesh/surface` and its first run setup (topology, checks, messages), which the
//! mesh walls (pair/liggghts/wall_mesh.rs) read at their init.

use super::fix::mesh_surface::MeshSurface;
use super::fix::move_mesh::MoveMesh;
use super::fix::Fix;
use super::mesh::motion::{self, MoverSlot};
use super::pair::liggghts::{MeshFixes, MeshWall};
use super::Physics;
use crate::diag::Diagnostic;
use crate::engine::setup::args;
use crate::engine::state::world::World;
use crate::script::command::Command;

/// A run-setup note that goes to the screen only (LIGGGHTS prints the mesh lines with
/// `fprintf(screen, ...)`); run.rs strips it.
pub const SCREEN_ONLY: &str = "\u{1}screen:";

/// The mesh styles defined through [`Physics::fix_mesh_surface`].
pub const STYLES: &[&str] = &["mesh/surface", "mesh/surface/planar", "mesh/surface/stress"];

/// Whether `cmd` is `fix ID group mesh/surface[/planar] ...`.
pub fn is_mesh_fix(cmd: &Command) -> bool {
    cmd.name.text == "fix"
        && cmd
            .args
            .get(2)
            .is_some_and(|w| STYLES.contains(&w.text.as_str()))
}

impl Physics {
    /// `fix ID group mesh/surface ...`: reads the mesh; returns its screen lines.
    pub fn fix_mesh_surface(
        &mut self,
        cmd: &Command,
        world: &World,
    ) -> Result<Vec<String>, Diagnostic> {
        world.domain_or_err(cmd, "Fix")?;
        let group = cmd.arg(1, "group ID")?;
        let style = cmd.arg(2, "fix style")?;
        let group_bit = args::group_bit(world, group)?;
        let (m, lines) = MeshSurface::parse(cmd)?;
        let fix = Fix {
            id: m.id.clone(),
            group_bit,
            style: style.text.clone(),
            imp: Box::new(m),
        };
        self.install(fix, style)?;
        Ok(lines)
    }

    /// FixMesh::setup_pre_force's first call: each mesh's initial setup, its lines kept
    /// for the run's setup output.
    pub(super) fn mesh_setup(&mut self, world: &World) -> Result<(), Diagnostic> {
        let Some(mut domain) = world.domain.clone() else {
            return Ok(());
        };
        // Verlet::setup shrink-wraps the box around the atoms and the meshes
        // (Modify::box_extent) before the meshes' first setup
        if let Some(d) = world
            .shrunk_box(self.mesh_extent())
            .map_err(Diagnostic::from)?
        {
            domain = d;
        }
        for f in &mut self.fixes {
            if let Some(m) = f.get_mut::<MeshSurface>() {
                if m.set_up {
                    continue;
                }
                if (0..3).any(|d| domain.periodic(d)) {
                    return Err(Diagnostic::error(format!(
                        "fix {}: LIGGGHTS meshes in a periodic box are not supported by lmp-rs yet",
                        m.id
                    ))
                    .with_help("use boundary f or m"));
                }
                let lines = m.initial_setup(&domain, SCREEN_ONLY)?;
                self.setup_notes.extend(lines);
            }
        }
        Ok(())
    }
}

impl Physics {
    /// FixMesh::box_extent over every mesh: the span of their nodes (None without a
    /// mesh), which a shrink-wrapped box also holds.
    pub(super) fn mesh_extent(&self) -> Option<([f64; 3], [f64; 3])> {
        let mut ext: Option<([f64; 3], [f64; 3])> = None;
        for f in &self.fixes {
            let Some(m) = f.get::<MeshSurface>() else {
                continue;
            };
            for t in &m.mesh.tris {
                for p in &t.node {
                    let (lo, hi) = ext.get_or_insert((*p, *p));
                    for d in 0..3 {
                        lo[d] = lo[d].min(p[d]);
                        hi[d] = hi[d].max(p[d]);
                    }
                }
            }
        }
        ext
    }
}

/// The mover style defined through [`Physics::fix_move_mesh`].
pub const MOVE_STYLES: &[&str] = &["move/mesh"];

/// Whether `cmd` is `fix ID group move/mesh ...`.
pub fn is_move_mesh_fix(cmd: &Command) -> bool {
    cmd.name.text == "fix"
        && cmd
            .args
            .get(2)
            .is_some_and(|w| MOVE_STYLES.contains(&w.text.as_str()))
}

impl Physics {
    /// `fix ID group move/mesh mesh MESH ...`: the mover registered on its mesh
    /// (FixMesh::register_move, MultiNodeMesh::registerMove); returns its warnings.
    pub fn fix_move_mesh(
        &mut self,
        cmd: &Command,
        world: &World,
    ) -> Result<Vec<String>, Diagnostic> {
        world.domain_or_err(cmd, "Fix")?;
        let group = cmd.arg(1, "group ID")?;
        let style = cmd.arg(2, "fix style")?;
        let group_bit = args::group_bit(world, group)?;
        let fixes = &self.fixes;
        let (mm, lines) = MoveMesh::parse(cmd, |id| {
            fixes
                .iter()
                .find(|f| f.id == id)
                .and_then(|f| f.get::<MeshSurface>())
                .map(|m| m.motion.surface_vel.is_some())
        })?;
        if let Some(m) = self
            .fixes
            .iter_mut()
            .find(|f| f.id == mm.mesh_id)
            .and_then(|f| f.get_mut::<MeshSurface>())
        {
            let first = m.motion.movers.is_empty();
            m.motion.movers.retain(|s| s.id != mm.id);
            m.motion.movers.push(MoverSlot {
                id: mm.id.clone(),
                is_first: first,
                refpt: mm.refpt,
            });
        }
        let fix = Fix {
            id: mm.id.clone(),
            group_bit,
            style: style.text.clone(),
            imp: Box::new(mm),
        };
        self.install(fix, style)?;
        Ok(lines)
    }

    /// `unfix` of a mesh or a mover (FixMoveMesh::pre_delete, FixMesh::pre_delete):
    /// a mover leaves its mesh (velocities zeroed); a moving mesh cannot go first.
    pub(super) fn unfix_mesh(&mut self, k: usize, cmd: &Command) -> Result<(), Diagnostic> {
        let at = cmd.args.first().map_or(cmd.name.span, |w| w.span);
        if let Some(m) = self.fixes[k].get::<MeshSurface>() {
            // FixMeshSurface::pre_delete: a wall's contact tracker is on the mesh (LIGGGHTS
            // keeps it after the wall is unfixed too; here only a current wall counts)
            let walled = self
                .fixes
                .iter()
                .any(|f| f.get::<MeshWall>().is_some_and(|w| w.uses_mesh(&m.id)));
            if walled {
                return Err(Diagnostic::error_at(at, format!("Fix {} (id {}): can not unfix while fix wall/gran command is active on mesh; need to unfix fix wall/gran first, then mesh", self.fixes[k].style, m.id)));
            }
            if let Some(s) = m.motion.movers.first() {
                return Err(Diagnostic::error_at(at, format!("Fix {} (id {}): illegal unfix command, may not unfix a moving mesh while a fix move is applied to it. Unfix the fix move/mesh first (id: {})", self.fixes[k].style, m.id, s.id)));
            }
        }
        let Some(mm) = self.fixes[k].get::<MoveMesh>() else {
            return Ok(());
        };
        let (id, mesh_id) = (mm.id.clone(), mm.mesh_id.clone());
        let Some(m) = self
            .fixes
            .iter_mut()
            .find(|f| f.id == mesh_id)
            .and_then(|f| f.get_mut::<MeshSurface>())
        else {
            return Ok(());
        };
        let first = m.motion.movers.iter().any(|s| s.id == id && s.is_first);
        if first && m.motion.movers.len() > 1 {
            return Err(Diagnostic::error_at(at, "Illegal deletion of a fix move/mesh. There is another fix move/mesh command active on the same mesh. Superposed fix move/mesh commands must be unfixed in reverse order of creation"));
        }
        m.motion.movers.retain(|s| s.id != id);
        if let Some(v) = &mut m.motion.v {
            v.iter_mut().for_each(|e| *e = [[0.0; 3]; 3]);
        }
        Ok(())
    }

    /// After fix `k`'s initial_integrate: a `fix move/mesh` moves its mesh.
    pub(super) fn move_mesh_step(&mut self, k: usize) {
        let Some(mm) = self.fixes[k].get_mut::<MoveMesh>() else {
            return;
        };
        let Some(op) = mm.step_op() else {
            return;
        };
        let (id, mesh_id) = (mm.id.clone(), mm.mesh_id.clone());
        if let Some(m) = self
            .fixes
            .iter_mut()
            .find(|f| f.id == mesh_id)
            .and_then(|f| f.get_mut::<MeshSurface>())
        {
            motion::apply(&mut m.mesh, &mut m.motion, m.stress.as_mut(), &id, &op);
        }
    }

    /// FixMesh::setup_pre_force after the first run (pbcExchangeBorders(1)): every
    /// mesh's geometry recomputed from its nodes, a moving one's nodes kept for
    /// decideRebuild; the per-element stress values cleared; the stress module's init.
    pub(super) fn mesh_run_setup(&mut self, world: &World) -> Result<(), Diagnostic> {
        for f in &mut self.fixes {
            if let Some(m) = f.get_mut::<MeshSurface>() {
                m.mesh.refresh();
                m.motion.store_nodes(&m.mesh);
                m.motion.next_reneighbor = -1;
                m.stress_init(&self.liggghts_props, world.ntypes)?;
                m.stress_pre_force(false);
            }
        }
        Ok(())
    }

    /// At a reneighbouring step (FixMesh::pre_force after pre_exchange): a moving
    /// mesh's geometry recomputed from its nodes, before the walls list their atoms.
    /// An element whose centre left the box is lost: LIGGGHTS's error.
    pub(super) fn mesh_rebuilt(
        &mut self,
        domain: &crate::engine::state::system::Domain,
    ) -> Result<(), Diagnostic> {
        let (lo, hi) = (domain.lo, domain.hi);
        for f in &mut self.fixes {
            if let Some(m) = f.get_mut::<MeshSurface>() {
                if m.motion.moving() {
                    let inside = |p: &[f64; 3]| {
                        (0..3).all(|d| p[d] >= lo[d] - 1.0e-8 && p[d] < hi[d] + 1.0e-8)
                    };
                    if !m.mesh.tris.iter().all(|t| inside(&t.center)) {
                        return Err(Diagnostic::error(format!("Mesh (id {}): Mesh elements have been lost / left the domain. Please use 'boundary m m m' or scale/translate/rotate the mesh or change its dynamics", m.id)));
                    }
                    m.mesh.refresh();
                    m.motion.store_nodes(&m.mesh);
                }
            }
        }
        Ok(())
    }

    /// FixMesh::pre_force of a step without reneighbouring (decideRebuild: the next
    /// step rebuilds), and the stress module's pre_force.
    pub(super) fn mesh_pre_force(&mut self, ntimestep: i64, rebuilt: bool) {
        let skin = self.run.skin;
        for f in &mut self.fixes {
            if let Some(m) = f.get_mut::<MeshSurface>() {
                if !rebuilt && m.motion.decide_rebuild(&m.mesh, skin) {
                    m.motion.next_reneighbor = ntimestep + 1;
                }
                m.stress_pre_force(true);
            }
        }
    }

    /// FixMoveMesh::setup at its place among the fixes' setups: the velocity property
    /// exists, and the first mover of a mesh clears it.
    pub(super) fn move_mesh_setup(&mut self, k: usize) {
        let Some(mm) = self.fixes[k].get::<MoveMesh>() else {
            return;
        };
        let (id, mesh_id) = (mm.id.clone(), mm.mesh_id.clone());
        if let Some(m) = self
            .fixes
            .iter_mut()
            .find(|f| f.id == mesh_id)
            .and_then(|f| f.get_mut::<MeshSurface>())
        {
            let n = m.mesh.tris.len();
            let first = m.motion.movers.iter().any(|s| s.id == id && s.is_first);
            let v = m.motion.v_mut(n);
            if first {
                v.iter_mut().for_each(|e| *e = [[0.0; 3]; 3]);
            }
        }
    }

    /// Fix `k` when it is a mesh wall: its post_force (or setup force) with the meshes
    /// at hand; false for any other fix.
    pub(super) fn mesh_wall_post_force(
        &mut self,
        k: usize,
        atoms: &mut crate::engine::state::system::Atoms,
        setup: bool,
    ) -> bool {
        let (before, rest) = self.fixes.split_at_mut(k);
        let Some((me, after)) = rest.split_first_mut() else {
            return false;
        };
        let Some(w) = me.get_mut::<MeshWall>() else {
            return false;
        };
        w.post_force(atoms, setup, &mut MeshFixes { before, after });
        true
    }

    /// The mesh walls' lists after a rebuild.
    pub(super) fn mesh_wall_rebuild(&mut self, atoms: &crate::engine::state::system::Atoms) {
        let skin = self.run.skin;
        let keys: Vec<(i32, i32, i32)> = match &self.run.bins {
            Some(b) => (0..atoms.len()).map(|i| b.visit_key(i)).collect(),
            None => vec![(0, 0, 0); atoms.len()],
        };
        for k in 0..self.fixes.len() {
            let (before, rest) = self.fixes.split_at_mut(k);
            let Some((me, after)) = rest.split_first_mut() else {
                continue;
            };
            let bit = me.group_bit;
            if let Some(w) = me.get_mut::<MeshWall>() {
                w.rebuild(atoms, bit, skin, &keys, &mut MeshFixes { before, after });
            }
        }
    }
}

/// What `dump mesh/vtk` reads of one mesh.
pub struct MeshView<'a> {
    pub id: &'a str,
    pub tris: &'a [super::mesh::Tri],
    /// The stress module's per-element normal and shear stress.
    pub sigma: Option<(&'a [f64], &'a [f64])>,
    /// Finnie wear per element.
    pub wear: Option<&'a [f64]>,
}

impl Physics {
    /// Every `fix mesh/surface*` in fix order (DumpMesh's mesh list).
    pub fn mesh_views(&self) -> Vec<MeshView<'_>> {
        self.fixes
            .iter()
            .filter_map(|f| f.get::<MeshSurface>())
            .map(|m| MeshView {
                id: &m.id,
                tris: &m.mesh.tris,
                sigma: m
                    .stress
                    .as_ref()
                    .map(|s| (s.sigma_n.as_slice(), s.sigma_t.as_slice())),
                wear: m
                    .stress
                    .as_ref()
                    .and_then(|s| s.wear.as_ref())
                    .map(|w| w.wear.as_slice()),
            })
            .collect()
    }
}

impl Physics {
    /// The IDs of the fixes whose style starts with `mesh/surface`, in fix order (what
    /// LIGGGHTS's Modify::find_fix_style("mesh/surface", i) walks; dump mesh/stl's "all
    /// meshes").
    pub fn mesh_fix_ids(&self) -> Vec<String> {
        self.fixes
            .iter()
            .filter(|f| f.style.starts_with("mesh/surface"))
            .map(|f| f.id.clone())
            .collect()
    }

    /// The triangle mesh of mesh fix `id` (read-only, for dumps).
    pub fn mesh_of(&self, id: &str) -> Option<&crate::engine::physics::mesh::TriMesh> {
        self.fixes
            .iter()
            .find(|f| f.id == id)
            .and_then(|f| f.get::<MeshSurface>())
            .map(|m| &m.mesh)
    }
}
