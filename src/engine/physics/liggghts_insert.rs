//! The physics side's door to LIGGGHTS's particle insertion (fix/template_sphere.rs,
//! fix/distribution_discrete.rs, fix/insert_pack.rs, fix/insert_rate_region.rs):
//! defining the fixes (they read other fixes and the regions), the insertions of a
//! reneighbouring step's pre_exchange, the first run setup's `FixInsert::setup`, and the
//! radii the pair cutoffs count. Also `fix check/timestep/gran`'s init and end_of_step.

use super::fix::check_timestep_gran::CheckTimestepGran;
use super::fix::distribution_discrete::Distribution;
use super::fix::insert_pack::InsertPack;
use super::fix::insert_stream::InsertStream;
use super::fix::mesh_surface::MeshSurface;
use super::fix::template_sphere::TemplateSphere;
use super::fix::Fix;
use super::Physics;
use crate::diag::Diagnostic;
use crate::engine::geometry::region::Region;
use crate::engine::setup::args;
use crate::engine::state::system::{Atoms, Domain};
use crate::engine::state::world::World;
use crate::script::command::Command;

/// The LIGGGHTS insertion styles defined through [`Physics::fix_liggghts_insertion`].
pub const STYLES: &[&str] = &[
    "particletemplate/sphere",
    "particledistribution/discrete",
    "insert/pack",
    "insert/rate/region",
    "insert/stream",
    "check/timestep/gran",
    "heat/gran",
    "heat/gran/conduction",
    "adapt",
];

/// Whether `cmd` is `fix ID group STYLE ...` of one of [`STYLES`].
pub fn is_insertion_fix(cmd: &Command) -> bool {
    cmd.name.text == "fix"
        && cmd
            .args
            .get(2)
            .is_some_and(|w| STYLES.contains(&w.text.as_str()))
}

impl Physics {
    /// `fix ID group particletemplate/sphere|particledistribution/discrete|insert/pack|
    /// insert/rate/region ...`; returns the WARNING lines LIGGGHTS prints at the command.
    pub fn fix_liggghts_insertion(
        &mut self,
        cmd: &Command,
        world: &World,
        regions: &[Region],
    ) -> Result<Vec<String>, Diagnostic> {
        let id = cmd.arg(0, "fix ID")?;
        let group = cmd.arg(1, "group ID")?;
        let style = cmd.arg(2, "fix style")?;
        world.domain_or_err(cmd, "Fix")?;
        let group_bit = args::group_bit(world, group)?;
        let mut notes = Vec::new();
        let imp: Box<dyn super::fix::FixStyle> = match style.text.as_str() {
            "particletemplate/sphere" => Box::new(TemplateSphere::parse(cmd, group_bit)?),
            "check/timestep/gran" => Box::new(CheckTimestepGran::parse(cmd)?),
            "adapt" => Box::new(super::fix::adapt::Adapt::parse(cmd)?),
            "heat/gran" | "heat/gran/conduction" => {
                Box::new(super::fix::heat_gran::HeatGran::parse(cmd)?)
            }
            "particledistribution/discrete" => {
                let mut d = Distribution::parse(cmd, &self.fixes, group_bit)?;
                notes = std::mem::take(&mut d.warnings);
                Box::new(d)
            }
            "insert/stream" => Box::new(InsertStream::parse(cmd, world, &self.fixes, group_bit)?),
            _ => Box::new(InsertPack::parse(
                cmd,
                world,
                regions,
                &self.fixes,
                group_bit,
            )?),
        };
        let fix = Fix {
            id: id.text.clone(),
            group_bit,
            style: style.text.clone(),
            imp,
        };
        if style.text.starts_with("insert/") {
            self.insertion_defined = true;
        }
        self.install(fix, style)?;
        Ok(notes)
    }

    /// `FixInsert::pre_exchange` of each insertion fix, in fix order. The distribution's
    /// generator is the distribution fix's own (shared by the fixes inserting from it).
    pub(super) fn insert_pre_exchange(
        &mut self,
        world: &mut World,
        domain: &Domain,
    ) -> Result<(), Diagnostic> {
        for k in 0..self.fixes.len() {
            let f = &self.fixes[k];
            let Some(dist_id) = f
                .get::<InsertPack>()
                .map(|p| p.base.dist.id.clone())
                .or_else(|| f.get::<InsertStream>().map(|p| p.base.dist.id.clone()))
            else {
                continue;
            };
            let Some(j) = self.fixes.iter().position(|f| f.id == dist_id) else {
                return Err(Diagnostic::error(format!(
                    "fix {}: its particle distribution {dist_id} was deleted",
                    self.fixes[k].id
                )));
            };
            let Some(mut dist) = self.fixes[j].get::<Distribution>().cloned() else {
                return Err(Diagnostic::error(format!(
                    "fix {dist_id} is no longer a particle distribution"
                )));
            };
            let (step, dt) = (world.ntimestep, world.dt);
            let ins = if let Some(p) = self.fixes[k].get_mut::<InsertPack>() {
                p.pre_exchange(&mut world.atoms, domain, step, &mut dist)?
            } else if let Some(p) = self.fixes[k].get_mut::<InsertStream>() {
                p.pre_exchange(&mut world.atoms, domain, step, dt, &mut dist)?
            } else {
                continue;
            };
            if let Some(d) = self.fixes[j].get_mut::<Distribution>() {
                d.rng = dist.rng;
            }
            self.inserted.atoms += ins.atoms;
            self.inserted.messages.extend(ins.messages);
        }
        Ok(())
    }

