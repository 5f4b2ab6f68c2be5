//! Pair styles: `pair_style granular` (granular.rs, on the one contact law of
//! [`super::contact::law`]), the classic `gran/hooke`, `gran/hooke/history`,
//! `gran/hertz/history` (classic.rs) and LIGGGHTS's `gran model hertz|hooke`
//! (liggghts/, liggghts_props.rs). The physics facade holds one [`PairStyle`] and asks
//! it through the [`Pair`] trait what the neighbour lists must keep per contact.

pub mod classic;
pub mod granular;
pub mod liggghts;
pub mod liggghts_props;

use self::classic::ClassicPair;
use self::granular::PairGranular;
use self::liggghts::PairGran;

/// What every pair style tells the neighbour-list and history machinery, the log and
/// the emitter.
pub trait Pair {
    /// (history values per contact, JKR keeps all slots, rescale transfer rule).
    fn history_layout(&self) -> (usize, bool, bool);

    /// LIGGGHTS's own contact law: the deck's runs print LIGGGHTS's log layout.
    fn is_liggghts(&self) -> bool {
        false
    }

    /// How `emit --dialect liggghts` names a LAMMPS-only style it must refuse (no
    /// LIGGGHTS equivalent with the same numbers); None for LIGGGHTS's own.
    fn lammps_only(&self) -> Option<&'static str>;
}

impl Pair for PairGranular {
    fn history_layout(&self) -> (usize, bool, bool) {
        (
            self.layout.size,
            self.layout.beyond_contact,
            self.layout.rescale,
        )
    }

    fn lammps_only(&self) -> Option<&'static str> {
        Some("pair_style granular")
    }
}

impl Pair for ClassicPair {
    fn history_layout(&self) -> (usize, bool, bool) {
        (if self.history() { 3 } else { 0 }, false, false)
    }

    fn lammps_only(&self) -> Option<&'static str> {
        Some("pair_style gran/* (LAMMPS)")
    }
}

impl Pair for PairGran {
    fn history_layout(&self) -> (usize, bool, bool) {
        (self.history_size(), false, false)
    }

    fn is_liggghts(&self) -> bool {
        true
    }

    fn lammps_only(&self) -> Option<&'static str> {
        None
    }
}

/// The pair style of a run (`pair_style none`: no value at all).
#[derive(Clone, Debug)]
pub(crate) enum PairStyle {
    Granular(PairGranular),
    Classic(ClassicPair),
    Liggghts(PairGran),
}

impl PairStyle {
    pub(crate) fn pair(&self) -> &dyn Pair {
        match self {
            PairStyle::Granular(p) => p,
            PairStyle::Classic(p) => p,
            PairStyle::Liggghts(p) => p,
        }
    }

    /// (history values per contact, JKR keeps all slots, rescale transfer rule).
    pub(crate) fn layout(&self) -> (usize, bool, bool) {
        self.pair().history_layout()
    }
}
