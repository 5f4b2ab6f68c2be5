//! Reading thermo tables out of a LAMMPS (or lmp-rs) log file.
//!
//! A run's table starts at the line after `Per MPI rank memory allocation ...` (the
//! column names) and ends at `Loop time of ...`. Rows that are not all numbers (warnings
//! printed mid-run) are skipped.

use std::fmt;

/// One thermo table: the output of one `run`.
#[derive(Clone, Debug, PartialEq)]
pub struct ThermoBlock {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    /// 1-based line of the header in the log.
    pub line: usize,
}

impl ThermoBlock {
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct LogError(pub String);

impl fmt::Display for LogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// Parse a LAMMPS number as printed by thermo (`%g`, `%.15g`, `inf`, `-nan`, ...).
pub fn parse_number(s: &str) -> Option<f64> {
    match s {
        "nan" | "-nan" | "NaN" => Some(f64::NAN),
        "inf" | "Inf" => Some(f64::INFINITY),
        "-inf" | "-Inf" => Some(f64::NEG_INFINITY),
        _ => s.parse().ok(),
    }
}

/// All thermo tables in the text of a log, in order.
pub fn thermo_blocks(text: &str) -> Vec<ThermoBlock> {
    let mut blocks = Vec::new();
    let mut lines = text.lines().enumerate().peekable();
    while let Some((_, line)) = lines.next() {
        // LIGGGHTS 3.8 prints "Memory usage per processor = ..." before its header
        if !(line.starts_with("Per MPI rank memory allocation")
            || line.starts_with("Memory usage per processor"))
        {
            continue;
        }
        let Some((hline, header)) = lines.next() else {
            break;
        };
        let columns: Vec<String> = header.split_whitespace().map(str::to_string).collect();
        let mut block = ThermoBlock {
            columns,
            rows: Vec::new(),
            line: hline + 1,
        };
        for (_, row) in lines.by_ref() {
            if row.starts_with("Loop time of") {
                break;
            }
            let vals: Option<Vec<f64>> = row.split_whitespace().map(parse_number).collect();
            match vals {
                Some(v) if v.len() == block.columns.len() => block.rows.push(v),
                _ => {}
            }
        }
        blocks.push(block);
    }
    blocks
}

#[cfg(test)]
mod tests {
    use super::*;

    const LOG: &str = "LAMMPS (29 Sep 2021 - Update 2)\n\
Per MPI rank memory allocation (min/avg/max) = 12.59 | 12.59 | 12.59 Mbytes\n\
Step Atoms KinEng c_csum \n\
       0        2 0.0013089969            0 \n\
WARNING: something\n\
     400        2 0.0012        2 \n\
Loop time of 0.000531445 on 1 procs for 400 steps with 2 atoms\n\
\n\
Per MPI rank memory allocation (min/avg/max) = 12.59 | 12.59 | 12.59 Mbytes\n\
Step KinEng \n\
     400 -nan \n\
Loop time of 0.0001 on 1 procs for 0 steps with 2 atoms\n";

    #[test]
    fn reads_every_block_and_skips_noise() {
        let b = thermo_blocks(LOG);
        assert_eq!(b.len(), 2);
        assert_eq!(b[0].columns, ["Step", "Atoms", "KinEng", "c_csum"]);
        assert_eq!(b[0].rows.len(), 2);
        assert_eq!(b[0].rows[1][3], 2.0);
        assert_eq!(b[0].line, 3);
        assert!(b[1].rows[0][1].is_nan());
    }
}
