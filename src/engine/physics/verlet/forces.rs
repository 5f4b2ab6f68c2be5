//! The force computation of a step or a run setup (`Verlet::force_clear`, the pair's
//! compute, `comm->reverse_comm`): the pair style's forces on owned + ghost atoms, the
//! ghosts' parts summed back onto their owners.

use super::RunState;
use crate::engine::physics::pair::ForceCall;
use crate::engine::physics::{parallel, ForceFlags, PairStyle, Physics};
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;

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
        // only pair granular's kernel writes every slot of the accumulators itself
        let overwrite = rs.hot_model.is_some();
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
    pair.pair().compute(ForceCall {
        p: &rs.p,
        list: &rs.list,
        hist: &mut rs.hist,
        touch: &mut rs.touch,
        dt: rs.dt,
        history_update,
        newton,
        freeze_bit: rs.freeze_bit,
        twod: rs.twod,
        acc: &mut rs.acc,
        kernel: rs.hot_model.as_ref().map(|m| (m, &mut rs.hot)),
    });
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
