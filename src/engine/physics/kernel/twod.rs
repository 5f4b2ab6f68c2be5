//! The 2-D form of the specialised kernel: the x and y force, the z torque and the three
//! history values of [`HotState::compute`](super::HotState::compute)'s 3-D arithmetic, bit for bit, with the
//! z components that are provably zero (or provably irrelevant) left out.
//!
//! It applies when every particle (owned and ghost) has the same bits in x_z, and +0 in
//! v_z, ω_x and ω_y (what `fix enforce2d` leaves behind), the coefficients are finite
//! with kt > 0 and kn, damp, γ_t, μ not negative (sign bit clear), and the history is
//! being updated (not a run setup). Then, in the 3-D code (IEEE round-to-nearest, no
//! NaN in the x/y state):
//!
//! * dz = +0, vr3 = +0, wr1 = wr2 = +0 (r·(+0) + r·(+0)), nz = dz/r = +0;
//! * rsq = (dx²+dy²) + (+0) and the other sums of squares gain an exact +0 (a sum of
//!   squares is never −0), so dropping the z term changes no bit;
//! * vnnr = (vr1 nx + vr2 ny) + (+0): kept literally (`+ 0.0` turns −0 into +0);
//! * vtr1 = vt1 − ((+0) − ny wr3): kept literally; vtr2 = vt2 − (nx wr3 − (+0)) = vt2 −
//!   nx wr3 exactly (x − (+0) = x for every x);
//! * vt3 = +0 − (+0)·vnnr = +0 and vtr3 = +0 − (±0) = +0, so after the history update
//!   h_z = (±0)·s + (+0)·dt = +0 for every slot;
//! * rsht = (h0 nx + h1 ny) + (±0): it differs only in the sign of a zero, and a zero
//!   rsht is used only through |rsht| in the frame-update test (false) and in the
//!   projection that test then discards;
//! * fs3 = (−kt)(+0) − damp_t (+0) = −0; when sliding with a non-zero history the
//!   rescaled h_z = minv ((fscrit (−0))/fs + damp_t (+0)) = minv (+0) = −0 (minv < 0;
//!   in 2025's order ((s (−0)) + damp_t (+0)) minv, with s = fscrit (1/fs) ≥ 0, is the
//!   same −0), otherwise h_z stays +0; non-touching slots store +0.
//!
//! The z force and the x/y torques are not computed: the caller uses this kernel only
//! when `fix enforce2d` over every atom is the first fix to touch forces after the pair
//! (it overwrites them with +0, which is what this kernel stores) and no virial is
//! tallied on the step.
//!
//! Each slot gives two rows, (−f_x, −f_y, τ_i,z) for its atom i and (f_x, f_y, τ_j,z)
//! for j, so that adding them in is `sum -= row` with no branch on the role: x − (−y)
//! is x + y exactly, and a non-touching slot's rows of +0 leave every sum unchanged, as
//! skipping it does. On one thread they are subtracted at once; a parallel step keeps
//! (f_x, f_y, τ_i,z, τ_j,z) per slot and its gather negates f for i (the same −f_x
//! bits) and skips non-touching slots (whose stored zeros would, negated, turn a −0 sum
//! into +0).

use rayon::prelude::*;

use super::driver::{Dim, Eval, ScatterCtx, Scratch, Slots, BLOCK};
use super::orders::{self, Orders};
use super::{HotCoeff, HotModel, EPSILON};
use crate::engine::physics::parallel::in_pool;
use crate::engine::physics::particles::{ForceAccum, Particles};

/// One slot's two rows: (−f_x, −f_y, τ_i,z) for i and (f_x, f_y, τ_j,z) for j.
type Out = [[f64; 3]; 2];

