//! Hybrid A* for the truck in `(x, y, θ, φ)` (module docs of
//! [`crate::truck`]).

use std::collections::HashMap;

use rayon::prelude::*;

use super::field::Field;
use super::{Truck, certify_piece, steer_options};
use crate::error::Error;
use crate::hybrid::Resolution;
use crate::open::OpenList;
use hitch_car::{Pose, reeds_shepp};
use hitch_core::angle::wrap_pi;
use hitch_tractor::{Piece, State, TractorPath};

/// Heading bins (5°).
pub(crate) const HEADINGS: usize = 72;
/// Joint-angle bin (rad).
pub(crate) const PHI_BIN: f64 = 0.1;
/// Planar cell of the first level (m), before the cap on cells.
pub(crate) const CELL: f64 = 2.0;
/// Weight of the heuristic (weighted A*: `g + w·h`).
pub(crate) const WEIGHT: f64 = 5.0;

/// Analytic expansions run in batches of this many (in parallel).
const BATCH: usize = 4;
/// The analytic expansion is tried only where both distance maps say the
/// way to the target is nearly straight: each bound at most `DETOUR ×`
/// the straight distance `+ 2 h` (exact steering knows no obstacles).
const DETOUR: f64 = 1.1;

/// The start of the reason of a level whose budget is spent.
const BUDGET_SPENT: &str = "truck hybrid A*: expansion budget";

/// What one level of the search spent.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Spent {
    /// States closed (expanded).
    pub(crate) closed: usize,
    /// Analytic expansions tried.
    pub(crate) analytic: usize,
    /// Solver iterations of the analytic expansions.
    pub(crate) iterations: usize,
    /// States closed by all levels of this direction so far.
    pub(crate) total: usize,
    /// Whether the search stopped because the other direction had already
    /// ended with fewer states closed (its answer wins).
    pub(crate) aborted: bool,
}

/// The rival searches' shared stop: the least count of states closed
/// (over all levels) at which one of them ended (a path, an exhausted last
/// level or a spent budget). A search whose own count passes it stops: it
/// could only end later, and the earliest end wins, so the answer does not
/// depend on how the searches are scheduled.
pub(crate) type Stop = std::sync::atomic::AtomicUsize;

struct Node {
    q: State,
    g: f64,
    parent: u32,
    prim: u8,
    closed: bool,
}

/// The primitives: `(gear, curvature)` for both gears and curvatures
/// `κ_max · {0, ±1/2, ±1}`.
fn primitives(kmax: f64) -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    for gear in [1.0, -1.0] {
        for f in [0.0, 1.0, -1.0, 0.5, -0.5] {
            v.push((gear, f * kmax));
        }
    }
    v
}

/// The primitives' length: one and a half cells, and at least the arc of
/// `R_min` over two heading bins (so a turn leaves its heading bin).
pub(crate) fn step_length(h: f64, r_min: f64) -> f64 {
    (1.5 * h).max(r_min * 2.0 * std::f64::consts::TAU / HEADINGS as f64)
}

/// The number of states of a level of cell size `h` (its expansion budget).
pub(crate) fn states(t: &Truck, h: f64) -> usize {
    let b = t.world.bounds();
    let area = (b[2] - b[0]) * (b[3] - b[1]);
    let phis = (2.0 * t.vehicle.phi_max / PHI_BIN).ceil() as usize + 1;
    ((area / (h * h)).ceil() as usize + 1)
        .saturating_mul(HEADINGS)
        .saturating_mul(phis)
}

/// A lower bound of the trailer axle's turning radius, when there is one:
/// the axle moves along the trailer's heading, which turns at `tan α / l_t`
/// per metre of the axle's travel, `α` the angle between the hitch's
/// velocity and that heading; the hitch moves at `atan(l_r κ)` from the
/// tractor's heading, so `|α| ≤ φ_max + atan(l_r κ_max)`. Below a right
/// angle the axle's path is one of curvature `≤ tan α_max / l_t` (with
/// cusps): Reeds–Shepp at that radius bounds its length from below.
/// `None` when `α_max` reaches a right angle (no such bound).
pub(crate) fn trailer_radius(v: &hitch_tractor::Tractor) -> Option<f64> {
    let a = v.phi_max + (v.hitch_offset * v.max_curvature()).atan();
    (a < std::f64::consts::FRAC_PI_2 - 1e-3).then(|| v.trailer_length / a.tan())
}

