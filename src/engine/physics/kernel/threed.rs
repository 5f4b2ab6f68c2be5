//! The 3-D form of the specialised kernel: [`PairGranular::compute`]'s arithmetic for
//! hertz(/material) + tsuji + mindlin, operation by operation (no fused multiply-adds,
//! same association), over blocks of slots, in the release's orders ([`Orders`]).
//!
//! [`PairGranular::compute`]: crate::engine::physics::pair::granular::PairGranular::compute

use super::driver::{Dim, Eval, ScatterCtx, Scratch, Slots, BLOCK};
use super::orders::{self, Orders};
use super::slots::SlotTable;
use super::{HotCoeff, HotModel, EPSILON};
use crate::engine::physics::particles::{ForceAccum, Particles};

/// One slot's terms: the force on i (j gets its negative) and the torque terms LAMMPS
/// subtracts from τ_i and from τ_j.
type Out = [[f64; 3]; 3];

/// The 3-D kernel for the generic driver.
pub(super) struct ThreeD;

impl Dim for ThreeD {
    type Block = Block;
    type Out = Out;
    // The gather reads the three terms as they are: rows are the outputs (72 B/slot).
    type Row = Out;
    type Sum = ([f64; 3], [f64; 3]);
    type Carry = ();

    const ZERO_OUT: Out = [[0.0; 3]; 3];
    const ZERO_ROW: Out = [[0.0; 3]; 3];

    fn block() -> Block {
        Block::default()
    }

    #[inline]
    fn eval<O: Orders>(
        blk: &mut Block,
        e: &Eval<'_>,
        s: Slots<'_>,
        hist: &mut [f64],
        touch: &mut [bool],
        out: &mut [Out],
    ) {
        blk.normal::<O>(e.model, e.p, s.i, s.j, s.pc);
        if e.history_update {
            blk.history(hist, e.dt);
        }
        blk.tangential::<O>(hist, out, touch);
    }

    fn keep(out: &[Out], rows: &mut [Out]) {
        rows.copy_from_slice(out);
    }

    #[inline]
    fn eval_rows<O: Orders>(
        blk: &mut Block,
        _out: &mut [Out],
        e: &Eval<'_>,
        s: Slots<'_>,
        hist: &mut [f64],
        touch: &mut [bool],
        rows: &mut [Out],
    ) {
        Self::eval::<O>(blk, e, s, hist, touch, rows);
    }

    #[inline]
    fn add((fs, ts): &mut Self::Sum, [f, ti, tj]: &Out, as_j: bool) {
        if as_j {
            fs[0] -= f[0];
            fs[1] -= f[1];
            fs[2] -= f[2];
            ts[0] -= tj[0];
            ts[1] -= tj[1];
            ts[2] -= tj[2];
        } else {
            fs[0] += f[0];
            fs[1] += f[1];
            fs[2] += f[2];
            ts[0] -= ti[0];
            ts[1] -= ti[1];
            ts[2] -= ti[2];
        }
    }

    #[inline]
    fn put((fs, ts): Self::Sum, f: &mut [f64; 3], t: &mut [f64; 3]) {
        *f = fs;
        *t = ts;
    }

    fn carry() {}

