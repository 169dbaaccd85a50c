//! Speed of `hitch plan` on the shipped scenarios, default options, seed 0:
//! the car scenarios (hitch-motion's Laumond planner with Reeds–Shepp
//! steering) and the trailer scenarios (`hitch_motion::trailer`, method
//! `auto`: Laumond's scheme with exact steering, a robot guide on the
//! loading bay from `[6, 5, 0, 0]`, an axle guide on the corridor; the one-off
//! warm-up of the Engel solver's tables runs before the measurement), and
//! the trailer scenarios with `--method rrt-connect` (RRT-Connect over
//! closed-form primitives joined by exact steering, then shortcuts; seed 0).
//!
//! Run: `cargo bench --bench plan -- --warm-up-time 1 --measurement-time 5`.
//! Targets: every car scenario under 100 ms median, every
//! trailer scenario under 1 s.
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use hitch::motion::car::plan_scenario as plan;
use hitch::motion::trailer::plan_scenario;
use hitch::motion::{Options, TrailerMethod};
use hitch::world::Scenario;
use std::hint::black_box;

fn load(name: &str) -> Scenario {
    let path = format!("{}/scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    match Scenario::from_file(&path) {
        Ok(s) => s,
        Err(e) => panic!("{path}: {e}"),
    }
}

fn scenarios(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan");
    g.sample_size(20);
    let opt = Options::default();
    for name in ["parallel_parking", "cluttered", "warehouse"] {
        let sc = load(name);
        g.bench_function(name, |b| {
            b.iter(|| plan(black_box(&sc), &opt).map(|p| p.length))
        });
    }
    g.finish();
    let mut g = c.benchmark_group("plan_trailer");
    g.sample_size(10);
    hitch::planner::warm_up();
    for name in ["trailer_loading_bay", "trailer_corridor"] {
        let sc = load(name);
        g.bench_function(name, |b| {
            b.iter(|| plan_scenario(black_box(&sc), &opt).map(|p| p.cost))
        });
    }
    // The sampling-based method alone (`--method rrt-connect`), seed 0.
    let rrt = Options {
        trailer_method: TrailerMethod::RrtConnect,
        ..Options::default()
    };
    for name in ["trailer_loading_bay", "trailer_corridor"] {
        let sc = load(name);
        g.bench_function(format!("{name}_rrt_connect"), |b| {
            b.iter(|| plan_scenario(black_box(&sc), &rrt).map(|p| p.cost))
        });
    }
    g.finish();
}

criterion_group!(benches, scenarios);
criterion_main!(benches);
