//! LIGGGHTS's `dump ID group mesh/stl N file*.stl [keywords] [mesh IDs]`: the triangles of
//! `fix mesh/surface` meshes as an STL file per snapshot, as Debian's liggghts 3.8.0
//! writes them (facts read from dump_mesh_stl.cpp and dump.cpp, checked on the binary):
//!
//! - the words after the file name are `binary*` (any word starting so), `region ID`
//!   (only triangles whose centre the region holds), `all`/`local`/`ghost`, and mesh fix
//!   IDs; without IDs every fix whose style starts with `mesh/surface` that exists when
//!   the dump is defined, in fix order;
//! - ASCII: `solid LIGGGHTS_STL_EXPORT`, per triangle its unit normal and three nodes
//!   with `%g`, `endsolid LIGGGHTS_STL_EXPORT`; binary: an 80-byte space-padded header
//!   "STL File written by LIGGGHTS", the count, and per triangle 12 floats and two zero
//!   bytes;
//! - the name must hold a `*` (checked at each run's init); `.bin` names stay ASCII
//!   unless `binary` is given (the style resets Dump's binary flag).
//!
//! lmp-rs keeps no ghost triangles (meshes in periodic boxes are refused), so `ghost`
//! dumps none and `all` is `local`, as in liggghts on one process without periodic
//! images.

use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support row of the style (joined in registry.rs).
pub(crate) const REGISTRY: &[Entry] = &[e(
    "mesh/stl",
    Dump,
    Partial,
    "LIGGGHTS 3.8.0: ASCII and binary STL of fix mesh/surface meshes, mesh IDs, region, local/ghost/all; region mesh/tet surfaces refused",
)];

use super::dump_file::{compressor_for, DumpTarget};
use crate::diag::Diagnostic;
use crate::engine::setup::args::err_at;
use crate::engine::version::DumpCompression;
use crate::engine::Engine;
use crate::io::printf::{c_format, FmtArg};
use crate::script::command::{Command, Env, Word};

/// Which of a mesh's triangles a dump writes (dump_mesh_stl.cpp's NLOCAL/NGHOST/NALL).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StlWhat {
    Local,
    Ghost,
    All,
}

/// A mesh/stl dump's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct StlSpec {
    /// The mesh fix IDs, resolved when the dump is defined.
    pub meshes: Vec<String>,
    pub region: Option<String>,
    pub binary: bool,
    pub what: StlWhat,
}

/// The error prefix LIGGGHTS uses for the style's arguments.
const ILLEGAL: &str = "Illegal dump mesh/stl command";
/// dump_mesh_stl.cpp's line numbers, as its warnings end in the log.
const WARN_NO_MESH: &str = "WARNING: Dump mesh/stl cannot find any fix of type 'mesh/surface' to dump (./src/dump_mesh_stl.cpp:157)";
const WARN_MODIFY: &str = "WARNING: dump_modify keyword is not supported by 'dump stl' and is thus ignored (./src/dump_mesh_stl.cpp:209)";

/// The dump's file name: Dump's rules, except that a `.bin` name is a text file here.
pub fn target(w: &Word, mode: DumpCompression) -> Result<DumpTarget, Diagnostic> {
    if !w.text.ends_with(".bin") || w.text.contains('%') {
        return DumpTarget::parse(w, mode);
    }
    Ok(DumpTarget {
        pattern: w.text.clone(),
        multifile: w.text.contains('*'),
        pad: 0,
        maxfiles: None,
        compressor: compressor_for(&w.text, mode),
        written: Default::default(),
    })
}

/// One triangle as the dump writes it: the normal, then the three nodes.
type Facet = [[f64; 3]; 4];

