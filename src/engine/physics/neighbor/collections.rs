//! The atom collections of `neighbor ... multi` (LAMMPS 2021's `Neighbor::init` and
//! `build_collection`): which collection each atom belongs to and the cutoff between two
//! collections, from the types (`neigh_modify collection/type`, or one collection per
//! type by default) or from size intervals (`neigh_modify collection/interval`).

use super::NeighborError;

/// How `neigh_modify` asked for the collections.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum CollectionSpec {
    /// One collection per atom type (LAMMPS's default).
    #[default]
    ByType,
    /// `collection/type N list...`: the collection of each type, index = type (0 unused).
    Types(Vec<usize>),
    /// `collection/interval N cut1 ... cutN`: the upper self-interaction cutoff of each
    /// collection, ascending.
    Interval(Vec<f64>),
}

impl CollectionSpec {
    /// The number of collections once the box has `ntypes` types.
    pub fn count(&self, ntypes: usize) -> usize {
        match self {
            CollectionSpec::ByType => ntypes,
            CollectionSpec::Types(map) => map.iter().skip(1).map(|c| c + 1).max().unwrap_or(0),
            CollectionSpec::Interval(cuts) => cuts.len(),
        }
    }
}

/// The collections of one run: the per-atom rule and the collection-pair cutoffs.
#[derive(Clone, Debug, PartialEq)]
pub struct Collections {
    n: usize,
    /// cutcollectionsq, n×n row-major.
    cutsq: Vec<f64>,
    /// The collection of each type (index = type), or None when by size.
    by_type: Option<Vec<usize>>,
    /// Interval upper cutoffs (by size: an atom's self-interaction range is its diameter,
    /// as the granular pair styles' `atom2cut` say).
    cuts: Vec<f64>,
}

impl Collections {
    /// `Neighbor::init`'s collection cutoffs. `cutneighsq` is per type pair, index
    /// i*(ntypes+1)+j. `finite`: the pair's cutoff follows the atom sizes (every granular
    /// style lmp-rs has: its range between radii r1, r2 is r1 + r2).
    pub fn new(
        spec: &CollectionSpec,
        ntypes: usize,
        cutneighsq: &[f64],
        skin: f64,
        finite: bool,
    ) -> Result<Self, NeighborError> {
        let cn = |i: usize, j: usize| cutneighsq.get(i * (ntypes + 1) + j).copied().unwrap_or(0.0);
        let by_types = |map: Vec<usize>, n: usize| {
            let mut cutsq = vec![0.0; n * n];
            for i in 1..=ntypes {
                for j in 1..=ntypes {
                    let (ci, cj) = (map[i], map[j]);
                    if cn(i, j) > cutsq[ci * n + cj] {
                        cutsq[ci * n + cj] = cn(i, j);
                        cutsq[cj * n + ci] = cn(i, j);
                    }
                }
            }
            Collections {
                n,
                cutsq,
                by_type: Some(map),
                cuts: Vec::new(),
            }
        };
        match spec {
            CollectionSpec::ByType => Ok(by_types(
                (0..=ntypes).map(|t| t.max(1) - 1).collect(),
                ntypes,
            )),
            CollectionSpec::Types(map) => {
                if map.len() != ntypes + 1 {
                    return Err("Type missing in collection/type commnd".into());
                }
                Ok(by_types(map.clone(), spec.count(ntypes)))
            }
            CollectionSpec::Interval(cuts) if finite => {
                let n = cuts.len();
                let mut cutsq = vec![0.0; n * n];
                for i in 0..n {
                    for j in 0..n {
                        let c = cuts[i] * 0.5 + cuts[j] * 0.5 + skin;
                        cutsq[i * n + j] = c * c;
                    }
                }
                Ok(Collections {
                    n,
                    cutsq,
                    by_type: None,
                    cuts: cuts.clone(),
                })
            }
            CollectionSpec::Interval(cuts) => {
                // point particles: each type goes to the first interval that holds its
                // own pair cutoff
                let mut map = vec![0; ntypes + 1];
                for (t, slot) in map.iter_mut().enumerate().skip(1) {
                    let own = cn(t, t).sqrt() - skin;
                    *slot = cuts
                        .iter()
                        .position(|&c| c >= own)
                        .ok_or("Pair cutoff exceeds interval cutoffs for multi")?;
                }
                Ok(by_types(map, cuts.len()))
            }
        }
    }

    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// cutcollectionsq[i][j].
    #[inline(always)]
    pub fn cutsq(&self, i: usize, j: usize) -> f64 {
        self.cutsq[i * self.n + j]
    }

    /// The collection of an atom of this type and radius.
    #[inline]
    pub fn of(&self, type_: usize, radius: f64) -> Result<usize, NeighborError> {
        match &self.by_type {
            Some(map) => map
                .get(type_)
                .copied()
                .ok_or_else(|| "Atom type out of range for neighbor multi".into()),
            None => {
                let cut = radius * 2.0;
                self.cuts
                    .iter()
                    .position(|&c| c >= cut)
                    .ok_or_else(|| "Atom cutoff exceeds interval cutoffs for multi".into())
            }
        }
    }

    /// `CommBrick::setup`'s ghost cutoff of each collection under `comm_modify mode
    /// multi`: the largest cutoff to any collection (with `reduce/multi`, to collections
    /// no larger than itself), or the user's `cutoff/multi` where larger.
    pub fn ghost_cutoffs(&self, user: Option<&[f64]>, reduce: bool) -> Vec<f64> {
        (0..self.n)
            .map(|i| {
                let mut c = user.and_then(|u| u.get(i).copied()).unwrap_or(0.0);
                for j in 0..self.n {
                    if reduce && self.cutsq(j, j) > self.cutsq(i, i) {
                        continue;
                    }
                    c = c.max(self.cutsq(i, j).sqrt());
                }
                c
            })
            .collect()
    }
}
