//! LAMMPS data files for `atom_style sphere` (read_data / write_data): header counts and
//! box, `Atoms # sphere` (id type diameter density x y z [ix iy iz]) and `Velocities`
//! (id vx vy vz wx wy wz), numbers in the shortest round-trip form LAMMPS 2021 writes.

use crate::io::printf::fmt_shortest;

/// One atom of a data file.
#[derive(Clone, Debug, PartialEq)]
pub struct DataAtom {
    pub id: i64,
    pub type_: usize,
    pub diameter: f64,
    pub density: f64,
    pub x: [f64; 3],
    pub image: [i32; 3],
    pub v: [f64; 3],
    pub omega: [f64; 3],
}

/// The content of a data file.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct DataFile {
    pub timestep: i64,
    pub ntypes: usize,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    pub atoms: Vec<DataAtom>,
    /// A header line lmp-rs reads past but does not implement (a triclinic box's tilts),
    /// for the reader to refuse after `check` has what it needs to carry on.
    pub unsupported: Option<String>,
}

/// Mass of a sphere of diameter `d` and density `rho` as LAMMPS computes it on read
/// (a 3-d sphere even in 2-d; a zero diameter means the density is the mass).
pub fn sphere_mass(diameter: f64, density: f64) -> f64 {
    let r = 0.5 * diameter;
    if r > 0.0 {
        4.0 * std::f64::consts::PI / 3.0 * r * r * r * density
    } else {
        density
    }
}

/// Density written for a particle of `mass` and `radius` (write_data's inverse of
/// [`sphere_mass`]).
pub fn sphere_density(radius: f64, mass: f64) -> f64 {
    if radius > 0.0 {
        mass / (4.0 * std::f64::consts::PI / 3.0 * radius * radius * radius)
    } else {
        mass
    }
}

/// The file as LAMMPS 2021's write_data prints it (atoms in the order given).
pub fn write(d: &DataFile) -> String {
    let g = fmt_shortest;
    let mut s = format!(
        "LAMMPS data file via write_data, version 29 Sep 2021, timestep = {}\n\n{} atoms\n{} atom types\n\n",
        d.timestep,
        d.atoms.len(),
        d.ntypes
    );
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        s.push_str(&format!(
            "{} {} {name}lo {name}hi\n",
            g(d.lo[axis]),
            g(d.hi[axis])
        ));
    }
    s.push_str("\nAtoms # sphere\n\n");
    for a in &d.atoms {
        s.push_str(&format!(
            "{} {} {} {} {} {} {} {} {} {}\n",
            a.id,
            a.type_,
            g(a.diameter),
            g(a.density),
            g(a.x[0]),
            g(a.x[1]),
            g(a.x[2]),
            a.image[0],
            a.image[1],
            a.image[2]
        ));
    }
    s.push_str("\nVelocities\n\n");
    for a in &d.atoms {
        s.push_str(&format!(
            "{} {} {} {} {} {} {}\n",
            a.id,
            g(a.v[0]),
            g(a.v[1]),
            g(a.v[2]),
            g(a.omega[0]),
            g(a.omega[1]),
            g(a.omega[2])
        ));
    }
    s
}

/// Write `text` to `path` through a temporary file and a rename, so a reader never sees
/// a partial data file.
pub fn write_atomic(path: &str, text: &str) -> std::io::Result<()> {
    let tmp = format!("{path}.tmp{}", std::process::id());
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}

fn num(w: &str, line: usize) -> Result<f64, String> {
    w.parse()
        .map_err(|_| format!("line {line}: expected a number, found '{w}'"))
}

fn int<T: std::str::FromStr>(w: &str, line: usize) -> Result<T, String> {
    w.parse()
        .map_err(|_| format!("line {line}: expected an integer, found '{w}'"))
}

/// Parse a data file for atom_style sphere. Errors name the line.
pub fn parse(text: &str) -> Result<DataFile, super::ReadError> {
    parse_text(text).map_err(super::ReadError::DataFile)
}

