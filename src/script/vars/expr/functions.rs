//! Math, group, special and time functions of formulas.

use super::*;

impl Evaluator<'_> {
    pub(super) fn function(&mut self, word: &str, contents: &str) -> Result<Value, EvalError> {
        if MATH_FUNCTIONS.contains(&word) {
            return self.math_function(word, contents);
        }
        if GROUP_FUNCTIONS.contains(&word) {
            let parts = split_args(contents)?;
            let (group, rest) = parts.split_first().ok_or_else(syntax)?;
            if !self.ctx.box_exists() {
                return group_function_before_box(word, group, rest).map(Value::Scalar);
            }
            return self
                .ctx
                .group_function(word, group, rest)
                .map(Value::Scalar);
        }
        if matches!(word, "gmask" | "rmask" | "grmask") {
            // Per-atom masks: the resolver provides them as `gmask(group)` etc.
            if self.mode == Mode::Equal {
                let mut cap = word.to_string();
                cap[..1].make_ascii_uppercase();
                return Err(format!("{cap} function in equal-style variable formula").into());
            }
            let parts = split_args(contents)?;
            let name = format!("{word}({})", parts.join(","));
            return match self.ctx.per_atom(&name) {
                Some(r) => r.map(Value::PerAtom),
                None => {
                    Err(format!("Invalid special function {word}() in variable formula").into())
                }
            };
        }
        if SPECIAL_FUNCTIONS.contains(&word) {
            let parts = split_args(contents)?;
            return self.special_function(word, &parts).map(Value::Scalar);
        }
        Err(format!("Invalid math/group/special function '{word}()'in variable formula").into())
    }

    fn special_function(&mut self, word: &str, parts: &[&str]) -> Result<f64, EvalError> {
        match word {
            "is_file" => {
                if parts.len() != 1 {
                    return Err("Invalid is_file() function in variable formula".into());
                }
                Ok(truth(std::fs::File::open(parts[0]).is_ok()))
            }
            "is_defined" => {
                if parts.len() != 2 {
                    return Err("Invalid is_defined() function in variable formula".into());
                }
                let (category, name) = (parts[0], parts[1]);
                match category {
                    "variable" => Ok(truth(self.vars.exists(name))),
                    "compute" | "dump" | "fix" | "group" | "region" if !self.ctx.box_exists() => {
                        // Before the box only group `all` exists.
                        Ok(truth(category == "group" && name == "all"))
                    }
                    "compute" | "dump" | "fix" | "group" | "region" => {
                        self.ctx.special_function(word, parts)
                    }
                    _ => Err(format!("Unknown category for info is_defined(): {category}").into()),
                }
            }
            "sum" | "min" | "max" | "ave" | "trap" | "slope" if !self.ctx.box_exists() => {
                // No compute or fix exists before the box.
                let arg = parts.first().copied().unwrap_or("");
                let id = arg.split('[').next().unwrap_or("");
                if parts.len() != 1 {
                    Err("Invalid special function in variable formula".into())
                } else if let Some(c) = id.strip_prefix("c_") {
                    Err(format!("Invalid compute ID '{c}' in variable formula").into())
                } else if let Some(f) = id.strip_prefix("f_") {
                    Err(format!("Invalid fix ID '{f}' in variable formula").into())
                } else {
                    self.ctx.special_function(word, parts)
                }
            }
            _ => self.ctx.special_function(word, parts),
        }
    }

    fn math_function(&mut self, word: &str, contents: &str) -> Result<Value, EvalError> {
        let parts = split_args(contents)?;
        let mut vals = Vec::with_capacity(parts.len());
        for p in &parts {
            vals.push(self.eval(p)?);
        }
        let want = match word {
            "atan2" | "ramp" | "stagger" | "vdisplace" => 2,
            "random" | "normal" | "logfreq" | "logfreq2" | "logfreq3" | "stride" | "swiggle"
            | "cwiggle" => 3,
            "stride2" => 6,
            _ => 1,
        };
        if vals.len() != want {
            return Err("Invalid math function in variable formula".into());
        }
        let one = |v: Value, f: fn(f64) -> Result<f64, EvalError>| map_value(v, f);
        let mut it = vals.into_iter();
        let mut next = || it.next().unwrap_or(Value::Scalar(0.0));
        match word {
            "sqrt" => one(next(), |x| {
                if x < 0.0 {
                    Err("Sqrt of negative value in variable formula".into())
                } else {
                    Ok(x.sqrt())
                }
            }),
            "exp" => one(next(), |x| Ok(x.exp())),
            "ln" | "log" => {
                let ten = word == "log";
                map_value(next(), |x| {
                    if x <= 0.0 {
                        Err("Log of zero/negative value in variable formula".into())
                    } else if ten {
                        Ok(x.log10())
                    } else {
                        Ok(x.ln())
                    }
                })
            }
            "abs" => one(next(), |x| Ok(x.abs())),
            "sin" => one(next(), |x| Ok(x.sin())),
            "cos" => one(next(), |x| Ok(x.cos())),
            "tan" => one(next(), |x| Ok(x.tan())),
            "asin" => one(next(), |x| {
                if !(-1.0..=1.0).contains(&x) {
                    Err("Arcsin of invalid value in variable formula".into())
                } else {
                    Ok(x.asin())
                }
            }),
            "acos" => one(next(), |x| {
                if !(-1.0..=1.0).contains(&x) {
                    Err("Arccos of invalid value in variable formula".into())
                } else {
                    Ok(x.acos())
                }
            }),
            "atan" => one(next(), |x| Ok(x.atan())),
            "atan2" => {
                let y = next();
                zip_values(y, next(), |a, b| Ok(a.atan2(b)))
            }
            "ceil" => one(next(), |x| Ok(x.ceil())),
            "floor" => one(next(), |x| Ok(x.floor())),
            "round" => one(next(), |x| {
                Ok(if x - x.floor() >= 0.5 {
                    x.ceil()
                } else {
                    x.floor()
                })
            }),
            "random" | "normal" => {
                if self.mode == Mode::Atom {
                    return Err(format!(
                        "{word}() in an atom-style variable is not supported by lmp-rs"
                    )
                    .into());
                }
                let lo = next().scalar()?;
                let hi = next().scalar()?;
                let seed = next().scalar()?;
                if word == "normal" && hi < 0.0 {
                    return Err("Invalid math function in variable formula".into());
                }
                let rng = self.vars.random_equal(seed as i32)?;
                Ok(Value::Scalar(if word == "random" {
                    rng.uniform() * (hi - lo) + lo
                } else {
                    lo + hi * rng.gaussian()
                }))
            }
            _ => {
                let mut xs = Vec::with_capacity(want);
                for _ in 0..want {
                    xs.push(next().scalar()?);
                }
                self.time_function(word, &xs).map(Value::Scalar)
            }
        }
    }

    /// The functions of the current timestep (ramp, stagger, logfreq, stride, wiggles).
    fn time_function(&mut self, word: &str, x: &[f64]) -> Result<f64, EvalError> {
        let bad = || Err::<f64, EvalError>("Invalid math function in variable formula".into());
        let arg = |k: usize| x.get(k).copied().unwrap_or(0.0);
        let step = match self.ctx.thermo_keyword("step") {
            Some(Ok(s)) => s as i64,
            _ => 0,
        };
        let in_run = |ev: &mut Self, name: &str| {
            ev.ctx
                .run_window()
                .ok_or_else(|| format!("Cannot use {name} in variable formula between runs"))
        };
        match word {
            "ramp" => {
                let (begin, end, _) = in_run(self, "ramp")?;
                let mut delta = (step - begin) as f64;
                if delta != 0.0 {
                    delta /= (end - begin) as f64;
                }
                Ok(arg(0) + delta * (arg(1) - arg(0)))
            }
            "stagger" | "logfreq" | "logfreq2" | "logfreq3" | "stride" | "stride2" => {
                step_sequence(word, x, step)
            }
            "vdisplace" => {
                let (begin, _, dt) = in_run(self, "vdisplace")?;
                Ok(arg(0) + arg(1) * (step - begin) as f64 * dt)
            }
            "swiggle" | "cwiggle" => {
                let (begin, _, dt) = in_run(self, word)?;
                if arg(2) == 0.0 {
                    return bad();
                }
                let omega = 2.0 * std::f64::consts::PI / arg(2);
                let t = omega * (step - begin) as f64 * dt;
                Ok(if word == "swiggle" {
                    arg(0) + arg(1) * t.sin()
                } else {
                    arg(0) + arg(1) * (1.0 - t.cos())
                })
            }
            _ => Err(
                format!("Invalid math/group/special function '{word}()'in variable formula").into(),
            ),
        }
    }
}

