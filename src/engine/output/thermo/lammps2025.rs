//! The log and screen layout of LAMMPS 22 Jul 2025 (golden/lammps-2025/README.md §7),
//! measured on the PyPI binary's logs:
//!
//! * thermo header: each name centred in 14 columns (float) or 11 (integer), the names
//!   joined by one space, no trailing blank;
//! * thermo rows: the values joined by one space, each in its column format, the default
//!   formats being `%10ld ` (integers: the blank is part of the format, so an integer
//!   column ends in one) and `% -14.8g` (floats: sign column, left-aligned in 14); a user
//!   format (`thermo_modify format`) is used as given, so the row then ends without one;
//! * {fmt} 10's `{:.N}` prints the shortest digits (`0.5`, where 2021 wrote `0.50000000`),
//!   which changes the run summary's numbers;
//! * "Generated 0 of N mixed pair_coeff terms ..." at each pair init, and the
//!   neighbour-list block's `update: every = ...` and `.../atomonly/newton` names.
//!
//! As for 2021 ([`super::lammps`]), the CPU-use line and the timing table are left out.

use std::time::SystemTime;

use super::{Layout, RunStats, Thermo, VType};
use crate::diag::Diagnostic;
use crate::io::printf::{c_format, FmtArg};

/// LAMMPS 22 Jul 2025 - Update 4 (PyPI `lammps==2025.7.22.4.0`).
pub struct Lammps2025;

fn cf(spec: &str, x: f64) -> Result<String, Diagnostic> {
    c_format(spec, &[FmtArg::Float(x)]).map_err(Diagnostic::from)
}

/// `{:^W}`: centred in W columns, the odd blank on the right (as {fmt} pads).
fn centre(s: &str, width: usize) -> String {
    let n = s.chars().count();
    if n >= width {
        return s.to_string();
    }
    let left = (width - n) / 2;
    format!("{}{s}{}", " ".repeat(left), " ".repeat(width - n - left))
}

impl Layout for Lammps2025 {
    fn header(&self, t: &Thermo) -> String {
        let cells: Vec<String> = t
            .fields
            .iter()
            .map(|f| match f.vtype {
                VType::Float => centre(&f.header, 14),
                VType::Int | VType::BigInt => centre(&f.header, 11),
            })
            .collect();
        cells.join(" ")
    }

    fn default_format(&self, vtype: VType) -> &'static str {
        match vtype {
            VType::Float => "% -14.8g",
            VType::Int => "%10d ",
            VType::BigInt => "%10ld ",
        }
    }

    fn row(&self, cells: &[String]) -> String {
        cells.join(" ")
    }

    fn neighbor_update_line(&self, every: i64, delay: i64, check: bool) -> String {
        let check = if check { "yes" } else { "no" };
        format!("  update: every = {every} steps, delay = {delay} steps, check = {check}")
    }

    /// 2025 names the size builds for atomic systems `.../atomonly/newton(off)`.
    fn pair_build(&self, build: &str) -> String {
        match build.rsplit_once('/') {
            Some((head, tail)) if head.starts_with("half/size/") => {
                format!("{head}/atomonly/{tail}")
            }
            _ => build.to_string(),
        }
    }

    /// lmp-rs's granular pair styles refuse unset type pairs, so none is mixed.
    fn init_lines(&self, ntypes: usize) -> Vec<String> {
        let pairs = ntypes * ntypes.saturating_sub(1) / 2;
        vec![format!(
            "Generated 0 of {pairs} mixed pair_coeff terms from geometric mixing rule"
        )]
    }

    /// 2025 adds the atom-steps per second, in k or M (measured: 65.666 katom-step/s
    /// for 2 atoms, 19.168 Matom-step/s for 100).
    fn performance_line(
        &self,
        tau_day: f64,
        steps_per_s: f64,
        natoms: usize,
    ) -> Result<String, Diagnostic> {
        let rate = steps_per_s * natoms as f64;
        let (scaled, unit) = if rate > 1e6 {
            (rate / 1e6, "Matom-step/s")
        } else if rate > 1e3 {
            (rate / 1e3, "katom-step/s")
        } else {
            (rate, "atom-step/s")
        };
        Ok(format!(
            "Performance: {} tau/day, {} timesteps/s, {} {unit}",
            cf("%.3f", tau_day)?,
            cf("%.3f", steps_per_s)?,
            cf("%.3f", scaled)?
        ))
    }

    fn setup_lines(&self, _now: SystemTime, mbytes: f64) -> Result<Vec<String>, Diagnostic> {
        let m = cf("%.4g", mbytes)?;
        Ok(vec![format!(
            "Per MPI rank memory allocation (min/avg/max) = {m} | {m} | {m} Mbytes"
        )])
    }

    fn loop_lines(
        &self,
        loop_time: f64,
        nsteps: i64,
        natoms: usize,
        _now: SystemTime,
    ) -> Result<Vec<String>, Diagnostic> {
        super::lammps::loop_time_lines(loop_time, nsteps, natoms)
    }

    /// `Nlocal:    {:11.6} ave ...` with the shortest digits (`2`, not `2.00000`).
    fn summary_lines(&self, s: &RunStats) -> Result<Vec<String>, Diagnostic> {
        let g6 = |x: f64| cf("%11.6g", x);
        let mut out = vec![String::new()];
        let mut rows = vec![("Nlocal", s.nlocal)];
        if let Some(n) = s.nghost {
            rows.push(("Nghost", n));
        }
        rows.push(("Neighs", s.neighs));
        if let Some(n) = s.full_neighs {
            rows.push(("FullNghs", n));
        }
        for (name, v) in rows {
            let v = g6(v)?;
            let label = format!("{name}:");
            out.push(format!("{label:<11}{v} ave {v} max {v} min"));
            out.push("Histogram: 1 0 0 0 0 0 0 0 0 0".to_string());
        }
        super::lammps::neighbor_totals(&mut out, s, |x| cf("%.8g", x))?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_centre_as_fmt_does() {
        // measured: "   Step        Atoms        KinEng         c_rke     "
        assert_eq!(centre("Step", 11), "   Step    ");
        assert_eq!(centre("c_rke", 14), "    c_rke     ");
        assert_eq!(
            centre("a_very_long_column_name", 14),
            "a_very_long_column_name"
        );
    }

    #[test]
    fn size_builds_are_atomonly() {
        let l = Lammps2025;
        assert_eq!(
            l.pair_build("half/size/bin/newtoff"),
            "half/size/bin/atomonly/newtoff"
        );
        assert_eq!(l.pair_build("full/bin/atomonly"), "full/bin/atomonly");
    }
}
