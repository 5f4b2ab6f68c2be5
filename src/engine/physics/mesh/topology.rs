//! The mesh topology LIGGGHTS builds at the first run setup (SurfaceMesh::buildNeighbours
//! and qualityCheck): which elements share an edge, which edges and corners take part in
//! contacts (an edge between two coplanar elements does not; of two non-coplanar ones
//! only the higher id keeps it; a corner only on the highest id around it, and not where
//! two edges through it are colinear), and the checks that stop a bad mesh.

use super::{comp_double, dot, shared_nodes, sub, Tri, TriMesh, HARD_LIMIT};

/// What the quality check found that LIGGGHTS reports.
#[derive(Debug, Default)]
pub struct Quality {
    /// Screen lines (LIGGGHTS prints them to the screen only).
    pub screen: Vec<String>,
    /// Warnings (screen and log, "WARNING: ...").
    pub warnings: Vec<String>,
}

impl TriMesh {
    /// share2Nodes + the edge numbers of shareEdge.
    fn share_edge(&self, i: usize, j: usize) -> Option<(usize, usize)> {
        let (a, b) = (&self.tris[i], &self.tris[j]);
        let d = sub(&a.center, &b.center);
        let rs = a.rbound + b.rbound;
        if dot(&d, &d) > rs * rs {
            return None;
        }
        let mut found: Vec<(usize, usize)> = Vec::new();
        'outer: for ii in 0..3 {
            for jj in 0..3 {
                if self.nodes_equal(&a.node[ii], &b.node[jj]) {
                    found.push((ii, jj));
                    if found.len() == 2 {
                        break 'outer;
                    }
                }
            }
        }
        if found.len() < 2 {
            return None;
        }
        let edge = |n1: usize, n2: usize| if n1 + n2 == 2 { 2 } else { n1.min(n2) };
        Some((edge(found[0].0, found[1].0), edge(found[0].1, found[1].1)))
    }

    fn are_coplanar(&self, a: usize, b: usize) -> bool {
        dot(&self.tris[a].surface_norm, &self.tris[b].surface_norm).abs() >= self.curvature
    }

    /// SurfaceMesh::isPlanar: every pair of neighbours coplanar (areCoplanarNeighs).
    pub fn is_planar(&self) -> bool {
        self.tris.iter().all(|t| {
            t.neighs
                .iter()
                .all(|&j| dot(&t.surface_norm, &self.tris[j].surface_norm).abs() > self.curvature)
        })
    }

    /// SurfaceMesh::areCoplanarNodeNeighs: neighbours (or sharing a node) and coplanar.
    pub fn coplanar_node_neighs(&self, a: usize, b: usize) -> bool {
        let ta = &self.tris[a];
        let neighs = ta.neighs.contains(&b);
        if !neighs && shared_nodes(self, ta, &self.tris[b]) == 0 {
            return false;
        }
        dot(&ta.surface_norm, &self.tris[b].surface_norm).abs() > self.curvature
    }

    /// coplanarNeighsOverlap: the third nodes lie on the same side of the shared edge.
    fn coplanar_overlap(&mut self, i: usize, ie: usize, j: usize, je: usize) -> bool {
        let p = self.tris[i].node[ie];
        let en = self.tris[i].edge_norm[ie];
        let vi = sub(&self.tris[i].node[(ie + 2) % 3], &p);
        let vj = sub(&self.tris[j].node[(je + 2) % 3], &p);
        if dot(&vi, &en) * dot(&vj, &en) > 0. {
            self.n_overlapping += 1;
            true
        } else {
            false
        }
    }

    fn shared_edge(&mut self, i: usize, ie: usize, j: usize, je: usize, coplanar: bool) {
        // SurfaceMesh<3,5>: five neighbours at most, the rest only counted
        for (a, b) in [(i, j), (j, i)] {
            if self.tris[a].neighs.len() < 5 {
                self.tris[a].neighs.push(b);
            } else {
                self.n_too_many += 1;
            }
        }
        if !coplanar || self.coplanar_overlap(i, ie, j, je) {
            // ids are indices: the lower id loses the edge
            let lower_i = i < j;
            self.tris[i].edge_active[ie] = !lower_i;
            self.tris[j].edge_active[je] = lower_i;
        } else {
            self.tris[i].edge_active[ie] = false;
            self.tris[j].edge_active[je] = false;
        }
    }

    /// buildNeighbours: pairs in insertion order (each element against the ones before
    /// it), then every corner. `lo`/`hi`: the box (a corner outside it keeps its flag).
    pub fn build_topology(&mut self, lo: [f64; 3], hi: [f64; 3]) {
        for t in &mut self.tris {
            t.neighs.clear();
            t.edge_active = [true; 3];
            t.corner_active = [true; 3];
        }
        self.n_overlapping = 0;
        self.n_too_many = 0;
        for i in 0..self.tris.len() {
            for j in 0..i {
                if let Some((ie, je)) = self.share_edge(i, j) {
                    let c = self.are_coplanar(i, j);
                    self.shared_edge(i, ie, j, je, c);
                }
            }
        }
        for i in 0..self.tris.len() {
            for n in 0..3 {
                self.corner(i, n, lo, hi);
            }
        }
    }

    /// handleCorner + checkNodeRecursive (walked with an explicit stack, in the same
    /// visiting order).
    fn corner(&mut self, i: usize, inode: usize, lo: [f64; 3], hi: [f64; 3]) {
        let p = self.tris[i].node[inode];
        let mut visited = vec![false; self.tris.len()];
        let mut has_node: Vec<usize> = Vec::new();
        let mut edges: Vec<[f64; 3]> = Vec::new();
        let mut ends: Vec<[f64; 3]> = Vec::new();
        let mut any_active = false;
        self.visit(
            i,
            &p,
            &mut visited,
            &mut has_node,
            &mut edges,
            &mut ends,
            &mut any_active,
        );
        // Domain::is_in_subdomain on one process (with its 1e-8 pad at the box faces)
        let inside = (0..3).all(|d| p[d] >= lo[d] - 1.0e-8 && p[d] < hi[d] + 1.0e-8);
        if !inside {
            return;
        }
        let max_id = has_node.iter().copied().max();
        let mut colinear = false;
        for a in 0..edges.len() {
            for b in a + 1..edges.len() {
                if dot(&edges[a], &edges[b]).abs() > self.curvature
                    && !self.nodes_equal(&ends[a], &ends[b])
                {
                    colinear = true;
                }
            }
        }
        self.tris[i].corner_active[inode] = !colinear && any_active && max_id == Some(i);
    }

    #[allow(clippy::too_many_arguments)]
    fn visit(
        &self,
        s: usize,
        p: &[f64; 3],
        visited: &mut [bool],
        has_node: &mut Vec<usize>,
        edges: &mut Vec<[f64; 3]>,
        ends: &mut Vec<[f64; 3]>,
        any_active: &mut bool,
    ) {
        if visited[s] {
            return;
        }
        visited[s] = true;
        let t: &Tri = &self.tris[s];
        let Some(k) =
            (0..3).find(|&k| (0..3).all(|d| comp_double(t.node[k][d], p[d], self.precision)))
        else {
            return;
        };
        has_node.push(s);
        let km = (k + 2) % 3;
        edges.push(t.edge_vec[k]);
        edges.push(t.edge_vec[km]);
        ends.push(t.node[(k + 1) % 3]);
        ends.push(t.node[km]);
        if t.edge_active[k] || t.edge_active[km] {
            *any_active = true;
        }
        for &nb in &t.neighs {
            self.visit(nb, p, visited, has_node, edges, ends, any_active);
        }
    }

    /// qualityCheck: duplicates, angles below the curvature and the hard limit, the soft
    /// limit's warning, overlapping coplanar pairs. `id` names the mesh.
    pub fn quality_check(&self, id: &str, heal: bool) -> Result<Quality, String> {
        let mut q = Quality::default();
        for i in 0..self.tris.len() {
            for j in 0..i {
                if shared_nodes(self, &self.tris[i], &self.tris[j]) == 3 {
                    q.screen.push(format!(
                        "ERROR: Mesh {id}: elements {i} and {j} (lines {} and {}) are duplicate",
                        self.tris[i].line, self.tris[j].line
                    ));
                    let words = if heal {
                        "Fix mesh: Bad mesh, cannot continue. The mesh probably reached the precision you defined. You can try re-running with a lower value for 'precision'"
                    } else {
                        "Fix mesh: Bad mesh, cannot continue. You can try re-running with 'heal auto_remove_duplicates'"
                    };
                    return Err(format!("{}\n{words}", q.screen.join("\n")));
                }
            }
        }
        for (i, t) in self.tris.iter().enumerate() {
            for n in 0..3 {
                if -t.angle_dot(n) > self.curvature {
                    let deg = self.curvature.acos() * 180. / std::f64::consts::PI;
                    let tag = if self.curvature_tolerant {
                        "WARNING:"
                    } else {
                        "ERROR"
                    };
                    q.screen.push(format!(
                        "{tag}: Mesh {id}: The minumum angle of mesh element {i} (line {}) is lower than the specified curvature. Increase mesh quality or decrease curvature (currently {deg:.6}°)",
                        t.line
                    ));
                    if !self.curvature_tolerant {
                        return Err(format!("{}\nFix mesh: Bad mesh, cannot continue. You can try setting 'curvature' to 1e-5 or lower or use 'curvature_tolerant yes'", q.screen.join("\n")));
                    }
                }
            }
        }
        if self.n_below_soft > 0 {
            q.screen.push(format!(
                "Mesh {id}: {} elements have high aspect ratio (soft limit: smallest angle > {:.6} ° required)",
                self.n_below_soft,
                super::soft_limit().acos() * 180. / std::f64::consts::PI
            ));
            q.warnings.push(
                "Fix mesh: Mesh contains highly skewed element, moving mesh (if used) will not parallelize well (./src/surface_mesh_I.h:657)".into(),
            );
        }
        let hard = self
            .tris
            .iter()
            .map(|t| (0..3).filter(|&n| -t.angle_dot(n) > HARD_LIMIT).count())
            .sum::<usize>();
        if hard > 0 {
            let deg = HARD_LIMIT.acos() * 180. / std::f64::consts::PI;
            q.screen.push(format!("Mesh {id}: {hard} mesh elements have a really unreasonably high aspect ratio (hard limit: smallest angle must be > {deg:.6} °)  "));
            return Err(format!("{}\nFix mesh: Bad mesh, cannot continue. You will need to fix or remove these element. Remedies:\n - You can use the 'element_exclusion_list' feature to remove elements with too many neighbors and elements with angles below the hard limit\n", q.screen.join("\n")));
        }
        if self.n_too_many > 0 {
            q.screen.push(format!(
                "Mesh {id}: {} mesh elements have more than 5 neighbors ",
                self.n_too_many
            ));
            return Err(format!("{}\nFix mesh: Bad mesh, cannot continue. Possibly corrupt elements with too many neighbors. Remedies:\n - You can use the 'element_exclusion_list' feature to remove elements with too many neighbors and elements with angles below the hard limit\n -  If you know what you're doing, you can alternatively also try to change the definition of SurfaceMeshBase in tri_mesh.h and recompile", q.screen.join("\n")));
        }
        if self.n_overlapping > 0 {
            q.screen.push(format!("WARNING: Mesh {id}: proc 0 has {} element pairs that are coplanar, share an edge and overlap (but are not duplicate)", self.n_overlapping));
        }
        Ok(q)
    }
}
