//! `write_restart FILE`, `read_restart FILE` and `restart N FILE [FILE2]`: the whole
//! state of a simulation in a versioned JSON file, from which a run continues bit for
//! bit (the physics part, and why that works, is in physics/restart.rs).
//!
//! Format (version [`VERSION`]): one JSON object, `"format": "lmp-rs restart"`,
//! `"version": 1`, then units, dimension, boundary, box, step, timestep, elapsed time,
//! groups, settings (newton, comm_modify, atom_modify, lattice spacing), every per-atom
//! array of atom_style sphere in local order (tag, type, mask, x, v, f, omega, torque,
//! radius, rmass, image) and the physics state: fix states by fix ID, the neighbour list
//! state and the pair contact history (per slot and by atom tags), and the references of
//! every compute msd. Numbers are written in
//! shortest round-trip form and read back exactly (serde_json `float_roundtrip`). A file
//! of another format or a newer version is refused with a message.
//!
//! Like LAMMPS, a restart does not hold fixes, computes, variables, dumps, thermo
//! settings, regions, the pair style or neighbour settings: the deck that reads it
//! re-issues them (a fix with the same ID and style gets its saved state back).

use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the restart commands.
pub(crate) const REGISTRY: &[Entry] = &[
    e("write_restart", Command, Partial, "noinit; `*` = step; lmp-rs's own versioned JSON format (not LAMMPS binary); fileper/nfile refused"),
    e("read_restart", Command, Partial, "lmp-rs restart files; the next run continues bit for bit (fixes with the same ID and style get their state back)"),
    e("restart", Command, Partial, "0, N file (`*` = step), N file1 file2 (toggled); fileper/nfile refused"),
];

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::diag::Diagnostic;
use crate::engine::compute::msd::MsdState;
use crate::engine::physics::restart::PhysicsState;
use crate::engine::setup::args::{err_at, illegal, parse_i64};
use crate::engine::state::system::{Atoms, Domain, Face, Units};
use crate::engine::Engine;
use crate::io::printf::{c_format, FmtArg};
use crate::script::command::{Command, Env, Word};

pub const FORMAT: &str = "lmp-rs restart";
pub const VERSION: u32 = 1;

/// The file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RestartFile {
    pub format: String,
    pub version: u32,
    /// lmp-rs version that wrote it.
    pub writer: String,
    pub units: String,
    pub dimension: usize,
    /// Boundary letters per axis, lo and hi ("pp", "ff").
    pub boundary: [String; 3],
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    pub ntypes: usize,
    pub ntimestep: i64,
    pub dt: f64,
    /// The timestep is the unit style's default (no `timestep` command).
    pub dt_default: bool,
    /// Elapsed time up to `atimestep` (LAMMPS update->atime).
    pub atime: f64,
    pub atimestep: i64,
    pub groups: Vec<String>,
    pub newton_pair: bool,
    pub newton_bond: bool,
    pub comm_vel: bool,
    pub comm_cutoff: f64,
    pub atom_map: bool,
    pub sort_every: i64,
    pub sort_binsize: f64,
    pub lattice_spacing: [f64; 3],
    /// Atom count thermo's lost-atom check compares with.
    pub natoms_ref: usize,
    pub atoms: Atoms,
    pub physics: PhysicsState,
    /// compute msd references (absent in files of older builds).
    #[serde(default)]
    pub msd: Vec<MsdState>,
}

#[derive(Deserialize)]
struct Header {
    format: Option<String>,
    version: Option<u32>,
}

/// `restart N file [file2]` settings.
#[derive(Clone, Debug, Default)]
pub struct Schedule {
    pub every: i64,
    pub files: Vec<String>,
    /// Next of the two files to write.
    pub toggle: usize,
}

/// LAMMPS replaces a `*` in a restart file name by the step.
pub fn file_name(pattern: &str, step: i64) -> String {
    pattern.replacen('*', &step.to_string(), 1)
}

fn face_letters(b: [Face; 2]) -> String {
    [b[0].letter(), b[1].letter()].iter().collect()
}

fn parse_face(c: char) -> Option<Face> {
    match c {
        'p' => Some(Face::Periodic),
        'f' => Some(Face::Fixed),
        _ => None,
    }
}

