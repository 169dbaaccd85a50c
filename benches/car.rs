//! Speed of hitch-car's shortest paths against the `dubins_paths` crate (f64),
//! measured in one run on the same seeded queries.
//!
//! Run: `cargo bench --bench car -- --warm-up-time 1 --measurement-time 3`.
//! Queries: start and goal uniform in `[−10, 10]² × [−π, π)`, `R = 1`, seed 7.
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use dubins_paths::f64::{DubinsPath, PosRot};
use hitch::car::{Pose, dubins, reeds_shepp};
use hitch_core::Rng;
use std::hint::black_box;

const N: usize = 4096;

/// Seeded queries (the workspace's SplitMix64 [`Rng`]).
fn queries(seed: u64) -> Vec<(Pose, Pose)> {
    let mut rng = Rng::new(seed);
    let mut unit = move || rng.unit();
    let pi = std::f64::consts::PI;
    let mut pose = move || {
        Pose::new(
            20.0 * unit() - 10.0,
            20.0 * unit() - 10.0,
            2.0 * pi * unit() - pi,
        )
    };
    (0..N).map(|_| (pose(), pose())).collect()
}

fn bench(c: &mut Criterion) {
    let q = queries(7);
    let mut g = c.benchmark_group("car_dubins");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function(BenchmarkId::new("hitch", "shortest"), |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for &(s, e) in &q {
                sum +=
                    dubins::shortest(black_box(s), black_box(e), 1.0).map_or(0.0, |p| p.length());
            }
            sum
        })
    });
    g.bench_function(BenchmarkId::new("dubins_paths", "shortest_from"), |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for &(s, e) in &q {
                let q0 = PosRot::from_floats(s.x, s.y, s.theta);
                let q1 = PosRot::from_floats(e.x, e.y, e.theta);
                sum += DubinsPath::shortest_from(black_box(q0), black_box(q1), 1.0)
                    .map_or(0.0, |p| p.length());
            }
            sum
        })
    });
    g.finish();

    let mut g = c.benchmark_group("car_reeds_shepp");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function(BenchmarkId::new("hitch", "shortest"), |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for &(s, e) in &q {
                sum += reeds_shepp::shortest(black_box(s), black_box(e), 1.0)
                    .map_or(0.0, |p| p.length());
            }
            sum
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
