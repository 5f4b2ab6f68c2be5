//! Commands that edit the atoms between runs, with LAMMPS 29 Sep 2021 semantics on one
//! process: `delete_atoms` (group, region, overlap; `compress`, `mol`, `bond`),
//! `displace_atoms` (move, ramp, random, rotate; `units box|lattice`) and `balance`,
//! which (like `fix balance`) only redistributes work among MPI ranks and so changes
//! nothing here.
//!
//! delete_atoms removes an atom by moving the last atom into its slot (LAMMPS's
//! `avec->copy`), so the order of the remaining atoms is LAMMPS's; per-atom fix data
//! moves with the atoms. `compress yes` (the default) renumbers the IDs 1..N in that order.

use crate::diag::Diagnostic;
use crate::engine::geometry::region::Region;
use crate::engine::setup::args::{err_at, illegal, parse_f64, parse_i64};
use crate::engine::setup::Handler;
use crate::engine::state::system::Domain;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Command as Cmd, Support::*};
use crate::script::command::{Command, Env, Word};
use crate::script::vars::EvalError;

pub(crate) const REGISTRY: &[Entry] = &[
    e("balance", Cmd, Full, "accepted and checked; one process: nothing to redistribute (the thermo is unchanged, as with lmp on 1 rank)"),
    e("delete_atoms", Cmd, Partial, "group, region (moving/rotating regions too), overlap; compress yes|no (compress after a run with pair contact history is not LAMMPS's stale-tag matching); porosity, bond/mol yes refused (no molecules)"),
    e("displace_atoms", Cmd, Full, "move (constants, equal- and atom-style v_), ramp, random (RanPark), rotate; units box|lattice"),
];

pub(crate) const COMMANDS: &[(&str, Handler)] = &[
    ("balance", Engine::cmd_balance),
    ("delete_atoms", Engine::cmd_delete_atoms),
    ("displace_atoms", Engine::cmd_displace_atoms),
];

const PI: f64 = std::f64::consts::PI;

