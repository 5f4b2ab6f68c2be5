//! `compute` styles on the setup/output side: temp, ke, erotate/sphere, pressure, pe,
//! stress/atom, contact/atom, property/atom, reduce and pair/local. They are evaluated on demand at
//! output time, in LAMMPS's summation order (serial, local atom order).
//!
//! Each style lives in its own file: its registry row, its parser and a type implementing
//! [`ComputeStyle`] (what it provides and how it evaluates). [`STYLES`] pairs every name
//! `compute` accepts with its parser, so a new style touches no other file but this list.

mod chunk_atom;
mod contact_atom;
mod coord_atom;
mod erotate_sphere;
mod ke;
pub(crate) mod msd;
mod pair_local;
mod pe;
mod pressure;
mod property_atom;
mod reduce;
mod stress_atom;
mod temp;
mod temp_sphere;
mod wildcards;

pub(crate) use chunk_atom::ChunkAtom;
pub use pair_local::PairValue;
pub(crate) use pe::Pe;
pub(crate) use pressure::Pressure;
pub use reduce::{ReduceInput, ReduceMode};
pub(crate) use temp::Temp;

use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal};
use crate::engine::Engine;
use crate::registry::{Entry, Kind, Support};
use crate::script::command::{Command, Word};
use crate::script::vars::variables::Variables;

/// `compute erotate/sphere` and `temp/sphere` inertia prefactor: always 0.4.
const INERTIA: f64 = 0.4;
/// LAMMPS's "huge" initial value for reduce min/max.
const BIG: f64 = 1.0e20;

/// The words of one `compute ID group style args...` a style's parser reads.
#[derive(Clone, Copy)]
pub(crate) struct StyleArgs<'a> {
    pub cmd: &'a Command,
    /// The words after the style name.
    pub args: &'a [Word],
    pub style_w: &'a Word,
    pub group_w: &'a Word,
    /// The variables defined so far (a style that names one checks it at once).
    pub vars: &'a Variables,
}

impl StyleArgs<'_> {
    /// The styles that take no arguments (temp, ke, erotate/sphere, pe, contact/atom).
    fn no_args(&self) -> Result<(), Diagnostic> {
        if let Some(extra) = self.args.first() {
            if self.style_w.text != "pe" {
                return Err(illegal(
                    self.cmd,
                    extra,
                    "this compute style takes no arguments",
                ));
            }
            return Err(err_at(
                extra,
                "compute pe keywords are not supported by lmp-rs yet",
            ));
        }
        Ok(())
    }
}

/// Parses a style's arguments into its [`ComputeStyle`].
pub(crate) type Parser = fn(&Engine, &StyleArgs) -> Result<Box<dyn ComputeStyle>, Diagnostic>;

/// Every compute style lmp-rs runs, with its parser.
pub(crate) const STYLES: &[(&str, Parser)] = &[
    ("temp", temp::parse),
    ("ke", ke::parse),
    ("erotate/sphere", erotate_sphere::parse),
    ("pe", pe::parse),
    ("contact/atom", contact_atom::parse),
    ("pressure", pressure::parse),
    ("stress/atom", stress_atom::parse),
    ("property/atom", property_atom::parse),
    ("reduce", reduce::parse),
    ("pair/local", pair_local::parse),
    ("temp/sphere", temp_sphere::parse),
    ("chunk/atom", chunk_atom::parse),
    ("coord/atom", coord_atom::parse),
    ("msd", msd::parse),
];

/// Support rows of the compute commands.
pub(crate) const COMMANDS: &[Entry] = &[
    crate::registry::e("compute", Kind::Command, Support::Full, ""),
    crate::registry::e("uncompute", Kind::Command, Support::Full, ""),
    crate::registry::e(
        "compute_modify",
        Kind::Command,
        Support::Full,
        "extra/dof, dynamic/dof",
    ),
];

/// The registry rows of the styles above, each declared beside its code.
pub(crate) const REGISTRY: &[&[Entry]] = &[
    temp::REGISTRY,
    temp_sphere::REGISTRY,
    ke::REGISTRY,
    erotate_sphere::REGISTRY,
    pe::REGISTRY,
    pressure::REGISTRY,
    stress_atom::REGISTRY,
    contact_atom::REGISTRY,
    property_atom::REGISTRY,
    pair_local::REGISTRY,
    reduce::REGISTRY,
    chunk_atom::REGISTRY,
    coord_atom::REGISTRY,
    msd::REGISTRY,
];

