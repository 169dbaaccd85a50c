//! Seeded generators of car problems the default method was not tuned for
//! (the fixtures of `optimize.rs` and of the `optimize_families` example):
//!
//! * `stall`: perpendicular parking, forward or in reverse, into one empty
//!   stall of a row of parked cars (stall width 2.5–3.1 m, aisle 6.5–8 m),
//!   the start in the aisle facing either way;
//! * `islands`: a car park with two or three L-shaped islands (non-convex
//!   polygons) and a U-shaped bay; the goal is inside the bay (nose in or
//!   nose out), the start anywhere free.
//!
//! Every size, position and heading is drawn from the seed; the car varies
//! too (length 3.8–4.8 m, width 1.6–1.9 m, turning radius 3.5–5.5 m). A
//! problem is kept whatever the planners make of it (no filtering on
//! success).

use hitch_car::Pose;
use hitch_core::Rng;
use hitch_world::{Footprint, Obstacle, Scenario, State, Vehicle, World};
use std::f64::consts::{FRAC_PI_2, PI};

/// The families, by name.
pub(crate) const FAMILIES: [&str; 2] = ["stall", "islands"];

/// Margin the generator keeps around start and goal (twice the planner's
/// default margin).
const FREE: f64 = 0.04;

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle {
    Obstacle::Polygon {
        points: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
    }
}

/// A rectangle of size `l × w` centred at `(cx, cy)` with heading `h`.
fn box_at(cx: f64, cy: f64, h: f64, l: f64, w: f64) -> Obstacle {
    let (s, c) = h.sin_cos();
    let pts = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
        .iter()
        .map(|&(a, b)| [cx + c * a * l - s * b * w, cy + s * a * l + c * b * w])
        .collect();
    Obstacle::Polygon { points: pts }
}

/// A random car: footprint and turning radius.
fn car(rng: &mut Rng) -> (Footprint, f64) {
    let length = rng.uniform(3.8, 4.8);
    let fp = Footprint::Rectangle {
        length,
        width: rng.uniform(1.6, 1.9),
        rear_overhang: rng.uniform(0.18, 0.24) * length,
    };
    (fp, rng.uniform(3.5, 5.5))
}

fn scenario(
    name: String,
    world: World,
    fp: Footprint,
    r: f64,
    start: Pose,
    goal: Pose,
) -> Scenario {
    let explicit_obstacles = world.obstacles().len();
    Scenario {
        name,
        description: "generated (tests/optimize_fixtures.rs)".into(),
        world,
        vehicle: Vehicle::Car {
            turning_radius: r,
            footprint: fp,
        },
        start: State {
            pose: start,
            phi: None,
        },
        goal: State {
            pose: goal,
            phi: None,
        },
        map: None,
        explicit_obstacles,
    }
}

/// Problem `seed` of `family` (one of [`FAMILIES`]).
pub(crate) fn problem(family: &str, seed: u64) -> Scenario {
    let mut rng = Rng::stream(
        0x6f70_7469_6d69_7a65,
        seed * 2 + u64::from(family == "islands"),
    );
    match family {
        "stall" => stall(&mut rng, seed),
        _ => islands(&mut rng, seed),
    }
}

fn stall(rng: &mut Rng, seed: u64) -> Scenario {
    let (fp, r) = car(rng);
    let Footprint::Rectangle {
        length,
        rear_overhang,
        ..
    } = fp
    else {
        unreachable!()
    };
    let w = rng.uniform(2.5, 3.1);
    let depth = rng.uniform(5.0, 5.6);
    let aisle = rng.uniform(6.5, 8.0);
    let stalls = 7;
    let x0 = 1.0;
    let width = x0 * 2.0 + stalls as f64 * w;
    let height = depth + aisle;
    let mut world = World::new([0.0, 0.0, width, height]).expect("bounds");
    let empty = 2 + rng.below(3);
    for k in 0..stalls {
        if k == empty {
            continue;
        }
        // A parked car, a little off the stall's centre line.
        let cx = x0 + (k as f64 + 0.5) * w + rng.uniform(-0.12, 0.12);
        let pl = rng.uniform(4.2, 4.9);
        let pw = rng.uniform(1.7, 1.9).min(w - 0.5);
        let cy = 0.2 + 0.5 * pl + rng.uniform(0.0, 0.3);
        let h = FRAC_PI_2 + rng.uniform(-0.04, 0.04);
        world.add(box_at(cx, cy, h, pl, pw), "parked").expect("box");
    }
    // Stall dividers are painted; a curb closes the row at its back.
    world
        .add(rect(0.0, 0.0, width, 0.15), "curb")
        .expect("curb");
    let reverse = rng.unit() < 0.6;
    let gx = x0 + (empty as f64 + 0.5) * w;
    let goal = if reverse {
        // Nose out: rear axle deep in the stall.
        Pose::new(gx, 0.35 + rear_overhang, FRAC_PI_2)
    } else {
        Pose::new(gx, 0.35 + length - rear_overhang, -FRAC_PI_2)
    };
    let start = loop {
        let x = rng.uniform(0.2 * width, 0.8 * width);
        let y = depth + aisle * rng.uniform(0.4, 0.6);
        let h = if rng.unit() < 0.5 { 0.0 } else { PI } + rng.uniform(-0.2, 0.2);
        let q = Pose::new(x, y, h);
        if world.clearance(&fp, q) >= FREE {
            break q;
        }
    };
    let name = format!(
        "stall-{seed} ({})",
        if reverse { "reverse" } else { "forward" }
    );
    scenario(name, world, fp, r, start, goal)
}

