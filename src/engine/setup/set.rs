//! `set` (set.cpp) and `velocity set|zero` (velocity.cpp). `set` applies its keywords left
//! to right, each over the whole selection, so `diameter` then `density` differs from
//! the reverse order exactly as in LAMMPS.

use super::random_park::RanPark;
use crate::diag::Diagnostic;
use crate::engine::setup::args::{bounds, err_at, illegal, parse_f64, parse_i64, parse_yes_no};
use crate::engine::setup::Handler;
use crate::engine::state::system::Atoms;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Command as Cmd, Support::*};
use crate::script::command::{Command, Env, Word};

pub(crate) const REGISTRY: &[Entry] = &[
    e("set", Cmd, Partial, "type, type/fraction, x y z, vx vy vz, mass, diameter, density, density/disc, omega (constants or v_); type/ratio, type/subset, image refused"),
    e("velocity", Cmd, Partial, "create (dist, mom, loop all/local/geom, sum), set (units, sum, NULL, v_), zero linear; rot yes, temp/bias, scale, ramp refused"),
];

pub(crate) const COMMANDS: &[(&str, Handler)] =
    &[("set", Engine::cmd_set), ("velocity", Engine::cmd_velocity)];

/// A per-keyword value: a constant or a `v_name` (atom-style or equal-style) variable.
enum Val {
    Const(f64),
    Var(String),
}

impl Engine {
    fn set_value(w: &Word) -> Result<Val, Diagnostic> {
        match w.text.strip_prefix("v_") {
            Some(name) => Ok(Val::Var(name.to_string())),
            None => Ok(Val::Const(parse_f64(w)?)),
        }
    }

    /// Per-atom values of `val` (a variable is evaluated once over all atoms).
    fn set_values(&mut self, val: &Val, w: &Word, env: &mut Env) -> Result<Vec<f64>, Diagnostic> {
        let n = self.world.atoms.len();
        match val {
            Val::Const(c) => Ok(vec![*c; n]),
            Val::Var(name) => {
                if !env.vars.exists(name) {
                    return Err(err_at(
                        w,
                        format!("Variable name {name} for set command does not exist"),
                    ));
                }
                let r = if env.vars.is_atom_style(name) {
                    env.vars.evaluate_atom(name, self)
                } else {
                    env.vars.evaluate_equal(name, self).map(|x| vec![x; n])
                };
                let vals = r.map_err(|e| err_at(w, e.to_string()))?;
                if vals.len() != n {
                    return Err(err_at(
                        w,
                        format!("Variable {name} gave {} values for {n} atoms", vals.len()),
                    ));
                }
                Ok(vals)
            }
        }
    }

    /// `set atom|type|group|region ID keyword value ...`.
    pub(crate) fn cmd_set(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        self.world.domain_or_err(cmd, "Set")?;
        if self.world.atoms.is_empty() {
            // `check` inserts no atoms: a deck whose insertion fixes would have made
            // some is checked for its words only
            if self.dry_run && self.physics.inserts_atoms() {
                self.set_plan(cmd)?;
                return Ok(());
            }
            return Err(err_at(&cmd.name, "Set command with no atoms existing"));
        }
        let style = cmd.arg(0, "selection style (atom, type, group, region)")?;
        let id = cmd.arg(1, "selection ID")?;
        cmd.arg(2, "keyword")?;
        let select = self.set_selection(cmd, style, id)?;
        let count = select.iter().filter(|&&s| s).count();
        let plan = self.set_plan(cmd)?;
        // LIGGGHTS's set.cpp prints this line to the screen only
        if self.thermo.liggghts || self.world.liggghts_atoms {
            env.out.screen_line("Setting atom values ...");
        } else {
            env.out.message("Setting atom values ...");
        }
        for i in plan {
            let made = self.set_keyword(cmd, i, &select, count, env)?;
            env.out
                .message(&format!("  {made} settings made for {}", cmd.args[i].text));
        }
        Ok(())
    }

