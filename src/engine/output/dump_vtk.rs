//! LIGGGHTS's `dump ID group custom/vtk N file.vtk fields...`: a legacy VTK polydata file
//! per snapshot and a `..._boundingBox...` rectilinear grid of the box beside it, as
//! Debian's liggghts 3.8.0 writes them through VTK 9.1's legacy writer (facts read from
//! dump_custom_vtk.cpp, dump_particle.cpp, dump_vtk.cpp and the files themselves):
//!
//! - the positions are the POINTS, stored as `float` (so rounded to f32, printed `%g`);
//!   one vertex cell per atom (VERTICES with 64-bit OFFSETS and CONNECTIVITY);
//! - the other fields are POINT_DATA arrays in LIGGGHTS's order of field kinds (id, type,
//!   mass, xu.., ix.., vx.., fx.., radius, diameter, omegax.., tqx..), then the
//!   `c_`/`v_`/`f_` fields in the order given; a field named twice is written once;
//! - a complete x/y/z triple of one kind (ix iy iz, vx vy vz, ...) is one 3-component
//!   array named by the word up to its first `x` (`i`, `v`, `f`, `omega`, `tq`);
//! - ints are `%d`, doubles `%.11g`, nine values a line, each followed by a space, and
//!   a line break after the last (a blank line when the count is a multiple of nine);
//! - a snapshot without atoms is only the header and `POINTS 0 float`.

use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support row of the style (joined in registry.rs).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "custom/vtk",
    Dump,
    Partial,
    "LIGGGHTS 3.8.0: legacy .vtk files (polydata + bounding box), id type mass ix.. vx.. fx.. radius diameter omegax.. tqx.. xu.., c_ID, v_name, f_ID; .vtu/.vtp refused",
)];

use super::dump::DumpColumn;
use crate::diag::Diagnostic;
use crate::engine::setup::args::err_at;
use crate::engine::state::atomfield::AtomField;
use crate::io::printf::{c_format, FmtArg};
use crate::script::command::Word;

/// One POINT_DATA array: its name, whether it holds ints, and the dump columns of its
/// components (indices into the dump's column list).
#[derive(Clone, Debug, PartialEq)]
pub struct VtkField {
    pub name: String,
    pub int: bool,
    pub cols: Vec<usize>,
}

/// The layout of a custom/vtk dump: the dump's columns are x, y, z, then every field's
/// components.
#[derive(Clone, Debug, PartialEq)]
pub struct VtkLayout {
    pub fields: Vec<VtkField>,
}

/// LIGGGHTS's rank of an atom attribute among the field kinds (the order of its enum),
/// and whether it starts an x/y/z triple; None for what lmp-rs does not dump in VTK.
fn rank(f: AtomField) -> Option<usize> {
    Some(match f {
        AtomField::Id => 4,
        AtomField::Type => 6,
        AtomField::Mass => 8,
        AtomField::Xu(k) => 15 + k,
        AtomField::Image(k) => 27 + k,
        AtomField::V(k) => 30 + k,
        AtomField::F(k) => 33 + k,
        AtomField::Radius => 41,
        AtomField::Diameter => 42,
        AtomField::Omega(k) => 43 + k,
        AtomField::Torque(k) => 49 + k,
        _ => return None,
    })
}

/// The first rank of every x/y/z triple LIGGGHTS merges into one array.
const TRIPLES: [usize; 6] = [15, 27, 30, 33, 43, 49];
/// Fields LIGGGHTS dumps that lmp-rs does not.
const LIGGGHTS_ONLY: &[&str] = &[
    "mol",
    "id_multisphere",
    "element",
    "xs",
    "ys",
    "zs",
    "xsu",
    "ysu",
    "zsu",
    "q",
    "mux",
    "muy",
    "muz",
    "mu",
    "angmomx",
    "angmomy",
    "angmomz",
    "spin",
    "eradius",
    "ervel",
    "erforce",
    "density",
    "rho",
    "p",
    "shapex",
    "shapey",
    "shapez",
    "quat1",
    "quat2",
    "quat3",
    "quat4",
    "blockiness1",
    "blockiness2",
];
/// Fields with `c_`, `v_`, `f_` rank from here, by their position among the words.
const ATTRIBUTES: usize = 1000;

