//! `fix ID group mesh/surface file F.stl type N [keywords]` (LIGGGHTS-PUBLIC 3.8.0,
//! fix_mesh.cpp, fix_mesh_surface.cpp): a static triangle mesh read from an STL file
//! (io/stl.rs), for `fix wall/gran ... mesh` (pair/liggghts/wall_mesh.rs).
//!
//! LIGGGHTS reads the keywords in three passes and refuses one out of its pass ("unknown
//! keyword or wrong keyword order"): `type`, `verbose`, `heal`, `precision` before the
//! file is read; `move`, `rotate`, `scale` (applied in the order given) after; then
//! `curvature`, `curvature_tolerant`. The topology and quality checks run at the first
//! run setup (mesh/topology.rs), with LIGGGHTS's screen lines, warnings and errors.

use super::{fix_style_any, FixStyle};
use crate::diag::Diagnostic;
use crate::engine::physics::mesh::motion::{Motion, Stress, Wear};
use crate::engine::physics::mesh::TriMesh;
use crate::engine::setup::args;
use crate::engine::state::system::Domain;
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::{Command, Word};

/// Support rows of the styles this file implements.
pub(crate) const REGISTRY: &[Entry] = &[
    e(
        "mesh/surface",
        Fix,
        Partial,
        "LIGGGHTS static STL meshes (ASCII and binary): type, verbose, heal, precision, move, rotate, scale, curvature, curvature_tolerant; its topology, quality checks and messages",
    ),
    e(
        "mesh/surface/stress",
        Fix,
        Partial,
        "LIGGGHTS: mesh/surface's keywords, then reference_point, stress on/off, wear finnie/off; f_ID[1..9]: force, torque about the reference point, the reference point (it moves with the mesh)",
    ),
    e(
        "mesh/surface/planar",
        Fix,
        Partial,
        "LIGGGHTS: mesh/surface's keywords, and its check at the first run that the mesh is planar (an insertion face of fix insert/stream)",
    ),
];

#[derive(Clone, Debug)]
pub struct MeshSurface {
    pub id: String,
    pub atom_type: usize,
    pub mesh: TriMesh,
    heal: bool,
    /// `mesh/surface/planar` (TriMeshPlanar): the first setup checks that it is planar.
    planar: bool,
    /// The first run setup built the topology (FixMesh::setupFlag_).
    pub set_up: bool,
    /// The style word: setup errors point at it.
    at: Word,
    /// Node velocities, movers and rebuild state (mesh/motion.rs).
    pub motion: Motion,
    /// `mesh/surface/stress`'s module.
    pub stress: Option<Stress>,
}

/// LIGGGHTS's fix_error words; `id` is the label "STYLE (id ID)" (see [`label`]).
fn err(id: &str, w: &Word, why: &str) -> Diagnostic {
    Diagnostic::error_at(w.span, format!("Fix {id}: {why}"))
}

/// Pass-1 keywords (FixMesh before the file is read).
struct Pass1 {
    atom_type: Option<i64>,
    heal: bool,
    precision: Option<f64>,
}

