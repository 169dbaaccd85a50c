//! Queries per second of `dubins::shortest` and `reeds_shepp::shortest` on
//! the seeded queries of `benches/car.rs` (SplitMix64, seed 7, start and goal
//! uniform in `[−10, 10]² × [−π, π)`, `R = 1`), timed like
//! `tools/ompl_bench.cpp` so that `tools/ompl_compare.sh` can put OMPL's
//! rates beside these; then 9 interleaved rounds of hitch against the
//! `dubins_paths` crate and the median ratio, which is robust to the load of
//! a shared machine (the criterion bench measures one after the other).
//!
//! `cargo run --release -p hitch-car --example rate`

use hitch_car::{Pose, dubins, reeds_shepp};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let mut s: u64 = 7;
    let mut unit = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let pi = std::f64::consts::PI;
    let mut pose = move || {
        Pose::new(
            20.0 * unit() - 10.0,
            20.0 * unit() - 10.0,
            2.0 * pi * unit() - pi,
        )
    };
    let q: Vec<(Pose, Pose)> = (0..4096).map(|_| (pose(), pose())).collect();
    let mut sink = 0.0;
    let t = Instant::now();
    for _ in 0..100 {
        for &(a, b) in &q {
            sink += dubins::shortest(black_box(a), black_box(b), 1.0).map_or(0.0, |p| p.length());
        }
    }
    let rd = 100.0 * q.len() as f64 / t.elapsed().as_secs_f64();
    let t = Instant::now();
    for _ in 0..30 {
        for &(a, b) in &q {
            sink +=
                reeds_shepp::shortest(black_box(a), black_box(b), 1.0).map_or(0.0, |p| p.length());
        }
    }
    let rr = 30.0 * q.len() as f64 / t.elapsed().as_secs_f64();
    println!(
        "hitch dubins {:.3} M/s  reeds_shepp {:.3} M/s  (checksum {sink:.3})",
        rd / 1e6,
        rr / 1e6
    );
    if std::env::args().any(|a| a == "--quick") {
        return;
    }
    let mut ratios = Vec::new();
    for _ in 0..9 {
        let t = Instant::now();
        for _ in 0..30 {
            for &(a, b) in &q {
                sink +=
                    dubins::shortest(black_box(a), black_box(b), 1.0).map_or(0.0, |p| p.length());
            }
        }
        let th = t.elapsed().as_secs_f64();
        let t = Instant::now();
        for _ in 0..30 {
            for &(a, b) in &q {
                let q0 = dubins_paths::f64::PosRot::from_floats(a.x, a.y, a.theta);
                let q1 = dubins_paths::f64::PosRot::from_floats(b.x, b.y, b.theta);
                sink +=
                    dubins_paths::f64::DubinsPath::shortest_from(black_box(q0), black_box(q1), 1.0)
                        .map_or(0.0, |p| p.length());
            }
        }
        ratios.push(t.elapsed().as_secs_f64() / th);
    }
    ratios.sort_by(f64::total_cmp);
    println!(
        "dubins_paths time / hitch time, 9 interleaved rounds: median {:.2} (min {:.2}, max {:.2})  ({sink:.0})",
        ratios[4], ratios[0], ratios[8]
    );
}
