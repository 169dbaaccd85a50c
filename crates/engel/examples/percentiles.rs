//! Per-solve timing distribution and success rate over seeded random targets
//! (the same targets as `benches/engel.rs`: x, y, z, v uniform in [−2, 2],
//! seed 7), single thread. Run:
//! `cargo run --release -p hitch-engel --example percentiles`.

use hitch_engel::{SolveOptions, solve_with};
use std::time::Instant;

/// CPU time of the calling thread in µs (CLOCK_THREAD_CPUTIME_ID): what a
/// solve costs, without the time the thread waits while preempted on a
/// loaded machine.
fn thread_cpu_us() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY-free: libc::clock_gettime only writes the timespec we own.
    #[allow(unsafe_code)]
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 * 1e6 + ts.tv_nsec as f64 * 1e-3
}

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
    let mut cpu_times = Vec::with_capacity(n);
    let mut ok = 0usize;
    let mut worst_res: f64 = 0.0;
    let verbose = std::env::var("ENGEL_VERBOSE").is_ok();
    for q in &targets {
        let t = Instant::now();
        let c0 = thread_cpu_us();
        let r = solve_with(*q, &opts);
        let cpu = thread_cpu_us() - c0;
        let us = t.elapsed().as_secs_f64() * 1e6;
        times.push(us);
        cpu_times.push(cpu);
        if verbose && cpu > 500.0 {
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
    cpu_times.sort_by(f64::total_cmp);
    let pct = |p: f64| times[((p / 100.0) * (n - 1) as f64).round() as usize];
    let cpct = |p: f64| cpu_times[((p / 100.0) * (n - 1) as f64).round() as usize];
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
    println!(
        "thread CPU time (µs): min {:.1}  p10 {:.1}  median {:.1}  p90 {:.1}  p99 {:.1}  max {:.1}",
        cpu_times[0],
        cpct(10.0),
        cpct(50.0),
        cpct(90.0),
        cpct(99.0),
        cpu_times[n - 1]
    );
}