fn pass1(id: &str, a: &[Word], k: &mut usize) -> Result<Pass1, Diagnostic> {
    let mut p = Pass1 {
        atom_type: None,
        heal: false,
        precision: None,
    };
    let need = |k: usize, what: &str| -> Result<&Word, Diagnostic> {
        a.get(k)
            .ok_or_else(|| err(id, &a[k - 1], &format!("not enough arguments for '{what}'")))
    };
    while let Some(w) = a.get(*k) {
        match w.text.as_str() {
            "type" => {
                let t = args::int(need(*k + 1, "type")?, "type")?;
                if t < 1 {
                    return Err(err(id, &a[*k + 1], "'type' > 0 required"));
                }
                p.atom_type = Some(t);
                *k += 2;
            }
            "verbose" => {
                let v = need(*k + 1, "verbose")?;
                if v.text != "yes" && v.text != "no" {
                    return Err(err(id, v, "expecing 'yes' or 'no' for 'verbose'"));
                }
                *k += 2;
            }
            "heal" => {
                let v = need(*k + 1, "heal")?;
                match v.text.as_str() {
                    "auto_remove_duplicates" => p.heal = true,
                    "no" => {}
                    _ => {
                        return Err(err(
                            id,
                            v,
                            "expecing 'auto_remove_duplicates' or 'no' for 'heal'",
                        ))
                    }
                }
                *k += 2;
            }
            "precision" => {
                let x = args::float(need(*k + 1, "precision")?, "precision")?;
                if !(0.0..=0.001).contains(&x) {
                    return Err(err(id, &a[*k + 1], "0 < precision < 0.001 required"));
                }
                p.precision = Some(x);
                *k += 2;
            }
            "region" | "min_feature_length" | "element_exclusion_list" => {
                return Err(Diagnostic::error_at(
                    w.span,
                    format!(
                        "fix mesh/surface '{}' is not supported by lmp-rs yet",
                        w.text
                    ),
                ))
            }
            _ => break,
        }
    }
    Ok(p)
}

impl MeshSurface {
    /// Parse the command and read the mesh file; returns the fix and its screen lines.
    pub fn parse(cmd: &Command) -> Result<(MeshSurface, Vec<String>), Diagnostic> {
        let a = &cmd.args;
        let id = a.first().ok_or_else(|| args::missing(cmd, "fix ID"))?;
        let style = a.get(2).ok_or_else(|| args::missing(cmd, "fix style"))?;
        let label = format!("{} (id {})", style.text, id.text);
        let idt = label.as_str();
        if a.len() < 5 {
            return Err(err(
                idt,
                style,
                "not enough arguments - at least keyword 'file' and a filename are required.",
            ));
        }
        if a[3].text != "file" {
            return Err(err(idt, &a[3], "expecting keyword 'file' or 'fix'"));
        }
        let fname = &a[4];
        let mut k = 5;
        let p1 = pass1(idt, a, &mut k)?;
        let mut mesh = TriMesh::new();
        if let Some(x) = p1.precision.filter(|x| *x > 0.0) {
            mesh.precision = x;
        }
        let lines = read_mesh(&id.text, fname, &mut mesh, p1.heal)?;
        let k0 = k;
        k = pass2(idt, a, k, &mut mesh)?;
        let manipulated = k > k0;
        let Some(atom_type) = p1.atom_type else {
            return Err(err(idt, style, "expecting keyword 'type'"));
        };
        let mut motion = Motion::new();
        k = pass3(
            idt,
            a,
            k,
            &mut mesh,
            &mut motion,
            style.text == "mesh/surface",
        )?;
        let mut stress = None;
        let mut warnings = Vec::new();
        if style.text == "mesh/surface/stress" {
            let (s, w) = parse_stress(idt, a, &mut k, manipulated)?;
            stress = Some(s);
            warnings = w;
        }
        if let Some(w) = a.get(k) {
            return Err(err(
                idt,
                w,
                &format!("unknown keyword or wrong keyword order: {}", w.text),
            ));
        }
        let fix = MeshSurface {
            id: id.text.clone(),
            atom_type: atom_type as usize,
            mesh,
            heal: p1.heal,
            planar: style.text == "mesh/surface/planar",
            set_up: false,
            at: style.clone(),
            motion,
            stress,
        };
        let mut fix = fix;
        fix.init_surface_vel();
        let mut lines = lines;
        lines.extend(warnings);
        Ok((fix, lines))
    }

