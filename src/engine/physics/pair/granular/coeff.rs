//! The granular model blocks (`hooke|hertz|hertz/material|dmt|jkr ...`, `damping`,
//! `tangential`, `rolling`, `twisting`) shared by `pair_coeff I J ...` of pair granular
//! and `fix wall/gran ... granular ...`: one handler per keyword, then each command's
//! checks and stored coefficients. The two commands differ only in their messages (which
//! [`Dialect`] picks) and in when Mindlin's `NULL` stiffness is resolved.

use crate::diag::Diagnostic;
use crate::engine::physics::contact::law::{
    tsuji_alpha_in, Damping, Normal, PairCoeff, Roll, Tangential, Twist, Variant,
};
use crate::engine::setup::args;
use crate::script::command::{Command, Word};

/// Which command the blocks belong to.
#[derive(Clone, Copy)]
pub(crate) enum Dialect {
    /// `pair_coeff`: a keyword's parameter count is checked before its values are read;
    /// a `NULL` Mindlin stiffness is resolved in [`ModelBlocks::finish_pair`].
    PairCoeff,
    /// `fix wall/gran ... granular`: each missing value is reported by name; a `NULL`
    /// Mindlin stiffness is resolved where it is read, under the wall's law.
    Wall(Variant),
}

/// The model blocks of one command, as parsed so far.
pub(crate) struct ModelBlocks<'a> {
    cmd: &'a Command,
    a: &'a [Word],
    dialect: Dialect,
    pub(crate) normal: Option<Normal>,
    /// kn | E, the normal damping, ν, the surface energy (each as last given).
    nc: [f64; 4],
    damping: Damping,
    /// The word naming the damping model, if one was given.
    damping_word: Option<usize>,
    pub(crate) tangential: Option<Tangential>,
    kt_null: bool,
    kt_word: Option<usize>,
    /// kt (−1 for a pair's `NULL`, the resolved value for a wall's), x_γt, μ.
    tc: [f64; 3],
    roll: Roll,
    rc: [f64; 3],
    twist: Twist,
    twc: [f64; 3],
    /// Set once any block asks for them (and kept even if a later block does not),
    /// as LAMMPS sets its flags while it reads.
    pub(crate) beyond_contact: bool,
    pub(crate) tangential_history: bool,
    pub(crate) roll_history: bool,
    pub(crate) twist_history: bool,
    pub(crate) cutoff_one: f64,
    pub(crate) ld_flag: bool,
    pub(crate) ld_word: Option<usize>,
}

impl<'a> ModelBlocks<'a> {
    /// The blocks in `a` (words of `cmd`).
    pub(crate) fn new(cmd: &'a Command, a: &'a [Word], dialect: Dialect) -> Self {
        ModelBlocks {
            cmd,
            a,
            dialect,
            normal: None,
            nc: [0.0; 4],
            damping: Damping::Viscoelastic,
            damping_word: None,
            tangential: None,
            kt_null: false,
            kt_word: None,
            tc: [0.0; 3],
            roll: Roll::None,
            rc: [0.0; 3],
            twist: Twist::None,
            twc: [0.0; 3],
            beyond_contact: false,
            tangential_history: false,
            roll_history: false,
            twist_history: false,
            cutoff_one: -1.0,
            ld_flag: false,
            ld_word: None,
        }
    }

