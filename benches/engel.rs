//! Speed of the Engel inverse solver (`hitch_engel::solve_with`, single
//! thread) over seeded random targets.
//!
//! Run: `cargo bench --bench engel -- --warm-up-time 1 --measurement-time 5`.
//! Targets: x, y, z, v uniform in [−2, 2], seed 7 (the start table is built
//! before measuring). The per-solve distribution (median, p99) and the
//! success rate are printed by
//! `cargo run --release -p hitch-engel --example percentiles`.

use criterion::{Criterion, criterion_group, criterion_main};
use hitch::engel::{SolveOptions, solve_with};
use std::hint::black_box;

const N: usize = 1024;

fn targets(seed: u64) -> Vec<[f64; 4]> {
    let mut s = seed;
    let mut unit = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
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
    // Build the lazily initialized tables outside the measurement.
    let _ = solve_with(t[0], &opts);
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
}

criterion_group!(benches, bench);
criterion_main!(benches);
