//! `create_atoms T random N seed region-ID|NULL [overlap D] [maxtry N]`
//! (create_atoms.cpp `add_random`): N positions drawn with LAMMPS's Park–Miller generator,
//! three draws per attempt (x, y, z, in that order, z drawn even in 2-d), each attempt
//! kept if inside the region; LAMMPS 2025's `overlap D` also rejects an attempt closer
//! than D (nearest periodic image) to an atom that exists or was just made, and 2025
//! gives up on an atom after `maxtry` attempts (default 1000) with a warning. 2021 has
//! neither keyword and tries until one fits.

use crate::diag::Diagnostic;
use crate::engine::geometry::region::Region;
use crate::engine::setup::args::err_at;
use crate::engine::setup::random_park::RanPark;
use crate::engine::state::system::{Atoms, Domain};
use crate::script::command::Word;

/// LAMMPS's attempts per atom when `maxtry` is not given.
pub(crate) const DEFAULT_MAXTRY: usize = 1000;

/// Attempts lmp-rs makes for one atom without `maxtry` before it gives up (LAMMPS 2021
/// would loop for ever on a region the box cannot reach).
const HOPELESS: usize = 100_000_000;

/// What the `random` style asks for.
#[derive(Clone, Debug)]
pub(crate) struct Random {
    pub n: usize,
    pub seed: i32,
    /// Index into the engine's regions.
    pub region: Option<usize>,
    /// `overlap D` (LAMMPS 2025).
    pub overlap: Option<f64>,
    /// `maxtry N`: attempts per atom (default 1000), rejections by the region included.
    pub maxtry: usize,
    /// The release bounds the attempts (LAMMPS 2025); 2021 tries until one fits.
    pub bounded: bool,
}

/// One new atom: its position and type.
pub(crate) type Site = ([f64; 3], usize);

impl Random {
    /// The new atoms, in creation order, and the number LAMMPS 2025 could not place.
    pub(crate) fn sites(
        &self,
        domain: &Domain,
        region: Option<&Region>,
        atoms: &Atoms,
        ntype: usize,
        style_w: &Word,
    ) -> Result<(Vec<Site>, usize), Diagnostic> {
        let mut rng = RanPark::new(self.seed);
        // warm-up: consecutive seeds must not give correlated first positions
        for _ in 0..30 {
            rng.uniform();
        }
        let (mut lo, mut hi) = (domain.lo, domain.hi);
        let zmid = lo[2] + 0.5 * (hi[2] - lo[2]);
        if let Some((rlo, rhi)) = region.and_then(|r| r.extent()) {
            for k in 0..3 {
                lo[k] = lo[k].max(rlo[k]);
                hi[k] = hi[k].min(rhi[k]);
            }
        }
        if (0..3).any(|k| lo[k] > hi[k]) {
            return Err(err_at(
                style_w,
                "No overlap of box and region for create_atoms",
            ));
        }
        let twod = domain.dimension == 2;
        let limit = self.overlap.map(|d| d * d);
        let mut out: Vec<Site> = Vec::with_capacity(self.n);
        let mut failed = 0;
        for _ in 0..self.n {
            let tries = if self.bounded { self.maxtry } else { HOPELESS };
            let mut placed = None;
            for _ in 0..tries {
                let mut x = [
                    lo[0] + rng.uniform() * (hi[0] - lo[0]),
                    lo[1] + rng.uniform() * (hi[1] - lo[1]),
                    lo[2] + rng.uniform() * (hi[2] - lo[2]),
                ];
                if twod {
                    x[2] = zmid;
                }
                if region.is_some_and(|r| !r.matches(x)) {
                    continue;
                }
                if let Some(d2) = limit {
                    let near = |y: &[f64; 3]| min_image_rsq(domain, x, *y) < d2;
                    if atoms.x.iter().any(near) || out.iter().any(|(y, _)| near(y)) {
                        continue;
                    }
                }
                placed = Some(x);
                break;
            }
            match placed {
                // one process: the whole box is its sub-domain
                Some(x) if (0..3).all(|k| x[k] >= domain.lo[k] && x[k] < domain.hi[k]) => {
                    out.push((x, ntype));
                }
                Some(_) => {}
                None if self.bounded => failed += 1,
                None => {
                    return Err(err_at(
                        style_w,
                        "create_atoms random: no position inside the region after 1e8 attempts",
                    ))
                }
            }
        }
        Ok((out, failed))
    }
}

/// Squared distance of a and b, the nearest periodic image on periodic axes
/// (LAMMPS `Domain::minimum_image`).
fn min_image_rsq(d: &Domain, a: [f64; 3], b: [f64; 3]) -> f64 {
    let mut rsq = 0.0;
    for k in 0..3 {
        let mut del = a[k] - b[k];
        if d.periodic(k) {
            let len = d.len(k);
            if del.abs() > 0.5 * len {
                if del < 0.0 {
                    del += len;
                } else {
                    del -= len;
                }
            }
        }
        rsq += del * del;
    }
    rsq
}
