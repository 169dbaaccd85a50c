//! Per-solve timing distribution and success rate over seeded random targets
//! (the same targets as `benches/engel.rs`: x, y, z, v uniform in [−2, 2],
//! seed 7), single thread. Run:
//! `cargo run --release -p hitch-engel --example percentiles`.

use hitch_engel::{SolveOptions, solve_with};
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(4096);
    let mut s = 7u64;
    let mut unit = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let targets: Vec<[f64; 4]> = (0..n)
        .map(|_| {
            [
                4.0 * unit() - 2.0,
                4.0 * unit() - 2.0,
                4.0 * unit() - 2.0,
                4.0 * unit() - 2.0,
            ]
        })
        .collect();
    let opts = SolveOptions {
        parallel: false,
        ..SolveOptions::default()
    };
    let t0 = Instant::now();
    let _ = solve_with([1.0, 0.5, 0.3, 0.2], &opts);
    println!(
        "table build + first solve: {:.1} ms",
        t0.elapsed().as_secs_f64() * 1e3
    );
    let mut times = Vec::with_capacity(n);
    let mut ok = 0usize;
    let mut worst_res: f64 = 0.0;
    let verbose = std::env::var("ENGEL_VERBOSE").is_ok();
    for q in &targets {
        let t = Instant::now();
        let r = solve_with(*q, &opts);
        let us = t.elapsed().as_secs_f64() * 1e6;
        times.push(us);
        if verbose && us > 500.0 {
            match &r {
                Ok(g) => println!(
                    "slow {us:.0} µs {q:?}: starts {} iterations {} class {:?} t/tc {:.4}",
                    g.certificate().starts,
                    g.certificate().iterations,
                    g.certificate().class,
                    g.certificate().t_over_tcut
                ),
                Err(e) => println!("slow {us:.0} µs {q:?}: {e}"),
            }
        }
        if let Ok(g) = r {
            ok += 1;
            worst_res = worst_res.max(g.certificate().residual);
        }
    }
    times.sort_by(f64::total_cmp);
    let pct = |p: f64| times[((p / 100.0) * (n - 1) as f64).round() as usize];
    println!(
        "targets: {n}, solved: {ok} ({:.2} %), worst certificate residual {worst_res:.2e}",
        100.0 * ok as f64 / n as f64
    );
    println!(
        "solve time (µs): min {:.1}  p10 {:.1}  median {:.1}  p90 {:.1}  p99 {:.1}  max {:.1}",
        times[0],
        pct(10.0),
        pct(50.0),
        pct(90.0),
        pct(99.0),
        times[n - 1]
    );
}