/// Check the file name's extension as LIGGGHTS does (legacy `.vtk` only in lmp-rs).
pub fn check_file(w: &Word) -> Result<(), Diagnostic> {
    let allowed = "Allowed file extensions for this dump style are: .vtk .vtu .pvtu .vtp .pvtp";
    let suffix = w.text.rfind('.').map(|p| &w.text[p..]).unwrap_or("");
    match suffix {
        ".vtk" => Ok(()),
        ".vtu" | ".vtp" | ".pvtu" | ".pvtp" => Err(err_at(
            w,
            format!("dump custom/vtk {suffix} files are not supported by lmp-rs yet (use .vtk)"),
        )),
        _ => {
            let why = match suffix.len() {
                5 => "Could not find allowed filetype for parallel writing.",
                4 => "Could not find allowed filetype for serial writing.",
                _ => "Could not find allowed filetype for writing of VTK file.",
            };
            Err(err_at(w, format!("dump custom/vtk: {why} {allowed}")))
        }
    }
}

/// One parsed word: its rank, name, int-ness and column.
struct Entry1 {
    rank: usize,
    name: String,
    int: bool,
    col: DumpColumn,
    /// `c_ID[k]`/`f_ID[k]`: k (0 for a vector); None for the rest.
    index: Option<usize>,
}

/// Parse the field words into the dump's columns (x, y, z first) and the VTK layout.
/// `parse` turns a `c_`/`v_`/`f_` word into its column (the dump custom rules).
pub fn parse_fields(
    words: &[Word],
    mut parse: impl FnMut(&Word) -> Result<DumpColumn, Diagnostic>,
) -> Result<(Vec<DumpColumn>, VtkLayout), Diagnostic> {
    let mut entries: Vec<Entry1> = Vec::new();
    for (i, w) in words.iter().enumerate() {
        let t = w.text.as_str();
        if matches!(t, "x" | "y" | "z") {
            continue;
        }
        let e = if let Some(f) = AtomField::parse(t) {
            let rank = rank(f).ok_or_else(|| {
                err_at(
                    w,
                    format!("dump custom/vtk field {t} is not supported by lmp-rs yet"),
                )
            })?;
            Entry1 {
                rank,
                name: t.into(),
                int: f.is_int(),
                col: DumpColumn::Atom(f),
                index: None,
            }
        } else if t.starts_with("c_") || t.starts_with("v_") || t.starts_with("f_") {
            let col = parse(w)?;
            let index = match &col {
                DumpColumn::Compute(_, k) => Some(*k),
                _ => None,
            };
            // f_Temp[0] is the vector (index 0), as f_Temp
            let index = index.or(matches!(col, DumpColumn::Heat(_)).then_some(0));
            // LIGGGHTS names a variable's array without its v_
            let name = t.strip_prefix("v_").unwrap_or(t).to_string();
            Entry1 {
                rank: ATTRIBUTES + i,
                name,
                int: false,
                col,
                index,
            }
        } else if LIGGGHTS_ONLY.contains(&t) {
            return Err(err_at(
                w,
                format!("dump custom/vtk field {t} is not supported by lmp-rs yet"),
            ));
        } else {
            // LIGGGHTS's words for an unknown field (dump_particle.cpp)
            return Err(err_at(
                w,
                "Could not identify particle_property in dump/catalyst",
            ));
        };
        // LIGGGHTS keeps one entry per kind: a repeated word is written once (its first
        // place, the last word's name)
        if let Some(old) = entries.iter_mut().find(|o| o.rank == e.rank) {
            *old = e;
        } else {
            entries.push(e);
        }
    }
    entries.sort_by_key(|e| e.rank);
    let mut columns = vec![
        DumpColumn::Atom(AtomField::X(0)),
        DumpColumn::Atom(AtomField::X(1)),
        DumpColumn::Atom(AtomField::X(2)),
    ];
    let mut fields = Vec::new();
    let has = |entries: &[Entry1], r: usize| entries.iter().position(|e| e.rank == r);
    let mut k = 0;
    while k < entries.len() {
        let e = &entries[k];
        let triple = if TRIPLES.contains(&e.rank) {
            match (has(&entries, e.rank + 1), has(&entries, e.rank + 2)) {
                (Some(a), Some(b)) => Some((a, b, cut_at_x(&e.name))),
                _ => None,
            }
        } else {
            attribute_triple(&entries, k)
        };
        if let Some((a, b, name)) = triple {
            let base = columns.len();
            for j in [k, a, b] {
                columns.push(entries[j].col.clone());
            }
            fields.push(VtkField {
                name,
                int: e.int,
                cols: vec![base, base + 1, base + 2],
            });
            k = k.max(a).max(b) + 1;
            continue;
        }
        columns.push(e.col.clone());
        fields.push(VtkField {
            name: e.name.clone(),
            int: e.int,
            cols: vec![columns.len() - 1],
        });
        k += 1;
    }
    Ok((columns, VtkLayout { fields }))
}