impl Engine {
    /// A copy of a region with its motion variables evaluated now (LAMMPS `prematch`).
    pub(crate) fn region_now(
        &mut self,
        w: &Word,
        env: &mut Env,
        missing: &str,
    ) -> Result<Region, Diagnostic> {
        let mut r = self
            .regions
            .iter()
            .find(|r| r.id == w.text)
            .cloned()
            .ok_or_else(|| err_at(w, missing))?;
        let names = r.variables();
        let mut vals = Vec::new();
        for n in names {
            let v = self
                .region_variable(env, &n)
                .map_err(|e| err_at(w, e.to_string()))?;
            vals.push((n, v));
        }
        r.prematch(&|name: &str| {
            vals.iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| *v)
                .unwrap_or(0.0)
        });
        Ok(r)
    }

    fn region_variable(&mut self, env: &mut Env, name: &str) -> Result<f64, EvalError> {
        if !env.vars.exists(name) {
            return Err("Variable name for region does not exist".into());
        }
        if !env.vars.is_equal_style(name) {
            return Err("Variable for region is invalid style".into());
        }
        env.vars.evaluate_equal(name, self)
    }

    /// Evaluate the variables the physics needs at `step` (dynamic regions of fix
    /// wall/gran/region) and hand them over. Called by the run loop before the setup and
    /// before each step, with the step counter showing the step being computed, so
    /// `step`, `elapsed` and `time` are as LAMMPS sees them in post_force.
    pub(crate) fn feed_step_variables(
        &mut self,
        env: &mut Env,
        step: i64,
    ) -> Result<(), EvalError> {
        self.physics.resolve_wall_regions(&self.world);
        let names = self.physics.step_variables();
        if names.is_empty() {
            return Ok(());
        }
        let saved = self.world.ntimestep;
        self.world.ntimestep = step;
        let mut vals = Vec::with_capacity(names.len());
        let mut result = Ok(());
        for n in names {
            match self.region_variable(env, &n) {
                Ok(v) => vals.push((n, v)),
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
        }
        self.world.ntimestep = saved;
        result?;
        self.physics.set_step_variables(&vals);
        Ok(())
    }

    pub(crate) fn cmd_delete_atoms(
        &mut self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        self.world.domain_or_err(cmd, "Delete_atoms")?;
        let style = cmd.arg(0, "delete_atoms style")?;
        let n = self.world.atoms.len();
        let group_bit = |e: &Engine, w: &Word| -> Result<u32, Diagnostic> {
            e.world
                .group_bit(&w.text)
                .ok_or_else(|| err_at(w, "Could not find delete_atoms group ID"))
        };
        let (dlist, nopt, all) = match style.text.as_str() {
            "group" => {
                let g = cmd.arg(1, "group ID")?;
                let bit = group_bit(self, g)?;
                let m = &self.world.atoms.mask;
                (
                    (0..n).map(|i| m[i] & bit != 0).collect(),
                    2,
                    g.text == "all",
                )
            }
            "region" => {
                let rw = cmd.arg(1, "region ID")?;
                let r = self.region_now(rw, env, "Could not find delete_atoms region ID")?;
                let x = &self.world.atoms.x;
                ((0..n).map(|i| r.matches(x[i])).collect(), 2, false)
            }
            "overlap" => {
                let cut = parse_f64(cmd.arg(1, "cutoff")?)?;
                let g1 = group_bit(self, cmd.arg(2, "group ID")?)?;
                let g2 = group_bit(self, cmd.arg(3, "group ID")?)?;
                self.parse_delete_options(cmd, 4)?;
                env.out.message("System init for delete_atoms ...");
                if self.physics.neighbor_info(&self.world).pair_style.is_none() {
                    return Err(err_at(
                        style,
                        "Delete_atoms requires a pair style be defined",
                    ));
                }
                // lmp->init(): fixes re-initialise (wall/gran re-converts Tsuji damping)
                self.physics.reinit(&self.world)?;
                self.print_init_lines(env);
                (self.overlap_list(cut, g1, g2), 4, false)
            }
            "porosity" => {
                return Err(err_at(
                    style,
                    "delete_atoms porosity is not supported by lmp-rs yet",
                ))
            }
            _ => {
                return Err(illegal(
                    cmd,
                    style,
                    "style must be group, region, overlap or porosity",
                ))
            }
        };
        let compress = self.parse_delete_options(cmd, nopt)?;
        let before = n;
        // LAMMPS: copy the last atom over each deleted one
        let mut idx: Vec<usize> = (0..n).collect();
        if all {
            idx.clear();
        } else {
            let mut del = dlist;
            let mut nlocal = n;
            let mut i = 0;
            while i < nlocal {
                if del[i] {
                    idx[i] = idx[nlocal - 1];
                    del[i] = del[nlocal - 1];
                    nlocal -= 1;
                } else {
                    i += 1;
                }
            }
            idx.truncate(nlocal);
        }
        if idx.len() != n {
            self.physics.permute_atoms(&mut self.world, &idx);
        }
        if compress {
            let tags: Vec<i64> = (1..=self.world.atoms.len() as i64).collect();
            self.world.atoms.tag = tags;
            self.physics.retag(&self.world.atoms.tag);
        }
        let now = self.world.atoms.len();
        self.natoms_ref = now;
        env.out.message(&format!(
            "Deleted {} atoms, new total = {now}",
            before - now
        ));
        Ok(())
    }

    /// `compress`, `bond`, `mol` options; returns the compress flag.
    fn parse_delete_options(&self, cmd: &Command, mut i: usize) -> Result<bool, Diagnostic> {
        let mut compress = true;
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            let v = cmd.arg(i + 1, "yes or no")?;
            let yes = match v.text.as_str() {
                "yes" => true,
                "no" => false,
                _ => return Err(illegal(cmd, v, "expected yes or no")),
            };
            match kw.text.as_str() {
                "compress" => compress = yes,
                "bond" => {
                    return Err(err_at(
                        kw,
                        "Cannot delete_atoms bond yes for non-molecular systems",
                    ))
                }
                "mol" => {
                    return Err(err_at(
                        kw,
                        "Delete_atoms mol yes requires atom attribute molecule",
                    ))
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
            i += 2;
        }
        Ok(compress)
    }

    /// DeleteAtoms::delete_overlap on one process: atom i (in local order) goes if some
    /// neighbour j within `cut` (group 1 for i, group 2 for j) is an owned atom not yet
    /// marked, or a periodic image for which the tag order lets i go.
    fn overlap_list(&self, cut: f64, g1: u32, g2: u32) -> Vec<bool> {
        let a = &self.world.atoms;
        let n = a.len();
        let cutsq = cut * cut;
        let Some(d) = self.world.domain.as_ref() else {
            return vec![false; n];
        };
        // periodic images that can be within the cutoff
        let mut shifts: Vec<[f64; 3]> = Vec::new();
        let reach = |k: usize| -> i64 {
            if d.periodic(k) && d.len(k) > 0.0 {
                (cut / d.len(k)).ceil() as i64
            } else {
                0
            }
        };
        let (rx, ry, rz) = (reach(0), reach(1), reach(2));
        for ix in -rx..=rx {
            for iy in -ry..=ry {
                for iz in -rz..=rz {
                    if (ix, iy, iz) != (0, 0, 0) {
                        shifts.push([
                            ix as f64 * d.len(0),
                            iy as f64 * d.len(1),
                            iz as f64 * d.len(2),
                        ]);
                    }
                }
            }
        }
        let mut dlist = vec![false; n];
        let close = |xi: [f64; 3], xj: [f64; 3]| {
            let (dx, dy, dz) = (xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]);
            dx * dx + dy * dy + dz * dz < cutsq
        };
        for i in 0..n {
            if a.mask[i] & g1 == 0 {
                continue;
            }
            let xi = a.x[i];
            let mut hit = false;
            for j in 0..n {
                if a.mask[j] & g2 == 0 {
                    continue;
                }
                if j != i && !dlist[j] && close(xi, a.x[j]) {
                    hit = true;
                    break;
                }
                // ghost images of j: skipped when both could delete and i has the larger tag
                let skip = a.mask[i] & g2 != 0 && a.mask[j] & g1 != 0 && a.tag[i] > a.tag[j];
                if !skip {
                    let xj = a.x[j];
                    if shifts
                        .iter()
                        .any(|s| close(xi, [xj[0] + s[0], xj[1] + s[1], xj[2] + s[2]]))
                    {
                        hit = true;
                        break;
                    }
                }
            }
            dlist[i] = hit;
        }
        dlist
    }

    pub(crate) fn cmd_displace_atoms(
        &mut self,
        cmd: &Command,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        let domain = self.world.domain_or_err(cmd, "Displace_atoms")?.clone();
        let gw = cmd.arg(0, "group ID")?;
        let style = cmd.arg(1, "displace_atoms style")?;
        env.out.message("Displacing atoms ...");
        let bit = self
            .world
            .group_bit(&gw.text)
            .ok_or_else(|| err_at(gw, "Could not find displace_atoms group ID"))?;
        let nargs = match style.text.as_str() {
            "move" => 3,
            "ramp" => 6,
            "random" => 4,
            "rotate" => 7,
            _ => {
                return Err(illegal(
                    cmd,
                    style,
                    "style must be move, ramp, random or rotate",
                ))
            }
        };
        for k in 0..nargs {
            cmd.arg(2 + k, "displace_atoms parameters")?;
        }
        let scale = if displace_lattice_units(cmd, 2 + nargs)? {
            self.lattice.spacing
        } else {
            [1.0; 3]
        };
        let in_group: Vec<bool> = self.world.atoms.mask.iter().map(|m| m & bit != 0).collect();
        match style.text.as_str() {
            "move" => self.displace_move(cmd, &in_group, scale, env)?,
            "ramp" => self.displace_ramp(cmd, &in_group, scale)?,
            "random" => self.displace_random(cmd, &in_group, scale)?,
            _ => self.displace_rotate(cmd, &in_group, scale, &domain)?,
        }
        // Domain::remap of every atom
        let atoms = &mut self.world.atoms;
        for i in 0..atoms.len() {
            let (x, img) =
                crate::engine::setup::datafile::remap(&domain, atoms.x[i], atoms.image[i]);
            atoms.x[i] = x;
            atoms.image[i] = img;
        }
        Ok(())
    }

    /// `displace_atoms g move dx dy dz`: constants or equal- or atom-style variables.
    fn displace_move(
        &mut self,
        cmd: &Command,
        in_group: &[bool],
        scale: [f64; 3],
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        let n = self.world.atoms.len();
        for d in 0..3 {
            let w = &cmd.args[2 + d];
            let delta: Vec<f64> = match w.text.strip_prefix("v_") {
                None => vec![scale[d] * parse_f64(w)?; n],
                Some(name) => {
                    if !env.vars.exists(name) {
                        return Err(err_at(w, "Variable name for displace_atoms does not exist"));
                    }
                    if env.vars.is_equal_style(name) {
                        let v = env
                            .vars
                            .evaluate_equal(name, self)
                            .map_err(|e| err_at(w, e.to_string()))?;
                        vec![scale[d] * v; n]
                    } else if env.vars.is_atom_style(name) {
                        let v = env
                            .vars
                            .evaluate_atom(name, self)
                            .map_err(|e| err_at(w, e.to_string()))?;
                        v.iter().map(|x| scale[d] * x).collect()
                    } else {
                        return Err(err_at(w, "Variable for displace_atoms is invalid style"));
                    }
                }
            };
            let x = &mut self.world.atoms.x;
            for i in 0..n {
                if in_group[i] {
                    x[i][d] += delta[i];
                }
            }
        }
        Ok(())
    }

    /// `displace_atoms g ramp ddim dlo dhi dim clo chi`.
    fn displace_ramp(
        &mut self,
        cmd: &Command,
        in_group: &[bool],
        scale: [f64; 3],
    ) -> Result<(), Diagnostic> {
        let a = |k: usize| &cmd.args[2 + k];
        let dim_of = |w: &Word| -> Result<usize, Diagnostic> {
            match w.text.as_str() {
                "x" => Ok(0),
                "y" => Ok(1),
                "z" => Ok(2),
                _ => Err(illegal(cmd, w, "expected x, y or z")),
            }
        };
        let dd = dim_of(a(0))?;
        let d_lo = scale[dd] * parse_f64(a(1))?;
        let d_hi = scale[dd] * parse_f64(a(2))?;
        let cd = dim_of(a(3))?;
        let c_lo = scale[cd] * parse_f64(a(4))?;
        let c_hi = scale[cd] * parse_f64(a(5))?;
        let x = &mut self.world.atoms.x;
        for i in 0..x.len() {
            if in_group[i] {
                // LAMMPS's MAX/MIN macros (a NaN fraction becomes 0)
                let f = (x[i][cd] - c_lo) / (c_hi - c_lo);
                let f = if f > 0.0 { f } else { 0.0 };
                let fraction = if f < 1.0 { f } else { 1.0 };
                x[i][dd] += d_lo + fraction * (d_hi - d_lo);
            }
        }
        Ok(())
    }

    /// `displace_atoms g random dx dy dz seed`: one generator per atom, seeded by x.
    fn displace_random(
        &mut self,
        cmd: &Command,
        in_group: &[bool],
        scale: [f64; 3],
    ) -> Result<(), Diagnostic> {
        let a = |k: usize| &cmd.args[2 + k];
        let dx = scale[0] * parse_f64(a(0))?;
        let dy = scale[1] * parse_f64(a(1))?;
        let dz = scale[2] * parse_f64(a(2))?;
        let seed = parse_i64(a(3))?;
        if seed <= 0 || seed > i64::from(i32::MAX) {
            return Err(illegal(cmd, a(3), "seed must be a positive integer"));
        }
        let x = &mut self.world.atoms.x;
        for i in 0..x.len() {
            if in_group[i] {
                let mut rng = crate::engine::setup::random_park::RanPark::reset(seed as i32, x[i]);
                x[i][0] += dx * 2.0 * (rng.uniform() - 0.5);
                x[i][1] += dy * 2.0 * (rng.uniform() - 0.5);
                x[i][2] += dz * 2.0 * (rng.uniform() - 0.5);
            }
        }
        Ok(())
    }

    /// `displace_atoms g rotate Px Py Pz Rx Ry Rz theta` (unmapped, images reset).
    fn displace_rotate(
        &mut self,
        cmd: &Command,
        in_group: &[bool],
        scale: [f64; 3],
        domain: &Domain,
    ) -> Result<(), Diagnostic> {
        let a = |k: usize| &cmd.args[2 + k];
        let point = [
            scale[0] * parse_f64(a(0))?,
            scale[1] * parse_f64(a(1))?,
            scale[2] * parse_f64(a(2))?,
        ];
        let axis = [parse_f64(a(3))?, parse_f64(a(4))?, parse_f64(a(5))?];
        let theta = parse_f64(a(6))?;
        let dim = self.world.dimension;
        if dim == 2 && (axis[0] != 0.0 || axis[1] != 0.0) {
            return Err(err_at(a(3), "Invalid displace_atoms rotate axis for 2d"));
        }
        let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if len == 0.0 {
            return Err(err_at(
                a(3),
                "Zero length rotation vector with displace_atoms",
            ));
        }
        let u = [axis[0] / len, axis[1] / len, axis[2] / len];
        let angle = PI * theta / 180.0;
        let (cosine, sine) = (angle.cos(), angle.sin());
        let atoms = &mut self.world.atoms;
        for i in 0..atoms.len() {
            if !in_group[i] {
                continue;
            }
            // Domain::unmap, images reset
            let img = atoms.image[i];
            let mut x = atoms.x[i];
            for k in 0..3 {
                x[k] += img[k] as f64 * domain.len(k);
            }
            atoms.image[i] = [0; 3];
            let d = [x[0] - point[0], x[1] - point[1], x[2] - point[2]];
            let ddotr = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
            let c = [ddotr * u[0], ddotr * u[1], ddotr * u[2]];
            let av = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
            let b = [
                u[1] * av[2] - u[2] * av[1],
                u[2] * av[0] - u[0] * av[2],
                u[0] * av[1] - u[1] * av[0],
            ];
            let disp = [
                av[0] * cosine + b[0] * sine,
                av[1] * cosine + b[1] * sine,
                av[2] * cosine + b[2] * sine,
            ];
            x[0] = point[0] + c[0] + disp[0];
            x[1] = point[1] + c[1] + disp[1];
            if dim == 3 {
                x[2] = point[2] + c[2] + disp[2];
            }
            atoms.x[i] = x;
        }
        Ok(())
    }

    /// `balance thresh style args...`: load balancing across MPI ranks; with one process
    /// there is nothing to move, so only the arguments are checked.
    pub(crate) fn cmd_balance(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        self.world.domain_or_err(cmd, "Balance")?;
        env.out.message("Balancing ...");
        let thresh = parse_f64(cmd.arg(0, "threshold")?)?;
        if thresh < 0.0 {
            return Err(illegal(cmd, &cmd.args[0], "threshold must be >= 0"));
        }
        cmd.arg(1, "balance style (x, y, z, shift or rcb)")?;
        Ok(())
    }
}

/// The `units box|lattice` keywords of displace_atoms from word `i` on (default lattice).
fn displace_lattice_units(cmd: &Command, mut i: usize) -> Result<bool, Diagnostic> {
    let mut lattice_units = true;
    while i < cmd.args.len() {
        let kw = &cmd.args[i];
        if kw.text != "units" {
            return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text)));
        }
        let v = cmd.arg(i + 1, "box or lattice")?;
        lattice_units = match v.text.as_str() {
            "box" => false,
            "lattice" => true,
            _ => return Err(illegal(cmd, v, "units must be box or lattice")),
        };
        i += 2;
    }
    Ok(lattice_units)
}