    /// `FixInsert::setup` (first run only): the region volume and the start line,
    /// kept for the run's log ([`Physics::take_setup_notes`]).
    pub(super) fn insert_setup(
        &mut self,
        domain: &Domain,
        dt: f64,
        ntypes: usize,
    ) -> Result<(), Diagnostic> {
        // Properties::max_type: a template's type beyond create_box's
        for f in &self.fixes {
            if let Some(t) = f.get::<TemplateSphere>() {
                if t.atom_type > ntypes {
                    return Err(Diagnostic::error(
                        "Please increase the number of atom types in the 'create_box' command to match the number of atom types you use in the simulation",
                    )
                    .with_help(format!(
                        "fix {} inserts atom type {}; the box has {ntypes}",
                        t.id, t.atom_type
                    )));
                }
            }
        }
        for k in 0..self.fixes.len() {
            if let Some(p) = self.fixes[k].get_mut::<InsertPack>() {
                p.setup(domain, dt)?;
                if let Some(n) = p.setup_note.take() {
                    self.setup_notes.push(n);
                }
            }
            let Some(face_id) = self.fixes[k]
                .get::<InsertStream>()
                .map(|s| s.face_id().to_string())
            else {
                continue;
            };
            let face = self
                .fixes
                .iter()
                .find(|f| f.id == face_id)
                .and_then(|f| f.get::<MeshSurface>())
                .map(|m| m.mesh.clone());
            if let Some(p) = self.fixes[k].get_mut::<InsertStream>() {
                p.setup(face.as_ref(), dt)?;
                if let Some(n) = p.setup_note.take() {
                    self.setup_notes.push(n);
                }
            }
        }
        Ok(())
    }

    /// The lines the last run setup printed between "Setting up run" and the memory line.
    pub fn take_setup_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.setup_notes)
    }

    /// The largest radius the insertion fixes (and distributions) will insert of type
    /// `itype`: LIGGGHTS's pair init counts every fix's max_rad as a future particle.
    pub(super) fn insertion_radius(fixes: &[Fix], itype: usize) -> f64 {
        let mut r: f64 = 0.0;
        for f in fixes {
            if let Some(p) = f.get::<InsertPack>() {
                r = r.max(p.max_rad(itype));
            }
            if let Some(p) = f.get::<InsertStream>() {
                r = r.max(p.max_rad(itype));
            }
            if let Some(d) = f.get::<Distribution>() {
                r = r.max(d.max_rad(itype));
            }
        }
        r
    }
}

impl Physics {
    /// FixCheckTimestepGran::init of each such fix (run init).
    pub(super) fn check_timestep_init(&mut self, world: &World) -> Result<(), Diagnostic> {
        let gran = self.pair.as_ref().is_some_and(|p| p.pair().is_liggghts());
        for f in &mut self.fixes {
            if let Some(c) = f.get_mut::<CheckTimestepGran>() {
                c.resolve(&self.liggghts_props, world.ntypes, world.dimension, gran)?;
            }
        }
        Ok(())
    }

    /// Modify::end_of_step in fix order: fix insert/stream's release of its streams
    /// (every step) and fix check/timestep/gran
    /// (every N steps; its warnings go to the log after the step).
    pub(super) fn check_timestep_end_of_step(
        &mut self,
        world: &mut World,
    ) -> Result<(), Diagnostic> {
        let skin = self.skin(world);
        let (step, dt) = (world.ntimestep, self.run.dt);
        let templates: Vec<(f64, f64, f64)> = self
            .fixes
            .iter()
            .filter_map(|f| f.get::<TemplateSphere>())
            .map(|t| (t.radius, t.mass, t.density))
            .collect();
        for f in &mut self.fixes {
            let bit = f.group_bit;
            // LIGGGHTS shares one release array among its insert/stream fixes and the
            // first integrates it over its group; here each fix carries its own spheres
            // (the same unless the fixes' groups differ; two streams are not checked
            // against liggghts)
            if let Some(s) = f.get_mut::<InsertStream>() {
                s.end_of_step(&mut world.atoms, bit, step, dt);
            }
            if let Some(c) = f.get_mut::<CheckTimestepGran>() {
                if world.ntimestep % c.nevery == 0 {
                    let w = c.end_of_step(&world.atoms, bit, dt, skin, &templates)?;
                    self.inserted.messages.extend(w);
                }
            }
        }
        Ok(())
    }
}

impl Physics {
    /// Whether a fix inserts (or inserted) atoms during runs: LIGGGHTS's insertion
    /// fixes, fix pour.
    pub fn inserts_atoms(&self) -> bool {
        self.insertion_defined
            || self
                .fixes
                .iter()
                .any(|f| f.get::<super::fix::pour::Pour>().is_some())
    }

    /// `reset_timestep N`: FixInsert::reset_timestep moves the next insertion by the
    /// same number of steps.
    pub fn insertion_reset_timestep(&mut self, atoms: &Atoms, newstep: i64, oldstep: i64) {
        for f in &mut self.fixes {
            if let Some(p) = f.get_mut::<InsertPack>() {
                p.base.next_reneighbor += newstep - oldstep;
            }
            if let Some(p) = f.get_mut::<InsertStream>() {
                p.reset_timestep(atoms, newstep, oldstep);
            }
        }
    }
}
