//! The contact models' names and coefficients (what `pair_coeff` and `fix wall/gran
//! granular` parse), and the conversions applied to them at parse or init time.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Normal {
    Hooke,
    Hertz,
    HertzMaterial,
    Dmt,
    Jkr,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Damping {
    Velocity,
    MassVelocity,
    Viscoelastic,
    Tsuji,
}

impl Damping {
    /// The `damping` keyword's model names, in LAMMPS's order.
    pub const NAMES: &'static [&'static str] =
        &["velocity", "mass_velocity", "viscoelastic", "tsuji"];

    pub fn from_name(name: &str) -> Option<Damping> {
        Some(match name {
            "velocity" => Damping::Velocity,
            "mass_velocity" => Damping::MassVelocity,
            "viscoelastic" => Damping::Viscoelastic,
            "tsuji" => Damping::Tsuji,
            _ => return None,
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tangential {
    LinearNoHistory,
    LinearHistory,
    Mindlin,
    MindlinRescale,
    MindlinForce,
    MindlinRescaleForce,
    /// `linear_history_classic`: LAMMPS 2025's wall hooke/history (2025 §2.2); no name
    /// of its own in a deck.
    LinearHistoryClassic,
    /// `mindlin_classic`: LAMMPS 2025's wall hertz/history (2025 §2.2).
    MindlinClassic,
}

impl Tangential {
    /// The `tangential` keyword's model names, in LAMMPS's order.
    pub const NAMES: &'static [&'static str] = &[
        "linear_nohistory",
        "linear_history",
        "mindlin",
        "mindlin_rescale",
        "mindlin/force",
        "mindlin_rescale/force",
    ];

    pub fn from_name(name: &str) -> Option<Tangential> {
        Some(match name {
            "linear_nohistory" => Tangential::LinearNoHistory,
            "linear_history" => Tangential::LinearHistory,
            "mindlin" => Tangential::Mindlin,
            "mindlin_rescale" => Tangential::MindlinRescale,
            "mindlin/force" => Tangential::MindlinForce,
            "mindlin_rescale/force" => Tangential::MindlinRescaleForce,
            _ => return None,
        })
    }

    /// The history holds a displacement (as opposed to a force).
    pub fn displacement(self) -> bool {
        matches!(
            self,
            Tangential::LinearHistory | Tangential::Mindlin | Tangential::MindlinRescale
        )
    }
    pub fn force_variant(self) -> bool {
        matches!(
            self,
            Tangential::MindlinForce | Tangential::MindlinRescaleForce
        )
    }
    pub fn rescale(self) -> bool {
        matches!(
            self,
            Tangential::MindlinRescale | Tangential::MindlinRescaleForce
        )
    }
    /// The classic wall keywords' history models under LAMMPS 2025 (2025 §2.2).
    pub fn classic(self) -> bool {
        matches!(
            self,
            Tangential::LinearHistoryClassic | Tangential::MindlinClassic
        )
    }
    pub fn mindlin(self) -> bool {
        matches!(
            self,
            Tangential::Mindlin
                | Tangential::MindlinRescale
                | Tangential::MindlinForce
                | Tangential::MindlinRescaleForce
        )
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Roll {
    None,
    Sds,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Twist {
    None,
    Marshall,
    Sds,
}

/// Coefficients of one contact model (a pair_coeff type pair, or a wall), as LAMMPS stores
/// them after parsing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairCoeff {
    pub normal: Normal,
    pub damping: Damping,
    pub tangential: Tangential,
    pub roll: Roll,
    pub twist: Twist,
    pub limit_damping: bool,
    /// `normal_coeffs[0]`: kn (hooke, hertz) or 4/3·E* (material models).
    pub kn: f64,
    /// `normal_coeffs[1]`: damping coefficient (tsuji: already converted from e, except
    /// on a 2021 wall, which converts at init).
    pub damp: f64,
    /// `normal_coeffs[3]`: surface energy (dmt, jkr).
    pub cohesion: f64,
    pub emod: f64,
    pub poiss: f64,
    /// The mixed modulus E* of a material model before the 4/3 (`Emix` of LAMMPS 2025's
    /// JKR sub-model), 0 otherwise.
    pub emix: f64,
    /// tangential_coeffs: kt (Mindlin NULL: 8·G*), x_γt, μ.
    pub kt: f64,
    pub xgammat: f64,
    pub mu: f64,
    pub roll_coeffs: [f64; 3],
    pub twist_coeffs: [f64; 3],
    /// Per-pair `cutoff` keyword, or -1.
    pub cutoff: f64,
}

/// LAMMPS `MathSpecial::powint`: binary exponentiation.
fn powint(x: f64, n: u32) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let mut nn = n;
    let mut ww = x;
    let mut yy = 1.0;
    while nn != 0 {
        if nn & 1 != 0 {
            yy *= ww;
        }
        nn >>= 1;
        ww *= ww;
    }
    yy
}

/// The 2021 Tsuji conversion of a restitution coefficient into the damping prefactor α,
/// in pair granular's evaluation order.
pub fn tsuji_alpha(cor: f64) -> f64 {
    1.2728 - 4.2783 * cor + 11.087 * (cor * cor) - 22.348 * (cor * cor * cor)
        + 27.467 * powint(cor, 4)
        - 18.022 * powint(cor, 5)
        + 4.8218 * powint(cor, 6)
}

/// The same conversion as the 2021 wall evaluates it, with pow().
pub fn tsuji_alpha_pow(cor: f64) -> f64 {
    // black_box keeps LLVM from expanding the constant powers into multiplications
    // (glibc's pow rounds differently from repeated products). GCC folds only
    // pow(x, 2) = x·x, which is exact either way.
    let p = |k: f64| cor.powf(std::hint::black_box(k));
    1.2728 - 4.2783 * cor + 11.087 * (cor * cor) - 22.348 * p(3.0) + 27.467 * p(4.0)
        - 18.022 * p(5.0)
        + 4.8218 * p(6.0)
}

pub fn mix_stiffness_e(eii: f64, ejj: f64, pii: f64, pjj: f64) -> f64 {
    1.0 / ((1.0 - pii * pii) / eii + (1.0 - pjj * pjj) / ejj)
}

pub fn mix_stiffness_g(eii: f64, ejj: f64, pii: f64, pjj: f64) -> f64 {
    1.0 / ((2.0 * (2.0 - pii) * (1.0 + pii) / eii) + (2.0 * (2.0 - pjj) * (1.0 + pjj) / ejj))
}