/// The radius of the largest disk about a body's reference point inside
/// the body.
fn frame_disk(f: &hitch_world::Footprint) -> f64 {
    match *f {
        hitch_world::Footprint::Rectangle {
            length,
            width,
            rear_overhang,
        } => (0.5 * width)
            .min(rear_overhang)
            .min(length - rear_overhang)
            .max(0.0),
        hitch_world::Footprint::Disk { radius } => radius,
    }
}

/// One level: the pieces from the start to the goal (primitives, then the
/// analytic expansion's pieces), or [`Error::NoPathAtResolution`] when the
/// open list empties.
///
/// With `backward` the tree grows from the goal (its root) and its analytic
/// expansions steer from the start to its nodes: the system is reversible
/// (a piece driven with the opposite sign retraces its states), so the
/// pieces are returned from the start to the goal either way.
pub(crate) fn search(
    t: &Truck,
    res: Resolution,
    budget: usize,
    backward: bool,
    weight: f64,
    stop: &Stop,
    spent: &mut Spent,
) -> Result<Vec<Piece>, Error> {
    let (world, v, opt) = (t.world, &t.vehicle, t.opt);
    // `start` is the tree's root, `goal` its target.
    let (start, goal) = if backward {
        (t.goal, t.start)
    } else {
        (t.start, t.goal)
    };
    let h = res.cell;
    let b = world.bounds();
    let nx = ((b[2] - b[0]) / h).ceil().max(1.0) as i64;
    let ny = ((b[3] - b[1]) / h).ceil().max(1.0) as i64;
    let nphi = (2.0 * v.phi_max / PHI_BIN).ceil() as i64 + 2;
    let dtheta = std::f64::consts::TAU / HEADINGS as f64;
    let r_min = v.min_radius();
    let kmax = v.max_curvature();
    let len = step_length(h, r_min);
    let gear_cost = opt.cusp_penalty + len;
    let prims = primitives(kmax);
    let axle_map = Field::towards(
        world,
        [goal.x, goal.y],
        frame_disk(&v.tractor_body),
        h,
        opt.margin,
    );
    let ga = goal.trailer_pose(v);
    let trailer_map = Field::towards(
        world,
        [ga[0], ga[1]],
        frame_disk(&v.trailer_body),
        h,
        opt.margin,
    );
    // The trailer axle moves at most √(1 + l_r²κ²) per metre of the
    // tractor's rear axle (module docs).
    let trailer_speed = (1.0 + (v.hitch_offset * kmax).powi(2)).sqrt();
    let goal_pose = Pose::new(goal.x, goal.y, goal.theta);
    let goal_trailer = Pose::new(ga[0], ga[1], ga[2]);
    let r_trailer = trailer_radius(v);
    let heuristic = |q: &State| -> f64 {
        let d = axle_map.bound([q.x, q.y]);
        if d.is_infinite() {
            return d;
        }
        let a = q.trailer_pose(v);
        let dt = trailer_map.bound([a[0], a[1]]) / trailer_speed;
        let rs =
            reeds_shepp::distance(Pose::new(q.x, q.y, q.theta), goal_pose, r_min).unwrap_or(0.0);
        let rs_t = r_trailer.map_or(0.0, |r| {
            reeds_shepp::distance(Pose::new(a[0], a[1], a[2]), goal_trailer, r).unwrap_or(0.0)
                / trailer_speed
        });
        d.max(dt).max(rs).max(rs_t)
    };
    let near = 2.0 * (r_min + v.hitch_offset + v.trailer_length);
    let ga_xy = [ga[0], ga[1]];
    let straight_way = |q: &State| -> bool {
        let a = q.trailer_pose(v);
        let d_r = (goal.x - q.x).hypot(goal.y - q.y);
        let d_t = (ga_xy[0] - a[0]).hypot(ga_xy[1] - a[1]);
        axle_map.bound([q.x, q.y]) <= DETOUR * d_r + 2.0 * h
            && trailer_map.bound([a[0], a[1]]) <= DETOUR * d_t + 2.0 * h
    };
    // The radius of the steering's first start (`hitch_tractor::steer`).
    let first_radius = r_min * (1.0 + steer_options(opt).slack);
    let first_start_clear =
        |q: &State| -> bool { rs_clear(t, *q, goal, first_radius, h, &axle_map) };
    let key = |q: &State| -> i64 {
        let i = ((q.x - b[0]) / h).floor() as i64;
        let j = ((q.y - b[1]) / h).floor() as i64;
        let th =
            ((q.theta.rem_euclid(std::f64::consts::TAU) / dtheta).round() as i64) % HEADINGS as i64;
        let p = (wrap_pi(q.phi) / PHI_BIN).round() as i64 + nphi / 2;
        ((p * HEADINGS as i64 + th) * (ny + 2) + j + 1) * (nx + 2) + i + 1
    };
    let mut nodes = vec![Node {
        q: start,
        g: 0.0,
        parent: u32::MAX,
        prim: u8::MAX,
        closed: false,
    }];
    let mut cells: HashMap<i64, u32> = HashMap::new();
    cells.insert(key(&start), 0);
    let mut open = OpenList::new();
    open.push(weight * heuristic(&start), 0);
    let mut pending: Vec<usize> = Vec::new();
    let mut next_try = 0usize;
    let mut level = Spent::default();
    let result = loop {
        let Some((_, ni)) = open.pop() else {
            break Err(Error::NoPathAtResolution {
                resolution: h,
                closed: level.closed,
            });
        };
        if nodes[ni].closed || cells.get(&key(&nodes[ni].q)) != Some(&(ni as u32)) {
            continue;
        }
        nodes[ni].closed = true;
        level.closed += 1;
        if level.closed > budget {
            break Err(Error::NoPath {
                reason: format!("{BUDGET_SPENT} of {budget} spent at resolution {h:.3} m"),
            });
        }
        if spent.total + level.closed > stop.load(std::sync::atomic::Ordering::Relaxed) {
            spent.aborted = true;
            break Err(Error::NoPath {
                reason: "truck hybrid A*: the other direction ended first".into(),
            });
        }
        if t.deadline.expired() {
            break Err(Error::NoPath {
                reason: format!(
                    "time limit reached before a first feasible path (truck hybrid A*, {} states closed)",
                    level.closed
                ),
            });
        }
        let (q, g) = (nodes[ni].q, nodes[ni].g);
        let hq = heuristic(&q);
        // The analytic expansion's count schedule: the root always; then
        // a node near the target whose way there the maps call nearly
        // straight and whose first steering start (the tractor's
        // Reeds–Shepp path) keeps both bodies clear, once the closed count
        // reaches `next_try`: after the n-th attempt the next waits n
        // expansions (about √(2N) attempts in N expansions).
        let turn = level.closed == 1
            || (hq <= near
                && level.closed >= next_try
                && straight_way(&q)
                && first_start_clear(&q));
        if turn {
            pending.push(ni);
            next_try = level.closed + level.analytic + pending.len();
        }
        if !pending.is_empty() && (pending.len() >= BATCH || level.closed == 1) {
            // In parallel; the first success in the batch's order wins, so
            // the answer does not depend on the thread count.
            let tries: Vec<Option<(Vec<Piece>, usize)>> = pending
                .par_iter()
                .map(|&k| analytic(t, nodes[k].q, backward, &axle_map))
                .collect();
            level.analytic += pending.len();
            level.iterations += tries.iter().flatten().map(|x| x.1).sum::<usize>();
            if let Some((k, tail)) = pending
                .iter()
                .zip(tries)
                .find_map(|(&k, r)| r.map(|(p, _)| (k, p)))
            {
                // The primitives from the node back to the root.
                let mut chain = Vec::new();
                let mut n = k;
                while nodes[n].parent != u32::MAX {
                    let (gear, c) = prims[nodes[n].prim as usize];
                    chain.push(Piece {
                        length: gear * len,
                        curvature: c,
                    });
                    n = nodes[n].parent as usize;
                }
                let pieces = if backward {
                    // Start → node by steering, then node → goal: the
                    // primitives driven back, in the opposite gear.
                    let mut p = tail;
                    p.extend(chain.into_iter().map(|c| Piece {
                        length: -c.length,
                        curvature: c.curvature,
                    }));
                    p
                } else {
                    chain.reverse();
                    chain.extend(tail);
                    chain
                };
                break Ok(pieces);
            }
            pending.clear();
        }
        let last_gear = (nodes[ni].prim != u8::MAX).then(|| prims[nodes[ni].prim as usize].0);
        for (pi, &(gear, c)) in prims.iter().enumerate() {
            let piece = Piece {
                length: gear * len,
                curvature: c,
            };
            let q1 = piece.state_at(v, q, piece.length);
            let k1 = key(&q1);
            let existing = cells.get(&k1).copied();
            if existing.is_some_and(|e| nodes[e as usize].closed) {
                continue;
            }
            let g1 = g
                + len
                + if last_gear.is_some_and(|lg| (lg < 0.0) != (gear < 0.0)) {
                    gear_cost
                } else {
                    0.0
                };
            if existing.is_some_and(|e| nodes[e as usize].g <= g1) {
                continue;
            }
            if v.phi_max - q1.phi.abs() < opt.margin {
                continue;
            }
            let h1 = heuristic(&q1);
            if !h1.is_finite() || certify_piece(t, q, piece, Some(&axle_map)).is_none() {
                continue;
            }
            let idx = nodes.len() as u32;
            nodes.push(Node {
                q: q1,
                g: g1,
                parent: ni as u32,
                prim: pi as u8,
                closed: false,
            });
            cells.insert(k1, idx);
            open.push(g1 + weight * h1, idx as usize);
        }
    };
    spent.closed = level.closed;
    spent.total += level.closed;
    spent.analytic += level.analytic;
    spent.iterations += level.iterations;
    result
}

