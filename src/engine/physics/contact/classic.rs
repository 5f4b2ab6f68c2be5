//! The tangential part of the classic granular law (`gran/hooke`, `gran/hooke/history`,
//! `gran/hertz/history`), which the pair styles and fix wall/gran's classic models share
//! operation for operation. Their normal parts differ (the wall's Hertz factor and
//! normal velocity are written differently in LAMMPS) and stay with each caller.

/// Tangential force with the shear history `sh` (3 values): advance by the relative
/// tangential velocity, project onto the tangent plane (`del` unnormalised, `rsqinv` its
/// 1/r²), spring + dashpot (times the Hertz factor if any), Coulomb cap at `fnc`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn history(
    sh: &mut [f64],
    del: [f64; 3],
    rsqinv: f64,
    vtr: [f64; 3],
    kt: f64,
    meff: f64,
    gammat: f64,
    polyhertz: Option<f64>,
    fnc: f64,
    update: bool,
    dt: f64,
) -> [f64; 3] {
    let [vtr1, vtr2, vtr3] = vtr;
    let [dx, dy, dz] = del;
    if update {
        sh[0] += vtr1 * dt;
        sh[1] += vtr2 * dt;
        sh[2] += vtr3 * dt;
    }
    let shrmag = (sh[0] * sh[0] + sh[1] * sh[1] + sh[2] * sh[2]).sqrt();
    let mut rsht = sh[0] * dx + sh[1] * dy + sh[2] * dz;
    rsht *= rsqinv;
    if update {
        sh[0] -= rsht * dx;
        sh[1] -= rsht * dy;
        sh[2] -= rsht * dz;
    }
    let (mut fs1, mut fs2, mut fs3);
    if let Some(polyhertz) = polyhertz {
        fs1 = -polyhertz * (kt * sh[0] + meff * gammat * vtr1);
        fs2 = -polyhertz * (kt * sh[1] + meff * gammat * vtr2);
        fs3 = -polyhertz * (kt * sh[2] + meff * gammat * vtr3);
    } else {
        fs1 = -(kt * sh[0] + meff * gammat * vtr1);
        fs2 = -(kt * sh[1] + meff * gammat * vtr2);
        fs3 = -(kt * sh[2] + meff * gammat * vtr3);
    }
    let fs = (fs1 * fs1 + fs2 * fs2 + fs3 * fs3).sqrt();
    if fs > fnc {
        if shrmag != 0.0 {
            sh[0] = (fnc / fs) * (sh[0] + meff * gammat * vtr1 / kt) - meff * gammat * vtr1 / kt;
            sh[1] = (fnc / fs) * (sh[1] + meff * gammat * vtr2 / kt) - meff * gammat * vtr2 / kt;
            sh[2] = (fnc / fs) * (sh[2] + meff * gammat * vtr3 / kt) - meff * gammat * vtr3 / kt;
            fs1 *= fnc / fs;
            fs2 *= fnc / fs;
            fs3 *= fnc / fs;
        } else {
            fs1 = 0.0;
            fs2 = 0.0;
            fs3 = 0.0;
        }
    }
    [fs1, fs2, fs3]
}

/// `gran/hooke`'s history-free tangential force: viscous, capped at `fnc`.
#[inline(always)]
pub fn no_history(vtr: [f64; 3], vrel: f64, meff: f64, gammat: f64, fnc: f64) -> [f64; 3] {
    let fs = meff * gammat * vrel;
    let ft = if vrel != 0.0 { fnc.min(fs) / vrel } else { 0.0 };
    [-ft * vtr[0], -ft * vtr[1], -ft * vtr[2]]
}