/// Whether the particles satisfy the 2-D invariants of the module docs.
pub(super) fn planar(p: &Particles) -> bool {
    let Some(z0) = p.x.first().map(|x| x[2].to_bits()) else {
        return true;
    };
    // One OR over everything that must be zero (x_z XOR the first x_z, v_z, ω_x, ω_y),
    // tested once at the end: no branch per atom (an OR is the same for any split).
    let bits = |((x, v), w): ((&[f64; 3], &[f64; 3]), &[f64; 3])| {
        (x[2].to_bits() ^ z0) | v[2].to_bits() | w[0].to_bits() | w[1].to_bits()
    };
    // The owned part was tested while copied (`Particles::load_step`): only the ghosts.
    if let Some(owned) = p.owned_flat() {
        let lo = p.nlocal.min(p.x.len());
        let ghosts = p.x[lo..]
            .iter()
            .zip(p.v.get(lo..).unwrap_or(&[]))
            .zip(p.omega.get(lo..).unwrap_or(&[]))
            .fold(owned, |a, t| a | bits(t));
        return ghosts == 0 && p.x.len() == p.v.len() && p.x.len() == p.omega.len();
    }
    let acc = if in_pool() {
        p.x.par_iter()
            .zip(p.v.par_iter())
            .zip(p.omega.par_iter())
            .with_min_len(4096)
            .map(bits)
            .reduce(|| 0, |a, b| a | b)
    } else {
        p.x.iter()
            .zip(p.v.iter())
            .zip(p.omega.iter())
            .fold(0u64, |a, t| a | bits(t))
    };
    acc == 0 && p.x.len() == p.v.len() && p.x.len() == p.omega.len()
}

/// Whether the coefficients satisfy the sign conditions of the module docs.
pub(super) fn coeffs_ok(c: &HotCoeff) -> bool {
    let nonneg = |x: f64| x.is_finite() && x.is_sign_positive();
    nonneg(c.kn)
        && nonneg(c.damp)
        && nonneg(c.xgammat)
        && nonneg(c.mu)
        && nonneg(c.kt)
        && c.kt > 0.0
}

/// The 2-D kernel for the generic driver.
pub(super) struct TwoD;

/// The serial scatter's running sums of atom `ci` (see [`TwoD::scatter`]).
pub(super) struct Carry {
    ci: usize,
    fx: f64,
    fy: f64,
    tz: f64,
}

impl Dim for TwoD {
    type Block = Block;
    type Out = Out;
    /// (f_x, f_y, τ_i,z, τ_j,z) on j: 32 B per slot; the gather negates f for i.
    type Row = [f64; 4];
    type Sum = (f64, f64, f64);
    type Carry = Carry;

    const ZERO_OUT: Out = [[0.0; 3]; 2];
    const ZERO_ROW: [f64; 4] = [0.0; 4];

    fn block() -> Block {
        Block::default()
    }

    /// Always updates the history: the caller takes this kernel only then.
    #[inline]
    fn eval<O: Orders>(
        blk: &mut Block,
        e: &Eval<'_>,
        s: Slots<'_>,
        hist: &mut [f64],
        touch: &mut [bool],
        out: &mut [Out],
    ) {
        blk.eval::<O>(e.model, e.p, (s.i, s.j, s.pc), hist, out, touch, e.dt);
    }

    /// j's force and both torques are kept; the gather negates for i, as the kernel did.
    #[inline]
    fn keep(out: &[Out], rows: &mut [[f64; 4]]) {
        for (o, r) in rows.iter_mut().zip(out) {
            *o = [r[1][0], r[1][1], r[0][2], r[1][2]];
        }
    }

    #[inline]
    fn add((fx, fy, tz): &mut Self::Sum, r: &[f64; 4], as_j: bool) {
        if as_j {
            *fx -= r[0];
            *fy -= r[1];
            *tz -= r[3];
        } else {
            *fx -= -r[0];
            *fy -= -r[1];
            *tz -= r[2];
        }
    }

