//! Probes of `hitch-car`: the peer check against the `dubins_paths`
//! crate and the query rates (`hitch-probe car NAME`).

use crate::Probe;
use anyhow::Result;
use hitch_car::{Gear, Model, Path, Pose, Segment, Steer, dubins, reeds_shepp};
use hitch_core::Rng;
use std::hint::black_box;
use std::time::Instant;

pub(crate) fn probes() -> Vec<Probe> {
    vec![
        Probe {
            area: "car",
            name: "peer_check",
            about: "1,000,000 goals made by driving random words: hitch vs dubins_paths, never longer than the generating path",
            run: peer_check,
        },
        Probe {
            area: "car",
            name: "rate",
            about: "queries per second of Dubins and Reeds-Shepp; 9 interleaved rounds against dubins_paths ([--quick])",
            run: rate,
        },
    ]
}

/// How often a peer returns a Dubins path longer than the path that made the
/// goal: goals are made by driving random forward words (1–3 segments,
/// lengths in `[0, 2π)`, a tenth of them exactly 0 and a tenth `π/2`, from
/// random starts, `R = 1`), and the answer must not exceed the generating
/// length by more than `1e-9`. Prints the counts for hitch and for the
/// `dubins_paths` crate (Walker's algorithm); then the same for
/// Reeds–Shepp words in both gears (hitch only).
///
/// `cargo run --release -p hitch-probe -- car peer_check`
fn peer_check(_args: &[String]) -> Result<()> {
    let mut rng = Rng::new(11);
    let pi = std::f64::consts::PI;
    let n = 1_000_000;
    let (mut bad_hitch, mut bad_peer, mut peer_err) = (0usize, 0usize, 0usize);
    let mut worst_peer = 0.0f64;
    let mut example = None;
    for _ in 0..n {
        let start = Pose::new(
            20.0 * rng.unit() - 10.0,
            20.0 * rng.unit() - 10.0,
            2.0 * pi * rng.unit() - pi,
        );
        let k = 1 + (rng.next_u64() % 3) as usize;
        let mut segs = Vec::with_capacity(k);
        for _ in 0..k {
            let steer = [Steer::Left, Steer::Straight, Steer::Right][(rng.next_u64() % 3) as usize];
            let r = rng.next_u64() % 10;
            let length = match r {
                0 => 0.0,
                1 => pi / 2.0,
                _ => 2.0 * pi * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64,
            };
            segs.push(Segment {
                steer,
                gear: Gear::Forward,
                length,
            });
        }
        let gen_path = Path::from_segments(start, 1.0, Model::Dubins, &segs);
        let goal = gen_path.end_pose();
        let l = gen_path.length();
        if dubins::shortest(start, goal, 1.0).map_or(true, |p| p.length() > l + 1e-9) {
            bad_hitch += 1;
        }
        let q0 = dubins_paths::f64::PosRot::from_floats(start.x, start.y, start.theta);
        let q1 = dubins_paths::f64::PosRot::from_floats(goal.x, goal.y, goal.theta);
        match dubins_paths::f64::DubinsPath::shortest_from(q0, q1, 1.0) {
            Ok(p) => {
                let excess = p.length() - l;
                if excess > 1e-9 {
                    bad_peer += 1;
                    if excess > worst_peer {
                        worst_peer = excess;
                        example = Some((start, goal, l, p.length()));
                    }
                }
            }
            Err(_) => peer_err += 1,
        }
    }
    println!("{n} goals made by driving random forward words (seed 11):");
    println!("  hitch:        {bad_hitch} answers longer than the generating path + 1e-9");
    println!(
        "  dubins_paths: {bad_peer} longer ({:.2} %), {peer_err} errors; worst excess {worst_peer:.3}",
        100.0 * bad_peer as f64 / n as f64
    );
    if let Some((s, g, l, p)) = example {
        println!(
            "  worst case: start {s:.17} goal {g:.17}: generating length {l:.6}, dubins_paths {p:.6}"
        );
    }
    let mut bad_rs = 0usize;
    let mut worst_end = 0.0f64;
    for _ in 0..n {
        let start = Pose::new(
            20.0 * rng.unit() - 10.0,
            20.0 * rng.unit() - 10.0,
            2.0 * pi * rng.unit() - pi,
        );
        let k = 1 + (rng.next_u64() % 5) as usize;
        let mut segs = Vec::with_capacity(k);
        for _ in 0..k {
            let steer = [Steer::Left, Steer::Straight, Steer::Right][(rng.next_u64() % 3) as usize];
            let gear = if rng.next_u64().is_multiple_of(2) {
                Gear::Forward
            } else {
                Gear::Backward
            };
            let length = match rng.next_u64() % 10 {
                0 => 0.0,
                1 => pi / 2.0,
                _ => pi * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64,
            };
            segs.push(Segment {
                steer,
                gear,
                length,
            });
        }
        let gen_path = Path::from_segments(start, 1.0, Model::ReedsShepp, &segs);
        let goal = gen_path.end_pose();
        match hitch_car::reeds_shepp::shortest(start, goal, 1.0) {
            Ok(p) => {
                if p.length() > gen_path.length() + 1e-9 {
                    bad_rs += 1;
                }
                let e = p.end_pose();
                worst_end = worst_end
                    .max(e.distance(goal).max(e.heading_distance(goal)) / p.length().max(1.0));
            }
            Err(_) => bad_rs += 1,
        }
    }
    println!(
        "{n} goals made by driving random words in both gears: hitch Reeds-Shepp {bad_rs} longer than the generating path + 1e-9; worst end error / max(1, L) {worst_end:.2e}"
    );
    Ok(())
}

/// Queries per second of `dubins::shortest` and `reeds_shepp::shortest` on
/// the seeded queries of `benches/car.rs` (SplitMix64, seed 7, start and goal
/// uniform in `[−10, 10]² × [−π, π)`, `R = 1`), timed like
/// `crates/car/tools/ompl_bench.cpp` so that `tools/ompl_compare.sh` can put
/// OMPL's rates beside these; then 9 interleaved rounds of hitch against the
/// `dubins_paths` crate and the median ratio, which is robust to the load of
/// a shared machine (the criterion bench measures one after the other).
/// `--quick` stops after the rates.
///
/// `cargo run --release -p hitch-probe -- car rate [--quick]`
fn rate(args: &[String]) -> Result<()> {
    let mut rng = Rng::new(7);
    let mut unit = move || rng.unit();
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
    if args.iter().any(|a| a == "--quick") {
        return Ok(());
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
    Ok(())
}