    /// FixMesh::initialSetup at the first run setup: elements outside the box are lost
    /// (an error), then the topology and the quality check. Returns the screen lines
    /// (prefixed with `screen`) and warnings, in LIGGGHTS's order.
    pub fn initial_setup(
        &mut self,
        domain: &Domain,
        screen: &str,
    ) -> Result<Vec<String>, Diagnostic> {
        let m = &mut self.mesh;
        let id = self.id.as_str();
        if m.tris.is_empty() || m.span() < 1e-4 {
            return Err(Diagnostic::error_at(self.at.span, "Mesh error - root causes: (a) mesh empty or (b) dimensions too small - use different unit system"));
        }
        let com = m.center_of_mass();
        let (lo, hi) = (domain.lo, domain.hi);
        let inside = |p: &[f64; 3]| (0..3).all(|d| p[d] >= lo[d] - 1.0e-8 && p[d] < hi[d] + 1.0e-8);
        let lost = m.tris.iter().filter(|t| !inside(&t.center)).count();
        if lost > 0 {
            return Err(Diagnostic::error_at(
                self.at.span,
                lost_message(m, id, lost, com, lo, hi),
            ));
        }
        m.refresh();
        m.build_topology(lo, hi);
        let q = m
            .quality_check(id, self.heal)
            .map_err(|e| Diagnostic::error_at(self.at.span, e))?;
        // TriMeshPlanar::postInitialSetup
        if self.planar && !m.is_planar() {
            return Err(Diagnostic::error_at(
                self.at.span,
                "Face defined as planar face is in fact not planar. You might want to check the 'curvature' setting",
            ));
        }
        let mut out: Vec<String> = q.screen.iter().map(|l| format!("{screen}{l}")).collect();
        out.extend(q.warnings.iter().map(|w| format!("WARNING: {w}")));
        let all_in = m
            .tris
            .iter()
            .flat_map(|t| t.node.iter())
            .all(|p| (0..3).all(|d| p[d] >= lo[d] && p[d] <= hi[d]));
        if !all_in {
            out.push("WARNING: Not all nodes of fix mesh inside simulation box, elements will be deleted or wrapped around periodic boundary conditions (./src/fix_mesh.cpp:531)".into());
        }
        out.push(format!(
            "{screen}Import and parallelization of mesh {id} containing {} triangle(s) successful",
            m.tris.len()
        ));
        self.set_up = true;
        Ok(out)
    }
}

/// MultiNodeMeshParallel::initialSetup's words for elements whose centre is outside the
/// box (numbers as printf's %f).
fn lost_message(
    m: &TriMesh,
    id: &str,
    lost: usize,
    com: [f64; 3],
    lo: [f64; 3],
    hi: [f64; 3],
) -> String {
    let f = |x: f64| {
        crate::io::printf::c_format("%f", &[crate::io::printf::FmtArg::Float(x)])
            .unwrap_or_else(|_| x.to_string())
    };
    let v3 = |c: [f64; 3]| format!("{} / {} / {}", f(c[0]), f(c[1]), f(c[2]));
    let bx = format!(
        "     simulation box x from {} to {} y  from {} to {} z from {} to {}\n",
        f(lo[0]),
        f(hi[0]),
        f(lo[1]),
        f(hi[1]),
        f(lo[2]),
        f(hi[2])
    );
    let tail = "     (gives indication about changes in scale/tranlate/rotate necessary to make simulation run)\n";
    let please =
        "Please use 'boundary m m m' or scale/translate/rotate the mesh or change its dynamics\n";
    if lost == m.tris.len() {
        return format!("Mesh (id {id}): All {lost} mesh elements have been lost / left the domain. \n{please}FYI: center of mass of mesh including scale/tranlate/rotate is {}\n{bx}{tail}", v3(com));
    }
    let kept = TriMesh {
        tris: m
            .tris
            .iter()
            .filter(|t| {
                (0..3).all(|d| t.center[d] >= lo[d] - 1.0e-8 && t.center[d] < hi[d] + 1.0e-8)
            })
            .cloned()
            .collect(),
        ..TriMesh::new()
    };
    format!("Mesh (id {id}): {lost} mesh elements have been lost / left the domain. \n{please}FYI: center of mass of mesh including scale/tranlate/rotate before cutting out elements is {}\n{bx}     center of mass of mesh after cutting out elements outside simulation box is is        {}\n{tail}", v3(com), v3(kept.center_of_mass()))
}

