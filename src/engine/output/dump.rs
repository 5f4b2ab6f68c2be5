//! `dump ID group custom|atom|local N file cols...`, `dump_modify`, `undump`,
//! `write_dump`. Text layout as dump_custom.cpp / dump_atom.cpp / dump_local.cpp write
//! it: the ITEM header, bounds with `%-1.16e`, ints `%d` and doubles `%g` separated by
//! single spaces (dump local also ends its column list and every row with a space).

use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the dump commands and dump styles.
pub(crate) const REGISTRY: &[Entry] = &[
    e(
        "local",
        Dump,
        Partial,
        "c_ID, c_ID[i] of local computes (pair/local), index",
    ),
    e("dump", Command, Full, ""),
    e(
        "dump_modify",
        Command,
        Partial,
        "sort id/off, format, every, first, flush, pad, maxfiles",
    ),
    e("undump", Command, Full, ""),
    e("write_dump", Command, Full, "custom and atom styles"),
    e(
        "custom",
        Dump,
        Partial,
        "atom attributes, per-atom c_ID/c_ID[i], f_ID/f_ID[i] of fix ave/atom, v_name",
    ),
    e("atom", Dump, Full, "scaled coordinates"),
];

use super::dump_file::{DumpTarget, Sink};
use super::dump_image::ImageSpec;
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal, parse_i64};
use crate::engine::state::atomfield::AtomField;
use crate::engine::version::LogLayout;
use crate::engine::Engine;
use crate::io::printf::{c_format, c_format_extra_ok, FmtArg};
use crate::script::command::{Command, Env};
use crate::script::vars::variables::Variables;

#[derive(Clone, Debug, PartialEq)]
pub enum DumpColumn {
    Atom(AtomField),
    /// Scaled position (dump atom): (x − lo)/L.
    Scaled(usize),
    /// Per-atom compute, column 0 = its vector.
    Compute(String, usize),
    Variable(String),
    /// Per-atom values of a fix ave/atom, column 0 = its vector.
    Fix(String, usize),
    /// Dump local: a local compute, column 0 = its vector.
    Local(String, usize),
    /// Dump local `index`: the row number, from 1.
    Index,
    /// LIGGGHTS `f_Temp`, `f_heatFlux`, `f_heatSource` (or `f_ID` of fix heat/gran),
    /// `[0]` allowed: the per-atom values fix heat/gran keeps.
    Heat(String),
}

impl DumpColumn {
    pub(super) fn is_int(&self) -> bool {
        matches!(self, DumpColumn::Atom(f) if f.is_int()) || *self == DumpColumn::Index
    }
}

pub struct Dump {
    pub id: String,
    pub group: String,
    pub every: i64,
    pub path: String,
    pub header: String,
    pub columns: Vec<DumpColumn>,
    pub sort_id: bool,
    pub first: bool,
    pub format_line: Option<Vec<String>>,
    pub format_int: Option<String>,
    pub format_float: Option<String>,
    pub format_column: Vec<Option<String>>,
    pub last_dump: Option<i64>,
    /// The open file of a single-file dump (a multi-file dump opens one per snapshot).
    pub file: Option<Sink>,
    /// The file name: `*` for the step, compression by suffix.
    pub target: DumpTarget,
    /// `dump local`: rows are local-compute entries, not atoms.
    pub local: bool,
    /// Dump local's `ITEM: NUMBER OF <label>` / `ITEM: <label> ...` (`dump_modify label`).
    pub label: String,
    /// `dump image`: its picture settings (the text fields are unused).
    pub image: Option<Box<ImageSpec>>,
    /// `dump custom/vtk` (LIGGGHTS): the VTK arrays; each snapshot is written whole.
    pub vtk: Option<super::dump_vtk::VtkLayout>,
    /// `dump mesh/stl` (LIGGGHTS): the meshes it writes.
    pub stl: Option<Box<super::dump_stl::StlSpec>>,
    /// `dump mesh/vtk` (LIGGGHTS): the mesh and its quantities.
    pub mesh: Option<super::dump_mesh_vtk::MeshDumpSpec>,
}

impl std::fmt::Debug for Dump {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Dump")
            .field("id", &self.id)
            .field("path", &self.path)
            .finish()
    }
}

