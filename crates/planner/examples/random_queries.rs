//! Seeded random queries (the distribution): success rate of exact
//! steering and plan times. `cargo run --release -p hitch-planner --example
//! random_queries -- [N] [SEED] [exact|optimal]` (`optimal`: also the mean
//! ratio of the extremal's cost to the exact plan's).
use hitch_planner::prec::TARGET_ERROR;
use hitch_planner::random::random_query;
use hitch_planner::{Method, PlanOptions, plan};
use std::time::Instant;

/// CPU time of the whole process (all threads) in seconds, from
/// `/proc/self/task/*/schedstat` (Linux; nanosecond resolution). `None`
/// elsewhere. Used to report plan times independent of the machine's load.
fn cpu_seconds() -> Option<f64> {
    let mut ns = 0u64;
    for e in std::fs::read_dir("/proc/self/task").ok()? {
        let p = e.ok()?.path().join("schedstat");
        let s = std::fs::read_to_string(p).ok()?;
        ns += s.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(1000);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(7);
    let method = match args.next().as_deref() {
        Some("optimal") => Method::Optimal,
        _ => Method::Exact,
    };
    let opts = PlanOptions {
        method,
        ..PlanOptions::default()
    };
    let mut ratios = vec![];
    let _ = hitch_engel::solve([0.1, 0.2, 0.3, 0.4]); // build the solver's table
    let mut times = vec![];
    let mut cpu = vec![];
    let mut fails = vec![];
    let t_all = Instant::now();
    for i in 0..n {
        let (robot, q0, q1) = random_query(seed, i as u64);
        let c0 = cpu_seconds();
        let t = Instant::now();
        let r = plan(&robot, &q0, &q1, &opts);
        let dt = t.elapsed().as_secs_f64();
        times.push(dt);
        if let (Some(a), Some(b)) = (c0, cpu_seconds()) {
            cpu.push(b - a);
        }
        match r {
            Ok(p) if p.error <= TARGET_ERROR => {
                if let Some(c) = p.extremal.as_ref().and_then(|e| e.start_cost) {
                    ratios.push(p.cost / c);
                }
            }
            Ok(p) => fails.push((i, format!("error {:e}", p.error))),
            Err(e) => fails.push((i, e.to_string())),
        }
    }
    let total = t_all.elapsed().as_secs_f64();
    times.sort_by(f64::total_cmp);
    let med = times[times.len() / 2];
    let p90 = times[times.len() * 9 / 10];
    let max = times[times.len() - 1];
    println!(
        "{n} queries (seed {seed}, {}): reached {} ({:.1} %), median {:.2} ms, p90 {:.2} ms, max {:.1} ms, total {total:.1} s",
        method.name(),
        n - fails.len(),
        100.0 * (n - fails.len()) as f64 / n as f64,
        med * 1e3,
        p90 * 1e3,
        max * 1e3
    );
    if cpu.len() == n {
        cpu.sort_by(f64::total_cmp);
        println!(
            "CPU time per query (all threads): median {:.2} ms, p90 {:.2} ms, max {:.1} ms",
            cpu[n / 2] * 1e3,
            cpu[n * 9 / 10] * 1e3,
            cpu[n - 1] * 1e3
        );
    }
    if !ratios.is_empty() {
        ratios.sort_by(f64::total_cmp);
        println!(
            "optimal / exact cost over {} extremals: mean {:.4}, min {:.4}, max {:.4}",
            ratios.len(),
            ratios.iter().sum::<f64>() / ratios.len() as f64,
            ratios[0],
            ratios[ratios.len() - 1]
        );
    }
    for (i, f) in &fails {
        let (robot, q0, q1) = random_query(seed, *i as u64);
        println!(
            "  failure #{i}: l_r = {:.3}, l_t = {:.3}, goal {q1} from {q0}: {f}",
            robot.l_r(),
            robot.l_t()
        );
    }
}