    /// Which atoms `set STYLE ID` selects.
    fn set_selection(
        &self,
        cmd: &Command,
        style: &Word,
        id: &Word,
    ) -> Result<Vec<bool>, Diagnostic> {
        let a = &self.world.atoms;
        Ok(match style.text.as_str() {
            "atom" => {
                let (lo, hi) = bounds(id, 1, i64::from(i32::MAX))?;
                a.tag.iter().map(|&t| t >= lo && t <= hi).collect()
            }
            "type" => {
                let (lo, hi) = bounds(id, 1, self.world.ntypes as i64)?;
                a.type_
                    .iter()
                    .map(|&t| (t as i64) >= lo && (t as i64) <= hi)
                    .collect()
            }
            "group" => {
                let bit = self
                    .world
                    .group_bit(&id.text)
                    .ok_or_else(|| err_at(id, "Could not find set group ID"))?;
                a.mask.iter().map(|&m| m & bit != 0).collect()
            }
            "region" => {
                let r = self
                    .regions
                    .iter()
                    .find(|r| r.id == id.text)
                    .ok_or_else(|| err_at(id, "Set region ID does not exist"))?;
                a.x.iter().map(|&x| r.matches(x)).collect()
            }
            "mol" => {
                return Err(err_at(
                    style,
                    "Cannot use set mol with no molecule IDs defined",
                ))
            }
            _ => {
                return Err(illegal(
                    cmd,
                    style,
                    "selection must be atom, type, group or region",
                ))
            }
        })
    }

