//! What a run init and a run's end print about the neighbour lists and the atoms:
//! LAMMPS's "Neighbor list info" block (Neighbor::print_pairwise_info) and Finish::end's
//! statistics, in the layout of the program being reproduced.

use super::thermo::RunStats;
use crate::diag::Diagnostic;
use crate::engine::Engine;
use crate::io::printf::{c_format, FmtArg};
use crate::script::command::Env;

/// The neighbour lists LAMMPS would have requested at a run init, for deciding when
/// it prints "Neighbor list info ..." (Neighbor::init_pair: when `neigh_modify one` or
/// `page` or any request differs from the previous init's).
#[derive(Clone, Debug, PartialEq)]
pub struct NeighSignature {
    one: usize,
    page: usize,
    requests: Vec<ListRequest>,
}

impl Default for NeighSignature {
    /// LAMMPS starts with the default sizes and no requests, so a deck without any
    /// neighbour list never prints the block.
    fn default() -> Self {
        let d = crate::engine::physics::NeighSettings::default();
        NeighSignature {
            one: d.one,
            page: d.page,
            requests: Vec::new(),
        }
    }
}

/// One neighbour request: its requestor (a pair object or a compute object) and the
/// attributes LAMMPS's `NeighRequest::identical` compares.
#[derive(Clone, Debug, PartialEq)]
struct ListRequest {
    /// `pair <style>` or `compute <style>`, as the block names it.
    label: String,
    /// Pair instance or compute serial.
    instance: u64,
    occasional: bool,
    history: bool,
    /// A full list (coord/atom) rather than a half size one.
    full: bool,
}

impl Engine {
    /// The neighbour requests of this run init, in LAMMPS's order: the pair style's
    /// (Force::init comes first), then the computes that build occasional lists, in
    /// the order they were defined.
    fn neighbor_requests(&self) -> Vec<ListRequest> {
        let mut out = Vec::new();
        let info = self.physics.neighbor_info(&self.world);
        if let Some(style) = &info.pair_style {
            out.push(ListRequest {
                label: format!("pair {style}"),
                instance: self.pair_instance,
                occasional: false,
                history: self.physics.pair_uses_history(),
                full: false,
            });
        }
        for c in &self.computes {
            if !c.style.occasional_list() {
                continue;
            }
            let style = c.style.name();
            out.push(ListRequest {
                label: format!("compute {style}"),
                instance: c.serial,
                occasional: true,
                history: false,
                full: c.style.full_list(),
            });
        }
        out
    }

    /// What an init prints after Force::init (2025: the pair-mixing line) and the lines
    /// the fixes' init produced (2025's fix pour insertion line).
    pub(crate) fn print_init_lines(&mut self, env: &mut Env) {
        if self.physics.neighbor_info(&self.world).pair_style.is_some() {
            let layout = super::thermo::layout_of(self.world.lammps.semantics().log_layout);
            for l in layout.init_lines(self.world.ntypes) {
                env.out.message(&l);
            }
        }
        for l in self.physics.take_init_notes() {
            env.out.message(&l);
        }
    }

