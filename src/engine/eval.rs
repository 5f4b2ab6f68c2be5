//! The engine as the interpreter's [`EvalContext`]: what variables read from the
//! simulation (computes, fixes, atoms, groups, regions, special functions).
//!
//! The `Result<_, EvalError>` here is the trait's (defined by the script front end); the
//! interpreter places the message on the variable's word.

use super::state::atomfield;
use super::{setup, Engine};
use crate::script::vars::context::EvalContext;
use crate::script::vars::EvalError;

impl Engine {
    /// Computes and fix values are out of reach of a variable a fix evaluates mid-step
    /// (the physics is moved out then): an error rather than stale or empty values.
    fn no_fix_vars_reference(&self, kind: &str, id: &str) -> Result<(), EvalError> {
        if self.in_fix_vars {
            return Err(format!(
                "A variable evaluated by a fix during a run cannot read {kind} {id} in lmp-rs yet"
            )
            .into());
        }
        Ok(())
    }

    /// `gmask(g)`, `rmask(r)`, `grmask(g,r)`: 1 for atoms in the group / region.
    fn mask_vector(&self, func: &str, inner: &str) -> Result<Vec<f64>, EvalError> {
        let parts: Vec<&str> = inner.split(',').map(str::trim).collect();
        let group_of = |g: &str| {
            self.world
                .group_bit(g)
                .ok_or_else(|| format!("Group ID '{g}' in variable formula does not exist"))
        };
        let region_of = |r: &str| {
            self.regions
                .iter()
                .find(|x| x.id == r)
                .ok_or_else(|| format!("Region ID '{r}' in variable formula does not exist"))
        };
        let a = &self.world.atoms;
        let n = a.len();
        let bad = || format!("Invalid special function {}) in variable formula", func);
        Ok(match (func, parts.as_slice()) {
            ("gmask(", [g]) => {
                let bit = group_of(g)?;
                (0..n)
                    .map(|i| if a.mask[i] & bit != 0 { 1.0 } else { 0.0 })
                    .collect()
            }
            ("rmask(", [r]) => {
                let reg = region_of(r)?;
                (0..n)
                    .map(|i| if reg.matches(a.x[i]) { 1.0 } else { 0.0 })
                    .collect()
            }
            ("grmask(", [g, r]) => {
                let bit = group_of(g)?;
                let reg = region_of(r)?;
                (0..n)
                    .map(|i| {
                        if a.mask[i] & bit != 0 && reg.matches(a.x[i]) {
                            1.0
                        } else {
                            0.0
                        }
                    })
                    .collect()
            }
            _ => return Err(bad().into()),
        })
    }

    /// `sum()`, `min()`, `max()`, `ave()`, `trap()`, `slope()` of a compute's global vector.
    fn reduce_vector(&mut self, func: &str, args: &[&str]) -> Result<f64, EvalError> {
        let arg = match args {
            [a] => *a,
            _ => return Err("Invalid special function in variable formula".into()),
        };
        let Some((kind, id, idx)) = setup::args::split_reference(arg) else {
            return Err("Invalid special function in variable formula".into());
        };
        match kind {
            'c' => {}
            'f' => {
                return Err(if self.physics.has_fix(id) {
                    format!("Special function {func}() of fix values is not supported by lmp-rs yet")
                } else {
                    format!("Invalid fix ID '{id}' in variable formula")
                }
                .into())
            }
            _ => return Err(format!("Special function {func}() of vector-style variables is not supported by lmp-rs yet").into()),
        }
        let ci = self
            .find_compute(id)
            .ok_or_else(|| format!("Invalid compute ID '{id}' in variable formula"))?;
        let nvec = self.computes[ci].vector_len();
        if idx != Ok(0) || nvec == 0 {
            return Err("Mismatched compute in variable formula".into());
        }
        if !self.in_run && !self.dry_run && self.computes[ci].invoked != Some(self.world.ntimestep)
        {
            return Err("Compute used in variable between runs is not current".into());
        }
        let mut vec = Vec::with_capacity(nvec);
        for k in 1..=nvec {
            vec.push(
                self.compute_vector(ci, k, None)
                    .map_err(|d| EvalError::new(d.message))?,
            );
        }
        let big = 1.0e20;
        let mut value: f64 = match func {
            "min" => big,
            "max" => -big,
            _ => 0.0,
        };
        let (mut sx, mut sy, mut sxx, mut sxy) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for (i, &v) in vec.iter().enumerate() {
            match func {
                "min" => value = value.min(v),
                "max" => value = value.max(v),
                "slope" => {
                    let x = i as f64;
                    sx += x;
                    sy += v;
                    sxx += x * x;
                    sxy += x * v;
                }
                _ => value += v,
            }
        }
        let n = nvec as f64;
        Ok(match func {
            "trap" => value - (0.5 * vec[0] + 0.5 * vec[nvec - 1]),
            "ave" => value / n,
            "slope" => {
                let den = n * sxx - sx * sx;
                if den != 0.0 {
                    (n * sxy - sx * sy) / den
                } else {
                    big
                }
            }
            _ => value,
        })
    }
}