    #[inline]
    fn put((fx, fy, tz): Self::Sum, f: &mut [f64; 3], t: &mut [f64; 3]) {
        *f = [fx, fy, 0.0];
        *t = [0.0, 0.0, tz];
    }

    fn carry() -> Carry {
        Carry {
            ci: usize::MAX,
            fx: 0.0,
            fy: 0.0,
            tz: 0.0,
        }
    }

    /// Both rows of every slot are subtracted: a non-touching slot's rows are +0, which
    /// changes no sum. f_z and τ_x, τ_y stay the +0 of the serial start. Atom i's own
    /// slots are consecutive (slot_i ascends): its sums stay in registers over them,
    /// loaded with what earlier slots added to it as a j and stored back before later
    /// slots can add to it again.
    #[inline]
    fn scatter(
        out: &[Out],
        s: Slots<'_>,
        _touch: &[bool],
        carry: &mut Carry,
        acc: &mut ForceAccum,
        _p: &Particles,
        sc: ScatterCtx,
    ) {
        let (nlocal, newton) = (sc.nlocal, sc.newton);
        let Carry {
            mut ci,
            mut fx,
            mut fy,
            mut tz,
        } = *carry;
        for ((&i, &j), rr) in s.i.iter().zip(s.j).zip(out) {
            let (i, j) = (i as usize, j as usize);
            if i != ci {
                store(acc, ci, fx, fy, tz);
                ci = i;
                (fx, fy, tz) = load(acc, i);
            }
            fx -= rr[0][0];
            fy -= rr[0][1];
            tz -= rr[0][2];
            if newton || j < nlocal {
                if let (Some(fj), Some(tj)) = (acc.f.get_mut(j), acc.torque.get_mut(j)) {
                    fj[0] -= rr[1][0];
                    fj[1] -= rr[1][1];
                    tj[2] -= rr[1][2];
                }
            }
        }
        *carry = Carry { ci, fx, fy, tz };
    }

    fn flush(c: Carry, acc: &mut ForceAccum) {
        store(acc, c.ci, c.fx, c.fy, c.tz);
    }

    fn with_scratch<R>(f: impl FnOnce(&mut Scratch<Self>) -> R) -> R {
        SERIAL_SCRATCH.with_borrow_mut(f)
    }
}

thread_local! {
    /// The serial pass's block and rows (~15 kB), reused from step to step.
    static SERIAL_SCRATCH: std::cell::RefCell<Scratch<TwoD>> =
        std::cell::RefCell::new(Scratch::new());
}

/// Atom `a`'s f_x, f_y, τ_z (nothing for an index past the end).
fn load(acc: &ForceAccum, a: usize) -> (f64, f64, f64) {
    match (acc.f.get(a), acc.torque.get(a)) {
        (Some(f), Some(t)) => (f[0], f[1], t[2]),
        _ => (0.0, 0.0, 0.0),
    }
}

/// Stores what [`load`] loaded (nothing for an index past the end, e.g. `usize::MAX`).
fn store(acc: &mut ForceAccum, a: usize, fx: f64, fy: f64, tz: f64) {
    if let (Some(f), Some(t)) = (acc.f.get_mut(a), acc.torque.get_mut(a)) {
        f[0] = fx;
        f[1] = fy;
        t[2] = tz;
    }
}

