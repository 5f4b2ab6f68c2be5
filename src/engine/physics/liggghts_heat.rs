//! The physics side's door to LIGGGHTS's `fix heat/gran` (fix/heat_gran.rs): its run
//! init (materials from fix property/global), the conduction pass over the pair's
//! neighbour list after the forces, the per-atom properties dumps and `set` read and
//! write (`Temp`, `heatFlux`, `heatSource`, and the fix's own ID for Temp).

use super::fix::heat_gran::HeatGran;
use super::Physics;
use crate::diag::Diagnostic;
use crate::engine::state::world::World;

/// The per-atom properties a heat/gran fix creates (LIGGGHTS's property/atom fixes).
pub const PROPERTIES: &[&str] = &["Temp", "heatFlux", "heatSource"];

impl Physics {
    /// FixHeatGranCond::init of each heat/gran fix (run init); LIGGGHTS allows one.
    pub(super) fn heat_init(&mut self, world: &World) -> Result<(), Diagnostic> {
        let gran = self.pair.as_ref().is_some_and(|p| p.pair().is_liggghts());
        let n = self
            .fixes
            .iter()
            .filter(|f| f.get::<HeatGran>().is_some())
            .count();
        if n > 1 {
            return Err(Diagnostic::error(
                "Fix heat/gran (id ...): cannot have more than one fix of this style",
            ));
        }
        for f in &mut self.fixes {
            if let Some(h) = f.get_mut::<HeatGran>() {
                // LIGGGHTS sums the ghosts' share into their owners by reverse
                // communication under newton on; lmp-rs does not reproduce that order
                if world.newton_pair {
                    return Err(Diagnostic::error(
                        "fix heat/gran with newton on is not supported by lmp-rs yet",
                    )
                    .with_help("LIGGGHTS accepts it; use `newton off` (tangential history needs it anyway)"));
                }
                h.resolve(&self.liggghts_props, world, gran)?;
            }
        }
        Ok(())
    }

    /// The conduction of the heat/gran fix `k` of this step (its post_force).
    pub(super) fn heat_conduct(&mut self, k: usize, newton_pair: bool) {
        let run = &self.run;
        if let Some(f) = self.fixes.get_mut(k) {
            let bit = f.group_bit;
            if let Some(h) = f.get_mut::<HeatGran>() {
                h.conduct(&run.p, &run.list, bit, newton_pair);
            }
        }
    }

    /// Whether `name` (after `f_`) is a per-atom heat property here: a heat/gran fix's
    /// ID or one of [`PROPERTIES`] while a heat/gran fix exists.
    pub fn is_heat_property(&self, name: &str) -> bool {
        self.fixes
            .iter()
            .any(|f| f.get::<HeatGran>().is_some() && (f.id == name || PROPERTIES.contains(&name)))
    }

    /// The per-atom values of heat property `name` in the atoms' order.
    pub fn heat_property(&mut self, name: &str, tags: &[i64]) -> Option<Vec<f64>> {
        for f in &mut self.fixes {
            let own = f.id == name;
            if let Some(h) = f.get_mut::<HeatGran>() {
                return h.property(if own { "Temp" } else { name }, tags);
            }
        }
        None
    }

    /// `set ... property/atom NAME V` (V read as C's atof, as LIGGGHTS does): None when
    /// no such property exists.
    pub fn set_heat_property(
        &mut self,
        name: &str,
        tags: &[i64],
        select: &[bool],
        text: &str,
    ) -> Option<usize> {
        let v = super::fix::template_sphere::atof(text);
        if !PROPERTIES.contains(&name) {
            return None;
        }
        for f in &mut self.fixes {
            if let Some(h) = f.get_mut::<HeatGran>() {
                return Some(h.set_property(name, tags, select, v));
            }
        }
        None
    }
}
