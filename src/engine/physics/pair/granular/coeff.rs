//! `pair_coeff I J <model blocks>` for pair granular: one handler per keyword, then the
//! checks and the stored coefficients.

use super::PairGranular;
use crate::diag::Diagnostic;
use crate::engine::physics::contact::law::{
    tsuji_alpha, Damping, Normal, PairCoeff, Roll, Tangential, Twist, Variant,
};
use crate::engine::setup::args;
use crate::script::command::{Command, Word};

/// The model blocks of one `pair_coeff` command, as parsed so far.
pub(super) struct CoeffBlocks<'a> {
    a: &'a [Word],
    normal: Option<Normal>,
    nc: [f64; 4],
    damping: Damping,
    tangential: Option<Tangential>,
    kt_null: bool,
    kt_word: Option<usize>,
    tc: [f64; 3],
    roll: Roll,
    rc: [f64; 3],
    twist: Twist,
    twc: [f64; 3],
    pub(super) cutoff_one: f64,
    pub(super) ld_flag: bool,
    pub(super) ld_word: Option<usize>,
}

impl<'a> CoeffBlocks<'a> {
    pub(super) fn new(a: &'a [Word]) -> Self {
        CoeffBlocks {
            a,
            normal: None,
            nc: [0.0; 4],
            damping: Damping::Viscoelastic,
            tangential: None,
            kt_null: false,
            kt_word: None,
            tc: [0.0; 3],
            roll: Roll::None,
            rc: [0.0; 3],
            twist: Twist::None,
            twc: [0.0; 3],
            cutoff_one: -1.0,
            ld_flag: false,
            ld_word: None,
        }
    }

    /// `n` parameters must follow the keyword at `k`.
    pub(super) fn need(&self, k: usize, n: usize, what: &str) -> Result<(), Diagnostic> {
        if k + n >= self.a.len() {
            Err(Diagnostic::error_at(
                self.a[k].span,
                format!("Illegal pair_coeff command: not enough parameters for {what} (needs {n})"),
            ))
        } else {
            Ok(())
        }
    }

    pub(super) fn normal(
        &mut self,
        pair: &mut PairGranular,
        k: usize,
    ) -> Result<usize, Diagnostic> {
        let a = self.a;
        let w = &a[k];
        match w.text.as_str() {
            "hooke" | "hertz" => {
                self.need(k, 2, &w.text)?;
                self.normal = Some(if w.text == "hooke" {
                    Normal::Hooke
                } else {
                    Normal::Hertz
                });
                self.nc[0] = args::float(&a[k + 1], "kn")?;
                self.nc[1] = args::float(&a[k + 2], "the normal damping")?;
                Ok(k + 3)
            }
            "hertz/material" => {
                self.need(k, 3, "hertz/material")?;
                self.normal = Some(Normal::HertzMaterial);
                self.nc[0] = args::float(&a[k + 1], "Young's modulus E")?;
                self.nc[1] = args::float(&a[k + 2], "the normal damping")?;
                self.nc[2] = args::float(&a[k + 3], "Poisson's ratio")?;
                Ok(k + 4)
            }
            _ => {
                self.need(k, 4, &w.text)?;
                let jkr = w.text == "jkr";
                self.normal = Some(if jkr { Normal::Jkr } else { Normal::Dmt });
                if jkr {
                    pair.beyond_contact = true;
                }
                self.nc[0] = args::float(&a[k + 1], "Young's modulus E")?;
                self.nc[1] = args::float(&a[k + 2], "the normal damping")?;
                self.nc[2] = args::float(&a[k + 3], "Poisson's ratio")?;
                self.nc[3] = args::float(&a[k + 4], "the surface energy")?;
                Ok(k + 5)
            }
        }
    }

    pub(super) fn damping(&mut self, k: usize) -> Result<usize, Diagnostic> {
        self.need(k, 1, "damping")?;
        let m = &self.a[k + 1];
        self.damping = Damping::from_name(&m.text)
            .ok_or_else(|| args::unknown(m, "pair_coeff (damping model)", Damping::NAMES))?;
        Ok(k + 2)
    }

    pub(super) fn tangential(
        &mut self,
        pair: &mut PairGranular,
        k: usize,
    ) -> Result<usize, Diagnostic> {
        let a = self.a;
        self.need(k, 1, "tangential")?;
        let m = &a[k + 1];
        let model = Tangential::from_name(&m.text)
            .ok_or_else(|| args::unknown(m, "pair_coeff (tangential model)", Tangential::NAMES))?;
        self.tangential = Some(model);
        if model == Tangential::LinearNoHistory {
            self.need(k, 3, "tangential linear_nohistory")?;
            self.tc[0] = 0.0;
            self.tc[1] = args::float(&a[k + 2], "the tangential damping ratio x_gammat")?;
            self.tc[2] = args::float(&a[k + 3], "the friction coefficient")?;
            return Ok(k + 4);
        }
        self.need(k, 4, &format!("tangential {}", m.text))?;
        pair.tangential_history = true;
        self.kt_null = false;
        if model.mindlin() && a[k + 2].text == "NULL" {
            self.kt_null = true;
            self.kt_word = Some(k + 2);
            self.tc[0] = -1.0;
        } else {
            self.tc[0] = args::float(&a[k + 2], "the tangential stiffness kt")?;
        }
        self.tc[1] = args::float(&a[k + 3], "the tangential damping ratio x_gammat")?;
        self.tc[2] = args::float(&a[k + 4], "the friction coefficient")?;
        Ok(k + 5)
    }