impl Dump {
    /// printf format of column `j`: column > int/float > line > default.
    fn format_of(&self, j: usize) -> String {
        if let Some(Some(f)) = self.format_column.get(j) {
            return f.clone();
        }
        let is_int = self.columns.get(j).map(|c| c.is_int()).unwrap_or(false);
        if is_int {
            if let Some(f) = &self.format_int {
                return f.clone();
            }
        } else if let Some(f) = &self.format_float {
            return f.clone();
        }
        if let Some(words) = &self.format_line {
            if let Some(w) = words.get(j) {
                return w.clone();
            }
        }
        if is_int {
            "%d".into()
        } else {
            "%g".into()
        }
    }

    /// Write one snapshot's bytes: its own file for a multi-file dump, else after the
    /// previous snapshots in the open file (images too, as LAMMPS writes them).
    pub(super) fn write_snapshot(&mut self, step: i64, bytes: &[u8]) -> Result<(), Diagnostic> {
        if self.target.multifile {
            let name = self.target.file_name(step);
            let fail =
                |e: std::io::Error| Diagnostic::error(format!("Cannot open dump file {name}: {e}"));
            let (_, mut sink) = self.target.open_snapshot(step).map_err(fail)?;
            sink.write_all(bytes)
                .and_then(|_| sink.finish())
                .map_err(fail)
        } else if let Some(f) = self.file.as_mut() {
            f.write_all(bytes).and_then(|_| f.flush()).map_err(|e| {
                Diagnostic::error(format!("Error writing dump file {}: {e}", self.path))
            })
        } else {
            Ok(())
        }
    }

    /// The computes this dump evaluates (for virial scheduling).
    pub fn compute_ids(&self) -> Vec<String> {
        self.columns
            .iter()
            .filter_map(|c| match c {
                DumpColumn::Compute(id, _) | DumpColumn::Local(id, _) => Some(id.clone()),
                _ => None,
            })
            .collect()
    }

    pub fn uses_variables(&self) -> bool {
        self.columns
            .iter()
            .any(|c| matches!(c, DumpColumn::Variable(_)))
    }
}

impl Engine {
    pub(super) fn find_dump(&self, id: &str) -> Option<usize> {
        self.dumps.iter().position(|d| d.id == id)
    }

