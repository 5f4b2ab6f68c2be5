//! `pair_style granular` as a [`Pair`]: the facade's calls, mapped onto the style's own
//! methods (granular.rs) and, where run setup chose one, the specialised kernel.

use std::any::Any;

use super::{ComputeCtx, PairGranular};
use crate::diag::Diagnostic;
use crate::engine::physics::contact::law::Normal;
use crate::engine::physics::contact::stability::ContactLaw;
use crate::engine::physics::contact::validate;
use crate::engine::physics::pair::{ForceCall, Pair, PairInit};
use crate::engine::state::world::World;
use crate::script::command::Command;

/// `pair_style granular [cutoff]`, under the run's LAMMPS release.
pub(crate) fn new_style(cmd: &Command, world: &World) -> Result<Box<dyn Pair>, Diagnostic> {
    let p = PairGranular::new(cmd, world.ntypes)?.under(world.lammps.semantics());
    Ok(Box::new(p))
}

impl Pair for PairGranular {
    fn name(&self) -> &'static str {
        "granular"
    }

    fn restyle(&mut self, cmd: &Command, _world: &World) -> Result<(), Diagnostic> {
        self.settings(cmd)
    }

    fn coeff(&mut self, cmd: &Command, world: &World) -> Result<(), Diagnostic> {
        validate::granular_models(cmd.args.get(2..).unwrap_or(&[]), "pair_coeff")?;
        if self.ntypes != world.ntypes {
            // pair_style came before create_box: allocate now (LAMMPS allocates at the
            // first pair_coeff).
            self.ntypes = world.ntypes;
            self.coeffs = vec![None; (world.ntypes + 1) * (world.ntypes + 1)];
        }
        PairGranular::coeff(self, cmd)
    }

    fn init(&mut self, ctx: &PairInit) -> Result<Vec<f64>, Diagnostic> {
        PairGranular::init(self, ctx.dynamic_radius, ctx.frozen_radius)
    }

    fn init_subset(&mut self, ctx: &PairInit, used: &[bool]) -> Result<Vec<f64>, Diagnostic> {
        self.init_pairs(ctx.dynamic_radius, ctx.frozen_radius, Some(used))
    }

    fn compute(&self, call: ForceCall) {
        match call.kernel {
            Some((model, hot)) => hot.compute(
                model,
                call.p,
                call.list,
                call.hist,
                call.touch,
                call.dt,
                call.history_update,
                call.newton,
                call.freeze_bit,
                call.twod,
                call.acc,
            ),
            None => {
                let ctx = ComputeCtx {
                    dt: call.dt,
                    history_update: call.history_update,
                    newton_pair: call.newton,
                    freeze_group_bit: call.freeze_bit,
                };
                PairGranular::compute(
                    self, call.p, call.list, call.hist, call.touch, &ctx, call.acc,
                );
            }
        }
    }

    fn history_layout(&self) -> (usize, bool, bool) {
        (
            self.layout.size,
            self.layout.beyond_contact,
            self.layout.rescale,
        )
    }

    fn contact_law(&self, i: usize, j: usize, r_star: f64) -> Option<ContactLaw> {
        let c = self.coeff_at(i, j)?;
        Some(match c.normal {
            Normal::Hooke => ContactLaw::Hooke { kn: c.kn },
            // kn is (4/3)·E* for the material models and F = kn·sqrt(R*)·δ^{3/2} for
            // plain hertz, so E* = 3/4·kn throughout
            _ => ContactLaw::Hertz {
                e_star: 0.75 * c.kn,
                r_star,
            },
        })
    }

    fn lammps_only(&self) -> Option<&'static str> {
        Some("pair_style granular")
    }

    fn as_any(&self) -> &dyn Any {
        self
    }

    fn clone_box(&self) -> Box<dyn Pair> {
        Box::new(self.clone())
    }
}