/// Read the STL file into `mesh`; the screen lines LIGGGHTS prints at the command.
fn read_mesh(
    id: &str,
    fname: &Word,
    mesh: &mut TriMesh,
    heal: bool,
) -> Result<Vec<String>, Diagnostic> {
    let name = fname.text.as_str();
    if name.len() < 5 {
        return Err(Diagnostic::error_at(
            fname.span,
            "Illegal command, file name too short for input of triangular mesh",
        ));
    }
    let ext = &name[name.len() - 3..];
    if ext.eq_ignore_ascii_case("vtk") {
        return Err(Diagnostic::error_at(
            fname.span,
            "fix mesh/surface: VTK mesh files are not supported by lmp-rs yet",
        ));
    }
    if ext != "stl" && ext != "STL" {
        return Err(Diagnostic::error_at(
            fname.span,
            "Illegal command, need either an STL file or a VTK file as input for triangular mesh.",
        ));
    }
    let bytes = std::fs::read(name).map_err(|e| {
        Diagnostic::error_at(fname.span, format!("Cannot open mesh file {name}"))
            .with_help(e.to_string())
    })?;
    let stl = crate::io::stl::parse(&bytes, name).map_err(|e| {
        let d = Diagnostic::error_at(fname.span, format!("fix mesh/surface (id {id}): {e}"));
        match &e.liggghts_note {
            Some(n) => d.with_help(n.clone()),
            None => d,
        }
    })?;
    for f in &stl.facets {
        mesh.add(f.nodes, f.line, heal);
    }
    Ok(vec![
        String::new(),
        format!("Reading STL file '{name}' (mesh processing step 1/3) "),
    ])
}

/// Pass 2 (FixMesh after reading): move, rotate, scale in the order given.
fn pass2(id: &str, a: &[Word], mut k: usize, mesh: &mut TriMesh) -> Result<usize, Diagnostic> {
    let num = |k: usize| -> Result<f64, Diagnostic> {
        let w = a
            .get(k)
            .ok_or_else(|| err(id, &a[a.len() - 1], "not enough arguments"))?;
        args::float(w, "number")
    };
    while let Some(w) = a.get(k) {
        match w.text.as_str() {
            "move" => {
                mesh.translate([num(k + 1)?, num(k + 2)?, num(k + 3)?]);
                k += 4;
            }
            "rotate" => {
                if a.len() < k + 7 {
                    return Err(err(id, w, "not enough arguments"));
                }
                if a[k + 1].text != "axis" {
                    return Err(err(
                        id,
                        &a[k + 1],
                        "expecting keyword 'axis' after keyword 'rotate'",
                    ));
                }
                if a[k + 5].text != "angle" {
                    return Err(err(
                        id,
                        &a[k + 5],
                        "expecting keyword 'angle' after axis definition",
                    ));
                }
                let axis = [num(k + 2)?, num(k + 3)?, num(k + 4)?];
                let m = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
                if m < 1e-5 {
                    return Err(err(id, &a[k + 1], "illegal magnitude of rotation axis"));
                }
                mesh.rotate_deg(axis, num(k + 6)?);
                k += 7;
            }
            "scale" => {
                mesh.scale(num(k + 1)?);
                k += 2;
            }
            "temperature" | "mass_temperature" => {
                return Err(Diagnostic::error_at(
                    w.span,
                    format!(
                        "fix mesh/surface '{}' is not supported by lmp-rs yet",
                        w.text
                    ),
                ))
            }
            _ => break,
        }
    }
    Ok(k)
}

