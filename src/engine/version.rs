//! Which LAMMPS release a run reproduces (`lmp-rs -lammps 2021|2025`), and what that
//! release computes differently, as a table of named switches.
//!
//! The engine has one implementation of each style; where two releases differ (an order
//! of floating-point operations, a formula, when something is computed) the code reads
//! a switch of [`Semantics`]. A release is one `const` of that struct, so adding another
//! (2022, 2023, 2024 are on PyPI) means one more table, its goldens and its name in
//! [`LammpsVersion`], not a fork. Each switch cites the item of
//! golden/lammps-2025/README.md that documents it.

/// A LAMMPS release lmp-rs can reproduce bit for bit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LammpsVersion {
    /// LAMMPS 29 Sep 2021 - Update 2 (Debian's `lmp`): the default.
    #[default]
    Lammps2021,
    /// LAMMPS 22 Jul 2025 - Update 4 (PyPI `lammps==2025.7.22.4.0`).
    Lammps2025,
}

impl LammpsVersion {
    /// Every release, oldest first (the `-lammps` values, in the order help lists them).
    pub const ALL: &'static [LammpsVersion] =
        &[LammpsVersion::Lammps2021, LammpsVersion::Lammps2025];

    /// The `-lammps` value: the release year.
    pub fn parse(s: &str) -> Option<LammpsVersion> {
        LammpsVersion::ALL
            .iter()
            .copied()
            .find(|v| v.name() == s || v.banner_date() == s)
    }

    /// The `-lammps` spelling.
    pub fn name(self) -> &'static str {
        match self {
            LammpsVersion::Lammps2021 => "2021",
            LammpsVersion::Lammps2025 => "2025",
        }
    }

    /// The release as LAMMPS's banner names it.
    pub fn banner_date(self) -> &'static str {
        match self {
            LammpsVersion::Lammps2021 => "29 Sep 2021 - Update 2",
            LammpsVersion::Lammps2025 => "22 Jul 2025 - Update 4",
        }
    }

    /// The table of this release's semantics.
    pub fn semantics(self) -> &'static Semantics {
        match self {
            LammpsVersion::Lammps2021 => &Semantics::LAMMPS_2021,
            LammpsVersion::Lammps2025 => &Semantics::LAMMPS_2025,
        }
    }
}

/// Hertz-family elastic force F_ne from k, contact radius a and overlap δ (2025 §1.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElasticOrder {
    /// (k·δ)·a
    OverlapFirst,
    /// (k·a)·δ
    RadiusFirst,
}

/// Tsuji normal damping prefactor η (2025 §1.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TsujiForm {
    /// α·sqrt(m_eff·k_n), k_n = k·a (Hooke: k).
    SqrtMassStiffness,
    /// sqrt(max((m_eff·F_ne)/δ, 0))·α.
    SqrtMassForceOverOverlap,
}

/// How the Tsuji α(e) polynomial is summed (2025 §1.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TsujiAlphaSum {
    /// Strictly left to right.
    LeftToRight,
    /// ((1.2728 − 4.2783e) + 11.087e²) + (−22.348e³ + 27.467e⁴), then + (−18.022e⁵ + 4.8218e⁶).
    ThreeGroups,
}

/// Viscoelastic normal damping η (2025 §1.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViscoelasticOrder {
    /// damp·(a·m_eff)
    RadiusMassFirst,
    /// (damp·m_eff)·a
    DampMassFirst,
}

/// The Coulomb cap of the tangential force and history (2025 §1.6, §1.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoulombCap {
    /// h = (−1/k)·((F_s·f)/|f| + γ v); f ← f·(F_s/|f|)
    DivideEach,
    /// s = F_s·(1/|f|); h = ((s·f) + γ v)·(−1/k); f ← s·f
    ScaleFactor,
}

/// The increment of a force-history tangential model (2025 §1.8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForceIncrement {
    /// h −= (k·v)·dt
    StiffnessVelocityFirst,
    /// h += ((−k)·dt)·v
    StiffnessDtFirst,
}

/// Marshall twisting (2025 §1.11).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TwistForm {
    /// k_tw from the scaled k_t (k·a with Mindlin), μ_tw = ((2/3)·a)·μ, cap h = (1/k_tw)·(…).
    Lammps2021,
    /// k_tw from the unscaled tangential k, μ_tw = (μ·(2/3))·a, cap h = (…)/k_tw.
    Lammps2025,
}

