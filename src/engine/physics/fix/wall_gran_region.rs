//! `fix wall/gran/region` with LAMMPS 29 Sep 2021 semantics: the contact laws of
//! `fix wall/gran` (wall_gran.rs, shared) against the surfaces of a region, which may move
//! or rotate (region.rs). Per atom it keeps one history slot per touched region surface,
//! matched by surface index from step to step as FixWallGranRegion::update_contacts does,
//! quirks included:
//! * the surface→slot map `c2r` is filled by slot and read by contact index (the same
//!   map only while a sphere touches at most two surfaces of the region);
//! * an atom outside the region (`match` false) keeps its history untouched;
//! * JKR's "no longer touching" reset clears the first slot, whichever contact it was.

use super::wall_gran::Model;
use crate::diag::Diagnostic;
use crate::engine::geometry::region::{Contact, Region};
use crate::engine::setup::args;
use crate::engine::state::system::Atoms;
use crate::engine::state::world::World;
use crate::script::command::{Command, Word};

/// The registry row of `fix wall/gran/region` (moved from `registry::ENTRIES`).
pub(crate) const REGISTRY: &[crate::registry::Entry] = &[crate::registry::e(
    "wall/gran/region",
    crate::registry::Kind::Fix,
    crate::registry::Support::Partial,
    "hooke, hooke/history, hertz/history, granular on block/sphere/cylinder/plane/union/intersect regions, moving, rotating, open faces; history per region surface as LAMMPS; contacts refused",
)];

#[derive(Clone, Debug)]
pub struct WallGranRegion {
    model: Model,
    region_id: String,
    region: Region,
    tmax: usize,
    dt: f64,
    size_history: usize,
    use_history: bool,
    /// Per atom (local order): contacts with history, their surface indices (tmax
    /// each) and history values (tmax × size_history each); `tags` owns the order.
    ncontact: Vec<usize>,
    walls: Vec<usize>,
    history: Vec<f64>,
    tags: Vec<i64>,
    c2r: Vec<usize>,
    contacts: Vec<Contact>,
    /// The region's motion variables at the step being computed (set by the run loop).
    values: Vec<(String, f64)>,
    /// 2025 §2.5: a surface touches when r² < R²; one that does not clears its slot.
    touch_strict: bool,
}

impl WallGranRegion {
    pub fn parse(cmd: &Command, world: &World, rest: &[Word]) -> Result<Self, Diagnostic> {
        let (model, mut k) = Model::parse(cmd, world, rest)?;
        let w = rest
            .get(k)
            .ok_or_else(|| args::missing(cmd, "region keyword"))?;
        if w.text != "region" {
            return Err(args::unknown(w, "fix wall/gran/region", &["region"]));
        }
        let idw = rest
            .get(k + 1)
            .ok_or_else(|| args::missing(cmd, "region ID"))?;
        k += 2;
        let region = world
            .regions
            .iter()
            .find(|r| r.id == idw.text)
            .ok_or_else(|| {
                Diagnostic::error_at(
                    idw.span,
                    "Region ID for fix wall/gran/region does not exist",
                )
            })?
            .clone();
        if !region.has_surface() {
            return Err(Diagnostic::error_at(
                idw.span,
                format!(
                    "fix wall/gran/region with a region of style {} is not supported by lmp-rs yet",
                    region.style
                ),
            ));
        }
        if let Some(w) = rest.get(k) {
            return Err(match w.text.as_str() {
                "wiggle" | "shear" => {
                    Diagnostic::error_at(w.span, "Cannot wiggle or shear with fix wall/gran/region")
                }
                "contacts" => Diagnostic::error_at(
                    w.span,
                    "fix wall/gran/region contacts (per-atom output) is not supported yet",
                ),
                _ => args::unknown(w, "fix wall/gran/region", &["contacts"]),
            });
        }
        let (size_history, use_history) = model.history_layout();
        let tmax = region.tmax();
        let n = world.atoms.len();
        Ok(WallGranRegion {
            region_id: idw.text.clone(),
            region,
            tmax,
            dt: world.dt,
            size_history,
            use_history,
            ncontact: vec![0; n],
            walls: vec![0; n * tmax],
            history: vec![0.0; n * tmax * size_history],
            tags: world.atoms.tag.clone(),
            c2r: vec![0; tmax],
            contacts: Vec::with_capacity(6),
            values: Vec::new(),
            touch_strict: world.lammps.semantics().wall_touch_strict && !model.is_jkr(),
            model,
        })
    }