/// Pass 3 (FixMeshSurface): curvature, curvature_tolerant.
fn pass3(
    id: &str,
    a: &[Word],
    mut k: usize,
    mesh: &mut TriMesh,
    motion: &mut Motion,
    plain: bool,
) -> Result<usize, Diagnostic> {
    while let Some(w) = a.get(k) {
        match w.text.as_str() {
            "curvature" => {
                let v = a
                    .get(k + 1)
                    .ok_or_else(|| err(id, w, "not enough arguments for 'curvature'"))?;
                let c = args::float(v, "curvature")?;
                if c <= 0. || c > 60. {
                    return Err(err(id, v, "0° < curvature < 60° required"));
                }
                mesh.curvature = (c * std::f64::consts::PI / 180.).cos();
                k += 2;
            }
            "curvature_tolerant" => {
                let v = a
                    .get(k + 1)
                    .ok_or_else(|| err(id, w, "not enough arguments for 'curvature_tolerant'"))?;
                mesh.curvature_tolerant = match v.text.as_str() {
                    "yes" => true,
                    "no" => false,
                    _ => {
                        return Err(err(
                            id,
                            v,
                            "expecting 'yes' or 'no' after 'curvature_tolerant'",
                        ))
                    }
                };
                k += 2;
            }
            "surface_vel" => {
                if a.len() < k + 4 {
                    return Err(err(id, w, "not enough arguments"));
                }
                let mut v = [0.0; 3];
                for d in 0..3 {
                    let x = &a[k + 1 + d];
                    if x.text.starts_with("v_") {
                        return Err(Diagnostic::error_at(
                            x.span,
                            "fix mesh/surface 'surface_vel' from variables is not supported by lmp-rs yet",
                        ));
                    }
                    v[d] = args::float(x, "surface_vel")?;
                }
                motion.surface_vel = Some(v);
                k += 4;
            }
            "surface_ang_vel" | "extrude_planar" => {
                return Err(Diagnostic::error_at(
                    w.span,
                    format!(
                        "fix mesh/surface '{}' is not supported by lmp-rs yet",
                        w.text
                    ),
                ))
            }
            _ if plain => {
                return Err(err(
                    id,
                    w,
                    &format!("unknown keyword or wrong keyword order: {}", w.text),
                ))
            }
            _ => break,
        }
    }
    Ok(k)
}

/// MeshModuleStress's keywords: reference_point, stress on/off, wear finnie/off.
fn parse_stress(
    id: &str,
    a: &[Word],
    k: &mut usize,
    manipulated: bool,
) -> Result<(Stress, Vec<String>), Diagnostic> {
    let mut s = Stress::default();
    let mut warnings = Vec::new();
    let mut on = true;
    let mut wear = false;
    let short = |w: &Word| Diagnostic::error_at(w.span, "not enough arguments");
    while let Some(w) = a.get(*k) {
        match w.text.as_str() {
            "reference_point" => {
                if a.len() < *k + 4 {
                    return Err(short(w));
                }
                if manipulated {
                    warnings.push("WARNING: Mesh for fix mesh/surface/stress has been scaled, moved, or rotated.\nPlease note that values for 'reference_point' refer to the scaled, moved, or rotated configuration (./src/mesh_module_stress.cpp:106)".to_string());
                }
                for d in 0..3 {
                    s.p_ref[d] = args::float(&a[*k + 1 + d], "reference_point")?;
                }
                *k += 4;
            }
            "stress" | "wear" => {
                let Some(v) = a.get(*k + 1) else {
                    return Err(short(w));
                };
                match (w.text.as_str(), v.text.as_str()) {
                    ("stress", "on") => on = true,
                    ("stress", "off") => on = false,
                    ("wear", "finnie") => wear = true,
                    ("wear", "off") => wear = false,
                    ("stress", _) => {
                        return Err(Diagnostic::error_at(
                            v.span,
                            "expecting 'on' or 'off' as stress argument",
                        ))
                    }
                    _ => {
                        return Err(Diagnostic::error_at(
                            v.span,
                            "expecting 'finnie' or 'off' as wear argument",
                        ))
                    }
                }
                *k += 2;
            }
            _ => break,
        }
    }
    if !on {
        return Err(err(
            id,
            &a[2],
            "'stress off' is not supported by lmp-rs yet",
        ));
    }
    if wear {
        s.wear = Some(Wear::default());
    }
    Ok((s, warnings))
}

