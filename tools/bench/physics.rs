//! Criterion benches of the two hot spots of a granular step (issue #5):
//!
//! * `neighbour_build`: binning + the half size list (`Bins::build`),
//! * `contact`: one force evaluation over that list, LAMMPS-order generic kernel
//!   (`PairGranular::compute`) against the specialised deterministic kernel
//!   (`HotState::compute`) on 1 and 2 rayon threads.
//!
//! The scene is the paper's: a 2-D hexagonal crystal of d = 1 mm spheres at 0.999 d
//! spacing (every neighbour overlaps slightly), periodic in x, with deterministic
//! pseudo-random velocities and spins so that sticking and sliding contacts both occur.
//!
//! `cargo bench --bench physics`; whole-program timings against LAMMPS: tools/bench/run.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use lmp_rs::diag::Span;
use lmp_rs::engine::physics::comm::Comm;
use lmp_rs::engine::physics::kernel::{HotModel, HotState};
use lmp_rs::engine::physics::neighbor::{Bins, NeighList};
use lmp_rs::engine::physics::pair::granular::{ComputeCtx, PairGranular};
use lmp_rs::engine::physics::parallel::with_parallel;
use lmp_rs::engine::physics::particles::{ForceAccum, Particles};
use lmp_rs::engine::state::system::{Domain, Face};
use lmp_rs::script::command::{Command, Word};
use std::time::Duration;

const D: f64 = 1.0e-3;
const SKIN: f64 = 2.0e-4;
const DT: f64 = 8.9e-6;

fn command(line: &str) -> Command {
    let mut words: Vec<Word> = line
        .split_whitespace()
        .map(|t| Word {
            text: t.to_string(),
            span: Span::default(),
            quoted: false,
        })
        .collect();
    let name = words.remove(0);
    Command {
        name,
        args: words,
        span: Span::default(),
        text: line.to_string(),
    }
}

/// Deterministic numbers in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        2.0 * ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

struct Scene {
    p: Particles,
    bins: Bins,
    list: NeighList,
    pair: PairGranular,
}

/// `nx` atoms per row, `rows` rows: nx*rows atoms.
fn scene(nx: usize, rows: usize) -> Scene {
    let a = 0.999 * D;
    let h = 3f64.sqrt() / 2.0 * a;
    let domain = Domain {
        dimension: 2,
        lo: [0.0, -D, -0.5 * D],
        hi: [nx as f64 * a, rows as f64 * h + D, 0.5 * D],
        boundary: [
            [Face::Periodic, Face::Periodic],
            [Face::Fixed, Face::Fixed],
            [Face::Periodic, Face::Periodic],
        ],
    };
    let mut p = Particles::default();
    let mut rng = Lcg(5);
    let mass = 1000.0 * std::f64::consts::PI / 6.0 * D * D * D;
    for r in 0..rows {
        for c in 0..nx {
            let x = (c as f64 + 0.25 + 0.5 * (r % 2) as f64) * a;
            p.x.push([x, r as f64 * h, 0.0]);
            p.v.push([1e-4 * rng.next(), 1e-4 * rng.next(), 0.0]);
            p.omega.push([0.0, 0.0, 0.2 * rng.next()]);
            p.radius.push(0.5 * D);
            p.rmass.push(mass);
            p.type_.push(1);
            p.mask.push(1);
            p.tag.push(p.tag.len() as i64 + 1);
        }
    }
    p.nlocal = p.x.len();
    let cutneigh = D + SKIN;
    let mut comm = Comm::default();
    comm.borders(&mut p, &domain, 2, cutneigh)
        .expect("bench scene borders");
    let mut bins =
        Bins::setup(&domain, 2, cutneigh, cutneigh, 0.0, true).expect("bench scene bins");
    let mut list = NeighList::default();
    bins.build(&p, SKIN, usize::MAX, &mut list)
        .expect("bench scene list");
    let mut pair = PairGranular::new(&command("pair_style granular"), 1).expect("pair_style");
    pair.coeff(&command(
        "pair_coeff * * hertz/material 1e6 0.6 0.45 damping tsuji tangential mindlin NULL 1.0 0.1",
    ))
    .expect("pair_coeff");
    pair.init(&[0.0, 0.5 * D], &[0.0, 0.0]).expect("pair init");
    Scene {
        p,
        bins,
        list,
        pair,
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("rayon pool")
}

fn benches(c: &mut Criterion) {
    for &(nx, rows) in &[(150usize, 62usize), (300, 124)] {
        let mut s = scene(nx, rows);
        let n = s.p.nlocal;
        let nslots = s.list.j.len();

        let mut g = c.benchmark_group("neighbour_build");
        g.sample_size(20)
            .measurement_time(Duration::from_secs(3))
            .warm_up_time(Duration::from_secs(1));
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            let mut list = NeighList::default();
            b.iter(|| s.bins.build(&s.p, SKIN, usize::MAX, &mut list).is_ok())
        });
        g.finish();

        let mut g = c.benchmark_group("contact");
        g.sample_size(20)
            .measurement_time(Duration::from_secs(3))
            .warm_up_time(Duration::from_secs(1));
        let ctx = ComputeCtx {
            dt: DT,
            history_update: true,
            newton_pair: true,
            freeze_group_bit: 0,
        };
        let mut acc = ForceAccum::default();
        let mut hist = vec![0.0; 3 * nslots];
        let mut touch = vec![false; nslots];
        let nall = s.p.nall();
        g.bench_with_input(BenchmarkId::new("generic", n), &n, |b, _| {
            b.iter(|| {
                acc.clear(nall, false, false);
                s.pair
                    .compute(&s.p, &s.list, &mut hist, &mut touch, &ctx, &mut acc);
            })
        });
        let model = HotModel::detect(&s.pair).expect("the bench model is the hot one");
        let mut hot = HotState::default();
        // "hot": the 3-D specialised kernel; "hot2d": its 2-D form (the crystal is planar
        // and nothing here reads f_z or the x/y torques).
        for (name, twod) in [("hot", false), ("hot2d", true)] {
            for threads in [1usize, 2] {
                let pl = pool(threads);
                g.bench_with_input(
                    BenchmarkId::new(format!("{name}_{threads}t"), n),
                    &n,
                    |b, _| {
                        b.iter(|| {
                            // A step switches its parallel loops on only with threads > 1.
                            pl.install(|| {
                                with_parallel(threads > 1, || {
                                    acc.prepare(nall, false, false);
                                    hot.compute(
                                        &model, &s.p, &s.list, &mut hist, &mut touch, DT, true,
                                        true, 0, twod, &mut acc,
                                    );
                                })
                            })
                        })
                    },
                );
            }
        }
        g.finish();
    }
}

criterion_group!(physics, benches);
criterion_main!(physics);