    fn who(&self) -> &'static str {
        match self.dialect {
            Dialect::PairCoeff => "pair_coeff",
            Dialect::Wall(_) => "fix wall/gran",
        }
    }

    /// pair_coeff: `n` parameters must follow the keyword at `k` (the wall checks each
    /// value as it reads it).
    pub(crate) fn need(&self, k: usize, n: usize, what: &str) -> Result<(), Diagnostic> {
        if matches!(self.dialect, Dialect::PairCoeff) && k + n >= self.a.len() {
            Err(Diagnostic::error_at(
                self.a[k].span,
                format!("Illegal pair_coeff command: not enough parameters for {what} (needs {n})"),
            ))
        } else {
            Ok(())
        }
    }

    /// The word at `k`; the wall names a missing one `wall_what`.
    fn word(&self, k: usize, wall_what: &str) -> Result<&'a Word, Diagnostic> {
        self.a
            .get(k)
            .ok_or_else(|| args::missing(self.cmd, wall_what))
    }

    /// The number at `k`, called `what` by pair_coeff and `wall_what` by the wall.
    fn num(&self, k: usize, what: &str, wall_what: &str) -> Result<f64, Diagnostic> {
        let w = self.word(k, wall_what)?;
        match self.dialect {
            Dialect::PairCoeff => args::float(w, what),
            Dialect::Wall(_) => args::float(w, wall_what),
        }
    }

    /// The model name after the keyword at `k` (`kw` for pair_coeff's count check).
    fn model_word(&self, k: usize, kw: &str) -> Result<&'a Word, Diagnostic> {
        self.need(k, 1, kw)?;
        self.word(k + 1, &format!("{kw} model"))
    }

    pub(crate) fn normal(&mut self, k: usize) -> Result<usize, Diagnostic> {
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
                self.nc[0] = self.num(k + 1, "kn", "kn")?;
                self.nc[1] = self.num(k + 2, "the normal damping", "the normal damping")?;
                Ok(k + 3)
            }
            "hertz/material" => {
                self.need(k, 3, "hertz/material")?;
                self.normal = Some(Normal::HertzMaterial);
                self.nc[0] = self.num(k + 1, "Young's modulus E", "Young's modulus E")?;
                self.nc[1] = self.num(k + 2, "the normal damping", "the normal damping")?;
                self.nc[2] = self.num(k + 3, "Poisson's ratio", "Poisson's ratio")?;
                Ok(k + 4)
            }
            _ => {
                self.need(k, 4, &w.text)?;
                let jkr = w.text == "jkr";
                self.normal = Some(if jkr { Normal::Jkr } else { Normal::Dmt });
                if jkr {
                    self.beyond_contact = true;
                }
                self.nc[0] = self.num(k + 1, "Young's modulus E", "Young's modulus E")?;
                self.nc[1] = self.num(k + 2, "the normal damping", "the normal damping")?;
                self.nc[2] = self.num(k + 3, "Poisson's ratio", "Poisson's ratio")?;
                self.nc[3] = self.num(k + 4, "the surface energy", "the surface energy")?;
                Ok(k + 5)
            }
        }
    }

    pub(crate) fn damping(&mut self, k: usize) -> Result<usize, Diagnostic> {
        let m = self.model_word(k, "damping")?;
        let who = format!("{} (damping model)", self.who());
        self.damping =
            Damping::from_name(&m.text).ok_or_else(|| args::unknown(m, &who, Damping::NAMES))?;
        self.damping_word = Some(k + 1);
        Ok(k + 2)
    }

    /// LAMMPS 2025 refuses Tsuji damping with a cohesive normal model (GranularModel::init:
    /// the Tsuji sub-model does not allow cohesion; 2025 §1.16); 2021 accepted it.
    pub(crate) fn check_cohesion(
        &self,
        sem: &crate::engine::version::Semantics,
    ) -> Result<(), Diagnostic> {
        let cohesive = match self.normal {
            Some(Normal::Dmt) => "dmt",
            Some(Normal::Jkr) => "jkr",
            _ => return Ok(()),
        };
        if !sem.tsuji_refuses_cohesion || self.damping != Damping::Tsuji {
            return Ok(());
        }
        let span = self
            .damping_word
            .map(|k| self.a[k].span)
            .unwrap_or(self.cmd.name.span);
        Err(Diagnostic::error_at(
            span,
            format!("Cannot use tsuji model with a cohesive normal model, {cohesive}"),
        )
        .with_help("LAMMPS 2025 allows tsuji damping only with hooke, hertz and hertz/material"))
    }

    pub(crate) fn tangential(&mut self, k: usize) -> Result<usize, Diagnostic> {
        let m = self.model_word(k, "tangential")?;
        let who = format!("{} (tangential model)", self.who());
        let model = Tangential::from_name(&m.text)
            .ok_or_else(|| args::unknown(m, &who, Tangential::NAMES))?;
        self.tangential = Some(model);
        let xgammat = "the tangential damping ratio x_gammat";
        let mu = "the friction coefficient";
        if model == Tangential::LinearNoHistory {
            self.need(k, 3, "tangential linear_nohistory")?;
            self.tc[0] = 0.0;
            self.tc[1] = self.num(k + 2, xgammat, "x_gammat")?;
            self.tc[2] = self.num(k + 3, mu, mu)?;
            return Ok(k + 4);
        }
        self.need(k, 4, &format!("tangential {}", m.text))?;
        self.tangential_history = true;
        self.kt_null = false;
        let ktw = self.word(k + 2, "kt")?;
        if model.mindlin() && ktw.text == "NULL" {
            self.kt_null = true;
            self.kt_word = Some(k + 2);
            self.tc[0] = match self.dialect {
                Dialect::PairCoeff => -1.0,
                Dialect::Wall(law) => self.wall_kt_null(ktw, &law)?,
            };
        } else {
            self.tc[0] = self.num(k + 2, "the tangential stiffness kt", "kt")?;
        }
        self.tc[1] = self.num(k + 3, xgammat, "x_gammat")?;
        self.tc[2] = self.num(k + 4, mu, mu)?;
        Ok(k + 5)
    }

    /// The wall's Mindlin `NULL` stiffness, from the material normal model given before.
    fn wall_kt_null(&self, ktw: &Word, law: &Variant) -> Result<f64, Diagnostic> {
        match self.normal {
            Some(Normal::Hooke | Normal::Hertz) => Err(Diagnostic::error_at(ktw.span, "NULL setting for Mindlin tangential stiffness requires a normal contact model that specifies material properties")),
            None => Err(Diagnostic::error_at(ktw.span, "fix wall/gran: give the material normal model before `tangential ... NULL` (LAMMPS would read an unset modulus)")),
            Some(_) => Ok((law.kt_mindlin_null)(self.nc[0], self.nc[2])),
        }
    }

    pub(crate) fn rolling(&mut self, k: usize) -> Result<usize, Diagnostic> {
        let m = self.model_word(k, "rolling")?;
        match m.text.as_str() {
            "none" => {
                self.roll = Roll::None;
                Ok(k + 2)
            }
            "sds" => {
                self.need(k, 4, "rolling sds")?;
                self.roll = Roll::Sds;
                self.roll_history = true;
                let c = "rolling coefficient";
                self.rc[0] = self.num(k + 2, "the rolling stiffness", c)?;
                self.rc[1] = self.num(k + 3, "the rolling damping", c)?;
                self.rc[2] = self.num(k + 4, "the rolling friction", c)?;
                Ok(k + 5)
            }
            _ => Err(args::unknown(
                m,
                &format!("{} (rolling model)", self.who()),
                &["none", "sds"],
            )),
        }
    }

    pub(crate) fn twisting(&mut self, k: usize) -> Result<usize, Diagnostic> {
        let m = self.model_word(k, "twisting")?;
        match m.text.as_str() {
            "none" => {
                self.twist = Twist::None;
                Ok(k + 2)
            }
            "marshall" => {
                self.twist = Twist::Marshall;
                self.twist_history = true;
                Ok(k + 2)
            }
            "sds" => {
                self.need(k, 4, "twisting sds")?;
                self.twist = Twist::Sds;
                self.twist_history = true;
                let c = "twisting coefficient";
                self.twc[0] = self.num(k + 2, "the twisting stiffness", c)?;
                self.twc[1] = self.num(k + 3, "the twisting damping", c)?;
                self.twc[2] = self.num(k + 4, "the twisting friction", c)?;
                Ok(k + 5)
            }
            _ => Err(args::unknown(
                m,
                &format!("{} (twisting model)", self.who()),
                &["none", "marshall", "sds"],
            )),
        }
    }

    /// pair_coeff's checks after the last block, and the stored coefficients (material
    /// stiffness and the Tsuji conversion applied once, as pair granular does).
    /// `sem`: the release whose Tsuji polynomial sum the damping takes (2025 §1.3).
    pub(crate) fn finish_pair(
        self,
        sem: &crate::engine::version::Semantics,
    ) -> Result<PairCoeff, Diagnostic> {
        self.check_cohesion(sem)?;
        let (a, cmd) = (self.a, self.cmd);
        let ModelBlocks {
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
            tsuji_alpha_in(sem, nc[1])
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
            emix: if material {
                (Variant::PAIR.emix_material)(nc[0], nc[2])
            } else {
                0.0
            },
            kt,
            xgammat: tc[1],
            mu: tc[2],
            roll_coeffs: rc,
            twist_coeffs: twc,
            cutoff: cutoff_one,
        })
    }

    /// The wall's coefficients as FixWallGran stores them: the material stiffness under
    /// the wall's law, ν and the surface energy as last given, no modulus, the damping
    /// as given (the caller applies Tsuji). None without a normal and a tangential model.
    pub(crate) fn finish_wall(&self, limit_damping: bool) -> Option<PairCoeff> {
        let law = match self.dialect {
            Dialect::Wall(law) => law,
            Dialect::PairCoeff => Variant::PAIR,
        };
        let (normal, tangential) = (self.normal?, self.tangential?);
        let nc = self.nc;
        let kn = if matches!(normal, Normal::Hooke | Normal::Hertz) {
            nc[0]
        } else {
            (law.kn_material)(nc[0], nc[2])
        };
        Some(PairCoeff {
            normal,
            damping: self.damping,
            tangential,
            roll: self.roll,
            twist: self.twist,
            limit_damping,
            kn,
            damp: nc[1],
            cohesion: nc[3],
            emod: 0.0,
            poiss: nc[2],
            emix: if matches!(normal, Normal::Hooke | Normal::Hertz) {
                0.0
            } else {
                (law.emix_material)(nc[0], nc[2])
            },
            kt: self.tc[0],
            xgammat: self.tc[1],
            mu: self.tc[2],
            roll_coeffs: self.rc,
            twist_coeffs: self.twc,
            cutoff: -1.0,
        })
    }
}
