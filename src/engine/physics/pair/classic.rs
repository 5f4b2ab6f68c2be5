//! The classic granular pair styles `gran/hooke`, `gran/hooke/history` and
//! `gran/hertz/history` (LAMMPS 29 Sep 2021): one global coefficient set from
//! `pair_style`, `pair_coeff * *` without arguments. Arithmetic in LAMMPS's order.

use crate::diag::Diagnostic;
use crate::engine::physics::contact::classic as tangential;
use crate::engine::physics::contact::stability::ContactLaw;
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::pair::{ForceCall, Pair, PairInit};
use crate::engine::physics::particles::{ForceAccum, Particles};
use crate::engine::setup::args;
use crate::engine::state::world::World;
use crate::script::command::Command;

/// The registry rows of the classic granular pair styles (moved from `registry::ENTRIES`).
pub(crate) const REGISTRY: &[crate::registry::Entry] = {
    use crate::registry::{e, Kind::PairStyle, Support::Full};
    &[
        e("gran/hooke", PairStyle, Full, ""),
        e("gran/hooke/history", PairStyle, Full, ""),
        e("gran/hertz/history", PairStyle, Full, ""),
    ]
};

/// The constructor rows of the classic styles (joined in [`super::STYLES`]).
pub(crate) const STYLES: &[(&str, super::PairNew)] = &[
    ("gran/hooke", new_style),
    ("gran/hooke/history", new_style),
    ("gran/hertz/history", new_style),
];