/// Slots evaluated stage by stage, as in the 3-D kernel's `Block`.
#[derive(Clone, Copy)]
pub(super) struct Block {
    n: usize,
    touch: [bool; BLOCK],
    coeff: [HotCoeff; BLOCK],
    dx: [f64; BLOCK],
    dy: [f64; BLOCK],
    r: [f64; BLOCK],
    radi: [f64; BLOCK],
    radj: [f64; BLOCK],
    vr1: [f64; BLOCK],
    vr2: [f64; BLOCK],
    wr3: [f64; BLOCK],
    nx: [f64; BLOCK],
    ny: [f64; BLOCK],
    delta: [f64; BLOCK],
    a: [f64; BLOCK],
    vtr1: [f64; BLOCK],
    vtr2: [f64; BLOCK],
    fntot: [f64; BLOCK],
    fscrit: [f64; BLOCK],
    k_t: [f64; BLOCK],
    damp_t: [f64; BLOCK],
    fs1: [f64; BLOCK],
    fs2: [f64; BLOCK],
    fs: [f64; BLOCK],
    /// History x and y, loaded from the slot's three values, then updated.
    hx: [f64; BLOCK],
    hy: [f64; BLOCK],
    /// Sliding slots of the block (indices), `nslide` of them.
    sl: [u8; BLOCK],
    nslide: usize,
}

impl Default for Block {
    fn default() -> Self {
        let z = [0.0; BLOCK];
        Block {
            n: 0,
            touch: [false; BLOCK],
            coeff: [HotCoeff::default(); BLOCK],
            dx: z,
            dy: z,
            r: z,
            radi: z,
            radj: z,
            vr1: z,
            vr2: z,
            wr3: z,
            nx: z,
            ny: z,
            delta: z,
            a: z,
            vtr1: z,
            vtr2: z,
            fntot: z,
            fscrit: z,
            k_t: z,
            damp_t: z,
            fs1: z,
            fs2: z,
            fs: z,
            hx: z,
            hy: z,
            sl: [0; BLOCK],
            nslide: 0,
        }
    }
}

impl Block {
    /// All stages for one block of slots: `slots` = (i, j, pair constants) per slot.
    #[allow(clippy::too_many_arguments)]
    fn eval<O: Orders>(
        &mut self,
        model: &HotModel,
        p: &Particles,
        slots: (&[u32], &[u32], &[[f64; 2]]),
        hist: &mut [f64],
        rows: &mut [Out],
        touch: &mut [bool],
        dt: f64,
    ) {
        let (bi, bj, pc) = slots;
        match &model.uniform {
            Some(u) => self.normal::<O, true>(model, u, p, bi, bj, pc),
            None => self.normal::<O, false>(model, &HotCoeff::default(), p, bi, bj, pc),
        }
        self.history_tangential(hist, rows, touch, dt);
        self.slide::<O>(hist, rows);
    }

