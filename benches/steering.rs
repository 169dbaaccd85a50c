//! The steering methods side by side, in one run: hitch's exact
//! sub-Riemannian steering, Laumond's piecewise-constant and sinusoidal
//! steering (`hitch_planner::steer`) on the same 16 seeded random queries
//! with `l_r = 0` (where every method has its best case: the chained form),
//! one query per iteration, cycling; and the time-optimal solver
//! (`hitch_planner::time_optimal`) on one query. After the criterion
//! groups, the bench times each method once more over the 16 queries in
//! this process and prints the peer ratios (piecewise / SR, sinusoidal /
//! SR), so that the ratio is measured on the same machine state.
//!
//! Run: `cargo bench --bench steering -- --warm-up-time 1 --measurement-time 3`
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use hitch_planner::steer::{SteerMethod, SteerOptions, steer};
use hitch_planner::time_optimal::{TimeOptimalOptions, time_optimal};
use hitch_planner::{PlanOptions, Query};
use hitch_trailer::{TrailerPose, TrailerRobot};
use std::hint::black_box;
use std::time::Instant;

#[path = "../crates/planner/tests/common/random_queries.rs"]
mod random_queries;
use random_queries::random_query;

fn queries() -> Vec<Query> {
    (0..16)
        .map(|i| {
            let (r, a, b) = random_query(7, i);
            Query::new(TrailerRobot::new(0.0, r.l_t()).expect("valid robot"), a, b)
        })
        .collect()
}

/// One steering call: `0` exact SR, `1` piecewise, `2` sinusoidal; the end
/// error (NaN on failure).
fn run(q: &Query, m: usize) -> f64 {
    match m {
        0 => q
            .plan(&PlanOptions::default())
            .map_or(f64::NAN, |p| p.error),
        1 => {
            steer(q, SteerMethod::Piecewise, &SteerOptions::default()).map_or(f64::NAN, |p| p.error)
        }
        _ => steer(q, SteerMethod::Sinusoidal, &SteerOptions::default())
            .map_or(f64::NAN, |p| p.error),
    }
}

const NAMES: [&str; 3] = ["exact_sr", "piecewise", "sinusoidal"];

fn bench(c: &mut Criterion) {
    hitch_planner::warm_up();
    let qs = queries();
    let mut g = c.benchmark_group("steering");
    g.sample_size(20);
    for (m, name) in NAMES.iter().enumerate() {
        let mut k = 0;
        g.bench_function(format!("{name}_random_lr0_seed7"), |b| {
            b.iter(|| {
                let q = &qs[k % qs.len()];
                k += 1;
                run(black_box(q), m)
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("time_optimal");
    g.sample_size(10);
    let (a, b) = (
        TrailerPose::new(0.0, 0.0, 0.0, 0.0),
        TrailerPose::new(0.5, 0.3, 0.4, -0.2),
    );
    g.bench_function("refined_0.5_0.3_0.4_-0.2", |bn| {
        bn.iter(|| time_optimal(black_box(&a), &b, &TimeOptimalOptions::default()).map(|r| r.time))
    });
    g.finish();
    // The peer ratios, measured here in one pass per method.
    let mut secs = [0.0f64; 3];
    for (m, s) in secs.iter_mut().enumerate() {
        let t = Instant::now();
        for q in &qs {
            black_box(run(q, m));
        }
        *s = t.elapsed().as_secs_f64() / qs.len() as f64;
    }
    println!(
        "steering per query over the 16 queries (same run): exact SR {:.2} ms, piecewise {:.2} ms ({:.2}× SR), sinusoidal {:.2} ms ({:.2}× SR)",
        secs[0] * 1e3,
        secs[1] * 1e3,
        secs[1] / secs[0],
        secs[2] * 1e3,
        secs[2] / secs[0]
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