impl MeshSurface {
    /// FixMeshSurface::initVel (constant `surface_vel`): each node's velocity is the
    /// surface velocity's part in the element's plane, scaled to its full magnitude.
    fn init_surface_vel(&mut self) {
        let Some(cv) = self.motion.surface_vel else {
            return;
        };
        let mag = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let vmag = mag(&cv);
        let v: Vec<[[f64; 3]; 3]> = self
            .mesh
            .tris
            .iter()
            .map(|t| {
                let n = t.surface_norm;
                let scp = cv[0] * n[0] + cv[1] * n[1] + cv[2] * n[2];
                let tmp = [n[0] * scp, n[1] * scp, n[2] * scp];
                let mut e = [cv[0] - tmp[0], cv[1] - tmp[1], cv[2] - tmp[2]];
                let m = mag(&e);
                if m > 0. {
                    let inv = 1. / m;
                    e = [inv * e[0], inv * e[1], inv * e[2]];
                    e = [e[0] * vmag, e[1] * vmag, e[2] * vmag];
                }
                [e; 3]
            })
            .collect();
        self.motion.v = Some(v);
    }

    /// The per-run init of the stress module: k_finnie for wear (MeshModuleStress::init).
    pub fn stress_init(
        &mut self,
        props: &crate::engine::physics::pair::liggghts_props::Props,
        ntypes: usize,
    ) -> Result<(), Diagnostic> {
        let n = self.mesh.tris.len();
        let Some(s) = &mut self.stress else {
            return Ok(());
        };
        s.f.resize(n, [0.0; 3]);
        if let Some(w) = &mut s.wear {
            w.k = props.per_type_pair("k_finnie", ntypes, "meshmodule/stress")?;
            w.n1 = ntypes + 1;
            w.wear.resize(n, 0.0);
            w.step.resize(n, 0.0);
        }
        Ok(())
    }

    /// MeshModuleStress::pre_force, and the clearing of the reverse-communicated
    /// per-element values (FixMesh::pre_force and setup_pre_force).
    pub fn stress_pre_force(&mut self, step: bool) {
        let Some(s) = &mut self.stress else {
            return;
        };
        if step {
            s.f_old = s.f_total;
            s.t_old = s.t_total;
            s.f_total = [0.0; 3];
            s.t_total = [0.0; 3];
            s.updated = false;
        }
        s.f.iter_mut().for_each(|f| *f = [0.0; 3]);
        if let Some(w) = &mut s.wear {
            w.step.iter_mut().for_each(|x| *x = 0.0);
        }
    }
}

impl FixStyle for MeshSurface {
    /// MeshModuleStress::calc_total_force: the step's wear added, the totals current.
    fn final_integrate(
        &mut self,
        _atoms: &mut crate::engine::state::system::Atoms,
        _g: u32,
        _dtf: f64,
    ) {
        if let Some(s) = &mut self.stress {
            if let Some(w) = &mut s.wear {
                for (a, b) in w.wear.iter_mut().zip(w.step.iter_mut()) {
                    *a += *b;
                    *b = 0.0;
                }
            }
            s.calc_sigma(&self.mesh);
            s.updated = true;
        }
    }

    fn forces_reneighbor(&self, ntimestep: i64) -> bool {
        self.motion.next_reneighbor == ntimestep
    }

    /// f_ID[1..9]: total force, torque about p_ref, p_ref.
    fn vector(&self, i: usize) -> Option<f64> {
        let s = self.stress.as_ref()?;
        let (f, t) = if s.updated {
            (s.f_total, s.t_total)
        } else {
            (s.f_old, s.t_old)
        };
        match i {
            1..=3 => Some(f[i - 1]),
            4..=6 => Some(t[i - 4]),
            7..=9 => Some(s.p_ref[i - 7]),
            _ => None,
        }
    }

    fix_style_any!();
}
