//! Support rows for the setup/output commands and styles of the engine, in the shape of
//! [`crate::registry::Entry`], for the registry table (`lmp-rs styles`, README).

use crate::registry::{e, Entry, Kind, Support};

use Kind::*;
use Support::*;

pub const ENTRIES: &[Entry] = &[
    e("units", Command, Partial, "si, lj; other unit styles refused"),
    e("dimension", Command, Full, ""),
    e("boundary", Command, Full, "p, f, s, m per face (shrink-wrap at setup and every reneighbouring)"),
    e("change_box", Command, Partial, "x/y/z final, delta, scale; boundary, ortho, set, remap, units; volume and triclinic refused"),
    e("atom_style", Command, Partial, "sphere only"),
    e("atom_modify", Command, Partial, "map, sort, id yes; first refused"),
    e("comm_modify", Command, Partial, "vel, cutoff, mode single"),
    e("newton", Command, Full, ""),
    e("timestep", Command, Full, ""),
    e("lattice", Command, Full, "all styles; origin, orient, spacing, a1-a3, basis"),
    e("region", Command, Partial, "block, sphere, cylinder, plane, union, intersect; units, side, move, rotate (equal-style v_), open, delete; variable shape parameters refused"),
    e("create_box", Command, Partial, "orthogonal; bond/angle keywords refused"),
    e("create_atoms", Command, Partial, "box, region, single; basis, units, remap; random/mol/var refused"),
    e("set", Command, Partial, "type, type/fraction, x y z, vx vy vz, mass, diameter, density, density/disc, omega (constants or v_); type/ratio, type/subset, image refused"),
    e("group", Command, Partial, "type, id (lists, ranges, conditions), region, union, subtract, intersect, delete, clear, empty, dynamic (region, var, every), static"),
    e("velocity", Command, Partial, "create (dist, mom, loop all/local, sum), set (units, sum, NULL, v_), zero linear; rot yes, loop geom, temp/bias, scale, ramp refused"),
    e("reset_timestep", Command, Full, ""),
    e("run", Command, Partial, "N, upto, start, stop, pre, post; every refused"),
    e("thermo", Command, Full, ""),
    e("thermo_style", Command, Partial, "one, custom; multi/yaml refused"),
    e("thermo_modify", Command, Partial, "norm, format, lost, flush, temp; press refused"),
    e("compute", Command, Full, ""),
    e("uncompute", Command, Full, ""),
    e("compute_modify", Command, Full, "extra/dof, dynamic/dof"),
    e("processors", Command, Partial, "1 process: * or 1 per axis; grid/map keywords refused"),
    e("dump", Command, Full, ""),
    e("dump_modify", Command, Partial, "sort id/off, format, every, first, flush"),
    e("undump", Command, Full, ""),
    e("write_dump", Command, Full, "custom and atom styles"),
    e("read_data", Command, Partial, "atom_style sphere, new box only; add/offset/shift/extra refused"),
    e("write_data", Command, Partial, "noinit; init wraps atoms periodically but runs no physics init (wall/gran tsuji re-conversion not reproduced)"),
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
    e("block", Region, Full, ""),
    e("sphere", Region, Full, ""),
    e("cylinder", Region, Full, ""),
    e("prism", Region, No, ""),
    e("cone", Region, No, ""),
    e("plane", Region, Full, ""),
    e("union", Region, Full, "sub-regions copied at definition"),
    e("intersect", Region, Full, "sub-regions copied at definition"),
    e("balance", Fix, Full, "one process: nothing to redistribute; scalar 0 as lmp on 1 rank"),
];

#[cfg(test)]
mod tests {
    use super::*;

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
