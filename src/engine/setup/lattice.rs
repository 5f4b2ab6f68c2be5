//! The `lattice` command: unit cell, basis, orientation and the lattice↔box maps, with
//! LAMMPS's operation order (lattice.cpp) so that created positions are bit-identical.

use crate::diag::Diagnostic;
use crate::engine::setup::args::{illegal, parse_f64, parse_i64};
use crate::engine::setup::create::fmt8;
use crate::engine::state::world::World;
use crate::registry::{e, Entry, Kind, Support::*};
use crate::script::command::Command;
use crate::script::command::Env;

/// The `lattice` command's row, then its styles' rows (the style rows are still also in
/// `crate::registry::ENTRIES`, CLI's list; the integrator removes them there).
pub(crate) const REGISTRY: &[Entry] = &[
    e(
        "lattice",
        Kind::Command,
        Full,
        "all styles; origin, orient, spacing, a1-a3, basis",
    ),
    e("none", Kind::Lattice, Full, ""),
    e("sc", Kind::Lattice, Full, ""),
    e("bcc", Kind::Lattice, Full, ""),
    e("fcc", Kind::Lattice, Full, ""),
    e("sq", Kind::Lattice, Full, ""),
    e("sq2", Kind::Lattice, Full, ""),
    e("hex", Kind::Lattice, Full, ""),
    e("custom", Kind::Lattice, Full, ""),
    e("hcp", Kind::Lattice, Full, ""),
    e("diamond", Kind::Lattice, Full, ""),
];

/// The lattice styles (rows in [`REGISTRY`]) paired with what they build.
const STYLES: &[(&str, LatticeStyle)] = &[
    ("none", LatticeStyle::None),
    ("sc", LatticeStyle::Sc),
    ("bcc", LatticeStyle::Bcc),
    ("fcc", LatticeStyle::Fcc),
    ("hcp", LatticeStyle::Hcp),
    ("diamond", LatticeStyle::Diamond),
    ("sq", LatticeStyle::Sq),
    ("sq2", LatticeStyle::Sq2),
    ("hex", LatticeStyle::Hex),
    ("custom", LatticeStyle::Custom),
];

