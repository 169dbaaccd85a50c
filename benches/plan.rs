//! Speed of `hitch plan` (hitch-world's Laumond planner with Reeds–Shepp
//! steering) on the shipped car scenarios, default options, seed 0.
//!
//! Run: `cargo bench --bench plan -- --warm-up-time 1 --measurement-time 5`.
//! Target (issue 8): every car scenario under 100 ms median.

use criterion::{Criterion, criterion_group, criterion_main};
use hitch::world::Scenario;
use hitch::world::plan::{Options, plan};
use std::hint::black_box;

fn scenarios(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan");
    g.sample_size(20);
    for name in ["parallel_parking", "cluttered", "warehouse"] {
        let path = format!("{}/scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let sc = match Scenario::from_file(&path) {
            Ok(s) => s,
            Err(e) => panic!("{path}: {e}"),
        };
        let opt = Options::default();
        g.bench_function(name, |b| {
            b.iter(|| plan(black_box(&sc), &opt).map(|p| p.length))
        });
    }
    g.finish();
}

criterion_group!(benches, scenarios);
criterion_main!(benches);
