//! Probes of `hitch-engel`: success rates and timings of the inverse
//! solver on seeded target families. `crates/engel/RESULTS.md` quotes
//! them; each runs as `cargo run --release -p hitch-probe -- engel NAME
//! [ARGS…]`.

// The shared helpers of the engel integration tests (seeded targets next
// to the figure-eight points, the independent RK4 integration of the
// controls), used as they are.
#[path = "../../engel/tests/common.rs"]
#[allow(unreachable_pub, missing_docs)]
mod common;

use crate::Probe;
use anyhow::{Result, bail};
use common::{
    eight_length, integrate_controls_richardson, near_eight_target, round_trip_case, scaled_dist,
};
use hitch_core::Rng;
use hitch_engel::group::{homogeneous_norm, inverse, product};
use hitch_engel::{STAGES, SolveOptions, cut_time, exp_map, solve, solve_with};
use std::time::Instant;

pub(crate) fn probes() -> Vec<Probe> {
    vec![
        Probe {
            area: "engel",
            name: "near-line",
            about: "[n [lo hi]]: targets next to the abnormal lines, not made by Exp (eps = 10^U(lo, hi)); prints the failures",
            run: near_line,
        },
        Probe {
            area: "engel",
            name: "eight",
            about: "[n] [seed] [slow_us] [eps_factor]: targets next to the figure-eight points in every direction; failures, worst figures, wall time per solve",
            run: eight,
        },
        Probe {
            area: "engel",
            name: "percentiles",
            about: "[n]: wall time per solve and success rate over seeded random targets in [-2, 2]^4 (seed 7, single thread)",
            run: percentiles,
        },
        Probe {
            area: "engel",
            name: "round-trips",
            about: "[case]: the round-trip cases of the engel tests (seed from $SEED, default 2024), failures with their elliptic coordinates",
            run: round_trips,
        },
        Probe {
            area: "engel",
            name: "stages",
            about: "[n]: which solver stage answers, over three seeded target families (random, next to the abnormal lines, next to the figure-eight points)",
            run: stages,
        },
        Probe {
            area: "engel",
            name: "one",
            about: "x y z v: solve one target three times, print the certificate and the time",
            run: one,
        },
    ]
}

