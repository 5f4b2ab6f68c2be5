//! The physics side's door to LIGGGHTS's meshes (fix/mesh_surface.rs, mesh/): defining
//! `fix mesh/surface` and its first run setup (topology, checks, messages), which the
//! mesh walls (pair/liggghts/wall_mesh.rs) read at their init.

use super::fix::mesh_surface::MeshSurface;
use super::fix::Fix;
use super::Physics;
use crate::diag::Diagnostic;
use crate::engine::setup::args;
use crate::engine::state::world::World;
use crate::script::command::Command;

/// A run-setup note that goes to the screen only (LIGGGHTS prints the mesh lines with
/// `fprintf(screen, ...)`); run.rs strips it.
pub const SCREEN_ONLY: &str = "\u{1}screen:";

/// The mesh styles defined through [`Physics::fix_mesh_surface`].
pub const STYLES: &[&str] = &["mesh/surface", "mesh/surface/planar"];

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
