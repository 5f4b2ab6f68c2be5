//! The settings commands: `units`, `dimension`, `boundary`, `atom_style`, `atom_modify`,
//! `newton`, `processors`, `timestep`, `reset_timestep` (LAMMPS's
//! input.cpp and atom.cpp/comm.cpp settings). Those that touch only the world take it,
//! not the whole engine.

use crate::diag::Diagnostic;
use crate::engine::compute;
use crate::engine::setup::args::{err_at, illegal, parse_f64, parse_i64};
use crate::engine::setup::Handler;
use crate::engine::state::system::{Face, Units};
use crate::engine::state::world::World;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Command as Cmd, Support::*};
use crate::script::command::{Command, Env};

pub(crate) const REGISTRY: &[Entry] = &[
    e("units", Cmd, Partial, "si, lj; other unit styles refused"),
    e("dimension", Cmd, Full, ""),
    e(
        "boundary",
        Cmd,
        Full,
        "p, f, s, m per face (shrink-wrap at setup and every reneighbouring)",
    ),
    e("atom_style", Cmd, Partial, "sphere only"),
    e(
        "atom_modify",
        Cmd,
        Partial,
        "map, sort, id yes; first refused",
    ),
    e("newton", Cmd, Full, ""),
    e("timestep", Cmd, Full, ""),
    e("reset_timestep", Cmd, Full, ""),
    e(
        "processors",
        Cmd,
        Partial,
        "1 process: * or 1 per axis; grid/map keywords refused",
    ),
];

/// The settings commands with their handlers (those taking the world are wrapped).
pub(crate) const COMMANDS: &[(&str, Handler)] = &[
    ("units", Engine::cmd_units),
    ("dimension", |e, c, _| dimension(&mut e.world, c)),
    ("boundary", |e, c, _| e.cmd_boundary(c)),
    ("atom_style", |e, c, _| e.cmd_atom_style(c)),
    ("atom_modify", |e, c, _| atom_modify(&mut e.world, c)),
    ("comm_modify", |e, c, _| {
        let multi_lists = e.physics.neighbor_multi_requested();
        let ncollections = e.physics.neighbor_collections(e.world.ntypes);
        super::comm::comm_modify(&mut e.world, c, multi_lists, ncollections)
    }),
    ("comm_style", |e, c, _| {
        let release = e.world.lammps;
        super::comm::comm_style(&mut e.world, release, c)
    }),
    ("newton", |e, c, _| e.cmd_newton(c)),
    ("timestep", |e, c, _| e.cmd_timestep(c)),
    ("reset_timestep", |e, c, _| e.cmd_reset_timestep(c)),
    ("processors", |_, c, _| processors(c)),
];

