//! LIGGGHTS `fix ID group property/global NAME STYLE [NCOLS] VALUES...`: the material
//! table (youngsModulus, poissonsRatio, coefficientRestitution, coefficientFriction,
//! characteristicVelocity, ...) that LIGGGHTS's contact models read at init
//! (LIGGGHTS-PUBLIC 3.8.0 `FixPropertyGlobal`, `global_properties.cpp`).
//!
//! The values are kept as given; the effective per-type-pair quantities (Y*, G*, β) are
//! derived by the pair style at run init, as LIGGGHTS does (see
//! `pair::liggghts::Materials`, materials.rs).

/// Support rows of LIGGGHTS's material-table fixes.
pub(crate) const REGISTRY: &[crate::registry::Entry] = {
    use crate::registry::{e, Kind::Fix, Support::Full};
    &[
        e(
            "property/global",
            Fix,
            Full,
            "LIGGGHTS: scalar, vector, peratomtype, matrix, peratomtypepair",
        ),
        e(
            "custom_property/global",
            Fix,
            Full,
            "LIGGGHTS: as property/global",
        ),
    ]
};

use crate::diag::Diagnostic;
use crate::engine::setup::args;
use crate::script::command::Command;

/// How a property/global stores its values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PropStyle {
    Scalar,
    /// `vector` or `peratomtype` / `atomtype` (per-type when `per_type`).
    Vector {
        per_type: bool,
    },
    /// `matrix NCOLS` or `peratomtypepair NCOLS` (symmetric, per type pair).
    Matrix {
        ncols: usize,
        per_type_pair: bool,
    },
}

/// One `fix property/global`.
#[derive(Clone, Debug, PartialEq)]
pub struct GlobalProperty {
    pub fix_id: String,
    pub name: String,
    pub style: PropStyle,
    pub values: Vec<f64>,
}

/// Every property/global of the deck, in definition order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Props {
    pub list: Vec<GlobalProperty>,
}

/// The fix style names LIGGGHTS accepts for this command.
pub const STYLES: &[&str] = &["property/global", "custom_property/global"];

impl GlobalProperty {
    /// Parse `fix ID group property/global NAME STYLE [NCOLS] v1 v2 ...`.
    pub fn parse(cmd: &Command) -> Result<Self, Diagnostic> {
        let a = &cmd.args;
        if a.len() < 6 {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Illegal fix property/global command, not enough arguments",
            )
            .with_help("fix ID group property/global NAME scalar|vector|peratomtype|matrix|peratomtypepair [NCOLS] values..."));
        }
        let name = a[3].text.clone();
        let (style, first) = match a[4].text.as_str() {
            "scalar" => (PropStyle::Scalar, 5),
            "vector" => (PropStyle::Vector { per_type: false }, 5),
            "peratomtype" | "atomtype" => (PropStyle::Vector { per_type: true }, 5),
            "matrix" | "peratomtypepair" | "atomtypepair" => {
                let n = args::int(&a[5], "number of columns")?;
                if n <= 0 {
                    return Err(Diagnostic::error_at(
                        a[5].span,
                        "fix property/global: the number of columns must be > 0",
                    ));
                }
                let per_type_pair = a[4].text != "matrix";
                (
                    PropStyle::Matrix {
                        ncols: n as usize,
                        per_type_pair,
                    },
                    6,
                )
            }
            _ => {
                return Err(args::unknown(
                    &a[4],
                    "fix property/global",
                    &[
                        "scalar",
                        "vector",
                        "peratomtype",
                        "atomtype",
                        "matrix",
                        "peratomtypepair",
                        "atomtypepair",
                    ],
                ))
            }
        };
        let mut values = Vec::new();
        for w in &a[first..] {
            values.push(args::float(w, &format!("a value of {name}"))?);
        }
        if values.is_empty() {
            return Err(Diagnostic::error_at(
                a[4].span,
                "Illegal fix property/global command, not enough arguments",
            ));
        }
        if let PropStyle::Matrix {
            ncols,
            per_type_pair,
        } = style
        {
            if values.len() % ncols != 0 {
                return Err(Diagnostic::error_at(
                    a[5].span,
                    "fix property/global: the number of default values must be a multiple of nCols.",
                ));
            }
            let nrows = values.len() / ncols;
            if per_type_pair {
                if nrows != ncols {
                    return Err(Diagnostic::error_at(
                        a[5].span,
                        "per-atomtype property matrix must be symmetric, i.e. N atom types require you to define N columns and N rows with N*N total values",
                    ));
                }
                for r in 0..nrows {
                    for c in 0..ncols {
                        if values[r * ncols + c] != values[c * ncols + r] {
                            return Err(Diagnostic::error_at(
                                a[first + r * ncols + c].span,
                                "per-atomtype property matrix must be symmetric",
                            ));
                        }
                    }
                }
            }
        }
        Ok(GlobalProperty {
            fix_id: a[0].text.clone(),
            name,
            style,
            values,
        })
    }
}

