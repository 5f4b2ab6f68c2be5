//! What a `fix mesh/surface` carries besides its geometry, as LIGGGHTS keeps it in the
//! mesh's properties: the node velocities (element property "v", from `fix move/mesh`
//! or `surface_vel`), the movers registered on the mesh with their reference points
//! (MeshMover::reference_point_), the node positions at the last rebuild
//! (decideRebuild), and the stress module of `fix mesh/surface/stress`
//! (mesh_module_stress.cpp): forces and torques summed per contact, per-element forces
//! and Finnie wear.

use super::{cross, dot, mag, quat_rotate, sub, TriMesh};

/// One mesh movement of a step, from a `fix move/mesh` (fix/move_mesh.rs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MeshOp {
    /// FixMesh::move by `dx`; every node's velocity gains `vel`.
    Translate { dx: [f64; 3], vel: [f64; 3] },
    /// FixMesh::rotate by `dphi` about the unit `axis` through `center` (the mover's
    /// reference point when None); node velocities gain (axis·omega) × (node − centre).
    Rotate {
        dphi: f64,
        axis: [f64; 3],
        omega: f64,
        center: Option<[f64; 3]>,
    },
}

/// A `fix move/mesh` registered on the mesh (FixMesh::fixMoveMeshes_), in order.
#[derive(Clone, Debug)]
pub struct MoverSlot {
    pub id: String,
    /// MeshMover::isFirst_: no mover was registered when it was.
    pub is_first: bool,
    /// The reference point of rotate and rotate/variable (moved by this mover and the
    /// ones registered before it, as FixMesh::move/rotate pass them on).
    pub refpt: Option<[f64; 3]>,
}

/// The stress module (MeshModuleStress).
#[derive(Clone, Debug, Default)]
pub struct Stress {
    pub f_total: [f64; 3],
    pub t_total: [f64; 3],
    pub f_old: [f64; 3],
    pub t_old: [f64; 3],
    /// final_integrate summed this step's totals (compute_vector reads them, else the
    /// previous step's).
    pub updated: bool,
    /// The torque's reference point (p_ref, frame_general: it moves with the mesh).
    pub p_ref: [f64; 3],
    /// Per element: the force of this step's contacts.
    pub f: Vec<[f64; 3]>,
    /// `wear finnie`: per-element wear and this step's increments.
    pub wear: Option<Wear>,
    /// Per element: |f·n| and |f − (f·n)n| over the area, at the last final_integrate.
    pub sigma_n: Vec<f64>,
    pub sigma_t: Vec<f64>,
}

/// MathExtraLiggghts::abs (−0 stays −0).
#[inline]
pub fn labs(x: f64) -> f64 {
    if x < 0. {
        -x
    } else {
        x
    }
}

