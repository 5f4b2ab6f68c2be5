//! The run's particles in structure-of-arrays form: owned atoms (copied from
//! `World::atoms`) followed by their ghost images, and the force accumulator of one
//! evaluation over them.

use rayon::prelude::*;

use super::parallel::{copy_par, in_pool};
use crate::engine::state::system::Atoms;

/// Copies x, v, ω and returns the OR of (x_z XOR the first x_z) | v_z | ω_x | ω_y (bits)
/// over them, in one pass (in parallel inside a parallel step; an OR is the same for any
/// split).
type Moving<'a> = (&'a mut [[f64; 3]], &'a mut [[f64; 3]], &'a mut [[f64; 3]]);
type MovingSrc<'a> = (&'a [[f64; 3]], &'a [[f64; 3]], &'a [[f64; 3]]);
fn copy_moving(dst: Moving<'_>, src: MovingSrc<'_>) -> u64 {
    const CHUNK: usize = 4096;
    let z0 = src.0.first().map_or(0, |x| x[2].to_bits());
    let run = |(dx, dv, dw): Moving<'_>, (sx, sv, sw): MovingSrc<'_>| -> u64 {
        let mut o = 0u64;
        for (((((dx, dv), dw), x), v), w) in dx.iter_mut().zip(dv).zip(dw).zip(sx).zip(sv).zip(sw) {
            *dx = *x;
            *dv = *v;
            *dw = *w;
            o |= (x[2].to_bits() ^ z0) | v[2].to_bits() | w[0].to_bits() | w[1].to_bits();
        }
        o
    };
    let n = src.0.len();
    if in_pool() && n > CHUNK {
        dst.0
            .par_chunks_mut(CHUNK)
            .zip(dst.1.par_chunks_mut(CHUNK))
            .zip(dst.2.par_chunks_mut(CHUNK))
            .zip(src.0.par_chunks(CHUNK))
            .zip(src.1.par_chunks(CHUNK))
            .zip(src.2.par_chunks(CHUNK))
            .map(|(((((dx, dv), dw), sx), sv), sw)| run((dx, dv, dw), (sx, sv, sw)))
            .reduce(|| 0, |a, b| a | b)
    } else {
        run(dst, src)
    }
}

/// Owned atoms (indices `0..nlocal`, copied from `World::atoms`) followed by ghost images.
#[derive(Clone, Debug, Default)]
pub struct Particles {
    pub nlocal: usize,
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    pub omega: Vec<[f64; 3]>,
    pub radius: Vec<f64>,
    pub rmass: Vec<f64>,
    pub type_: Vec<usize>,
    pub mask: Vec<u32>,
    pub tag: Vec<i64>,
    /// The owned radius, rmass, type and tag equal the atoms' (set by a full load,
    /// cleared by [`Particles::invalidate_static`]): a step copies only what moves.
    static_ok: bool,
    /// Set by [`Particles::load_step`]: the OR over the owned atoms of
    /// (x_z XOR the first x_z) | v_z | ω_x | ω_y, as bits (the 2-D kernel's planarity
    /// test, done during the copy); `None` after any other load.
    owned_flat: Option<u64>,
}

impl Particles {
    pub fn nall(&self) -> usize {
        self.x.len()
    }

    /// Refresh the owned part from the atoms (ghost part is kept).
    pub fn load_local(&mut self, atoms: &Atoms) {
        let n = atoms.len();
        if self.nlocal != n || self.x.len() < n {
            // Atom count changed: ghosts are invalid until the next borders().
            self.nlocal = n;
            self.truncate(n);
        }
        // Whole-array copies (memcpy) instead of per-element indexing.
        copy_par(&mut self.x[..n], &atoms.x[..n]);
        copy_par(&mut self.v[..n], &atoms.v[..n]);
        copy_par(&mut self.omega[..n], &atoms.omega[..n]);
        self.radius[..n].copy_from_slice(&atoms.radius[..n]);
        self.rmass[..n].copy_from_slice(&atoms.rmass[..n]);
        self.type_[..n].copy_from_slice(&atoms.type_[..n]);
        self.mask[..n].copy_from_slice(&atoms.mask[..n]);
        self.tag[..n].copy_from_slice(&atoms.tag[..n]);
        self.static_ok = true;
        self.owned_flat = None;
    }

