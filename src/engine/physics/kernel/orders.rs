//! The release-dependent operation orders the specialised kernels follow, as a type
//! parameter: each instance is a set of values of the [`Semantics`] switches that touch
//! hertz(/material) + tsuji + mindlin, and the kernels are monomorphised per instance, so
//! a run picks its arithmetic once (in [`HotModel::detect`](super::HotModel::detect)) and
//! the inner loops test no switch.
//!
//! The switches in the kernels' remit are [`ElasticOrder`] (2025 §1.1), [`TsujiForm`]
//! (§1.2) and [`CoulombCap`] (§1.6). The others cannot change the kernels' bits:
//! `tsuji_alpha_sum` (§1.3) acts once, on the stored coefficient; `force_increment`
//! (§1.8) only in the force-history tangential models, not `mindlin`; twisting,
//! rolling and viscoelastic damping are not in the model; and `torque_accumulation`
//! (§1.13) is bitwise the same without rolling and twisting (τ + (−(n×f)·d) is
//! τ − d·(n×f) exactly). A release whose three switches match no instance takes the
//! general law.

use crate::engine::version::{CoulombCap, ElasticOrder, Semantics, TsujiForm};

/// One instance of the kernels' operation orders.
pub(super) trait Orders {
    const ELASTIC: ElasticOrder;
    const TSUJI: TsujiForm;
    const CAP: CoulombCap;
}

/// LAMMPS 2021's orders: F_ne = (k·δ)·a, η = α·sqrt(m_eff·k·a), the cap divides by |f|.
pub(super) struct Orders2021;

impl Orders for Orders2021 {
    const ELASTIC: ElasticOrder = Semantics::LAMMPS_2021.elastic_order;
    const TSUJI: TsujiForm = Semantics::LAMMPS_2021.tsuji_form;
    const CAP: CoulombCap = Semantics::LAMMPS_2021.coulomb_cap;
}

/// LAMMPS 2025's orders: F_ne = (k·a)·δ, η = sqrt(max((m_eff·F_ne)/δ, 0))·α, the cap
/// scales by s = F_s·(1/|f|).
pub(super) struct Orders2025;

impl Orders for Orders2025 {
    const ELASTIC: ElasticOrder = Semantics::LAMMPS_2025.elastic_order;
    const TSUJI: TsujiForm = Semantics::LAMMPS_2025.tsuji_form;
    const CAP: CoulombCap = Semantics::LAMMPS_2025.coulomb_cap;
}

/// Which instance a run's kernel is monomorphised for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Instance {
    Lammps2021,
    Lammps2025,
}

impl Instance {
    /// The instance whose orders are `sem`'s, if any.
    pub(super) fn of(sem: &Semantics) -> Option<Instance> {
        let is = |e: ElasticOrder, t: TsujiForm, c: CoulombCap| {
            sem.elastic_order == e && sem.tsuji_form == t && sem.coulomb_cap == c
        };
        if is(Orders2021::ELASTIC, Orders2021::TSUJI, Orders2021::CAP) {
            Some(Instance::Lammps2021)
        } else if is(Orders2025::ELASTIC, Orders2025::TSUJI, Orders2025::CAP) {
            Some(Instance::Lammps2025)
        } else {
            None
        }
    }
}

/// `0 > x ? 0 : x` (C's MAX(0, x), which passes NaN through), as the law has it.
#[inline(always)]
fn max0(x: f64) -> f64 {
    if 0.0 > x {
        0.0
    } else {
        x
    }
}

/// The elastic normal force and the normal damping prefactor η of one slot, from the
/// stiffness `kn`, overlap `delta`, contact radius `a`, m_eff and α (`damp`), in `O`'s
/// orders (no branch survives: the comparisons are selects).
#[inline(always)]
pub(super) fn normal_force<O: Orders>(
    kn: f64,
    delta: f64,
    a: f64,
    meff: f64,
    damp: f64,
) -> (f64, f64) {
    let knfac = kn * a;
    let fne = match O::ELASTIC {
        ElasticOrder::OverlapFirst => kn * delta * a,
        ElasticOrder::RadiusFirst => knfac * delta,
    };
    let eta = match O::TSUJI {
        TsujiForm::SqrtMassStiffness => damp * (meff * knfac).sqrt(),
        TsujiForm::SqrtMassForceOverOverlap => {
            let s = max0((meff * fne) / delta).sqrt();
            (if delta > 0.0 { s } else { 0.0 }) * damp
        }
    };
    (fne, eta)
}

/// One sliding slot's capped history component and the factor its force component is
/// multiplied by: `f` the trial force component, `gv` γ_t·v_tr of it, `minv` = −1/k_t,
/// `fscrit` and `fs` = |f| the limit and the trial magnitude. 2021: h = minv·((F_s·f)/|f|
/// + γv), f·(F_s/|f|); 2025: h = ((s·f) + γv)·minv, s·f with s = F_s·(1/|f|).
#[inline(always)]
pub(super) fn cap<O: Orders>(f: f64, gv: f64, minv: f64, fscrit: f64, fs: f64) -> f64 {
    match O::CAP {
        CoulombCap::DivideEach => minv * (fscrit * f / fs + gv),
        CoulombCap::ScaleFactor => (scale::<O>(fscrit, fs) * f + gv) * minv,
    }
}

/// The factor a sliding slot's force components are multiplied by (see [`cap`]).
#[inline(always)]
pub(super) fn scale<O: Orders>(fscrit: f64, fs: f64) -> f64 {
    match O::CAP {
        CoulombCap::DivideEach => fscrit / fs,
        CoulombCap::ScaleFactor => fscrit * (1.0 / fs),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_releases_have_a_kernel_instance() {
        assert_eq!(
            Instance::of(&Semantics::LAMMPS_2021),
            Some(Instance::Lammps2021)
        );
        assert_eq!(
            Instance::of(&Semantics::LAMMPS_2025),
            Some(Instance::Lammps2025)
        );
        // a release mixing the two has none: it takes the general law
        let mixed = Semantics {
            coulomb_cap: Semantics::LAMMPS_2021.coulomb_cap,
            ..Semantics::LAMMPS_2025
        };
        assert_eq!(Instance::of(&mixed), None);
    }
}