/// The analytic expansion from `q`: `hitch_tractor::steer` with the
/// planner's counted options, every piece certified; the pieces and the
/// solver iterations spent.
///
/// With `backward`, from the start to `q` instead (the tree grew from the
/// goal).
fn analytic(t: &Truck, q: State, backward: bool, map: &Field) -> Option<(Vec<Piece>, usize)> {
    // Past the user's time limit the batch's remaining queries are skipped
    // (the search stops at its next expansion).
    if t.deadline.expired() {
        return None;
    }
    let (from, to) = if backward { (t.start, q) } else { (q, t.goal) };
    let certified = |path: &TractorPath| {
        let mut at = from;
        path.pieces.iter().all(|p| {
            let ok = certify_piece(t, at, *p, Some(map)).is_some();
            at = p.state_at(&t.vehicle, at, p.length);
            ok
        })
    };
    let s = hitch_tractor::steer_accepting(&t.vehicle, from, to, &steer_options(t.opt), certified)
        .ok()?;
    Some((s.path.pieces, s.iterations))
}

/// Whether the tractor's shortest Reeds–Shepp path of radius `radius` from
/// `q` to `target` (the analytic expansion's first start), sampled every
/// `h` with the trailer angle in closed form, keeps both bodies clear at
/// every sample: a cheap filter of the analytic expansion (which starts
/// from that path), not a certificate.
fn rs_clear(t: &Truck, q: State, target: State, radius: f64, h: f64, map: &Field) -> bool {
    let Ok(rs) = reeds_shepp::shortest(
        Pose::new(q.x, q.y, q.theta),
        Pose::new(target.x, target.y, target.theta),
        radius,
    ) else {
        return false;
    };
    let v = &t.vehicle;
    let mut at = q;
    for seg in rs.segments() {
        if seg.length <= 0.0 {
            continue;
        }
        let piece = Piece {
            length: seg.signed_length(),
            curvature: seg.steer.sign() / radius,
        };
        let n = (seg.length / h).ceil().max(1.0) as usize;
        for k in 1..=n {
            let s = piece.length * k as f64 / n as f64;
            if !super::bodies_clear(t, piece.state_at(v, at, s), map) {
                return false;
            }
        }
        at = piece.state_at(v, at, piece.length);
    }
    true
}