    pub(super) fn rolling(
        &mut self,
        pair: &mut PairGranular,
        k: usize,
    ) -> Result<usize, Diagnostic> {
        let a = self.a;
        self.need(k, 1, "rolling")?;
        let m = &a[k + 1];
        match m.text.as_str() {
            "none" => {
                self.roll = Roll::None;
                Ok(k + 2)
            }
            "sds" => {
                self.need(k, 4, "rolling sds")?;
                self.roll = Roll::Sds;
                pair.roll_history = true;
                self.rc[0] = args::float(&a[k + 2], "the rolling stiffness")?;
                self.rc[1] = args::float(&a[k + 3], "the rolling damping")?;
                self.rc[2] = args::float(&a[k + 4], "the rolling friction")?;
                Ok(k + 5)
            }
            _ => Err(args::unknown(
                m,
                "pair_coeff (rolling model)",
                &["none", "sds"],
            )),
        }
    }

    pub(super) fn twisting(
        &mut self,
        pair: &mut PairGranular,
        k: usize,
    ) -> Result<usize, Diagnostic> {
        let a = self.a;
        self.need(k, 1, "twisting")?;
        let m = &a[k + 1];
        match m.text.as_str() {
            "none" => {
                self.twist = Twist::None;
                Ok(k + 2)
            }
            "marshall" => {
                self.twist = Twist::Marshall;
                pair.twist_history = true;
                Ok(k + 2)
            }
            "sds" => {
                self.need(k, 4, "twisting sds")?;
                self.twist = Twist::Sds;
                pair.twist_history = true;
                self.twc[0] = args::float(&a[k + 2], "the twisting stiffness")?;
                self.twc[1] = args::float(&a[k + 3], "the twisting damping")?;
                self.twc[2] = args::float(&a[k + 4], "the twisting friction")?;
                Ok(k + 5)
            }
            _ => Err(args::unknown(
                m,
                "pair_coeff (twisting model)",
                &["none", "marshall", "sds"],
            )),
        }
    }

    /// The checks after the last block, and the stored coefficients (material stiffness
    /// and the Tsuji conversion applied once, as pair granular does).
    pub(super) fn finish(self, cmd: &Command) -> Result<PairCoeff, Diagnostic> {
        let a = self.a;
        let CoeffBlocks {
            normal,
            nc,
            damping,
            tangential,
            kt_null,
            kt_word,
            tc,
            roll,
            rc,
            twist,
            twc,
            cutoff_one,
            ld_flag,
            ld_word,
            ..
        } = self;
        let (Some(normal), Some(tangential)) = (normal, tangential) else {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Illegal pair_coeff command, must specify normal or tangential contact model",
            )
            .with_help("pair granular needs a normal model (hooke, hertz, hertz/material, dmt, jkr) and `tangential <model> ...`"));
        };
        let material = !matches!(normal, Normal::Hooke | Normal::Hertz);
        if kt_null && !material {
            let span = kt_word.map(|k| a[k].span).unwrap_or(cmd.name.span);
            return Err(Diagnostic::error_at(
                span,
                "NULL setting for Mindlin tangential stiffness requires a normal contact model that specifies material properties",
            )
            .with_help("use hertz/material, dmt or jkr, or give kt explicitly"));
        }
        if ld_flag && matches!(normal, Normal::Jkr | Normal::Dmt) {
            let span = ld_word.map(|k| a[k].span).unwrap_or(cmd.name.span);
            let which = if normal == Normal::Jkr { "JKR" } else { "DMT" };
            return Err(Diagnostic::error_at(
                span,
                format!("Illegal pair_coeff command, Cannot limit damping with {which} model"),
            ));
        }
        let damp = if damping == Damping::Tsuji {
            tsuji_alpha(nc[1])
        } else {
            nc[1]
        };
        let (kn, emod, poiss) = if material {
            ((Variant::PAIR.kn_material)(nc[0], nc[2]), nc[0], nc[2])
        } else {
            (nc[0], 0.0, 0.0)
        };
        let kt = if kt_null {
            (Variant::PAIR.kt_mindlin_null)(emod, poiss)
        } else {
            tc[0]
        };
        Ok(PairCoeff {
            normal,
            damping,
            tangential,
            roll,
            twist,
            limit_damping: ld_flag,
            kn,
            damp,
            cohesion: if matches!(normal, Normal::Jkr | Normal::Dmt) {
                nc[3]
            } else {
                0.0
            },
            emod,
            poiss,
            kt,
            xgammat: tc[1],
            mu: tc[2],
            roll_coeffs: rc,
            twist_coeffs: twc,
            cutoff: cutoff_one,
        })
    }
}