    /// `dump ID group style N file args...`
    pub(crate) fn cmd_dump(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "dump ID")?;
        let group = cmd.arg(1, "group ID")?;
        let style = cmd.arg(2, "dump style")?;
        let every_w = cmd.arg(3, "dump frequency")?;
        let file_w = cmd.arg(4, "dump file name")?;
        if self.find_dump(&id.text).is_some() {
            return Err(err_at(id, format!("Reuse of dump ID '{}'", id.text)));
        }
        if self.world.group_bit(&group.text).is_none() {
            return Err(err_at(group, "Could not find dump group ID"));
        }
        let every = parse_i64(every_w)?;
        if every <= 0 {
            return Err(illegal(cmd, every_w, "dump frequency must be > 0"));
        }
        let mode = self.world.lammps.semantics().dump_compression;
        let target = if style.text == "mesh/stl" {
            super::dump_stl::target(file_w, mode)?
        } else {
            DumpTarget::parse(file_w, mode)?
        };
        let mut image = None;
        let mut vtk = None;
        let mut stl = None;
        let mut mesh = None;
        let (columns, header) = match style.text.as_str() {
            "mesh/vtk" | "mesh/gran/VTK" => {
                let ids: Vec<String> = self
                    .physics
                    .mesh_views()
                    .iter()
                    .map(|v| v.id.to_string())
                    .collect();
                mesh = Some(super::dump_mesh_vtk::parse(file_w, &cmd.args[5..], |id| {
                    ids.iter().any(|m| m == id)
                })?);
                (Vec::new(), String::new())
            }
            "image" | "movie" => {
                if style.text == "movie" {
                    super::dump_movie::check_file(file_w, &target)?;
                }
                image = Some(Box::new(self.parse_dump_image(cmd, env)?));
                (Vec::new(), String::new())
            }
            "atom" => {
                if let Some(extra) = cmd.args.get(5) {
                    return Err(illegal(cmd, extra, "dump atom takes no columns"));
                }
                (
                    vec![
                        DumpColumn::Atom(AtomField::Id),
                        DumpColumn::Atom(AtomField::Type),
                        DumpColumn::Scaled(0),
                        DumpColumn::Scaled(1),
                        DumpColumn::Scaled(2),
                    ],
                    "id type xs ys zs".to_string(),
                )
            }
            "custom" => {
                if cmd.args.len() < 6 {
                    return Err(illegal(
                        cmd,
                        file_w,
                        "dump custom needs at least one column",
                    ));
                }
                let mut cols = Vec::new();
                let words = self.expand_wildcards(&cmd.args[5..], false)?;
                for w in &words {
                    cols.push(self.parse_dump_column(w, &env.vars)?);
                }
                let header = words
                    .iter()
                    .map(|w| w.text.as_str())
                    .collect::<Vec<_>>()
                    .join(" ");
                (cols, header)
            }
            "local" => {
                if cmd.args.len() < 6 {
                    return Err(err_at(file_w, "No dump local arguments specified"));
                }
                let words = self.expand_wildcards(&cmd.args[5..], false)?;
                let mut cols = Vec::new();
                for w in &words {
                    cols.push(self.parse_local_column(w)?);
                }
                if !cols.iter().any(|c| matches!(c, DumpColumn::Local(..))) {
                    return Err(err_at(
                        &cmd.args[5],
                        "Dump local attributes contain no compute or fix",
                    ));
                }
                // 2021's dump_local.cpp keeps a space after every column name; 2025's
                // joins them with one (§7)
                let names: Vec<&str> = words.iter().map(|w| w.text.as_str()).collect();
                let header = match self.world.lammps.semantics().log_layout {
                    LogLayout::Lammps2021 => names.iter().map(|n| format!("{n} ")).collect(),
                    LogLayout::Lammps2025 => names.join(" "),
                };
                (cols, header)
            }
            "custom/vtk" => {
                super::dump_vtk::check_file(file_w)?;
                if cmd.args.len() < 6 {
                    return Err(err_at(file_w, "No dump custom/vtk arguments specified"));
                }
                let words = self.expand_wildcards(&cmd.args[5..], false)?;
                let (cols, layout) = super::dump_vtk::parse_fields(&words, |w| {
                    self.parse_dump_column(w, &env.vars)
                })?;
                vtk = Some(layout);
                (cols, String::new())
            }
            "mesh/stl" => {
                stl = Some(Box::new(self.parse_dump_stl(cmd, env)?));
                (Vec::new(), String::new())
            }
            "xyz" | "cfg" | "netcdf" | "h5md" | "yaml" | "grid" => {
                return Err(err_at(
                    style,
                    format!("Dump style {} is not supported by lmp-rs yet", style.text),
                ))
            }
            other => {
                return Err(crate::registry::names::style_diagnostic(
                    style.span,
                    crate::registry::Kind::Dump,
                    other,
                    format!("Dump style {other} is not supported by lmp-rs yet"),
                ))
            }
        };
        // a movie's ffmpeg starts at the first snapshot, after dump_modify has set its rates
        let movie = image.as_ref().is_some_and(|s| s.movie.is_some());
        let file = if self.dry_run
            || target.multifile
            || vtk.is_some()
            || stl.is_some()
            || mesh.is_some()
            || movie
        {
            None
        } else {
            let f = Sink::open(&file_w.text, target.compressor.as_ref()).map_err(|e| {
                err_at(
                    file_w,
                    format!("Cannot open dump file {}: {e}", file_w.text),
                )
            })?;
            Some(f)
        };
        let n = columns.len();
        self.dumps.push(Dump {
            id: id.text.clone(),
            group: group.text.clone(),
            every,
            path: file_w.text.clone(),
            header,
            columns,
            sort_id: false,
            first: false,
            format_line: None,
            format_int: None,
            format_float: None,
            format_column: vec![None; n],
            last_dump: None,
            file,
            target,
            local: style.text == "local",
            label: "ENTRIES".into(),
            image,
            vtk,
            stl,
            mesh,
        });
        Ok(())
    }

    /// LAMMPS's dump init at each run's setup: a picture dump (not a movie) writes one
    /// file per snapshot, so its name needs a `*`.
    pub(crate) fn dumps_init(&self) -> Result<(), Diagnostic> {
        for d in &self.dumps {
            let still = d.image.as_ref().is_some_and(|s| s.movie.is_none());
            if still && !d.target.multifile {
                let message = match self.world.lammps.semantics().log_layout {
                    LogLayout::Lammps2021 => "Dump image requires one snapshot per file",
                    LogLayout::Lammps2025 => {
                        "Dump image requires file name with '*' requesting one snapshot per file"
                    }
                };
                return Err(Diagnostic::error(message).with_help(format!(
                    "dump {} writes {}: put a * in the name for the step (or use dump movie)",
                    d.id, d.path
                )));
            }
        }
        Ok(())
    }

    /// `undump ID`.
    pub(crate) fn cmd_undump(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "dump ID")?;
        let di = self
            .find_dump(&id.text)
            .ok_or_else(|| err_at(id, "Could not find undump ID"))?;
        let mut d = self.dumps.remove(di);
        if let Some(f) = d.file.as_mut() {
            f.finish().map_err(|e| {
                err_at(
                    id,
                    format!("Error writing dump file {}: {e}", d.target.pattern),
                )
            })?;
        }
        Ok(())
    }

    /// Write dump `di` for the current step.
    pub(crate) fn write_dump(&mut self, di: usize, vars: &mut Variables) -> Result<(), Diagnostic> {
        if self.thermo.liggghts {
            if let Some(d) = self.dumps.get_mut(di) {
                d.target
                    .as_liggghts(&mut d.file)
                    .map_err(Diagnostic::error)?;
            }
        }
        self.clear_compute_caches();
        if self.dumps.get(di).is_some_and(|d| d.image.is_some()) {
            return self.write_dump_image(di, vars);
        }
        if self.dumps.get(di).is_some_and(|d| d.vtk.is_some()) {
            return self.write_vtk(di, vars);
        }
        if self.dumps.get(di).is_some_and(|d| d.stl.is_some()) {
            return self.write_stl(di);
        }
        if self.dumps.get(di).is_some_and(|d| d.mesh.is_some()) {
            return self.write_mesh_vtk(di);
        }
        let text = self.dump_text(di, vars)?;
        self.write_snapshot_now(di, text.as_bytes())
    }

    /// Dump `di` has made this step's snapshot: the step is its last, and (but in check
    /// mode) the bytes go to its file.
    pub(super) fn write_snapshot_now(&mut self, di: usize, bytes: &[u8]) -> Result<(), Diagnostic> {
        let step = self.world.ntimestep;
        let d = self
            .dumps
            .get_mut(di)
            .ok_or_else(|| Diagnostic::error("invalid dump"))?;
        d.last_dump = Some(step);
        if self.dry_run {
            return Ok(());
        }
        d.write_snapshot(step, bytes)
    }

    /// The box and the atoms (local indices) a dump of `group` writes, by atom ID when
    /// `sort_id`.
    pub(super) fn dump_selection(
        &self,
        group: &str,
        sort_id: bool,
    ) -> Result<(crate::engine::state::system::Domain, Vec<usize>), Diagnostic> {
        let bit = self
            .world
            .group_bit(group)
            .ok_or_else(|| Diagnostic::error("Dump group no longer exists"))?;
        let domain = self
            .world
            .domain
            .clone()
            .ok_or_else(|| Diagnostic::error("Dump before simulation box is defined"))?;
        let a = &self.world.atoms;
        let mut rows: Vec<usize> = (0..a.len()).filter(|&i| a.mask[i] & bit != 0).collect();
        if sort_id {
            rows.sort_by_key(|&i| a.tag[i]);
        }
        Ok((domain, rows))
    }

    /// The per-atom inputs of dump columns, evaluated first over all local atoms: a
    /// compute's or variable's values (`None` for the atoms' own fields).
    pub(super) fn column_inputs(
        &mut self,
        columns: &[DumpColumn],
        vars: &mut Variables,
    ) -> Result<Vec<Option<Vec<f64>>>, Diagnostic> {
        let mut colvals: Vec<Option<Vec<f64>>> = Vec::with_capacity(columns.len());
        for c in columns {
            colvals.push(match c {
                DumpColumn::Compute(id, col) => {
                    let ci = self.find_compute(id).ok_or_else(|| {
                        Diagnostic::error(format!("Could not find dump custom compute ID {id}"))
                    })?;
                    let current = self.computes[ci].invoked == Some(self.world.ntimestep);
                    if !self.in_run && !self.dry_run && !current {
                        return Err(Diagnostic::error(
                            "Compute used in dump between runs is not current",
                        ));
                    }
                    Some(self.compute_peratom(ci, *col, Some(vars))?)
                }
                DumpColumn::Variable(name) => {
                    Some(vars.evaluate_atom(name, self).map_err(Diagnostic::from)?)
                }
                DumpColumn::Heat(name) => {
                    let tags = self.world.atoms.tag.clone();
                    Some(self.physics.heat_property(name, &tags).ok_or_else(|| {
                        Diagnostic::error(format!("Could not find dump custom fix ID {name}"))
                    })?)
                }
                DumpColumn::Fix(id, col) => Some(
                    self.find_ave_atom(id)
                        .map(|f| f.column_for(&self.world.atoms.tag, *col))
                        .ok_or_else(|| {
                            Diagnostic::error(format!("Could not find dump custom fix ID {id}"))
                        })?,
                ),
                _ => None,
            });
        }
        Ok(colvals)
    }

    /// The text of one dump snapshot.
    pub(crate) fn dump_text(
        &mut self,
        di: usize,
        vars: &mut Variables,
    ) -> Result<String, Diagnostic> {
        if self.dumps.get(di).map(|d| d.local) == Some(true) {
            return self.dump_local_text(di);
        }
        let (group, columns, sort_id, header) = {
            let d = self
                .dumps
                .get(di)
                .ok_or_else(|| Diagnostic::error("invalid dump"))?;
            (
                d.group.clone(),
                d.columns.clone(),
                d.sort_id,
                d.header.clone(),
            )
        };
        let (domain, rows) = self.dump_selection(&group, sort_id)?;
        let colvals = self.column_inputs(&columns, vars)?;
        let a = &self.world.atoms;
        let mut s = String::new();
        s.push_str("ITEM: TIMESTEP\n");
        s.push_str(&format!("{}\n", self.world.ntimestep));
        s.push_str("ITEM: NUMBER OF ATOMS\n");
        s.push_str(&format!("{}\n", rows.len()));
        // LIGGGHTS 3.8's dump_custom.cpp (older LAMMPS) prints the bounds with %g and ends
        // every column name and value with a space
        let liggghts = self.thermo.liggghts;
        if liggghts {
            s.push_str(&box_bounds_with(&domain, "%g %g\n")?);
            let names: String = header.split(' ').map(|n| format!("{n} ")).collect();
            s.push_str(&format!("ITEM: ATOMS {names}\n"));
        } else {
            s.push_str(&box_bounds(&domain)?);
            s.push_str(&format!("ITEM: ATOMS {header}\n"));
        }
        let d = self
            .dumps
            .get(di)
            .ok_or_else(|| Diagnostic::error("invalid dump"))?;
        let formats: Vec<String> = (0..columns.len()).map(|j| d.format_of(j)).collect();
        for &i in &rows {
            for (j, c) in columns.iter().enumerate() {
                if j > 0 && !liggghts {
                    s.push(' ');
                }
                let arg = match c {
                    DumpColumn::Atom(f) if f.is_int() => FmtArg::Int(f.int_value(&self.world, i)),
                    DumpColumn::Atom(f) => FmtArg::Float(f.value(&self.world, i)),
                    DumpColumn::Scaled(k) => {
                        FmtArg::Float((a.x[i][*k] - domain.lo[*k]) * (1.0 / domain.len(*k)))
                    }
                    _ => FmtArg::Float(
                        colvals[j]
                            .as_ref()
                            .and_then(|v| v.get(i))
                            .copied()
                            .unwrap_or(0.0),
                    ),
                };
                s.push_str(&c_format_extra_ok(&formats[j], &[arg]).map_err(Diagnostic::from)?);
                if liggghts {
                    s.push(' ');
                }
            }
            s.push('\n');
        }
        Ok(s)
    }

    /// One dump local snapshot: every column's local compute is evaluated (once per
    /// compute) and all must have the same number of rows.
    fn dump_local_text(&mut self, di: usize) -> Result<String, Diagnostic> {
        let (columns, header, label) = {
            let d = self
                .dumps
                .get(di)
                .ok_or_else(|| Diagnostic::error("invalid dump"))?;
            (d.columns.clone(), d.header.clone(), d.label.clone())
        };
        let domain = self
            .world
            .domain
            .clone()
            .ok_or_else(|| Diagnostic::error("Dump before simulation box is defined"))?;
        let mut tables = Vec::with_capacity(columns.len());
        let mut nrows: Option<usize> = None;
        for c in &columns {
            let DumpColumn::Local(id, _) = c else {
                tables.push(None);
                continue;
            };
            let ci = self.find_compute(id).ok_or_else(|| {
                Diagnostic::error(format!("Could not find dump local compute ID {id}"))
            })?;
            let current = self.computes[ci].invoked == Some(self.world.ntimestep);
            if !self.in_run && !self.dry_run && !current {
                return Err(Diagnostic::error(
                    "Compute used in dump between runs is not current",
                ));
            }
            let rows = self.compute_local(ci)?;
            if nrows.is_some_and(|n| n != rows.len()) {
                return Err(Diagnostic::error(
                    "Dump local count is not consistent across input fields",
                ));
            }
            nrows = Some(rows.len());
            tables.push(Some(rows));
        }
        let n = nrows.unwrap_or(0);
        let mut s = String::new();
        s.push_str("ITEM: TIMESTEP\n");
        s.push_str(&format!("{}\n", self.world.ntimestep));
        s.push_str(&format!("ITEM: NUMBER OF {label}\n{n}\n"));
        s.push_str(&box_bounds(&domain)?);
        s.push_str(&format!("ITEM: {label} {header}\n"));
        let d = self
            .dumps
            .get(di)
            .ok_or_else(|| Diagnostic::error("invalid dump"))?;
        let formats: Vec<String> = (0..columns.len()).map(|j| d.format_of(j)).collect();
        for row in 0..n {
            for (j, c) in columns.iter().enumerate() {
                let arg = match c {
                    DumpColumn::Index => FmtArg::Int(row as i64 + 1),
                    DumpColumn::Local(_, col) => {
                        let table = tables[j]
                            .as_ref()
                            .ok_or_else(|| Diagnostic::error("invalid dump column"))?;
                        let k = col.saturating_sub(1);
                        FmtArg::Float(table[row].get(k).copied().unwrap_or(0.0))
                    }
                    _ => return Err(Diagnostic::error("invalid dump local column")),
                };
                s.push_str(&c_format_extra_ok(&formats[j], &[arg]).map_err(Diagnostic::from)?);
                s.push(' ');
            }
            s.push('\n');
        }
        Ok(s)
    }

    pub(crate) fn flush_dumps(&mut self) {
        for d in &mut self.dumps {
            if let Some(f) = d.file.as_mut() {
                let _ = f.flush();
            }
        }
    }
}

/// `ITEM: BOX BOUNDS` and the three bounds lines (orthogonal boxes).
fn box_bounds(domain: &crate::engine::state::system::Domain) -> Result<String, Diagnostic> {
    box_bounds_with(domain, "%-1.16e %-1.16e\n")
}

/// [`box_bounds`] with the printf format of one bounds line.
fn box_bounds_with(
    domain: &crate::engine::state::system::Domain,
    line: &str,
) -> Result<String, Diagnostic> {
    let mut bstr = String::new();
    for axis in 0..3 {
        if axis > 0 {
            bstr.push(' ');
        }
        bstr.push(domain.boundary[axis][0].letter());
        bstr.push(domain.boundary[axis][1].letter());
    }
    let mut s = format!("ITEM: BOX BOUNDS {bstr}\n");
    for axis in 0..3 {
        s.push_str(
            &c_format(
                line,
                &[
                    FmtArg::Float(domain.lo[axis]),
                    FmtArg::Float(domain.hi[axis]),
                ],
            )
            .map_err(Diagnostic::from)?,
        );
    }
    Ok(s)
}
