//! Reading LAMMPS text dumps (`dump atom` / `dump custom`, and `dump local`, whose
//! header says `NUMBER OF ENTRIES` / `ENTRIES` (or its `dump_modify label`) instead of
//! `ATOMS`).

/// One snapshot.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub timestep: i64,
    pub bounds: Vec<[f64; 2]>,
    /// Per axis, whether the box is periodic (`pp` in the BOX BOUNDS line).
    pub periodic: Vec<bool>,
    pub columns: Vec<String>,
    /// One row per atom (dump local: per entry), in file order.
    pub rows: Vec<Vec<f64>>,
}

impl Frame {
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
}

fn next<'a>(
    lines: &mut std::iter::Enumerate<std::str::Lines<'a>>,
    what: &str,
) -> Result<(usize, &'a str), String> {
    lines
        .next()
        .map(|(n, l)| (n + 1, l))
        .ok_or_else(|| format!("dump ends early: expected {what}"))
}

/// Parse every frame of a dump file's text.
pub fn frames(text: &str) -> Result<Vec<Frame>, super::ReadError> {
    parse_frames(text).map_err(super::ReadError::Dump)
}

fn parse_frames(text: &str) -> Result<Vec<Frame>, String> {
    let mut out = Vec::new();
    let mut lines = text.lines().enumerate();
    while let Some((n, line)) = lines.next() {
        if line.trim().is_empty() {
            continue;
        }
        if line.trim() != "ITEM: TIMESTEP" {
            return Err(format!(
                "line {}: expected ITEM: TIMESTEP, found {line:?}",
                n + 1
            ));
        }
        let (n, l) = next(&mut lines, "timestep")?;
        let timestep = l
            .trim()
            .parse()
            .map_err(|_| format!("line {n}: bad timestep {l:?}"))?;
        let (n, l) = next(&mut lines, "ITEM: NUMBER OF ATOMS")?;
        let Some(label) = l
            .trim()
            .strip_prefix("ITEM: NUMBER OF ")
            .filter(|s| !s.is_empty())
        else {
            return Err(format!("line {n}: expected ITEM: NUMBER OF ATOMS"));
        };
        let (n, l) = next(&mut lines, "atom count")?;
        let natoms: usize = l
            .trim()
            .parse()
            .map_err(|_| format!("line {n}: bad atom count {l:?}"))?;
        let (n, l) = next(&mut lines, "ITEM: BOX BOUNDS")?;
        let Some(flags) = l.strip_prefix("ITEM: BOX BOUNDS") else {
            return Err(format!("line {n}: expected ITEM: BOX BOUNDS"));
        };
        // triclinic dumps put `xy xz yz` before the per-axis flags
        let periodic: Vec<bool> = flags
            .split_whitespace()
            .filter(|f| f.len() == 2 && f.chars().all(|c| "pfsm".contains(c)))
            .map(|f| f == "pp")
            .collect();
        let mut bounds = Vec::new();
        for _ in 0..3 {
            let (n, l) = next(&mut lines, "box bounds")?;
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|w| w.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| format!("line {n}: bad box bounds {l:?}"))?;
            if v.len() < 2 {
                return Err(format!("line {n}: bad box bounds {l:?}"));
            }
            bounds.push([v[0], v[1]]);
        }
        let (n, l) = next(&mut lines, "ITEM: ATOMS")?;
        let Some(cols) = l
            .strip_prefix("ITEM: ")
            .and_then(|r| r.strip_prefix(label))
            .filter(|r| r.is_empty() || r.starts_with(' '))
        else {
            return Err(format!("line {n}: expected ITEM: {label}"));
        };
        let columns: Vec<String> = cols.split_whitespace().map(str::to_string).collect();
        let mut rows = Vec::with_capacity(natoms);
        for _ in 0..natoms {
            let (n, l) = next(&mut lines, "atom line")?;
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|w| super::read_log::parse_number(w).ok_or(()))
                .collect::<Result<_, _>>()
                .map_err(|_| format!("line {n}: bad atom line {l:?}"))?;
            if v.len() != columns.len() {
                return Err(format!(
                    "line {n}: {} values for {} columns",
                    v.len(),
                    columns.len()
                ));
            }
            rows.push(v);
        }
        out.push(Frame {
            timestep,
            bounds,
            periodic,
            columns,
            rows,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_lammps_custom_dump() {
        let t = "ITEM: TIMESTEP\n400\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n\
-5.0000000000000003e-02 5.0000000000000003e-02\n-5e-2 5e-2\n-1e-3 1e-3\n\
ITEM: ATOMS id type x\n2 1 0.5\n1 1 -0.5\n";
        let f = frames(t).unwrap();
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].timestep, 400);
        assert_eq!(f[0].rows[0], vec![2.0, 1.0, 0.5]);
        assert!(frames("ITEM: TIMESTEP\n1\n").is_err());
    }

    #[test]
    fn reads_lammps_local_dump() {
        // dump_local.cpp: trailing spaces after the column names and every value
        let t = "ITEM: TIMESTEP\n22\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS pp pp pp\n\
-5e-03 5e-03\n-5e-03 5e-03\n-5e-04 5e-04\nITEM: ENTRIES c_pl[1] c_pl[2] \n\
0.00099868302514587561 6.9572335319712458e-05 \n1 -2 \n\
ITEM: TIMESTEP\n24\nITEM: NUMBER OF ENTRIES\n0\nITEM: BOX BOUNDS pp pp pp\n\
0 1\n0 1\n0 1\nITEM: ENTRIES c_pl[1] c_pl[2] \n";
        let f = frames(t).unwrap();
        assert_eq!(f.len(), 2);
        assert_eq!(f[0].columns, vec!["c_pl[1]", "c_pl[2]"]);
        assert_eq!(f[0].rows[1], vec![1.0, -2.0]);
        assert_eq!(f[1].timestep, 24);
        assert!(f[1].rows.is_empty());
        // the label of the count line must match the label of the column line
        let bad = t.replacen("ITEM: ENTRIES c_pl", "ITEM: ATOMS c_pl", 1);
        assert!(frames(&bad).is_err());
    }
}
