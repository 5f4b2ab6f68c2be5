//! Pair styles: `pair_style granular` (granular.rs, on the one contact law of
//! [`super::contact::law`]), the classic `gran/hooke`, `gran/hooke/history`,
//! `gran/hertz/history` (classic.rs) and LIGGGHTS's `gran model hertz|hooke`
//! (liggghts/, liggghts_props.rs).
//!
//! Each style implements [`Pair`] in its own file and declares there its registry rows
//! and its constructor row (`STYLES`); [`STYLES`] and [`REGISTRIES`] below join them, so
//! a new pair style is one file and one line in each list. The physics facade holds one
//! [`PairStyle`] and talks to it only through the trait.

pub mod classic;
pub mod granular;
pub mod hybrid;
pub mod liggghts;
pub mod liggghts_props;

use std::any::Any;

use crate::diag::Diagnostic;
use crate::engine::physics::contact::stability::ContactLaw;
use crate::engine::physics::kernel::{HotModel, HotState};
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::particles::{ForceAccum, Particles};
use crate::engine::state::world::World;
use crate::script::command::Command;

use self::granular::PairGranular;

/// One force evaluation: the run state's parts a pair compute reads and writes.
pub struct ForceCall<'a> {
    pub p: &'a Particles,
    pub list: &'a NeighList,
    pub hist: &'a mut [f64],
    pub touch: &'a mut [bool],
    pub dt: f64,
    pub history_update: bool,
    pub newton: bool,
    pub freeze_bit: u32,
    pub twod: bool,
    pub acc: &'a mut ForceAccum,
    /// The specialised kernel run setup chose (pair granular only), with its scratch.
    pub kernel: Option<(&'a HotModel, &'a mut HotState)>,
}

/// The compute of the half-list pair styles that take a [`ForceCall`]'s arguments as they
/// are (`gran/*` and LIGGGHTS's `gran`).
pub(crate) type HalfListCompute<P> =
    fn(&P, &Particles, &NeighList, &mut [f64], &mut [bool], f64, bool, bool, u32, &mut ForceAccum);

impl ForceCall<'_> {
    /// Runs a [`HalfListCompute`] on this call's list, history and accumulators.
    pub(crate) fn half_list<P>(&mut self, pair: &P, compute: HalfListCompute<P>) {
        compute(
            pair,
            self.p,
            self.list,
            self.hist,
            self.touch,
            self.dt,
            self.history_update,
            self.newton,
            self.freeze_bit,
            self.acc,
        )
    }
}

/// What a pair style's run init (LAMMPS `init_style` + `init_one`) reads.
pub struct PairInit<'a> {
    pub world: &'a World,
    /// LIGGGHTS's `fix property/global` tables (its materials).
    pub props: &'a liggghts_props::Props,
    /// Largest radius per type (index 0 unused) of dynamic and of frozen atoms; future
    /// fix pour particles count as dynamic.
    pub dynamic_radius: &'a [f64],
    pub frozen_radius: &'a [f64],
}

/// A pair style, as the physics facade, the neighbour-list and history machinery, the
/// stability estimate, the log and the emitter use it.
pub trait Pair: std::fmt::Debug + Send + Sync {
    /// The style's name as `pair_style` spells it (and LAMMPS's log prints it).
    fn name(&self) -> &'static str;