impl Stress {
    /// MeshModuleStress::calc_total_force's per-element stresses.
    pub fn calc_sigma(&mut self, mesh: &TriMesh) {
        let n = mesh.tris.len();
        self.sigma_n.resize(n, 0.0);
        self.sigma_t.resize(n, 0.0);
        for (i, t) in mesh.tris.iter().enumerate() {
            let f = self.f.get(i).copied().unwrap_or([0.0; 3]);
            let sn = &t.surface_norm;
            let inv = 1. / t.area;
            let s = dot(&f, sn);
            let tmp = [sn[0] * s, sn[1] * s, sn[2] * s];
            let tmp = sub(&f, &tmp);
            let st = mag(&tmp);
            self.sigma_n[i] = labs(s) * inv;
            self.sigma_t[i] = labs(st) * inv;
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Wear {
    pub wear: Vec<f64>,
    pub step: Vec<f64>,
    /// k_finnie per type pair, index i·n1 + j (fix property/global).
    pub k: Vec<f64>,
    pub n1: usize,
}

/// The mesh's motion state.
#[derive(Clone, Debug, Default)]
pub struct Motion {
    pub movers: Vec<MoverSlot>,
    /// Element property "v": per element, the velocity of each node.
    pub v: Option<Vec<[[f64; 3]; 3]>>,
    /// `surface_vel` (FixMeshSurface::velFlag_).
    pub surface_vel: Option<[f64; 3]>,
    /// nodesLastRe_: nodes at the last rebuild of a moving mesh.
    pub nodes_last_re: Vec<[[f64; 3]; 3]>,
    /// FixMesh::next_reneighbor.
    pub next_reneighbor: i64,
}

impl Motion {
    pub fn new() -> Self {
        Motion {
            next_reneighbor: -1,
            ..Motion::default()
        }
    }

    /// MultiNodeMesh::isMoving.
    pub fn moving(&self) -> bool {
        !self.movers.is_empty()
    }

    /// The element property "v", created zeroed when missing.
    pub fn v_mut(&mut self, n: usize) -> &mut Vec<[[f64; 3]; 3]> {
        self.v.get_or_insert_with(|| vec![[[0.0; 3]; 3]; n])
    }

    /// storeNodePosRebuild (a moving mesh only).
    pub fn store_nodes(&mut self, mesh: &TriMesh) {
        if !self.moving() {
            return;
        }
        self.nodes_last_re = mesh.tris.iter().map(|t| t.node).collect();
    }

    /// decideRebuild: some node moved more than half the skin since the last rebuild.
    pub fn decide_rebuild(&self, mesh: &TriMesh, skin: f64) -> bool {
        if !self.moving() {
            return false;
        }
        let triggersq = 0.25 * skin * skin;
        mesh.tris.iter().zip(&self.nodes_last_re).any(|(t, old)| {
            (0..3).any(|j| {
                let d = sub(&t.node[j], &old[j]);
                d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > triggersq
            })
        })
    }
}

/// Apply the step's movement `op` of mover `who` to `mesh`, its node velocities, the
/// movers' reference points and the stress module's p_ref (FixMoveMesh::initial_integrate
/// with FixMesh::move/rotate and MeshMover::move/rotate).
pub fn apply(
    mesh: &mut TriMesh,
    motion: &mut Motion,
    stress: Option<&mut Stress>,
    who: &str,
    op: &MeshOp,
) {
    let Some(idx) = motion.movers.iter().position(|m| m.id == who) else {
        return;
    };
    let n = mesh.tris.len();
    if motion.movers[idx].is_first {
        motion.v_mut(n).iter_mut().for_each(|e| *e = [[0.0; 3]; 3]);
    }
    match *op {
        MeshOp::Translate { dx, vel } => {
            mesh.translate(dx);
            if let Some(s) = stress {
                s.p_ref = add(&s.p_ref, &dx);
            }
            for m in &mut motion.movers[idx..] {
                if let Some(r) = &mut m.refpt {
                    *r = add(r, &dx);
                }
            }
            for e in motion.v_mut(n).iter_mut() {
                for node in e.iter_mut() {
                    *node = add(node, &vel);
                }
            }
        }
        MeshOp::Rotate {
            dphi,
            axis,
            omega,
            center,
        } => {
            let Some(c) = center.or(motion.movers[idx].refpt) else {
                return;
            };
            mesh.rotate(dphi, axis, c);
            if let Some(s) = stress {
                s.p_ref = rotate_point(&s.p_ref, dphi, &axis, &c, true);
            }
            for m in &mut motion.movers[idx..] {
                if let Some(r) = &mut m.refpt {
                    // MeshMover::rotate: only a point off the centre turns
                    let tmp = sub(r, &c);
                    if dot(&tmp, &tmp) > 1e-20 * dot(r, r) {
                        *r = rotate_point(r, dphi, &axis, &c, false);
                    }
                }
            }
            let w = [axis[0] * omega, axis[1] * omega, axis[2] * omega];
            let v = motion.v_mut(n);
            for (t, e) in mesh.tris.iter().zip(v.iter_mut()) {
                for j in 0..3 {
                    let rpa = sub(&t.node[j], &c);
                    e[j] = add(&e[j], &cross(&w, &rpa));
                }
            }
        }
    }
}

#[inline]
fn add(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// A point turned by `phi` about `axis` through `c`: as the mesh's custom values
/// (`mesh`: the axis normalised again, the shift only for c ≠ 0, through −c) or as
/// MeshMover::rotate (phiToQuat of the axis as given).
fn rotate_point(p: &[f64; 3], phi: f64, axis: &[f64; 3], c: &[f64; 3], mesh: bool) -> [f64; 3] {
    let mut a = *axis;
    if mesh {
        let inv = 1. / mag(axis);
        a = [a[0] * inv, a[1] * inv, a[2] * inv];
    }
    let (s, co) = ((phi * 0.5).sin(), (phi * 0.5).cos());
    let q = [co, a[0] * s, a[1] * s, a[2] * s];
    if mesh {
        if dot(c, c) > 0. {
            let neg = [-c[0], -c[1], -c[2]];
            let t = quat_rotate(&add(p, &neg), &q);
            return add(&t, c);
        }
        return quat_rotate(p, &q);
    }
    let t = quat_rotate(&sub(p, c), &q);
    add(&t, c)
}
