//! `neighbor` and `neigh_modify` (LAMMPS 2021's `Neighbor::set` and `modify_params`):
//! the skin, the style (bin, multi), the rebuild schedule and the multi collections.

use super::neighbor::CollectionSpec;
use super::Physics;
use crate::diag::Diagnostic;
use crate::engine::setup::args;
use crate::engine::state::world::World;
use crate::engine::version::Semantics;
use crate::script::command::Command;

/// Support rows of `neighbor` and `neigh_modify`.
pub(crate) const REGISTRY: &[crate::registry::Entry] = {
    use crate::registry::{e, Kind::*, Support::*};
    &[
        e("neighbor", Command, Partial, "bin, multi (LAMMPS 2021's multi lists); nsq, multi/old refused"),
        e(
            "neigh_modify",
            Command,
            Partial,
            "every delay check once one page binsize collection/type collection/interval; exclude refused",
        ),
    ]
};

/// `neighbor` / `neigh_modify` settings (LAMMPS 2021 defaults).
#[derive(Clone, Debug)]
pub struct NeighSettings {
    /// `None`: the unit style's default skin.
    pub skin: Option<f64>,
    pub every: i64,
    /// `None`: the release's default ([`Semantics::neigh_delay_default`]).
    pub delay: Option<i64>,
    pub check: bool,
    pub once: bool,
    pub one: usize,
    pub page: usize,
    pub binsize_user: f64,
    /// `neighbor ... multi` or `multi/old` was asked for (comm_modify's check that mode
    /// multi needs it must see the request even when the style was refused).
    pub multi_requested: bool,
    /// `neighbor ... multi` is the style in force.
    pub multi: bool,
    /// The multi collections (`neigh_modify collection/type|interval`).
    pub collections: CollectionSpec,
    /// LAMMPS's `neighbor->ncollections` between runs: the types when `neighbor multi`
    /// was given, or the count of the last collection keyword (`comm_modify cutoff/multi`
    /// numbers collections by it).
    pub ncollections: usize,
}

impl NeighSettings {
    /// The delay in force under release `sem`.
    pub fn delay_in(&self, sem: &Semantics) -> i64 {
        self.delay.unwrap_or(sem.neigh_delay_default)
    }
}

impl Default for NeighSettings {
    fn default() -> Self {
        NeighSettings {
            skin: None,
            every: 1,
            delay: None,
            check: true,
            once: false,
            one: 2000,
            page: 100000,
            binsize_user: 0.0,
            multi_requested: false,
            multi: false,
            collections: CollectionSpec::ByType,
            ncollections: 0,
        }
    }
}

impl Physics {
    /// `neighbor->ncollections` as `comm_modify cutoff/multi` sees it.
    pub fn neighbor_collections(&self, ntypes: usize) -> usize {
        match self.neigh.collections {
            CollectionSpec::ByType if !self.neigh.multi => ntypes,
            _ => self.neigh.ncollections,
        }
    }

    pub(super) fn neighbor(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        let skin_w = cmd.arg(0, "skin distance")?;
        let style = cmd.arg(1, "neighbor style (bin)")?;
        if let Some(w) = cmd.args.get(2) {
            return Err(Diagnostic::error_at(
                w.span,
                "Illegal neighbor command: too many arguments",
            ));
        }
        let skin = args::float(skin_w, "the neighbor skin")?;
        if skin < 0.0 {
            return Err(Diagnostic::error_at(
                skin_w.span,
                "Illegal neighbor command: skin must be >= 0",
            ));
        }
        // The skin holds whatever the style: after a refused style, `check` carries on
        // with the cutoffs the deck asked for.
        self.neigh.skin = Some(skin);
        self.neigh.multi_requested = matches!(style.text.as_str(), "multi" | "multi/old");
        self.neigh.multi = style.text == "multi";
        match style.text.as_str() {
            "bin" => {}
            "multi" => self.neigh.ncollections = world.ntypes,
            "nsq" | "multi/old" => {
                return Err(Diagnostic::error_at(
                    style.span,
                    format!(
                        "neighbor style {} is not supported yet (use bin)",
                        style.text
                    ),
                ))
            }
            _ => {
                return Err(args::unknown(
                    style,
                    "neighbor",
                    &["bin", "nsq", "multi", "multi/old"],
                ))
            }
        }
        Ok(())
    }

