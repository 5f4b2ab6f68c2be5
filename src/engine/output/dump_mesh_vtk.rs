//! LIGGGHTS's `dump ID group mesh/vtk N file.vtk [output face] [MESH...] stress wear`
//! (also named `mesh/gran/VTK`; dump_mesh_vtk.cpp, dump_mesh.cpp): one legacy VTK
//! polydata file per snapshot, as Debian's liggghts 3.8.0 writes it through VTK 9.1:
//!
//! - every triangle's three nodes are POINTS (`float`, so rounded to f32, `%g`), the
//!   triangles POLYGONS (64-bit OFFSETS and CONNECTIVITY);
//! - CELL_DATA: `normal_stress_average` and `shear_stress_average` (`stress`, for a
//!   mesh/surface/stress), then `wear` (a mesh with `wear finnie`), doubles `%.11g`;
//! - nine values a line, each followed by a space, a line break after the last.
//!
//! One mesh per dump (named, or the only one); `output face` (the default) only.

use super::dump_vtk::{fmt, write_values, HEAD};
use crate::diag::Diagnostic;
use crate::engine::physics::MeshView;
use crate::engine::setup::args::err_at;
use crate::io::printf::FmtArg;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::Word;

/// Support rows of the styles (joined in registry.rs).
pub(crate) const REGISTRY: &[Entry] = &[
    e(
        "mesh/vtk",
        Dump,
        Partial,
        "LIGGGHTS 3.8.0: legacy .vtk polydata of one mesh, stress (normal/shear stress average) and wear as cell data; output face",
    ),
    e(
        "mesh/gran/VTK",
        Dump,
        Partial,
        "LIGGGHTS 3.8.0: the name mesh/vtk also goes by",
    ),
];

/// What a mesh dump writes.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshDumpSpec {
    /// The mesh fixes named (none: every mesh).
    pub meshes: Vec<String>,
    pub stress: bool,
    pub wear: bool,
}

/// The words after the file name (`args`); `is_mesh(id)` says whether a mesh fix has
/// that ID.
pub fn parse(
    file: &Word,
    args: &[Word],
    is_mesh: impl Fn(&str) -> bool,
) -> Result<MeshDumpSpec, Diagnostic> {
    if !file.text.ends_with(".vtk") {
        return Err(err_at(
            file,
            "dump mesh/vtk: only legacy .vtk files are supported by lmp-rs yet",
        ));
    }
    let mut spec = MeshDumpSpec {
        meshes: Vec::new(),
        stress: false,
        wear: false,
    };
    let mut k = 0;
    let mut nprops = 0;
    while let Some(w) = args.get(k) {
        if w.text == "output" {
            let Some(v) = args.get(k + 1) else {
                return Err(err_at(
                    w,
                    "Dump mesh/vtk: not enough arguments for 'interpolate'",
                ));
            };
            match v.text.as_str() {
                "face" => {}
                "interpolate" | "original" => {
                    return Err(err_at(
                        v,
                        format!(
                            "dump mesh/vtk output {} is not supported by lmp-rs yet",
                            v.text
                        ),
                    ))
                }
                _ => return Err(err_at(v, "Dump mesh/vtk: wrong argument for 'output'")),
            }
            k += 2;
            continue;
        }
        if is_mesh(&w.text) {
            spec.meshes.push(w.text.clone());
        } else {
            nprops += 1;
            match w.text.as_str() {
                "stress" => spec.stress = true,
                "wear" => spec.wear = true,
                "stresscomponents" | "id" | "vel" | "temp" | "owner" | "area" | "aedges"
                | "acorners" | "index" | "nneighs" | "liquid" | "distaa" => {
                    return Err(err_at(
                        w,
                        format!("dump mesh/vtk '{}' is not supported by lmp-rs yet", w.text),
                    ))
                }
                _ => return Err(err_at(w, "Invalid attribute in dump mesh/vtm command")),
            }
        }
        k += 1;
    }
    if nprops == 0 {
        return Err(err_at(file, "Dump mesh/vtk: No dump quantity selected"));
    }
    if spec.meshes.len() > 1 {
        return Err(err_at(
            &args[0],
            "dump mesh/vtk of several meshes is not supported by lmp-rs yet",
        ));
    }
    Ok(spec)
}

/// The snapshot file of the dump's mesh.
pub fn text(spec: &MeshDumpSpec, views: &[MeshView]) -> Result<String, Diagnostic> {
    let picked: Vec<&MeshView> = views
        .iter()
        .filter(|v| spec.meshes.is_empty() || spec.meshes.iter().any(|m| m == v.id))
        .collect();
    let [m] = picked.as_slice() else {
        return Err(Diagnostic::error(
            "dump mesh/vtk of several meshes is not supported by lmp-rs yet",
        ));
    };
    let n = m.tris.len();
    let mut s = String::from(HEAD);
    s.push_str("DATASET POLYDATA\n");
    s.push_str(&format!("POINTS {} float\n", 3 * n));
    write_values(
        &mut s,
        m.tris.iter().flat_map(|t| {
            t.node
                .iter()
                .flat_map(|p| p.iter().map(|&x| fmt("%g", FmtArg::Float(x as f32 as f64))))
        }),
    );
    if n == 0 {
        return Ok(s);
    }
    s.push_str(&format!("POLYGONS {} {}\n", n + 1, 3 * n));
    s.push_str("OFFSETS vtktypeint64\n");
    write_values(&mut s, (0..=n).map(|k| (3 * k).to_string()));
    s.push_str("CONNECTIVITY vtktypeint64\n");
    write_values(&mut s, (0..3 * n).map(|k| k.to_string()));
    let zeros = vec![0.0; n];
    let mut arrays: Vec<(&str, &[f64])> = Vec::new();
    if spec.stress {
        if let Some((sn, st)) = m.sigma {
            arrays.push(("normal_stress_average", sn));
            arrays.push(("shear_stress_average", st));
        }
    }
    if spec.wear {
        if let Some(w) = m.wear {
            arrays.push(("wear", w));
        }
    }
    if arrays.is_empty() {
        return Err(Diagnostic::error(format!(
            "dump mesh/vtk: mesh {} has none of the quantities asked for (a mesh/surface/stress writes stress, with wear finnie wear): not supported by lmp-rs yet",
            m.id
        )));
    }
    s.push_str(&format!(
        "CELL_DATA {n}\nFIELD FieldData {}\n",
        arrays.len()
    ));
    for (name, vals) in arrays {
        let vals = if vals.len() == n { vals } else { &zeros[..] };
        s.push_str(&format!("{name} 1 {n} double\n"));
        write_values(&mut s, vals.iter().map(|&v| fmt("%.11g", FmtArg::Float(v))));
    }
    Ok(s)
}

impl crate::engine::Engine {
    /// Write the snapshot file of mesh dump `di` for the current step.
    pub(super) fn write_mesh_vtk(&mut self, di: usize) -> Result<(), Diagnostic> {
        let d = self
            .dumps
            .get(di)
            .ok_or_else(|| Diagnostic::error("invalid dump"))?;
        let Some(spec) = d.mesh.clone() else {
            return Ok(());
        };
        let body = text(&spec, &self.physics.mesh_views())?;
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
        std::fs::write(&name, body)
            .map_err(|e| Diagnostic::error(format!("Cannot open dump file {name}: {e}")))?;
        Ok(())
    }
}
