//! Plan times of hitch-planner: one nilpotent step, the paper's reparking
//! search, exact steering of Fig. parking1, and exact steering over 64
//! seeded random queries (one query per iteration, cycling; the estimate is
//! the mean per query — the median per query is printed by
//! `cargo run --release -p hitch-probe -- planner random-queries`).
//!
//! The group `planner_per_query` gives one criterion sample per query (64
//! seeded queries, flat sampling), so its median is the median plan time
//! per query; the bench also prints median / p90 / max per query. The
//! Engel table warm-up ([`hitch_planner::warm_up`], ≈ 1 s once per
//! process) runs before any measurement and is excluded.
//!
//! Run: `cargo bench --bench planner -- --warm-up-time 1 --measurement-time 5`
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use hitch_planner::step::nilpotent_step;
use hitch_planner::{PlanOptions, plan};
use hitch_trailer::coords::Coords;
use hitch_trailer::{TrailerPose, TrailerRobot};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_4};
use std::hint::black_box;
use std::time::{Duration, Instant};

// The seeded query distribution, shared with hitch-planner's tests.
#[path = "../crates/planner/tests/common/random_queries.rs"]
mod random_queries;
use random_queries::random_query;

fn bench(c: &mut Criterion) {
    hitch_planner::warm_up();
    let r14 = TrailerRobot::new(1.0, 4.0).expect("valid robot");
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, FRAC_PI_3);
    let q1 = TrailerPose::new(-1.0, 1.0, FRAC_PI_2, 0.0);
    let mut g = c.benchmark_group("planner");
    g.sample_size(20);
    g.bench_function("nilpotent_step_parking1", |b| {
        b.iter(|| {
            nilpotent_step(&r14, black_box(&q0), &q1, Coords::Privileged, 1.0).map(|s| s.error)
        })
    });
    g.bench_function("exact_parking1", |b| {
        b.iter(|| plan(&r14, black_box(&q0), &q1, &PlanOptions::default()).map(|p| p.error))
    });
    let r02 = TrailerRobot::new(0.0, 2.0).expect("valid robot");
    g.bench_function("repark_figure_eight_reparking1", |b| {
        b.iter(|| {
            hitch_planner::repark::repark(&r02, black_box(FRAC_PI_4), FRAC_PI_2, Coords::Paper, 1.0)
                .map(|r| r.error)
        })
    });
    let queries: Vec<_> = (0..64).map(|i| random_query(7, i)).collect();
    let mut k = 0;
    g.bench_function("exact_random_queries_seed7", |b| {
        b.iter(|| {
            let (r, a, q) = &queries[k % queries.len()];
            k += 1;
            plan(r, black_box(a), q, &PlanOptions::default()).map(|p| p.error)
        })
    });
    g.finish();

    // One criterion sample per query: sample i runs query i (of 64) `iters`
    // times (flat sampling), so criterion's median over the samples is the
    // median plan time per query, its mean the mean per query. The per-query
    // times are also collected here and printed (median, p90, max).
    let mut g = c.benchmark_group("planner_per_query");
    g.sample_size(queries.len());
    g.sampling_mode(SamplingMode::Flat);
    g.warm_up_time(Duration::from_millis(500));
    let per_query = std::cell::RefCell::new(vec![f64::NAN; queries.len()]);
    let mut call = 0usize;
    g.bench_function("exact_random_query_seed7", |b| {
        b.iter_custom(|iters| {
            let i = call % queries.len();
            call += 1;
            let (r, a, q) = &queries[i];
            let t = Instant::now();
            for _ in 0..iters {
                let _ =
                    black_box(plan(r, black_box(a), q, &PlanOptions::default()).map(|p| p.error));
            }
            let d = t.elapsed();
            per_query.borrow_mut()[i] = d.as_secs_f64() / iters.max(1) as f64;
            d
        })
    });
    g.finish();
    let mut v: Vec<f64> = per_query
        .into_inner()
        .into_iter()
        .filter(|x| x.is_finite())
        .collect();
    v.sort_by(f64::total_cmp);
    if !v.is_empty() {
        println!(
            "exact plan time per query over {} seeded random queries (seed 7): median {:.2} ms, p90 {:.2} ms, max {:.2} ms",
            v.len(),
            v[v.len() / 2] * 1e3,
            v[v.len() * 9 / 10] * 1e3,
            v[v.len() - 1] * 1e3
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