impl Engine {
    pub(crate) fn cmd_units(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "unit style")?;
        if self.box_exists() {
            return Err(err_at(
                &cmd.name,
                "Units command after simulation box is defined",
            ));
        }
        if let Some(extra) = cmd.args.get(1) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        let units = match w.text.as_str() {
            "si" => Units::si(),
            "lj" => Units::lj(),
            "real" | "metal" | "cgs" | "electron" | "micro" | "nano" => {
                return Err(err_at(
                    w,
                    format!("Units style {} is not supported by lmp-rs yet", w.text),
                ))
            }
            other => {
                return Err(err_at(
                    w,
                    format!("Illegal units command: unknown unit style '{other}'"),
                ))
            }
        };
        let dt_old = self.world.dt;
        self.world.units = units;
        self.world.dt = units.dt;
        if !self.dt_default {
            let g = |x: f64| {
                crate::io::printf::c_format("%#.6g", &[crate::io::printf::FmtArg::Float(x)])
                    .unwrap_or_default()
            };
            env.out.message(&format!(
                "WARNING: Changing timestep from {} to {} due to changing units to {}",
                g(dt_old),
                g(units.dt),
                units.name
            ));
        }
        self.dt_default = true;
        Ok(())
    }

    pub(crate) fn cmd_boundary(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        if self.box_exists() {
            return Err(err_at(
                &cmd.name,
                "Boundary command after simulation box is defined",
            ));
        }
        if let Some(extra) = cmd.args.get(3) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        self.boundary = parse_boundary(cmd, 0)?;
        Ok(())
    }

    pub(crate) fn cmd_atom_style(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "atom style")?;
        if self.box_exists() {
            return Err(err_at(
                &cmd.name,
                "Atom_style command after simulation box is defined",
            ));
        }
        let known = [
            "atomic",
            "angle",
            "body",
            "bond",
            "bpm/sphere",
            "charge",
            "dielectric",
            "dipole",
            "dpd",
            "edpd",
            "electron",
            "ellipsoid",
            "full",
            "line",
            "mdpd",
            "molecular",
            "oxdna",
            "peri",
            "smd",
            "sph",
            "spin",
            "tdpd",
            "template",
            "tri",
            "wavepacket",
            "hybrid",
            "granular",
        ];
        match w.text.as_str() {
            // LIGGGHTS's `granular` is its sphere style (same columns and per-atom data)
            "sphere" | "granular" => {
                if let (Some(extra), "granular") = (cmd.args.get(1), w.text.as_str()) {
                    // LIGGGHTS's AtomVec takes no argument after the style
                    return Err(err_at(extra, "Invalid atom_style command"));
                }
                if let Some(flag) = cmd.args.get(1) {
                    match flag.text.as_str() {
                        "0" | "1" => {}
                        _ => return Err(illegal(cmd, flag, "atom_style sphere takes 0 or 1")),
                    }
                }
                self.atom_style = Some("sphere".into());
                self.world.liggghts_atoms = w.text == "granular";
                self.granular_atom_style_at = (w.text == "granular").then_some(w.span);
                Ok(())
            }
            s if known.contains(&s) => Err(err_at(
                w,
                format!("Atom style {s} is not supported by lmp-rs yet"),
            )),
            s => Err(err_at(w, format!("Unrecognized atom style '{s}'"))),
        }
    }

    pub(crate) fn cmd_newton(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "on or off")?;
        let onoff = |w: &crate::script::command::Word| match w.text.as_str() {
            "on" => Ok(true),
            "off" => Ok(false),
            _ => Err(illegal(cmd, w, "expected on or off")),
        };
        let pair = onoff(w)?;
        let bond = match cmd.args.get(1) {
            Some(b) => onoff(b)?,
            None => pair,
        };
        if let Some(extra) = cmd.args.get(2) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        // atom_style sphere has no bonds, so a newton bond change is harmless, but LAMMPS
        // still refuses it once the box exists
        if self.box_exists() && bond != self.newton_bond {
            return Err(err_at(
                &cmd.name,
                "Newton bond change after simulation box is defined",
            ));
        }
        self.newton_bond = bond;
        self.world.newton_pair = pair;
        self.world.newton_any = pair || bond;
        Ok(())
    }

    pub(crate) fn cmd_timestep(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "timestep size")?;
        if let Some(extra) = cmd.args.get(1) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        let dt = parse_f64(w)?;
        // 2025's `timestep` resets the time-dependent fixes once a run has happened, and
        // fix pour refuses (whatever the new value)
        if self.first_run_done
            && self.world.lammps.semantics().pour_timestep_error
            && self.physics.has_fix_style("pour")
        {
            return Err(err_at(&cmd.name, "Cannot change timestep with fix pour"));
        }
        self.world.dt = dt;
        self.dt_default = false;
        Ok(())
    }

    pub(crate) fn cmd_reset_timestep(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "new timestep")?;
        if let Some(extra) = cmd.args.get(1) {
            return Err(err_at(
                extra,
                "reset_timestep keywords are not supported by lmp-rs yet",
            ));
        }
        let n = parse_i64(w)?;
        if n < 0 {
            return Err(err_at(w, "Timestep must be >= 0"));
        }
        // LIGGGHTS's insertion fixes shift their schedule (FixInsert::reset_timestep)
        self.physics
            .insertion_reset_timestep(&self.world.atoms, n, self.world.ntimestep);
        self.world.ntimestep = n;
        self.atimestep = n;
        self.virial_global_step = None;
        self.virial_atom_step = None;
        for c in &mut self.computes {
            c.invoked = None;
            c.cache = compute::ComputeCache::default();
        }
        // dumps keep their last written step (Output::reset_timestep leaves it), so a
        // snapshot already written at this step number is not repeated at the next setup
        Ok(())
    }
}