impl EvalContext for Engine {
    fn box_exists(&self) -> bool {
        self.world.domain.is_some()
    }

    fn run_window(&mut self) -> Option<(i64, i64, f64)> {
        // LAMMPS's ramp(), vdisplace(), swiggle() and cwiggle() count from beginstep to
        // endstep (the run's start/stop), and exist only during a run
        self.in_run
            .then_some((self.beginstep, self.endstep, self.world.dt))
    }

    fn special_function(&mut self, func: &str, args: &[&str]) -> Result<f64, EvalError> {
        match func {
            "is_defined" => {
                let (category, name) = match args {
                    [c, n] => (*c, *n),
                    _ => return Err("Invalid is_defined() function in variable formula".into()),
                };
                let yes = match category {
                    "compute" => self.find_compute(name).is_some(),
                    "dump" => self.dumps.iter().any(|d| d.id == name),
                    "fix" => self.fix_exists(name),
                    "group" => self.group_index(name).is_some(),
                    "region" => self.regions.iter().any(|r| r.id == name),
                    _ => {
                        return Err(
                            format!("Unknown category for info is_defined(): {category}").into(),
                        )
                    }
                };
                Ok(if yes { 1.0 } else { 0.0 })
            }
            "sum" | "min" | "max" | "ave" | "trap" | "slope" => self.reduce_vector(func, args),
            _ => Err(format!("Special function {func}() is not supported by lmp-rs yet").into()),
        }
    }

    fn thermo_keyword(&mut self, name: &str) -> Option<Result<f64, EvalError>> {
        self.thermo_keyword_value(name)
            .map(|r| r.map_err(|d| EvalError::new(d.message)))
    }