fn parse_text(text: &str) -> Result<DataFile, String> {
    let mut d = DataFile::default();
    let mut natoms: Option<usize> = None;
    let lines: Vec<&str> = text.lines().collect();
    // The first line is a title, always skipped.
    let mut i = 1;
    let strip = |l: &str| l.split('#').next().unwrap_or("").trim().to_string();
    // Header: counts and box until the first section keyword.
    while i < lines.len() {
        let l = strip(lines[i]);
        let words: Vec<&str> = l.split_whitespace().collect();
        let n = i + 1;
        match words.as_slice() {
            [] => {}
            [c, "atoms"] => natoms = Some(int(c, n)?),
            [c, "atom", "types"] => d.ntypes = int(c, n)?,
            [lo, hi, "xlo", "xhi"] => (d.lo[0], d.hi[0]) = (num(lo, n)?, num(hi, n)?),
            [lo, hi, "ylo", "yhi"] => (d.lo[1], d.hi[1]) = (num(lo, n)?, num(hi, n)?),
            [lo, hi, "zlo", "zhi"] => (d.lo[2], d.hi[2]) = (num(lo, n)?, num(hi, n)?),
            [_, "bonds" | "angles" | "dihedrals" | "impropers"] => {}
            [_, _, _, "xy", "xz", "yz"] => {
                d.unsupported.get_or_insert(format!(
                    "line {n}: triclinic boxes are not supported by lmp-rs yet"
                ));
            }
            _ => break,
        }
        i += 1;
    }
    let natoms = natoms.ok_or("data file has no 'atoms' count in its header")?;
    let mut by_id = std::collections::HashMap::new();
    while i < lines.len() {
        let head = strip(lines[i]);
        let n = i + 1;
        i += 1;
        if head.is_empty() {
            continue;
        }
        let section = head.split_whitespace().next().unwrap_or("");
        // A section is a keyword line, a blank line, then one line per entry.
        let count = match section {
            "Atoms" | "Velocities" => natoms,
            other => {
                return Err(format!(
                    "line {n}: section '{other}' is not supported by lmp-rs yet"
                ))
            }
        };
        if section == "Atoms" {
            let style = lines[i - 1].split('#').nth(1).map(str::trim);
            if let Some(st) = style {
                if !st.is_empty() && st != "sphere" {
                    return Err(format!(
                        "line {n}: Atoms section is for atom style '{st}', not sphere"
                    ));
                }
            }
        }
        while i < lines.len() && strip(lines[i]).is_empty() {
            i += 1;
        }
        for _ in 0..count {
            let Some(raw) = lines.get(i) else {
                return Err(format!("data file ends inside the {section} section"));
            };
            let n = i + 1;
            i += 1;
            let l = strip(raw);
            let w: Vec<&str> = l.split_whitespace().collect();
            if section == "Atoms" {
                if w.len() != 7 && w.len() != 10 {
                    return Err(format!(
                        "line {n}: Atoms line needs 7 or 10 values, found {}",
                        w.len()
                    ));
                }
                let image = if w.len() == 10 {
                    [int(w[7], n)?, int(w[8], n)?, int(w[9], n)?]
                } else {
                    [0; 3]
                };
                let a = DataAtom {
                    id: int(w[0], n)?,
                    type_: int(w[1], n)?,
                    diameter: num(w[2], n)?,
                    density: num(w[3], n)?,
                    x: [num(w[4], n)?, num(w[5], n)?, num(w[6], n)?],
                    image,
                    v: [0.0; 3],
                    omega: [0.0; 3],
                };
                if a.type_ == 0 || a.type_ > d.ntypes {
                    return Err(format!("line {n}: invalid atom type {}", a.type_));
                }
                // read_data's own checks (atom_vec_sphere.cpp), and no Inf/NaN coordinates
                if !(a.diameter >= 0.0 && a.diameter.is_finite()) {
                    return Err(format!(
                        "line {n}: Invalid diameter {} in Atoms section",
                        w[2]
                    ));
                }
                if !(a.density > 0.0 && a.density.is_finite()) {
                    return Err(format!(
                        "line {n}: Invalid density {} in Atoms section",
                        w[3]
                    ));
                }
                if a.x.iter().any(|c| !c.is_finite()) {
                    return Err(format!("line {n}: atom coordinates must be finite numbers"));
                }
                if by_id.insert(a.id, d.atoms.len()).is_some() {
                    return Err(format!("line {n}: duplicate atom ID {}", a.id));
                }
                d.atoms.push(a);
            } else {
                if w.len() != 7 {
                    return Err(format!(
                        "line {n}: Velocities line needs 7 values, found {}",
                        w.len()
                    ));
                }
                let id: i64 = int(w[0], n)?;
                let k = *by_id
                    .get(&id)
                    .ok_or_else(|| format!("line {n}: velocity for unknown atom ID {id}"))?;
                let a = &mut d.atoms[k];
                a.v = [num(w[1], n)?, num(w[2], n)?, num(w[3], n)?];
                a.omega = [num(w[4], n)?, num(w[5], n)?, num(w[6], n)?];
            }
        }
    }
    if d.atoms.len() != natoms {
        return Err(format!(
            "data file declares {natoms} atoms but has {}",
            d.atoms.len()
        ));
    }
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Written by Debian's `lmp` (29 Sep 2021) with `write_data` for two discs, one set by
    /// `density`, one by `density/disc` (hence the fictitious sphere density).
    const LMP_DATA: &str = "LAMMPS data file via write_data, version 29 Sep 2021, timestep = 0

2 atoms
2 atom types

-0.05 0.05 xlo xhi
-0.05 0.05 ylo yhi
-0.001 0.001 zlo zhi

Atoms # sphere

1 1 0.01 2500 -0.0051 0 0 0 0 0
2 2 0.01 375000.00000000006 0.0051 0.0015 0 0 0 0

Velocities

1 1 0 0 0 0 30
2 0 0 0 0 0 0
";

    #[test]
    fn round_trips_lammps_output() {
        let d = parse(LMP_DATA).unwrap();
        assert_eq!(d.atoms.len(), 2);
        assert_eq!(d.atoms[1].density, 375000.00000000006);
        assert_eq!(d.atoms[0].omega, [0.0, 0.0, 30.0]);
        assert_eq!(write(&d), LMP_DATA);
    }

    #[test]
    fn disc_density_round_trips_through_sphere_mass() {
        let r: f64 = 0.005;
        let disc_mass = std::f64::consts::PI * r * r * 2500.0;
        let rho = sphere_density(r, disc_mass);
        assert_eq!(rho, 375000.00000000006);
    }

    #[test]
    fn bad_files_are_errors_not_panics() {
        assert!(parse("").is_err());
        assert!(parse("t\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 2 1 1 0 0 0\n").is_err());
        assert!(parse("t\n\n2 atoms\n1 atom types\n\nAtoms\n\n1 1 1 1 0 0 0\n").is_err());
        assert!(parse("t\n\n1 atoms\n1 atom types\n\nBonds\n\n1 1 1 1\n").is_err());
        assert!(parse("t\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 x 1 0 0 0\n").is_err());
        let atoms = |l: &str| {
            parse(&format!("t\n\n1 atoms\n1 atom types\n\nAtoms\n\n{l}\n"))
                .map_err(|e| e.to_string())
        };
        assert!(atoms("1 1 -1 1 0 0 0")
            .unwrap_err()
            .contains("Invalid diameter -1"));
        assert!(atoms("1 1 1 0 0 0 0")
            .unwrap_err()
            .contains("Invalid density 0"));
        assert!(atoms("1 1 1 1 1e999 0 0").is_err());
        assert!(atoms("1 1 0 1 0 0 0").is_ok());
    }
}