/// The step-sequence functions (`stagger`, `logfreq*`, `stride*`): the next step of the
/// sequence at or after `step`.
fn step_sequence(word: &str, x: &[f64], step: i64) -> Result<f64, EvalError> {
    let bad = || Err::<f64, EvalError>("Invalid math function in variable formula".into());
    let arg = |k: usize| x.get(k).copied().unwrap_or(0.0);
    let ia = |k: usize| arg(k) as i64;
    match word {
        "stagger" => {
            let (a, b) = (ia(0), ia(1));
            if a <= 0 || b <= 0 || a <= b {
                return bad();
            }
            let lower = step / a * a;
            Ok(if step - lower < b {
                lower + b
            } else {
                lower + a
            } as f64)
        }
        "logfreq" => {
            let (a, b, c) = (ia(0), ia(1), ia(2));
            if a <= 0 || b <= 0 || c <= 0 || b >= c {
                return bad();
            }
            if step < a {
                return Ok(a as f64);
            }
            let mut lower = a;
            while step >= c.saturating_mul(lower) {
                lower = lower.saturating_mul(c);
            }
            let multiple = step / lower;
            Ok(if multiple < b {
                (multiple + 1) * lower
            } else {
                lower * c
            } as f64)
        }
        "logfreq2" => {
            let (a, b, c) = (ia(0), ia(1), ia(2));
            if a <= 0 || b <= 0 || c <= 0 {
                return bad();
            }
            if step < a {
                return Ok(a as f64);
            }
            let mut value = a as f64;
            let mut delta = a as f64 * (c as f64 - 1.0) / b as f64;
            let mut count = 0i64;
            while step as f64 >= value {
                value += delta;
                count += 1;
                if count % b == 0 {
                    delta *= c as f64;
                }
                if count > 10_000_000 {
                    return bad();
                }
            }
            Ok(value.ceil())
        }
        "logfreq3" => {
            let (a, b, c) = (ia(0), ia(1), ia(2));
            if a <= 0 || b <= 1 || c <= 0 || c - a + 1 < b {
                return bad();
            }
            // LAMMPS runs the loop below and then reports this; the loop has no
            // effect, so report it first (a huge step would loop for ages).
            if step > c {
                return Err("Calls to variable exceeded limit".into());
            }
            let mut value = a as f64;
            if step >= a {
                let mut logsp = a as f64;
                let factor = (c as f64 / a as f64).powf(1.0 / (b - 1) as f64);
                let mut linsp = a;
                while step as f64 >= value {
                    logsp *= factor;
                    linsp += 1;
                    value = if linsp as f64 > logsp {
                        linsp as f64
                    } else {
                        logsp.ceil() - ((logsp.ceil() as i64 - 1) / c) as f64
                    };
                }
            }
            Ok(value)
        }
        "stride" => {
            let (a, b, c) = (ia(0), ia(1), ia(2));
            if a < 0 || b < 0 || c <= 0 || a > b {
                return bad();
            }
            Ok(if step < a {
                a as f64
            } else if step < b {
                let v = a + (step - a) / c * c + c;
                if v > b {
                    i64::MAX as f64
                } else {
                    v as f64
                }
            } else {
                i64::MAX as f64
            })
        }
        "stride2" => {
            let v: Vec<i64> = (0..6).map(ia).collect();
            let (a, b, c, d, e, f) = (v[0], v[1], v[2], v[3], v[4], v[5]);
            if a < 0 || b < 0 || c <= 0 || a > b || d < 0 || e < 0 || f <= 0 || d > e {
                return bad();
            }
            if d < a || e > b {
                return bad();
            }
            let istep = if step < a {
                a
            } else if step < b {
                if step < d || step > e {
                    let mut s = a + (step - a) / c * c + c;
                    if step < d && s > d {
                        s = d;
                    }
                    s
                } else {
                    let mut s = d + (step - d) / f * f + f;
                    if s > e {
                        s = a + (e - a) / c * c + c;
                        if s > b {
                            s = i64::MAX;
                        }
                    }
                    s
                }
            } else {
                i64::MAX
            };
            Ok(istep as f64)
        }
        _ => bad(),
    }
}