    /// Validate every keyword first so a bad one changes nothing (LAMMPS would abort
    /// part-way; the order of the valid ones is unaffected). Returns the keywords' word
    /// indices.
    fn set_plan(&self, cmd: &Command) -> Result<Vec<usize>, Diagnostic> {
        let mut i = 2;
        let mut plan = Vec::new();
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            let nvals = match kw.text.as_str() {
                "type" | "x" | "y" | "z" | "vx" | "vy" | "vz" | "mass" | "diameter" | "density"
                | "density/disc" | "image" | "omegax" | "omegay" | "omegaz" => {
                    if kw.text == "image" {
                        return Err(err_at(kw, "set image is not supported by lmp-rs yet"));
                    }
                    1
                }
                "omega" | "type/fraction" => 3,
                // LIGGGHTS: a per-atom property of fix heat/gran (Temp, heatFlux)
                "property/atom" => {
                    let name = cmd.arg(i + 1, "property name")?;
                    cmd.arg(i + 2, "value")?;
                    if !self.physics.is_heat_property(&name.text) {
                        return Err(err_at(
                            name,
                            "Could not identify the per-atom property you want to set",
                        ));
                    }
                    if cmd.args[i + 2].text.starts_with("v_") {
                        return Err(err_at(
                            &cmd.args[i + 2],
                            "set property/atom with a variable is not supported by lmp-rs yet",
                        ));
                    }
                    plan.push(i);
                    i += 3;
                    continue;
                }
                "type/ratio" | "type/subset" | "mol" | "charge" | "dipole" | "dipole/random"
                | "quat" | "quat/random" | "angmom" | "theta" | "theta/random" | "shape"
                | "length" | "tri" | "volume" | "bond" | "angle" | "dihedral" | "improper"
                | "spin" | "spin/random" => {
                    return Err(err_at(
                        kw,
                        format!("set keyword {} is not supported by lmp-rs yet", kw.text),
                    ))
                }
                other => return Err(illegal(cmd, kw, &format!("unknown keyword '{other}'"))),
            };
            for k in 1..=nvals {
                cmd.arg(i + k, "value")?;
            }
            if kw.text == "type/fraction" {
                let t = parse_i64(&cmd.args[i + 1])?;
                let frac = parse_f64(&cmd.args[i + 2])?;
                let seed = parse_i64(&cmd.args[i + 3])?;
                if t <= 0 || t as usize > self.world.ntypes {
                    return Err(err_at(&cmd.args[i + 1], "Invalid value in set command"));
                }
                if !(0.0..=1.0).contains(&frac) {
                    return Err(err_at(&cmd.args[i + 2], "Invalid value in set command"));
                }
                if seed <= 0 || seed > i64::from(i32::MAX) {
                    return Err(err_at(
                        &cmd.args[i + 3],
                        "Invalid random number seed in set command",
                    ));
                }
            } else if kw.text != "type" {
                for k in 1..=nvals {
                    Self::set_value(&cmd.args[i + k])?;
                }
            }
            if kw.text == "density/disc" && self.world.dimension != 2 {
                return Err(err_at(kw, "Density/disc option requires 2d simulation"));
            }
            let density_kw = kw.text == "density" || kw.text == "density/disc";
            if density_kw
                && !cmd.args[i + 1].text.starts_with("v_")
                && parse_f64(&cmd.args[i + 1])? <= 0.0
            {
                return Err(err_at(&cmd.args[i + 1], "Invalid density in set command"));
            }
            plan.push(i);
            i += 1 + nvals;
        }
        Ok(plan)
    }

    /// Apply the (validated) keyword at word `i` to the selected atoms; returns the
    /// number of settings made (`count`, the selection's size, except for type/fraction).
    fn set_keyword(
        &mut self,
        cmd: &Command,
        i: usize,
        select: &[bool],
        count: usize,
        env: &mut Env,
    ) -> Result<usize, Diagnostic> {
        let n = self.world.atoms.len();
        let kw = cmd.args[i].text.as_str();
        let vw = &cmd.args[i + 1];
        match kw {
            "property/atom" => {
                let tags = self.world.atoms.tag.clone();
                return self
                    .physics
                    .set_heat_property(&vw.text, &tags, select, &cmd.args[i + 2].text)
                    .ok_or_else(|| {
                        err_at(
                            vw,
                            "Could not identify the per-atom property you want to set",
                        )
                    });
            }
            "type" => {
                let vals: Vec<f64> = if vw.text.starts_with("v_") {
                    let v = Self::set_value(vw)?;
                    self.set_values(&v, vw, env)?
                } else {
                    vec![parse_i64(vw)? as f64; n]
                };
                for j in 0..n {
                    if select[j] {
                        let t = vals[j] as i64;
                        if t <= 0 || t as usize > self.world.ntypes {
                            return Err(err_at(vw, "Invalid value in set command"));
                        }
                        self.world.atoms.type_[j] = t as usize;
                    }
                }
            }
            "type/fraction" => {
                // each selected atom draws from a generator seeded by (seed, x):
                // RanPark::reset, then one uniform against the fraction
                let t = parse_i64(&cmd.args[i + 1])? as usize;
                let frac = parse_f64(&cmd.args[i + 2])?;
                let seed = parse_i64(&cmd.args[i + 3])? as i32;
                let mut changed = 0usize;
                for j in 0..n {
                    if !select[j] {
                        continue;
                    }
                    let mut rng = RanPark::reset(seed, self.world.atoms.x[j]);
                    if rng.uniform() > frac {
                        continue;
                    }
                    self.world.atoms.type_[j] = t;
                    changed += 1;
                }
                return Ok(changed);
            }
            "omega" => {
                let mut cols = Vec::new();
                for k in 0..3 {
                    let w = &cmd.args[i + 1 + k];
                    let v = Self::set_value(w)?;
                    cols.push(self.set_values(&v, w, env)?);
                }
                for j in 0..n {
                    if select[j] {
                        self.world.atoms.omega[j] = [cols[0][j], cols[1][j], cols[2][j]];
                    }
                }
            }
            _ => {
                let v = Self::set_value(vw)?;
                let vals = self.set_values(&v, vw, env)?;
                // LIGGGHTS: every 2-d density is a disc's
                let lig2d = self.world.liggghts_atoms && self.world.dimension == 2;
                let atoms = &mut self.world.atoms;
                for j in 0..n {
                    if select[j] {
                        set_scalar(atoms, j, kw, vals[j], vw, lig2d)?;
                    }
                }
            }
        }
        Ok(count)
    }

    /// `velocity group set vx vy vz [keywords]` and `velocity group zero linear`.
    pub(crate) fn cmd_velocity(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        self.world.domain_or_err(cmd, "Velocity")?;
        if self.world.atoms.is_empty() {
            return Err(err_at(&cmd.name, "Velocity command with no atoms existing"));
        }
        let g = cmd.arg(0, "group ID")?;
        let style = cmd.arg(1, "velocity style")?;
        let bit = self
            .world
            .group_bit(&g.text)
            .ok_or_else(|| err_at(g, "Could not find velocity group ID"))?;
        let nfixed = match style.text.as_str() {
            "set" => 3,
            "zero" => 1,
            "create" => 2,
            "scale" | "ramp" => {
                return Err(err_at(
                    style,
                    format!("velocity {} is not supported by lmp-rs yet", style.text),
                ))
            }
            _ => {
                return Err(illegal(
                    cmd,
                    style,
                    "style must be create, set, scale, ramp or zero",
                ))
            }
        };
        for k in 0..nfixed {
            cmd.arg(2 + k, "value")?;
        }
        let mut sum = false;
        let mut lattice_units = true;
        let (mut mom, mut gaussian, mut looping) = (true, false, VelocityLoop::All);
        let mut i = 2 + nfixed;
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            let v = cmd.arg(i + 1, "keyword value")?;
            match kw.text.as_str() {
                "sum" => sum = parse_yes_no(cmd, v)?,
                "units" => {
                    lattice_units = match v.text.as_str() {
                        "box" => false,
                        "lattice" => true,
                        _ => return Err(illegal(cmd, v, "units must be box or lattice")),
                    }
                }
                "mom" => mom = parse_yes_no(cmd, v)?,
                "rot" => {
                    if parse_yes_no(cmd, v)? {
                        return Err(err_at(v, "velocity rot yes is not supported by lmp-rs yet"));
                    }
                }
                "dist" => {
                    gaussian = match v.text.as_str() {
                        "uniform" => false,
                        "gaussian" => true,
                        _ => return Err(illegal(cmd, v, "dist must be uniform or gaussian")),
                    }
                }
                "loop" => {
                    looping = match v.text.as_str() {
                        "all" => VelocityLoop::All,
                        "local" => VelocityLoop::Local,
                        "geom" => VelocityLoop::Geom,
                        _ => return Err(illegal(cmd, v, "loop must be all, local or geom")),
                    }
                }
                "temp" | "bias" | "rigid" => {
                    return Err(err_at(
                        kw,
                        format!(
                            "velocity keyword {} is not supported by lmp-rs yet",
                            kw.text
                        ),
                    ))
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
            i += 2;
        }
        if style.text == "create" {
            let t_w = &cmd.args[2];
            let t_desired = parse_f64(t_w)?;
            let seed_w = &cmd.args[3];
            let seed = parse_i64(seed_w)?;
            if seed <= 0 || seed > i64::from(i32::MAX) {
                return Err(illegal(
                    cmd,
                    seed_w,
                    "seed must be a positive 32-bit integer",
                ));
            }
            return self.velocity_create(cmd, bit, t_desired, seed, mom, gaussian, looping, sum);
        }
        if style.text == "zero" {
            let what = &cmd.args[2];
            if what.text == "angular" {
                return Err(err_at(
                    what,
                    "velocity zero angular is not supported by lmp-rs yet",
                ));
            }
            if what.text != "linear" {
                return Err(illegal(cmd, what, "zero takes linear or angular"));
            }
            self.zero_momentum(bit);
            return Ok(());
        }
        self.velocity_set(cmd, bit, sum, lattice_units, env)
    }

    /// Subtract the group's centre-of-mass velocity (LAMMPS `Velocity::zero_momentum`).
    fn zero_momentum(&mut self, bit: u32) {
        let n = self.world.atoms.len();
        {
            // group->vcm: Σ v·m per component, divided by the group mass
            let a = &self.world.atoms;
            let mut p = [0.0; 3];
            let mut masstotal = 0.0;
            for j in 0..n {
                if a.mask[j] & bit != 0 {
                    masstotal += a.rmass[j];
                }
            }
            for j in 0..n {
                if a.mask[j] & bit != 0 {
                    let m = a.rmass[j];
                    p[0] += a.v[j][0] * m;
                    p[1] += a.v[j][1] * m;
                    p[2] += a.v[j][2] * m;
                }
            }
            if masstotal > 0.0 {
                p = [p[0] / masstotal, p[1] / masstotal, p[2] / masstotal];
            }
            for j in 0..n {
                if self.world.atoms.mask[j] & bit != 0 {
                    for k in 0..3 {
                        self.world.atoms.v[j][k] -= p[k];
                    }
                }
            }
        }
    }

    /// `velocity create T seed` (velocity.cpp): Park–Miller numbers per atom ID (loop
    /// all) or per local atom (loop local), scaled by 1/√m, momentum zeroed, then
    /// rescaled to T with a temperature compute over the group.
    fn velocity_create(
        &mut self,
        cmd: &Command,
        bit: u32,
        t_desired: f64,
        seed: i64,
        mom: bool,
        gaussian: bool,
        looping: VelocityLoop,
        sum: bool,
    ) -> Result<(), Diagnostic> {
        let n = self.world.atoms.len();
        let dim3 = self.world.dimension == 3;
        let hold: Vec<[f64; 3]> = self.world.atoms.v.clone();
        let mut rng = RanPark::new(seed as i32);
        let draw = |rng: &mut RanPark| -> [f64; 3] {
            if gaussian {
                [rng.gaussian(), rng.gaussian(), rng.gaussian()]
            } else {
                [
                    rng.uniform() - 0.5,
                    rng.uniform() - 0.5,
                    rng.uniform() - 0.5,
                ]
            }
        };
        let assign = |atoms: &mut crate::engine::state::system::Atoms, m: usize, r: [f64; 3]| {
            let factor = 1.0 / atoms.rmass[m].sqrt();
            atoms.v[m][0] = r[0] * factor;
            atoms.v[m][1] = r[1] * factor;
            atoms.v[m][2] = if dim3 { r[2] * factor } else { 0.0 };
        };
        if looping == VelocityLoop::Geom {
            // one generator per atom, seeded by a hash of the seed and its coordinates:
            // the same velocities whatever the atom order or the process count
            for m in 0..n {
                if self.world.atoms.mask[m] & bit != 0 {
                    let mut g = RanPark::reset(seed as i32, self.world.atoms.x[m]);
                    let r = draw(&mut g);
                    assign(&mut self.world.atoms, m, r);
                }
            }
        } else if looping == VelocityLoop::Local {
            for _ in 0..100 {
                rng.uniform();
            }
            for m in 0..n {
                if self.world.atoms.mask[m] & bit != 0 {
                    let r = draw(&mut rng);
                    assign(&mut self.world.atoms, m, r);
                }
            }
        } else {
            let maxtag = self.world.atoms.tag.iter().copied().max().unwrap_or(0);
            let mut index = vec![usize::MAX; n + 1];
            for (m, &t) in self.world.atoms.tag.iter().enumerate() {
                if t >= 1 && (t as usize) <= n {
                    index[t as usize] = m;
                }
            }
            if maxtag != n as i64 || index[1..].contains(&usize::MAX) {
                return Err(err_at(
                    &cmd.args[1],
                    "Atom IDs must be consecutive for velocity create loop all",
                ));
            }
            for id in 1..=n {
                let r = draw(&mut rng);
                let m = index[id];
                if self.world.atoms.mask[m] & bit != 0 {
                    assign(&mut self.world.atoms, m, r);
                }
            }
        }
        if mom {
            if !self.world.atoms.mask.iter().any(|&m| m & bit != 0) {
                return Err(err_at(&cmd.args[0], "Cannot zero momentum of no atoms"));
            }
            self.zero_momentum(bit);
        }
        let t = self.group_temperature(bit);
        if t == 0.0 {
            return Err(err_at(
                &cmd.args[2],
                "Attempting to rescale a 0.0 temperature",
            ));
        }
        let factor = (t_desired / t).sqrt();
        let atoms = &mut self.world.atoms;
        for m in 0..n {
            if atoms.mask[m] & bit != 0 {
                for k in 0..3 {
                    atoms.v[m][k] *= factor;
                }
                if sum {
                    for k in 0..3 {
                        atoms.v[m][k] += hold[m][k];
                    }
                }
            }
        }
        Ok(())
    }

    /// `compute temp` over a group, evaluated now.
    fn group_temperature(&self, bit: u32) -> f64 {
        let a = &self.world.atoms;
        let mut t = 0.0;
        let mut count = 0usize;
        for i in 0..a.len() {
            if a.mask[i] & bit != 0 {
                let v = a.v[i];
                t += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * a.rmass[i];
                count += 1;
            }
        }
        let dim = self.world.dimension as f64;
        let dof = dim * count as f64 - dim;
        let tfactor = if dof > 0.0 {
            self.world.units.mvv2e / (dof * self.world.units.boltz)
        } else {
            0.0
        };
        t * tfactor
    }

    fn velocity_set(
        &mut self,
        cmd: &Command,
        bit: u32,
        sum: bool,
        lattice_units: bool,
        env: &mut Env,
    ) -> Result<(), Diagnostic> {
        let n = self.world.atoms.len();
        {
            // set: constants scaled by the lattice spacing (default units lattice), NULL kept
            let mut comps: Vec<Option<Vec<f64>>> = Vec::new();
            for k in 0..3 {
                let w = &cmd.args[2 + k];
                if w.text == "NULL" {
                    comps.push(None);
                    continue;
                }
                let vals = match Self::set_value(w)? {
                    Val::Const(c) => {
                        let mut c = c;
                        if lattice_units {
                            c *= self.lattice.spacing[k];
                        }
                        if k == 2 && self.world.dimension == 2 && c != 0.0 {
                            return Err(err_at(
                                w,
                                "Cannot set non-zero z velocity for 2d simulation",
                            ));
                        }
                        vec![c; n]
                    }
                    Val::Var(name) => {
                        if k == 2 && self.world.dimension == 2 {
                            return Err(err_at(
                                w,
                                "Cannot set variable z velocity for 2d simulation",
                            ));
                        }
                        if !env.vars.exists(&name) {
                            return Err(err_at(w, "Variable name for velocity set does not exist"));
                        }
                        self.set_values(&Val::Var(name), w, env)?
                    }
                };
                comps.push(Some(vals));
            }
            for j in 0..n {
                if self.world.atoms.mask[j] & bit == 0 {
                    continue;
                }
                for (k, c) in comps.iter().enumerate() {
                    if let Some(vals) = c {
                        if sum {
                            self.world.atoms.v[j][k] += vals[j];
                        } else {
                            self.world.atoms.v[j][k] = vals[j];
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// One atom's value of a one-value `set` keyword (x ... omegaz, mass, diameter, density).
fn set_scalar(
    atoms: &mut Atoms,
    j: usize,
    kw: &str,
    d: f64,
    vw: &Word,
    lig2d: bool,
) -> Result<(), Diagnostic> {
    match kw {
        "x" => atoms.x[j][0] = d,
        "y" => atoms.x[j][1] = d,
        "z" => atoms.x[j][2] = d,
        "vx" => atoms.v[j][0] = d,
        "vy" => atoms.v[j][1] = d,
        "vz" => atoms.v[j][2] = d,
        // LIGGGHTS spells `omega` per component
        "omegax" => atoms.omega[j][0] = d,
        "omegay" => atoms.omega[j][1] = d,
        "omegaz" => atoms.omega[j][2] = d,
        "mass" => {
            if d <= 0.0 {
                return Err(err_at(vw, "Invalid mass in set command"));
            }
            atoms.rmass[j] = d;
        }
        "diameter" => {
            if d < 0.0 {
                return Err(err_at(vw, "Invalid diameter in set command"));
            }
            atoms.radius[j] = 0.5 * d;
        }
        "density" | "density/disc" => {
            if d <= 0.0 {
                return Err(err_at(vw, "Invalid density in set command"));
            }
            let r = atoms.radius[j];
            atoms.rmass[j] = if r > 0.0 {
                if kw == "density/disc" || lig2d {
                    std::f64::consts::PI * r * r * d
                } else {
                    4.0 * std::f64::consts::PI / 3.0 * r * r * r * d
                }
            } else {
                d
            };
        }
        _ => {}
    }
    Ok(())
}

/// `velocity create ... loop all|local|geom`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum VelocityLoop {
    All,
    Local,
    Geom,
}
