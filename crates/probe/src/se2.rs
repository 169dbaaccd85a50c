//! Probes of `hitch-se2`: the success-rate and time sweeps of both solvers
//! and the generator of the elastica brute-force reference data
//! (`hitch-probe se2 NAME`).

use crate::Probe;
use anyhow::Result;
use hitch_core::Rng;
use hitch_se2::Pose;
use std::fmt::Write as _;
use std::time::Instant;

// The independent brute force of the se2 tests, and its helpers.
#[path = "../../se2/tests/brute_elastica.rs"]
mod brute_elastica;
#[path = "../../se2/tests/common.rs"]
#[allow(dead_code)]
mod common;

pub(crate) fn probes() -> Vec<Probe> {
    vec![
        Probe {
            area: "se2",
            name: "sweep",
            about: "success rate and per-query time on seeded targets: [se2|elastica] [N] [R] [R0]",
            run: sweep,
        },
        Probe {
            area: "se2",
            name: "elastica_brute",
            about: "write crates/se2/tests/data/elastica_brute.csv by the independent brute force [STARTS]",
            run: elastica_brute,
        },
    ]
}

/// Success rate and per-query time of the solvers on seeded random targets:
/// `cargo run --release -p hitch-probe -- se2 sweep [se2|elastica] [N] [R] [R0]`
/// (SE(2) targets uniform in [−R, R]² × [−π, π), R = 3 by default; elastica
/// targets uniform in the disc of radius R (0.95 by default) with L = 1 and
/// θ ∈ [−π, π), or with R0 > 0 uniform in the area of the annulus
/// R0 ≤ |q| ≤ R).
fn sweep(args: &[String]) -> Result<()> {
    let which = args
        .first()
        .map(String::as_str)
        .unwrap_or("se2")
        .to_string();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let r: f64 = args
        .get(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(if which == "se2" { 3.0 } else { 0.95 });
    let r0: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let pi = std::f64::consts::PI;
    let mut rng = Rng::new(1);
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
    Ok(())
}

/// Writes `crates/se2/tests/data/elastica_brute.csv`: the energies of the
/// independent brute force (`crates/se2/tests/brute_elastica.rs`:
/// multi-start LM in elliptic coordinates, no Maxwell bound, no conjugate
/// test, no seed table) for 40 seeded elastica targets over the whole
/// reachable disc, L = 1.
///
/// `cargo run --release -p hitch-probe -- se2 elastica_brute [STARTS]`
/// (8000 starts per target by default, and 4× more when fewer than 8 runs
/// converge). Columns: x, y, θ, brute-force energy, converged runs.
fn elastica_brute(args: &[String]) -> Result<()> {
    let starts: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(8000);
    let mut rng = common::Rng(4242);
    // 10 in the disc |q| ≤ 0.6, 10 in 0.6–0.9, 12 in 0.9–0.97, 8 in 0.97–0.99.
    let mut qs = brute_elastica::targets(&mut rng, 10, 0.0, 0.6);
    qs.extend(brute_elastica::targets(&mut rng, 10, 0.6, 0.9));
    qs.extend(brute_elastica::targets(&mut rng, 12, 0.9, 0.97));
    qs.extend(brute_elastica::targets(&mut rng, 8, 0.97, 0.99));
    let mut out = String::from("# x, y, theta, brute-force energy, converged runs (L = 1)\n");
    for (i, q) in qs.iter().enumerate() {
        let t0 = std::time::Instant::now();
        // Thin basins near |q| → 1: one more round of 4× the starts if fewer
        // than 8 runs converged; the least energy is kept.
        let mut best: Option<(f64, usize)> = None;
        let mut n = starts;
        for _ in 0..2 {
            if let Some((e, h)) = brute_elastica::brute_force(*q, &mut rng, n) {
                best = Some(best.map_or((e, h), |(b, hb)| (b.min(e), hb + h)));
            }
            if best.is_some_and(|b| b.1 >= 8) {
                break;
            }
            n *= 4;
        }
        let Some((en, hits)) = best else {
            eprintln!("{i}: {q:?}: nothing found");
            continue;
        };
        eprintln!(
            "{i:2} |q| {:.4} J {en:.12} hits {hits} ({:.1} s)",
            q.x.hypot(q.y),
            t0.elapsed().as_secs_f64()
        );
        // Invariant: writing to a String cannot fail.
        writeln!(
            out,
            "{:.17e},{:.17e},{:.17e},{en:.15e},{hits}",
            q.x, q.y, q.theta
        )
        .expect("write to String");
    }
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../se2/tests/data/elastica_brute.csv"
    );
    if let Err(e) = std::fs::write(path, out) {
        anyhow::bail!("cannot write {path}: {e}");
    }
    eprintln!("wrote {path}");
    Ok(())
}