/// SDS rolling resistance (2025 §1.12).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollingForm {
    /// The cap writes the history, at setup too; h = (−1/k)·((F_r·f)/|f| + γ v).
    Lammps2021,
    /// The history is written back only when it is being updated; the cap is
    /// h = (((−F_r)·(1/k))·(1/|f|))·f + ((−γ)·(1/k))·v, f ← (F_r·(1/|f|))·f.
    Lammps2025,
}

/// How a contact's tangential, rolling and twisting torques reach the atoms (2025 §1.13).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TorqueAccumulation {
    /// Each term straight onto the atom: tangential, twist, roll.
    Direct,
    /// Per-contact total first (tangential, roll, twist), then added to the atom.
    PerContactRollFirst,
}

/// The JKR normal model (2025 §1.17).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JkrForm {
    /// E* = (3/4)·k; a contact holds to radsum − δ_p, δ_p = a0²/R − 2·sqrt(π γ a0/E*).
    Lammps2021,
    /// E* as mixed; a contact holds to radsum + cbrt(3π²/16)·cbrt(R·γ²/E*²), and a
    /// wall/gran/region surface is looked up at the radius alone.
    Lammps2025,
}

/// What `PairGranular::single` (compute pair/local) evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairSingle {
    /// 2021's own copy of the law (its stiffness rule, twist 0 below the limit).
    OwnCopy,
    /// The force law itself, without history update.
    SameLaw,
}

/// Which program compresses a dump whose name ends in a compression suffix (2025 §9).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DumpCompression {
    /// `.gz` and `.zst` both through `gzip -6` (2021's dump.cpp checks either suffix and
    /// opens one gzip pipe); other suffixes write plain text.
    GzipForGzZst,
    /// By suffix: gz gzip, bz2 bzip2, zst zstd, xz xz, lzma xz --format=lzma, lz4 lz4.
    ByExtension,
}

/// How the log and screen output is laid out (2025 §7): the thermo columns, the
/// `{fmt}` number formats of the messages, the neighbour-list block and the run summary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogLayout {
    /// Thermo names and values each followed by one space (`%8ld`, `%12.8g`); {fmt} 7's
    /// `{:.8}` keeps trailing zeros (`0.0050000000`).
    Lammps2021,
    /// Centred thermo names in 11 (integer) or 14 (float) columns, values `%10ld ` and
    /// `% -14.8g` joined by one space, no trailing blank after a user format; `{:.8}`
    /// prints the shortest digits (`0.005`).
    Lammps2025,
}