    /// `pair_style` re-issued with this same style (LAMMPS calls `settings` again on the
    /// existing instance, so the coefficients survive).
    fn restyle(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic>;

    /// `pair_coeff I J ...`.
    fn coeff(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic>;

    /// Run init: checks every type pair is set and returns cutsq, indexed i*(n+1)+j.
    fn init(&mut self, ctx: &PairInit) -> Result<Vec<f64>, Diagnostic>;

    /// Run init as a `pair_style hybrid` sub-style: only the type pairs with `used`
    /// (index i*(n+1)+j) must be set, and only theirs get a cutoff (LAMMPS's hybrid
    /// calls the sub-style's `init_one` for its own pairs only).
    fn init_subset(&mut self, ctx: &PairInit, used: &[bool]) -> Result<Vec<f64>, Diagnostic> {
        let _ = used;
        self.init(ctx)
    }

    /// One force evaluation over the half neighbour list.
    fn compute(&self, call: ForceCall);

    /// (history values per contact, JKR keeps all slots, rescale transfer rule).
    fn history_layout(&self) -> (usize, bool, bool);

    /// The normal law of type pair (i, j), i ≤ j, for the stability estimate.
    fn contact_law(&self, i: usize, j: usize, r_star: f64) -> Option<ContactLaw>;

    /// LIGGGHTS's own contact law: the deck's runs print LIGGGHTS's log layout.
    fn is_liggghts(&self) -> bool {
        false
    }

    /// How `emit --dialect liggghts` names a LAMMPS-only style it must refuse (no
    /// LIGGGHTS equivalent with the same numbers); None for LIGGGHTS's own.
    fn lammps_only(&self) -> Option<&'static str>;

    /// For the few callers that need one concrete style (compute pair/local, the kernel).
    fn as_any(&self) -> &dyn Any;

    /// A copy (a contact-count query initialises one without touching the run's).
    fn clone_box(&self) -> Box<dyn Pair>;
}

/// Builds a pair style from its `pair_style` command.
pub(crate) type PairNew = fn(&Command, &World) -> Result<Box<dyn Pair>, Diagnostic>;

/// Style name → constructor, joined from the rows each style file declares.
pub(crate) const STYLES: &[&[(&str, PairNew)]] = &[
    granular::STYLES,
    classic::STYLES,
    liggghts::STYLES,
    hybrid::STYLES,
];

/// The pair styles' registry rows, each declared beside its code.
pub(crate) const REGISTRIES: &[&[crate::registry::Entry]] = &[
    granular::REGISTRY,
    classic::REGISTRY,
    liggghts::REGISTRY,
    hybrid::REGISTRY,
];

/// The constructor of pair style `name`, if lmp-rs has it.
pub(crate) fn constructor(name: &str) -> Option<PairNew> {
    STYLES
        .iter()
        .flat_map(|rows| rows.iter())
        .find(|(n, _)| *n == name)
        .map(|&(_, new)| new)
}

/// The names [`constructor`] knows, in table order.
pub(crate) fn style_names() -> Vec<&'static str> {
    STYLES
        .iter()
        .flat_map(|rows| rows.iter())
        .map(|(n, _)| *n)
        .collect()
}

/// The pair style of a run (`pair_style none`: no value at all).
#[derive(Debug)]
pub(crate) struct PairStyle(pub(crate) Box<dyn Pair>);

impl Clone for PairStyle {
    fn clone(&self) -> Self {
        PairStyle(self.0.clone_box())
    }
}

impl PairStyle {
    pub(crate) fn pair(&self) -> &dyn Pair {
        self.0.as_ref()
    }

    pub(crate) fn pair_mut(&mut self) -> &mut dyn Pair {
        self.0.as_mut()
    }

    /// (history values per contact, JKR keeps all slots, rescale transfer rule).
    pub(crate) fn layout(&self) -> (usize, bool, bool) {
        self.0.history_layout()
    }

    /// The style as `pair_style granular`, for its own callers.
    pub(crate) fn granular(&self) -> Option<&PairGranular> {
        self.0.as_any().downcast_ref::<PairGranular>()
    }
}

#[cfg(test)]
mod tests {
    use super::{style_names, REGISTRIES};
    use crate::registry::Kind;

    /// Every pair style row has a constructor and every constructor a row ("none" is
    /// the facade's own: no pair style at all).
    #[test]
    fn every_row_is_dispatched_and_every_style_has_a_row() {
        let mut rows: Vec<&str> = REGISTRIES
            .iter()
            .flat_map(|r| r.iter())
            .filter(|e| e.kind == Kind::PairStyle)
            .map(|e| e.name)
            .collect();
        let mut names = style_names();
        rows.sort_unstable();
        names.sort_unstable();
        assert_eq!(rows, names);
    }

    /// The rows here are the registry's.
    #[test]
    fn rows_are_in_the_registry() {
        for row in REGISTRIES.iter().flat_map(|r| r.iter()) {
            assert!(
                crate::registry::find(row.kind, row.name).is_some(),
                "{} is not in the registry",
                row.name
            );
        }
    }
}
