//! `thermo N`, `thermo_style one|custom ...` and `thermo_modify ...`.

use crate::registry::{e, Entry, Kind::*, Support::*};

/// Support rows of the thermo commands.
pub(crate) const REGISTRY: &[Entry] = &[
    e("thermo", Command, Full, ""),
    e(
        "thermo_style",
        Command,
        Partial,
        "one, custom; multi/yaml refused",
    ),
    e(
        "thermo_modify",
        Command,
        Partial,
        "norm, format, lost, flush, temp; press refused",
    ),
];

use super::{Lost, Thermo, ThermoField, ThermoValue, VType, KEYWORDS, UNSUPPORTED};
use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal, parse_i64, parse_yes_no, split_reference};
use crate::engine::Engine;
use crate::io::printf::{c_format, FmtArg};
use crate::script::command::{Command, Word};

impl Engine {
    /// `thermo N`.
    pub(crate) fn cmd_thermo(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let w = cmd.arg(0, "thermo frequency")?;
        if w.text.starts_with("v_") {
            return Err(err_at(
                w,
                "thermo with a variable frequency is not supported by lmp-rs yet",
            ));
        }
        let n = parse_i64(w)?;
        if n < 0 {
            return Err(illegal(cmd, w, "frequency must be >= 0"));
        }
        if let Some(extra) = cmd.args.get(1) {
            return Err(illegal(cmd, extra, "unexpected argument"));
        }
        self.thermo_every = n;
        Ok(())
    }

    /// `thermo_style one|custom ...`.
    pub(crate) fn cmd_thermo_style(
        &mut self,
        cmd: &Command,
        env: &mut crate::script::command::Env,
    ) -> Result<(), Diagnostic> {
        let style = cmd.arg(0, "thermo style")?;
        self.world.domain_or_err(cmd, "Thermo_style")?;
        if self.thermo_modified {
            env.out.message(
                "WARNING: New thermo_style command, previous thermo_modify settings will be lost",
            );
        }
        self.thermo_modified = false;
        self.thermo_temp_id = "thermo_temp".to_string();
        match style.text.as_str() {
            "one" => {
                if let Some(extra) = cmd.args.get(1) {
                    return Err(illegal(cmd, extra, "unexpected argument"));
                }
                self.thermo = Thermo::one();
                Ok(())
            }
            "multi" | "yaml" => Err(err_at(
                style,
                format!("thermo_style {} is not supported by lmp-rs yet", style.text),
            )),
            "custom" => {
                if cmd.args.len() < 2 {
                    return Err(illegal(cmd, style, "custom needs at least one keyword"));
                }
                let mut fields = Vec::new();
                let words = self.expand_wildcards(&cmd.args[1..], true)?;
                for w in &words {
                    let f = self.parse_thermo_field(w, &env.vars)?;
                    fields.push(f);
                }
                self.thermo = Thermo::with_fields(fields);
                Ok(())
            }
            _ => Err(illegal(cmd, style, "style must be one or custom")),
        }
    }