/// A triple's name: the word up to its first `x` (`vx` → `v`, `omegax` → `omega`).
fn cut_at_x(name: &str) -> String {
    name.find('x').map_or(name, |p| &name[..p]).to_string()
}

/// LIGGGHTS's rule for `c_ID[i]`/`f_ID[i]` words: an indexed attribute followed by two
/// more words whose names agree with it but for their last three characters is one
/// 3-component array named `c_ID[i-k]` (k the third one's index).
fn attribute_triple(entries: &[Entry1], k: usize) -> Option<(usize, usize, String)> {
    let e = &entries[k];
    if e.rank < ATTRIBUTES || !matches!(e.index, Some(i) if i > 0) {
        return None;
    }
    let (a, b) = (entries.get(k + 1)?, entries.get(k + 2)?);
    if a.rank != e.rank + 1 || b.rank != e.rank + 2 {
        return None;
    }
    let stem = e.name.len().checked_sub(3)?;
    let same = |o: &Entry1| o.name.get(..stem) == e.name.get(..stem);
    if !(same(a) && same(b)) {
        return None;
    }
    let name = format!("{}-{}]", &e.name[..e.name.len() - 1], b.index.unwrap_or(0));
    Some((k + 1, k + 2, name))
}

/// VTK's ASCII array writer: values with `fmt` and a space, nine to a line, and a line
/// break after the last.
pub(super) fn write_values(s: &mut String, vals: impl Iterator<Item = String>) {
    for (j, v) in vals.enumerate() {
        s.push_str(&v);
        s.push(' ');
        if (j + 1) % 9 == 0 {
            s.push('\n');
        }
    }
    s.push('\n');
}

pub(super) fn fmt(spec: &str, a: FmtArg) -> String {
    c_format(spec, &[a]).unwrap_or_default()
}

pub(super) const HEAD: &str = "# vtk DataFile Version 5.1\nGenerated by LIGGGHTS\nASCII\n";

/// The polydata file of one snapshot: `vals[c][r]` is column c of row r (the rows are
/// the dumped atoms in order).
pub fn polydata_text(layout: &VtkLayout, vals: &[Vec<f64>], nrows: usize) -> String {
    let mut s = String::from(HEAD);
    s.push_str("DATASET POLYDATA\n");
    s.push_str(&format!("POINTS {nrows} float\n"));
    let col = |c: usize, r: usize| vals.get(c).and_then(|v| v.get(r)).copied().unwrap_or(0.0);
    write_values(
        &mut s,
        (0..nrows)
            .flat_map(|r| (0..3).map(move |c| fmt("%g", FmtArg::Float(col(c, r) as f32 as f64)))),
    );
    if nrows == 0 {
        return s;
    }
    s.push_str(&format!("VERTICES {} {nrows}\n", nrows + 1));
    s.push_str("OFFSETS vtktypeint64\n");
    write_values(&mut s, (0..=nrows).map(|k| k.to_string()));
    s.push_str("CONNECTIVITY vtktypeint64\n");
    write_values(&mut s, (0..nrows).map(|k| k.to_string()));
    s.push_str(&format!("POINT_DATA {nrows}\n"));
    s.push_str(&format!("FIELD FieldData {}\n", layout.fields.len()));
    for f in &layout.fields {
        let ty = if f.int { "int" } else { "double" };
        s.push_str(&format!("{} {} {nrows} {ty}\n", f.name, f.cols.len()));
        write_values(
            &mut s,
            (0..nrows).flat_map(|r| {
                f.cols.iter().map(move |&c| {
                    if f.int {
                        // VTK's int array takes the packed double truncated
                        fmt("%d", FmtArg::Int(col(c, r) as i64))
                    } else {
                        fmt("%.11g", FmtArg::Float(col(c, r)))
                    }
                })
            }),
        );
    }
    s
}