/// Everything one LAMMPS release computes in its own way, as named switches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Semantics {
    pub version: LammpsVersion,
    pub elastic_order: ElasticOrder,
    pub tsuji_form: TsujiForm,
    pub tsuji_alpha_sum: TsujiAlphaSum,
    pub viscoelastic_order: ViscoelasticOrder,
    pub coulomb_cap: CoulombCap,
    pub force_increment: ForceIncrement,
    pub twist_form: TwistForm,
    pub rolling_form: RollingForm,
    pub torque_accumulation: TorqueAccumulation,
    pub pair_single: PairSingle,
    /// fix pour computes nfreq at the first init with the dt of that run, rounded with
    /// lround, instead of at the fix command with the dt then in force (2025 §4).
    pub pour_nfreq_at_init: bool,
    /// `timestep` after a run while a fix pour exists is an error, even to the same value
    /// (2025 §4: FixPour::reset_dt).
    pub pour_timestep_error: bool,
    /// fix wall/gran(/region) granular follows pair granular's law with the wall as a
    /// particle of infinite radius and mass (2025 §2.4: lmp-rs's `-wall-law corrected`,
    /// with the torque at the full radius).
    pub wall_granular_model: bool,
    /// fix wall/gran(/region) hooke, hooke/history and hertz/history are parameters of
    /// the one contact law (GranularModel::define_classic_model, 2025 §2.1, §2.2): unit
    /// normal, x_γt = γt/γn, tangential `linear_nohistory`, `linear_history_classic` or
    /// `mindlin_classic` (both with the spring scaled by a), instead of 2021's own wall
    /// arithmetic on the raw del vector.
    pub wall_classic_model: bool,
    /// A wall contact touches when rsq < R² (GranSubModNormal::touch), not rsq ≤ R²; a
    /// region surface that does not touch clears its history slot (2025 §2.5).
    pub wall_touch_strict: bool,
    /// DMT's friction limit is |F_ne + 2·4πγR_eff| with the pair's own surface energy γ
    /// (GranSubModNormalDMT::set_fncrit), where 2021 read a function-wide variable that
    /// only a JKR pair sets, so 0 in a pure-DMT run (2025 §1.15).
    pub dmt_fncrit_own_cohesion: bool,
    /// pair_coeff and fix wall/gran granular refuse `damping tsuji` with dmt or jkr
    /// ("Cannot use tsuji model with a cohesive normal model", 2025 §1.16).
    pub tsuji_refuses_cohesion: bool,
    /// JKR's modulus and pull-off reach (2025 §1.17).
    pub jkr_form: JkrForm,
    /// `neigh_modify delay` when the deck does not set it (2025 §8: 10 in 2021, 0 in
    /// 2025). It changes when lists are rebuilt, so the neighbour counts in the log.
    pub neigh_delay_default: i64,
    /// create_atoms random takes `overlap D` and `maxtry N` and gives up on an atom after
    /// maxtry attempts (2025 §10; 2021 refuses the keywords and tries until one fits).
    pub create_atoms_overlap: bool,
    /// A granular pair style given before the box exists is refused (2021 adds its history
    /// fix at pair_style: "Fix command before simulation box is defined"; 2025 §11).
    pub pair_style_needs_box: bool,
    /// The log layout (2025 §7).
    pub log_layout: LogLayout,
    /// The compressor of `.gz`, `.zst`, ... dump files (2025 §9).
    pub dump_compression: DumpCompression,
    /// fix ave/chunk writes each block's total count with {fmt}'s `{}` (shortest digits,
    /// `280.00000000000006`) instead of `%g` (`280`) (2025 §12).
    pub ave_chunk_count_shortest: bool,
    /// fix deposit warns once per fix that some depositions failed, in 2025's words, where
    /// 2021 warns at each failed one (2025 §13).
    pub deposit_warn_once: bool,
    /// compute msd refuses a group whose atom count changed since the run's init ("Number
    /// of atoms in compute msd group must not change."; 2021 sums the atoms there now and
    /// divides by the old count) (2025 §14).
    pub msd_count_fixed: bool,
    /// fix deform's `volume` dimensions: 2025 gives them an edge rate (h_rate, which
    /// `remap v` adds at the periodic faces) from the step's change and takes the
    /// two-from-one square root as V·L/L/L, where 2021 leaves the rate 0 and takes
    /// V/L/L·L (2025 §15).
    pub deform_volume_rate: bool,
}

/// A switch of [`Semantics`] that changes numbers: its field name, the item of
/// golden/lammps-2025/README.md that documents it, and what it changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct SwitchInfo {
    pub name: &'static str,
    pub item: &'static str,
    pub what: &'static str,
}

/// Every switch that can change a run's numbers (the log layout only changes its text).
pub const SWITCHES: &[SwitchInfo] = &[
    sw("elastic_order", "1.1", "Hertz-family elastic force: (k·δ)·a in 2021, (k·a)·δ in 2025"),
    sw("tsuji_form", "1.2", "Tsuji damping prefactor: α·sqrt(m·k_n) in 2021, sqrt((m·F_ne)/δ)·α in 2025"),
    sw("tsuji_alpha_sum", "1.3", "Tsuji α(e) polynomial summed left to right in 2021, in three groups in 2025"),
    sw("viscoelastic_order", "1.4", "viscoelastic damping: damp·(a·m) in 2021, (damp·m)·a in 2025"),
    sw("coulomb_cap", "1.6-1.7", "Coulomb cap of the tangential force and history: divide each component (2021) or scale by F_s/|f| (2025)"),
    sw("force_increment", "1.8", "force-history increment: −(k·v)·dt in 2021, ((−k)·dt)·v in 2025"),
    sw("twist_form", "1.11", "twisting marshall: 2025 takes k_tw from the unscaled tangential k (a different torque with mindlin)"),
    sw("rolling_form", "1.12", "rolling sds: 2025 does not cap the history at setup, and caps it in another order"),
    sw("torque_accumulation", "1.13", "with rolling/twisting, 2025 sums each contact's torque first (roll before twist)"),
    sw("pair_single", "1, 6", "compute pair/local: 2021 evaluates its own copy of the law, 2025 the force law itself"),
    sw("pour_nfreq_at_init", "4", "fix pour's insertion interval: from the dt at the fix (2021) or of the first run, rounded with lround (2025)"),
    sw("pour_timestep_error", "4", "`timestep` after a run with a fix pour: allowed in 2021, an error in 2025"),
    sw("wall_granular_model", "2.4", "fix wall/gran granular: 2021's law with its bugs, or pair granular's law with the wall as a particle (2025)"),
    sw("wall_classic_model", "2.1-2.2", "fix wall/gran(/region) hooke, hooke/history, hertz/history: 2021's own wall arithmetic, or parameters of the shared granular model (2025)"),
    sw("wall_touch_strict", "2.5", "a wall contact touches at rsq < R² in 2025 (rsq ≤ R² in 2021); a region surface that stops touching clears its history"),
    sw("dmt_fncrit_own_cohesion", "1.15", "DMT's friction limit uses the pair's own surface energy in 2025 (0 in a pure-DMT run in 2021)"),
    sw("tsuji_refuses_cohesion", "1.16", "2025 refuses damping tsuji with dmt or jkr"),
    sw("jkr_form", "1.17", "JKR: 2025 uses the mixed modulus itself and a new pull-off reach (force bits and contact lifetime)"),
    sw("neigh_delay_default", "8", "neigh_modify delay when the deck sets none: 10 in 2021, 0 in 2025 (when lists are rebuilt)"),
    sw("pair_style_needs_box", "11", "a granular pair_style before create_box: refused by 2021 (its internal fix needs the box), accepted by 2025"),
    sw("msd_count_fixed", "14", "compute msd after atoms joined or left its group: 2021 divides the new sum by the init count, 2025 stops with an error"),
    sw("deposit_warn_once", "13", "fix deposit: a warning at each failed deposition (2021) or once per fix (2025)"),
    sw("ave_chunk_count_shortest", "12", "fix ave/chunk file: the total count of a block in %g (2021) or in shortest round-trip digits (2025)"),
    sw("deform_volume_rate", "15", "fix deform volume: no edge rate (2021) or one from the step's change (2025), and the two-from-one length in another order"),
    sw("create_atoms_overlap", "10", "create_atoms random: 2021 tries each atom until it fits, without overlap/maxtry; 2025 gives up after maxtry (1000) attempts and takes overlap D"),
];

