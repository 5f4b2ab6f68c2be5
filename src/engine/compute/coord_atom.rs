//! `compute ID group coord/atom cutoff Rc [group g2] [typeN ...]`: for each atom of the
//! group, the number of atoms closer than Rc (compute_coord_atom.cpp, LAMMPS 2021), from
//! an occasional full neighbour list built at output time. With type ranges it is a
//! per-atom array, one column per range; like LAMMPS that form ignores `group g2`.

use super::{compute_style_any, ComputeStyle, Invocation, StyleArgs};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{bounds, err_at, parse_f64};
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Compute as K, Support::Partial};

pub(crate) const REGISTRY: &[Entry] = &[e(
    "coord/atom",
    K,
    Partial,
    "cutoff Rc, group g2, type ranges (a per-atom array); no orientorder",
)];

#[derive(Clone, Debug)]
pub(crate) struct CoordAtom {
    cutoff: f64,
    /// `group g2` (None: all).
    group2: Option<String>,
    /// Type ranges, one per column.
    ranges: Vec<(usize, usize)>,
    /// The size of the full list at the last evaluation (the run summary's FullNghs).
    pub(crate) full_neighs: Option<usize>,
}

pub(super) fn parse(engine: &Engine, a: &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic> {
    let illegal = |w| err_at(w, "Illegal compute coord/atom command");
    let args = a.args;
    if args.len() < 2 {
        return Err(illegal(args.first().unwrap_or(a.style_w)));
    }
    match args[0].text.as_str() {
        "cutoff" => {}
        "orientorder" => {
            return Err(err_at(
                &args[0],
                "compute coord/atom orientorder is not supported by lmp-rs yet",
            ))
        }
        _ => return Err(err_at(&args[0], "Invalid cstyle in compute coord/atom")),
    }
    let cutoff = parse_f64(&args[1])?;
    let mut i = 2;
    let mut group2 = None;
    if args.len() > 3 && args[2].text == "group" {
        let g = &args[3];
        if engine.world.group_bit(&g.text).is_none() {
            return Err(err_at(g, "Compute coord/atom group2 ID does not exist"));
        }
        group2 = Some(g.text.clone());
        i = 4;
    }
    let ntypes = engine.world.ntypes.max(1);
    let mut ranges = Vec::new();
    for w in &args[i..] {
        let (lo, hi) = bounds(w, 1, ntypes as i64)?;
        if lo > hi {
            return Err(illegal(w));
        }
        ranges.push((lo as usize, hi as usize));
    }
    if ranges.is_empty() {
        ranges.push((1, ntypes));
    }
    Ok(Box::new(CoordAtom {
        cutoff,
        group2,
        ranges,
        full_neighs: None,
    }))
}

impl ComputeStyle for CoordAtom {
    fn name(&self) -> &'static str {
        "coord/atom"
    }
    fn peratom_cols(&self) -> Option<usize> {
        Some(if self.ranges.len() == 1 {
            0
        } else {
            self.ranges.len()
        })
    }
    fn occasional_list(&self) -> bool {
        true
    }
    fn full_list(&self) -> bool {
        true
    }
    fn full_neighs(&self) -> Option<usize> {
        self.full_neighs
    }
    fn peratom(
        &self,
        engine: &mut Engine,
        at: Invocation,
        col: usize,
    ) -> Result<Option<Vec<f64>>, Diagnostic> {
        let jgroup = match (&self.group2, self.ranges.len()) {
            (_, n) if n > 1 => None,
            (None, _) => Some(engine.group_bit_of("all")?),
            (Some(g), _) => Some(engine.group_bit_of(g)?),
        };
        let (mut cols, full) = engine.physics.coord_counts_by_type(
            &engine.world,
            self.cutoff,
            at.bit,
            jgroup,
            &self.ranges,
        )?;
        if let Some(c) = engine.computes[at.idx]
            .style
            .as_any_mut()
            .downcast_mut::<CoordAtom>()
        {
            c.full_neighs = Some(full);
        }
        let k = col.saturating_sub(1).min(cols.len().saturating_sub(1));
        Ok(Some(std::mem::take(&mut cols[k])))
    }
    compute_style_any!();
}

impl Engine {
    /// The coord/atom computes' init checks (LAMMPS makes them before the run's output).
    pub(crate) fn check_coord_computes(&self) -> Result<(), Diagnostic> {
        for c in &self.computes {
            if let Some(ca) = c.get::<CoordAtom>() {
                self.physics.coord_cutoff_check(ca.cutoff)?;
            }
        }
        Ok(())
    }
}