fn new_style(cmd: &Command, world: &World) -> Result<Box<dyn Pair>, Diagnostic> {
    Ok(Box::new(ClassicPair::new(
        cmd,
        world.ntypes,
        world.units.nktv2p,
    )?))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClassicKind {
    Hooke,
    HookeHistory,
    HertzHistory,
}

#[derive(Clone, Debug)]
pub struct ClassicPair {
    pub kind: ClassicKind,
    pub kn: f64,
    pub kt: f64,
    pub gamman: f64,
    pub gammat: f64,
    pub xmu: f64,
    pub limit_damping: bool,
    pub ntypes: usize,
    /// setflag per (i,j), index i*(ntypes+1)+j, i ≤ j.
    pub set: Vec<bool>,
}

impl ClassicPair {
    /// `pair_style gran/... Kn Kt γn γt xmu dampflag [limit_damping]`.
    pub fn new(cmd: &Command, ntypes: usize, nktv2p: f64) -> Result<Self, Diagnostic> {
        let style = &cmd.args[0];
        let kind = match style.text.as_str() {
            "gran/hooke" => ClassicKind::Hooke,
            "gran/hooke/history" => ClassicKind::HookeHistory,
            _ => ClassicKind::HertzHistory,
        };
        let a = &cmd.args[1..];
        if a.len() != 6 && a.len() != 7 {
            let d = Diagnostic::error_at(
                a.get(6).map(|w| w.span).unwrap_or(style.span),
                format!(
                    "Illegal pair_style command: {} takes Kn Kt gamma_n gamma_t xmu dampflag [limit_damping]",
                    style.text
                ),
            );
            return Err(d);
        }
        let kn = args::float(&a[0], "Kn")?;
        let kt = if a[1].text == "NULL" {
            kn * 2.0 / 7.0
        } else {
            args::float(&a[1], "Kt")?
        };
        let gamman = args::float(&a[2], "gamma_n")?;
        let mut gammat = if a[3].text == "NULL" {
            0.5 * gamman
        } else {
            args::float(&a[3], "gamma_t")?
        };
        let xmu = args::float(&a[4], "xmu")?;
        let dampflag = args::int(&a[5], "dampflag")?;
        if dampflag == 0 {
            gammat = 0.0;
        }
        let bad = |k: usize, why: &str| {
            Diagnostic::error_at(a[k].span, format!("Illegal pair_style command: {why}"))
        };
        if kn < 0.0 {
            return Err(bad(0, "Kn must be >= 0"));
        }
        if kt < 0.0 {
            return Err(bad(1, "Kt must be >= 0"));
        }
        if gamman < 0.0 {
            return Err(bad(2, "gamma_n must be >= 0"));
        }
        if gammat < 0.0 {
            return Err(bad(3, "gamma_t must be >= 0"));
        }
        if !(0.0..=10000.0).contains(&xmu) {
            return Err(bad(4, "xmu must be in 0..10000"));
        }
        if !(0..=1).contains(&dampflag) {
            return Err(bad(5, "dampflag must be 0 or 1"));
        }
        let mut limit_damping = false;
        if let Some(w) = a.get(6) {
            if w.text != "limit_damping" {
                return Err(args::unknown(w, "pair_style", &["limit_damping"]));
            }
            limit_damping = true;
        }
        let (mut kn, mut kt) = (kn, kt);
        if kind == ClassicKind::HertzHistory {
            // Only the Hertz style converts from pressure units.
            kn /= nktv2p;
            kt /= nktv2p;
        }
        Ok(ClassicPair {
            kind,
            kn,
            kt,
            gamman,
            gammat,
            xmu,
            limit_damping,
            ntypes,
            set: vec![false; (ntypes + 1) * (ntypes + 1)],
        })
    }

    /// gran/hooke (only) computes its global virial as F·r when newton is on.
    pub fn uses_fdotr(&self, newton: bool) -> bool {
        self.kind == ClassicKind::Hooke && newton
    }

    pub fn history(&self) -> bool {
        self.kind != ClassicKind::Hooke
    }

    /// `pair_coeff I J` (no further arguments).
    pub fn coeff(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let a = &cmd.args;
        if a.len() < 2 {
            return Err(args::missing(cmd, "type ranges I J"));
        }
        if let Some(w) = a.get(2) {
            return Err(Diagnostic::error_at(
                w.span,
                "Incorrect args for pair coefficients: the gran/* styles take no pair_coeff parameters",
            ));
        }
        if self.set.len() != (self.ntypes + 1) * (self.ntypes + 1) {
            self.set = vec![false; (self.ntypes + 1) * (self.ntypes + 1)];
        }
        let (ilo, ihi) = args::type_range(&a[0], self.ntypes)?;
        let (jlo, jhi) = args::type_range(&a[1], self.ntypes)?;
        let mut count = 0;
        for i in ilo..=ihi {
            for j in jlo.max(i)..=jhi {
                self.set[i * (self.ntypes + 1) + j] = true;
                count += 1;
            }
        }
        if count == 0 {
            return Err(Diagnostic::error_at(
                a[1].span,
                "Incorrect args for pair coefficients",
            ));
        }
        Ok(())
    }

    /// `init_one` for every pair: cutsq (index i*(n+1)+j).
    pub fn init(&self, dyn_: &[f64], frz: &[f64]) -> Result<Vec<f64>, Diagnostic> {
        self.init_pairs(dyn_, frz, None)
    }

    /// [`ClassicPair::init`]; as a hybrid sub-style only the pairs with `used`.
    pub fn init_pairs(
        &self,
        dyn_: &[f64],
        frz: &[f64],
        used: Option<&[bool]>,
    ) -> Result<Vec<f64>, Diagnostic> {
        let n = self.ntypes;
        let g = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(0.0);
        let mut cutsq = vec![0.0; (n + 1) * (n + 1)];
        for i in 1..=n {
            for j in i..=n {
                if used.is_some_and(|u| !u.get(i * (n + 1) + j).copied().unwrap_or(false)) {
                    continue;
                }
                // as a hybrid sub-style a pair may be mixed onto it unset (LAMMPS's
                // hybrid calls its init_one, which checks nothing)
                if used.is_none() && !self.set[i * (n + 1) + j] {
                    return Err(Diagnostic::error(format!(
                        "All pair coeffs are not set (types {i} {j})"
                    ))
                    .with_help("add `pair_coeff * *`"));
                }
                let mut cut = g(dyn_, i) + g(dyn_, j);
                cut = cut.max(g(frz, i) + g(dyn_, j));
                cut = cut.max(g(dyn_, i) + g(frz, j));
                cutsq[i * (n + 1) + j] = cut * cut;
                cutsq[j * (n + 1) + i] = cut * cut;
            }
        }
        Ok(cutsq)
    }

    pub fn compute(
        &self,
        p: &Particles,
        list: &NeighList,
        hist: &mut [f64],
        touch: &mut [bool],
        dt: f64,
        shearupdate: bool,
        newton_pair: bool,
        freeze_group_bit: u32,
        acc: &mut ForceAccum,
    ) {
        let nlocal = p.nlocal;
        let history = self.history();
        let hertz = self.kind == ClassicKind::HertzHistory;
        let (kn, kt, gamman, gammat, xmu) = (self.kn, self.kt, self.gamman, self.gammat, self.xmu);
        for i in 0..nlocal {
            let xi = p.x[i];
            let radi = p.radius[i];
            for slot in list.first[i]..list.first[i + 1] {
                let j = list.j[slot] as usize;
                let delx = xi[0] - p.x[j][0];
                let dely = xi[1] - p.x[j][1];
                let delz = xi[2] - p.x[j][2];
                let rsq = delx * delx + dely * dely + delz * delz;
                let radj = p.radius[j];
                let radsum = radi + radj;
                if rsq >= radsum * radsum {
                    if history {
                        touch[slot] = false;
                        hist[3 * slot..3 * slot + 3].fill(0.0);
                    }
                    continue;
                }
                let r = rsq.sqrt();
                let rinv = 1.0 / r;
                let rsqinv = 1.0 / rsq;
                let vr1 = p.v[i][0] - p.v[j][0];
                let vr2 = p.v[i][1] - p.v[j][1];
                let vr3 = p.v[i][2] - p.v[j][2];
                let vnnr = vr1 * delx + vr2 * dely + vr3 * delz;
                let vn1 = delx * vnnr * rsqinv;
                let vn2 = dely * vnnr * rsqinv;
                let vn3 = delz * vnnr * rsqinv;
                let vt1 = vr1 - vn1;
                let vt2 = vr2 - vn2;
                let vt3 = vr3 - vn3;
                let wr1 = (radi * p.omega[i][0] + radj * p.omega[j][0]) * rinv;
                let wr2 = (radi * p.omega[i][1] + radj * p.omega[j][1]) * rinv;
                let wr3 = (radi * p.omega[i][2] + radj * p.omega[j][2]) * rinv;
                let (mi, mj) = (p.rmass[i], p.rmass[j]);
                let mut meff = mi * mj / (mi + mj);
                if p.mask[i] & freeze_group_bit != 0 {
                    meff = mj;
                }
                if p.mask[j] & freeze_group_bit != 0 {
                    meff = mi;
                }
                let damp = meff * gamman * vnnr * rsqinv;
                let mut ccel = kn * (radsum - r) * rinv - damp;
                let mut polyhertz = 1.0;
                if hertz {
                    polyhertz = ((radsum - r) * radi * radj / radsum).sqrt();
                    ccel *= polyhertz;
                }
                if self.limit_damping && ccel < 0.0 {
                    ccel = 0.0;
                }
                let vtr1 = vt1 - (delz * wr2 - dely * wr3);
                let vtr2 = vt2 - (delx * wr3 - delz * wr1);
                let vtr3 = vt3 - (dely * wr1 - delx * wr2);
                let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();
                let fnc = xmu * (ccel * r).abs();
                let vtr = [vtr1, vtr2, vtr3];
                let [fs1, fs2, fs3] = if history {
                    touch[slot] = true;
                    tangential::history(
                        &mut hist[3 * slot..3 * slot + 3],
                        [delx, dely, delz],
                        rsqinv,
                        vtr,
                        kt,
                        meff,
                        gammat,
                        hertz.then_some(polyhertz),
                        fnc,
                        shearupdate,
                        dt,
                    )
                } else {
                    tangential::no_history(vtr, vrel, meff, gammat, fnc)
                };
                let fx = delx * ccel + fs1;
                let fy = dely * ccel + fs2;
                let fz = delz * ccel + fs3;
                acc.f[i][0] += fx;
                acc.f[i][1] += fy;
                acc.f[i][2] += fz;
                let tor1 = rinv * (dely * fs3 - delz * fs2);
                let tor2 = rinv * (delz * fs1 - delx * fs3);
                let tor3 = rinv * (delx * fs2 - dely * fs1);
                acc.torque[i][0] -= radi * tor1;
                acc.torque[i][1] -= radi * tor2;
                acc.torque[i][2] -= radi * tor3;
                if newton_pair || j < nlocal {
                    acc.f[j][0] -= fx;
                    acc.f[j][1] -= fy;
                    acc.f[j][2] -= fz;
                    acc.torque[j][0] -= radj * tor1;
                    acc.torque[j][1] -= radj * tor2;
                    acc.torque[j][2] -= radj * tor3;
                }
                acc.tally(i, j, nlocal, newton_pair, [fx, fy, fz], [delx, dely, delz]);
            }
        }
    }
}

impl Pair for ClassicPair {
    fn name(&self) -> &'static str {
        match self.kind {
            ClassicKind::Hooke => "gran/hooke",
            ClassicKind::HookeHistory => "gran/hooke/history",
            ClassicKind::HertzHistory => "gran/hertz/history",
        }
    }

    /// The same style again takes the new settings and keeps its pair_coeff settings.
    fn restyle(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        let mut p = ClassicPair::new(cmd, world.ntypes, world.units.nktv2p)?;
        p.set = std::mem::take(&mut self.set);
        *self = p;
        Ok(())
    }

    fn coeff(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        if self.ntypes != world.ntypes {
            self.ntypes = world.ntypes;
            self.set = vec![false; (world.ntypes + 1) * (world.ntypes + 1)];
        }
        ClassicPair::coeff(self, cmd)
    }

    fn init(&mut self, ctx: &PairInit) -> Result<Vec<f64>, Diagnostic> {
        ClassicPair::init(self, ctx.dynamic_radius, ctx.frozen_radius)
    }

    fn init_subset(&mut self, ctx: &PairInit, used: &[bool]) -> Result<Vec<f64>, Diagnostic> {
        self.init_pairs(ctx.dynamic_radius, ctx.frozen_radius, Some(used))
    }

    fn compute(&self, mut call: ForceCall) {
        // gran/hooke with newton on: LAMMPS sums the global virial as F·r over owned +
        // ghost atoms after the pair loop, not pair by pair.
        let fdotr = self.uses_fdotr(call.newton) && call.acc.virial_global;
        if fdotr {
            call.acc.virial_global = false;
        }
        call.half_list(self, ClassicPair::compute);
        if fdotr {
            call.acc.virial_global = true;
            call.acc.virial_fdotr(call.p);
        }
    }

    fn history_layout(&self) -> (usize, bool, bool) {
        (if self.history() { 3 } else { 0 }, false, false)
    }

    fn contact_law(&self, _i: usize, _j: usize, r_star: f64) -> Option<ContactLaw> {
        Some(match self.kind {
            ClassicKind::Hooke | ClassicKind::HookeHistory => ContactLaw::Hooke { kn: self.kn },
            ClassicKind::HertzHistory => ContactLaw::Hertz {
                e_star: 0.75 * self.kn,
                r_star,
            },
        })
    }

    fn lammps_only(&self) -> Option<&'static str> {
        Some("pair_style gran/* (LAMMPS)")
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn clone_box(&self) -> Box<dyn Pair> {
        Box::new(self.clone())
    }
}