const fn sw(name: &'static str, item: &'static str, what: &'static str) -> SwitchInfo {
    SwitchInfo { name, item, what }
}

impl Semantics {
    /// Whether the switch `name` ([`SWITCHES`]) has another value in `other`.
    pub fn differs_on(&self, other: &Semantics, name: &str) -> bool {
        let (a, b) = (self, other);
        match name {
            "elastic_order" => a.elastic_order != b.elastic_order,
            "tsuji_form" => a.tsuji_form != b.tsuji_form,
            "tsuji_alpha_sum" => a.tsuji_alpha_sum != b.tsuji_alpha_sum,
            "viscoelastic_order" => a.viscoelastic_order != b.viscoelastic_order,
            "coulomb_cap" => a.coulomb_cap != b.coulomb_cap,
            "force_increment" => a.force_increment != b.force_increment,
            "twist_form" => a.twist_form != b.twist_form,
            "rolling_form" => a.rolling_form != b.rolling_form,
            "torque_accumulation" => a.torque_accumulation != b.torque_accumulation,
            "pair_single" => a.pair_single != b.pair_single,
            "pour_nfreq_at_init" => a.pour_nfreq_at_init != b.pour_nfreq_at_init,
            "pour_timestep_error" => a.pour_timestep_error != b.pour_timestep_error,
            "wall_granular_model" => a.wall_granular_model != b.wall_granular_model,
            "wall_classic_model" => a.wall_classic_model != b.wall_classic_model,
            "wall_touch_strict" => a.wall_touch_strict != b.wall_touch_strict,
            "dmt_fncrit_own_cohesion" => a.dmt_fncrit_own_cohesion != b.dmt_fncrit_own_cohesion,
            "tsuji_refuses_cohesion" => a.tsuji_refuses_cohesion != b.tsuji_refuses_cohesion,
            "jkr_form" => a.jkr_form != b.jkr_form,
            "neigh_delay_default" => a.neigh_delay_default != b.neigh_delay_default,
            "create_atoms_overlap" => a.create_atoms_overlap != b.create_atoms_overlap,
            "pair_style_needs_box" => a.pair_style_needs_box != b.pair_style_needs_box,
            "ave_chunk_count_shortest" => a.ave_chunk_count_shortest != b.ave_chunk_count_shortest,
            "deposit_warn_once" => a.deposit_warn_once != b.deposit_warn_once,
            "msd_count_fixed" => a.msd_count_fixed != b.msd_count_fixed,
            "deform_volume_rate" => a.deform_volume_rate != b.deform_volume_rate,
            _ => false,
        }
    }