    /// The equal-style variables the region reads each step.
    pub fn variables(&self) -> Vec<String> {
        self.region.variables()
    }

    /// Values of [`Self::variables`] for the step about to be computed.
    pub fn set_values(&mut self, values: &[(String, f64)]) {
        self.values = values.to_vec();
    }

    /// FixWallGranRegion::init: model init (Tsuji re-conversion), the region looked up
    /// again by ID (it may have been redefined), and per-atom arrays carried across
    /// changes of the atom set by tag.
    pub fn init(&mut self, world: &World) -> Result<(), Diagnostic> {
        self.dt = world.dt;
        self.model.init();
        self.resolve_region(world)?;
        self.region.init_motion();
        if self.tags != world.atoms.tag {
            let old_tags = std::mem::take(&mut self.tags);
            let pos: std::collections::HashMap<i64, usize> =
                old_tags.iter().enumerate().map(|(k, t)| (*t, k)).collect();
            let perm: Vec<usize> = world
                .atoms
                .tag
                .iter()
                .map(|t| pos.get(t).copied().unwrap_or(usize::MAX))
                .collect();
            self.tags = old_tags;
            self.permute(&perm);
            self.tags = world.atoms.tag.clone();
        }
        Ok(())
    }

    /// The region looked up again by ID: a redefined one (LAMMPS: a new object) replaces
    /// the fix's copy, its motion from rest. The run setup calls this before it reads
    /// the step variables, so a region redefined with `rotate v_x` is fed at the setup.
    pub fn resolve_region(&mut self, world: &World) -> Result<(), Diagnostic> {
        let r = world
            .regions
            .iter()
            .find(|r| r.id == self.region_id)
            .ok_or_else(|| {
                Diagnostic::error("Region ID for fix wall/gran/region does not exist")
            })?;
        if !same_definition(r, &self.region) {
            // a redefined region is a new object in LAMMPS, with its motion from rest
            self.region = r.clone();
            if self.region.tmax() != self.tmax {
                // a new layout: start without contacts
                self.tmax = self.region.tmax();
                let n = self.ncontact.len();
                self.ncontact = vec![0; n];
                self.walls = vec![0; n * self.tmax];
                self.history = vec![0.0; n * self.tmax * self.size_history];
                self.c2r = vec![0; self.tmax];
            }
        }
        Ok(())
    }

    /// New atom IDs in the current local order: the contacts stay with the atoms.
    pub fn retag(&mut self, tags: &[i64]) {
        if self.tags.len() == tags.len() {
            self.tags = tags.to_vec();
        }
    }

    /// Reorder per-atom data (new k = old `perm[k]`; out-of-range: a new atom, no contacts).
    pub fn permute(&mut self, perm: &[usize]) {
        let (t, s) = (self.tmax, self.tmax * self.size_history);
        let old_n = std::mem::take(&mut self.ncontact);
        let old_w = std::mem::take(&mut self.walls);
        let old_h = std::mem::take(&mut self.history);
        let old_t = std::mem::take(&mut self.tags);
        for &i in perm {
            match old_n.get(i) {
                Some(&n) if old_w.len() >= (i + 1) * t && old_h.len() >= (i + 1) * s => {
                    self.ncontact.push(n);
                    self.walls.extend_from_slice(&old_w[i * t..(i + 1) * t]);
                    self.history.extend_from_slice(&old_h[i * s..(i + 1) * s]);
                    self.tags.push(old_t.get(i).copied().unwrap_or(0));
                }
                _ => {
                    self.ncontact.push(0);
                    self.walls.extend(std::iter::repeat_n(0, t));
                    self.history.extend(std::iter::repeat_n(0.0, s));
                    self.tags.push(0);
                }
            }
        }
    }