impl RestartFile {
    /// Parse and check a restart file's text. Errors say what is wrong.
    pub fn parse(text: &str) -> Result<RestartFile, Diagnostic> {
        let h: Header = serde_json::from_str(text).map_err(|e| {
            Diagnostic::error(format!("not an lmp-rs restart file (not JSON: {e})"))
        })?;
        if h.format.as_deref() != Some(FORMAT) {
            return Err(Diagnostic::error(format!(
                "not an lmp-rs restart file (its \"format\" is not \"{FORMAT}\")"
            )));
        }
        match h.version {
            Some(VERSION) => {}
            Some(v) if v > VERSION => {
                return Err(Diagnostic::error(format!(
                    "restart format version {v} is newer than this lmp-rs reads (version {VERSION})"
                )))
            }
            Some(v) => {
                return Err(Diagnostic::error(format!(
                    "unknown restart format version {v}"
                )))
            }
            None => return Err(Diagnostic::error("restart file has no \"version\"")),
        }
        let r: RestartFile =
            serde_json::from_str(text).map_err(|e| Diagnostic::error(format!("{e}")))?;
        r.check()?;
        Ok(r)
    }

    fn check(&self) -> Result<(), Diagnostic> {
        let a = &self.atoms;
        let n = a.tag.len();
        let lens = [
            a.type_.len(),
            a.mask.len(),
            a.x.len(),
            a.v.len(),
            a.f.len(),
            a.omega.len(),
            a.torque.len(),
            a.radius.len(),
            a.rmass.len(),
            a.image.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err(Diagnostic::error("per-atom arrays of different lengths"));
        }
        if !matches!(self.units.as_str(), "si" | "lj") {
            return Err(Diagnostic::error(format!(
                "unknown unit style '{}'",
                self.units
            )));
        }
        if self.dimension != 2 && self.dimension != 3 {
            return Err(Diagnostic::error(format!(
                "invalid dimension {}",
                self.dimension
            )));
        }
        if self.ntypes == 0 {
            return Err(Diagnostic::error("no atom types"));
        }
        if self.groups.is_empty() || self.groups.len() > 32 || self.groups[0] != "all" {
            return Err(Diagnostic::error("invalid group list"));
        }
        for k in 0..3 {
            if !self.lo[k].is_finite() || !self.hi[k].is_finite() || self.lo[k] >= self.hi[k] {
                return Err(Diagnostic::error("invalid box bounds"));
            }
            let b: Vec<char> = self.boundary[k].chars().collect();
            if b.len() != 2 || parse_face(b[0]).is_none() || parse_face(b[1]).is_none() {
                return Err(Diagnostic::error(format!(
                    "invalid boundary '{}'",
                    self.boundary[k]
                )));
            }
        }
        let mut seen = std::collections::HashSet::new();
        for i in 0..n {
            if a.tag[i] <= 0 || !seen.insert(a.tag[i]) {
                return Err(Diagnostic::error(format!(
                    "invalid or duplicate atom ID {}",
                    a.tag[i]
                )));
            }
            if a.type_[i] == 0 || a.type_[i] > self.ntypes {
                return Err(Diagnostic::error(format!(
                    "atom {} has invalid type {}",
                    a.tag[i], a.type_[i]
                )));
            }
            let ok = a.radius[i].is_finite() && a.radius[i] >= 0.0 && a.rmass[i].is_finite();
            if !ok || a.rmass[i] <= 0.0 {
                return Err(Diagnostic::error(format!(
                    "atom {} has invalid radius or mass",
                    a.tag[i]
                )));
            }
        }
        if let Some(ns) = &self.physics.neigh {
            if ns.xhold.len() != n || ns.hist.len() != ns.nslots * ns.dnum {
                return Err(Diagnostic::error(
                    "neighbour state does not match the atoms",
                ));
            }
            if ns.partners.iter().any(|(_, _, v)| v.len() != ns.dnum) {
                return Err(Diagnostic::error("contact history of the wrong size"));
            }
        }
        if self.physics.vatom.as_ref().is_some_and(|v| v.len() != n) {
            return Err(Diagnostic::error(
                "per-atom virial does not match the atoms",
            ));
        }
        Ok(())
    }

    pub fn to_json(&self) -> Result<String, Diagnostic> {
        serde_json::to_string(self).map_err(|e| Diagnostic::error(e.to_string()))
    }
}

