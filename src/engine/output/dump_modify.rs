//! `dump_modify ID keyword value ...`: sort, every, first, flush, pad and maxfiles
//! (multi-file names), label (dump local) and the format keywords.

use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal, parse_i64, parse_yes_no};
use crate::engine::Engine;
use crate::io::printf::{c_format_extra_ok, FmtArg};
use crate::script::command::{Command, Word};

impl Engine {
    /// `dump_modify ID keyword value ...`
    pub(crate) fn cmd_dump_modify(&mut self, cmd: &Command) -> Result<(), Diagnostic> {
        let id = cmd.arg(0, "dump ID")?;
        let di = self
            .find_dump(&id.text)
            .ok_or_else(|| err_at(id, "Could not find dump_modify ID"))?;
        if cmd.args.len() < 2 {
            return Err(illegal(cmd, id, "no keywords"));
        }
        let mut i = 1;
        while i < cmd.args.len() {
            if let Some(n) = self.dump_modify_image(di, cmd, i)? {
                i += n;
                continue;
            }
            let kw = &cmd.args[i];
            match kw.text.as_str() {
                "sort" => {
                    let v = cmd.arg(i + 1, "sort value")?;
                    if self.dumps[di].local && v.text == "id" {
                        return Err(err_at(v, "Dump local cannot sort by atom ID"));
                    }
                    self.dumps[di].sort_id = match v.text.as_str() {
                        "off" => false,
                        "id" => true,
                        _ => {
                            return Err(err_at(
                                v,
                                "dump_modify sort by a column is not supported by lmp-rs yet",
                            ))
                        }
                    };
                    i += 2;
                }
                "every" => {
                    let v = cmd.arg(i + 1, "every value")?;
                    let n = parse_i64(v)?;
                    if n <= 0 {
                        return Err(illegal(cmd, v, "every must be > 0"));
                    }
                    self.dumps[di].every = n;
                    i += 2;
                }
                "label" if self.dumps[di].local => {
                    let v = cmd.arg(i + 1, "label")?;
                    self.dumps[di].label = v.text.clone();
                    i += 2;
                }
                "first" => {
                    let v = cmd.arg(i + 1, "first value")?;
                    self.dumps[di].first = parse_yes_no(cmd, v)?;
                    i += 2;
                }
                "pad" => {
                    let v = cmd.arg(i + 1, "pad value")?;
                    let n = parse_i64(v)?;
                    if n < 0 {
                        return Err(illegal(cmd, v, "pad must be >= 0"));
                    }
                    self.dumps[di].target.pad = n as usize;
                    i += 2;
                }
                "maxfiles" => {
                    let v = cmd.arg(i + 1, "maxfiles value")?;
                    if !self.dumps[di].target.multifile {
                        return Err(err_at(
                            kw,
                            "Cannot use dump_modify maxfiles without * in dump file name",
                        ));
                    }
                    let n = parse_i64(v)?;
                    if n == 0 {
                        return Err(illegal(cmd, v, "maxfiles must not be 0"));
                    }
                    // a negative count keeps every file, as in LAMMPS
                    self.dumps[di].target.maxfiles = usize::try_from(n).ok();
                    i += 2;
                }
                "flush" => {
                    let v = cmd.arg(i + 1, "flush value")?;
                    parse_yes_no(cmd, v)?;
                    i += 2;
                }
                "format" => {
                    let what = cmd.arg(i + 1, "format target")?;
                    let d = &mut self.dumps[di];
                    if what.text == "none" {
                        d.format_line = None;
                        d.format_int = None;
                        d.format_float = None;
                        d.format_column = vec![None; d.columns.len()];
                        i += 2;
                        continue;
                    }
                    if what.text.contains('%') {
                        // LIGGGHTS (old LAMMPS) form: `format "STRING"` is the whole line
                        let words: Vec<String> =
                            what.text.split_whitespace().map(String::from).collect();
                        if words.len() < d.columns.len() {
                            return Err(err_at(what, "Dump_modify format line is too short"));
                        }
                        for (j, f) in words.iter().enumerate().take(d.columns.len()) {
                            check_dump_format(what, f, d.columns[j].is_int())?;
                        }
                        d.format_line = Some(words);
                        i += 2;
                        continue;
                    }
                    let spec_w = cmd.arg(i + 2, "format string")?;
                    let spec = spec_w.text.clone();
                    match what.text.as_str() {
                        "line" => {
                            let words: Vec<String> =
                                spec.split_whitespace().map(String::from).collect();
                            if words.len() < d.columns.len() {
                                return Err(err_at(spec_w, "Dump_modify format line is too short"));
                            }
                            for (j, f) in words.iter().enumerate().take(d.columns.len()) {
                                check_dump_format(spec_w, f, d.columns[j].is_int())?;
                            }
                            d.format_line = Some(words);
                        }
                        "int" => {
                            check_dump_format(spec_w, &spec, true)?;
                            d.format_int = Some(spec);
                        }
                        "float" => {
                            check_dump_format(spec_w, &spec, false)?;
                            d.format_float = Some(spec);
                        }
                        _ => {
                            let n = parse_i64(what)?;
                            let nc = d.columns.len() as i64;
                            if n < 1 || n > nc {
                                return Err(illegal(
                                    cmd,
                                    what,
                                    &format!("column must be in 1..{nc}"),
                                ));
                            }
                            check_dump_format(spec_w, &spec, d.columns[(n - 1) as usize].is_int())?;
                            d.format_column[(n - 1) as usize] = Some(spec);
                        }
                    }
                    i += 3;
                }
                other => {
                    return Err(err_at(
                        kw,
                        format!("dump_modify {other} is not supported by lmp-rs yet"),
                    ))
                }
            }
        }
        Ok(())
    }
}

fn check_dump_format(w: &Word, spec: &str, is_int: bool) -> Result<(), Diagnostic> {
    let arg = if is_int {
        FmtArg::Int(1)
    } else {
        FmtArg::Float(1.0)
    };
    // like C's printf, a format without a conversion prints itself (LAMMPS accepts it)
    c_format_extra_ok(spec, &[arg])
        .map(|_| ())
        .map_err(|e| err_at(w, format!("Invalid dump format '{spec}': {e}")))
}
