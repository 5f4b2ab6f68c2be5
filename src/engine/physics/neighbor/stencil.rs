//! Bin stencils (`NStencilHalfBin2d/3d`, `NStencilFullBin2d/3d`): the bin offsets whose
//! atoms may be within the neighbour cutoff of an atom's bin.

/// The stencil: half (newton on: the upper half plane/space, the own bin handled by the
/// list build) or full.
pub(super) fn stencil(
    cutneighmax: f64,
    binsize: [f64; 3],
    bininv: [f64; 3],
    mbin: [i32; 3],
    dimension: usize,
    newton: bool,
) -> Vec<i32> {
    // Stencil extent and cells.
    let mut s = [0i32; 3];
    for d in 0..3 {
        s[d] = (cutneighmax * bininv[d]) as i32;
        if (s[d] as f64) * binsize[d] < cutneighmax {
            s[d] += 1;
        }
    }
    if dimension == 2 {
        s[2] = 0;
    }
    let cutsq = cutneighmax * cutneighmax;
    let bin_distance = |i: i32, j: i32, k: i32| -> f64 {
        let f = |n: i32, b: f64| -> f64 {
            if n > 0 {
                (n - 1) as f64 * b
            } else if n == 0 {
                0.0
            } else {
                (n + 1) as f64 * b
            }
        };
        let (dx, dy, dz) = (f(i, binsize[0]), f(j, binsize[1]), f(k, binsize[2]));
        dx * dx + dy * dy + dz * dz
    };
    let (mx, my) = (mbin[0], mbin[1]);
    let mut stencil = Vec::new();
    if newton {
        // Half stencil: upper half plane/space only, self bin handled separately.
        if dimension == 2 {
            for j in 0..=s[1] {
                for i in -s[0]..=s[0] {
                    if (j > 0 || (j == 0 && i > 0)) && bin_distance(i, j, 0) < cutsq {
                        stencil.push(j * mx + i);
                    }
                }
            }
        } else {
            for k in 0..=s[2] {
                for j in -s[1]..=s[1] {
                    for i in -s[0]..=s[0] {
                        if (k > 0 || j > 0 || (j == 0 && i > 0)) && bin_distance(i, j, k) < cutsq {
                            stencil.push(k * my * mx + j * mx + i);
                        }
                    }
                }
            }
        }
    } else if dimension == 2 {
        for j in -s[1]..=s[1] {
            for i in -s[0]..=s[0] {
                if bin_distance(i, j, 0) < cutsq {
                    stencil.push(j * mx + i);
                }
            }
        }
    } else {
        for k in -s[2]..=s[2] {
            for j in -s[1]..=s[1] {
                for i in -s[0]..=s[0] {
                    if bin_distance(i, j, k) < cutsq {
                        stencil.push(k * my * mx + j * mx + i);
                    }
                }
            }
        }
    }
    stencil
}