/// The ASCII file of `facets`.
pub fn ascii_text(facets: &[Facet]) -> String {
    let g = |x: f64| c_format("%g", &[FmtArg::Float(x)]).unwrap_or_default();
    let v = |p: &[f64; 3]| format!("{} {} {}", g(p[0]), g(p[1]), g(p[2]));
    let mut s = String::from("solid LIGGGHTS_STL_EXPORT\n");
    for f in facets {
        s.push_str(&format!("  facet normal {}\n    outer loop\n", v(&f[0])));
        for p in &f[1..] {
            s.push_str(&format!("      vertex {}\n", v(p)));
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid LIGGGHTS_STL_EXPORT\n");
    s
}

/// The binary file of `facets` (little-endian floats, as liggghts writes them on x86).
pub fn binary_bytes(facets: &[Facet]) -> Vec<u8> {
    let mut b = format!("{:<80}", "STL File written by LIGGGHTS").into_bytes();
    b.extend_from_slice(&(facets.len() as u32).to_le_bytes());
    for f in facets {
        for x in f.iter().flatten() {
            b.extend_from_slice(&(*x as f32).to_le_bytes());
        }
        b.extend_from_slice(&[0, 0]);
    }
    b
}

impl Engine {
    /// The words after the file name of `dump ID group mesh/stl N file ...`.
    pub(super) fn parse_dump_stl(
        &self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<StlSpec, Diagnostic> {
        let words = cmd.args.get(5..).unwrap_or(&[]);
        let mut spec = StlSpec {
            meshes: Vec::new(),
            region: None,
            binary: false,
            what: StlWhat::Local,
        };
        let mesh_ids = self.physics.mesh_fix_ids();
        let mut k = 0;
        while let Some(w) = words.get(k) {
            let t = w.text.as_str();
            k += 1;
            match t {
                _ if t.starts_with("binary") => spec.binary = true,
                "region" => {
                    let r = words
                        .get(k)
                        .ok_or_else(|| err_at(w, format!("{ILLEGAL}, not enough arguments")))?;
                    if !self.regions.iter().any(|g| g.id == r.text) {
                        return Err(err_at(r, format!("{ILLEGAL}, region ID does not exist")));
                    }
                    spec.region = Some(r.text.clone());
                    k += 1;
                }
                "all" => spec.what = StlWhat::All,
                "local" => spec.what = StlWhat::Local,
                "ghost" => spec.what = StlWhat::Ghost,
                _ if mesh_ids.iter().any(|m| m == t) => spec.meshes.push(t.to_string()),
                _ if self.physics.has_fix(t) => {
                    // liggghts takes any fix for a mesh and crashes on it
                    return Err(err_at(
                        w,
                        format!("dump mesh/stl: fix {t} is not a fix mesh/surface (liggghts 3.8.0 crashes on this dump)"),
                    ));
                }
                _ if self.regions.iter().any(|g| g.id == t) => {
                    return Err(err_at(
                        w,
                        format!("{ILLEGAL}, region found, but not of style 'mesh/tet'"),
                    ))
                }
                _ => return Err(err_at(w, format!("{ILLEGAL}, unknown keyword or mesh"))),
            }
        }
        if spec.meshes.is_empty() {
            spec.meshes = mesh_ids;
            if spec.meshes.is_empty() {
                env.out.message(WARN_NO_MESH);
            }
        }
        Ok(spec)
    }

    /// Whether `id` names a mesh/stl dump.
    fn is_stl_dump(&self, id: &str) -> bool {
        self.dumps.iter().any(|d| d.id == id && d.stl.is_some())
    }

    /// Whether `cmd` is a `dump_modify` of a mesh/stl dump (handled by
    /// [`Engine::cmd_dump_modify_stl`]).
    pub(crate) fn is_stl_dump_modify(&self, cmd: &Command) -> bool {
        cmd.name.text == "dump_modify"
            && cmd.args.first().is_some_and(|w| self.is_stl_dump(&w.text))
    }

    /// `dump_modify` of a mesh/stl dump: Dump's own keywords (`every`, `first`, `pad`,
    /// `flush`; `format` is kept by Dump and unused by the style); any other keyword
    /// gets the style's warning, then only `sort` is known (to Dump's sort buffer) and
    /// the rest is "Illegal dump_modify command", as in liggghts.
    pub(crate) fn cmd_dump_modify_stl(
        &mut self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "dump ID")?;
        if cmd.args.len() < 2 {
            return Err(err_at(id, "Illegal dump_modify command"));
        }
        let mut i = 1;
        while let Some(kw) = cmd.args.get(i) {
            let value = cmd
                .args
                .get(i + 1)
                .ok_or_else(|| err_at(kw, "Illegal dump_modify command"))?;
            match kw.text.as_str() {
                "every" | "first" | "pad" | "flush" => {
                    let sub = Command {
                        args: vec![id.clone(), kw.clone(), value.clone()],
                        ..cmd.clone()
                    };
                    self.cmd_dump_modify(&sub)?;
                }
                "format" => {}
                "append" | "buffer" | "fileper" | "nfile" => {
                    return Err(err_at(
                        kw,
                        format!(
                            "dump_modify {} of a mesh/stl dump is not supported by lmp-rs yet",
                            kw.text
                        ),
                    ))
                }
                "sort" => {
                    env.out.message(WARN_MODIFY);
                    // liggghts sorts the facets by IDs the style never fills in
                    return Err(err_at(
                        kw,
                        "dump_modify sort of a mesh/stl dump is not supported by lmp-rs (liggghts 3.8.0 reorders the facets by uninitialised IDs)",
                    ));
                }
                _ => {
                    env.out.message(WARN_MODIFY);
                    return Err(err_at(kw, "Illegal dump_modify command"));
                }
            }
            i += 2;
        }
        Ok(())
    }

    /// `unfix` of a mesh a mesh/stl dump writes: FixMeshSurface::pre_delete's error.
    pub(crate) fn check_unfix_dumped_mesh(&self, cmd: &Command) -> Result<(), Diagnostic> {
        let Some(w) = cmd.args.first().filter(|_| cmd.name.text == "unfix") else {
            return Ok(());
        };
        let dumped = self
            .dumps
            .iter()
            .filter_map(|d| d.stl.as_ref())
            .any(|s| s.meshes.contains(&w.text));
        if dumped {
            return Err(err_at(
                w,
                format!(
                    "Fix mesh/surface (id {}): can not unfix while dump command is active on mesh",
                    w.text
                ),
            ));
        }
        Ok(())
    }

    /// DumpMeshSTL::init_style at each run's init: one file per snapshot.
    pub(crate) fn check_stl_dumps_init(&self) -> Result<(), Diagnostic> {
        if self
            .dumps
            .iter()
            .any(|d| d.stl.is_some() && !d.target.multifile)
        {
            return Err(Diagnostic::error(
                "You should use a filename like 'dump*.stl' for the 'mesh/stl' command to produce one file per time-step",
            ));
        }
        Ok(())
    }

    /// The facets dump `spec` writes now, mesh by mesh in element order.
    fn stl_facets(&self, spec: &StlSpec) -> Result<Vec<Facet>, Diagnostic> {
        let region = match &spec.region {
            Some(r) => Some(self.regions.iter().find(|g| g.id == *r).ok_or_else(|| {
                Diagnostic::error(format!("{ILLEGAL}, region ID does not exist"))
            })?),
            None => None,
        };
        let mut out = Vec::new();
        if spec.what == StlWhat::Ghost {
            return Ok(out);
        }
        for id in &spec.meshes {
            let mesh = self.physics.mesh_of(id).ok_or_else(|| {
                Diagnostic::error(format!("dump mesh/stl: mesh {id} no longer exists"))
            })?;
            for t in &mesh.tris {
                if region.is_some_and(|r| !r.matches(t.center)) {
                    continue;
                }
                out.push([t.surface_norm, t.node[0], t.node[1], t.node[2]]);
            }
        }
        Ok(out)
    }

    /// Write the snapshot of mesh/stl dump `di` for the current step.
    pub(super) fn write_stl(&mut self, di: usize) -> Result<(), Diagnostic> {
        let d = self
            .dumps
            .get(di)
            .ok_or_else(|| Diagnostic::error("invalid dump"))?;
        let spec = d
            .stl
            .as_deref()
            .cloned()
            .ok_or_else(|| Diagnostic::error("invalid dump"))?;
        if !d.target.multifile {
            return self.check_stl_dumps_init();
        }
        let facets = self.stl_facets(&spec)?;
        let bytes = if spec.binary {
            binary_bytes(&facets)
        } else {
            ascii_text(&facets).into_bytes()
        };
        self.write_snapshot_now(di, &bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_layout_as_liggghts() {
        let f = [
            [0.0, -0.0, 1.0],
            [0.5, 1e-7, 0.004],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 2.0],
        ];
        let s = ascii_text(&[f]);
        assert_eq!(
            s,
            "solid LIGGGHTS_STL_EXPORT\n  facet normal 0 -0 1\n    outer loop\n      vertex 0.5 1e-07 0.004\n      vertex 1 0 0\n      vertex 0 1 2\n    endloop\n  endfacet\nendsolid LIGGGHTS_STL_EXPORT\n"
        );
        assert_eq!(
            ascii_text(&[]),
            "solid LIGGGHTS_STL_EXPORT\nendsolid LIGGGHTS_STL_EXPORT\n"
        );
    }

    #[test]
    fn binary_layout_as_liggghts() {
        let f = [[0.0, 0.0, 1.0]; 4];
        let b = binary_bytes(&[f, f]);
        assert_eq!(b.len(), 84 + 2 * 50);
        assert!(b[..80].starts_with(b"STL File written by LIGGGHTS "));
        assert!(b[28..80].iter().all(|&c| c == b' '));
        assert_eq!(&b[80..84], &2u32.to_le_bytes());
        assert_eq!(&b[92..96], &1f32.to_le_bytes());
    }
}