    /// See the field `owned_flat`.
    pub fn owned_flat(&self) -> Option<u64> {
        self.owned_flat
    }

    /// The per-step refresh between neighbour builds: x, v, ω and the mask (dynamic
    /// groups change it during a run); radius, rmass, type and tag change only between
    /// runs (`set`, `group`, fix pour's insertions force a rebuild), so they are copied
    /// only when [`Particles::invalidate_static`] was called or the count changed.
    /// Returns whether everything was reloaded (the ghosts then need
    /// [`Comm::forward`], otherwise [`Comm::forward_moving`] suffices).
    pub fn load_step(&mut self, atoms: &Atoms) -> bool {
        let n = atoms.len();
        if !self.static_ok || self.nlocal != n || self.x.len() < n {
            self.load_local(atoms);
            return true;
        }
        self.owned_flat = Some(copy_moving(
            (&mut self.x[..n], &mut self.v[..n], &mut self.omega[..n]),
            (&atoms.x[..n], &atoms.v[..n], &atoms.omega[..n]),
        ));
        self.mask[..n].copy_from_slice(&atoms.mask[..n]);
        false
    }

    /// The atoms' static properties may have been edited (a run without setup).
    pub fn invalidate_static(&mut self) {
        self.static_ok = false;
    }

    pub(super) fn truncate(&mut self, n: usize) {
        let grow = n.saturating_sub(self.x.len());
        if grow > 0 {
            // exact sizes: growing by doubling leaves the copies it outgrew behind
            self.x.reserve_exact(grow);
            self.v.reserve_exact(grow);
            self.omega.reserve_exact(grow);
            self.radius.reserve_exact(grow);
            self.rmass.reserve_exact(grow);
            self.type_.reserve_exact(grow);
            self.mask.reserve_exact(grow);
            self.tag.reserve_exact(grow);
        }
        self.x.truncate(n);
        self.v.truncate(n);
        self.omega.truncate(n);
        self.radius.truncate(n);
        self.rmass.truncate(n);
        self.type_.truncate(n);
        self.mask.truncate(n);
        self.tag.truncate(n);
        for _ in 0..grow {
            self.push_zero();
        }
    }

    pub(super) fn push_zero(&mut self) {
        self.x.push([0.0; 3]);
        self.v.push([0.0; 3]);
        self.omega.push([0.0; 3]);
        self.radius.push(0.0);
        self.rmass.push(0.0);
        self.type_.push(0);
        self.mask.push(0);
        self.tag.push(0);
    }

    pub(super) fn push_image(&mut self, src: usize, shift: [f64; 3]) {
        let x = self.x[src];
        self.x
            .push([x[0] + shift[0], x[1] + shift[1], x[2] + shift[2]]);
        self.v.push(self.v[src]);
        self.omega.push(self.omega[src]);
        self.radius.push(self.radius[src]);
        self.rmass.push(self.rmass[src]);
        self.type_.push(self.type_[src]);
        self.mask.push(self.mask[src]);
        self.tag.push(self.tag[src]);
    }
}

/// Forces, torques and virial of one force evaluation, over owned + ghost atoms.
#[derive(Clone, Debug, Default)]
pub struct ForceAccum {
    pub f: Vec<[f64; 3]>,
    pub torque: Vec<[f64; 3]>,
    pub virial_global: bool,
    pub virial_atom: bool,
    pub virial: [f64; 6],
    pub vatom: Vec<[f64; 6]>,
}

impl ForceAccum {
    /// `Verlet::force_clear` plus `ev_setup`: zero everything for `nall` atoms.
    pub fn clear(&mut self, nall: usize, virial_global: bool, virial_atom: bool) {
        self.prepare(nall, virial_global, virial_atom);
        self.f.fill([0.0; 3]);
        self.torque.fill([0.0; 3]);
    }