/// The bounding-box file: the box as a 2x2x2 rectilinear grid.
pub fn bounding_box_text(lo: [f64; 3], hi: [f64; 3]) -> String {
    let mut s = String::from(HEAD);
    s.push_str("DATASET RECTILINEAR_GRID\nDIMENSIONS 2 2 2\n");
    for (k, axis) in ["X", "Y", "Z"].iter().enumerate() {
        s.push_str(&format!("{axis}_COORDINATES 2 double\n"));
        write_values(
            &mut s,
            [lo[k], hi[k]]
                .into_iter()
                .map(|v| fmt("%.11g", FmtArg::Float(v))),
        );
    }
    s
}

/// The bounding-box file's name beside snapshot file `file` of pattern `pattern`:
/// `a_*.vtk` → `a_boundingBox_<step>.vtk`; `a.vtk` → `a_boundingBox.vtk`.
pub fn bounding_box_name(pattern: &str, file: &str) -> String {
    match pattern.find('*') {
        Some(p) => format!("{}boundingBox_{}", &file[..p], &file[p..]),
        None => match file.rfind('.') {
            Some(p) => format!("{}_boundingBox{}", &file[..p], &file[p..]),
            None => format!("{file}_boundingBox"),
        },
    }
}

impl crate::engine::Engine {
    /// Write snapshot files of custom/vtk dump `di` for the current step (the caller has
    /// cleared the compute caches and checked the dump's style).
    pub(super) fn write_vtk(
        &mut self,
        di: usize,
        vars: &mut crate::script::vars::variables::Variables,
    ) -> Result<(), Diagnostic> {
        let d = self
            .dumps
            .get(di)
            .ok_or_else(|| Diagnostic::error("invalid dump"))?;
        let (group, columns, sort_id) = (d.group.clone(), d.columns.clone(), d.sort_id);
        let layout = d.vtk.clone().unwrap_or(VtkLayout { fields: Vec::new() });
        let (domain, rows) = self.dump_selection(&group, sort_id)?;
        let colvals = self.column_inputs(&columns, vars)?;
        let vals: Vec<Vec<f64>> = columns
            .iter()
            .zip(&colvals)
            .map(|(c, v)| {
                rows.iter()
                    .map(|&i| match (c, v) {
                        (DumpColumn::Atom(f), _) => f.value(&self.world, i),
                        (_, Some(v)) => v.get(i).copied().unwrap_or(0.0),
                        _ => 0.0,
                    })
                    .collect()
            })
            .collect();
        let text = polydata_text(&layout, &vals, rows.len());
        let bbox = bounding_box_text(domain.lo, domain.hi);
        let step = self.world.ntimestep;
        let d = self
            .dumps
            .get_mut(di)
            .ok_or_else(|| Diagnostic::error("invalid dump"))?;
        d.last_dump = Some(step);
        if self.dry_run {
            return Ok(());
        }
        let name = d.target.file_name(step);
        let bname = bounding_box_name(&d.target.pattern, &name);
        for (file, body) in [(&name, &text), (&bname, &bbox)] {
            std::fs::write(file, body)
                .map_err(|e| Diagnostic::error(format!("Cannot open dump file {file}: {e}")))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounding_box_names_as_liggghts() {
        assert_eq!(
            bounding_box_name("post/h_*.vtk", "post/h_400.vtk"),
            "post/h_boundingBox_400.vtk"
        );
        assert_eq!(
            bounding_box_name("single.vtk", "single.vtk"),
            "single_boundingBox.vtk"
        );
        assert_eq!(
            bounding_box_name("d*.vtk", "d12.vtk"),
            "dboundingBox_12.vtk"
        );
    }

    #[test]
    fn only_legacy_vtk_files() {
        let w = |t: &str| Word {
            text: t.into(),
            span: Default::default(),
            quoted: false,
        };
        assert!(check_file(&w("post/a_*.vtk")).is_ok());
        let e = check_file(&w("a.vtu")).expect_err("vtu").to_string();
        assert!(e.contains("not supported by lmp-rs yet"), "{e}");
        let e = check_file(&w("a.txt")).expect_err("txt").to_string();
        assert!(
            e.contains("Could not find allowed filetype for serial writing."),
            "{e}"
        );
    }

    #[test]
    fn nine_values_a_line_and_a_break_after_the_last() {
        let mut s = String::new();
        write_values(&mut s, (0..9).map(|k| k.to_string()));
        assert_eq!(s, "0 1 2 3 4 5 6 7 8 \n\n");
        let mut s = String::new();
        write_values(&mut s, (0..2).map(|k| k.to_string()));
        assert_eq!(s, "0 1 \n");
    }
}