    /// LAMMPS 29 Sep 2021 - Update 2.
    pub const LAMMPS_2021: Semantics = Semantics {
        version: LammpsVersion::Lammps2021,
        elastic_order: ElasticOrder::OverlapFirst,
        tsuji_form: TsujiForm::SqrtMassStiffness,
        tsuji_alpha_sum: TsujiAlphaSum::LeftToRight,
        viscoelastic_order: ViscoelasticOrder::RadiusMassFirst,
        coulomb_cap: CoulombCap::DivideEach,
        force_increment: ForceIncrement::StiffnessVelocityFirst,
        twist_form: TwistForm::Lammps2021,
        rolling_form: RollingForm::Lammps2021,
        torque_accumulation: TorqueAccumulation::Direct,
        pair_single: PairSingle::OwnCopy,
        pour_nfreq_at_init: false,
        pour_timestep_error: false,
        wall_granular_model: false,
        wall_classic_model: false,
        wall_touch_strict: false,
        dmt_fncrit_own_cohesion: false,
        tsuji_refuses_cohesion: false,
        jkr_form: JkrForm::Lammps2021,
        neigh_delay_default: 10,
        create_atoms_overlap: false,
        pair_style_needs_box: true,
        log_layout: LogLayout::Lammps2021,
        dump_compression: DumpCompression::GzipForGzZst,
        ave_chunk_count_shortest: false,
        deposit_warn_once: false,
        msd_count_fixed: false,
        deform_volume_rate: false,
    };

    /// LAMMPS 22 Jul 2025 - Update 4: GranularModel and its sub-models
    /// (golden/lammps-2025/README.md).
    pub const LAMMPS_2025: Semantics = Semantics {
        version: LammpsVersion::Lammps2025,
        elastic_order: ElasticOrder::RadiusFirst,
        tsuji_form: TsujiForm::SqrtMassForceOverOverlap,
        tsuji_alpha_sum: TsujiAlphaSum::ThreeGroups,
        viscoelastic_order: ViscoelasticOrder::DampMassFirst,
        coulomb_cap: CoulombCap::ScaleFactor,
        force_increment: ForceIncrement::StiffnessDtFirst,
        twist_form: TwistForm::Lammps2025,
        rolling_form: RollingForm::Lammps2025,
        torque_accumulation: TorqueAccumulation::PerContactRollFirst,
        pair_single: PairSingle::SameLaw,
        pour_nfreq_at_init: true,
        pour_timestep_error: true,
        wall_granular_model: true,
        wall_classic_model: true,
        wall_touch_strict: true,
        dmt_fncrit_own_cohesion: true,
        tsuji_refuses_cohesion: true,
        jkr_form: JkrForm::Lammps2025,
        neigh_delay_default: 0,
        create_atoms_overlap: true,
        pair_style_needs_box: false,
        log_layout: LogLayout::Lammps2025,
        dump_compression: DumpCompression::ByExtension,
        ave_chunk_count_shortest: true,
        deposit_warn_once: true,
        msd_count_fixed: true,
        deform_volume_rate: true,
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn versions_parse_by_year() {
        assert_eq!(
            LammpsVersion::parse("2021"),
            Some(LammpsVersion::Lammps2021)
        );
        assert_eq!(
            LammpsVersion::parse("2025"),
            Some(LammpsVersion::Lammps2025)
        );
        assert_eq!(LammpsVersion::parse("2023"), None);
        assert_eq!(LammpsVersion::default(), LammpsVersion::Lammps2021);
        for v in LammpsVersion::ALL {
            assert_eq!(v.semantics().version, *v);
        }
    }

    #[test]
    fn tsuji_alpha_sums_as_each_release() {
        // 2025 §1.3: e = 0.6 is one ulp apart.
        use crate::engine::physics::contact::law::tsuji_alpha_in;
        assert_eq!(
            tsuji_alpha_in(&Semantics::LAMMPS_2021, 0.6),
            0.25327038080000047
        );
        assert_eq!(
            tsuji_alpha_in(&Semantics::LAMMPS_2025, 0.6),
            0.2532703808000005
        );
    }

    #[test]
    fn every_numeric_switch_is_listed_and_differs_between_2021_and_2025() {
        let (a, b) = (&Semantics::LAMMPS_2021, &Semantics::LAMMPS_2025);
        for s in SWITCHES {
            assert!(a.differs_on(b, s.name), "{}", s.name);
            assert!(!a.differs_on(a, s.name), "{}", s.name);
        }
        assert!(!a.differs_on(b, "no_such_switch"));
        // a switch added to Semantics needs a row here (the struct's field count)
        let fields = format!("{a:?}").matches(": ").count();
        // version, log_layout and dump_compression are not numeric switches
        assert_eq!(fields, SWITCHES.len() + 3);
    }
}