    /// FixWallGranRegion::update_contacts for atom i with the current `contacts`.
    fn update_contacts(&mut self, i: usize) {
        let (t, sh) = (self.tmax, self.size_history);
        let nc = self.contacts.len();
        let walls = &mut self.walls[i * t..(i + 1) * t];
        let hist = &mut self.history[i * t * sh..(i + 1) * t * sh];
        let ncontact = &mut self.ncontact[i];
        // drop old contacts whose surface is no longer touched (last one moves in)
        let mut iold = 0;
        while iold < *ncontact {
            if self.contacts.iter().any(|c| c.iwall == walls[iold]) {
                iold += 1;
            } else {
                let ilast = *ncontact - 1;
                hist.copy_within(ilast * sh..(ilast + 1) * sh, iold * sh);
                walls[iold] = walls[ilast];
                *ncontact -= 1;
            }
        }
        // add new contacts with zeroed history; c2r as LAMMPS fills it
        let nold = *ncontact;
        for inew in 0..nc {
            let iwall = self.contacts[inew].iwall;
            match (0..nold).find(|&m| walls[m] == iwall) {
                Some(m) => self.c2r[m] = inew,
                None => {
                    let iadd = *ncontact;
                    self.c2r[iadd] = inew;
                    hist[iadd * sh..(iadd + 1) * sh].fill(0.0);
                    walls[iadd] = iwall;
                    *ncontact += 1;
                }
            }
        }
    }

    pub fn post_force(
        &mut self,
        atoms: &mut Atoms,
        group_bit: u32,
        ntimestep: i64,
        setup: bool,
    ) -> Result<(), Diagnostic> {
        let history_update = !setup;
        let n = atoms.len();
        if self.ncontact.len() != n {
            // atoms appeared without an init (not expected): start them without contacts
            let perm: Vec<usize> = (0..n).collect();
            self.permute(&perm);
            self.tags = atoms.tag.clone();
        }
        let dynamic = self.region.is_dynamic();
        if dynamic {
            let values = std::mem::take(&mut self.values);
            self.region.prematch(&|name: &str| {
                values
                    .iter()
                    .find(|(n, _)| n == name)
                    .map(|(_, v)| *v)
                    .unwrap_or(0.0)
            });
            self.values = values;
            self.region.set_velocity(ntimestep, self.dt);
        }
        let (t, sh) = (self.tmax, self.size_history);
        let mut contacts = std::mem::take(&mut self.contacts);
        for i in 0..n {
            if atoms.mask[i] & group_bit == 0 {
                continue;
            }
            let x = atoms.x[i];
            if !self.region.matches(x) {
                continue;
            }
            let radius = atoms.radius[i];
            self.region
                .surface(x, self.model.region_reach(radius), &mut contacts);
            let nc = contacts.len();
            if nc > t {
                self.contacts = contacts;
                return Err(Diagnostic::error(
                    "Too many wall/gran/region contacts for one particle",
                ));
            }
            if self.use_history {
                if nc == 0 {
                    self.ncontact[i] = 0;
                    continue;
                }
                if nc == 1 {
                    self.c2r[0] = 0;
                    let iwall = contacts[0].iwall;
                    if self.ncontact[i] == 0 {
                        self.ncontact[i] = 1;
                        self.walls[i * t] = iwall;
                        self.history[i * t * sh..i * t * sh + sh].fill(0.0);
                    } else if self.ncontact[i] > 1 || iwall != self.walls[i * t] {
                        self.contacts = std::mem::take(&mut contacts);
                        self.update_contacts(i);
                        contacts = std::mem::take(&mut self.contacts);
                    }
                } else {
                    self.contacts = std::mem::take(&mut contacts);
                    self.update_contacts(i);
                    contacts = std::mem::take(&mut self.contacts);
                }
            }
            for (ic, c) in contacts.iter().enumerate() {
                let rsq = c.r * c.r;
                let slot = if self.use_history { self.c2r[ic] } else { 0 };
                let base = i * t * sh;
                if self.touch_strict && rsq >= radius * radius {
                    if self.use_history {
                        self.history[base + slot * sh..base + (slot + 1) * sh].fill(0.0);
                    }
                    continue;
                }
                if self.model.is_jkr()
                    && self.history[base + slot * sh] == 0.0
                    && rsq > radius * radius
                {
                    self.history[base..base + sh].fill(0.0);
                    continue;
                }
                let vwall = if dynamic {
                    self.region.velocity_contact(x, c)
                } else {
                    [0.0; 3]
                };
                let h: &mut [f64] = if self.use_history {
                    &mut self.history[base + slot * sh..base + (slot + 1) * sh]
                } else {
                    &mut []
                };
                let (f, tq) = self.model.force(
                    rsq,
                    c.del,
                    vwall,
                    c.radius,
                    atoms.v[i],
                    atoms.omega[i],
                    radius,
                    atoms.rmass[i],
                    h,
                    history_update,
                    self.dt,
                );
                for d in 0..3 {
                    atoms.f[i][d] += f[d];
                }
                for add in tq.iter().flatten() {
                    for d in 0..3 {
                        atoms.torque[i][d] += add[d];
                    }
                }
            }
        }
        self.contacts = contacts;
        Ok(())
    }
}

