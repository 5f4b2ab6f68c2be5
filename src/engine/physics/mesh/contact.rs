//! A sphere against one triangle, as LIGGGHTS decides it (TriMesh::
//! resolveTriSphereContactBary and its corner, edge and face cases in tri_mesh_I.h): the
//! barycentric coordinates pick the region of the plane the centre projects into; an
//! inactive edge or corner gives no contact (LARGE_TRIMESH).

use super::{dot, sub, Tri};

const SMALL_TRIMESH: f64 = 1.0e-10;
/// LIGGGHTS's "no contact" distance.
pub const LARGE_TRIMESH: f64 = 1_000_000.0;

/// The result: the gap (distance − radius; negative when overlapping), the vector from
/// the centre to the closest point, whether it is a face contact (barysign 7), and the
/// barycentric coordinates of the closest point.
#[derive(Clone, Copy, Debug)]
pub struct TriContact {
    pub gap: f64,
    pub delta: [f64; 3],
    pub face: bool,
    pub bary: [f64; 3],
}

/// calcDist: delta = closest − centre, and the distance.
#[inline]
fn dist(p: &[f64; 3], closest: &[f64; 3], delta: &mut [f64; 3]) -> f64 {
    *delta = sub(closest, p);
    let d = [p[0] - closest[0], p[1] - closest[1], p[2] - closest[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

#[inline]
fn add_mult(a: &[f64; 3], f: f64, b: &[f64; 3]) -> [f64; 3] {
    [a[0] + f * b[0], a[1] + f * b[1], a[2] + f * b[2]]
}

/// resolveTriSphereContactBary with skip_inactive (spheres).
pub fn resolve(t: &Tri, r: f64, p: &[f64; 3], precision: f64) -> TriContact {
    let mut bary = [0.0; 3];
    let mut delta = [0.0; 3];
    let to_p = sub(p, &t.node[0]);
    // calcBaryTriCoords
    let a = dot(&to_p, &t.edge_vec[0]);
    let b = dot(&to_p, &t.edge_vec[2]);
    let c = dot(&t.edge_vec[0], &t.edge_vec[2]);
    let one_min_csqr = 1. - c * c;
    bary[1] = (a - b * c) / (t.edge_len[0] * one_min_csqr);
    bary[2] = (a * c - b) / (t.edge_len[2] * one_min_csqr);
    bary[0] = 1. - bary[1] - bary[2];
    let invlen = 1. / (2. * t.rbound);
    let lim = -precision * invlen;
    let sign = usize::from(bary[0] > lim)
        + 2 * usize::from(bary[1] > lim)
        + 4 * usize::from(bary[2] > lim);
    let d = match sign {
        1 => corner(t, 0, t.obtuse == 0, p, &mut delta, &mut bary),
        2 => corner(t, 1, t.obtuse == 1, p, &mut delta, &mut bary),
        3 => edge(t, 0, p, &mut delta, &mut bary),
        4 => corner(t, 2, t.obtuse == 2, p, &mut delta, &mut bary),
        5 => edge(t, 2, p, &mut delta, &mut bary),
        6 => edge(t, 1, p, &mut delta, &mut bary),
        7 => {
            let dn = dot(&t.surface_norm, &to_p);
            let tmp = [
                t.surface_norm[0] * dn,
                t.surface_norm[1] * dn,
                t.surface_norm[2] * dn,
            ];
            let on_plane = sub(p, &tmp);
            dist(p, &on_plane, &mut delta)
        }
        // 0: LIGGGHTS stops with "Internal error" (all three coordinates negative
        // cannot happen for a finite position); no contact here
        _ => LARGE_TRIMESH,
    };
    TriContact {
        gap: d - r,
        delta,
        face: sign == 7,
        bary,
    }
}

fn edge(t: &Tri, ie: usize, p: &[f64; 3], delta: &mut [f64; 3], bary: &mut [f64; 3]) -> f64 {
    let (ip, ipp) = ((ie + 1) % 3, (ie + 2) % 3);
    let n = &t.node;
    let to_p = sub(p, &n[ie]);
    let along = dot(&to_p, &t.edge_vec[ie]);
    if along < -SMALL_TRIMESH {
        if !t.corner_active[ie] {
            return LARGE_TRIMESH;
        }
        let d = dist(p, &n[ie], delta);
        bary[ie] = 1.;
        bary[ip] = 0.;
        bary[ipp] = 0.;
        d
    } else if along > t.edge_len[ie] + SMALL_TRIMESH {
        if !t.corner_active[ip] {
            return LARGE_TRIMESH;
        }
        let d = dist(p, &n[ip], delta);
        bary[ie] = 0.;
        bary[ip] = 1.;
        bary[ipp] = 0.;
        d
    } else {
        if !t.edge_active[ie] {
            return LARGE_TRIMESH;
        }
        let closest = add_mult(&n[ie], along, &t.edge_vec[ie]);
        let d = dist(p, &closest, delta);
        bary[ipp] = 0.;
        bary[ie] = 1. - along / t.edge_len[ie];
        bary[ip] = 1. - bary[ie];
        d
    }
}

fn corner(
    t: &Tri,
    inode: usize,
    obtuse: bool,
    p: &[f64; 3],
    delta: &mut [f64; 3],
    bary: &mut [f64; 3],
) -> f64 {
    let (ip, ipp) = ((inode + 1) % 3, (inode + 2) % 3);
    let n = &t.node[inode];
    if obtuse {
        let e = &t.edge_vec;
        let to_p = sub(p, n);
        let along = dot(&to_p, &e[ipp]);
        if along < SMALL_TRIMESH {
            if along > -t.edge_len[ipp] {
                if !t.edge_active[ipp] {
                    return LARGE_TRIMESH;
                }
                let closest = add_mult(n, along, &e[ipp]);
                bary[ip] = 0.;
                bary[inode] = 1. + along / t.edge_len[ipp];
                bary[ipp] = 1. - bary[inode];
                return dist(p, &closest, delta);
            }
            if !t.corner_active[ipp] {
                return LARGE_TRIMESH;
            }
            bary[ipp] = 1.;
            bary[inode] = 0.;
            bary[ip] = 0.;
            return dist(p, &t.node[ipp], delta);
        }
        let along = dot(&to_p, &e[inode]);
        if along > -SMALL_TRIMESH {
            if along < t.edge_len[inode] {
                if !t.edge_active[inode] {
                    return LARGE_TRIMESH;
                }
                let closest = add_mult(n, along, &e[inode]);
                bary[ipp] = 0.;
                bary[inode] = 1. - along / t.edge_len[inode];
                bary[ip] = 1. - bary[inode];
                return dist(p, &closest, delta);
            }
            if !t.corner_active[ip] {
                return LARGE_TRIMESH;
            }
            bary[ip] = 1.;
            bary[inode] = 0.;
            bary[ipp] = 0.;
            return dist(p, &t.node[ip], delta);
        }
    }
    if !t.corner_active[inode] {
        return LARGE_TRIMESH;
    }
    bary[inode] = 1.;
    bary[ip] = 0.;
    bary[ipp] = 0.;
    dist(p, n, delta)
}

/// resolveTriSphereNeighbuild: whether a sphere of radius `r` at `c` is within
/// `threshold` of the triangle (its plane, and inside each edge's slab).
pub fn near(t: &Tri, r: f64, c: &[f64; 3], threshold: f64) -> bool {
    let max_dist = r + threshold;
    let dn = dot(&sub(c, &t.center), &t.surface_norm).abs();
    if dn > max_dist {
        return false;
    }
    let dpara = max_dist * max_dist;
    for i in 0..3 {
        let d = dot(&t.edge_norm[i], &sub(c, &t.node[i]));
        if d > 0. && d * d > dpara {
            return false;
        }
    }
    true
}
