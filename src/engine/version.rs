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
    // The log layout (2025 §7) is not a switch yet: every release writes 2021's layout.
}

impl Semantics {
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
        wall_granular_model: false,
        wall_classic_model: false,
        wall_touch_strict: false,
        dmt_fncrit_own_cohesion: false,
        tsuji_refuses_cohesion: false,
        jkr_form: JkrForm::Lammps2021,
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
        wall_granular_model: true,
        wall_classic_model: true,
        wall_touch_strict: true,
        dmt_fncrit_own_cohesion: true,
        tsuji_refuses_cohesion: true,
        jkr_form: JkrForm::Lammps2025,
    };

    /// The specialised contact kernels (physics/kernel) follow 2021's operation order for
    /// hertz(/material) + tsuji + mindlin; they are exact for a release whose switches in
    /// their remit are 2021's.
    pub fn fast_kernel_exact(&self) -> bool {
        let k = &Semantics::LAMMPS_2021;
        self.elastic_order == k.elastic_order
            && self.tsuji_form == k.tsuji_form
            && self.coulomb_cap == k.coulomb_cap
            && self.torque_accumulation == k.torque_accumulation
    }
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
    fn only_2021_runs_the_fast_kernel() {
        assert!(Semantics::LAMMPS_2021.fast_kernel_exact());
        assert!(!Semantics::LAMMPS_2025.fast_kernel_exact());
    }
}
