//! LIGGGHTS's contact law for one touching contact: the default surface model, then the
//! normal, cohesion, tangential and rolling models in the order LIGGGHTS's
//! `ContactModel::collision` calls them (pair_gran_base.h), each adding into one
//! [`ContactOut`] as LIGGGHTS's ForceData does.

use super::materials::{at, Materials};
use super::settings::{CohesionModel, GranSettings, NormalModel, RollingModel, DELTA_MAX};
use super::{cohesion, hysteresis, normal, rolling, tangential};

/// One contact's inputs (particle–particle, or particle–wall with `wall = true`, where
/// j's radius is unused, R_eff = r_i, m_eff = m_i and the lever arm is r_i − δ/2).
#[derive(Clone, Copy, Debug)]
pub struct ContactIn {
    /// x_i − x_j (for a wall: from the wall's contact point to x_i).
    pub del: [f64; 3],
    /// |del| as LIGGGHTS has it: sqrt(rsq) for pairs; for walls r_i − overlap.
    pub r: f64,
    /// Walls only: the overlap the wall fix passes in (the lever arm r_i − ½ of it).
    pub wall_overlap: f64,
    pub radi: f64,
    pub radj: f64,
    pub radsum: f64,
    pub vi: [f64; 3],
    pub vj: [f64; 3],
    pub wi: [f64; 3],
    pub wj: [f64; 3],
    pub meff: f64,
    /// The masses themselves (epsd's rolling inertia); mj unused for walls.
    pub mi: f64,
    pub mj: f64,
    pub itype: usize,
    pub jtype: usize,
    pub wall: bool,
}

/// One contact's result: force and torque on i (and torque on j for pairs).
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactOut {
    pub fi: [f64; 3],
    pub fj: [f64; 3],
    pub ti: [f64; 3],
    pub tj: [f64; 3],
}

/// What the default surface model (surface_model_default.h) hands the other models.
pub(super) struct Surface {
    /// The unit normal from j to i.
    pub en: [f64; 3],
    /// Normal relative velocity.
    pub vn: f64,
    /// Tangential relative velocity at the contact point (translation and spin).
    pub vtr: [f64; 3],
    /// The overlap.
    pub deltan: f64,
    /// Lever arms r − δ/2 (for a wall r_i − overlap/2, and 0 for j).
    pub cri: f64,
    pub crj: f64,
    /// The spin part of the contact velocity, cr ω / r.
    pub wr: [f64; 3],
}

/// The default surface model: normal, relative velocities and lever arms.
#[inline]
fn surface(c: &ContactIn) -> Surface {
    let r = c.r;
    let rinv = 1.0 / r;
    let en = [c.del[0] * rinv, c.del[1] * rinv, c.del[2] * rinv];
    let vr1 = c.vi[0] - c.vj[0];
    let vr2 = c.vi[1] - c.vj[1];
    let vr3 = c.vi[2] - c.vj[2];
    let vn = vr1 * en[0] + vr2 * en[1] + vr3 * en[2];
    let vt1 = vr1 - vn * en[0];
    let vt2 = vr2 - vn * en[1];
    let vt3 = vr3 - vn * en[2];
    let deltan = c.radsum - r;
    let (dx, dy, dz) = (c.del[0], c.del[1], c.del[2]);
    let (cri, crj);
    let (wr1, wr2, wr3);
    if c.wall {
        cri = c.radi - 0.5 * c.wall_overlap;
        crj = 0.0;
        wr1 = cri * c.wi[0] * rinv;
        wr2 = cri * c.wi[1] * rinv;
        wr3 = cri * c.wi[2] * rinv;
    } else {
        cri = c.radi - 0.5 * deltan;
        crj = c.radj - 0.5 * deltan;
        wr1 = (cri * c.wi[0] + crj * c.wj[0]) * rinv;
        wr2 = (cri * c.wi[1] + crj * c.wj[1]) * rinv;
        wr3 = (cri * c.wi[2] + crj * c.wj[2]) * rinv;
    }
    let vtr1 = vt1 - (dz * wr2 - dy * wr3);
    let vtr2 = vt2 - (dx * wr3 - dz * wr1);
    let vtr3 = vt3 - (dy * wr1 - dx * wr2);
    Surface {
        en,
        vn,
        vtr: [vtr1, vtr2, vtr3],
        deltan,
        cri,
        crj,
        wr: [wr1, wr2, wr3],
    }
}

/// LIGGGHTS's contact law for one touching contact (surface default + normal model +
/// cohesion + tangential model + rolling model), arithmetic in its order. `shear` is the
/// contact's history ([`GranSettings::history_size`] values: tangential shear, then the
/// rolling torque of epsd/epsd2).
pub fn contact(
    s: &GranSettings,
    mat: &Materials,
    nktv2p: f64,
    c: &ContactIn,
    shear: &mut [f64],
    dt: f64,
    update_history: bool,
) -> ContactOut {
    let k = c.itype * (mat.ntypes + 1) + c.jtype;
    let sf = surface(c);
    let en = sf.en;
    let nm = normal::model(s, mat, c, k, sf.deltan, nktv2p);
    // sidata.Fn: the normal model's force (plus cohesion with tangential_reduce)
    let mut fnorm = if s.normal == NormalModel::HookeHysteresis {
        let mut dmax = shear.get(DELTA_MAX).copied().unwrap_or(0.0);
        let f = hysteresis::force(mat, &nm, k, sf.vn, sf.deltan, &mut dmax, update_history);
        if let Some(h) = shear.get_mut(DELTA_MAX) {
            *h = dmax;
        }
        f
    } else {
        nm.force(s, sf.vn, sf.deltan)
    };
    // ForceData starts at zero; each model adds into it.
    let mut out = ContactOut::default();
    out.fi[0] += fnorm * en[0];
    out.fi[1] += fnorm * en[1];
    out.fi[2] += fnorm * en[2];
    if !c.wall {
        out.fj[0] += -out.fi[0];
        out.fj[1] += -out.fi[1];
        out.fj[2] += -out.fi[2];
    }
    if s.cohesion != CohesionModel::Off {
        cohesion::add(s, mat, c, k, &en, &mut fnorm, &mut out);
    }
    let xmu = at(&mat.coeff_frict, k);
    let ft = tangential::force(
        s,
        &sf,
        nm.kt,
        nm.gammat,
        xmu,
        fnorm,
        shear,
        dt,
        update_history,
    );
    if let Some(f) = ft {
        let tor1 = en[1] * f[2] - en[2] * f[1];
        let tor2 = en[2] * f[0] - en[0] * f[2];
        let tor3 = en[0] * f[1] - en[1] * f[0];
        out.fi[0] += f[0];
        out.fi[1] += f[1];
        out.fi[2] += f[2];
        out.ti[0] += -sf.cri * tor1;
        out.ti[1] += -sf.cri * tor2;
        out.ti[2] += -sf.cri * tor3;
        if !c.wall {
            out.fj[0] += -f[0];
            out.fj[1] += -f[1];
            out.fj[2] += -f[2];
            out.tj[0] += -sf.crj * tor1;
            out.tj[1] += -sf.crj * tor2;
            out.tj[2] += -sf.crj * tor3;
        }
    }
    if s.rolling != RollingModel::Off {
        let rt = rolling::torque(s, mat, c, &sf, &nm, fnorm, shear, dt, update_history, k);
        for d in 0..3 {
            out.ti[d] -= rt[d];
            out.tj[d] += rt[d];
        }
    }
    out
}