    fn parse_thermo_field(
        &self,
        w: &crate::script::command::Word,
        vars: &crate::script::vars::variables::Variables,
    ) -> Result<ThermoField, Diagnostic> {
        let t = w.text.as_str();
        if let Some((k, h, ty)) = KEYWORDS.iter().find(|e| e.0 == t).copied() {
            return Ok(ThermoField {
                header: h.into(),
                value: ThermoValue::Keyword(k),
                vtype: ty,
            });
        }
        if UNSUPPORTED.contains(&t) {
            return Err(err_at(
                w,
                format!("Thermo keyword {t} is not supported by lmp-rs yet"),
            ));
        }
        if t.contains('*') {
            return Err(err_at(
                w,
                format!("Unknown keyword '{t}' in thermo_style custom command"),
            ));
        }
        match split_reference(t) {
            Some((kind, id, idx)) => {
                if t.contains("][") {
                    return self.thermo_array_field(w, kind, id, vars);
                }
                let idx = idx.map_err(|_| {
                    err_at(
                        w,
                        format!("Unknown keyword '{t}' in thermo_style custom command"),
                    )
                })?;
                let value = match kind {
                    'c' => {
                        let ci = self
                            .find_compute(id)
                            .ok_or_else(|| err_at(w, "Could not find thermo custom compute ID"))?;
                        let c = &self.computes[ci];
                        if idx == 0 && !c.has_scalar() {
                            return Err(err_at(w, "Thermo compute does not compute scalar"));
                        }
                        if idx > 0 {
                            if c.vector_len() == 0 {
                                return Err(err_at(w, "Thermo compute does not compute vector"));
                            }
                            if idx > c.vector_len() {
                                return Err(err_at(
                                    w,
                                    "Thermo compute vector is accessed out-of-range",
                                ));
                            }
                        }
                        ThermoValue::Compute(id.into(), idx)
                    }
                    'f' => {
                        if !self.fix_exists(id) {
                            return Err(err_at(w, "Could not find thermo custom fix ID"));
                        }
                        if idx == 0 && self.fix_value(id, 0).is_err() {
                            return Err(err_at(w, "Thermo fix does not compute scalar"));
                        }
                        if idx > 0 {
                            let n = self.fix_vector_len(id);
                            if n == 0 {
                                return Err(err_at(w, "Thermo fix does not compute vector"));
                            }
                            if idx > n {
                                return Err(err_at(
                                    w,
                                    "Thermo fix vector is accessed out-of-range",
                                ));
                            }
                        }
                        ThermoValue::Fix(id.into(), idx)
                    }
                    _ => {
                        // Thermo::parse_fields runs at thermo_style: the variable must
                        // exist already
                        if !vars.exists(id) {
                            return Err(err_at(w, "Could not find thermo custom variable name"));
                        }
                        if idx != 0 {
                            return Err(not_vector_style(w));
                        }
                        if !vars.is_equal_style(id) {
                            return Err(err_at(
                                w,
                                "Thermo custom variable is not equal-style variable",
                            ));
                        }
                        ThermoValue::Variable(id.into())
                    }
                };
                Ok(ThermoField {
                    header: t.into(),
                    value,
                    vtype: VType::Float,
                })
            }
            None => {
                let mut d = err_at(
                    w,
                    format!("Unknown keyword '{t}' in thermo_style custom command"),
                );
                if let Some(s) = crate::diag::suggest(t, KEYWORDS.iter().map(|k| k.0)) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
                Err(d)
            }
        }
    }