impl Engine {
    /// The restart of the current state.
    pub(crate) fn restart_snapshot(&self) -> Result<RestartFile, Diagnostic> {
        let d = self.world.domain.as_ref().ok_or_else(|| {
            Diagnostic::error("Write_restart command before simulation box is defined")
        })?;
        let w = &self.world;
        let a = &w.atoms;
        // JSON has no NaN or Inf: a blown-up state cannot be saved (nor resumed)
        let finite3 = |v: &[[f64; 3]]| v.iter().flatten().all(|x| x.is_finite());
        if !(finite3(&a.x)
            && finite3(&a.v)
            && finite3(&a.f)
            && finite3(&a.omega)
            && finite3(&a.torque))
        {
            return Err(Diagnostic::error(
                "Cannot write a restart file: atom state is not finite (NaN or Inf)",
            ));
        }
        let step = w.ntimestep;
        let physics = self.physics.restart_state(
            self.virial_global_step == Some(step),
            self.virial_atom_step == Some(step),
        );
        Ok(RestartFile {
            format: FORMAT.into(),
            version: VERSION,
            writer: env!("CARGO_PKG_VERSION").into(),
            units: w.units.name.into(),
            dimension: w.dimension,
            boundary: [0, 1, 2].map(|k| face_letters(d.boundary[k])),
            lo: d.lo,
            hi: d.hi,
            ntypes: w.ntypes,
            ntimestep: step,
            dt: w.dt,
            dt_default: self.dt_default,
            atime: self.atime,
            atimestep: self.atimestep,
            groups: w.groups.clone(),
            newton_pair: w.newton_pair,
            newton_bond: self.newton_bond,
            comm_vel: w.comm_vel,
            comm_cutoff: w.comm_cutoff,
            atom_map: w.atom_map,
            sort_every: w.sort_every,
            sort_binsize: w.sort_binsize,
            lattice_spacing: w.lattice_spacing,
            natoms_ref: self.natoms_ref,
            atoms: a.clone(),
            physics,
            msd: self.msd_restart_states(),
        })
    }

    /// Write the restart of the current state to `path` (temporary file + rename).
    pub(crate) fn write_restart_file(&self, path: &str) -> Result<(), Diagnostic> {
        let text = self.restart_snapshot()?.to_json()?;
        crate::io::data_file::write_atomic(path, &text)
            .map_err(|e| Diagnostic::error(format!("Cannot open restart file {path}: {e}")))
    }

    /// `write_restart FILE [noinit]`.
    pub(crate) fn cmd_write_restart(
        &mut self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        let file = cmd.arg(0, "restart file name")?;
        let mut init = true;
        for w in &cmd.args[1..] {
            match w.text.as_str() {
                "noinit" => init = false,
                "fileper" | "nfile" => {
                    return Err(err_at(
                        w,
                        format!("write_restart {} is not supported by lmp-rs yet", w.text),
                    ))
                }
                _ => return Err(illegal(cmd, w, &format!("unknown keyword '{}'", w.text))),
            }
        }
        self.world.domain_or_err(cmd, "Write_restart")?;
        if init {
            // lmp->init(), as LAMMPS's write_restart does
            env.out.message("System init for write_restart ...");
            self.physics
                .reinit(&self.world)
                .map_err(|d| d.with_span(cmd.name.span))?;
            self.print_init_lines(env);
        }
        if self.dry_run {
            return Ok(());
        }
        let path = file_name(&file.text, self.world.ntimestep);
        self.write_restart_file(&path)
            .map_err(|d| d.with_span(file.span))
    }

    /// `read_restart FILE`.
    pub(crate) fn cmd_read_restart(
        &mut self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        let t0 = Instant::now();
        let file = cmd.arg(0, "restart file name")?;
        if let Some(extra) = cmd.args.get(1) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        if self.world.domain.is_some() {
            return Err(err_at(
                &cmd.name,
                "Cannot read_restart after simulation box is defined",
            ));
        }
        let text = std::fs::read(&file.text)
            .map_err(|e| err_at(file, format!("Cannot open restart file {}: {e}", file.text)))?;
        let text = String::from_utf8(text).map_err(|_| {
            err_at(
                file,
                format!("Invalid restart file {}: not UTF-8 text", file.text),
            )
        })?;
        let r = RestartFile::parse(&text)
            .map_err(|e| err_at(file, format!("Invalid restart file {}: {e}", file.text)))?;
        self.load_restart(r, file, env)?;
        let secs =
            c_format("%.3f", &[FmtArg::Float(t0.elapsed().as_secs_f64())]).unwrap_or_default();
        env.out
            .message(&format!("  read_restart CPU = {secs} seconds"));
        Ok(())
    }

