//! Hybrid A* for the robot with a trailer in `(x, y, θ, φ)` (module docs
//! of [`crate::hybrid`]).

use std::collections::HashMap;

use super::field::DistanceMap;
use super::{Outcome, Resolution};
use crate::error::Error;
use crate::open::OpenList;
use crate::options::Options;
use crate::trailer::certify::walk;
use crate::trailer::steer::quick_steer;
use crate::trailer::{Motion, Rig, primitive_pose};
use hitch_core::Deadline;
use hitch_trailer::{TrailerPose, wrap_angle};
use hitch_world::World;

/// Heading bins of the trailer search (5°).
pub(crate) const HEADINGS: usize = 72;
/// Joint-angle bin (radians).
pub(crate) const PHI_BIN: f64 = 0.1;
/// Planar cell of the first level (metres), before the cap on cells.
pub(crate) const CELL: f64 = 0.4;
/// Weight of the heuristic (weighted A*).
const WEIGHT: f64 = 1.5;
/// The analytic expansion is tried every this many expansions (when the
/// heuristic is small; module docs).
const ANALYTIC_EVERY: usize = 8;
/// At most this many analytic expansions per level.
const ANALYTIC_CAP: usize = 400;

/// The trailer's query, as the search sees it.
pub(crate) struct TrailerQuery<'a> {
    pub(crate) world: &'a World,
    pub(crate) rig: Rig,
    pub(crate) opt: &'a Options,
    pub(crate) deadline: Deadline,
}

struct Node {
    q: TrailerPose,
    g: f64,
    parent: u32,
    prim: u8,
    closed: bool,
}

/// The primitives `u = (±cos a, sin a)`, `a ∈ {0, ±0.3, ±0.6}`.
fn primitives() -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    for s in [1.0, -1.0] {
        for a in [0.0f64, 0.3, -0.3, 0.6, -0.6] {
            v.push((s * a.cos(), a.sin()));
        }
    }
    v
}

/// The planar cell of the first level: [`CELL`], coarsened so the planar
/// grid has at most [`Options::max_cells`] cells.
pub(crate) fn cell_size(world: &World, opt: &Options) -> f64 {
    let b = world.bounds();
    let area = (b[2] - b[0]) * (b[3] - b[1]);
    let cap = opt.max_cells.max(16) as f64;
    let h = opt
        .grid
        .filter(|g| g.is_finite() && *g > 0.0)
        .unwrap_or(CELL);
    if area / (h * h) > cap {
        (area / cap).sqrt()
    } else {
        h
    }
}

/// The number of states of a level of cell size `h`.
pub(crate) fn states(world: &World, rig: &Rig, h: f64) -> usize {
    let b = world.bounds();
    let area = (b[2] - b[0]) * (b[3] - b[1]);
    let phis = (2.0 * rig.phi_max / PHI_BIN).ceil() as usize + 1;
    ((area / (h * h)).ceil() as usize + 1)
        .saturating_mul(HEADINGS)
        .saturating_mul(phis)
}