    #[inline]
    fn scatter(
        out: &[Out],
        s: Slots<'_>,
        touch: &[bool],
        _carry: &mut (),
        acc: &mut ForceAccum,
        p: &Particles,
        sc: ScatterCtx,
    ) {
        let (nlocal, newton) = (sc.nlocal, sc.newton);
        for (((&i, &j), &[f, oti, otj]), &t) in s.i.iter().zip(s.j).zip(out).zip(touch) {
            if !t {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            let fi = &mut acc.f[i];
            fi[0] += f[0];
            fi[1] += f[1];
            fi[2] += f[2];
            let ti = &mut acc.torque[i];
            ti[0] -= oti[0];
            ti[1] -= oti[1];
            ti[2] -= oti[2];
            if newton || j < nlocal {
                let fj = &mut acc.f[j];
                fj[0] -= f[0];
                fj[1] -= f[1];
                fj[2] -= f[2];
                let tj = &mut acc.torque[j];
                tj[0] -= otj[0];
                tj[1] -= otj[1];
                tj[2] -= otj[2];
            }
            if sc.tally {
                let (xi, xj) = (p.x[i], p.x[j]);
                let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                acc.tally(i, j, nlocal, newton, f, d);
            }
        }
    }

    fn flush((): (), _acc: &mut ForceAccum) {}

    fn with_scratch<R>(f: impl FnOnce(&mut Scratch<Self>) -> R) -> R {
        SERIAL_SCRATCH.with_borrow_mut(f)
    }
}

thread_local! {
    /// The serial pass's block and outputs, reused from step to step.
    static SERIAL_SCRATCH: std::cell::RefCell<Scratch<ThreeD>> =
        std::cell::RefCell::new(Scratch::new());
}

/// The virial of a parallel evaluation, serially in LAMMPS's slot order.
pub(super) fn tally_rows(
    table: &SlotTable,
    rows: &[Out],
    e: &Eval<'_>,
    touch: &[bool],
    acc: &mut ForceAccum,
) {
    let (p, nlocal, newton) = (e.p, e.p.nlocal, table.newton());
    for (slot, ((&j, row), &t)) in e.list.j.iter().zip(rows).zip(touch).enumerate() {
        if !t {
            continue;
        }
        let (i, j) = (table.owner(slot), j as usize);
        let (xi, xj) = (p.x[i], p.x[j]);
        let d = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        acc.tally(i, j, nlocal, newton, row[0], d);
    }
}

/// Slots evaluated stage by stage: each stage is a short loop whose iterations are
/// independent and branch-free (selects instead of `if`), so the CPU overlaps the long
/// sqrt/division chains of many contacts instead of waiting on one contact's chain, and
/// unpredictable branches (frame update, sliding) cost no pipeline flushes. The values
/// are those of LAMMPS's branchy code: both sides are computed, one is kept.
#[derive(Clone, Copy)]
pub(super) struct Block {
    n: usize,
    touch: [bool; BLOCK],
    nx: [f64; BLOCK],
    ny: [f64; BLOCK],
    nz: [f64; BLOCK],
    vtr1: [f64; BLOCK],
    vtr2: [f64; BLOCK],
    vtr3: [f64; BLOCK],
    fntot: [f64; BLOCK],
    fscrit: [f64; BLOCK],
    k_t: [f64; BLOCK],
    damp_t: [f64; BLOCK],
    dist_i: [f64; BLOCK],
    dist_j: [f64; BLOCK],
    coeff: [HotCoeff; BLOCK],
    dx: [f64; BLOCK],
    dy: [f64; BLOCK],
    dz: [f64; BLOCK],
    r: [f64; BLOCK],
    radi: [f64; BLOCK],
    radj: [f64; BLOCK],
    vr1: [f64; BLOCK],
    vr2: [f64; BLOCK],
    vr3: [f64; BLOCK],
    wr1: [f64; BLOCK],
    wr2: [f64; BLOCK],
    wr3: [f64; BLOCK],
    delta: [f64; BLOCK],
    a: [f64; BLOCK],
}

impl Default for Block {
    fn default() -> Self {
        Block {
            n: 0,
            touch: [false; BLOCK],
            nx: [0.0; BLOCK],
            ny: [0.0; BLOCK],
            nz: [0.0; BLOCK],
            vtr1: [0.0; BLOCK],
            vtr2: [0.0; BLOCK],
            vtr3: [0.0; BLOCK],
            fntot: [0.0; BLOCK],
            fscrit: [0.0; BLOCK],
            k_t: [0.0; BLOCK],
            damp_t: [0.0; BLOCK],
            dist_i: [0.0; BLOCK],
            dist_j: [0.0; BLOCK],
            coeff: [HotCoeff::default(); BLOCK],
            dx: [0.0; BLOCK],
            dy: [0.0; BLOCK],
            dz: [0.0; BLOCK],
            r: [0.0; BLOCK],
            radi: [0.0; BLOCK],
            radj: [0.0; BLOCK],
            vr1: [0.0; BLOCK],
            vr2: [0.0; BLOCK],
            vr3: [0.0; BLOCK],
            wr1: [0.0; BLOCK],
            wr2: [0.0; BLOCK],
            wr3: [0.0; BLOCK],
            delta: [0.0; BLOCK],
            a: [0.0; BLOCK],
        }
    }
}

impl Block {
    /// Geometry, Hertz normal force with Tsuji damping, relative tangential velocity,
    /// Coulomb limit (LAMMPS's order of operations), in three short loops, each with a
    /// single sqrt on its dependency chain, so that many slots are in flight at once.
    fn normal<O: Orders>(
        &mut self,
        model: &HotModel,
        p: &Particles,
        bi: &[u32],
        bj: &[u32],
        pc: &[[f64; 2]],
    ) {
        let n = bi.len().min(bj.len()).min(pc.len()).min(BLOCK);
        self.n = n;
        // One range test against the shortest particle array lets the compiler drop the
        // per-array bounds checks below (they were ~20% of the kernel's samples).
        let lim =
            p.x.len()
                .min(p.v.len())
                .min(p.omega.len())
                .min(p.radius.len())
                .min(p.type_.len());
        // (1) gather, distance
        for k in 0..n {
            let i = bi[k] as usize;
            let j = bj[k] as usize;
            if i >= lim || j >= lim {
                self.touch[k] = false;
                continue;
            }
            let xi = p.x[i];
            let xj = p.x[j];
            let delx = xi[0] - xj[0];
            let dely = xi[1] - xj[1];
            let delz = xi[2] - xj[2];
            let rsq = delx * delx + dely * dely + delz * delz;
            let radi = p.radius[i];
            let radj = p.radius[j];
            let radsum = radi + radj;
            let coeff = model
                .coeffs
                .get(p.type_[i] * model.n1 + p.type_[j])
                .copied()
                .flatten();
            self.touch[k] = coeff.is_some() && rsq < radsum * radsum;
            self.coeff[k] = coeff.unwrap_or_default();
            self.dx[k] = delx;
            self.dy[k] = dely;
            self.dz[k] = delz;
            self.r[k] = rsq.sqrt();
            self.radi[k] = radi;
            self.radj[k] = radj;
            let (vi, vj) = (p.v[i], p.v[j]);
            self.vr1[k] = vi[0] - vj[0];
            self.vr2[k] = vi[1] - vj[1];
            self.vr3[k] = vi[2] - vj[2];
            let (wi, wj) = (p.omega[i], p.omega[j]);
            self.wr1[k] = radi * wi[0] + radj * wj[0];
            self.wr2[k] = radi * wi[1] + radj * wj[1];
            self.wr3[k] = radi * wi[2] + radj * wj[2];
        }
        // (2) normal, overlap, contact radius a = sqrt(delta reff)
        for k in 0..n {
            let r = self.r[k];
            let radsum = self.radi[k] + self.radj[k];
            let reff = pc[k][0];
            let rinv = 1.0 / r;
            self.nx[k] = self.dx[k] * rinv;
            self.ny[k] = self.dy[k] * rinv;
            self.nz[k] = self.dz[k] * rinv;
            let delta = radsum - r;
            self.delta[k] = delta;
            let dr = delta * reff;
            self.a[k] = dr.sqrt();
        }
        // (3) Hertz + Tsuji normal force, tangential relative velocity, Coulomb limit
        for k in 0..n {
            let c = self.coeff[k];
            let (nx, ny, nz) = (self.nx[k], self.ny[k], self.nz[k]);
            let (vr1, vr2, vr3) = (self.vr1[k], self.vr2[k], self.vr3[k]);
            let vnnr = vr1 * nx + vr2 * ny + vr3 * nz;
            let vn1 = nx * vnnr;
            let vn2 = ny * vnnr;
            let vn3 = nz * vnnr;
            let meff = pc[k][1];
            let delta = self.delta[k];
            let a = self.a[k];
            let (fne, damp_normal_prefactor) =
                orders::normal_force::<O>(c.kn, delta, a, meff, c.damp);
            let fdamp = -damp_normal_prefactor * vnnr;
            let fntot = fne + fdamp;

            let vt1 = vr1 - vn1;
            let vt2 = vr2 - vn2;
            let vt3 = vr3 - vn3;
            let (wr1, wr2, wr3) = (self.wr1[k], self.wr2[k], self.wr3[k]);
            self.vtr1[k] = vt1 - (nz * wr2 - ny * wr3);
            self.vtr2[k] = vt2 - (nx * wr3 - nz * wr1);
            self.vtr3[k] = vt3 - (ny * wr1 - nx * wr2);

            let fncrit = fntot.abs();
            self.fscrit[k] = c.mu * fncrit;
            let mut k_tangential = c.kt;
            self.damp_t[k] = c.xgammat * damp_normal_prefactor;
            k_tangential *= a;
            self.k_t[k] = k_tangential;
            self.fntot[k] = fntot;
            self.dist_i[k] = self.radi[k] - 0.5 * delta;
            self.dist_j[k] = self.radj[k] - 0.5 * delta;
        }
    }

