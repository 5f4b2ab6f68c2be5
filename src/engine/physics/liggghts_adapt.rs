//! The physics side's door to LIGGGHTS's `fix adapt` (fix/adapt.rs): its pre_force, at
//! the run setup and in the steps it is due, after the neighbour decision and before
//! the forces; the owned particles are reloaded with their new size and mass.

use super::fix::adapt::Adapt;
use super::fix::FixVars;
use super::Physics;
use crate::diag::Diagnostic;
use crate::engine::state::world::World;

impl Physics {
    /// FixAdapt::setup_pre_force (`setup`) or pre_force of every fix adapt, in fix order.
    pub(super) fn adapt_pre_force(
        &mut self,
        world: &mut World,
        vars: &mut dyn FixVars,
        setup: bool,
    ) -> Result<(), Diagnostic> {
        let mut changed = false;
        for k in 0..self.fixes.len() {
            let bit = self.fixes[k].group_bit;
            let Some(a) = self.fixes[k].get::<Adapt>().cloned() else {
                continue;
            };
            if setup && !super::pair::liggghts::is_liggghts_deck(self) {
                return Err(Diagnostic::error(
                    "fix adapt is supported by lmp-rs in LIGGGHTS decks only (LAMMPS's fix adapt is not supported yet)",
                ));
            }
            if a.due(world.ntimestep, setup) {
                a.change(world, bit, vars)?;
                changed = true;
            }
        }
        if changed {
            // owned atoms now; ghosts at the next step's communication (radius included)
            self.run.p.load_local(&world.atoms);
            self.run.p.invalidate_static();
        }
        Ok(())
    }
}