    fn load_restart(&mut self, r: RestartFile, at: &Word, env: &mut Env) -> Result<(), Diagnostic> {
        let boundary = [0, 1, 2].map(|k| {
            let b: Vec<char> = r.boundary[k].chars().collect();
            [
                parse_face(b[0]).unwrap_or(Face::Periodic),
                parse_face(b[1]).unwrap_or(Face::Periodic),
            ]
        });
        if r.dimension == 2 && boundary[2][0] != Face::Periodic {
            return Err(err_at(
                at,
                "Cannot run 2d simulation with nonperiodic Z dimension",
            ));
        }
        env.out.message("Reading restart file ...");
        env.out.message(&format!(
            "  restart file = {FORMAT} version {}, lmp-rs {}",
            r.version, r.writer
        ));
        let w = &mut self.world;
        w.units = if r.units == "si" {
            Units::si()
        } else {
            Units::lj()
        };
        w.dimension = r.dimension;
        self.boundary = boundary;
        w.domain = Some(Domain {
            dimension: r.dimension,
            lo: r.lo,
            hi: r.hi,
            boundary,
        });
        w.ntypes = r.ntypes;
        w.ntimestep = r.ntimestep;
        w.dt = r.dt;
        self.dt_default = r.dt_default;
        self.atime = r.atime;
        self.atimestep = r.atimestep;
        w.groups = r.groups;
        w.newton_pair = r.newton_pair;
        self.newton_bond = r.newton_bond;
        w.newton_any = r.newton_pair || r.newton_bond;
        w.comm_vel = r.comm_vel;
        w.comm_cutoff = r.comm_cutoff;
        w.atom_map = r.atom_map;
        w.sort_every = r.sort_every;
        w.sort_binsize = r.sort_binsize;
        w.lattice_spacing = r.lattice_spacing;
        self.atom_style = Some("sphere".into());
        w.atoms = r.atoms;
        self.natoms_ref = r.natoms_ref;
        self.restart_msd = r.msd;
        self.physics.set_restart(r.physics, &self.world.atoms);
        if let Some(m) = self.box_message("  ") {
            env.out.message(&m);
        }
        env.out.message("  1 by 1 by 1 MPI processor grid");
        env.out
            .message(&format!("  {} atoms", self.world.atoms.len()));
        Ok(())
    }

    /// `restart 0` | `restart N file [file2]`.
    pub(crate) fn cmd_restart(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let n_w = cmd.arg(0, "restart frequency")?;
        let every = parse_i64(n_w)?;
        if every < 0 {
            return Err(illegal(cmd, n_w, "N must be >= 0"));
        }
        if every == 0 {
            if let Some(extra) = cmd.args.get(1) {
                return Err(illegal(cmd, extra, "restart 0 takes no file names"));
            }
            self.restart_schedule = None;
            return Ok(());
        }
        let mut files = Vec::new();
        for w in &cmd.args[1..] {
            match w.text.as_str() {
                "fileper" | "nfile" => {
                    return Err(err_at(
                        w,
                        format!("restart {} is not supported by lmp-rs yet", w.text),
                    ))
                }
                _ if files.len() < 2 => files.push(w.text.clone()),
                _ => return Err(illegal(cmd, w, "at most two file names")),
            }
        }
        if files.is_empty() {
            return Err(illegal(cmd, n_w, "missing restart file name"));
        }
        self.restart_schedule = Some(Schedule {
            every,
            files,
            toggle: 0,
        });
        Ok(())
    }

    /// Run loop hook: write the scheduled restart of step `step`, if due.
    pub(crate) fn restart_due(&mut self, step: i64) -> Result<(), Diagnostic> {
        let Some(s) = &self.restart_schedule else {
            return Ok(());
        };
        if self.dry_run || step % s.every != 0 {
            return Ok(());
        }
        let pattern = if s.files.len() == 2 {
            &s.files[s.toggle]
        } else {
            &s.files[0]
        };
        let path = file_name(pattern, step);
        self.write_restart_file(&path)?;
        if let Some(s) = &mut self.restart_schedule {
            s.toggle = 1 - s.toggle.min(1);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn star_becomes_the_step() {
        assert_eq!(file_name("r.*.restart", 200), "r.200.restart");
        assert_eq!(file_name("r.restart", 200), "r.restart");
    }

    #[test]
    fn foreign_and_newer_files_are_refused() {
        let e = RestartFile::parse("LAMMPS data file\n")
            .unwrap_err()
            .message;
        assert!(e.contains("not an lmp-rs restart file"), "{e}");
        let e = RestartFile::parse(r#"{"format":"lmp-rs restart","version":7}"#)
            .unwrap_err()
            .message;
        assert!(e.contains("version 7 is newer"), "{e}");
        let e = RestartFile::parse(r#"{"format":"other","version":1}"#)
            .unwrap_err()
            .message;
        assert!(e.contains("not an lmp-rs restart"), "{e}");
        let e = RestartFile::parse(r#"{"format":"lmp-rs restart","version":1}"#)
            .unwrap_err()
            .message;
        assert!(e.contains("missing field"), "{e}");
    }
}
