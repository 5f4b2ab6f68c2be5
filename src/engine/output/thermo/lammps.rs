//! The log and screen layout of LAMMPS 2021 (Debian's `/usr/bin/lmp`): thermo header
//! names followed by one space, `%12.8g` floats, the "Per MPI rank memory" line, "Loop
//! time of T on 1 procs" and Finish::end's statistics with {fmt}'s `{:.N}` numbers.
//! lmp-rs does not time the sections of a run, so the CPU-use line and the timing table
//! are left out.

use std::time::SystemTime;

use super::{Layout, RunStats, Thermo, VType};
use crate::diag::Diagnostic;
use crate::io::printf::{c_format, FmtArg};

/// LAMMPS 29 Oct 2020 / 2021 stable, as Debian ships it.
pub struct Lammps2021;

/// `printf`-style formatting of one float, as a [`Diagnostic`] on a bad spec.
fn cf(spec: &str, x: f64) -> Result<String, Diagnostic> {
    c_format(spec, &[FmtArg::Float(x)]).map_err(Diagnostic::from)
}

/// `{:.N}` of the {fmt} library LAMMPS logs with: like `%#.Ng`, but a number whose
/// digits fill the precision keeps one zero after the point (`216000.0`).
fn fmt_general(x: f64, prec: usize) -> Result<String, Diagnostic> {
    let mut s = cf(&format!("%#.{prec}g"), x)?;
    if s.ends_with('.') {
        s.push('0');
    }
    Ok(s)
}

/// `{:W.N}`: [`fmt_general`] right-aligned in W columns. For 0 the bundled {fmt}
/// pads one column more than the width (measured: `Neighs:         0.00000`).
fn fmt_general_width(x: f64, width: usize, prec: usize) -> Result<String, Diagnostic> {
    let s = fmt_general(x, prec)?;
    let width = if x == 0.0 { width + 1 } else { width };
    Ok(format!("{s:>width$}"))
}

impl Layout for Lammps2021 {
    /// Each name followed by a space.
    fn header(&self, t: &Thermo) -> String {
        let mut s = String::new();
        for f in &t.fields {
            s.push_str(&f.header);
            s.push(' ');
        }
        s
    }

    fn default_format(&self, vtype: VType) -> &'static str {
        match vtype {
            VType::Float => "%12.8g",
            VType::Int => "%8d",
            VType::BigInt => "%8ld",
        }
    }

    fn setup_lines(&self, _now: SystemTime, mbytes: f64) -> Result<Vec<String>, Diagnostic> {
        let m = cf("%#.4g", mbytes)?;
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
        loop_time_lines(loop_time, nsteps, natoms)
    }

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
            // one process: ave = max = min, and the histogram has one entry
            // the names end in one 11-column field ("FullNghs:  ")
            let label = format!("{name}:");
            out.push(format!(
                "{label:<11}{} ave {} max {} min",
                fmt_general_width(v, 11, 6)?,
                g6(v)?,
                g6(v)?
            ));
            out.push("Histogram: 1 0 0 0 0 0 0 0 0 0".to_string());
        }
        neighbor_totals(&mut out, s, |x| fmt_general(x, 8))?;
        Ok(out)
    }
}

/// The neighbour totals that close LAMMPS's run summary (both releases); `ave` formats
/// the neighbours per atom.
pub(super) fn neighbor_totals(
    out: &mut Vec<String>,
    s: &RunStats,
    ave: impl Fn(f64) -> Result<String, Diagnostic>,
) -> Result<(), Diagnostic> {
    out.push(String::new());
    let total = s.neighs.max(s.full_neighs.unwrap_or(0.0));
    out.push(format!("Total # of neighbors = {}", cf("%.8g", total)?));
    if s.nlocal > 0.0 {
        out.push(format!("Ave neighs/atom = {}", ave(total / s.nlocal)?));
    }
    out.push(format!("Neighbor list builds = {}", s.builds));
    if s.check {
        out.push(format!("Dangerous builds = {}", s.dangerous));
    } else {
        out.push("Dangerous builds not checked".to_string());
    }
    Ok(())
}

/// `Loop time of ...` and the blank line after it (both releases).
pub(super) fn loop_time_lines(
    loop_time: f64,
    nsteps: i64,
    natoms: usize,
) -> Result<Vec<String>, Diagnostic> {
    let lt = cf("%.6g", loop_time)?;
    Ok(vec![
        format!("Loop time of {lt} on 1 procs for {nsteps} steps with {natoms} atoms"),
        String::new(),
    ])
}