/// `fix ID group wall/gran/region ...` (the fix table's parser).
/// Whether `a` and `b` are one region definition (the fix's copy carries motion state,
/// which a redefinition, even with a new `move`/`rotate`, starts afresh).
fn same_definition(a: &Region, b: &Region) -> bool {
    use crate::engine::geometry::region::Shape;
    let motion = |r: &Region| {
        r.motion
            .as_ref()
            .map(|m| (m.moving, m.vars.clone(), m.rotation.clone()))
    };
    let shape = match (&a.shape, &b.shape) {
        (Shape::Union(x), Shape::Union(y)) | (Shape::Intersect(x), Shape::Intersect(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same_definition(p, q))
        }
        (p, q) => p == q,
    };
    a.id == b.id
        && a.style == b.style
        && shape
        && a.interior == b.interior
        && a.open == b.open
        && motion(a) == motion(b)
}

pub(super) fn parse(a: &super::Args) -> Result<Box<dyn super::FixStyle>, Diagnostic> {
    Ok(Box::new(WallGranRegion::parse(a.cmd, a.world, a.rest)?))
}

impl super::FixStyle for WallGranRegion {
    fn init(&mut self, world: &World, _group_bit: u32) -> Result<(), Diagnostic> {
        WallGranRegion::init(self, world)
    }

    fn post_force(&mut self, atoms: &mut Atoms, at: &super::ForceStep) -> Result<(), Diagnostic> {
        WallGranRegion::post_force(self, atoms, at.group_bit, at.ntimestep, at.setup)
    }

    fn post_force_in_setup(&self) -> bool {
        true
    }

    fn permute(&mut self, perm: &[usize]) {
        WallGranRegion::permute(self, perm)
    }

    fn retag(&mut self, tags: &[i64]) {
        WallGranRegion::retag(self, tags)
    }

    fn step_variables(&self) -> Vec<String> {
        self.variables()
    }

    fn set_step_variables(&mut self, values: &[(String, f64)]) {
        self.set_values(values)
    }

    super::fix_style_any!();
}