/// `lattice style scale [keywords]`: the new lattice, after printing its spacing (as
/// LAMMPS does for every style but `none`) and recording it in the world.
pub(crate) fn command(
    cmd: &Command,
    world: &mut World,
    env: &mut Env,
) -> Result<Lattice, Diagnostic> {
    let lat = Lattice::from_command(cmd, world.dimension, world.units.name)?;
    if lat.style != LatticeStyle::None {
        let log = world.lammps.semantics().log_layout;
        let fmt8 = |x: f64| fmt8(x, log);
        env.out.message(&format!(
            "Lattice spacing in x,y,z = {} {} {}",
            fmt8(lat.spacing[0]),
            fmt8(lat.spacing[1]),
            fmt8(lat.spacing[2])
        ));
    }
    world.lattice_spacing = lat.spacing;
    Ok(lat)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LatticeStyle {
    None,
    Sc,
    Bcc,
    Fcc,
    Hcp,
    Diamond,
    Sq,
    Sq2,
    Hex,
    Custom,
}

#[derive(Clone, Debug)]
pub struct Lattice {
    pub style: LatticeStyle,
    pub scale: f64,
    pub basis: Vec<[f64; 3]>,
    /// xlattice, ylattice, zlattice.
    pub spacing: [f64; 3],
    origin: [f64; 3],
    primitive: [[f64; 3]; 3],
    priminv: [[f64; 3]; 3],
    rotaterow: [[f64; 3]; 3],
    rotatecol: [[f64; 3]; 3],
}

impl Lattice {
    /// The default lattice, `none 1.0`.
    pub fn none(spacing: f64) -> Self {
        Lattice {
            style: LatticeStyle::None,
            scale: 1.0,
            basis: Vec::new(),
            spacing: [spacing; 3],
            origin: [0.0; 3],
            primitive: [[0.0; 3]; 3],
            priminv: [[0.0; 3]; 3],
            rotaterow: [[0.0; 3]; 3],
            rotatecol: [[0.0; 3]; 3],
        }
    }

    /// Parse a `lattice` command for a `dimension`-d world in `units` (si or lj).
    pub fn from_command(cmd: &Command, dimension: usize, units: &str) -> Result<Self, Diagnostic> {
        let style_w = cmd.arg(0, "lattice style")?;
        let Some(&(_, style)) = STYLES.iter().find(|(name, _)| *name == style_w.text) else {
            return Err(illegal(
                cmd,
                style_w,
                &format!("unknown lattice style '{}'", style_w.text),
            ));
        };
        if style == LatticeStyle::None {
            if cmd.args.len() != 2 {
                let w = cmd.args.get(2).unwrap_or(style_w);
                return Err(illegal(cmd, w, "lattice none takes exactly one spacing"));
            }
            let w = cmd.arg(1, "lattice spacing")?;
            let s = parse_f64(w)?;
            if s <= 0.0 {
                return Err(illegal(cmd, w, "spacing must be > 0"));
            }
            return Ok(Lattice::none(s));
        }
        use LatticeStyle::*;
        if dimension == 2 && matches!(style, Sc | Bcc | Fcc | Hcp | Diamond) {
            return Err(crate::engine::setup::args::err_at(
                style_w,
                "Lattice style incompatible with simulation dimension",
            ));
        }
        if dimension == 3 && matches!(style, Sq | Sq2 | Hex) {
            return Err(crate::engine::setup::args::err_at(
                style_w,
                "Lattice style incompatible with simulation dimension",
            ));
        }
        let scale_w = cmd.arg(1, "lattice scale")?;
        let mut scale = parse_f64(scale_w)?;
        if scale <= 0.0 {
            return Err(illegal(cmd, scale_w, "scale must be > 0"));
        }
        let CellKeywords {
            basis,
            origin,
            orient,
            a,
            user_spacing,
        } = CellKeywords::parse(cmd, style)?;

        let whole = &cmd.name;
        let fail = |msg: &str| crate::engine::setup::args::err_at(whole, msg);
        check_cell(whole, dimension, origin, orient, &a, &basis, user_spacing)?;
        if units == "lj" {
            // scale is a reduced density: n_basis / (V_cell · ρ*) to the 1/dim
            let volume = dot(a[0], cross(a[1], a[2]));
            scale = (basis.len() as f64 / volume / scale).powf(1.0 / dimension as f64);
        }

        let mut lat = Lattice {
            style,
            scale,
            basis,
            spacing: [0.0; 3],
            origin,
            primitive: [[0.0; 3]; 3],
            priminv: [[0.0; 3]; 3],
            rotaterow: [[0.0; 3]; 3],
            rotatecol: [[0.0; 3]; 3],
        };
        lat.setup_transform(a, orient).map_err(|m| fail(&m))?;
        lat.set_spacing(user_spacing);
        Ok(lat)
    }

    /// The spacing: the user's (times the scale), or the extent of the rotated, scaled
    /// unit cell.
    fn set_spacing(&mut self, user_spacing: Option<[f64; 3]>) {
        match user_spacing {
            Some(s) => self.spacing = [s[0] * self.scale, s[1] * self.scale, s[2] * self.scale],
            Option::None => {
                // extent of the rotated, scaled unit cell (origin offset is 0 here)
                let mut lo = [1.0e30f64; 3];
                let mut hi = [-1.0e30f64; 3];
                for corner in 0..8 {
                    let p = [
                        (corner & 1) as f64,
                        ((corner >> 1) & 1) as f64,
                        ((corner >> 2) & 1) as f64,
                    ];
                    let q = self.lattice2box(p);
                    for k in 0..3 {
                        lo[k] = lo[k].min(q[k]);
                        hi[k] = hi[k].max(q[k]);
                    }
                }
                self.spacing = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
            }
        }
    }

    fn setup_transform(&mut self, a: [[f64; 3]; 3], orient: [[i64; 3]; 3]) -> Result<(), String> {
        let p = [
            [a[0][0], a[1][0], a[2][0]],
            [a[0][1], a[1][1], a[2][1]],
            [a[0][2], a[1][2], a[2][2]],
        ];
        self.primitive = p;
        let det =
            p[0][0] * p[1][1] * p[2][2] + p[0][1] * p[1][2] * p[2][0] + p[0][2] * p[1][0] * p[2][1]
                - p[0][0] * p[1][2] * p[2][1]
                - p[0][1] * p[1][0] * p[2][2]
                - p[0][2] * p[1][1] * p[2][0];
        if det == 0.0 {
            return Err("Degenerate lattice primitive vectors".into());
        }
        let mut inv = [[0.0; 3]; 3];
        inv[0][0] = (p[1][1] * p[2][2] - p[1][2] * p[2][1]) / det;
        inv[1][0] = (p[1][2] * p[2][0] - p[1][0] * p[2][2]) / det;
        inv[2][0] = (p[1][0] * p[2][1] - p[1][1] * p[2][0]) / det;
        inv[0][1] = (p[0][2] * p[2][1] - p[0][1] * p[2][2]) / det;
        inv[1][1] = (p[0][0] * p[2][2] - p[0][2] * p[2][0]) / det;
        inv[2][1] = (p[0][1] * p[2][0] - p[0][0] * p[2][1]) / det;
        inv[0][2] = (p[0][1] * p[1][2] - p[0][2] * p[1][1]) / det;
        inv[1][2] = (p[0][2] * p[1][0] - p[0][0] * p[1][2]) / det;
        inv[2][2] = (p[0][0] * p[1][1] - p[0][1] * p[1][0]) / det;
        self.priminv = inv;
        for (r, o) in orient.iter().enumerate() {
            let lensq = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
            let length = (lensq as f64).sqrt();
            if length == 0.0 {
                return Err("Zero-length lattice orient vector".into());
            }
            for c in 0..3 {
                self.rotaterow[r][c] = o[c] as f64 / length;
            }
        }
        for r in 0..3 {
            for c in 0..3 {
                self.rotatecol[c][r] = self.rotaterow[r][c];
            }
        }
        Ok(())
    }

    /// Lattice coordinates to box coordinates (LAMMPS `Lattice::lattice2box`).
    pub fn lattice2box(&self, x: [f64; 3]) -> [f64; 3] {
        let p = &self.primitive;
        let mut x1 = p[0][0] * x[0] + p[0][1] * x[1] + p[0][2] * x[2];
        let mut y1 = p[1][0] * x[0] + p[1][1] * x[1] + p[1][2] * x[2];
        let mut z1 = p[2][0] * x[0] + p[2][1] * x[1] + p[2][2] * x[2];
        x1 *= self.scale;
        y1 *= self.scale;
        z1 *= self.scale;
        let r = &self.rotaterow;
        let xn = r[0][0] * x1 + r[0][1] * y1 + r[0][2] * z1;
        let yn = r[1][0] * x1 + r[1][1] * y1 + r[1][2] * z1;
        let zn = r[2][0] * x1 + r[2][1] * y1 + r[2][2] * z1;
        [
            xn + self.spacing[0] * self.origin[0],
            yn + self.spacing[1] * self.origin[1],
            zn + self.spacing[2] * self.origin[2],
        ]
    }

    /// Box coordinates to lattice coordinates (LAMMPS `Lattice::box2lattice`).
    pub fn box2lattice(&self, b: [f64; 3]) -> [f64; 3] {
        let x = b[0] - self.spacing[0] * self.origin[0];
        let y = b[1] - self.spacing[1] * self.origin[1];
        let z = b[2] - self.spacing[2] * self.origin[2];
        let r = &self.rotatecol;
        let mut x1 = r[0][0] * x + r[0][1] * y + r[0][2] * z;
        let mut y1 = r[1][0] * x + r[1][1] * y + r[1][2] * z;
        let mut z1 = r[2][0] * x + r[2][1] * y + r[2][2] * z;
        x1 /= self.scale;
        y1 /= self.scale;
        z1 /= self.scale;
        let p = &self.priminv;
        [
            p[0][0] * x1 + p[0][1] * y1 + p[0][2] * z1,
            p[1][0] * x1 + p[1][1] * y1 + p[1][2] * z1,
            p[2][0] * x1 + p[2][1] * y1 + p[2][2] * z1,
        ]
    }
}

fn dot(u: [f64; 3], v: [f64; 3]) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

fn cross(u: [f64; 3], v: [f64; 3]) -> [f64; 3] {
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

/// The unit cell as the `lattice` keywords (origin, orient, spacing, a1-a3, basis) leave
/// it, starting from the style's standard cell.
struct CellKeywords {
    basis: Vec<[f64; 3]>,
    origin: [f64; 3],
    orient: [[i64; 3]; 3],
    a: [[f64; 3]; 3],
    user_spacing: Option<[f64; 3]>,
}

impl CellKeywords {
    /// The keywords after `lattice STYLE SCALE`.
    fn parse(cmd: &Command, style: LatticeStyle) -> Result<Self, Diagnostic> {
        use LatticeStyle::*;
        let mut c = CellKeywords {
            basis: standard_basis(style),
            origin: [0.0f64; 3],
            orient: [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            a: [[1.0f64, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            user_spacing: Option::None,
        };
        if matches!(style, Hex | Hcp) {
            c.a[1][1] = 3.0f64.sqrt();
        }
        if style == Hcp {
            c.a[2][2] = (8.0f64 / 3.0).sqrt();
        }
        let mut i = 2;
        let n = cmd.args.len();
        while i < n {
            let kw = &cmd.args[i];
            let need = |k: usize| -> Result<(), Diagnostic> {
                if i + k >= n {
                    Err(illegal(
                        cmd,
                        kw,
                        &format!("'{}' needs {} values", kw.text, k),
                    ))
                } else {
                    Ok(())
                }
            };
            let three = |j: usize| -> Result<[f64; 3], Diagnostic> {
                Ok([
                    parse_f64(&cmd.args[j])?,
                    parse_f64(&cmd.args[j + 1])?,
                    parse_f64(&cmd.args[j + 2])?,
                ])
            };
            match kw.text.as_str() {
                "origin" => {
                    need(3)?;
                    let o = three(i + 1)?;
                    for (k, &v) in o.iter().enumerate() {
                        if !(0.0..1.0).contains(&v) {
                            return Err(illegal(
                                cmd,
                                &cmd.args[i + 1 + k],
                                "origin must be in [0,1)",
                            ));
                        }
                    }
                    c.origin = o;
                    i += 4;
                }
                "orient" => {
                    need(4)?;
                    let d = match cmd.args[i + 1].text.as_str() {
                        "x" => 0,
                        "y" => 1,
                        "z" => 2,
                        _ => return Err(illegal(cmd, &cmd.args[i + 1], "orient needs x, y or z")),
                    };
                    for k in 0..3 {
                        c.orient[d][k] = parse_i64(&cmd.args[i + 2 + k])?;
                    }
                    i += 5;
                }
                "spacing" => {
                    need(3)?;
                    c.user_spacing = Some(three(i + 1)?);
                    i += 4;
                }
                "a1" | "a2" | "a3" => {
                    need(3)?;
                    if style != Custom {
                        return Err(crate::engine::setup::args::err_at(
                            kw,
                            "Invalid option in lattice command for non-custom style",
                        ));
                    }
                    let k = (kw.text.as_bytes()[1] - b'1') as usize;
                    c.a[k] = three(i + 1)?;
                    i += 4;
                }
                "basis" => {
                    need(3)?;
                    if style != Custom {
                        return Err(crate::engine::setup::args::err_at(
                            kw,
                            "Invalid option in lattice command for non-custom style",
                        ));
                    }
                    let b = three(i + 1)?;
                    for (k, &v) in b.iter().enumerate() {
                        if !(0.0..1.0).contains(&v) {
                            return Err(illegal(
                                cmd,
                                &cmd.args[i + 1 + k],
                                "basis coordinates must be in [0,1)",
                            ));
                        }
                    }
                    c.basis.push(b);
                    i += 4;
                }
                other => return Err(illegal(cmd, kw, &format!("unknown keyword '{other}'"))),
            }
        }
        Ok(c)
    }
}

/// The basis of a standard style (custom: from `basis` keywords).
fn standard_basis(style: LatticeStyle) -> Vec<[f64; 3]> {
    use LatticeStyle::*;
    match style {
        Sc | Sq => vec![[0.0, 0.0, 0.0]],
        Bcc => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]],
        Fcc => vec![
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.0],
            [0.5, 0.0, 0.5],
            [0.0, 0.5, 0.5],
        ],
        Hcp => vec![
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.0],
            [0.5, 5.0 / 6.0, 0.5],
            [0.0, 1.0 / 3.0, 0.5],
        ],
        Sq2 | Hex => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.0]],
        Diamond => vec![
            [0.0, 0.0, 0.0],
            [0.0, 0.5, 0.5],
            [0.5, 0.0, 0.5],
            [0.5, 0.5, 0.0],
            [0.25, 0.25, 0.25],
            [0.25, 0.75, 0.75],
            [0.75, 0.25, 0.75],
            [0.75, 0.75, 0.25],
        ],
        Custom | None => Vec::new(),
    }
}

