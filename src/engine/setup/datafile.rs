//! `read_data` and `write_data` for atom_style sphere, on top of [`crate::io::data_file`]
//! (read_data.cpp, write_data.cpp): the box and atoms from a file, and the file from
//! the current atoms (after LAMMPS's init-time periodic remap unless `noinit`).

use std::time::Instant;

use crate::diag::Diagnostic;
use crate::engine::setup::args::err_at;
use crate::engine::setup::Handler;
use crate::engine::state::system::{Domain, Face};
use crate::engine::state::world::World;
use crate::engine::Engine;
use crate::io::data_file::{self, DataAtom, DataFile};
use crate::io::printf::{c_format, FmtArg};
use crate::registry::{e, Entry, Kind::Command as Cmd, Support::*};
use crate::script::command::{Command, Env};

pub(crate) const REGISTRY: &[Entry] = &[
    e("read_data", Cmd, Partial, "atom_style sphere, new box only; add/offset/shift/extra refused"),
    e("write_data", Cmd, Partial, "noinit; init wraps atoms periodically but runs no physics init (wall/gran tsuji re-conversion not reproduced)"),
];

pub(crate) const COMMANDS: &[(&str, Handler)] = &[
    ("read_data", Engine::cmd_read_data),
    ("write_data", Engine::cmd_write_data),
];

impl Engine {
    /// `read_data FILE` (no keywords).
    pub(crate) fn cmd_read_data(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        let t0 = Instant::now();
        let file = cmd.arg(0, "data file name")?;
        if let Some(extra) = cmd.args.get(1) {
            return Err(err_at(
                extra,
                format!(
                    "read_data keyword {} is not supported by lmp-rs yet",
                    extra.text
                ),
            ));
        }
        if self.world.domain.is_some() {
            return Err(err_at(
                &cmd.name,
                "Cannot read_data without add keyword after simulation box is defined",
            ));
        }
        self.require_atom_style(&cmd.name)?;
        if self.world.dimension == 2 && self.boundary[2][0] != Face::Periodic {
            return Err(err_at(
                &cmd.name,
                "Cannot run 2d simulation with nonperiodic Z dimension",
            ));
        }
        let text = std::fs::read_to_string(&file.text)
            .map_err(|e| err_at(file, format!("Cannot open file {}: {e}", file.text)))?;
        let d = data_file::parse(&text)
            .map_err(|e| err_at(file, format!("Invalid data file {}: {e}", file.text)))?;
        // `check` reads an unsupported header as far as it can, so that the commands
        // after it see the box and atoms instead of failing "before simulation box".
        let refused = d
            .unsupported
            .as_ref()
            .map(|u| err_at(file, format!("Invalid data file {}: {u}", file.text)));
        if let Some(r) = refused.clone().filter(|_| !self.dry_run) {
            return Err(r);
        }
        if d.ntypes == 0 {
            return Err(err_at(file, "Invalid data file: no atom types"));
        }
        for k in 0..3 {
            if d.lo[k] >= d.hi[k] {
                return Err(err_at(file, "Box bounds are invalid or missing"));
            }
        }
        let domain = Domain {
            dimension: self.world.dimension,
            lo: d.lo,
            hi: d.hi,
            boundary: self.boundary,
        };
        env.out.message("Reading data file ...");
        self.world.domain = Some(domain.clone());
        self.world.ntypes = d.ntypes;
        if let Some(m) = self.box_message("  ") {
            env.out.message(&m);
        }
        // shrink-wrap margins after the message, the box to the atoms after reading them
        self.world.set_initial_box();
        env.out.message("  1 by 1 by 1 MPI processor grid");
        env.out.message("  reading atoms ...");
        let mut seen = std::collections::HashSet::new();
        for a in &d.atoms {
            if a.type_ == 0 || a.type_ > d.ntypes {
                return Err(err_at(
                    file,
                    format!(
                        "Invalid atom type {} in Atoms section of data file",
                        a.type_
                    ),
                ));
            }
            if !seen.insert(a.id) || a.id <= 0 {
                return Err(err_at(
                    file,
                    format!("Invalid or duplicate atom ID {} in data file", a.id),
                ));
            }
            let (x, image) = remap(&domain, a.x, a.image);
            let atoms = &mut self.world.atoms;
            atoms.push_default(a.id, a.type_, x);
            let k = atoms.len() - 1;
            atoms.image[k] = image;
            atoms.radius[k] = 0.5 * a.diameter;
            atoms.rmass[k] = data_file::sphere_mass(a.diameter, a.density);
            atoms.v[k] = a.v;
            atoms.omega[k] = a.omega;
        }
        self.natoms_ref = self.world.atoms.len();
        self.world
            .reset_box()
            .map_err(|e| err_at(&cmd.name, e.to_string()))?;
        env.out.message(&format!("  {} atoms", d.atoms.len()));
        if text
            .lines()
            .any(|l| l.split('#').next().unwrap_or("").trim() == "Velocities")
        {
            env.out.message("  reading velocities ...");
            env.out.message(&format!("  {} velocities", d.atoms.len()));
        }
        let secs =
            c_format("%.3f", &[FmtArg::Float(t0.elapsed().as_secs_f64())]).unwrap_or_default();
        env.out
            .message(&format!("  read_data CPU = {secs} seconds"));
        refused.map_or(Ok(()), Err)
    }