    /// Mindlin history update: rotate the stored shear displacement into the current
    /// tangent plane (when its normal part is not negligible), then add vtr·dt.
    fn history(&self, hist: &mut [f64], dt: f64) {
        let n = self.n.min(BLOCK);
        for (k, h) in hist.chunks_exact_mut(3).take(n).enumerate() {
            if k >= n {
                break;
            }
            let (nx, ny, nz) = (self.nx[k], self.ny[k], self.nz[k]);
            let (h0, h1, h2) = (h[0], h[1], h[2]);
            let rsht = h0 * nx + h1 * ny + h2 * nz;
            let frameupdate = rsht.abs() * self.k_t[k] > EPSILON * self.fscrit[k];
            let shrmag = (h0 * h0 + h1 * h1 + h2 * h2).sqrt();
            let p0 = h0 - rsht * nx;
            let p1 = h1 - rsht * ny;
            let p2 = h2 - rsht * nz;
            let prjmag = (p0 * p0 + p1 * p1 + p2 * p2).sqrt();
            let scalefac = if prjmag > 0.0 { shrmag / prjmag } else { 0.0 };
            let (h0, h1, h2) = if frameupdate {
                (p0 * scalefac, p1 * scalefac, p2 * scalefac)
            } else {
                (h0, h1, h2)
            };
            h[0] = h0 + self.vtr1[k] * dt;
            h[1] = h1 + self.vtr2[k] * dt;
            h[2] = h2 + self.vtr3[k] * dt;
        }
    }

