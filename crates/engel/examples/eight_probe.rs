//! Probe: targets next to the figure-eight points δ_ρ(0, 0, 0, ±1) in every
//! direction (all 15 masks of perturbed components, Euclidean and
//! homogeneous perturbations) at the scales ε = 1e-1 … 1e-8; prints the
//! failures, the worst figures and the wall time per solve.
//! `cargo run --release -p hitch-engel --example eight_probe -- [n] [seed] [slow_us] [eps_factor]`.
#[path = "../tests/common.rs"]
mod common;

use common::*;
use hitch_engel::group::{homogeneous_norm, inverse, product};

fn main() {
    let mut args = std::env::args().skip(1);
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
        let eps = 10f64.powi(-(ie as i32) - 1) * rng.range(0.5, 1.0) * eps_factor;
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
}
