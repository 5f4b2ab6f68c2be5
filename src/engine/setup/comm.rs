//! `comm_modify` and `comm_style` (LAMMPS 2021's `Comm::modify_params` and
//! `Input::comm_style`) on lmp-rs's one process.

use crate::diag::Diagnostic;
use crate::engine::setup::args::{self, err_at, illegal, parse_f64};
use crate::engine::state::world::World;
use crate::engine::version::LammpsVersion;
use crate::registry::{e, Entry, Kind::Command as Cmd, Support::*};
use crate::script::command::{Command, Word};

pub(crate) const REGISTRY: &[Entry] = &[
    e(
        "comm_modify",
        Cmd,
        Partial,
        "vel, cutoff, mode single and multi, cutoff/multi, reduce/multi, group all; \
         mode multi/old and other border groups refused",
    ),
    e(
        "comm_style",
        Cmd,
        Full,
        "brick, tiled (one process: CommTiled's half-open send boxes, one swap per \
         direction; LAMMPS 2021's stop on newton-on contact history)",
    ),
];

/// `multi_lists`: the deck asked for `neighbor ... multi`, without which LAMMPS refuses
/// mode multi outright. `ncollections`: the neighbour collections as now defined
/// (`cutoff/multi` numbers them).
pub(crate) fn comm_modify(
    world: &mut World,
    cmd: &Command,
    multi_lists: bool,
    ncollections: usize,
) -> Result<(), Diagnostic> {
    if cmd.args.is_empty() {
        return Err(illegal(cmd, &cmd.name, "no keywords"));
    }
    // A keyword lmp-rs does not implement, or mode multi without multi lists, is reported
    // after the others are applied, so that `comm_modify mode multi vel yes` still leaves
    // `vel yes` for the checks that follow (no false "ghost atoms store velocity" errors).
    let mut refused: Option<Diagnostic> = None;
    let mut i = 0;
    while i < cmd.args.len() {
        let kw = &cmd.args[i];
        let mut step = 2;
        let unsupported = |w: &Word, what: &str| {
            err_at(
                w,
                format!("comm_modify {what} is not supported by lmp-rs yet"),
            )
        };
        match kw.text.as_str() {
            "vel" => world.comm_vel = args::parse_yes_no(cmd, cmd.arg(i + 1, "keyword value")?)?,
            "cutoff" => {
                let v = cmd.arg(i + 1, "keyword value")?;
                if world.comm_multi {
                    return Err(err_at(
                        kw,
                        "Use cutoff/multi keyword to set cutoff in multi mode",
                    ));
                }
                let c = parse_f64(v)?;
                if c < 0.0 {
                    return Err(illegal(cmd, v, "cutoff must be >= 0"));
                }
                world.comm_cutoff = c;
            }
            "mode" => {
                let v = cmd.arg(i + 1, "keyword value")?;
                match v.text.as_str() {
                    "single" => {
                        // switching mode drops the user cutoffs of the other mode
                        if world.comm_multi {
                            world.comm_cutoff = 0.0;
                        }
                        world.comm_multi = false;
                        world.comm_cut_multi = None;
                    }
                    "multi" if !multi_lists => {
                        refused.get_or_insert(err_at(
                            v,
                            "Cannot use comm mode 'multi' without 'multi' style neighbor lists",
                        ));
                    }
                    "multi" => {
                        if !world.comm_multi {
                            world.comm_cutoff = 0.0;
                        }
                        world.comm_multi = true;
                    }
                    "multi/old" => {
                        refused.get_or_insert(unsupported(v, "mode multi/old"));
                    }
                    _ => return Err(illegal(cmd, v, "mode must be single or multi")),
                }
            }
            "group" => {
                let v = cmd.arg(i + 1, "keyword value")?;
                if !world.groups.iter().any(|g| g == &v.text) {
                    return Err(err_at(v, "Invalid group in comm_modify command"));
                }
                // group all is LAMMPS's default border group; any other must be the
                // atom_modify first group, which lmp-rs does not have
                if v.text != "all" {
                    return Err(err_at(v, "Comm_modify group != atom_modify first group"));
                }
            }
            "cutoff/multi" => {
                cutoff_multi(world, cmd, i, ncollections)?;
                step = 3;
            }
            "cutoff/multi/old" => {
                cmd.arg(i + 2, "keyword value")?;
                if !world.comm_multi {
                    return Err(err_at(
                        kw,
                        "Use cutoff keyword to set cutoff in single mode",
                    ));
                }
                return Err(err_at(
                    kw,
                    "Use cutoff/multi keyword to set cutoff in multi mode",
                ));
            }
            "reduce/multi" => {
                if !world.comm_multi {
                    return Err(err_at(kw, "Use reduce/multi in mode multi only"));
                }
                world.comm_reduce_multi = true;
                step = 1;
            }
            _ => return Err(illegal(cmd, kw, &format!("unknown keyword '{}'", kw.text))),
        }
        i += step;
    }
    match refused {
        Some(d) => Err(d),
        None => Ok(()),
    }
}

/// `cutoff/multi RANGE CUT` at argument `i`: the ghost cutoff of the collections in
/// RANGE (numbered from 1) is at least CUT; the user cutoff becomes the largest given.
fn cutoff_multi(
    world: &mut World,
    cmd: &Command,
    i: usize,
    ncollections: usize,
) -> Result<(), Diagnostic> {
    let kw = &cmd.args[i];
    if !world.comm_multi {
        return Err(err_at(
            kw,
            "Use cutoff keyword to set cutoff in single mode",
        ));
    }
    if world.domain.is_none() {
        return Err(err_at(
            kw,
            "Cannot set cutoff/multi before simulation box is defined",
        ));
    }
    let range = cmd.arg(i + 1, "keyword value")?;
    let v = cmd.arg(i + 2, "keyword value")?;
    // cutoffs given for another number of collections are dropped
    let keep = matches!(&world.comm_cut_multi, Some(c) if c.len() == ncollections);
    if !keep {
        world.comm_cut_multi = Some(vec![-1.0; ncollections]);
    }
    let (lo, hi) = args::bounds(range, 1, ncollections as i64)?;
    let cut = parse_f64(v)?;
    world.comm_cutoff = world.comm_cutoff.max(cut);
    if cut < 0.0 {
        return Err(err_at(v, "Invalid cutoff in comm_modify command"));
    }
    if let Some(c) = &mut world.comm_cut_multi {
        for k in lo..=hi {
            c[k as usize - 1] = cut;
        }
    }
    Ok(())
}

/// `comm_style brick|tiled`: on one process both send every atom near a periodic face to
/// its image (tiled's recursive-bisection tiles reduce to the one box), so both are the
/// brick ghosts here; words after the style are ignored, as LAMMPS ignores them.
pub(crate) fn comm_style(
    world: &mut World,
    release: LammpsVersion,
    cmd: &Command,
) -> Result<(), Diagnostic> {
    let is_2025 = release == LammpsVersion::Lammps2025;
    let Some(style) = cmd.args.first() else {
        let detail = if is_2025 { "missing argument(s)" } else { "" };
        return Err(illegal(cmd, &cmd.name, detail));
    };
    match style.text.as_str() {
        "brick" => world.comm_tiled = false,
        "tiled" => world.comm_tiled = true,
        _ if is_2025 => {
            return Err(err_at(
                style,
                format!("Unknown comm_style argument: {}", style.text),
            ))
        }
        _ => return Err(illegal(cmd, style, "")),
    }
    Ok(())
}