    pub(super) fn neigh_modify(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        let a = &cmd.args;
        if a.is_empty() {
            return Err(args::missing(cmd, "keyword"));
        }
        let mut k = 0;
        while k < a.len() {
            let w = &a[k];
            let val = || {
                a.get(k + 1)
                    .ok_or_else(|| args::missing(cmd, &format!("value for {}", w.text)))
            };
            match w.text.as_str() {
                "every" => {
                    let v = val()?;
                    let n = args::int(v, "neigh_modify every")?;
                    if n <= 0 {
                        return Err(Diagnostic::error_at(
                            v.span,
                            "Illegal neigh_modify command: every must be > 0",
                        ));
                    }
                    self.neigh.every = n;
                }
                "delay" => {
                    let v = val()?;
                    let n = args::int(v, "neigh_modify delay")?;
                    if n < 0 {
                        return Err(Diagnostic::error_at(
                            v.span,
                            "Illegal neigh_modify command: delay must be >= 0",
                        ));
                    }
                    self.neigh.delay = Some(n);
                }
                "check" => self.neigh.check = args::yes_no(val()?, "neigh_modify check")?,
                "once" => self.neigh.once = args::yes_no(val()?, "neigh_modify once")?,
                "one" | "page" => {
                    let v = val()?;
                    let n = args::int(v, &format!("neigh_modify {}", w.text))?;
                    if n <= 0 {
                        return Err(Diagnostic::error_at(
                            v.span,
                            format!("Illegal neigh_modify command: {} must be > 0", w.text),
                        ));
                    }
                    if w.text == "one" {
                        self.neigh.one = n as usize;
                    } else {
                        self.neigh.page = n as usize;
                    }
                }
                "binsize" => {
                    let v = val()?;
                    self.neigh.binsize_user = args::float(v, "neigh_modify binsize")?.max(0.0);
                }
                "exclude" => {
                    let v = val()?;
                    if v.text == "none" {
                        k += 2;
                        continue;
                    }
                    return Err(Diagnostic::error_at(
                        w.span,
                        "neigh_modify exclude is not supported by lmp-rs yet",
                    )
                    .with_help("excluded pairs would change which contacts exist; remove it or use `exclude none`"));
                }
                "collection/type" | "collection/interval" => {
                    k += self.collection_keyword(cmd, k, world)?;
                    continue;
                }
                "include" | "cluster" => {
                    return Err(Diagnostic::error_at(
                        w.span,
                        format!("neigh_modify {} is not supported by lmp-rs yet", w.text),
                    ))
                }
                _ => {
                    return Err(args::unknown(
                        w,
                        "neigh_modify",
                        &[
                            "every",
                            "delay",
                            "check",
                            "once",
                            "one",
                            "page",
                            "binsize",
                            "exclude",
                            "collection/type",
                            "collection/interval",
                        ],
                    ))
                }
            }
            k += 2;
        }
        if self.neigh.page < 10 * self.neigh.one {
            return Err(Diagnostic::error_at(
                cmd.name.span,
                "Neighbor page size must be >= 10x the one atom setting",
            ));
        }
        Ok(())
    }

    /// `collection/type N list1 ... listN` or `collection/interval N cut1 ... cutN` at
    /// argument k; returns the number of words taken.
    fn collection_keyword(
        &mut self,
        cmd: &Command,
        k: usize,
        world: &World,
    ) -> Result<usize, Diagnostic> {
        let w = &cmd.args[k];
        let interval = w.text == "collection/interval";
        let what = if interval {
            "collection/interval"
        } else {
            "collection/type"
        };
        if !self.neigh.multi {
            return Err(Diagnostic::error_at(
                w.span,
                format!("Cannot use {what} command without multi setting"),
            ));
        }
        let invalid = |at: &crate::script::command::Word| {
            Diagnostic::error_at(at.span, format!("Invalid {what} command"))
        };
        let nw = cmd.args.get(k + 1).ok_or_else(|| invalid(w))?;
        let n = args::int(nw, what)?;
        // LAMMPS names collection/interval in this message for both keywords
        if n < 1 {
            return Err(Diagnostic::error_at(
                nw.span,
                "Invalid collection/interval command",
            ));
        }
        let n = n as usize;
        if k + 1 + n > cmd.args.len() {
            return Err(invalid(w));
        }
        let items = cmd.args.get(k + 2..k + 2 + n).ok_or_else(|| invalid(w))?;
        if interval {
            let mut cuts = Vec::with_capacity(n);
            for v in items {
                let c = args::float(v, "collection/interval cutoff")?;
                if cuts.last().is_some_and(|&p| p >= c) {
                    return Err(Diagnostic::error_at(
                        v.span,
                        "Nonsequential interval cutoffs in collection/interval setting",
                    ));
                }
                cuts.push(c);
            }
            self.neigh.collections = CollectionSpec::Interval(cuts);
        } else {
            let ntypes = world.ntypes;
            let mut map: Vec<Option<usize>> = vec![None; ntypes + 1];
            for (c, v) in items.iter().enumerate() {
                for part in v.text.split(',') {
                    let mut pw = v.clone();
                    pw.text = part.to_string();
                    let (lo, hi) = args::bounds(&pw, 1, ntypes as i64)?;
                    for t in lo..=hi {
                        let slot = &mut map[t as usize];
                        if slot.is_some() {
                            return Err(Diagnostic::error_at(
                                v.span,
                                "Type specified more than once in collection/type commnd",
                            ));
                        }
                        *slot = Some(c);
                    }
                }
            }
            let mut out = vec![0; ntypes + 1];
            for t in 1..=ntypes {
                out[t] = map[t].ok_or_else(|| {
                    Diagnostic::error_at(w.span, "Type missing in collection/type commnd")
                })?;
            }
            self.neigh.collections = CollectionSpec::Types(out);
        }
        self.neigh.ncollections = n;
        Ok(2 + n)
    }
}