    /// Geometry, Hertz + Tsuji normal force, tangential relative velocity and Coulomb
    /// limit; `U`: every type pair has the coefficients `uc`.
    fn normal<O: Orders, const U: bool>(
        &mut self,
        model: &HotModel,
        uc: &HotCoeff,
        p: &Particles,
        bi: &[u32],
        bj: &[u32],
        pc: &[[f64; 2]],
    ) {
        let n = bi.len().min(bj.len()).min(pc.len()).min(BLOCK);
        self.n = n;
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
            let (xi, xj) = (p.x[i], p.x[j]);
            let delx = xi[0] - xj[0];
            let dely = xi[1] - xj[1];
            let rsq = delx * delx + dely * dely;
            let radi = p.radius[i];
            let radj = p.radius[j];
            let radsum = radi + radj;
            let within = rsq < radsum * radsum;
            if U {
                self.touch[k] = within;
            } else {
                let coeff = model
                    .coeffs
                    .get(p.type_[i] * model.n1 + p.type_[j])
                    .copied()
                    .flatten();
                self.touch[k] = coeff.is_some() && within;
                self.coeff[k] = coeff.unwrap_or_default();
            }
            self.dx[k] = delx;
            self.dy[k] = dely;
            // Its square root is taken in (2), a loop without indirect access that the
            // compiler packs two to an instruction (sqrtpd: twice sqrtsd's throughput).
            self.r[k] = rsq;
            self.radi[k] = radi;
            self.radj[k] = radj;
            let (vi, vj) = (p.v[i], p.v[j]);
            self.vr1[k] = vi[0] - vj[0];
            self.vr2[k] = vi[1] - vj[1];
            self.wr3[k] = radi * p.omega[i][2] + radj * p.omega[j][2];
        }
        // (2) normal, overlap, contact radius a = sqrt(delta reff)
        for k in 0..n {
            let r = self.r[k].sqrt();
            self.r[k] = r;
            let radsum = self.radi[k] + self.radj[k];
            let rinv = 1.0 / r;
            self.nx[k] = self.dx[k] * rinv;
            self.ny[k] = self.dy[k] * rinv;
            let delta = radsum - r;
            self.delta[k] = delta;
            self.a[k] = (delta * pc[k][0]).sqrt();
        }
        // (3) Hertz + Tsuji normal force, tangential relative velocity, Coulomb limit
        for k in 0..n {
            let c = if U { *uc } else { self.coeff[k] };
            let (nx, ny) = (self.nx[k], self.ny[k]);
            let (vr1, vr2) = (self.vr1[k], self.vr2[k]);
            let vnnr = vr1 * nx + vr2 * ny + 0.0;
            let vn1 = nx * vnnr;
            let vn2 = ny * vnnr;
            let meff = pc[k][1];
            let delta = self.delta[k];
            let a = self.a[k];
            let (fne, damp_normal_prefactor) =
                orders::normal_force::<O>(c.kn, delta, a, meff, c.damp);
            let fdamp = -damp_normal_prefactor * vnnr;
            let fntot = fne + fdamp;
            let wr3 = self.wr3[k];
            self.vtr1[k] = (vr1 - vn1) - (0.0 - ny * wr3);
            self.vtr2[k] = (vr2 - vn2) - nx * wr3;
            self.fscrit[k] = c.mu * fntot.abs();
            self.damp_t[k] = c.xgammat * damp_normal_prefactor;
            self.k_t[k] = c.kt * a;
            self.fntot[k] = fntot;
        }
    }

    /// Mindlin history update (the z value is +0 afterwards, see the module docs), the
    /// tangential force with the Coulomb cap, and the slot's two gather rows, in one
    /// loop. Sliding slots (fs > fscrit, a minority) are written as if sticking and
    /// queued; [`Block::slide`] then redoes them, so that the rescale's four divisions
    /// are paid only where they are used.
    fn history_tangential(
        &mut self,
        hist: &mut [f64],
        rows: &mut [Out],
        touch: &mut [bool],
        dt: f64,
    ) {
        let n = self.n.min(BLOCK);
        for (k, h) in hist.chunks_exact(3).take(n).enumerate() {
            if k >= BLOCK {
                break;
            }
            self.hx[k] = h[0];
            self.hy[k] = h[1];
        }
        // History update and the tangential force as if sticking: only arithmetic and
        // selects over the block's arrays, so that the three square roots and the
        // division are packed (sqrtpd/divpd) like stage (2)'s.
        for k in 0..n {
            let (nx, ny) = (self.nx[k], self.ny[k]);
            let (k_t, damp_t, fscrit) = (self.k_t[k], self.damp_t[k], self.fscrit[k]);
            let (vtr1, vtr2) = (self.vtr1[k], self.vtr2[k]);
            let (h0, h1) = (self.hx[k], self.hy[k]);
            let rsht = h0 * nx + h1 * ny;
            let frameupdate = rsht.abs() * k_t > EPSILON * fscrit;
            let shrmag = (h0 * h0 + h1 * h1).sqrt();
            let p0 = h0 - rsht * nx;
            let p1 = h1 - rsht * ny;
            let prjmag = (p0 * p0 + p1 * p1).sqrt();
            let q = shrmag / prjmag;
            let scalefac = if prjmag > 0.0 { q } else { 0.0 };
            let (h0, h1) = if frameupdate {
                (p0 * scalefac, p1 * scalefac)
            } else {
                (h0, h1)
            };
            let h0 = h0 + vtr1 * dt;
            let h1 = h1 + vtr2 * dt;
            let fs1 = -k_t * h0 - damp_t * vtr1;
            let fs2 = -k_t * h1 - damp_t * vtr2;
            self.hx[k] = h0;
            self.hy[k] = h1;
            self.fs1[k] = fs1;
            self.fs2[k] = fs2;
            self.fs[k] = (fs1 * fs1 + fs2 * fs2).sqrt();
        }
        let mut ns = 0usize;
        for (k, ((h, o), t)) in hist
            .chunks_exact_mut(3)
            .zip(rows.iter_mut())
            .zip(touch.iter_mut())
            .take(n)
            .enumerate()
        {
            if k >= BLOCK {
                break;
            }
            let (nx, ny) = (self.nx[k], self.ny[k]);
            let (fs1, fs2) = (self.fs1[k], self.fs2[k]);
            self.sl[ns] = k as u8;
            ns += usize::from(self.fs[k] > self.fscrit[k]);
            let touching = self.touch[k];
            *t = touching;
            let fntot = self.fntot[k];
            let tor3 = nx * fs2 - ny * fs1;
            let delta = self.delta[k];
            let di = self.radi[k] - 0.5 * delta;
            let dj = self.radj[k] - 0.5 * delta;
            if touching {
                h[0] = self.hx[k];
                h[1] = self.hy[k];
                h[2] = 0.0;
                let fx = nx * fntot + fs1;
                let fy = ny * fntot + fs2;
                o[0] = [-fx, -fy, di * tor3];
                o[1] = [fx, fy, dj * tor3];
            } else {
                h[0] = 0.0;
                h[1] = 0.0;
                h[2] = 0.0;
                o[0] = [0.0; 3];
                o[1] = [0.0; 3];
            }
        }
        self.nslide = ns;
    }

    /// The sliding slots queued by [`Block::history_tangential`]: Coulomb rescale of
    /// the force and the history (LAMMPS's order of operations), rows rewritten.
    fn slide<O: Orders>(&self, hist: &mut [f64], rows: &mut [Out]) {
        for &k in &self.sl[..self.nslide.min(BLOCK)] {
            let k = usize::from(k);
            if !self.touch[k] {
                continue;
            }
            let (Some(h), Some(o)) = (hist.get_mut(3 * k..3 * k + 3), rows.get_mut(k)) else {
                continue;
            };
            let (k_t, damp_t, fscrit) = (self.k_t[k], self.damp_t[k], self.fscrit[k]);
            let (vtr1, vtr2) = (self.vtr1[k], self.vtr2[k]);
            let (fs1, fs2, fs) = (self.fs1[k], self.fs2[k], self.fs[k]);
            let (h0, h1) = (h[0], h[1]);
            // shrmag != 0 exactly when its square-sum is (sqrt of a positive is positive)
            let (fs1, fs2) = if h0 * h0 + h1 * h1 != 0.0 {
                let ratio = orders::scale::<O>(fscrit, fs);
                let minv = -1.0 / k_t;
                h[0] = orders::cap::<O>(fs1, damp_t * vtr1, minv, fscrit, fs);
                h[1] = orders::cap::<O>(fs2, damp_t * vtr2, minv, fscrit, fs);
                h[2] = -0.0;
                (fs1 * ratio, fs2 * ratio)
            } else {
                (0.0, 0.0)
            };
            let (nx, ny) = (self.nx[k], self.ny[k]);
            let fntot = self.fntot[k];
            let tor3 = nx * fs2 - ny * fs1;
            let delta = self.delta[k];
            let di = self.radi[k] - 0.5 * delta;
            let dj = self.radj[k] - 0.5 * delta;
            let fx = nx * fntot + fs1;
            let fy = ny * fntot + fs2;
            o[0] = [-fx, -fy, di * tor3];
            o[1] = [fx, fy, dj * tor3];
        }
    }
}