/// Group functions before the box exists, as LAMMPS answers them: only group `all`
/// exists, it is empty (sums 0, `bound()` gives +-1e20), and no region exists yet.
fn group_function_before_box(func: &str, group: &str, args: &[&str]) -> Result<f64, EvalError> {
    if group != "all" {
        return Err(format!("Group ID '{group}' in variable formula does not exist").into());
    }
    let bad = || Err::<f64, EvalError>("Invalid group function in variable formula".into());
    let (keyword, extra): (Option<&str>, &[&str]) = match func {
        "count" | "mass" | "charge" | "ke" | "gyration" => (None, args),
        _ => match args.split_first() {
            Some((k, rest)) => (Some(*k), rest),
            None => return bad(),
        },
    };
    if extra.len() > 1 {
        return bad();
    }
    if let Some(r) = extra.first() {
        return Err(format!("Region ID '{r}' in variable formula does not exist").into());
    }
    let Some(k) = keyword else { return Ok(0.0) };
    let valid = match func {
        "bound" => ["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"].contains(&k),
        "inertia" => ["xx", "yy", "zz", "xy", "yz", "xz"].contains(&k),
        _ => ["x", "y", "z"].contains(&k),
    };
    if !valid {
        return bad();
    }
    Ok(match (func, k.ends_with("min")) {
        ("bound", true) => 1e20,
        ("bound", false) => -1e20,
        _ => 0.0,
    })
}

/// The value of atom `id` in a per-atom vector (LAMMPS's `v_name[id]`).
pub(super) fn pick_atom(
    values: Vec<f64>,
    ids: Option<Result<Vec<f64>, EvalError>>,
    id: i64,
) -> Result<f64, EvalError> {
    let ids = match ids {
        Some(r) => r?,
        None => return Err("Variable evaluation before simulation box is defined".into()),
    };
    ids.iter()
        .position(|&x| x as i64 == id)
        .and_then(|k| values.get(k).copied())
        .ok_or_else(|| "Variable atom ID is too large".into())
}
