//! The spatial sort of the owned atoms (`Atom::sort`).

use crate::engine::state::system::{Atoms, Domain};

/// `Atom::setup_sort_bins` + `Atom::sort`: the permutation that orders owned atoms by
/// spatial bin (bin index z·ny·nx + y·nx + x, stable within a bin). `None` when sorting is
/// a no-op (a single bin).
pub fn sort_permutation(
    atoms: &Atoms,
    domain: &Domain,
    dimension: usize,
    binsize: f64,
) -> Option<Vec<usize>> {
    if binsize <= 0.0 {
        return None;
    }
    let bininv = 1.0 / binsize;
    let lo = domain.lo;
    let hi = domain.hi;
    let mut nbin = [0i64; 3];
    for d in 0..3 {
        nbin[d] = (((hi[d] - lo[d]) * bininv) as i64).max(1);
    }
    if dimension == 2 {
        nbin[2] = 1;
    }
    let mut inv = [0.0; 3];
    for d in 0..3 {
        inv[d] = nbin[d] as f64 / (hi[d] - lo[d]);
    }
    let nbins = nbin[0] * nbin[1] * nbin[2];
    if nbins == 1 || nbins > i32::MAX as i64 {
        return None;
    }
    let n = atoms.len();
    let mut keyed: Vec<(i64, usize)> = Vec::with_capacity(n);
    for i in 0..n {
        let x = atoms.x[i];
        let mut ix = [0i64; 3];
        for d in 0..3 {
            // C's static_cast<int> truncates toward zero; then clamp into the bin range.
            let v = ((x[d] - lo[d]) * inv[d]) as i64;
            ix[d] = v.max(0).min(nbin[d] - 1);
        }
        keyed.push((ix[2] * nbin[1] * nbin[0] + ix[1] * nbin[0] + ix[0], i));
    }
    // Stable by bin; within a bin the old order (the linked lists are built in forward order).
    keyed.sort_by_key(|&(b, i)| (b, i));
    Some(keyed.into_iter().map(|(_, i)| i).collect())
}
