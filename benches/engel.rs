//! Speed of the Engel inverse solver (`hitch_engel::solve_with`, single
//! thread) over seeded random targets.
//!
//! Run: `cargo bench --bench engel -- --warm-up-time 1 --measurement-time 5`.
//! Targets: x, y, z, v uniform in [−2, 2], seed 7 (the start tables are
//! built before measuring). Two benchmarks:
//! * `engel_solve_random_target`: criterion's estimate of the mean time per
//!   solve, cycling through the 1 024 targets;
//! * `engel_solve_per_target`: the same solves timed one by one inside
//!   criterion's measurement loop (`iter_custom`); after the run it prints
//!   the per-solve distribution (median, p90, p99, max) and the success
//!   rate over all timed solves (quoted in `crates/engel/RESULTS.md`).
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use hitch::engel::{SolveOptions, solve_with};
use hitch_core::Rng;
use std::cell::RefCell;
use std::hint::black_box;
use std::time::{Duration, Instant};

const N: usize = 1024;

fn targets(seed: u64) -> Vec<[f64; 4]> {
    let mut rng = Rng(seed);
    let mut unit = move || rng.unit();
    (0..N)
        .map(|_| {
            [
                4.0 * unit() - 2.0,
                4.0 * unit() - 2.0,
                4.0 * unit() - 2.0,
                4.0 * unit() - 2.0,
            ]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let t = targets(7);
    let opts = SolveOptions {
        parallel: false,
        ..SolveOptions::default()
    };
    // Build the global solver (its tables) and warm the caches outside the
    // measurement.
    for q in &t {
        let _ = solve_with(*q, &opts);
    }
    let mut i = 0usize;
    c.bench_function("engel_solve_random_target", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(
                solve_with(black_box(t[i]), &opts)
                    .map(|g| g.length())
                    .unwrap_or(f64::NAN),
            )
        })
    });
    let samples: RefCell<Vec<f64>> = RefCell::new(Vec::new());
    let solved = RefCell::new(0usize);
    let mut j = 0usize;
    c.bench_function("engel_solve_per_target", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                j = (j + 1) % N;
                let s = Instant::now();
                let r = solve_with(black_box(t[j]), &opts);
                let d = s.elapsed();
                total += d;
                samples.borrow_mut().push(d.as_secs_f64() * 1e6);
                if r.is_ok() {
                    *solved.borrow_mut() += 1;
                }
                black_box(r.map(|g| g.length()).unwrap_or(f64::NAN));
            }
            total
        })
    });
    let mut v = samples.into_inner();
    if !v.is_empty() {
        v.sort_by(f64::total_cmp);
        let p = |x: f64| v[((x / 100.0) * (v.len() - 1) as f64).round() as usize];
        println!(
            "engel per-solve distribution over {} timed solves of {N} targets: median {:.1} µs, p90 {:.1} µs, p99 {:.1} µs, max {:.1} µs; solved {} ({:.2} %)",
            v.len(),
            p(50.0),
            p(90.0),
            p(99.0),
            v[v.len() - 1],
            solved.borrow(),
            100.0 * *solved.borrow() as f64 / v.len() as f64
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
