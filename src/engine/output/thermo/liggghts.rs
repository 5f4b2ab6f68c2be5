//! The log and screen layout of LIGGGHTS-PUBLIC 3.8.0, used instead of LAMMPS 2021's when
//! the deck is a LIGGGHTS deck ([`crate::engine::physics::pair::liggghts::is_liggghts_deck`]).
//!
//! Learned from the LIGGGHTS sources (verlet.cpp, output.cpp, thermo.cpp, finish.cpp) and
//! checked on Debian's `liggghts` logs: the run starts with "Setting up run at DATE" and
//! "Memory usage per processor = M Mbytes" (no "Neighbor list info" block), the thermo
//! header puts each name right-aligned in 8 (integer) or 14 (float) columns with `c_`,
//! `f_` and `v_` stripped and the ID cut to 8 characters, and the run ends with "Loop time
//! of T on 1 procs for N steps with A atoms, finish time DATE" and `%g` statistics.
//! lmp-rs does not time the sections of a run, so LIGGGHTS's five "time (%)" lines are
//! left out (as the LAMMPS layout leaves out LAMMPS's timing table).

use std::time::SystemTime;

use super::{Layout, RunStats, Thermo, ThermoValue, VType};
use crate::diag::Diagnostic;
use crate::io::printf::{c_format, FmtArg};

/// C `ctime` without its newline, for UTC ("Tue Dec 15 07:53:08 2026").
pub fn ctime(t: SystemTime) -> String {
    let secs = t
        .duration_since(SystemTime::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let days = secs.div_euclid(86_400);
    let sod = secs.rem_euclid(86_400);
    // civil date from days since 1970-01-01 (proleptic Gregorian)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    const WDAY: [&str; 7] = ["Thu", "Fri", "Sat", "Sun", "Mon", "Tue", "Wed"];
    const MON: [&str; 12] = [
        "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
    ];
    format!(
        "{} {}{:>3} {:02}:{:02}:{:02} {}",
        WDAY[days.rem_euclid(7) as usize],
        MON[(month - 1) as usize],
        day,
        sod / 3600,
        (sod / 60) % 60,
        sod % 60,
        year
    )
}

/// LIGGGHTS-PUBLIC 3.8.0, as Debian ships it.
pub struct Liggghts380;

/// The default one-line float format of LIGGGHTS's thermo output.
pub const FLOAT_FORMAT: &str = "%14.8g";

/// `%g`.
pub fn g(x: f64) -> Result<String, Diagnostic> {
    c_format("%g", &[FmtArg::Float(x)]).map_err(Diagnostic::from)
}

impl Layout for Liggghts380 {
    /// `Thermo::header`: "%8s " for integer columns, "%14s " for float ones.
    fn header(&self, t: &Thermo) -> String {
        let mut s = String::new();
        for f in &t.fields {
            let name = match &f.value {
                // the ID after c_/f_/v_ (brackets included), at most 8 characters
                ThermoValue::Compute(..)
                | ThermoValue::Fix(..)
                | ThermoValue::FixArray(..)
                | ThermoValue::Variable(_) => {
                    f.header.get(2..).unwrap_or("").chars().take(8).collect()
                }
                ThermoValue::Keyword(_) => f.header.clone(),
            };
            // LIGGGHTS makes every c_/f_/v_ column a float
            let float = !matches!(f.value, ThermoValue::Keyword(_)) || f.vtype == VType::Float;
            if float {
                s.push_str(&format!("{name:>14} "));
            } else {
                s.push_str(&format!("{name:>8} "));
            }
        }
        s
    }

    fn default_format(&self, vtype: VType) -> &'static str {
        match vtype {
            VType::Float => FLOAT_FORMAT,
            VType::Int => "%8d",
            VType::BigInt => "%8ld",
        }
    }

    /// The lines that open a run's output (Verlet::setup, Output::setup).
    fn setup_lines(&self, now: SystemTime, mbytes: f64) -> Result<Vec<String>, Diagnostic> {
        Ok(vec![
            format!("Setting up run at {}", ctime(now)),
            String::new(),
            format!("Memory usage per processor = {} Mbytes", g(mbytes)?),
        ])
    }

    /// Finish::end's "Loop time" line and the blank lines after it.
    fn loop_lines(
        &self,
        loop_time: f64,
        nsteps: i64,
        natoms: usize,
        now: SystemTime,
    ) -> Result<Vec<String>, Diagnostic> {
        Ok(vec![
            format!(
                "Loop time of {} on 1 procs for {nsteps} steps with {natoms} atoms, finish time {}",
                g(loop_time)?,
                ctime(now)
            ),
            String::new(),
        ])
    }

    /// Finish::end's statistics: Nlocal/Nghost/Neighs with `%g`, the neighbour totals
    /// (LIGGGHTS prints the dangerous builds whether or not they were checked).
    fn summary_lines(&self, s: &RunStats) -> Result<Vec<String>, Diagnostic> {
        let (nlocal, neighs) = (s.nlocal, s.neighs);
        let mut out = vec![String::new()];
        let mut rows = vec![("Nlocal", nlocal)];
        if let Some(n) = s.nghost {
            rows.push(("Nghost", n));
        }
        rows.push(("Neighs", neighs));
        for (name, v) in rows {
            let v = g(v)?;
            out.push(format!("{name}:    {v} ave {v} max {v} min"));
            out.push("Histogram: 1 0 0 0 0 0 0 0 0 0".into());
        }
        out.push(String::new());
        if neighs < 2.0e9 {
            out.push(format!("Total # of neighbors = {}", neighs as i64));
        } else {
            out.push(format!("Total # of neighbors = {}", g(neighs)?));
        }
        if nlocal > 0.0 {
            out.push(format!("Ave neighs/atom = {}", g(neighs / nlocal)?));
        }
        out.push(format!("Neighbor list builds = {}", s.builds));
        out.push(format!("Dangerous builds = {}", s.dangerous));
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn ctime_matches_c() {
        // date -u -d @1797321188 → Tue Dec 15 07:53:08 UTC 2026
        let t = SystemTime::UNIX_EPOCH + Duration::from_secs(1_797_321_188);
        assert_eq!(ctime(t), "Tue Dec 15 07:53:08 2026");
        let t = SystemTime::UNIX_EPOCH + Duration::from_secs(951_782_400); // 2000-02-29
        assert_eq!(ctime(t), "Tue Feb 29 00:00:00 2000");
        let t = SystemTime::UNIX_EPOCH + Duration::from_secs(1_775_779_200); // 2026-04-10
        assert_eq!(ctime(t), "Fri Apr 10 00:00:00 2026");
        let t = SystemTime::UNIX_EPOCH + Duration::from_secs(1_775_001_600);
        assert_eq!(ctime(t), "Wed Apr  1 00:00:00 2026");
    }
}
