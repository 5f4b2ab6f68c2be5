//! `fix ID group insert/rate/region seed S distributiontemplate D nparticles N|mass M
//! particlerate R|massrate Q insert_every K region REG ...` (LIGGGHTS-PUBLIC 3.8.0,
//! fix_insert_rate_region.cpp): insert/pack's placement (insert_pack.rs) with
//! FixInsert's count: every K steps R·K·dt spheres, rounded with a draw of the insert's
//! generator, until N (or M / the distribution's mean mass) are in. The region is not
//! topped up: the atoms already in it do not count.

use super::insert_pack::InsertPack;
use super::template_sphere::fix_error;
use crate::diag::Diagnostic;
use crate::engine::state::system::{Domain, Face};
use crate::registry::{e, Entry, Kind::*, Support::*};
use crate::script::command::Word;

/// Support rows of the styles this file implements.
pub(crate) const REGISTRY: &[Entry] = &[e(
    "insert/rate/region",
    Fix,
    Partial,
    "LIGGGHTS (its Park-Miller draws and log lines): nparticles|mass, particlerate|massrate, insert_every, static block or cylinder region, and insert/pack's placement keywords",
)];

impl InsertPack {
    /// FixInsertRateRegion::calc_insertion_properties (after the region volume).
    pub(super) fn rate_setup(&mut self, dt: f64, at: &Word) -> Result<(), Diagnostic> {
        let (style, id) = (self.base.style.clone(), self.base.id.clone());
        let err = |why: &str| fix_error(&style, &id, at, why);
        let (v, vl) = (self.region_volume, self.region_volume_local);
        if v <= 0.0 || vl < 0.0 || vl > v + f64::EPSILON {
            return Err(Diagnostic::error_at(
                at.span,
                "Fix insert: Region volume calculation with MC failed",
            ));
        }
        if self.dynamic {
            return Err(err("dynamic regions are not allowed"));
        }
        let b = &mut self.base;
        if b.insert_every < 0 {
            return Err(err("must define 'insert_every'"));
        }
        if b.insert_every == 0 {
            return Err(err("'insert_every' = once not allowed"));
        }
        if b.nflowrate > 0.0 && b.massflowrate > 0.0 {
            return Err(err("both 'nflowrate' and 'massflowrate' not allowed"));
        }
        if b.ninsert > 0 && b.massinsert > 0.0 {
            return Err(err("must not define both 'nparticles' and 'mass'"));
        }
        let mass_expect = b.dist.massexpect;
        if b.ninsert == 0 && b.ninsert_exists {
            if b.massinsert > 0.0 {
                b.ninsert = (b.massinsert / mass_expect) as i32 as i64;
            } else {
                return Err(err("must define either 'nparticles' or 'mass'"));
            }
        }
        if b.nflowrate == 0.0 {
            if b.massflowrate == 0.0 {
                return Err(err("must define either 'massrate' or 'particlerate'"));
            }
            b.nflowrate = b.massflowrate / mass_expect;
        } else {
            b.massflowrate = b.nflowrate * mass_expect;
        }
        b.ninsert_per = b.nflowrate * (b.insert_every as f64 * dt);
        if b.ninsert_exists {
            b.massinsert = b.ninsert as f64 * mass_expect;
        }
        let final_step = b.final_ins_step();
        if b.ninsert_exists && final_step < 0 {
            return Err(err("Particle insertion: Overflow - need too long for particle insertion. Please decrease # particles to insert or increase insertion rate"));
        }
        self.setup_note = Some(self.base.stats_start(final_step));
        Ok(())
    }

    /// FixInsertRateRegion::calc_ninsert_this: the region check, then FixInsert's count.
    pub(super) fn rate_ninsert_this(
        &mut self,
        domain: &Domain,
        at: &Word,
    ) -> Result<i64, Diagnostic> {
        if self.bbox_outside(domain) && domain.boundary.iter().flatten().any(|f| *f == Face::Fixed)
        {
            return Err(fix_error(&self.base.style, &self.base.id, at, "Insertion region extends outside simulation box and a fixed boundary is used.Please use non-fixed boundaries in this case only"));
        }
        self.base.ninsert_this(at)
    }
}