/// What other computes a compute reads when it is evaluated (an output closes over them).
pub(crate) enum Reads {
    Computes(Vec<String>),
    /// An atom-style variable input may reference any compute.
    Any,
}

/// One compute style: what it provides to thermo, dumps, variables and other computes,
/// and how it is evaluated. Each style implements it in its own file; an evaluator a style
/// lacks answers `Ok(None)`, which the caller turns into LAMMPS's "does not compute" error.
pub(crate) trait ComputeStyle: std::fmt::Debug + 'static {
    fn name(&self) -> &'static str;
    fn has_scalar(&self) -> bool {
        false
    }
    /// Length of the global vector (0 = none).
    fn vector_len(&self) -> usize {
        0
    }
    /// `Some(0)` per-atom vector, `Some(n)` per-atom array with n columns, `None` none.
    fn peratom_cols(&self) -> Option<usize> {
        None
    }
    /// `Some(0)` local vector, `Some(n)` local array with n columns, `None` no local data.
    fn local_cols(&self) -> Option<usize> {
        None
    }
    /// Whether thermo `norm yes` divides the scalar by N.
    fn extensive_scalar(&self) -> bool {
        false
    }
    fn extensive_vector(&self) -> bool {
        false
    }
    /// A temperature compute (usable as temp-ID by pressure and thermo_modify temp).
    fn is_temperature(&self) -> bool {
        false
    }
    /// Needs the global virial on the steps it is evaluated.
    fn needs_virial_global(&self) -> bool {
        false
    }
    /// Needs the per-atom virial on the steps it is evaluated.
    fn needs_virial_atom(&self) -> bool {
        false
    }
    /// Reads only the atoms' own attributes, so it can be evaluated mid-step.
    fn reads_only_atoms(&self) -> bool {
        false
    }
    /// Asks the neighbour code for an occasional list (the run summary lists it).
    fn occasional_list(&self) -> bool {
        false
    }
    /// That occasional list is a full one (coord/atom), not a copy of the pair's half list.
    fn full_list(&self) -> bool {
        false
    }
    /// The size of its full list when last built (Finish's FullNghs).
    fn full_neighs(&self) -> Option<usize> {
        None
    }
    fn reads(&self) -> Reads {
        Reads::Computes(Vec::new())
    }
    /// The degrees of freedom of a temperature compute now (`c` is this compute).
    fn current_dof(&self, _engine: &Engine, _c: &Compute) -> Option<f64> {
        None
    }
    fn scalar(
        &self,
        _engine: &mut Engine,
        _at: Invocation,
        _vars: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        Ok(None)
    }
    /// Element `i` (1-based, checked against [`ComputeStyle::vector_len`]).
    fn vector(
        &self,
        _engine: &mut Engine,
        _at: Invocation,
        _i: usize,
        _vars: Option<&mut Variables>,
    ) -> Result<Option<f64>, Diagnostic> {
        Ok(None)
    }
    /// Column `col` (0 = the per-atom vector, else 1-based, checked against
    /// [`ComputeStyle::peratom_cols`]).
    fn peratom(
        &self,
        _engine: &mut Engine,
        _at: Invocation,
        _col: usize,
    ) -> Result<Option<Vec<f64>>, Diagnostic> {
        Ok(None)
    }
    fn as_any(&self) -> &dyn std::any::Any;
    fn as_any_mut(&mut self) -> &mut dyn std::any::Any;
    fn clone_box(&self) -> Box<dyn ComputeStyle>;
}

impl Clone for Box<dyn ComputeStyle> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// The compute being evaluated: its index in the engine's list and its group's bit.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Invocation {
    pub idx: usize,
    pub bit: u32,
}

/// The boilerplate every [`ComputeStyle`] implementation shares.
macro_rules! compute_style_any {
    () => {
        fn as_any(&self) -> &dyn std::any::Any {
            self
        }
        fn as_any_mut(&mut self) -> &mut dyn std::any::Any {
            self
        }
        fn clone_box(&self) -> Box<dyn super::ComputeStyle> {
            Box::new(self.clone())
        }
    };
}
pub(crate) use compute_style_any;

