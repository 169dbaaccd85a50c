//! Compares the car methods (`laumond`, `rrt-connect`, `hybrid-a*`) on two
//! seeded generated families: random clutter (disks and boxes in a
//! 24 × 16 m field) and reverse perpendicular parking into a stall
//! between parked cars (stall width drawn in 2.5–3.0 m). Prints, per family
//! and method: successes, median time, median and worst length relative to
//! the best path any method found, median cusps.
//!
//! `cargo run --release -p hitch-motion --example hybrid_compare -- [N]`

use std::time::Instant;

use hitch_car::Pose;
use hitch_core::Rng;
use hitch_motion::{CarMethod, Options, car};
use hitch_world::{Footprint, Obstacle, World};

struct Case {
    world: World,
    fp: Footprint,
    radius: f64,
    start: Pose,
    goal: Pose,
}

fn free_pose(
    world: &World,
    fp: &Footprint,
    rng: &mut Rng,
    x: [f64; 2],
    y: [f64; 2],
) -> Option<Pose> {
    (0..200).find_map(|_| {
        let p = Pose::new(
            rng.uniform(x[0], x[1]),
            rng.uniform(y[0], y[1]),
            rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
        );
        (world.clearance(fp, p) >= 0.1).then_some(p)
    })
}

fn clutter(seed: u64) -> Option<Case> {
    let mut rng = Rng::stream(0x636c_7574, seed);
    let mut world = World::new([0.0, 0.0, 24.0, 16.0]).ok()?;
    for k in 0..6 {
        let c = [rng.uniform(6.0, 18.0), rng.uniform(1.0, 15.0)];
        world
            .add(
                Obstacle::Disk {
                    center: c,
                    radius: rng.uniform(0.5, 1.6),
                },
                &format!("d{k}"),
            )
            .ok()?;
    }
    for k in 0..3 {
        let (x, y, w, h) = (
            rng.uniform(6.0, 16.0),
            rng.uniform(1.0, 13.0),
            rng.uniform(1.0, 3.0),
            rng.uniform(1.0, 3.0),
        );
        world
            .add(
                Obstacle::Polygon {
                    points: vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]],
                },
                &format!("b{k}"),
            )
            .ok()?;
    }
    let fp = Footprint::Rectangle {
        length: rng.uniform(2.0, 3.0),
        width: rng.uniform(1.0, 1.4),
        rear_overhang: rng.uniform(0.4, 0.7),
    };
    let radius = rng.uniform(1.8, 3.0);
    let start = free_pose(&world, &fp, &mut rng, [1.5, 4.5], [2.0, 14.0])?;
    let goal = free_pose(&world, &fp, &mut rng, [19.5, 22.5], [2.0, 14.0])?;
    Some(Case {
        world,
        fp,
        radius,
        start,
        goal,
    })
}

/// A row of parked cars along y ∈ [0, 5] with one stall left free; the
/// car starts in the aisle and reverses into the stall (goal facing +y).
fn stall(seed: u64) -> Option<Case> {
    let mut rng = Rng::stream(0x7374_616c, seed);
    let mut world = World::new([0.0, 0.0, 30.0, 14.0]).ok()?;
    let width = rng.uniform(2.5, 3.0);
    let free = 6 + rng.below(3);
    let mut x = 1.0;
    for k in 0..12 {
        if k != free {
            let w = 1.8;
            let x0 = x + 0.5 * (width - w);
            world
                .add(
                    Obstacle::Polygon {
                        points: vec![[x0, 0.3], [x0 + w, 0.3], [x0 + w, 4.8], [x0, 4.8]],
                    },
                    &format!("car{k}"),
                )
                .ok()?;
        }
        x += width;
    }
    let fp = Footprint::Rectangle {
        length: rng.uniform(4.0, 4.6),
        width: rng.uniform(1.7, 1.9),
        rear_overhang: rng.uniform(0.8, 1.0),
    };
    let radius = rng.uniform(4.5, 5.5);
    let gx = 1.0 + (free as f64 + 0.5) * width;
    let goal = Pose::new(gx, 1.2, std::f64::consts::FRAC_PI_2);
    let sx = gx + rng.uniform(-8.0, 8.0);
    let start = Pose::new(
        sx,
        rng.uniform(8.5, 10.5),
        if rng.unit() < 0.5 {
            0.0
        } else {
            std::f64::consts::PI
        },
    );
    (world.clearance(&fp, goal) >= 0.1 && world.clearance(&fp, start) >= 0.1).then_some(Case {
        world,
        fp,
        radius,
        start,
        goal,
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(30);
    let methods = [
        CarMethod::Laumond,
        CarMethod::RrtConnect,
        CarMethod::HybridAStar,
    ];
    for (family, make) in [
        ("clutter", clutter as fn(u64) -> Option<Case>),
        ("reverse stall", stall),
    ] {
        // results[m][case] = (length, cusps, seconds)
        let mut results: Vec<Vec<Option<(f64, usize, f64)>>> = vec![Vec::new(); methods.len()];
        let mut cases = 0;
        for seed in 0..n {
            let Some(c) = make(seed) else { continue };
            cases += 1;
            for (mi, &m) in methods.iter().enumerate() {
                let opt = Options {
                    method: m,
                    time_limit: Some(2.0),
                    ..Options::default()
                };
                let t = Instant::now();
                let r = car::plan_car(&c.world, &c.fp, c.radius, c.start, c.goal, &opt);
                let s = t.elapsed().as_secs_f64();
                results[mi].push(r.ok().map(|p| (p.length, p.cusps, s)));
            }
        }
        println!("{family}: {cases} cases (seeds 0..{n})");
        println!(
            "| method | solved | median ms | median len/best | worst len/best | median cusps | median cusps − best |"
        );
        println!("|---|---|---|---|---|---|---|");
        for (mi, &m) in methods.iter().enumerate() {
            let mut ratio = Vec::new();
            let mut cusps = Vec::new();
            let mut dcusps = Vec::new();
            let mut ms = Vec::new();
            let mut solved = 0;
            for (k, mine) in results[mi].iter().enumerate() {
                let all = || results.iter().filter_map(|r| r[k]);
                let best = all().map(|r| r.0).fold(f64::INFINITY, f64::min);
                let best_c = all().map(|r| r.1).min().unwrap_or(0);
                if let Some((l, c, s)) = *mine {
                    solved += 1;
                    ratio.push(l / best);
                    cusps.push(c as f64);
                    dcusps.push(c as f64 - best_c as f64);
                    ms.push(s * 1e3);
                }
            }
            let worst = ratio.iter().copied().fold(0.0, f64::max);
            println!(
                "| {} | {solved}/{cases} | {:.1} | {:.3} | {:.3} | {} | {} |",
                m.name(),
                median(ms),
                median(ratio),
                worst,
                median(cusps),
                median(dcusps)
            );
        }
        println!();
    }
}