    /// `thermo_modify keyword value ...`.
    /// `c_ID[i][j]`, `f_ID[i][j]`, `v_name[i][j]`: an element of a global array. Of
    /// lmp-rs's styles only fix ave/chunk has one. As Thermo::parse_fields checks it, i = 0
    /// asks for the scalar, a column past the array's is an error, a row past the chunks
    /// prints 0.
    fn thermo_array_field(
        &self,
        w: &crate::script::command::Word,
        kind: char,
        id: &str,
        vars: &crate::script::vars::variables::Variables,
    ) -> Result<ThermoField, Diagnostic> {
        let bad = || {
            err_at(
                w,
                format!(
                    "Unknown keyword '{}' in thermo_style custom command",
                    w.text
                ),
            )
        };
        let index = |s: &str| {
            (!s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()))
                .then(|| s.parse::<usize>().ok())
                .flatten()
        };
        let inner = w.text[2 + id.len()..]
            .strip_prefix('[')
            .and_then(|r| r.strip_suffix(']'))
            .ok_or_else(bad)?;
        let (i, j) = inner.split_once("][").ok_or_else(bad)?;
        let (i, j) = (index(i).ok_or_else(bad)?, index(j).ok_or_else(bad)?);
        match kind {
            'c' if self.find_compute(id).is_none() => {
                return Err(err_at(w, "Could not find thermo custom compute ID"))
            }
            'c' => return Err(err_at(w, "Thermo compute does not compute array")),
            'v' if !vars.exists(id) => {
                return Err(err_at(w, "Could not find thermo custom variable name"))
            }
            'v' => return Err(not_vector_style(w)),
            _ if !self.fix_exists(id) => {
                return Err(err_at(w, "Could not find thermo custom fix ID"))
            }
            _ => {}
        }
        let Some(a) = self.find_ave_chunk(id) else {
            return Err(err_at(w, "Thermo fix does not compute array"));
        };
        if i == 0 {
            return Err(err_at(w, "Thermo fix does not compute scalar"));
        }
        let cols = self
            .find_compute(&a.chunk)
            .and_then(|ci| self.chunk_state(ci).ok())
            .map(|chunk| a.array_cols(chunk))
            .ok_or_else(|| err_at(w, "Chunk/atom compute does not exist for fix ave/chunk"))?;
        if j == 0 || j > cols {
            return Err(err_at(w, "Thermo fix array is accessed out-of-range"));
        }
        Ok(ThermoField {
            header: w.text.clone(),
            value: ThermoValue::FixArray(id.into(), i, j),
            vtype: VType::Float,
        })
    }

    pub(crate) fn cmd_thermo_modify(
        &mut self,
        cmd: &Command,
        env: &mut crate::script::command::Env,
    ) -> Result<(), Diagnostic> {
        if cmd.args.is_empty() {
            return Err(illegal(cmd, &cmd.name, "no keywords"));
        }
        self.thermo_modified = true;
        let mut warnings: Vec<String> = Vec::new();
        let mut i = 0;
        while i < cmd.args.len() {
            let kw = &cmd.args[i];
            match kw.text.as_str() {
                "norm" => {
                    let v = cmd.arg(i + 1, "norm value")?;
                    self.thermo.norm_user = Some(parse_yes_no(cmd, v)?);
                    i += 2;
                }
                "flush" => {
                    let v = cmd.arg(i + 1, "flush value")?;
                    self.thermo.flush = parse_yes_no(cmd, v)?;
                    i += 2;
                }
                "lost" => {
                    let v = cmd.arg(i + 1, "lost value")?;
                    self.thermo.lost = match v.text.as_str() {
                        "ignore" => Lost::Ignore,
                        "warn" => Lost::Warn,
                        "error" => Lost::Error,
                        _ => return Err(illegal(cmd, v, "lost must be ignore, warn or error")),
                    };
                    self.thermo.lost_set = true;
                    i += 2;
                }
                "lost/bond" | "warn" => {
                    cmd.arg(i + 1, "value")?;
                    i += 2;
                }
                "line" => {
                    let v = cmd.arg(i + 1, "line value")?;
                    if v.text != "one" {
                        return Err(err_at(
                            v,
                            "thermo_modify line multi/yaml is not supported by lmp-rs yet",
                        ));
                    }
                    i += 2;
                }
                "format" => i += self.thermo_modify_format(cmd, i)?,
                "temp" => {
                    let v = cmd.arg(i + 1, "temperature compute ID")?;
                    self.thermo_modify_temp(kw, v, &mut warnings)?;
                    i += 2;
                }
                "press" => {
                    return Err(err_at(
                        kw,
                        "thermo_modify press is not supported by lmp-rs yet",
                    ))
                }
                _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
            }
        }
        for w in warnings {
            env.out.message(&w);
        }
        Ok(())
    }

    /// `thermo_modify ... format line|float|int|N spec` or `format none` at word `i`;
    /// the number of words it took.
    fn thermo_modify_format(&mut self, cmd: &Command, i: usize) -> Result<usize, Diagnostic> {
        let what = cmd.arg(i + 1, "format target")?;
        if what.text == "none" {
            let n = self.thermo.fields.len();
            self.thermo.format_line = None;
            self.thermo.format_float = None;
            self.thermo.format_int = None;
            self.thermo.format_column = vec![None; n];
            return Ok(2);
        }
        let spec_w = cmd.arg(i + 2, "format string")?;
        let spec = spec_w.text.clone();
        match what.text.as_str() {
            "line" => {
                let words: Vec<String> = spec.split_whitespace().map(String::from).collect();
                for (k, f) in words.iter().enumerate() {
                    let ty = self
                        .thermo
                        .fields
                        .get(k)
                        .map(|f| f.vtype)
                        .unwrap_or(VType::Float);
                    check_format(spec_w, f, ty)?;
                }
                self.thermo.format_line = Some(words);
            }
            "float" => {
                check_format(spec_w, &spec, VType::Float)?;
                self.thermo.format_float = Some(spec);
            }
            "int" => {
                check_format(spec_w, &spec, VType::Int)?;
                self.thermo.format_int = Some(spec);
            }
            _ => {
                let n = parse_i64(what)?;
                let nf = self.thermo.fields.len() as i64;
                if n < 1 || n > nf {
                    return Err(illegal(cmd, what, &format!("column must be in 1..{nf}")));
                }
                let ty = self.thermo.fields[(n - 1) as usize].vtype;
                check_format(spec_w, &spec, ty)?;
                self.thermo.format_column[(n - 1) as usize] = Some(spec);
            }
        }
        Ok(3)
    }

    /// `thermo_modify ... temp ID`: thermo's temperature, and thermo_press's.
    fn thermo_modify_temp(
        &mut self,
        kw: &Word,
        v: &Word,
        warnings: &mut Vec<String>,
    ) -> Result<(), Diagnostic> {
        let uses_temp = self.thermo.fields.iter().any(|f| {
            matches!(
                f.value,
                ThermoValue::Keyword(
                    "temp"
                        | "ke"
                        | "etotal"
                        | "press"
                        | "pxx"
                        | "pyy"
                        | "pzz"
                        | "pxy"
                        | "pxz"
                        | "pyz"
                )
            )
        });
        if !uses_temp {
            return Err(err_at(kw, "Thermo style does not use temp"));
        }
        let ci = self
            .find_compute(&v.text)
            .ok_or_else(|| err_at(v, "Could not find thermo_modify temperature ID"))?;
        if !self.computes[ci].is_temperature() {
            return Err(err_at(
                v,
                "Thermo_modify temperature ID does not compute temperature",
            ));
        }
        if self.computes[ci].group != "all" {
            warnings
                .push("WARNING: Temperature for thermo pressure is not for group all".to_string());
        }
        self.thermo_temp_id = v.text.clone();
        // the thermo pressure now uses this temperature too (LAMMPS resets
        // thermo_press's temperature compute, permanently)
        if let Some(pi) = self.find_compute("thermo_press") {
            if let Some(p) = self.computes[pi]
                .style
                .as_any_mut()
                .downcast_mut::<crate::engine::compute::Pressure>()
            {
                p.temp = Some(v.text.clone());
            }
        }
        Ok(())
    }
}

/// Reject a user format that the printf engine cannot render for this value type.
/// v_name[i] asks for a vector-style variable, which lmp-rs does not define (it refuses
/// `variable ... vector`), so every variable it has is the wrong style.
fn not_vector_style(w: &crate::script::command::Word) -> Diagnostic {
    err_at(w, "Thermo custom variable is not vector-style variable")
}

fn check_format(w: &crate::script::command::Word, spec: &str, ty: VType) -> Result<(), Diagnostic> {
    let arg = if ty == VType::Float {
        FmtArg::Float(1.0)
    } else {
        FmtArg::Int(1)
    };
    c_format(spec, &[arg]).map(|_| ()).map_err(|e| {
        err_at(w, format!("Invalid thermo format '{spec}': {e}")).with_help(
            "LAMMPS accepts any text as a thermo format and prints it as printf does; \
                 lmp-rs refuses a format that cannot print the value",
        )
    })
}
