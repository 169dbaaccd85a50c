//! Time `solve_all` on targets next to the segments `(L cos a, L sin a, 0,
//! L³ sin a / 6)` (the end points of straight lines), perturbed in z and v.
//!
//! `cargo run --release -p hitch-engel --example near_segment [n] [seed] [line]`
//!
//! With `line`: the targets next to the abnormal lines of `hitch-probe
//! engel near-line` instead, (0, 1, 0, 1/6) + (εa, ε²b, εc, ε²d), a, b, c,
//! d ∈ [−1, 1], ε = 10^U(−3, −1); with `random`: x, y, z, v uniform in
//! [−2, 2] (as `hitch-probe engel percentiles`).

use std::time::Instant;

use hitch_core::Rng;

fn main() -> Result<(), hitch_engel::EngelError> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(200);
    let seed: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1);
    let line = args.get(2).is_some_and(|s| s == "line");
    let random = args.get(2).is_some_and(|s| s == "random");
    let _ = hitch_engel::solve_all([1.0, 0.5, 0.3, 0.2])?;
    let mut rng = Rng(seed);
    let mut times = Vec::new();
    let mut stages = std::collections::BTreeMap::new();
    let mut slow = Vec::new();
    for _ in 0..n {
        let a = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
        let l = 10f64.powf(rng.uniform(-4.0, 0.0));
        let ez = 10f64.powf(rng.uniform(-4.0, -0.5)) * if rng.unit() < 0.5 { -1.0 } else { 1.0 };
        let ev = 10f64.powf(rng.uniform(-4.0, -0.5)) * if rng.unit() < 0.5 { -1.0 } else { 1.0 };
        let q = if random {
            [0; 4].map(|_| rng.uniform(-2.0, 2.0))
        } else if line {
            let e = 10f64.powf(rng.uniform(-3.0, -1.0));
            let mut d = [0.0; 4];
            for x in &mut d {
                *x = rng.uniform(-1.0, 1.0);
            }
            [
                e * d[0],
                1.0 + e * e * d[1],
                e * d[2],
                1.0 / 6.0 + e * e * d[3],
            ]
        } else {
            [
                l * a.cos(),
                l * a.sin(),
                ez * l * l,
                l * l * l * (a.sin() / 6.0 + ev),
            ]
        };
        let t = Instant::now();
        let g = hitch_engel::solve_all(q)?;
        let dt = t.elapsed().as_secs_f64();
        let c = g[0].certificate();
        *stages.entry(format!("{}", c.stage)).or_insert(0usize) += 1;
        if dt > 0.02 {
            slow.push((dt, q, format!("{}", c.stage), c.starts));
        }
        times.push(dt);
    }
    times.sort_by(f64::total_cmp);
    let p = |f: f64| times[((times.len() - 1) as f64 * f) as usize] * 1e3;
    println!(
        "{n} targets (seed {seed}): median {:.3} ms, p90 {:.3} ms, p99 {:.3} ms, max {:.3} ms",
        p(0.5),
        p(0.9),
        p(0.99),
        p(1.0)
    );
    println!("stages {stages:?}");
    slow.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (dt, q, st, starts) in slow.iter().take(10) {
        println!("{:.1} ms {q:?} stage {st} starts {starts}", dt * 1e3);
    }
    Ok(())
}