impl Props {
    /// Add (or replace, same fix ID) a property. LIGGGHTS refuses two fixes that register
    /// the same name.
    pub fn add(&mut self, p: GlobalProperty, cmd: &Command) -> Result<(), Diagnostic> {
        if let Some(k) = self.list.iter().position(|q| q.fix_id == p.fix_id) {
            self.list[k] = p;
            return Ok(());
        }
        if self.list.iter().any(|q| q.name == p.name) {
            return Err(Diagnostic::error_at(
                cmd.args.get(3).map(|w| w.span).unwrap_or(cmd.name.span),
                "There is already a fix that registers a variable of the same name",
            ));
        }
        self.list.push(p);
        Ok(())
    }

    /// `unfix ID`; true when the ID was a property/global.
    pub fn remove(&mut self, fix_id: &str) -> bool {
        match self.list.iter().position(|q| q.fix_id == fix_id) {
            Some(k) => {
                self.list.remove(k);
                true
            }
            None => false,
        }
    }

    pub fn has_fix(&self, fix_id: &str) -> bool {
        self.list.iter().any(|q| q.fix_id == fix_id)
    }

    fn find(&self, name: &str, caller: &str) -> Result<&GlobalProperty, Diagnostic> {
        self.list.iter().find(|q| q.name == name).ok_or_else(|| {
            Diagnostic::error(format!(
                "Could not locate a fix/property storing value(s) for {name} as requested by {caller}."
            ))
            .with_help(format!(
                "add `fix m all property/global {name} ...` before the run"
            ))
        })
    }

    /// LIGGGHTS's FixPropertyGlobal::init at each run: a per-type vector holds exactly one
    /// value per atom type, a per-type-pair matrix exactly ntypes² (longer ones too are
    /// refused, though the pair reads only the first values).
    pub fn check_lengths(&self, ntypes: usize) -> Result<(), Diagnostic> {
        for p in &self.list {
            let (expected, what) = match p.style {
                PropStyle::Vector { per_type: true } => (ntypes, "(= number of atom types)"),
                PropStyle::Matrix {
                    per_type_pair: true,
                    ..
                } => (
                    ntypes * ntypes,
                    "( = number of atom types * number of atom types)",
                ),
                _ => continue,
            };
            if p.values.len() != expected {
                return Err(Diagnostic::error(format!(
                    "Fix property/global (id {}): Fix property/global: Length not correct for \
                     variable {}, length should be equal to {expected} {what}",
                    p.fix_id, p.name
                )));
            }
        }
        Ok(())
    }

    /// A per-type vector, index 1..=ntypes (index 0 unused).
    pub fn per_type(
        &self,
        name: &str,
        ntypes: usize,
        caller: &str,
    ) -> Result<Vec<f64>, Diagnostic> {
        let p = self.find(name, caller)?;
        if !matches!(p.style, PropStyle::Vector { .. }) {
            return Err(Diagnostic::error(format!(
                "Fix property/global (id {}): peratomtype style required for fix property/global variable {name} for usage with {caller}",
                p.fix_id
            )));
        }
        if p.values.len() < ntypes {
            return Err(Diagnostic::error(format!(
                "Fix property/global (id {}): Length not sufficient for variable {name} for usage with {caller}",
                p.fix_id
            ))
            .with_help(format!("give one value per atom type ({ntypes})")));
        }
        let mut v = vec![0.0; ntypes + 1];
        v[1..=ntypes].copy_from_slice(&p.values[..ntypes]);
        Ok(v)
    }

    /// A per-type-pair matrix, index i*(ntypes+1)+j for 1 ≤ i, j ≤ ntypes.
    pub fn per_type_pair(
        &self,
        name: &str,
        ntypes: usize,
        caller: &str,
    ) -> Result<Vec<f64>, Diagnostic> {
        let p = self.find(name, caller)?;
        let PropStyle::Matrix { ncols, .. } = p.style else {
            return Err(Diagnostic::error(format!(
                "Fix property/global (id {}): peratomtypepair style required for fix property/global variable {name} for usage with {caller}",
                p.fix_id
            )));
        };
        let nrows = p.values.len() / ncols;
        if nrows < ntypes || ncols < ntypes {
            return Err(Diagnostic::error(format!(
                "Fix property/global (id {}): Length not sufficient for variable {name} for usage with {caller}",
                p.fix_id
            ))
            .with_help(format!(
                "give an {ntypes}x{ntypes} matrix: peratomtypepair {ntypes} followed by {} values",
                ntypes * ntypes
            )));
        }
        let n1 = ntypes + 1;
        let mut m = vec![0.0; n1 * n1];
        for i in 1..=ntypes {
            for j in 1..=ntypes {
                m[i * n1 + j] = p.values[(i - 1) * ncols + (j - 1)];
            }
        }
        Ok(m)
    }

    /// A scalar property.
    pub fn scalar(&self, name: &str, caller: &str) -> Result<f64, Diagnostic> {
        let p = self.find(name, caller)?;
        match (p.style, p.values.first()) {
            (PropStyle::Scalar, Some(&v)) => Ok(v),
            _ => Err(Diagnostic::error(format!(
                "Fix property/global (id {}): scalar style required for fix property/global variable {name} for usage with {caller}",
                p.fix_id
            ))),
        }
    }
}