    /// Tangential force with the Coulomb cap (history rescaled when sliding), the
    /// per-slot force and torque terms (f, τ_i and τ_j terms);
    /// non-touching slots get zero history and rows.
    fn tangential<O: Orders>(&self, hist: &mut [f64], out: &mut [Out], touch: &mut [bool]) {
        for (k, ((h, o), t)) in hist
            .chunks_exact_mut(3)
            .zip(out.iter_mut())
            .zip(touch.iter_mut())
            .take(self.n.min(BLOCK))
            .enumerate()
        {
            if k >= BLOCK {
                break;
            }
            let (k_t, damp_t, fscrit) = (self.k_t[k], self.damp_t[k], self.fscrit[k]);
            let (vtr1, vtr2, vtr3) = (self.vtr1[k], self.vtr2[k], self.vtr3[k]);
            let (h0, h1, h2) = (h[0], h[1], h[2]);
            let fs1 = -k_t * h0 - damp_t * vtr1;
            let fs2 = -k_t * h1 - damp_t * vtr2;
            let fs3 = -k_t * h2 - damp_t * vtr3;
            let fs = (fs1 * fs1 + fs2 * fs2 + fs3 * fs3).sqrt();
            let slide = fs > fscrit;
            let shrmag = (h0 * h0 + h1 * h1 + h2 * h2).sqrt();
            let minv = -1.0 / k_t;
            let s0 = orders::cap::<O>(fs1, damp_t * vtr1, minv, fscrit, fs);
            let s1 = orders::cap::<O>(fs2, damp_t * vtr2, minv, fscrit, fs);
            let s2 = orders::cap::<O>(fs3, damp_t * vtr3, minv, fscrit, fs);
            let ratio = orders::scale::<O>(fscrit, fs);
            let ((fs1, fs2, fs3), (h0, h1, h2)) = if slide {
                if shrmag != 0.0 {
                    ((fs1 * ratio, fs2 * ratio, fs3 * ratio), (s0, s1, s2))
                } else {
                    ((0.0, 0.0, 0.0), (h0, h1, h2))
                }
            } else {
                ((fs1, fs2, fs3), (h0, h1, h2))
            };
            let touching = self.touch[k];
            *t = touching;
            let (nx, ny, nz) = (self.nx[k], self.ny[k], self.nz[k]);
            let fntot = self.fntot[k];
            let tor1 = ny * fs3 - nz * fs2;
            let tor2 = nz * fs1 - nx * fs3;
            let tor3 = nx * fs2 - ny * fs1;
            let (di, dj) = (self.dist_i[k], self.dist_j[k]);
            if touching {
                h[0] = h0;
                h[1] = h1;
                h[2] = h2;
                *o = [
                    [nx * fntot + fs1, ny * fntot + fs2, nz * fntot + fs3],
                    [di * tor1, di * tor2, di * tor3],
                    [dj * tor1, dj * tor2, dj * tor3],
                ];
            } else {
                h[0] = 0.0;
                h[1] = 0.0;
                h[2] = 0.0;
                *o = [[0.0; 3]; 3];
            }
        }
    }
}
