//! The force computation of a step or a run setup (`Verlet::force_clear`, the pair's
//! compute, `comm->reverse_comm`): the pair style's forces on owned + ghost atoms, the
//! ghosts' parts summed back onto their owners.

use super::RunState;
use crate::engine::physics::neighbor::NeighList;
use crate::engine::physics::pair::classic::ClassicPair;
use crate::engine::physics::pair::granular::ComputeCtx;
use crate::engine::physics::pair::liggghts::PairGran;
use crate::engine::physics::particles::{ForceAccum, Particles};
use crate::engine::physics::{parallel, ForceFlags, PairStyle, Physics};
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;

/// The compute of the half-list pair styles that take the run state's arguments as they
/// are (`gran/*` and LIGGGHTS's `gran`).
type HalfListCompute<P> =
    fn(&P, &Particles, &NeighList, &mut [f64], &mut [bool], f64, bool, bool, u32, &mut ForceAccum);

impl Physics {
    pub(in crate::engine::physics) fn compute_forces(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        history_update: bool,
    ) {
        let newton = world.newton_pair;
        let rs = &mut self.run;
        rs.newton = newton;
        // One buffer each for the atoms' f and τ and the evaluation's (owned + ghost):
        // the atoms' are handed over here (their values are recomputed from scratch)
        // and come back below; the per-atom virial likewise reuses the last one's.
        let handed = world.atoms.f.len() == rs.p.nlocal && world.atoms.torque.len() == rs.p.nlocal;
        if handed {
            rs.acc.f = std::mem::take(&mut world.atoms.f);
            rs.acc.torque = std::mem::take(&mut world.atoms.torque);
        }
        if flags.virial_atom {
            rs.acc.vatom = std::mem::take(&mut rs.vatom);
        } else {
            // only the step that tallied it reads it (compute stress/atom, restart)
            rs.vatom = Vec::new();
        }
        let nall = rs.p.nall();
        let overwrite = matches!(self.pair, Some(PairStyle::Granular(_))) && rs.hot_model.is_some();
        if overwrite {
            rs.acc.prepare(nall, flags.virial_global, flags.virial_atom);
        } else {
            rs.acc.clear(nall, flags.virial_global, flags.virial_atom);
        }
        if let Some(pair) = &self.pair {
            pair_forces(pair, rs, history_update, newton);
        }
        if newton {
            rs.comm.reverse(&mut rs.acc);
        }
        hand_back(rs, &mut world.atoms, flags, handed, newton);
    }
}

/// The pair style's forces (and virial, when `rs.acc` asks) on owned + ghost atoms.
fn pair_forces(pair: &PairStyle, rs: &mut RunState, history_update: bool, newton: bool) {
    match pair {
        PairStyle::Granular(pair) => {
            if let Some(model) = &rs.hot_model {
                rs.hot.compute(
                    model,
                    &rs.p,
                    &rs.list,
                    &mut rs.hist,
                    &mut rs.touch,
                    rs.dt,
                    history_update,
                    newton,
                    rs.freeze_bit,
                    rs.twod,
                    &mut rs.acc,
                );
            } else {
                let ctx = ComputeCtx {
                    dt: rs.dt,
                    history_update,
                    newton_pair: newton,
                    freeze_group_bit: rs.freeze_bit,
                };
                pair.compute(
                    &rs.p,
                    &rs.list,
                    &mut rs.hist,
                    &mut rs.touch,
                    &ctx,
                    &mut rs.acc,
                );
            }
        }
        PairStyle::Classic(pair) => {
            // gran/hooke with newton on: LAMMPS sums the global virial as F·r over owned
            // + ghost atoms after the pair loop, not pair by pair.
            let fdotr = pair.uses_fdotr(newton) && rs.acc.virial_global;
            if fdotr {
                rs.acc.virial_global = false;
            }
            half_list(pair, ClassicPair::compute, rs, history_update, newton);
            if fdotr {
                rs.acc.virial_global = true;
                rs.acc.virial_fdotr(&rs.p);
            }
        }
        PairStyle::Liggghts(pair) => half_list(pair, PairGran::compute, rs, history_update, newton),
    }
}

/// Calls a [`HalfListCompute`] with the run state's list, history and accumulators.
fn half_list<P>(
    pair: &P,
    compute: HalfListCompute<P>,
    rs: &mut RunState,
    history_update: bool,
    newton: bool,
) {
    compute(
        pair,
        &rs.p,
        &rs.list,
        &mut rs.hist,
        &mut rs.touch,
        rs.dt,
        history_update,
        newton,
        rs.freeze_bit,
        &mut rs.acc,
    );
}

/// The owned atoms' f and τ (and virial) back into the atoms: the buffers themselves
/// when `handed` (truncated to the owned atoms), else copies.
fn hand_back(rs: &mut RunState, atoms: &mut Atoms, flags: ForceFlags, handed: bool, newton: bool) {
    let nlocal = rs.p.nlocal;
    if handed {
        atoms.f = std::mem::take(&mut rs.acc.f);
        atoms.torque = std::mem::take(&mut rs.acc.torque);
        atoms.f.truncate(nlocal);
        atoms.torque.truncate(nlocal);
    } else {
        parallel::copy_par(&mut atoms.f[..nlocal], &rs.acc.f[..nlocal]);
        parallel::copy_par(&mut atoms.torque[..nlocal], &rs.acc.torque[..nlocal]);
    }
    if flags.virial_global {
        rs.virial = rs.acc.virial;
    }
    if flags.virial_atom {
        if newton {
            rs.comm.reverse_vatom(&mut rs.acc.vatom);
        }
        rs.vatom = std::mem::take(&mut rs.acc.vatom);
        rs.vatom.truncate(nlocal);
    }
}
