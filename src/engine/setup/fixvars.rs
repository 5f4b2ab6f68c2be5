//! Variables for the fixes' `v_name` arguments during a run (fix setforce, aveforce,
//! gravity, move variable): the physics step asks for values at the hook where LAMMPS
//! evaluates them, and this side answers with the interpreter's variables.
//!
//! While a step runs the engine's physics and world are moved out of it (the step owns
//! them); each evaluation swaps the world back in. So a variable evaluated for a fix sees
//! the current atoms, box, step and time; a reference to a compute or a fix value there
//! is an error (`Engine::in_fix_vars`), not a silently empty value.

use crate::diag::Diagnostic;
use crate::engine::physics::fix::{FixVars, VarStyle};
use crate::engine::physics::ForceFlags;
use crate::engine::state::world::World;
use crate::engine::Engine;
use crate::script::vars::variables::Variables;
use crate::script::vars::EvalError;

struct Hook<'a> {
    engine: &'a mut Engine,
    vars: &'a mut Variables,
}

impl Hook<'_> {
    fn with_world<T>(&mut self, world: &mut World, f: impl FnOnce(&mut Self) -> T) -> T {
        std::mem::swap(&mut self.engine.world, world);
        let r = f(self);
        std::mem::swap(&mut self.engine.world, world);
        r
    }
}

impl FixVars for Hook<'_> {
    fn style(&self, name: &str) -> VarStyle {
        if self.vars.is_atom_style(name) {
            VarStyle::Atom
        } else if self.vars.is_equal_style(name) {
            VarStyle::Equal
        } else if self.vars.exists(name) {
            VarStyle::Other
        } else {
            VarStyle::Missing
        }
    }

    fn equal(&mut self, world: &mut World, name: &str) -> Result<f64, EvalError> {
        self.with_world(world, |h| h.vars.evaluate_equal(name, &mut *h.engine))
    }

    fn atom(&mut self, world: &mut World, name: &str) -> Result<Vec<f64>, EvalError> {
        self.with_world(world, |h| h.vars.evaluate_atom(name, &mut *h.engine))
    }

    fn post_integrate_due(&self, step: i64) -> bool {
        self.engine.dynamic_groups_due(step)
    }

    fn post_integrate(&mut self, world: &mut World, setup: bool) -> Result<(), EvalError> {
        self.with_world(world, |h| h.engine.update_dynamic_groups(h.vars, setup))
    }
}

impl Engine {
    /// Move physics and world out, run `f` with a variable hook, put them back.
    fn with_fix_vars(
        &mut self,
        vars: &mut Variables,
        f: impl FnOnce(
            &mut crate::engine::physics::Physics,
            &mut World,
            &mut dyn FixVars,
        ) -> Result<(), Diagnostic>,
    ) -> Result<(), Diagnostic> {
        let mut physics = std::mem::take(&mut self.physics);
        let mut world = std::mem::take(&mut self.world);
        self.in_fix_vars = true;
        let r = {
            let mut hook = Hook { engine: self, vars };
            f(&mut physics, &mut world, &mut hook)
        };
        self.in_fix_vars = false;
        self.world = world;
        self.physics = physics;
        r
    }

    /// Physics run setup, with variables when a fix needs them.
    pub(crate) fn physics_setup(
        &mut self,
        flags: ForceFlags,
        vars: &mut Variables,
    ) -> Result<(), Diagnostic> {
        self.check_dynamic_groups(vars)?;
        if !self.physics.fixes_need_vars() && self.dynamic_groups.is_empty() {
            return self.physics.setup(&mut self.world, flags);
        }
        self.with_fix_vars(vars, |p, w, v| p.setup_with(w, flags, v))
    }

    /// One physics step, with variables when a fix needs them.
    pub(crate) fn physics_step(
        &mut self,
        flags: ForceFlags,
        vars: &mut Variables,
    ) -> Result<(), Diagnostic> {
        if !self.physics.fixes_need_vars() && !self.dynamic_groups_due(self.world.ntimestep + 1) {
            return self.physics.step(&mut self.world, flags);
        }
        self.with_fix_vars(vars, |p, w, v| p.step_with(w, flags, v))
    }
}