/// Hybrid A* at resolution `res`, at most `budget` expansions: groups of
/// motions (one primitive each, then the bridge of exact steering that
/// ends at the goal to `1e-9`).
pub(crate) fn search(
    tq: &TrailerQuery,
    start: TrailerPose,
    goal: TrailerPose,
    res: Resolution,
    budget: usize,
) -> Result<(Vec<Vec<Motion>>, Outcome), Error> {
    let (world, rig, opt) = (tq.world, tq.rig, tq.opt);
    let h = res.cell;
    let b = world.bounds();
    let nx = ((b[2] - b[0]) / h).ceil().max(1.0) as i64;
    let ny = ((b[3] - b[1]) / h).ceil().max(1.0) as i64;
    let dtheta = std::f64::consts::TAU / HEADINGS as f64;
    let nphi = (2.0 * rig.phi_max / PHI_BIN).ceil() as i64 + 2;
    let step = (1.5 * h).max(0.5);
    let gear_cost = opt.cusp_penalty + step;
    let prims = primitives();
    let map = DistanceMap::new(world, [goal.x, goal.y], 0.0, h, opt.margin);
    let heuristic = |q: &TrailerPose| -> f64 {
        let d = map.lower_bound([q.x, q.y]);
        let dth = wrap_angle(q.theta - goal.theta);
        d.hypot(dth)
    };
    let near = 2.0 * (rig.robot.l_r() + rig.robot.l_t()) + 4.0;
    let key = |q: &TrailerPose| -> i64 {
        let i = ((q.x - b[0]) / h).floor() as i64;
        let j = ((q.y - b[1]) / h).floor() as i64;
        let t =
            ((q.theta.rem_euclid(std::f64::consts::TAU) / dtheta).round() as i64) % HEADINGS as i64;
        let p = (wrap_angle(q.phi) / PHI_BIN).round() as i64 + nphi / 2;
        ((p * HEADINGS as i64 + t) * (ny + 2) + j + 1) * (nx + 2) + i + 1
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
    open.push(WEIGHT * heuristic(&start), 0);
    let mut out = Outcome::default();
    while let Some((_, ni)) = open.pop() {
        if nodes[ni].closed {
            continue;
        }
        let (q, g) = (nodes[ni].q, nodes[ni].g);
        if cells.get(&key(&q)) != Some(&(ni as u32)) {
            continue;
        }
        nodes[ni].closed = true;
        out.closed += 1;
        if out.closed > budget {
            return Err(Error::NoPath {
                reason: format!(
                    "hybrid A*: expansion budget of {budget} spent at resolution {h:.3} m ({} states closed, {} exact steering calls)",
                    out.closed, out.steer_calls
                ),
            });
        }
        if tq.deadline.expired() {
            return Err(Error::NoPath {
                reason: format!(
                    "time limit reached before a first feasible path (hybrid A*, {} states closed)",
                    out.closed
                ),
            });
        }
        let hq = heuristic(&q);
        if out.analytic < ANALYTIC_CAP
            && (out.closed == 1 || (hq <= near && out.closed.is_multiple_of(ANALYTIC_EVERY)))
        {
            out.analytic += 1;
            out.steer_calls += 1;
            if let Some(bridge) = quick_steer(world, &rig, opt.margin, &q, &goal, tq.deadline) {
                let mut groups = vec![bridge];
                let mut k = ni;
                while nodes[k].parent != u32::MAX {
                    let (u1, u2) = prims[nodes[k].prim as usize];
                    groups.push(vec![Motion::Constant {
                        u1,
                        u2,
                        duration: step,
                    }]);
                    k = nodes[k].parent as usize;
                }
                groups.reverse();
                return Ok((groups, out));
            }
        }
        let last = (nodes[ni].prim != u8::MAX).then(|| prims[nodes[ni].prim as usize].0 > 0.0);
        for (pi, &(u1, u2)) in prims.iter().enumerate() {
            let q1 = primitive_pose(&rig.robot, &q, u1, u2, step);
            let k1 = key(&q1);
            let existing = cells.get(&k1).copied();
            if let Some(e) = existing
                && nodes[e as usize].closed
            {
                continue;
            }
            let g1 = g
                + step
                + if last.is_some_and(|f| f != (u1 > 0.0)) {
                    gear_cost
                } else {
                    0.0
                };
            if let Some(e) = existing
                && nodes[e as usize].g <= g1
            {
                continue;
            }
            let h1 = heuristic(&q1);
            if !h1.is_finite() {
                continue;
            }
            let ok = walk(world, &rig, opt.margin, step, 1.0, |t| {
                Some(primitive_pose(&rig.robot, &q, u1, u2, t))
            });
            if ok.is_none() {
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
            open.push(g1 + WEIGHT * h1, idx as usize);
        }
    }
    Err(Error::NoPathAtResolution {
        resolution: h,
        closed: out.closed,
    })
}

/// Hybrid A* by levels ([`super::by_levels`]; `cap`: an expansion budget
/// per level below the level's state count): the groups of motions, and
/// the outcome of the level that found them.
pub(crate) fn plan(
    tq: &TrailerQuery,
    start: TrailerPose,
    goal: TrailerPose,
    cap: Option<usize>,
) -> Result<(Vec<Vec<Motion>>, Outcome), Error> {
    let h = cell_size(tq.world, tq.opt);
    let mut spent = 0;
    super::by_levels(
        h,
        cap,
        |h| states(tq.world, &tq.rig, h),
        |res, budget| {
            let r = search(tq, start, goal, res, budget);
            if let Ok((_, o)) = &r {
                spent += o.steer_calls;
            }
            r
        },
    )
    .map(|(g, mut o)| {
        o.steer_calls = o.steer_calls.max(spent);
        (g, o)
    })
}
