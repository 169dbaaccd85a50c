//! Success rate and per-query time of the solvers on seeded random targets.
//!
//! Run: `cargo run -p hitch-se2 --release --example sweep -- [se2|elastica] [N] [R] [R0]`
//! (SE(2) targets uniform in [−R, R]² × [−π, π), R = 3 by default; elastica
//! targets uniform in the disc of radius R (0.95 by default) with L = 1 and
//! θ ∈ [−π, π), or with R0 > 0 uniform in the area of the annulus
//! R0 ≤ |q| ≤ R).

use hitch_se2::Pose;
use std::time::Instant;

struct Rng(u64);
impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(String::as_str).unwrap_or("se2").to_string();
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let r: f64 = args
        .get(3)
        .and_then(|s| s.parse().ok())
        .unwrap_or(if which == "se2" { 3.0 } else { 0.95 });
    let r0: f64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let pi = std::f64::consts::PI;
    let mut rng = Rng(1);
    hitch_se2::se2::warm_up();
    hitch_se2::elastica::warm_up();
    let mut times = Vec::with_capacity(n);
    let mut fails = 0;
    let mut worst_end = 0.0f64;
    let mut multi = 0;
    for _ in 0..n {
        let mut q = Pose::new(
            r * (2.0 * rng.unit() - 1.0),
            r * (2.0 * rng.unit() - 1.0),
            pi * (2.0 * rng.unit() - 1.0),
        );
        if which != "se2" {
            let rho = (r0 * r0 + (r * r - r0 * r0) * rng.unit()).sqrt();
            let a = 2.0 * pi * rng.unit();
            q = Pose::new(rho * a.cos(), rho * a.sin(), q.theta);
        }
        let t0 = Instant::now();
        let res = match which.as_str() {
            "se2" => hitch_se2::se2::solve(q, 1.0).map(|s| {
                let e = s
                    .minimizers()
                    .iter()
                    .map(|g| hitch_se2::max_distance(g.end(), q))
                    .fold(0.0, f64::max);
                (e, s.minimizers().len())
            }),
            _ => hitch_se2::elastica::solve(q, 1.0).map(|s| {
                let e = s
                    .optima()
                    .iter()
                    .map(|g| hitch_se2::max_distance(g.end(), q))
                    .fold(0.0, f64::max);
                (e, s.optima().len())
            }),
        };
        times.push(t0.elapsed().as_secs_f64() * 1e6);
        match res {
            Ok((e, m)) => {
                worst_end = worst_end.max(e);
                if m > 1 {
                    multi += 1;
                }
            }
            Err(e) => {
                fails += 1;
                if fails < 10 {
                    eprintln!("failed: {q:?}: {e}");
                }
            }
        }
    }
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / n as f64;
    println!(
        "{which}: {n} targets, {fails} failures, {multi} with several optima, max end error {worst_end:.2e}, time µs: mean {mean:.2}, median {:.2}, p90 {:.2}, p99 {:.2}, max {:.1}",
        times[n / 2],
        times[n * 9 / 10],
        times[n * 99 / 100],
        times[n - 1]
    );
}
