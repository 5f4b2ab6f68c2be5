//! LIGGGHTS's triangle surface mesh (multi_node_mesh, surface_mesh, tri_mesh): the
//! elements as `fix mesh/surface` builds them from an STL file (degenerate triangles
//! dropped, duplicates with `heal auto_remove_duplicates`), `move`/`scale`/`rotate`,
//! the per-element geometry (edge vectors and lengths, normals, obtuse corner, bounding
//! sphere), the topology (topology.rs: neighbours, active edges and corners, quality
//! checks) and the sphere contact (contact.rs). All in LIGGGHTS's arithmetic order.

pub mod contact;
pub mod motion;
pub mod topology;

/// LIGGGHTS's default node precision (multi_node_mesh.h EPSILON_PRECISION).
pub const PRECISION: f64 = 1e-8;
/// The default curvature: cos of the largest angle still coplanar (1 − EPSILON_CURVATURE).
pub const CURVATURE: f64 = 1.0 - 0.00001;
/// cos(0.5°): the soft limit on the smallest angle of an element.
fn soft_limit() -> f64 {
    (0.5 * std::f64::consts::PI / 180.0).cos()
}
/// The hard limit (minAngle_hardLimit_).
const HARD_LIMIT: f64 = 0.9999995;

#[inline]
pub(crate) fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
pub(crate) fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
#[inline]
pub(crate) fn mag(a: &[f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}
#[inline]
pub(crate) fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
/// vectorScalarDiv3D: a multiplication by 1/s.
#[inline]
fn div(a: &mut [f64; 3], s: f64) {
    let inv = 1. / s;
    a[0] *= inv;
    a[1] *= inv;
    a[2] *= inv;
}

/// MathExtraLiggghts::compDouble.
#[inline]
pub(crate) fn comp_double(a: f64, b: f64, prec: f64) -> bool {
    if a == b {
        return true;
    }
    if b == 0.0 {
        return a < prec && a > -prec;
    }
    let x = a - b;
    x < prec && x > -prec
}

/// One triangle with the properties LIGGGHTS keeps per element.
#[derive(Clone, Debug, PartialEq)]
pub struct Tri {
    pub node: [[f64; 3]; 3],
    pub center: [f64; 3],
    pub rbound: f64,
    /// The element's line (ASCII STL) or facet number (binary).
    pub line: usize,
    pub edge_len: [f64; 3],
    pub edge_vec: [[f64; 3]; 3],
    pub edge_norm: [[f64; 3]; 3],
    pub surface_norm: [f64; 3],
    /// LIGGGHTS's obtuseAngleIndex: set by the last node checked, so only node 2 counts
    /// (SurfaceMesh::calcObtuseAngleIndex overwrites it for every node); −1 for none.
    pub obtuse: i32,
    pub neighs: Vec<usize>,
    pub edge_active: [bool; 3],
    pub corner_active: [bool; 3],
    /// TriMesh::calcArea at the last recalculation (not turned with the mesh).
    pub area: f64,
}

/// A surface mesh; element ids are the indices (LIGGGHTS numbers them from 0 in file
/// order, and a serial run keeps that order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    pub tris: Vec<Tri>,
    pub precision: f64,
    pub curvature: f64,
    pub curvature_tolerant: bool,
    /// Elements below the soft angle limit when they were added.
    pub n_below_soft: usize,
    /// Element pairs coplanar, sharing an edge and overlapping (topology).
    pub n_overlapping: usize,
    /// Neighbours beyond the five an element keeps (topology).
    pub n_too_many: usize,
}

impl TriMesh {
    pub fn new() -> Self {
        TriMesh {
            precision: PRECISION,
            curvature: CURVATURE,
            ..TriMesh::default()
        }
    }

    fn nodes_equal(&self, a: &[f64; 3], b: &[f64; 3]) -> bool {
        (0..3).all(|d| comp_double(a[d], b[d], self.precision))
    }

