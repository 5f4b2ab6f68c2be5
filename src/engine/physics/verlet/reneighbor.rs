//! The stages of a neighbour-list rebuild: fix pour's and LIGGGHTS's insertions, the shrink-wrap and
//! bins, exchange, sort, borders and the list build.

use crate::diag::Diagnostic;
use crate::engine::physics::fix::deposit::Deposit;
use crate::engine::physics::fix::pour::Pour;
use crate::engine::physics::history::SavedHistory;
use crate::engine::physics::neighbor;
use crate::engine::physics::Physics;
use crate::engine::state::system::Domain;
use crate::engine::state::world::World;

impl Physics {
    /// Verlet's `if (domain->box_change)` at a reneighbouring: shrink-wrap the box to the
    /// atoms and re-bin for it (`reset_box`, `neighbor->setup_bins`); returns the new box.
    pub(in crate::engine::physics) fn shrink_wrap(
        &mut self,
        world: &mut World,
        domain: Domain,
    ) -> Result<Domain, Diagnostic> {
        if !domain.shrink_wrapped() {
            // fix deform changed the box: bins for the new one
            if self.box_deforms() {
                self.setup_bins(world, &domain)?;
            }
            return Ok(domain);
        }
        world
            .reset_box_with(self.mesh_extent())
            .map_err(Diagnostic::from)?;
        let domain = world.domain.clone().unwrap_or(domain);
        self.setup_bins(world, &domain)?;
        Ok(domain)
    }

    /// `Neighbor::setup_bins` for `domain` (run setup and shrink-wrapped rebuilds).
    pub(super) fn setup_bins(&mut self, world: &World, domain: &Domain) -> Result<(), Diagnostic> {
        let rs = &mut self.run;
        let bins = rs
            .make_bins(
                domain,
                world.dimension,
                self.neigh.binsize_user,
                world.newton_pair,
            )
            .map_err(Diagnostic::from)?;
        rs.bins = Some(bins);
        Ok(())
    }

    /// The rebuild shared by the run setup and a reneighbouring step: exchange, the
    /// sort when `sort_due` (and sorting is on), borders and the list build, then the
    /// saved contact history restored onto the new list and kept for the next save.
    pub(super) fn rebuild(
        &mut self,
        world: &mut World,
        domain: &Domain,
        partners: Option<SavedHistory>,
        sort_due: bool,
    ) -> Result<(), Diagnostic> {
        self.exchange(world, domain)?;
        if world.sort_every > 0 && self.run.sort_binsize > 0.0 && sort_due {
            self.sort(world, domain);
        }
        self.borders_and_build(world, domain)?;
        self.restore_history(partners.as_ref());
        self.keep_history(partners);
        let skin = self.run.skin;
        for f in &mut self.fixes {
            f.post_rebuild(&world.atoms, skin);
        }
        self.mesh_rebuilt(domain)?;
        self.mesh_wall_rebuild(&world.atoms);
        Ok(())
    }

    /// `Modify::pre_exchange`: fix pour and fix deposit insert, in fix order; the other fixes grow
    /// their per-atom data for the new atoms.
    pub(in crate::engine::physics) fn pre_exchange(
        &mut self,
        world: &mut World,
        domain: &Domain,
    ) -> Result<(), Diagnostic> {
        let n0 = world.atoms.len();
        let lammps_2025 = world.lammps.semantics().deposit_warn_once;
        for f in &mut self.fixes {
            let group_bit = f.group_bit;
            if let Some(d) = f.get_mut::<Deposit>() {
                let ins = d.pre_exchange(
                    &mut world.atoms,
                    domain,
                    world.dimension,
                    world.ntimestep,
                    world.dt,
                    group_bit,
                    lammps_2025,
                );
                self.inserted.atoms += ins.atoms;
                self.inserted.messages.extend(ins.messages);
            }
            if let Some(p) = f.get_mut::<Pour>() {
                let ins = p.pre_exchange(
                    &mut world.atoms,
                    domain,
                    world.dimension,
                    world.ntimestep,
                    world.dt,
                    group_bit,
                );
                self.inserted.atoms += ins.atoms;
                self.inserted.messages.extend(ins.messages);
            }
        }
        // LIGGGHTS's fix insert/* (liggghts_insert.rs)
        self.insert_pre_exchange(world, domain)?;
        if world.atoms.len() != n0 {
            for f in &mut self.fixes {
                f.atoms_added(&world.atoms);
            }
        }
        Ok(())
    }

    /// `comm->exchange` on one process: atoms outside a non-periodic face are deleted
    /// (the last atom fills the hole, as in LAMMPS). Like LAMMPS this is silent; the
    /// thermo output's lost-atom check (`thermo_modify lost`) decides what to do.
    pub(in crate::engine::physics) fn exchange(
        &mut self,
        world: &mut World,
        domain: &Domain,
    ) -> Result<(), Diagnostic> {
        let n = world.atoms.len();
        let mut idx: Vec<usize> = (0..n).collect();
        let mut nlocal = n;
        for dim in 0..world.dimension {
            let (lo, hi) = (domain.lo[dim], domain.hi[dim]);
            let mut i = 0;
            while i < nlocal {
                let c = world.atoms.x[idx[i]][dim];
                if c < lo || c >= hi {
                    idx[i] = idx[nlocal - 1];
                    nlocal -= 1;
                } else {
                    i += 1;
                }
            }
        }
        if nlocal != n {
            idx.truncate(nlocal);
            world.atoms.permute(&idx);
            for f in &mut self.fixes {
                f.permute(&idx);
            }
        }
        Ok(())
    }

    /// `Atom::sort`.
    pub(in crate::engine::physics) fn sort(&mut self, world: &mut World, domain: &Domain) {
        let every = world.sort_every;
        self.run.nextsort = (world.ntimestep / every) * every + every;
        if let Some(perm) =
            neighbor::sort_permutation(&world.atoms, domain, world.dimension, self.run.sort_binsize)
        {
            world.atoms.permute(&perm);
            for f in &mut self.fixes {
                f.permute(&perm);
            }
        }
    }

    pub(in crate::engine::physics) fn borders_and_build(
        &mut self,
        world: &World,
        domain: &Domain,
    ) -> Result<(), Diagnostic> {
        let rs = &mut self.run;
        rs.p.load_local(&world.atoms);
        rs.new_tags = None;
        rs.borders_domain = None;
        rs.comm.tiled = world.comm_tiled;
        rs.comm
            .borders_multi(
                &mut rs.p,
                domain,
                world.dimension,
                rs.cutghost,
                rs.multi_ghost.as_ref(),
            )
            .map_err(Diagnostic::from)?;
        rs.borders_domain = Some(domain.clone());
        rs.ago = 0;
        rs.ncalls += 1;
        rs.hot.invalidate();
        rs.xhold.clear();
        rs.xhold.extend_from_slice(&world.atoms.x);
        if rs.radvary {
            rs.rhold.clear();
            rs.rhold.extend_from_slice(&world.atoms.radius);
        }
        if let Some(bins) = &mut rs.bins {
            bins.build(&rs.p, rs.skin, self.neigh.one, &mut rs.list)
                .map_err(Diagnostic::from)?;
        }
        Ok(())
    }
}
