//! Speed of hitch-se2's inverse problems on seeded random targets.
//!
//! Run: `cargo bench --bench se2 -- --warm-up-time 1 --measurement-time 5`.
//! SE(2): targets uniform in `[−3, 3]² × [−π, π)`, α = 1, seed 7; elastica:
//! targets uniform in the disc of radius 0.9 with θ ∈ [−π, π), L = 1,
//! seed 7. Each iteration solves the next target of a cycle of 1024 (the
//! seed tables are built before the measurement):
//! * `se2_solve/random`, `elastica_solve/random`: criterion's usual timing,
//!   so a sample is the **mean** over the targets it cycled through (the
//!   slow tail of the fallback stages included);
//! * `se2_solve/median`, `elastica_solve/median`: `iter_custom` times every
//!   solve of a sample separately and reports iters × (the **median** of
//!   those per-target times), so criterion's estimates are medians over
//!   targets (the figure `crates/se2/RESULTS.md` reports).
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hitch::se2::{Pose, elastica, se2};
use hitch_core::Rng;
use std::hint::black_box;
use std::time::{Duration, Instant};

const N: usize = 1024;

fn bench(c: &mut Criterion) {
    let pi = std::f64::consts::PI;
    let mut s = Rng::new(7);
    let se2_targets: Vec<Pose> = (0..N)
        .map(|_| {
            Pose::new(
                6.0 * s.unit() - 3.0,
                6.0 * s.unit() - 3.0,
                2.0 * pi * s.unit() - pi,
            )
        })
        .collect();
    let el_targets: Vec<Pose> = (0..N)
        .map(|_| {
            let r = 0.9 * s.unit().sqrt();
            let a = 2.0 * pi * s.unit();
            Pose::new(r * a.cos(), r * a.sin(), 2.0 * pi * s.unit() - pi)
        })
        .collect();
    se2::warm_up();
    elastica::warm_up();
    // 100 % solved (also checked by the tests and `hitch-probe se2 sweep`).
    assert!(se2_targets.iter().all(|&q| se2::solve(q, 1.0).is_ok()));
    assert!(el_targets.iter().all(|&q| elastica::solve(q, 1.0).is_ok()));
    let mut g = c.benchmark_group("se2");
    let mut i = 0;
    g.bench_function(BenchmarkId::new("se2_solve", "random"), |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(se2::solve(black_box(se2_targets[i]), 1.0))
        })
    });
    let mut i = 0;
    g.bench_function(BenchmarkId::new("elastica_solve", "random"), |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(elastica::solve(black_box(el_targets[i]), 1.0))
        })
    });
    for (name, which) in [("se2_solve", 0), ("elastica_solve", 1)] {
        let mut i = 0;
        let mut times: Vec<Duration> = Vec::new();
        g.bench_function(BenchmarkId::new(name, "median"), |b| {
            b.iter_custom(|iters| {
                times.clear();
                for _ in 0..iters {
                    i = (i + 1) % N;
                    let t0 = Instant::now();
                    if which == 0 {
                        black_box(se2::solve(black_box(se2_targets[i]), 1.0)).ok();
                    } else {
                        black_box(elastica::solve(black_box(el_targets[i]), 1.0)).ok();
                    }
                    times.push(t0.elapsed());
                }
                times.sort_unstable();
                times
                    .get(times.len() / 2)
                    .map_or(Duration::ZERO, |m| m.mul_f64(iters as f64))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