    /// MultiNodeMesh::addElement + SurfaceMesh::calcSurfPropertiesOfNewElement: false
    /// when the element is dropped (two equal nodes, or a duplicate with `dedup`).
    pub fn add(&mut self, node: [[f64; 3]; 3], line: usize, dedup: bool) -> bool {
        if self.nodes_equal(&node[0], &node[1])
            || self.nodes_equal(&node[1], &node[2])
            || self.nodes_equal(&node[0], &node[2])
        {
            return false;
        }
        let mut center = [0.0; 3];
        for n in &node {
            center = [n[0] + center[0], n[1] + center[1], n[2] + center[2]];
        }
        div(&mut center, 3.0);
        let mut rbound = 0.0f64;
        for n in &node {
            rbound = rbound.max(mag(&sub(&center, n)));
        }
        let mut t = Tri {
            node,
            center,
            rbound,
            line,
            edge_len: [0.0; 3],
            edge_vec: [[0.0; 3]; 3],
            edge_norm: [[0.0; 3]; 3],
            surface_norm: [0.0; 3],
            obtuse: -1,
            neighs: Vec::new(),
            edge_active: [true; 3],
            corner_active: [true; 3],
            area: 0.0,
        };
        if dedup && self.tris.iter().any(|o| shared_nodes(self, o, &t) == 3) {
            return false;
        }
        t.calc_props();
        let soft = soft_limit();
        let small = (0..3).any(|i| -t.angle_dot(i) > soft);
        if small {
            self.n_below_soft += 1;
        }
        self.tris.push(t);
        true
    }

    /// MultiNodeMesh::move (incremental): nodes and centres.
    pub fn translate(&mut self, v: [f64; 3]) {
        for t in &mut self.tris {
            for n in &mut t.node {
                *n = [n[0] + v[0], n[1] + v[1], n[2] + v[2]];
            }
            t.center = [t.center[0] + v[0], t.center[1] + v[1], t.center[2] + v[2]];
        }
    }

    /// MultiNodeMesh::scale: nodes, centres and bounding radii.
    pub fn scale(&mut self, f: f64) {
        for t in &mut self.tris {
            let mut c = [0.0; 3];
            for n in &mut t.node {
                *n = [n[0] * f, n[1] * f, n[2] * f];
                c = [n[0] + c[0], n[1] + c[1], n[2] + c[2]];
            }
            div(&mut c, 3.0);
            t.center = c;
            let mut rb = 0.0f64;
            for n in &t.node {
                rb = rb.max(mag(&sub(&c, n)));
            }
            t.rbound = rb;
        }
    }

    /// FixMesh::rotateMesh: `angle` in degrees about `axis` through the origin (LIGGGHTS
    /// converts with 3.14159265, not π); the bounding radii are kept.
    pub fn rotate_deg(&mut self, axis: [f64; 3], angle: f64) {
        #[allow(clippy::approx_constant)]
        let phi = angle * 3.14159265 / 180.0;
        self.rotate(phi, axis, [0.0; 3]);
    }

    /// MultiNodeMesh::rotate(dAngle, axis, p) as TrackingMesh does it: the nodes turned
    /// by `phi` (radians) about `axis` through `p`, the centres recomputed, and the
    /// element vectors that are not rotation invariant (edge vectors, edge normals,
    /// surface normal) turned by the same quaternion; LIGGGHTS recomputes them from
    /// the nodes only at the next reneighbouring of a moving mesh.
    pub fn rotate(&mut self, phi: f64, axis: [f64; 3], p: [f64; 3]) {
        let mut a = axis;
        div(&mut a, mag(&axis));
        let (s, c) = ((phi * 0.5).sin(), (phi * 0.5).cos());
        let q = [c, a[0] * s, a[1] * s, a[2] * s];
        let trans = dot(&p, &p) > 0.;
        for t in &mut self.tris {
            let mut ctr = [0.0; 3];
            for n in &mut t.node {
                if trans {
                    *n = sub(n, &p);
                }
                *n = quat_rotate(n, &q);
                if trans {
                    *n = [n[0] + p[0], n[1] + p[1], n[2] + p[2]];
                }
                ctr = [n[0] + ctr[0], n[1] + ctr[1], n[2] + ctr[2]];
            }
            div(&mut ctr, 3.0);
            t.center = ctr;
            for j in 0..3 {
                t.edge_vec[j] = quat_rotate(&t.edge_vec[j], &q);
                t.edge_norm[j] = quat_rotate(&t.edge_norm[j], &q);
            }
            t.surface_norm = quat_rotate(&t.surface_norm, &q);
        }
    }