    /// Neighbor::print_pairwise_info, when the requests changed since the last block.
    pub(crate) fn print_neighbor_info(&mut self, env: &mut Env) -> Result<(), Diagnostic> {
        let ns = self.physics.neigh_settings();
        let sig = NeighSignature {
            one: ns.one,
            page: ns.page,
            requests: self.neighbor_requests(),
        };
        if sig == self.neigh_printed {
            return Ok(());
        }
        let info = self.physics.neighbor_info(&self.world);
        let g8 = |x: f64| c_format("%.8g", &[FmtArg::Float(x)]).map_err(Diagnostic::from);
        let g = |x: f64| c_format("%g", &[FmtArg::Float(x)]).map_err(Diagnostic::from);
        let newton = if self.world.newton_pair { "on" } else { "off" };
        let layout = self.thermo.layout();
        let mut lines = vec![
            "Neighbor list info ...".to_string(),
            layout.neighbor_update_line(info.every, info.delay, info.check),
            format!(
                "  max neighbors/atom: {}, page size: {}",
                info.one, info.page
            ),
            format!("  master list distance cutoff = {}", g8(info.cutneighmax)?),
            format!("  ghost atom cutoff = {}", g8(info.cutghost)?),
            format!(
                "  binsize = {}, bins = {} {} {}",
                g8(info.binsize)?,
                g(info.bins[0])?,
                g(info.bins[1])?,
                g(info.bins[2])?
            ),
        ];
        let noccasional = sig.requests.iter().filter(|r| r.occasional).count();
        lines.push(format!(
            "  {} neighbor lists, perpetual/occasional/extra = {} {} 0",
            sig.requests.len(),
            sig.requests.len() - noccasional,
            noccasional
        ));
        // Neighbor::morph_copy: an occasional list with the same attributes as the
        // pair's perpetual list (the pair keeps no history) becomes a copy of it
        let pair_plain = sig
            .requests
            .first()
            .filter(|r| !r.occasional && !r.history)
            .is_some();
        for (k, r) in sig.requests.iter().enumerate() {
            let kind = if r.occasional {
                "occasional"
            } else {
                "perpetual"
            };
            let copy = r.occasional && pair_plain && !r.full;
            let from = if copy { ", copy from (1)" } else { "" };
            lines.push(format!("  ({}) {}, {kind}{from}", k + 1, r.label));
            let history = if r.history { ", history" } else { "" };
            if r.full {
                // coord/atom's own full list of point particles
                lines.push(format!("      attributes: full, newton {newton}"));
                lines.push("      pair build: full/bin/atomonly".to_string());
                let d = self.world.dimension;
                lines.push(format!("      stencil: full/bin/{d}d"));
                lines.push("      bin: standard".to_string());
                continue;
            }
            // every granular list is a size list (the pair's, and the computes copy it)
            lines.push(format!(
                "      attributes: half, newton {newton}, size{history}"
            ));
            if copy {
                lines.push("      pair build: copy".to_string());
                lines.push("      stencil: none".to_string());
                lines.push("      bin: none".to_string());
            } else {
                lines.push(format!(
                    "      pair build: {}",
                    layout.pair_build(&info.pair_build)
                ));
                lines.push(format!("      stencil: {}", info.stencil));
                lines.push(format!("      bin: {}", info.bin));
            }
        }
        for l in &lines {
            env.out.message(l);
        }
        self.neigh_printed = sig;
        Ok(())
    }

    /// Finish::end's statistics after `Loop time` (and Performance). The CPU-use line
    /// and the timing table are left out: lmp-rs does not time its sections.
    pub(crate) fn print_run_summary(&self, env: &mut Env) -> Result<(), Diagnostic> {
        let nlocal = self.world.atoms.len() as f64;
        let info = self.physics.neighbor_info(&self.world);
        let (total, builds, dangerous) = self.physics.neighbor_stats();
        // a deck without a pair style has no list (LAMMPS counts 0)
        let total = if info.pair_style.is_some() {
            total as f64
        } else {
            0.0
        };
        // with a zero ghost cutoff LAMMPS still images atoms lying exactly on a lower
        // periodic face, which lmp-rs does not: leave out a count it cannot vouch for
        let nghost = (info.cutghost > 0.0 || nlocal == 0.0).then_some(info.nghost as f64);
        // Finish::end: the first full list's size as last built, and the larger count
        let full = self
            .computes
            .iter()
            .find(|c| c.style.full_list())
            .map(|c| c.style.full_neighs().unwrap_or(0) as f64);
        let stats = RunStats {
            nlocal,
            nghost,
            neighs: total,
            full_neighs: full,
            builds,
            dangerous,
            check: info.check,
        };
        for l in self.thermo.layout().summary_lines(&stats)? {
            env.out.message(&l);
        }
        Ok(())
    }
}