    /// Like [`ForceAccum::clear`] but leaves f and torque unzeroed, for a kernel that
    /// overwrites every entry.
    pub fn prepare(&mut self, nall: usize, virial_global: bool, virial_atom: bool) {
        self.f.resize(nall, [0.0; 3]);
        self.torque.resize(nall, [0.0; 3]);
        self.virial_global = virial_global;
        self.virial_atom = virial_atom;
        self.virial = [0.0; 6];
        self.vatom.clear();
        if virial_atom {
            self.vatom.resize(nall, [0.0; 6]);
        }
    }

    /// LAMMPS `Pair::virial_fdotr_compute`: Σ over owned + ghost atoms of x_a·f_b.
    pub fn virial_fdotr(&mut self, p: &Particles) {
        for i in 0..p.nall() {
            let (f, x) = (self.f[i], p.x[i]);
            self.virial[0] += f[0] * x[0];
            self.virial[1] += f[1] * x[1];
            self.virial[2] += f[2] * x[2];
            self.virial[3] += f[1] * x[0];
            self.virial[4] += f[2] * x[0];
            self.virial[5] += f[2] * x[1];
        }
    }

    /// LAMMPS `Pair::ev_tally_xyz` with zero energy.
    #[inline]
    pub fn tally(
        &mut self,
        i: usize,
        j: usize,
        nlocal: usize,
        newton: bool,
        f: [f64; 3],
        d: [f64; 3],
    ) {
        if !(self.virial_global || self.virial_atom) {
            return;
        }
        let v = [
            d[0] * f[0],
            d[1] * f[1],
            d[2] * f[2],
            d[0] * f[1],
            d[0] * f[2],
            d[1] * f[2],
        ];
        if self.virial_global {
            if newton {
                for k in 0..6 {
                    self.virial[k] += v[k];
                }
            } else {
                if i < nlocal {
                    for k in 0..6 {
                        self.virial[k] += 0.5 * v[k];
                    }
                }
                if j < nlocal {
                    for k in 0..6 {
                        self.virial[k] += 0.5 * v[k];
                    }
                }
            }
        }
        if self.virial_atom {
            if newton || i < nlocal {
                for k in 0..6 {
                    self.vatom[i][k] += 0.5 * v[k];
                }
            }
            if newton || j < nlocal {
                for k in 0..6 {
                    self.vatom[j][k] += 0.5 * v[k];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `load_step` copies x, v, ω exactly and reports a non-zero planarity OR exactly
    /// when some owned atom has another x_z than the first (including −0 against +0) or a
    /// non-+0 v_z, ω_x or ω_y.
    #[test]
    fn load_step_copies_and_tests_planarity() {
        let mut atoms = Atoms::default();
        for k in 0..10 {
            atoms.push_default(k + 1, 1, [k as f64, 0.5 * k as f64, 0.25]);
            atoms.v[k as usize] = [0.1 * k as f64, -0.2, 0.0];
            atoms.omega[k as usize] = [0.0, 0.0, 3.0 - k as f64];
        }
        let mut p = Particles::default();
        p.load_local(&atoms);
        assert_eq!(p.owned_flat(), None);
        let cases: [fn(&mut Atoms); 6] = [
            |_| {},
            |a| a.x[4][2] = 0.5,
            |a| a.v[9][2] = -0.0,
            |a| a.omega[0][0] = 1e-300,
            |a| a.omega[3][1] = 2.0,
            |a| {
                for x in &mut a.x {
                    x[2] = -0.0;
                }
                a.x[6][2] = 0.0;
            },
        ];
        for (c, edit) in cases.iter().enumerate() {
            let mut a = atoms.clone();
            edit(&mut a);
            for x in &mut a.x {
                x[0] += 0.125;
            }
            assert!(
                !p.load_step(&a),
                "case {c}: statics unchanged, no full reload"
            );
            assert_eq!(p.x, a.x);
            assert_eq!(p.v, a.v);
            assert_eq!(p.omega, a.omega);
            assert_eq!(p.owned_flat() == Some(0), c == 0, "case {c}");
        }
        p.invalidate_static();
        assert!(p.load_step(&atoms));
        assert_eq!(p.owned_flat(), None);
    }
}