    /// The extreme coordinates over every node component (node_.max_scalar/min_scalar).
    pub fn span(&self) -> f64 {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for x in self.tris.iter().flat_map(|t| t.node.iter().flatten()) {
            lo = lo.min(*x);
            hi = hi.max(*x);
        }
        hi - lo
    }

    /// Recompute every element's geometry from its nodes (recalcLocalSurfProperties).
    pub fn refresh(&mut self) {
        for t in &mut self.tris {
            t.calc_props();
        }
    }

    /// Center of mass of the element centres (MultiNodeMesh::center_of_mass).
    pub fn center_of_mass(&self) -> [f64; 3] {
        let mut c = [0.0; 3];
        for t in &self.tris {
            c = [c[0] + t.center[0], c[1] + t.center[1], c[2] + t.center[2]];
        }
        div(&mut c, self.tris.len() as f64);
        c
    }
}

/// nSharedNodes between `a` and `b` (0 when their bounding spheres are apart).
pub(crate) fn shared_nodes(m: &TriMesh, a: &Tri, b: &Tri) -> usize {
    let d = sub(&a.center, &b.center);
    let rs = a.rbound + b.rbound;
    if dot(&d, &d) > rs * rs {
        return 0;
    }
    let mut n = 0;
    for i in 0..3 {
        for j in 0..3 {
            if m.nodes_equal(&a.node[i], &b.node[j]) {
                n += 1;
            }
        }
    }
    n
}

/// MathExtraLiggghts::vec_quat_rotate: q·(0,v)·q̄ with LAMMPS's quatquat.
pub(crate) fn quat_rotate(v: &[f64; 3], q: &[f64; 4]) -> [f64; 3] {
    let vq = [0.0, v[0], v[1], v[2]];
    let qc = [q[0], -q[1], -q[2], -q[3]];
    let t = quatquat(q, &vq);
    let r = quatquat(&t, &qc);
    [r[1], r[2], r[3]]
}

fn quatquat(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + b[0] * a[1] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] + b[0] * a[2] + a[3] * b[1] - a[1] * b[3],
        a[0] * b[3] + b[0] * a[3] + a[1] * b[2] - a[2] * b[1],
    ]
}

impl Tri {
    /// edgeVec[i]·edgeVec[i−1]: minus the cosine of the angle at node i.
    pub(crate) fn angle_dot(&self, i: usize) -> f64 {
        dot(&self.edge_vec[i], &self.edge_vec[(i + 2) % 3])
    }

    /// calcEdgeVecLen, calcSurfaceNorm, calcEdgeNormals, calcObtuseAngleIndex.
    fn calc_props(&mut self) {
        for i in 0..3 {
            let mut v = sub(&self.node[(i + 1) % 3], &self.node[i]);
            let l = mag(&v);
            div(&mut v, l);
            self.edge_vec[i] = v;
            self.edge_len[i] = l;
        }
        let e = &self.edge_vec;
        let mut n = cross(&e[0], &e[1]);
        // LIGGGHTS's fallbacks for (nearly) degenerate elements
        let t1 = [1.1233, 2.123231, -3.3343434];
        let t2 = [1.1233, -2.123231, 3.3343434];
        let tries = [
            (e[1], e[2]),
            (e[2], e[0]),
            (e[0], t1),
            (e[1], t1),
            (e[0], t2),
            (e[1], t2),
        ];
        for (a, b) in tries {
            if mag(&n) >= 1e-15 {
                break;
            }
            n = cross(&a, &b);
        }
        let m = mag(&n);
        div(&mut n, m);
        self.surface_norm = n;
        for i in 0..3 {
            let mut en = cross(&self.edge_vec[i], &self.surface_norm);
            if mag(&en) < 1e-15 {
                en = self.edge_vec[(i + 1) % 3];
            } else {
                let m = mag(&en);
                div(&mut en, m);
            }
            self.edge_norm[i] = en;
        }
        self.obtuse = if self.angle_dot(2) > 0. { 2 } else { -1 };
        let c = cross(&self.edge_vec[0], &self.edge_vec[1]);
        self.area = 0.5 * mag(&c) * self.edge_len[0] * self.edge_len[1];
    }
}