/// `near-line [n [lo hi]]`: n targets (0, 1, 0, 1/6) + (εa, ε²b, εc, ε²d),
/// a, b, c, d ∈ [−1, 1], log₁₀ ε uniform in [lo, hi] (default [−3, −1]).
fn near_line(args: &[String]) -> Result<()> {
    let n: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(200);
    let arg =
        |i: usize, d: f64| -> f64 { args.get(i - 1).and_then(|s| s.parse().ok()).unwrap_or(d) };
    let (lo, hi) = (arg(2, -3.0), arg(3, -1.0));
    let mut rng = Rng(99);
    let mut unit = move || rng.unit();
    let mut fails = 0;
    let t0 = std::time::Instant::now();
    for i in 0..n {
        let t = 1.0;
        let e = 10f64.powf(lo + (hi - lo) * unit());
        let (a, b, c, d) = (
            2.0 * unit() - 1.0,
            2.0 * unit() - 1.0,
            2.0 * unit() - 1.0,
            2.0 * unit() - 1.0,
        );
        let q = [e * a, t + e * e * b, e * c, t * t * t / 6.0 + e * e * d];
        if let Err(err) = hitch_engel::solve(q) {
            fails += 1;
            println!("#{i} e={e:.2e} dy/e²={b:.3} dv/e²={d:.3} x/e={a:.3} z/e={c:.3}: {err}");
        }
    }
    println!(
        "fails {fails} of {n} (log10 eps in [{lo}, {hi}]; {:.1} s)",
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `eight [n] [seed] [slow_us] [eps_factor]`: targets next to the
/// figure-eight points δ_ρ(0, 0, 0, ±1) (all 15 masks of perturbed
/// components, Euclidean and homogeneous perturbations) at the scales
/// ε = 1e-1 … 1e-8.
fn eight(args: &[String]) -> Result<()> {
    let mut args = args.iter();
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(2000);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(8);
    // Solves slower than this (µs) are listed.
    let slow_us: f64 = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::INFINITY);
    // All scales ε multiplied by this.
    let eps_factor: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let mut rng = Rng(seed);
    let (mut fails, mut worst_res, mut worst_ode, mut worst_c) = (0, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut by_eps = [0usize; 8];
    let t0 = std::time::Instant::now();
    // Single thread, so that the wall time of a solve is its own.
    let opts = hitch_engel::SolveOptions {
        parallel: false,
        ..Default::default()
    };
    let mut times = Vec::with_capacity(n);
    // Untimed: the first solve builds the start tables.
    let _ = hitch_engel::solve([0.3, 0.2, 0.1, 0.5]);
    for i in 0..n {
        let ie = i % 8;
        let eps = 10f64.powi(-(ie as i32) - 1) * rng.uniform(0.5, 1.0) * eps_factor;
        let mask = (i / 8 % 15 + 1) as u8;
        let weighted = (i / 120) % 2 == 1;
        let (q, q8) = near_eight_target(&mut rng, eps, mask, weighted);
        let ts = std::time::Instant::now();
        let r = hitch_engel::solve_with(q, &opts);
        let us = ts.elapsed().as_secs_f64() * 1e6;
        times.push(us);
        if us > slow_us {
            println!(
                "#{i} eps={eps:.1e} mask={mask:04b} weighted={weighted}: slow, {us:.0} us, q = {q:?}"
            );
        }
        let g = match r {
            Ok(g) => g,
            Err(e) => {
                fails += 1;
                by_eps[ie] += 1;
                println!("#{i} eps={eps:.1e} mask={mask:04b} weighted={weighted}: {e}");
                continue;
            }
        };
        let l = g.length();
        worst_res = worst_res.max(g.certificate().residual);
        let end = integrate_controls_richardson(&|s| g.controls_at(s), l, 1500);
        let ode = scaled_dist(end, q, l);
        worst_ode = worst_ode.max(ode);
        let d = homogeneous_norm(product(inverse(q8), q));
        let c = (l - eight_length(q8[3])).abs() / d;
        if c.is_finite() {
            worst_c = worst_c.max(c);
        }
        if ode > 1e-9 || g.certificate().residual > 1e-10 {
            println!(
                "#{i} eps={eps:.1e} mask={mask:04b}: residual {:.1e}, controls miss {ode:.1e}",
                g.certificate().residual
            );
        }
    }
    times.sort_by(f64::total_cmp);
    let pct = |f: f64| times[((times.len() - 1) as f64 * f) as usize];
    println!(
        "wall time per solve (single thread): median {:.1} us, p90 {:.1} us, p99 {:.1} us, max {:.1} us",
        pct(0.5),
        pct(0.9),
        pct(0.99),
        pct(1.0)
    );
    println!(
        "{} / {n} solved ({fails} failures; by eps 1e-1..1e-8: {by_eps:?}); worst residual {worst_res:.1e}, worst RK4 miss of the controls {worst_ode:.1e} (scaled), max |l - l8| / d(q, q8) = {worst_c:.3}; {:.1} s",
        n - fails,
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `percentiles [n]`: per-solve wall time and success rate over seeded
/// random targets (the same targets as `benches/engel.rs`: x, y, z, v
/// uniform in [−2, 2], seed 7), single thread. (The thread CPU time the
/// old example printed needs `clock_gettime`, an unsafe call this crate's
/// lints forbid.)
fn percentiles(args: &[String]) -> Result<()> {
    let n: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(4096);
    let mut rng = Rng(7);
    let mut unit = move || rng.unit();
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
    // One untimed pass: the elliptic-chart table is built on the first hard
    // target; the timed pass below then measures solves only.
    let t1 = Instant::now();
    for q in &targets {
        let _ = solve_with(*q, &opts);
    }
    println!(
        "untimed warm-up pass over the targets: {:.1} ms",
        t1.elapsed().as_secs_f64() * 1e3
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
        "wall time (µs): min {:.1}  p10 {:.1}  median {:.1}  p90 {:.1}  p99 {:.1}  max {:.1}",
        times[0],
        pct(10.0),
        pct(50.0),
        pct(90.0),
        pct(99.0),
        times[n - 1]
    );
    Ok(())
}

/// `round-trips [case]`: the draws of the round-trip test (seed `$SEED`,
/// default 2024); lists the cases whose length misses by more than 1e-9.
fn round_trips(args: &[String]) -> Result<()> {
    let only: Option<usize> = args.first().and_then(|s| s.parse().ok());
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2024);
    let mut rng = Rng(seed);
    let mut idx = 0;
    let _ = solve([1.0, 0.5, 0.3, 0.2]);
    let mut nf = 0;
    let mut tmax = 0.0f64;
    for region in 0..5 {
        for _ in 0..440 {
            let (l, t, desc) = round_trip_case(&mut rng, region);
            idx += 1;
            if only.is_some_and(|o| o != idx) {
                continue;
            }
            let tc = cut_time(l);
            let q = exp_map(l, t).unwrap();
            let n =
                (q[0].powi(4) + q[1].powi(4) + q[2] * q[2] + q[3].abs().powf(4.0 / 3.0)).powf(0.25);
            let qh = [q[0] / n, q[1] / n, q[2] / (n * n), q[3] / (n * n * n)];
            let eps = qh[0].abs().max(qh[2].abs() / qh[1].abs().max(1e-300));
            let t0 = Instant::now();
            let r = solve(q);
            let us = t0.elapsed().as_secs_f64() * 1e6;
            tmax = tmax.max(us);
            let ok = matches!(&r, Ok(g) if (g.length() - t).abs() / t < 1e-9);
            if !ok || only.is_some() {
                nf += 1;
                let what = match &r {
                    Ok(g) => format!(
                        "WRONG len {} vs {t} rel {:.2e} cert {:?}",
                        g.length(),
                        (g.length() - t) / t,
                        g.certificate()
                    ),
                    Err(e) => format!("ERR {e}"),
                };
                println!(
                    "#{idx} r{region} {desc} sigma*t={:.3} t/tc={:.6} eps={eps:.2e} qh={qh:?} {us:.0}us\n   lambda={l:?} t={t}\n   {what}",
                    l.alpha.abs().sqrt() * t,
                    t / tc
                );
            }
        }
    }
    println!("fails {nf}, max time {tmax:.0} us");
    Ok(())
}

/// `one x y z v`: solve one target (after a warm-up solve) three times.
fn one(args: &[String]) -> Result<()> {
    let a: Vec<f64> = args.iter().filter_map(|s| s.parse().ok()).collect();
    if a.len() != 4 {
        bail!("usage: one x y z v");
    }
    let q = [a[0], a[1], a[2], a[3]];
    let _ = hitch_engel::solve([1.0, 0.5, 0.3, 0.2]);
    for _ in 0..3 {
        let t = Instant::now();
        let r = hitch_engel::solve(q);
        let us = t.elapsed().as_secs_f64() * 1e6;
        match r {
            Ok(g) => println!("{us:.0} µs: length {} {:?}", g.length(), g.certificate()),
            Err(e) => println!("{us:.0} µs: {e}"),
        }
    }
    Ok(())
}

/// A named family of targets: the i-th target.
type Family = (&'static str, Box<dyn FnMut(usize) -> [f64; 4]>);

/// `stages [n]`: for n targets of each family — random in [−2, 2]⁴ (seed
/// 7, as `percentiles`), next to the abnormal lines (seed 99, ε ∈
/// [1e-3, 1e-1], as `near-line`), next to the figure-eight points (seed 8,
/// as `eight`) — how many answers each stage of `STAGES` produced.
fn stages(args: &[String]) -> Result<()> {
    let n: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(1000);
    let opts = SolveOptions {
        parallel: false,
        ..SolveOptions::default()
    };
    let mut random = Rng(7);
    let mut line = Rng(99);
    let mut eight = Rng(8);
    let families: [Family; 3] = [
        (
            "random",
            Box::new(move |_| std::array::from_fn(|_| 4.0 * random.unit() - 2.0)),
        ),
        (
            "near-line",
            Box::new(move |_| {
                let e = 10f64.powf(-3.0 + 2.0 * line.unit());
                let mut u = || 2.0 * line.unit() - 1.0;
                let (a, b, c, d) = (u(), u(), u(), u());
                [e * a, 1.0 + e * e * b, e * c, 1.0 / 6.0 + e * e * d]
            }),
        ),
        (
            "near-eight",
            Box::new(move |i| {
                let ie = i % 8;
                let eps = 10f64.powi(-(ie as i32) - 1) * eight.uniform(0.5, 1.0);
                let mask = (i / 8 % 15 + 1) as u8;
                near_eight_target(&mut eight, eps, mask, (i / 120) % 2 == 1).0
            }),
        ),
    ];
    println!("stage counts over {n} targets per family (single thread)");
    print!("{:24}", "stage");
    for (name, _) in &families {
        print!(" {name:>11}");
    }
    println!();
    let mut counts = vec![[0usize; 3]; STAGES.len()];
    let mut failed = [0usize; 3];
    for (f, (_, target)) in families.into_iter().enumerate() {
        let mut target = target;
        for i in 0..n {
            match solve_with(target(i), &opts) {
                Ok(g) => counts[g.certificate().stage as usize][f] += 1,
                Err(_) => failed[f] += 1,
            }
        }
    }
    for (s, c) in STAGES.iter().zip(&counts) {
        println!("{:24} {:>11} {:>11} {:>11}", s.name, c[0], c[1], c[2]);
    }
    println!(
        "{:24} {:>11} {:>11} {:>11}",
        "(failed)", failed[0], failed[1], failed[2]
    );
    Ok(())
}
