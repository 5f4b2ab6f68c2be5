//! LIGGGHTS's tangential models (tangential_model_history.h,
//! tangential_model_no_history.h).
//!
//! Not shared with LAMMPS's classic law (physics/contact/classic.rs, used by pair
//! gran/* and fix wall/gran's classic models): LAMMPS measures |shear| before projecting
//! it with the unnormalised del/r², tests spring + dashpot against the Coulomb limit and
//! rescales the shear with the dashpot term; LIGGGHTS projects with the unit normal
//! first, tests the spring alone and damps only below the limit. The operations differ,
//! so the two stay apart.

use super::contact::Surface;
use super::settings::{GranSettings, TangentialModel};

/// The tangential force on i, or `None` without a tangential model.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(super) fn force(
    s: &GranSettings,
    sf: &Surface,
    kt: f64,
    gammat: f64,
    xmu: f64,
    fnorm: f64,
    shear: &mut [f64],
    dt: f64,
    update_history: bool,
) -> Option<[f64; 3]> {
    let en = &sf.en;
    let [vtr1, vtr2, vtr3] = sf.vtr;
    match s.tangential {
        TangentialModel::Off => None,
        TangentialModel::History => {
            if update_history {
                shear[0] += vtr1 * dt;
                shear[1] += vtr2 * dt;
                shear[2] += vtr3 * dt;
                let rsht = shear[0] * en[0] + shear[1] * en[1] + shear[2] * en[2];
                shear[0] -= rsht * en[0];
                shear[1] -= rsht * en[1];
                shear[2] -= rsht * en[2];
            }
            let shrmag = (shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]).sqrt();
            let mut f = [-(kt * shear[0]), -(kt * shear[1]), -(kt * shear[2])];
            let ft_shear = kt * shrmag;
            let ft_friction = xmu * fnorm.abs();
            if ft_shear > ft_friction {
                if shrmag != 0.0 {
                    let ratio = ft_friction / ft_shear;
                    f[0] *= ratio;
                    f[1] *= ratio;
                    f[2] *= ratio;
                    if update_history {
                        shear[0] = -f[0] / kt;
                        shear[1] = -f[1] / kt;
                        shear[2] = -f[2] / kt;
                    }
                } else {
                    f = [0.0; 3];
                }
            } else {
                f[0] -= gammat * vtr1;
                f[1] -= gammat * vtr2;
                f[2] -= gammat * vtr3;
            }
            Some(f)
        }
        TangentialModel::NoHistory => {
            let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();
            let ft_friction = xmu * fnorm.abs();
            let gamma = if ft_friction < gammat * vrel {
                ft_friction / vrel
            } else {
                gammat
            };
            Some([-gamma * vtr1, -gamma * vtr2, -gamma * vtr3])
        }
    }
}
