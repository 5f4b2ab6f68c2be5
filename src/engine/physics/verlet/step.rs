//! One timestep (`Verlet::run`'s loop body) and the neighbour decision.

use rayon::prelude::*;

use super::pbc;
use crate::diag::Diagnostic;
use crate::engine::physics::fix::{self, Fix, StepRole};
use crate::engine::physics::{parallel, ForceFlags, Physics};
use crate::engine::state::world::World;

impl Physics {
    /// [`Physics::step`] with the variables the fixes' `v_` arguments name (such steps
    /// run serially: the evaluator stays on this thread).
    pub fn step_with(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        vars: &mut dyn fix::FixVars,
    ) -> Result<(), Diagnostic> {
        let par = parallel::step_is_parallel(world.atoms.len());
        let pool_thread = rayon::current_thread_index().is_some();
        if self.fixes.iter().any(Fix::has_vars) || vars.post_integrate_due(world.ntimestep + 1) {
            // Variables are evaluated on this thread: parallel loops only if it is a
            // worker itself (the command-line pool makes the main thread worker 0).
            return parallel::with_parallel(par && pool_thread, || {
                self.step_in_pool(world, flags, vars)
            });
        }
        // The step's parallel loops run on rayon's pool, only with several threads and
        // enough atoms. From a thread outside the pool the step is handed to a worker
        // (one cross-thread hand-off per step).
        if par && !pool_thread {
            return rayon::scope(|_| {
                parallel::with_parallel(true, || self.step_in_pool(world, flags, &mut fix::NoVars))
            });
        }
        parallel::with_parallel(par, || self.step_in_pool(world, flags, vars))
    }

    pub(in crate::engine::physics) fn step_in_pool(
        &mut self,
        world: &mut World,
        flags: ForceFlags,
        vars: &mut dyn fix::FixVars,
    ) -> Result<(), Diagnostic> {
        // A run without setup after the atom count changed would index stale lists.
        if !self.run.ready || world.atoms.len() != self.run.xhold.len() {
            self.setup_with(world, flags, vars)?;
        }
        let Some(domain) = world.domain.clone() else {
            return Err(Diagnostic::error(
                "Run command before simulation box is defined",
            ));
        };
        world.ntimestep += 1;
        let dt = self.run.dt;
        let ftm2v = world.units.ftm2v;
        let ntimestep = world.ntimestep;
        for k in 0..self.fixes.len() {
            let f = &mut self.fixes[k];
            if f.has_vars() {
                f.update_vars(world, vars, true)?;
            }
            f.initial_integrate(&mut world.atoms, ntimestep, dt, ftm2v, Some(&domain));
            self.move_mesh_step(k);
        }
        if vars.post_integrate_due(ntimestep) {
            vars.post_integrate(world, false)
                .map_err(Diagnostic::from)?;
        }
        let rebuilt = self.decide(world);
        if rebuilt {
            // FixNeighHistory::pre_exchange_newton's reverse communication, which
            // LAMMPS 2021's CommTiled lacks
            if world.comm_tiled && world.newton_pair && self.run.use_history {
                return Err(Diagnostic::error(
                    "Reverse comm fix variable not yet supported by CommTiled",
                ));
            }
            let partners = if self.run.use_history {
                Some(self.take_history())
            } else {
                None
            };
            self.pre_exchange(world, &domain)?;
            pbc(&mut world.atoms, &domain, self.run.comm.vremap.as_ref());
            let domain = self.shrink_wrap(world, domain)?;
            let sort_due = ntimestep >= self.run.nextsort;
            self.rebuild(world, &domain, partners, sort_due)?;
            self.run.ready = true;
        } else {
            if self.run.p.load_step(&world.atoms) {
                self.run.comm.forward(&mut self.run.p);
            } else {
                self.run.comm.forward_moving(&mut self.run.p);
            }
        }
        self.mesh_pre_force(ntimestep, rebuilt);
        self.adapt_pre_force(world, vars, false)?;
        self.compute_forces(world, flags, true);
        self.post_force_fixes(world, vars)?;
        for f in &mut self.fixes {
            f.final_integrate(&mut world.atoms, dt, ftm2v);
        }
        self.check_timestep_end_of_step(world)?;
        if !self.deform_by_caller {
            self.deform_end_of_step(world);
        }
        Ok(())
    }