pub(crate) fn dimension(world: &mut World, cmd: &Command) -> Result<(), Diagnostic> {
    let w = cmd.arg(0, "dimension")?;
    if world.domain.is_some() {
        return Err(err_at(
            &cmd.name,
            "Dimension command after simulation box is defined",
        ));
    }
    let d = parse_i64(w)?;
    if d != 2 && d != 3 {
        return Err(illegal(cmd, w, "dimension must be 2 or 3"));
    }
    if let Some(extra) = cmd.args.get(1) {
        return Err(illegal(cmd, extra, "unexpected argument"));
    }
    world.dimension = d as usize;
    Ok(())
}

pub(crate) fn atom_modify(world: &mut World, cmd: &Command) -> Result<(), Diagnostic> {
    if cmd.args.is_empty() {
        return Err(illegal(cmd, &cmd.name, "no keywords"));
    }
    let mut i = 0;
    while i < cmd.args.len() {
        let kw = &cmd.args[i];
        match kw.text.as_str() {
            "map" => {
                let v = cmd.arg(i + 1, "map style")?;
                if world.domain.is_some() {
                    return Err(err_at(
                        kw,
                        "Atom_modify map command after simulation box is defined",
                    ));
                }
                match v.text.as_str() {
                    "array" | "hash" | "yes" => world.atom_map = true,
                    _ => return Err(illegal(cmd, v, "map must be array, hash or yes")),
                }
                i += 2;
            }
            "sort" => {
                let n = parse_i64(cmd.arg(i + 1, "sort frequency")?)?;
                let b = parse_f64(cmd.arg(i + 2, "sort bin size")?)?;
                if n < 0 || b < 0.0 {
                    return Err(illegal(cmd, kw, "sort values must be >= 0"));
                }
                world.sort_every = n;
                world.sort_binsize = b;
                i += 3;
            }
            "id" => {
                let v = cmd.arg(i + 1, "yes or no")?;
                if world.domain.is_some() {
                    return Err(err_at(
                        kw,
                        "Atom_modify id command after simulation box is defined",
                    ));
                }
                if v.text != "yes" {
                    return Err(err_at(
                        v,
                        "atom_modify id no is not supported by lmp-rs yet",
                    ));
                }
                i += 2;
            }
            "first" => {
                return Err(err_at(
                    kw,
                    "atom_modify first is not supported by lmp-rs yet",
                ))
            }
            _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
        }
    }
    Ok(())
}

/// `processors Px Py Pz`: lmp-rs is one process, so only `*` (or 0, which LAMMPS reads as
/// `*`) or 1 per axis.
pub(crate) fn processors(cmd: &Command) -> Result<(), Diagnostic> {
    for k in 0..3 {
        let w = cmd.arg(k, "processor count for each of x, y, z")?;
        if w.text != "*" {
            let n = parse_i64(w)?;
            if n < 0 {
                return Err(illegal(cmd, w, "processor counts must be >= 0 or *"));
            }
            if n == 0 {
                continue;
            }
            if n != 1 {
                return Err(err_at(w, "Specified processors != physical processors"));
            }
        }
    }
    if let Some(extra) = cmd.args.get(3) {
        return Err(err_at(
            extra,
            format!(
                "processors keyword {} is not supported by lmp-rs yet",
                extra.text
            ),
        ));
    }
    Ok(())
}

/// The three per-axis words `p`, `f`, `s`, `m` (or two letters, lo and hi face) of
/// `boundary` and `change_box ... boundary`, starting at argument `first`.
pub(crate) fn parse_boundary(cmd: &Command, first: usize) -> Result<[[Face; 2]; 3], Diagnostic> {
    let mut b = [[Face::Periodic; 2]; 3];
    for axis in 0..3 {
        let w = cmd.arg(first + axis, "boundary style for each of x, y, z")?;
        let chars: Vec<char> = w.text.chars().collect();
        if chars.is_empty() || chars.len() > 2 {
            return Err(illegal(cmd, w, "each boundary is 1 or 2 of p, f, s, m"));
        }
        for side in 0..2 {
            let c = chars.get(side).copied().unwrap_or(chars[0]);
            b[axis][side] = match c {
                'p' => Face::Periodic,
                'f' => Face::Fixed,
                's' => Face::Shrink,
                'm' => Face::ShrinkMin,
                _ => return Err(illegal(cmd, w, &format!("unknown boundary style '{c}'"))),
            };
        }
        if (b[axis][0] == Face::Periodic) != (b[axis][1] == Face::Periodic) {
            return Err(err_at(w, "Both sides of boundary must be periodic"));
        }
    }
    Ok(b)
}