    fn compute_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        self.no_fix_vars_reference("compute", id)?;
        if self.world.domain.is_none() {
            return Err("Variable evaluation before simulation box is defined".into());
        }
        let ci = self
            .find_compute(id)
            .ok_or_else(|| format!("Invalid compute ID '{id}' in variable formula"))?;
        let c = &self.computes[ci];
        let stale = !self.in_run && c.invoked != Some(self.world.ntimestep) && !self.dry_run;
        // c_ID[i] of a per-atom vector and c_ID[i][j] of a per-atom array name atom i
        let peratom = match (c.vector_len(), c.peratom_cols(), i, j) {
            (0, Some(0), i, 0) if i > 0 => Some(0),
            (_, Some(n), i, j) if n > 0 && i > 0 && j > 0 => {
                if j > n {
                    return Err("Variable formula compute array is accessed out-of-range".into());
                }
                Some(j)
            }
            _ => None,
        };
        if stale {
            return Err("Compute used in variable between runs is not current".into());
        }
        if let Some(col) = peratom {
            if !self.world.atom_map {
                return Err("Indexed per-atom vector in variable formula without atom map".into());
            }
            let maxtag = self.world.atoms.tag.iter().copied().max().unwrap_or(0);
            if i as i64 > maxtag {
                return Err("Variable atom ID is too large".into());
            }
            let values = self
                .compute_peratom(ci, col, None)
                .map_err(|d| EvalError::new(d.message))?;
            let local = self.world.atoms.tag.iter().position(|&t| t == i as i64);
            return Ok(local.and_then(|k| values.get(k).copied()).unwrap_or(0.0));
        }
        if j != 0 {
            return Err(format!(
                "Mismatched compute in variable formula: {id} has no global array"
            )
            .into());
        }
        if i == 0 {
            if !self.computes[ci].has_scalar() {
                return Err(
                    format!("Mismatched compute in variable formula: {id} has no scalar").into(),
                );
            }
            self.compute_scalar(ci, None)
                .map_err(|d| EvalError::new(d.message))
        } else {
            if self.computes[ci].vector_len() == 0 {
                return Err(
                    format!("Mismatched compute in variable formula: {id} has no vector").into(),
                );
            }
            self.compute_vector(ci, i, None)
                .map_err(|d| EvalError::new(d.message))
        }
    }

    fn fix_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        self.no_fix_vars_reference("fix", id)?;
        // LAMMPS variable.cpp's f_ID rules; every fix here has global_freq 1, so values
        // are current at any step, and between runs they are those of the last step
        if self.world.domain.is_none() {
            return Err("Variable evaluation before simulation box is defined".into());
        }
        if !self.fix_exists(id) {
            return Err(format!("Invalid fix ID '{id}' in variable formula").into());
        }
        // fix ave/time has values only every Nfreq steps
        if self.in_run && self.world.ntimestep % self.fix_global_freq(id) != 0 {
            return Err("Fix in variable not computed at a compatible time".into());
        }
        if let Some(a) = self.find_ave_chunk(id) {
            let ci = self.find_compute(&a.chunk).ok_or_else(|| {
                EvalError::from("Chunk/atom compute does not exist for fix ave/chunk")
            })?;
            let chunk = self
                .chunk_state(ci)
                .map_err(|d| EvalError::new(d.message))?;
            return match (i, j) {
                (0, 0) => Err("Variable formula fix array is accessed out-of-range".into()),
                (_, 0) => Err("Mismatched fix in variable formula".into()),
                (_, j) if j > a.array_cols(chunk) => {
                    Err("Variable formula fix array is accessed out-of-range".into())
                }
                (i, j) => Ok(a.array(i, j, chunk)),
            };
        }
        let nvec = self.fix_vector_len(id);
        match (i, j) {
            (0, 0) if self.fix_value(id, 0).is_ok() => {
                self.fix_value(id, 0).map_err(|d| EvalError::new(d.message))
            }
            (0, 0) if nvec > 0 => Err("Fix global vector in equal-style variable formula".into()),
            (i, 0) if i > 0 && nvec > 0 => {
                if i > nvec {
                    return Err("Variable formula fix vector is accessed out-of-range".into());
                }
                self.fix_value(id, i).map_err(|d| EvalError::new(d.message))
            }
            _ => Err("Mismatched fix in variable formula".into()),
        }
    }

    fn atom_value(&mut self, name: &str, id: i64) -> Result<f64, EvalError> {
        if self.world.domain.is_none() {
            return Err("Variable evaluation before simulation box is defined".into());
        }
        if !self.world.atom_map {
            return Err(format!(
                "Indexed per-atom vector {name} in variable formula without atom map"
            )
            .into());
        }
        let field = atomfield::AtomField::parse(name)
            .filter(|f| {
                !matches!(
                    f,
                    atomfield::AtomField::Radius
                        | atomfield::AtomField::Diameter
                        | atomfield::AtomField::Xu(_)
                        | atomfield::AtomField::Image(_)
                        | atomfield::AtomField::Omega(_)
                        | atomfield::AtomField::Torque(_)
                )
            })
            .ok_or_else(|| format!("Invalid atom vector {name} in variable formula"))?;
        let i = self
            .world
            .atoms
            .tag
            .iter()
            .position(|&t| t == id)
            .ok_or_else(|| format!("Variable atom ID {id} is out of range"))?;
        Ok(field.value(&self.world, i))
    }

    fn per_atom(&mut self, name: &str) -> Option<Result<Vec<f64>, EvalError>> {
        if let Some(inner) = ["gmask(", "rmask(", "grmask("].iter().find_map(|p| {
            name.strip_prefix(p)
                .and_then(|r| r.strip_suffix(')'))
                .map(|r| (*p, r))
        }) {
            return Some(self.mask_vector(inner.0, inner.1));
        }
        if let Some(f) = atomfield::AtomField::parse(name) {
            let allowed = matches!(
                f,
                atomfield::AtomField::Id
                    | atomfield::AtomField::Type
                    | atomfield::AtomField::Mass
                    | atomfield::AtomField::X(_)
                    | atomfield::AtomField::V(_)
                    | atomfield::AtomField::F(_)
            );
            if !allowed {
                return None;
            }
            let n = self.world.atoms.len();
            return Some(Ok((0..n).map(|i| f.value(&self.world, i)).collect()));
        }
        match setup::args::split_reference(name) {
            Some(('c', id, idx)) => {
                // property/atom reads only the atoms, so it is in reach mid-step (a dynamic
                // group's variable); uncached, as the atoms change later in the step
                let pure = self
                    .find_compute(id)
                    .is_some_and(|ci| self.computes[ci].style.reads_only_atoms());
                if !pure {
                    if let Err(e) = self.no_fix_vars_reference("compute", id) {
                        return Some(Err(e));
                    }
                }
                let ci = self.find_compute(id)?;
                self.computes[ci].peratom_cols()?;
                let idx = match idx {
                    Ok(v) => v,
                    Err(()) => {
                        return Some(Err(
                            format!("Invalid reference {name} in variable formula").into()
                        ))
                    }
                };
                if self.in_fix_vars {
                    return Some(
                        self.compute_peratom_raw(ci, idx, None)
                            .map_err(|d| EvalError::new(d.message)),
                    );
                }
                Some(
                    self.compute_peratom(ci, idx, None)
                        .map_err(|d| EvalError::new(d.message)),
                )
            }
            Some(('f', id, _)) => {
                if self.physics.has_fix(id) {
                    Some(Err(format!(
                        "Per-atom fix {id} values in variables are not supported by lmp-rs yet"
                    )
                    .into()))
                } else {
                    None
                }
            }
            _ => None,
        }
    }

    fn nlocal(&self) -> usize {
        self.world.atoms.len()
    }

    fn group_function(&mut self, func: &str, group: &str, args: &[&str]) -> Result<f64, EvalError> {
        if self.world.domain.is_none() {
            return Err(format!(
                "Group function {func}() in variable formula before simulation box is defined"
            )
            .into());
        }
        let bit = self
            .world
            .group_bit(group)
            .ok_or_else(|| format!("Group ID '{group}' in variable formula does not exist"))?;
        let a = &self.world.atoms;
        let members: Vec<usize> = (0..a.len()).filter(|&i| a.mask[i] & bit != 0).collect();
        let masstotal: f64 = {
            let mut m = 0.0;
            for &i in &members {
                m += a.rmass[i];
            }
            m
        };
        let axis = |s: &str| match s {
            "x" => Ok::<_, EvalError>(0),
            "y" => Ok(1),
            "z" => Ok(2),
            _ => Err(
                format!("Invalid group function {func}() argument '{s}' in variable formula")
                    .into(),
            ),
        };
        match func {
            "count" => Ok(members.len() as f64),
            "mass" => Ok(masstotal),
            "xcm" | "vcm" | "fcm" => {
                let k = axis(args.first().copied().unwrap_or(""))?;
                let mut s = 0.0;
                match func {
                    "xcm" => {
                        // group->xcm unwraps positions with image flags
                        let d = self.world.domain.as_ref().ok_or("no box")?;
                        for &i in &members {
                            let x = a.x[i][k] + a.image[i][k] as f64 * d.len(k);
                            s += x * a.rmass[i];
                        }
                        if masstotal > 0.0 {
                            s /= masstotal;
                        }
                    }
                    "vcm" => {
                        for &i in &members {
                            s += a.v[i][k] * a.rmass[i];
                        }
                        if masstotal > 0.0 {
                            s /= masstotal;
                        }
                    }
                    _ => {
                        for &i in &members {
                            s += a.f[i][k];
                        }
                    }
                }
                Ok(s)
            }
            "bound" => {
                let which = args.first().copied().unwrap_or("");
                let (k, lo) = match which {
                    "xmin" => (0, true),
                    "xmax" => (0, false),
                    "ymin" => (1, true),
                    "ymax" => (1, false),
                    "zmin" => (2, true),
                    "zmax" => (2, false),
                    _ => {
                        return Err(
                            format!("Invalid group function bound() argument '{which}'").into()
                        )
                    }
                };
                // group->bounds starts from ±BIG (1e20)
                let mut v: f64 = if lo { 1.0e20 } else { -1.0e20 };
                for &i in &members {
                    let x = a.x[i][k];
                    if lo {
                        v = v.min(x);
                    } else {
                        v = v.max(x);
                    }
                }
                Ok(v)
            }
            _ => Err(format!("Group function {func}() is not supported by lmp-rs yet").into()),
        }
    }
}
