//! Support rows of the engine's commands and styles for the registry table (`lmp-rs
//! styles`, README). The setup and region rows now live beside their code as `REGISTRY`
//! consts (LAYOUT rule 4) and are joined here in their old order; OUTPUT's rows (and
//! fix balance's) are still written here.

use crate::registry::{e, Entry, Kind, Support};

use Kind::*;
use Support::*;

/// OUTPUT's rows: `run` and the thermo and compute commands (run.rs, thermo.rs,
/// compute.rs are OUTPUT's files; the integrator moves these beside their code).
const OUTPUT_RUN: &[Entry] = &[
    e(
        "run",
        Command,
        Partial,
        "N, upto, start, stop, pre, post; every refused",
    ),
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
    e("compute", Command, Full, ""),
    e("uncompute", Command, Full, ""),
    e("compute_modify", Command, Full, "extra/dof, dynamic/dof"),
];

/// OUTPUT's rows: the dump commands (dump.rs).
const OUTPUT_DUMP: &[Entry] = &[
    e("dump", Command, Full, ""),
    e(
        "dump_modify",
        Command,
        Partial,
        "sort id/off, format, every, first, flush",
    ),
    e("undump", Command, Full, ""),
    e("write_dump", Command, Full, "custom and atom styles"),
];

/// OUTPUT's rows: restart commands (restart.rs), compute and dump styles.
const OUTPUT_STYLES: &[Entry] = &[
    e("write_restart", Command, Partial, "noinit; `*` = step; lmp-rs's own versioned JSON format (not LAMMPS binary); fileper/nfile refused"),
    e("read_restart", Command, Partial, "lmp-rs restart files; the next run continues bit for bit (fixes with the same ID and style get their state back)"),
    e("restart", Command, Partial, "0, N file (`*` = step), N file1 file2 (toggled); fileper/nfile refused"),
    e("temp", Compute, Full, ""),
    e("temp/sphere", Compute, Partial, "dof all|rotate; bias refused"),
    e("ke", Compute, Full, ""),
    e("erotate/sphere", Compute, Full, "inertia 0.4 always, as LAMMPS"),
    e("pe", Compute, Partial, "0: granular pair styles tally no energy"),
    e("pressure", Compute, Partial, "temp-ID or NULL, ke, virial/pair; pair/hybrid refused"),
    e("stress/atom", Compute, Full, "temp-ID or NULL (no velocity bias), ke, pair, virial"),
    e("contact/atom", Compute, Full, ""),
    e("property/atom", Compute, Partial, "id type mass radius diameter x y z xu yu zu ix iy iz vx vy vz fx fy fz omegax.. tqx.."),
    e("pair/local", Compute, Partial, "dist eng force fx fy fz p1..p12, cutoff type|radius; granular pair styles"),
    e("reduce", Compute, Partial, "sum sumsq min max ave avesq of x v f, per-atom c_ and atom-style v_; replace refused"),
    e("custom", Dump, Partial, "atom attributes, per-atom c_ID/c_ID[i], v_name; f_ refused"),
    e("atom", Dump, Full, "scaled coordinates"),
];

/// `fix balance` (physics/fixes.rs, CORE's).
const FIX_BALANCE: &[Entry] = &[e(
    "balance",
    Fix,
    Full,
    "one process: nothing to redistribute; scalar 0 as lmp on 1 rank",
)];

use crate::engine::geometry::region;
use crate::engine::setup::{change_box, create, datafile, group, lattice, set, settings};

/// The rows as (table, first, end) pieces, in the order they had when they were all in
/// one list here, so that `lmp-rs styles` and README's table keep their order until the
/// integrator reads the `REGISTRY` consts directly. (edit.rs's rows and lattice.rs's
/// style rows are still in `crate::registry::ENTRIES`, so they are not joined here.)
const PARTS: &[(&[Entry], usize, usize)] = &[
    (settings::REGISTRY, 0, 3),
    (change_box::REGISTRY, 0, 1),
    (settings::REGISTRY, 3, 8),
    (lattice::REGISTRY, 0, 1),
    (region::REGISTRY, 0, 1),
    (create::REGISTRY, 0, 2),
    (set::REGISTRY, 0, 1),
    (group::REGISTRY, 0, 1),
    (set::REGISTRY, 1, 2),
    (settings::REGISTRY, 8, 9),
    (OUTPUT_RUN, 0, OUTPUT_RUN.len()),
    (settings::REGISTRY, 9, 10),
    (OUTPUT_DUMP, 0, OUTPUT_DUMP.len()),
    (datafile::REGISTRY, 0, 2),
    (OUTPUT_STYLES, 0, OUTPUT_STYLES.len()),
    (region::REGISTRY, 1, 9),
    (FIX_BALANCE, 0, FIX_BALANCE.len()),
];

const fn joined_len(parts: &[(&[Entry], usize, usize)]) -> usize {
    let mut n = 0;
    let mut k = 0;
    while k < parts.len() {
        n += parts[k].2 - parts[k].1;
        k += 1;
    }
    n
}

const fn join<const N: usize>(parts: &[(&[Entry], usize, usize)]) -> [Entry; N] {
    let mut out = [e("", Command, No, ""); N];
    let mut n = 0;
    let mut k = 0;
    while k < parts.len() {
        let (table, first, end) = parts[k];
        let mut i = first;
        while i < end {
            out[n] = table[i];
            n += 1;
            i += 1;
        }
        k += 1;
    }
    out
}

const JOINED: [Entry; joined_len(PARTS)] = join(PARTS);

pub const ENTRIES: &[Entry] = &JOINED;

#[cfg(test)]
mod tests {
    use super::*;

    /// Every row of every setup/region table is in the registry exactly once (joined
    /// here, or still in `registry::ENTRIES` until the integrator moves it).
    #[test]
    fn every_setup_row_is_registered_once() {
        let all = crate::registry::entries();
        for table in [
            settings::REGISTRY,
            change_box::REGISTRY,
            lattice::REGISTRY,
            region::REGISTRY,
            create::REGISTRY,
            set::REGISTRY,
            group::REGISTRY,
            datafile::REGISTRY,
            crate::engine::setup::edit::REGISTRY,
        ] {
            for row in table {
                let n = all
                    .iter()
                    .filter(|r| r.name == row.name && r.kind == row.kind)
                    .count();
                assert_eq!(n, 1, "{} ({:?})", row.name, row.kind);
                let r = crate::registry::find(row.kind, row.name).expect("row");
                assert_eq!((r.support, r.note), (row.support, row.note), "{}", row.name);
            }
        }
    }

    #[test]
    fn names_are_unique_per_kind() {
        for (i, a) in ENTRIES.iter().enumerate() {
            for b in &ENTRIES[i + 1..] {
                assert!(
                    !(a.name == b.name && a.kind == b.kind),
                    "duplicate {}",
                    a.name
                );
            }
        }
    }
}
