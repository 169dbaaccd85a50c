//! A proof that no path exists: the footprint cannot reach the goal even
//! as an omnidirectional body.
//!
//! **Cells.** The poses of the footprint centre are cut into cells of
//! `h × h` metres and `2π/n` radians about their centre pose `q_c`. Every
//! pose `q` of a cell is a rigid motion of `q_c` that moves each body
//! point by at most `δ = h/√2 + ρ·π/n` (`ρ` the circumscribed radius about
//! the centre). The displacement of the inverse motion at a point equals
//! the motion's there, so the body at `q_c` *shrunk* by `δ` on every side
//! lies inside the body at every `q` of the cell. When that shrunk body
//! keeps less than `m/2` from the obstacles (`m` the margin), no pose of
//! the cell keeps `m/2`, and no certified path (every point of it keeps
//! `≥ m/2`, [`hitch_world::check::check_path`]) passes through it: the
//! cell is *blocked*.
//!
//! **Search.** A continuous path of poses passes from a cell to one of its
//! 26 neighbours (faces, edges and corners, headings wrapping). A
//! best-first search from the start's cell over the cells not blocked
//! (priority: the straight distance to the goal's centre, ties by index:
//! deterministic) that empties without meeting the goal's cell proves
//! that no path exists, whatever the kinematics. It stops, proving
//! nothing, when it meets the goal's cell or has looked at `budget` cells.

use std::collections::HashMap;

use crate::open::OpenList;
use hitch_car::Pose;
use hitch_world::{Footprint, World};

/// What the search concluded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Omni {
    /// No path: the search emptied after looking at this many cells.
    Sealed(usize),
    /// The goal's cell was met, or the budget spent: nothing proved
    /// (cells looked at).
    Unknown(usize),
}

/// The search of the module docs on cells of `h` metres and `n` headings,
/// looking at most at `budget` cells. Only rectangles are shrunk; other
/// footprints prove nothing ([`Omni::Unknown`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn omni_sealed(
    world: &World,
    fp: &Footprint,
    start: Pose,
    goal: Pose,
    margin: f64,
    h: f64,
    n: usize,
    budget: usize,
) -> Omni {
    let Footprint::Rectangle {
        length,
        width,
        rear_overhang,
    } = *fp
    else {
        return Omni::Unknown(0);
    };
    let b = world.bounds();
    if !(h.is_finite() && h > 0.0 && n >= 4) {
        return Omni::Unknown(0);
    }
    let nx = ((b[2] - b[0]) / h).ceil() as i64;
    let ny = ((b[3] - b[1]) / h).ceil() as i64;
    let nt = n as i64;
    let rho = 0.5 * length.hypot(width);
    let dth = std::f64::consts::TAU / n as f64;
    // The displacement bound, with an allowance for rounding.
    let delta = (h * std::f64::consts::FRAC_1_SQRT_2 + rho * 0.5 * dth) * (1.0 + 1e-9);
    // (Also false for a NaN.)
    if 2.0 * delta >= width.min(length) || delta.is_nan() {
        return Omni::Unknown(0);
    }
    let shrunk = Footprint::Rectangle {
        length: length - 2.0 * delta,
        width: width - 2.0 * delta,
        rear_overhang: rear_overhang - delta,
    };
    let d = fp.center_offset();
    let centre = |q: Pose| [q.x + d * q.theta.cos(), q.y + d * q.theta.sin()];
    let cell = |q: Pose| -> (i64, i64, i64) {
        let c = centre(q);
        let i = (((c[0] - b[0]) / h).floor() as i64).clamp(0, nx - 1);
        let j = (((c[1] - b[1]) / h).floor() as i64).clamp(0, ny - 1);
        let t = ((q.theta.rem_euclid(std::f64::consts::TAU) / dth).round() as i64).rem_euclid(nt);
        (i, j, t)
    };
    let key = |(i, j, t): (i64, i64, i64)| ((j * nx + i) * nt + t) as usize;
    let pose = |(i, j, t): (i64, i64, i64)| {
        let th = t as f64 * dth;
        let cx = b[0] + (i as f64 + 0.5) * h;
        let cy = b[1] + (j as f64 + 0.5) * h;
        Pose::new(cx - d * th.cos(), cy - d * th.sin(), th)
    };
    let goal_c = centre(goal);
    let (s, g) = (cell(start), cell(goal));
    let (ks, kg) = (key(s), key(g));
    if ks == kg {
        return Omni::Unknown(0);
    }
    let mut seen: HashMap<usize, bool> = HashMap::new();
    seen.insert(ks, true);
    let mut open = OpenList::new();
    open.push(0.0, ks);
    let mut looked = 0usize;
    while let Some((_, k)) = open.pop() {
        let k = k as i64;
        let (t, c) = (k % nt, k / nt);
        let (i, j) = (c % nx, c / nx);
        for di in -1..=1i64 {
            for dj in -1..=1i64 {
                for dt in -1..=1i64 {
                    if di == 0 && dj == 0 && dt == 0 {
                        continue;
                    }
                    let (i2, j2) = (i + di, j + dj);
                    if i2 < 0 || j2 < 0 || i2 >= nx || j2 >= ny {
                        continue;
                    }
                    let c2 = (i2, j2, (t + dt).rem_euclid(nt));
                    let k2 = key(c2);
                    if k2 == kg {
                        return Omni::Unknown(looked);
                    }
                    if seen.contains_key(&k2) {
                        continue;
                    }
                    looked += 1;
                    if looked >= budget {
                        return Omni::Unknown(looked);
                    }
                    let q = pose(c2);
                    let free = world.clearance(&shrunk, q) >= 0.5 * margin;
                    seen.insert(k2, free);
                    if free {
                        let p = centre(q);
                        open.push((p[0] - goal_c[0]).hypot(p[1] - goal_c[1]), k2);
                    }
                }
            }
        }
    }
    Omni::Sealed(looked)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_world::Obstacle;

    fn car() -> Footprint {
        Footprint::Rectangle {
            length: 2.0,
            width: 1.0,
            rear_overhang: 0.5,
        }
    }

    /// A wall across the world with a gap of 0.6 m (the car is 1 m wide)
    /// seals the goal off for the body shrunk by δ = 0.12 m; a gap of
    /// 1.5 m proves nothing; a budget too small proves nothing.
    #[test]
    fn walls_seal_gaps_narrower_than_the_body() {
        let wall = |gap: f64| {
            let mut w = World::new([0.0, 0.0, 9.0, 4.0]).unwrap();
            let rect = |y0: f64, y1: f64| Obstacle::Polygon {
                points: vec![[4.0, y0], [5.0, y0], [5.0, y1], [4.0, y1]],
            };
            w.add(rect(0.0, 2.0), "low").unwrap();
            w.add(rect(2.0 + gap, 4.0), "high").unwrap();
            w
        };
        let (a, b) = (Pose::new(1.5, 2.3, 0.0), Pose::new(6.5, 2.3, 0.0));
        let run = |w: &World, budget| omni_sealed(w, &car(), a, b, 0.02, 0.1, 72, budget);
        assert!(matches!(run(&wall(0.6), 1_000_000), Omni::Sealed(n) if n > 1000));
        assert!(matches!(run(&wall(1.5), 1_000_000), Omni::Unknown(_)));
        assert_eq!(run(&wall(0.6), 10), Omni::Unknown(10));
    }
}