#[derive(Clone, Debug)]
pub struct Compute {
    pub id: String,
    pub group: String,
    pub(crate) style: Box<dyn ComputeStyle>,
    /// Step of the last evaluation (LAMMPS `invoked_*`), for "not current" checks.
    pub invoked: Option<i64>,
    /// Values computed at a step, reused while the step is unchanged (LAMMPS returns a
    /// compute's stored result when it was already invoked on this step).
    pub cache: ComputeCache,
    /// `compute_modify extra/dof` (None: the dimension) and `dynamic/dof`.
    pub extra_dof: Option<f64>,
    pub dynamic_dof: bool,
    /// Temperature computes: dof counted at the last run init.
    pub dof_at_init: Option<f64>,
    /// Distinguishes a compute from an earlier one with the same ID (neighbour
    /// requests are per compute object in LAMMPS).
    pub serial: u64,
}

#[derive(Clone, Debug, Default)]
pub struct ComputeCache {
    pub scalar: Option<(i64, f64)>,
    pub vector: Option<(i64, Vec<f64>)>,
    /// (step, column, values).
    pub peratom: Vec<(i64, usize, Vec<f64>)>,
    /// (step, rows) of a local compute.
    pub local: Option<(i64, std::rc::Rc<Vec<Vec<f64>>>)>,
}

impl Compute {
    pub fn has_scalar(&self) -> bool {
        self.style.has_scalar()
    }
    pub fn vector_len(&self) -> usize {
        self.style.vector_len()
    }
    pub fn peratom_cols(&self) -> Option<usize> {
        self.style.peratom_cols()
    }
    pub fn local_cols(&self) -> Option<usize> {
        self.style.local_cols()
    }
    pub fn extensive_scalar(&self) -> bool {
        self.style.extensive_scalar()
    }
    pub fn extensive_vector(&self) -> bool {
        self.style.extensive_vector()
    }
    pub fn is_temperature(&self) -> bool {
        self.style.is_temperature()
    }
    pub fn needs_virial_global(&self) -> bool {
        self.style.needs_virial_global()
    }
    pub fn needs_virial_atom(&self) -> bool {
        self.style.needs_virial_atom()
    }
    /// The style's own value, when it is of type `T` (a style-specific setting).
    pub(crate) fn get<T: 'static>(&self) -> Option<&T> {
        self.style.as_any().downcast_ref::<T>()
    }
}

impl Engine {
    pub(crate) fn find_compute(&self, id: &str) -> Option<usize> {
        self.computes.iter().position(|c| c.id == id)
    }