    /// The fixes' post_force hooks of a step. After the 2-D kernel, the first enforce2d
    /// (only integrators before it) is a no-op (HotState::used_2d): skipped.
    fn post_force_fixes(
        &mut self,
        world: &mut World,
        vars: &mut dyn fix::FixVars,
    ) -> Result<(), Diagnostic> {
        let ntimestep = world.ntimestep;
        let mut skip2d = self.run.hot_model.is_some() && self.run.hot.used_2d();
        // heat/gran reads the neighbour list: its conduction is a pass of its own, at
        // its place among the fixes (no other fix reads the temperatures)
        for k in 0..self.fixes.len() {
            if self.fixes[k].get::<fix::heat_gran::HeatGran>().is_some() {
                self.heat_conduct(k, world.newton_pair);
            }
        }
        for k in 0..self.fixes.len() {
            if self.mesh_wall_post_force(k, &mut world.atoms, false) {
                skip2d = false;
                continue;
            }
            let f = &mut self.fixes[k];
            let role = f.imp.step_role();
            if skip2d && role == StepRole::Enforce2d && !f.has_vars() {
                skip2d = false;
                continue;
            }
            skip2d &= role == StepRole::Integrator;
            if f.has_vars() {
                f.update_vars(world, vars, false)?;
            }
            f.post_force(&mut world.atoms, ntimestep, false)?;
        }
        Ok(())
    }

    /// Whether, after the pair forces, the first fix to touch forces is `fix enforce2d`
    /// over every atom, in a 2-D run: it overwrites f_z, τ_x and τ_y with +0 before
    /// anything reads them, so a kernel may store +0 there instead of computing them.
    /// Fixes that only integrate (nve, nve/sphere, move) come before forces are read;
    /// any other fix before it disables this.
    pub(in crate::engine::physics) fn enforce2d_first(&self, world: &World) -> bool {
        if world.dimension != 2 {
            return false;
        }
        for f in &self.fixes {
            match f.imp.step_role() {
                StepRole::Integrator => {}
                StepRole::Enforce2d => {
                    return world.atoms.mask.iter().all(|&m| m & f.group_bit != 0);
                }
                StepRole::Other => return false,
            }
        }
        false
    }

    /// LIGGGHTS's `check_distance` with `radvary`: an atom triggers when its radius
    /// changed by more than the trigger distance δ, or it moved more than δ less the
    /// growth: |Δx|² > δ² − 2Δr δ + Δr².
    fn radvary_moved(
        rs: &mut super::RunState,
        world: &World,
        deltasq: f64,
        first_check: i64,
    ) -> bool {
        let delta = deltasq.sqrt();
        let a = &world.atoms;
        let mut flag = a.x.len() != rs.xhold.len() || a.radius.len() != rs.rhold.len();
        if !flag {
            for i in 0..a.x.len() {
                let (x, h) = (a.x[i], rs.xhold[i]);
                let dx = x[0] - h[0];
                let dy = x[1] - h[1];
                let dz = x[2] - h[2];
                let delr = a.radius[i] - rs.rhold[i];
                let rsq = dx * dx + dy * dy + dz * dz;
                let delrsq = delr * delr;
                if delrsq > deltasq || rsq > deltasq - 2. * delr * delta + delrsq {
                    flag = true;
                }
            }
        }
        if flag && rs.ago == first_check {
            rs.ndanger += 1;
        }
        flag
    }

    /// `Neighbor::decide` + `check_distance`.
    pub(in crate::engine::physics) fn decide(&mut self, world: &World) -> bool {
        // a fix that inserts atoms forces the rebuild (before `ago` advances)
        let n = world.ntimestep;
        if self.fixes.iter().any(|f| f.imp.forces_reneighbor(n)) {
            return true;
        }
        let box_sq = self.box_trigger_sq(world);
        let rs = &mut self.run;
        rs.ago += 1;
        let (every, delay) = (
            self.neigh.every,
            self.neigh.delay_in(world.lammps.semantics()),
        );
        if rs.ago >= delay && rs.ago % every == 0 {
            if self.neigh.once {
                return false;
            }
            if !self.neigh.check {
                return true;
            }
            let triggersq = box_sq.unwrap_or(0.25 * rs.skin * rs.skin);
            if rs.radvary {
                return Self::radvary_moved(rs, world, triggersq, every.max(delay));
            }
            let moved = |(x, h): (&[f64; 3], &[f64; 3])| {
                let dx = x[0] - h[0];
                let dy = x[1] - h[1];
                let dz = x[2] - h[2];
                dx * dx + dy * dy + dz * dz > triggersq
            };
            // Parallel over atoms (an OR is the same for any split).
            let flag = world.atoms.x.len() != rs.xhold.len()
                || if parallel::in_pool() {
                    world
                        .atoms
                        .x
                        .par_iter()
                        .zip(rs.xhold.par_iter())
                        .with_min_len(4096)
                        .any(moved)
                } else {
                    world.atoms.x.iter().zip(rs.xhold.iter()).any(moved)
                };
            if flag && rs.ago == every.max(delay) {
                rs.ndanger += 1;
            }
            flag
        } else {
            false
        }
    }
}