/// An L-shaped island: arms `a × t` and `b × t` from the corner `(x, y)`,
/// turned by `k` quarter turns.
fn l_island(x: f64, y: f64, a: f64, b: f64, t: f64, k: usize) -> Obstacle {
    let local = [[0.0, 0.0], [a, 0.0], [a, t], [t, t], [t, b], [0.0, b]];
    let (s, c) = (k as f64 * FRAC_PI_2).sin_cos();
    Obstacle::Polygon {
        points: local
            .iter()
            .map(|p| [x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]])
            .collect(),
    }
}

fn islands(rng: &mut Rng, seed: u64) -> Scenario {
    let (fp, r) = car(rng);
    let Footprint::Rectangle {
        length,
        width: cw,
        rear_overhang,
    } = fp
    else {
        unreachable!()
    };
    let (wx, wy) = (rng.uniform(26.0, 34.0), rng.uniform(20.0, 26.0));
    let mut world = World::new([0.0, 0.0, wx, wy]).expect("bounds");
    // The U-shaped bay against the bottom or the top wall, opening inwards.
    let bw = cw + rng.uniform(0.8, 1.6);
    let bd = length + rng.uniform(0.4, 1.2);
    let t = 0.3;
    let bx = rng.uniform(4.0, wx - 4.0 - bw);
    let top = rng.unit() < 0.5;
    let (y0, y1) = if top {
        (wy - bd - t, wy)
    } else {
        (0.0, bd + t)
    };
    let u = if top {
        vec![
            [bx - t, y0],
            [bx, y0],
            [bx, wy - t],
            [bx + bw, wy - t],
            [bx + bw, y0],
            [bx + bw + t, y0],
            [bx + bw + t, wy],
            [bx - t, wy],
        ]
    } else {
        vec![
            [bx - t, 0.0],
            [bx + bw + t, 0.0],
            [bx + bw + t, y1],
            [bx + bw, y1],
            [bx + bw, t],
            [bx, t],
            [bx, y1],
            [bx - t, y1],
        ]
    };
    world
        .add(Obstacle::Polygon { points: u }, "bay")
        .expect("bay");
    // The goal inside the bay: nose in or nose out.
    let nose_in = rng.unit() < 0.5;
    let inward = if top { FRAC_PI_2 } else { -FRAC_PI_2 };
    let back = if top { wy - t - 0.25 } else { t + 0.25 };
    let sgn = if top { -1.0 } else { 1.0 };
    let gx = bx + 0.5 * bw;
    let goal = if nose_in {
        // Front bumper at the back wall.
        Pose::new(gx, back + sgn * (length - rear_overhang), inward)
    } else {
        Pose::new(gx, back + sgn * rear_overhang, inward + PI)
    };
    // Two or three L-islands away from the bay and from each other.
    let n = 2 + rng.below(2);
    let mut boxes: Vec<[f64; 4]> = vec![[bx - t - 2.5, y0 - 3.5, bx + bw + t + 2.5, y1 + 3.5]];
    let mut tries = 0;
    while boxes.len() < n + 1 && tries < 200 {
        tries += 1;
        let (a, b, th) = (
            rng.uniform(3.0, 7.0),
            rng.uniform(2.5, 5.0),
            rng.uniform(1.0, 1.6),
        );
        let k = rng.below(4);
        let (x, y) = (rng.uniform(2.0, wx - 2.0), rng.uniform(2.0, wy - 2.0));
        let o = l_island(x, y, a, b, th, k);
        let Obstacle::Polygon { points } = &o else {
            unreachable!()
        };
        let bb = points.iter().fold(
            [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ],
            |m, p| {
                [
                    m[0].min(p[0]),
                    m[1].min(p[1]),
                    m[2].max(p[0]),
                    m[3].max(p[1]),
                ]
            },
        );
        // Inside the bounds with a lane around it, clear of the others.
        let lane = 3.0;
        if bb[0] < lane || bb[1] < lane || bb[2] > wx - lane || bb[3] > wy - lane {
            continue;
        }
        let apart = |q: &[f64; 4]| {
            bb[2] + lane <= q[0]
                || q[2] + lane <= bb[0]
                || bb[3] + lane <= q[1]
                || q[3] + lane <= bb[1]
        };
        if boxes.iter().all(apart) {
            world.add(o, "island").expect("island");
            boxes.push(bb);
        }
    }
    let start = loop {
        let q = Pose::new(
            rng.uniform(1.0, wx - 1.0),
            rng.uniform(1.0, wy - 1.0),
            rng.uniform(-PI, PI),
        );
        if world.clearance(&fp, q) >= FREE && q.distance(goal) > 10.0 {
            break q;
        }
    };
    let name = format!(
        "islands-{seed} ({})",
        if nose_in { "nose in" } else { "nose out" }
    );
    scenario(name, world, fp, r, start, goal)
}