    /// `compute ID group style args...`
    pub(crate) fn cmd_compute(
        &mut self,
        cmd: &Command,
        vars: &Variables,
    ) -> Result<(), Diagnostic> {
        let id_w = cmd.arg(0, "compute ID")?;
        let group_w = cmd.arg(1, "group ID")?;
        let style_w = cmd.arg(2, "compute style")?;
        if !id_w
            .text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(err_at(
                id_w,
                "Compute ID must be alphanumeric or underscore characters",
            ));
        }
        if self.world.group_bit(&group_w.text).is_none() {
            return Err(err_at(group_w, "Could not find compute group ID"));
        }
        if self.find_compute(&id_w.text).is_some() {
            return Err(err_at(id_w, format!("Reuse of compute ID '{}'", id_w.text)));
        }
        let args = &cmd.args[3..];
        let style = match STYLES.iter().find(|(name, _)| *name == style_w.text) {
            Some((_, parse)) => parse(
                self,
                &StyleArgs {
                    cmd,
                    args,
                    style_w,
                    group_w,
                    vars,
                },
            )?,
            None => return Err(unknown_style(style_w)),
        };
        self.compute_serial += 1;
        self.computes.push(Compute {
            serial: self.compute_serial,
            id: id_w.text.clone(),
            group: group_w.text.clone(),
            style,
            invoked: None,
            cache: ComputeCache::default(),
            extra_dof: None,
            dynamic_dof: false,
            dof_at_init: None,
        });
        Ok(())
    }

    fn temp_reference(&self, w: &Word, missing: &str) -> Result<Option<String>, Diagnostic> {
        if w.text == "NULL" {
            return Ok(None);
        }
        let idx = self
            .find_compute(&w.text)
            .ok_or_else(|| err_at(w, missing))?;
        if !self.computes[idx].is_temperature() {
            return Err(err_at(
                w,
                "Compute temperature ID does not compute temperature",
            ));
        }
        Ok(Some(w.text.clone()))
    }

    /// `uncompute ID`.
    pub(crate) fn cmd_uncompute(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "compute ID")?;
        let idx = self
            .find_compute(&id.text)
            .ok_or_else(|| err_at(id, format!("Could not find uncompute ID '{}'", id.text)))?;
        self.computes.remove(idx);
        Ok(())
    }

    fn group_bit_of(&self, group: &str) -> Result<u32, Diagnostic> {
        self.world.group_bit(group).ok_or_else(|| {
            Diagnostic::error(format!(
                "Group '{group}' used by a compute no longer exists"
            ))
        })
    }

    pub(crate) fn compute_by_id(&self, id: &str) -> Result<usize, Diagnostic> {
        self.find_compute(id)
            .ok_or_else(|| Diagnostic::error(format!("Could not find compute ID '{id}'")))
    }

    /// `compute_modify ID extra/dof N | dynamic/dof yes|no`.
    pub(crate) fn cmd_compute_modify(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "compute ID")?;
        let ci = self
            .find_compute(&id.text)
            .ok_or_else(|| err_at(id, "Could not find compute_modify ID"))?;
        if cmd.args.len() < 2 {
            return Err(illegal(cmd, id, "no keywords"));
        }
        let mut i = 1;
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            let v = cmd.arg(i + 1, "keyword value")?;
            match kw.text.as_str() {
                "extra" | "extra/dof" => {
                    self.computes[ci].extra_dof = Some(crate::engine::setup::args::parse_f64(v)?)
                }
                "dynamic" | "dynamic/dof" => {
                    self.computes[ci].dynamic_dof =
                        crate::engine::setup::args::parse_yes_no(cmd, v)?
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
            i += 2;
        }
        Ok(())
    }

    /// Start of an output pass (a thermo line, a dump snapshot): LAMMPS recomputes every
    /// compute the pass uses, even if it was invoked earlier on the same step.
    pub(crate) fn clear_compute_caches(&mut self) {
        for c in &mut self.computes {
            c.cache = ComputeCache::default();
        }
    }

    /// Global scalar of compute `idx` (cached per step).
    pub(crate) fn compute_scalar(
        &mut self,
        idx: usize,
        vars: Option<&mut Variables>,
    ) -> Result<f64, Diagnostic> {
        let step = self.world.ntimestep;
        if let Some((s, v)) = self.computes.get(idx).and_then(|c| c.cache.scalar) {
            if s == step {
                return Ok(v);
            }
        }
        let v = self.compute_scalar_raw(idx, vars)?;
        if let Some(c) = self.computes.get_mut(idx) {
            c.cache.scalar = Some((step, v));
        }
        Ok(v)
    }

    /// Global vector element `i` (1-based) of compute `idx`; the whole vector is
    /// computed at once and cached per step.
    pub(crate) fn compute_vector(
        &mut self,
        idx: usize,
        i: usize,
        mut vars: Option<&mut Variables>,
    ) -> Result<f64, Diagnostic> {
        let step = self.world.ntimestep;
        let n = self.computes.get(idx).map(|c| c.vector_len()).unwrap_or(0);
        let cached = self.computes.get(idx).and_then(|c| c.cache.vector.clone());
        let values = match cached {
            Some((s, v)) if s == step => v,
            _ => {
                let mut v = Vec::with_capacity(n);
                for k in 1..=n {
                    v.push(self.compute_vector_raw(idx, k, vars.as_deref_mut())?);
                }
                if let Some(c) = self.computes.get_mut(idx) {
                    c.cache.vector = Some((step, v.clone()));
                }
                v
            }
        };
        if n == 0 {
            return self.compute_vector_raw(idx, i, vars);
        }
        values.get(i.wrapping_sub(1)).copied().ok_or_else(|| {
            Diagnostic::error(format!(
                "Compute {} vector is accessed out-of-range",
                self.computes[idx].id
            ))
        })
    }

    /// Per-atom column `col` (0 = vector) of compute `idx`, cached per step.
    pub(crate) fn compute_peratom(
        &mut self,
        idx: usize,
        col: usize,
        vars: Option<&mut Variables>,
    ) -> Result<Vec<f64>, Diagnostic> {
        let step = self.world.ntimestep;
        if let Some(c) = self.computes.get(idx) {
            if let Some((_, _, v)) = c
                .cache
                .peratom
                .iter()
                .find(|(s, k, _)| *s == step && *k == col)
            {
                return Ok(v.clone());
            }
        }
        let v = self.compute_peratom_raw(idx, col, vars)?;
        if let Some(c) = self.computes.get_mut(idx) {
            c.cache.peratom.retain(|(s, _, _)| *s == step);
            c.cache.peratom.push((step, col, v.clone()));
        }
        Ok(v)
    }

    /// Compute `idx`, cloned so that its style can borrow the engine while it evaluates.
    fn compute_clone(&self, idx: usize) -> Result<Compute, Diagnostic> {
        self.computes
            .get(idx)
            .cloned()
            .ok_or_else(|| Diagnostic::error("invalid compute"))
    }

    fn invocation(&self, idx: usize, c: &Compute) -> Result<Invocation, Diagnostic> {
        let bit = self.group_bit_of(&c.group)?;
        Ok(Invocation { idx, bit })
    }

    fn mark_invoked(&mut self, idx: usize) {
        let step = self.world.ntimestep;
        if let Some(cm) = self.computes.get_mut(idx) {
            cm.invoked = Some(step);
        }
    }

    /// Global scalar of compute `idx`.
    fn compute_scalar_raw(
        &mut self,
        idx: usize,
        vars: Option<&mut Variables>,
    ) -> Result<f64, Diagnostic> {
        let c = self.compute_clone(idx)?;
        let at = self.invocation(idx, &c)?;
        let value = match c.has_scalar() {
            true => c.style.scalar(self, at, vars)?,
            false => None,
        }
        .ok_or_else(|| Diagnostic::error(format!("Compute {} does not compute a scalar", c.id)))?;
        self.mark_invoked(idx);
        Ok(value)
    }

    /// Global vector element `i` (1-based) of compute `idx`.
    fn compute_vector_raw(
        &mut self,
        idx: usize,
        i: usize,
        vars: Option<&mut Variables>,
    ) -> Result<f64, Diagnostic> {
        let c = self.compute_clone(idx)?;
        let n = c.vector_len();
        let not_vector =
            || Diagnostic::error(format!("Compute {} does not compute a vector", c.id));
        if n == 0 {
            return Err(not_vector());
        }
        if i == 0 || i > n {
            return Err(Diagnostic::error(format!(
                "Compute {} vector is accessed out-of-range",
                c.id
            )));
        }
        let at = self.invocation(idx, &c)?;
        let value = c.style.vector(self, at, i, vars)?.ok_or_else(not_vector)?;
        self.mark_invoked(idx);
        Ok(value)
    }

    /// Per-atom values of compute `idx`: column 0 = its per-atom vector, else the
    /// 1-based array column.
    pub(crate) fn compute_peratom_raw(
        &mut self,
        idx: usize,
        col: usize,
        vars: Option<&mut Variables>,
    ) -> Result<Vec<f64>, Diagnostic> {
        let _ = vars;
        let c = self.compute_clone(idx)?;
        let not_peratom =
            || Diagnostic::error(format!("Compute {} does not compute per-atom values", c.id));
        let cols = c.peratom_cols().ok_or_else(not_peratom)?;
        if (cols == 0 && col != 0) || (cols > 0 && (col == 0 || col > cols)) {
            return Err(Diagnostic::error(format!(
                "Compute {} per-atom values are accessed out-of-range",
                c.id
            )));
        }
        let at = self.invocation(idx, &c)?;
        let out = c.style.peratom(self, at, col)?.ok_or_else(not_peratom)?;
        self.mark_invoked(idx);
        Ok(out)
    }
}

/// `compute ID g NAME` with a NAME lmp-rs does not run: "not supported yet" for a style
/// LAMMPS or LIGGGHTS has, "Unrecognized" (with a near name) otherwise.
fn unknown_style(style_w: &Word) -> Diagnostic {
    let other = style_w.text.as_str();
    crate::registry::names::style_diagnostic(
        style_w.span,
        Kind::Compute,
        other,
        format!("Compute style {other} is not supported by lmp-rs yet"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every dispatched name has a registry row and every row is dispatched.
    #[test]
    fn styles_and_rows_agree() {
        let rows: Vec<&Entry> = REGISTRY.iter().flat_map(|r| r.iter()).collect();
        for (name, _) in STYLES {
            assert!(rows.iter().any(|e| e.name == *name), "{name} has no row");
        }
        for e in &rows {
            assert_eq!(e.kind, Kind::Compute);
            assert!(e.support != Support::No, "{}", e.name);
            assert!(
                STYLES.iter().any(|(n, _)| *n == e.name),
                "{} not dispatched",
                e.name
            );
        }
    }
}
