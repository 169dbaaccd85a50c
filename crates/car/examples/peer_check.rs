//! How often a peer returns a Dubins path longer than the path that made the
//! goal: goals are made by driving random forward words (1–3 segments,
//! lengths in `[0, 2π)`, a tenth of them exactly 0 and a tenth `π/2`, from
//! random starts, `R = 1`), and the answer must not exceed the generating
//! length by more than `1e-9`. Prints the counts for hitch and for the
//! `dubins_paths` crate (Walker's algorithm).
//!
//! `cargo run --release -p hitch-car --example peer_check`

use hitch_car::{Gear, Model, Path, Pose, Segment, Steer, dubins};

fn main() {
    let mut s: u64 = 11;
    let mut next = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let pi = std::f64::consts::PI;
    let n = 1_000_000;
    let (mut bad_hitch, mut bad_peer, mut peer_err) = (0usize, 0usize, 0usize);
    let mut worst_peer = 0.0f64;
    let mut example = None;
    for _ in 0..n {
        let mut unit = || (next() >> 11) as f64 / (1u64 << 53) as f64;
        let start = Pose::new(
            20.0 * unit() - 10.0,
            20.0 * unit() - 10.0,
            2.0 * pi * unit() - pi,
        );
        let k = 1 + (next() % 3) as usize;
        let mut segs = Vec::with_capacity(k);
        for _ in 0..k {
            let steer = [Steer::Left, Steer::Straight, Steer::Right][(next() % 3) as usize];
            let r = next() % 10;
            let length = match r {
                0 => 0.0,
                1 => pi / 2.0,
                _ => 2.0 * pi * (next() >> 11) as f64 / (1u64 << 53) as f64,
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
        let mut unit = || (next() >> 11) as f64 / (1u64 << 53) as f64;
        let start = Pose::new(
            20.0 * unit() - 10.0,
            20.0 * unit() - 10.0,
            2.0 * pi * unit() - pi,
        );
        let k = 1 + (next() % 5) as usize;
        let mut segs = Vec::with_capacity(k);
        for _ in 0..k {
            let steer = [Steer::Left, Steer::Straight, Steer::Right][(next() % 3) as usize];
            let gear = if next() % 2 == 0 {
                Gear::Forward
            } else {
                Gear::Backward
            };
            let length = match next() % 10 {
                0 => 0.0,
                1 => pi / 2.0,
                _ => pi * (next() >> 11) as f64 / (1u64 << 53) as f64,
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
}
