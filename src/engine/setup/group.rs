//! The `group` command (group.cpp): type / id lists and ranges, logical conditions,
//! region, union, subtract, intersect, delete, clear, empty, dynamic, static. At most
//! 32 groups.

use crate::diag::Diagnostic;
use crate::engine::setup::args::{err_at, illegal};
use crate::engine::setup::Handler;
use crate::engine::Engine;
use crate::registry::{e, Entry, Kind::Command as Cmd, Support::*};
use crate::script::command::{Command, Env};
use crate::script::vars::variables::Variables;
use crate::script::vars::EvalError;

pub(crate) const REGISTRY: &[Entry] = &[
    e("group", Cmd, Partial, "type, id (lists, ranges, conditions), region, union, subtract, intersect, delete, clear, empty, dynamic (region, var, every), static"),
];

pub(crate) const COMMANDS: &[(&str, Handler)] = &[("group", Engine::cmd_group)];

const MAX_GROUP: usize = 32;
/// Name held by the slot of a deleted group.
const DELETED: &str = " deleted";

impl Engine {
    pub(crate) fn cmd_group(&mut self, cmd: &Command, env: &mut Env) -> Result<(), Diagnostic> {
        self.world.domain_or_err(cmd, "Group")?;
        let id = cmd.arg(0, "group ID")?;
        let style = cmd.arg(1, "group style")?;
        let name = id.text.as_str();
        match style.text.as_str() {
            "delete" => return self.group_delete(cmd, id),
            "clear" => return self.group_clear(id),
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
        let add = match style.text.as_str() {
            "empty" => {
                if cmd.args.len() != 2 {
                    return Err(illegal(cmd, &cmd.args[2], "empty takes no arguments"));
                }
                vec![false; n]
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
                self.world
                    .atoms
                    .x
                    .iter()
                    .map(|&x| region.matches(x))
                    .collect()
            }
            "type" | "id" | "molecule" => self.group_by_attribute(cmd, style)?,
            "union" | "subtract" | "intersect" => self.group_by_logic(cmd, style)?,
            "dynamic" => {
                let dynamic = self.parse_dynamic(cmd)?;
                self.group_slot(id)?;
                self.dynamic_groups.retain(|d| d.group != name);
                self.dynamic_groups.push(dynamic);
                env.out.message(&format!("dynamic group {name} defined"));
                return Ok(());
            }
            "static" => {
                if cmd.args.len() != 2 {
                    return Err(illegal(cmd, &cmd.args[2], "static takes no arguments"));
                }
                self.dynamic_groups.retain(|d| d.group != name);
                vec![false; n]
            }
            "variable" | "include" => {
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
        };
        let g = self.group_slot(id)?;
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

    /// `group ID delete`: free the group's slot and clear its bit.
    fn group_delete(
        &mut self,
        cmd: &Command,
        id: &crate::script::command::Word,
    ) -> Result<(), Diagnostic> {
        let name = id.text.as_str();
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
        // the internal fix GROUP_<child> of a dynamic group belongs to its parent
        if self.dynamic_groups.iter().any(|d| d.parent == name) {
            return Err(err_at(id, "Cannot delete group currently used by a fix"));
        }
        self.dynamic_groups.retain(|d| d.group != name);
        let keep = !(1u32 << g);
        for m in &mut self.world.atoms.mask {
            *m &= keep;
        }
        // free the slot but keep other groups' bits where they are; the
        // placeholder cannot collide with a group ID (those are alphanumeric)
        self.world.groups[g] = DELETED.to_string();
        Ok(())
    }

    /// `group ID clear`: no atom keeps the group's bit.
    fn group_clear(&mut self, id: &crate::script::command::Word) -> Result<(), Diagnostic> {
        let g = self
            .group_index(&id.text)
            .ok_or_else(|| err_at(id, "Could not find group clear group ID"))?;
        if g == 0 {
            return Err(err_at(id, "Cannot clear group all"));
        }
        let keep = !(1u32 << g);
        for m in &mut self.world.atoms.mask {
            *m &= keep;
        }
        Ok(())
    }

    /// `group ID type|id ...`: a condition (`< 3`, `<> 2 5`) or lists of ranges.
    fn group_by_attribute(
        &self,
        cmd: &Command,
        style: &crate::script::command::Word,
    ) -> Result<Vec<bool>, Diagnostic> {
        let a = &self.world.atoms;
        let n = a.len();
        let mut add = vec![false; n];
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
            let b1 = crate::engine::setup::args::parse_i64(&cmd.args[3])?;
            let b2 = if op == "<>" {
                if cmd.args.len() != 5 {
                    return Err(illegal(cmd, &cmd.args[2], "<> needs two bounds"));
                }
                crate::engine::setup::args::parse_i64(&cmd.args[4])?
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
                    let e = err_at(
                        w,
                        format!("Incorrect range string '{}': Syntax error", w.text),
                    );
                    // LIGGGHTS 3.8's older bounds() reads the range with atoi
                    if w.text.starts_with(|c: char| c.is_ascii_digit()) {
                        e.with_help("LAMMPS 2021 refuses it too; LIGGGHTS 3.8 accepts it (its atoi reads the leading digits)")
                    } else {
                        e
                    }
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
        Ok(add)
    }

    /// `group ID union|subtract|intersect G1 G2 ...` (static groups only).
    fn group_by_logic(
        &self,
        cmd: &Command,
        style: &crate::script::command::Word,
    ) -> Result<Vec<bool>, Diagnostic> {
        let min_args = if style.text == "union" { 3 } else { 4 };
        if cmd.args.len() < min_args {
            return Err(illegal(cmd, style, "not enough group IDs"));
        }
        let mut bits = Vec::new();
        for w in &cmd.args[2..] {
            if self.group_index(&w.text).is_some() && self.is_dynamic(&w.text) {
                let verb = match style.text.as_str() {
                    "union" => "union",
                    "subtract" => "subtract",
                    _ => "intersect",
                };
                return Err(err_at(
                    w,
                    format!("Cannot {verb} groups using a dynamic group"),
                ));
            }
            let b = self
                .world
                .group_bit(&w.text)
                .ok_or_else(|| err_at(w, "Group ID does not exist"))?;
            bits.push(b);
        }
        Ok(self
            .world
            .atoms
            .mask
            .iter()
            .map(|&m| match style.text.as_str() {
                "union" => bits.iter().any(|&b| m & b != 0),
                "intersect" => bits.iter().all(|&b| m & b != 0),
                _ => m & bits[0] != 0 && bits[1..].iter().all(|&b| m & b == 0),
            })
            .collect())
    }

    /// The slot of group `id`, created if new.
    fn group_slot(&mut self, id: &crate::script::command::Word) -> Result<usize, Diagnostic> {
        let name = id.text.as_str();
        if let Some(g) = self.group_index(name) {
            return Ok(g);
        }
        let free = self.world.groups.iter().position(|s| s == DELETED);
        Ok(match free {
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
        })
    }

    pub(crate) fn is_dynamic(&self, name: &str) -> bool {
        self.dynamic_groups.iter().any(|d| d.group == name)
    }

    /// `group ID dynamic parent [region R] [var V] [every N]`, checked as group.cpp and
    /// the constructor of fix_group.cpp do.
    fn parse_dynamic(&self, cmd: &Command) -> Result<Dynamic, Diagnostic> {
        let id = &cmd.args[0];
        if cmd.args.len() < 4 {
            let w = cmd.args.get(2).unwrap_or(&cmd.args[1]);
            return Err(illegal(
                cmd,
                w,
                "dynamic needs a parent group and a keyword",
            ));
        }
        let parent = &cmd.args[2];
        if parent.text == id.text {
            return Err(err_at(parent, "Group dynamic cannot reference itself"));
        }
        if self.group_index(&parent.text).is_none() {
            return Err(err_at(parent, "Group dynamic parent group does not exist"));
        }
        if id.text == "all" {
            return Err(err_at(id, "Group all cannot be made dynamic"));
        }
        let mut d = Dynamic {
            group: id.text.clone(),
            parent: parent.text.clone(),
            region: None,
            var: None,
            every: 1,
        };
        let mut k = 3;
        while k < cmd.args.len() {
            let key = &cmd.args[k];
            let Some(value) = cmd.args.get(k + 1) else {
                return Err(illegal(cmd, key, "missing value"));
            };
            match key.text.as_str() {
                "region" => {
                    if !self.regions.iter().any(|r| r.id == value.text) {
                        return Err(err_at(value, "Region ID for group dynamic does not exist"));
                    }
                    d.region = Some(value.text.clone());
                }
                "var" => d.var = Some(value.text.clone()),
                "every" => {
                    d.every = crate::engine::setup::args::parse_i64(value)?;
                    if d.every <= 0 {
                        return Err(illegal(cmd, value, "every must be positive"));
                    }
                }
                "property" => {
                    return Err(err_at(
                        key,
                        "group dynamic property is not supported by lmp-rs yet",
                    ))
                }
                _ => return Err(illegal(cmd, key, "unknown group dynamic keyword")),
            }
            k += 2;
        }
        Ok(d)
    }

    /// LAMMPS Modify::init's refusal of fixes that do not allow dynamic groups, and
    /// FixGroup::init's checks. Called at run setup, before the physics setup.
    pub(crate) fn check_dynamic_groups(&self, vars: &Variables) -> Result<(), Diagnostic> {
        self.dynamic_groups_valid(vars).map_err(Diagnostic::error)
    }

    /// The checks of [`Self::check_dynamic_groups`], as LAMMPS's bare messages.
    fn dynamic_groups_valid(&self, vars: &Variables) -> Result<(), String> {
        // the fix styles lmp-rs has that set dynamic_group_allow in LAMMPS 2021
        const ALLOW: &[&str] = &[
            "nve",
            "gravity",
            "setforce",
            "viscous",
            "addforce",
            "aveforce",
            "wall/region",
            "wall/reflect",
            "ave/time",
            "ave/histo",
            "momentum",
            "langevin",
            "planeforce",
            "lineforce",
            "nve/limit",
            "spring",
            "recenter",
            "temp/rescale",
            "temp/berendsen",
        ];
        for (id, style, bit) in self.physics.fix_groups() {
            let dynamic = self
                .dynamic_groups
                .iter()
                .any(|d| self.world.group_bit(&d.group) == Some(bit));
            if dynamic && !ALLOW.contains(&style) {
                return Err(format!("Fix {id} does not allow use with a dynamic group"));
            }
        }
        for d in &self.dynamic_groups {
            if self.is_dynamic(&d.parent) {
                return Err("Group dynamic parent group cannot be dynamic".into());
            }
            if let Some(r) = &d.region {
                if !self.regions.iter().any(|x| &x.id == r) {
                    return Err("Region ID for group dynamic does not exist".into());
                }
            }
            if let Some(v) = &d.var {
                if !vars.exists(v) {
                    return Err("Variable name for group dynamic does not exist".into());
                }
                if !vars.is_atom_style(v) {
                    return Err("Variable for group dynamic is invalid style".into());
                }
            }
        }
        Ok(())
    }

    /// FixGroup::set_group of every dynamic group due: at setup, and at the
    /// post_integrate of steps that are multiples of its `every`.
    pub(crate) fn update_dynamic_groups(
        &mut self,
        vars: &mut Variables,
        setup: bool,
    ) -> Result<(), EvalError> {
        let step = self.world.ntimestep;
        let due: Vec<Dynamic> = self
            .dynamic_groups
            .iter()
            .filter(|d| setup || step % d.every == 0)
            .cloned()
            .collect();
        for d in due {
            let (Some(bit), Some(parent)) = (
                self.world.group_bit(&d.group),
                self.world.group_bit(&d.parent),
            ) else {
                continue;
            };
            let values = match &d.var {
                Some(v) => Some(vars.evaluate_atom(v, self)?),
                None => None,
            };
            let region = match &d.region {
                Some(r) => {
                    let mut reg = self
                        .regions
                        .iter()
                        .find(|x| &x.id == r)
                        .cloned()
                        .ok_or("Region ID for group dynamic does not exist")?;
                    let mut vals = Vec::new();
                    for n in reg.variables() {
                        let v = vars.evaluate_equal(&n, self)?;
                        vals.push((n, v));
                    }
                    reg.prematch(&|name: &str| {
                        vals.iter()
                            .find(|(n, _)| n == name)
                            .map_or(0.0, |(_, v)| *v)
                    });
                    Some(reg)
                }
                None => None,
            };
            let a = &mut self.world.atoms;
            for i in 0..a.len() {
                let inside = a.mask[i] & parent != 0
                    && region.as_ref().is_none_or(|r| r.matches(a.x[i]))
                    && values
                        .as_ref()
                        .is_none_or(|v| v.get(i).copied().unwrap_or(0.0) != 0.0);
                if inside {
                    a.mask[i] |= bit;
                } else {
                    a.mask[i] &= !bit;
                }
            }
        }
        Ok(())
    }

    /// A dynamic group is due at the post_integrate of `step`.
    pub(crate) fn dynamic_groups_due(&self, step: i64) -> bool {
        self.dynamic_groups.iter().any(|d| step % d.every == 0)
    }

    pub(crate) fn group_index(&self, name: &str) -> Option<usize> {
        if name == DELETED {
            return None;
        }
        self.world.groups.iter().position(|g| g == name)
    }
}

/// A dynamic group: LAMMPS's fix GROUP_<group> on the parent group.
#[derive(Clone, Debug)]
pub(crate) struct Dynamic {
    pub group: String,
    pub parent: String,
    pub region: Option<String>,
    pub var: Option<String>,
    pub every: i64,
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