/// Lattice::Lattice's checks of the cell once the keywords are read, in its order.
fn check_cell(
    whole: &crate::script::command::Word,
    dimension: usize,
    origin: [f64; 3],
    orient: [[i64; 3]; 3],
    a: &[[f64; 3]; 3],
    basis: &[[f64; 3]],
    user_spacing: Option<[f64; 3]>,
) -> Result<(), Diagnostic> {
    let fail = |msg: &str| crate::engine::setup::args::err_at(whole, msg);
    if basis.is_empty() {
        return Err(fail("No basis atoms in lattice"));
    }
    let dot_i = |u: [i64; 3], v: [i64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    if dot_i(orient[0], orient[1]) != 0
        || dot_i(orient[1], orient[2]) != 0
        || dot_i(orient[0], orient[2]) != 0
    {
        return Err(fail("Lattice orient vectors are not orthogonal"));
    }
    let (ox, oy, oz) = (orient[0], orient[1], orient[2]);
    let xy = [
        ox[1] * oy[2] - ox[2] * oy[1],
        ox[2] * oy[0] - ox[0] * oy[2],
        ox[0] * oy[1] - ox[1] * oy[0],
    ];
    if dot_i(xy, oz) <= 0 {
        return Err(fail("Lattice orient vectors are not right-handed"));
    }
    let collinear = |u: [f64; 3], v: [f64; 3]| {
        let c = cross(u, v);
        dot(c, c) == 0.0
    };
    if collinear(a[0], a[1]) || collinear(a[1], a[2]) || collinear(a[0], a[2]) {
        return Err(fail("Lattice primitive vectors are collinear"));
    }
    if dimension == 2
        && (origin[2] != 0.0
            || ox[2] != 0
            || oy[2] != 0
            || oz[0] != 0
            || oz[1] != 0
            || a[0][2] != 0.0
            || a[1][2] != 0.0
            || a[2][0] != 0.0
            || a[2][1] != 0.0)
    {
        return Err(fail(
            "Lattice settings are not compatible with 2d simulation",
        ));
    }
    if let Some(s) = user_spacing {
        if s.iter().any(|&v| v <= 0.0) {
            return Err(fail("Lattice spacings are invalid"));
        }
    }
    Ok(())
}
