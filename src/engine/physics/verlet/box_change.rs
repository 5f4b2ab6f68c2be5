//! A box that changes during a run (`fix deform`): its init with the run's bounds, its
//! end_of_step, and what the rest of a step then does differently (Verlet's
//! `domain->box_change`: the ghosts' shifts follow the box, the bins are set up again at
//! each reneighbouring, and the neighbour check weighs how far the box faces moved).

use crate::diag::Diagnostic;
use crate::engine::physics::comm::VRemap;
use crate::engine::physics::fix::deform::{Deform, Remap, RunSpan};
use crate::engine::physics::Physics;
use crate::engine::state::world::World;

impl Physics {
    /// The first step of this run, its `start` and its `stop` (update->firststep,
    /// beginstep, endstep), set before the run's setup.
    pub fn set_run_span(&mut self, firststep: i64, beginstep: i64, endstep: i64) {
        self.run_span = RunSpan {
            firststep,
            beginstep,
            endstep,
        };
    }

    /// Whether a fix changes the box size during the run (LAMMPS's box_change).
    pub(in crate::engine::physics) fn box_deforms(&self) -> bool {
        self.fixes
            .iter()
            .any(|f| f.get::<Deform>().is_some_and(Deform::changes_box))
    }

    /// FixDeform::init for each run: at most one fix deform; its start and stop box.
    pub(super) fn deform_init(&mut self, world: &World) -> Result<(), Diagnostic> {
        let count = self
            .fixes
            .iter()
            .filter(|f| f.get::<Deform>().is_some())
            .count();
        if count > 1 {
            return Err(Diagnostic::error("More than one fix deform"));
        }
        let span = self.run_span;
        for f in &mut self.fixes {
            if let (Some(d), Some(domain)) = (f.get_mut::<Deform>(), world.domain.as_ref()) {
                d.init_run(domain, span, world.dt)?;
            }
        }
        self.run.comm.vremap = self.vremap();
        Ok(())
    }

    /// Record, for the fix deform just defined, how many observing fixes precede it.
    pub fn deform_after_observers(&mut self, observers: u64) {
        for f in &mut self.fixes {
            if let Some(d) = f.get_mut::<Deform>() {
                d.observers_before = observers;
            }
        }
    }

    /// The observing fixes (by serial, 1-based) that Modify::end_of_step calls before fix
    /// deform's, when a run's loop hands the deform to the caller
    /// ([`Physics::set_deform_by_caller`]).
    pub fn deform_observers_before(&self) -> Option<u64> {
        self.fixes
            .iter()
            .find_map(|f| f.get::<Deform>().map(|d| d.observers_before))
    }

    /// The run loop calls [`Physics::deform_end_of_step`] itself, between the observing
    /// fixes, instead of the step (the engine's runs; other callers of `step` keep it).
    pub fn set_deform_by_caller(&mut self, yes: bool) {
        self.deform_by_caller = yes;
    }

    /// Modify::end_of_step of fix deform: the new box, then the ghosts' shifts for it.
    pub fn deform_end_of_step(&mut self, world: &mut World) {
        let mut changed = false;
        for f in &mut self.fixes {
            let bit = f.group_bit;
            if let Some(d) = f.get_mut::<Deform>() {
                changed |= d.end_of_step(world, bit);
            }
        }
        if changed {
            if let Some(domain) = world.domain.as_ref() {
                self.run.comm.set_box(domain);
            }
            // trate's edge rates change with the box
            self.run.comm.vremap = self.vremap();
        }
    }

    /// Domain::init's deform_vremap: the fix deform with `remap v`, its rates and group.
    fn vremap(&self) -> Option<VRemap> {
        self.fixes.iter().find_map(|f| {
            let d = f.get::<Deform>()?;
            (d.remap == Remap::V).then_some(VRemap {
                h_rate: d.h_rate,
                group_bit: f.group_bit,
            })
        })
    }

    /// Neighbor::check_distance's trigger² with `boxcheck`: half the skin less how far
    /// the lower and upper box corners moved since the last build, squared.
    pub(super) fn box_trigger_sq(&self, world: &World) -> Option<f64> {
        let domain = world.domain.as_ref()?;
        let periodic = (0..world.dimension).any(|d| domain.periodic(d));
        if !periodic || !self.box_deforms() {
            return None;
        }
        let hold = self.run.borders_domain.as_ref()?;
        let dist = |a: [f64; 3], b: [f64; 3]| {
            let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
            (dx * dx + dy * dy + dz * dz).sqrt()
        };
        let delta1 = dist(domain.lo, hold.lo);
        let delta2 = dist(domain.hi, hold.hi);
        let delta = (0.5 * (self.run.skin - (delta1 + delta2))).max(0.0);
        Some(delta * delta)
    }
}
