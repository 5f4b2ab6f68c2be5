//! The `group` command (group.cpp): type / id lists and ranges, logical conditions,
//! region, union, subtract, intersect, delete, clear, empty. At most 32 groups.

use super::args::{err_at, illegal};
use super::Engine;
use crate::command::{Command, Env};
use crate::diag::Diagnostic;

const MAX_GROUP: usize = 32;
/// Name held by the slot of a deleted group.
const DELETED: &str = " deleted";

impl Engine {
    pub(crate) fn cmd_group(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        if self.world.domain.is_none() {
            return Err(err_at(
                &cmd.name,
                "Group command before simulation box is defined",
            ));
        }
        let id = cmd.arg(0, "group ID")?;
        let style = cmd.arg(1, "group style")?;
        let name = id.text.as_str();
        match style.text.as_str() {
            "delete" => {
                if cmd.args.len() != 2 {
                    return Err(illegal(cmd, &cmd.args[2], "delete takes no arguments"));
                }
                let g = self
                    .group_index(name)
                    .ok_or_else(|| err_at(id, "Could not find group delete group ID"))?;
                if g == 0 {
                    return Err(err_at(id, "Cannot delete group all"));
                }
                if self.computes.iter().any(|c| c.group == name) {
                    return Err(err_at(
                        id,
                        "Cannot delete group currently used by a compute",
                    ));
                }
                if self.dumps.iter().any(|d| d.group == name) {
                    return Err(err_at(id, "Cannot delete group currently used by a dump"));
                }
                let keep = !(1u32 << g);
                for m in &mut self.world.atoms.mask {
                    *m &= keep;
                }
                // free the slot but keep other groups' bits where they are; the
                // placeholder cannot collide with a group ID (those are alphanumeric)
                self.world.groups[g] = DELETED.to_string();
                return Ok(());
            }
            "clear" => {
                let g = self
                    .group_index(name)
                    .ok_or_else(|| err_at(id, "Could not find group clear group ID"))?;
                if g == 0 {
                    return Err(err_at(id, "Cannot clear group all"));
                }
                let keep = !(1u32 << g);
                for m in &mut self.world.atoms.mask {
                    *m &= keep;
                }
                return Ok(());
            }
            _ => {}
        }
        if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(err_at(
                id,
                "Group ID must be alphanumeric or underscore characters",
            ));
        }
        // validate everything before creating the group, so a failed command leaves no trace
        let n = self.world.atoms.len();
        let mut add = vec![false; n];
        let a = &self.world.atoms;
        match style.text.as_str() {
            "empty" => {
                if cmd.args.len() != 2 {
                    return Err(illegal(cmd, &cmd.args[2], "empty takes no arguments"));
                }
            }
            "region" => {
                if cmd.args.len() != 3 {
                    let w = cmd.args.get(3).unwrap_or(style);
                    return Err(illegal(cmd, w, "region takes one region ID"));
                }
                let r = &cmd.args[2];
                let region = self
                    .regions
                    .iter()
                    .find(|x| x.id == r.text)
                    .ok_or_else(|| err_at(r, "Group region ID does not exist"))?;
                for i in 0..n {
                    add[i] = region.matches(a.x[i]);
                }
            }
            "type" | "id" | "molecule" => {
                if style.text == "molecule" {
                    return Err(err_at(
                        style,
                        "Group command requires atom attribute molecule",
                    ));
                }
                if cmd.args.len() < 3 {
                    return Err(illegal(cmd, style, "missing values"));
                }
                let attr: Vec<i64> = if style.text == "type" {
                    a.type_.iter().map(|&t| t as i64).collect()
                } else {
                    a.tag.clone()
                };
                let ops = ["<", ">", "<=", ">=", "==", "!=", "<>"];
                let op = cmd.args[2].text.as_str();
                if cmd.args.len() > 3 && ops.contains(&op) {
                    let b1 = super::args::parse_i64(&cmd.args[3])?;
                    let b2 = if op == "<>" {
                        if cmd.args.len() != 5 {
                            return Err(illegal(cmd, &cmd.args[2], "<> needs two bounds"));
                        }
                        super::args::parse_i64(&cmd.args[4])?
                    } else {
                        if cmd.args.len() != 4 {
                            return Err(illegal(cmd, &cmd.args[4], "unexpected argument"));
                        }
                        -1
                    };
                    for i in 0..n {
                        let v = attr[i];
                        add[i] = match op {
                            "<" => v < b1,
                            ">" => v > b1,
                            "<=" => v <= b1,
                            ">=" => v >= b1,
                            "==" => v == b1,
                            "!=" => v != b1,
                            _ => v >= b1 && v <= b2,
                        };
                    }
                } else {
                    for w in &cmd.args[2..] {
                        let (start, stop, delta) = parse_range(&w.text).ok_or_else(|| {
                            err_at(
                                w,
                                format!("Incorrect range string '{}': Syntax error", w.text),
                            )
                        })?;
                        if delta < 1 {
                            return Err(err_at(w, "Illegal range increment value"));
                        }
                        for i in 0..n {
                            let v = attr[i];
                            if v >= start && v <= stop && (v - start) % delta == 0 {
                                add[i] = true;
                            }
                        }
                    }
                }
            }
            "union" | "subtract" | "intersect" => {
                let min_args = if style.text == "union" { 3 } else { 4 };
                if cmd.args.len() < min_args {
                    return Err(illegal(cmd, style, "not enough group IDs"));
                }
                let mut bits = Vec::new();
                for w in &cmd.args[2..] {
                    let b = self
                        .world
                        .group_bit(&w.text)
                        .ok_or_else(|| err_at(w, "Group ID does not exist"))?;
                    bits.push(b);
                }
                for i in 0..n {
                    let m = a.mask[i];
                    add[i] = match style.text.as_str() {
                        "union" => bits.iter().any(|&b| m & b != 0),
                        "intersect" => bits.iter().all(|&b| m & b != 0),
                        _ => m & bits[0] != 0 && bits[1..].iter().all(|&b| m & b == 0),
                    };
                }
            }
            "variable" | "include" | "dynamic" | "static" => {
                return Err(err_at(
                    style,
                    format!("group {} is not supported by lmp-rs yet", style.text),
                ))
            }
            other => {
                return Err(illegal(
                    cmd,
                    style,
                    &format!("unknown group style '{other}'"),
                ))
            }
        }
        let g = match self.group_index(name) {
            Some(g) => g,
            None => {
                let free = self.world.groups.iter().position(|s| s == DELETED);
                match free {
                    Some(f) => {
                        self.world.groups[f] = name.to_string();
                        f
                    }
                    None => {
                        if self.world.groups.len() >= MAX_GROUP {
                            return Err(err_at(id, "Too many groups"));
                        }
                        self.world.groups.push(name.to_string());
                        self.world.groups.len() - 1
                    }
                }
            }
        };
        let bit = 1u32 << g;
        for (m, &yes) in self.world.atoms.mask.iter_mut().zip(&add) {
            if yes {
                *m |= bit;
            }
        }
        let count = self
            .world
            .atoms
            .mask
            .iter()
            .filter(|&&m| m & bit != 0)
            .count();
        env.out.message(&format!("{count} atoms in group {name}"));
        Ok(())
    }

    pub(crate) fn group_index(&self, name: &str) -> Option<usize> {
        if name == DELETED {
            return None;
        }
        self.world.groups.iter().position(|g| g == name)
    }
}

/// `N`, `M:N`, `M:N:S` as group.cpp accepts them.
fn parse_range(s: &str) -> Option<(i64, i64, i64)> {
    let parts: Vec<&str> = s.split(':').collect();
    let int = |t: &str| -> Option<i64> {
        let body = t.strip_prefix('-').unwrap_or(t);
        if body.is_empty() || !body.chars().all(|c| c.is_ascii_digit()) {
            return None;
        }
        t.parse().ok()
    };
    match parts.as_slice() {
        [a] => {
            let v = int(a)?;
            Some((v, v, 1))
        }
        [a, b] => Some((int(a)?, int(b)?, 1)),
        [a, b, c] => {
            if c.starts_with('-') {
                return None;
            }
            Some((int(a)?, int(b)?, int(c)?))
        }
        _ => None,
    }
}