    /// `write_data FILE [noinit]`.
    pub(crate) fn cmd_write_data(
        &mut self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        let file = cmd.arg(0, "data file name")?;
        let mut init = true;
        for w in &cmd.args[1..] {
            match w.text.as_str() {
                "noinit" => init = false,
                _ => {
                    return Err(err_at(
                        w,
                        format!(
                            "write_data keyword {} is not supported by lmp-rs yet",
                            w.text
                        ),
                    ))
                }
            }
        }
        let domain = self.world.domain_or_err(cmd, "Write_data")?.clone();
        if init {
            // LAMMPS's init before writing wraps atoms into the periodic box (Domain::pbc);
            // the physics side has no init hook to call here
            env.out.message("System init for write_data ...");
            self.print_init_lines(env);
            let atoms = &mut self.world.atoms;
            for i in 0..atoms.len() {
                for k in 0..3 {
                    if !domain.periodic(k) {
                        continue;
                    }
                    let len = domain.len(k);
                    if atoms.x[i][k] < domain.lo[k] {
                        atoms.x[i][k] += len;
                        atoms.image[i][k] -= 1;
                    }
                    if atoms.x[i][k] >= domain.hi[k] {
                        atoms.x[i][k] -= len;
                        atoms.image[i][k] += 1;
                    }
                    atoms.x[i][k] = atoms.x[i][k].max(domain.lo[k]);
                }
            }
            // ... and shrink-wraps the box to them (Domain::reset_box)
            self.world
                .reset_box()
                .map_err(|e| err_at(&cmd.name, e.to_string()))?;
        }
        if self.dry_run {
            return Ok(());
        }
        let domain = self.world.domain.clone().unwrap_or(domain);
        let d = snapshot(&self.world, &domain);
        data_file::write_atomic(&file.text, &data_file::write(&d))
            .map_err(|e| err_at(file, format!("Cannot open data file {}: {e}", file.text)))
    }
}

/// The atoms as a data file holds them, in local order (as write_data on one process).
pub fn snapshot(world: &World, domain: &Domain) -> DataFile {
    let a = &world.atoms;
    let atoms = (0..a.len())
        .map(|i| DataAtom {
            id: a.tag[i],
            type_: a.type_[i],
            diameter: 2.0 * a.radius[i],
            density: data_file::sphere_density(a.radius[i], a.rmass[i]),
            x: a.x[i],
            image: a.image[i],
            v: a.v[i],
            omega: a.omega[i],
        })
        .collect();
    DataFile {
        timestep: world.ntimestep,
        ntypes: world.ntypes,
        lo: domain.lo,
        hi: domain.hi,
        atoms,
        unsupported: None,
    }
}

/// LAMMPS `Domain::remap(x, image)`: wrap into the periodic box, counting images.
pub(crate) fn remap(d: &Domain, mut x: [f64; 3], mut image: [i32; 3]) -> ([f64; 3], [i32; 3]) {
    for k in 0..3 {
        if !d.periodic(k) {
            continue;
        }
        let len = d.len(k);
        // bounded: a coordinate absurdly far away would otherwise loop for ages
        let mut guard = 0;
        while x[k] < d.lo[k] && guard < 1_000_000 {
            x[k] += len;
            image[k] -= 1;
            guard += 1;
        }
        while x[k] >= d.hi[k] && guard < 2_000_000 {
            x[k] -= len;
            image[k] += 1;
            guard += 1;
        }
        x[k] = x[k].max(d.lo[k]);
    }
    (x, image)
}
