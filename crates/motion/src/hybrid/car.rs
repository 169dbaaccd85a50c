//! Hybrid A* for the car in `(x, y, θ)` (module docs of [`crate::hybrid`]).

use std::collections::HashMap;

use super::field::DistanceMap;
use super::{Outcome, Resolution};
use crate::error::Error;
use crate::open::OpenList;
use crate::options::Options;
use hitch_car::{Gear, Model, Path, Pose, Segment, Steer, reeds_shepp};
use hitch_core::Deadline;
use hitch_world::check::{check_path, check_path_from};
use hitch_world::{Footprint, World};

/// Weight of the heuristic (weighted A*; module docs).
const WEIGHT: f64 = 1.5;

/// Heading bins of the car search (5°).
pub(crate) const HEADINGS: usize = 72;

/// The car's query, as the search sees it.
pub(crate) struct CarQuery<'a> {
    pub(crate) world: &'a World,
    pub(crate) fp: &'a Footprint,
    pub(crate) radius: f64,
    pub(crate) opt: &'a Options,
    pub(crate) deadline: Deadline,
}

/// One search node: a continuous pose, its cost, its parent and the
/// primitive that reached it.
struct Node {
    q: Pose,
    g: f64,
    parent: u32,
    seg: Segment,
    closed: bool,
}

/// The cell size of the first (coarse) level: half the footprint's inner
/// radius, at most 0.5 m, at least 0.05 m, coarsened so the planar grid
/// has at most [`Options::max_cells`] cells (or [`Options::grid`]).
pub(crate) fn cell_size(world: &World, fp: &Footprint, opt: &Options) -> f64 {
    let b = world.bounds();
    let area = (b[2] - b[0]) * (b[3] - b[1]);
    let mut h = opt
        .grid
        .filter(|g| g.is_finite() && *g > 0.0)
        .unwrap_or((0.5 * fp.inner_radius()).clamp(0.05, 0.5));
    let cap = opt.max_cells.max(16) as f64;
    if area / (h * h) > cap {
        h = (area / cap).sqrt();
    }
    h
}

/// Hybrid A* from `start` to `goal` at resolution `res`, at most
/// `budget` expansions: the pieces (primitives, then the analytic
/// expansion, which ends exactly at the goal), or why not.
pub(crate) fn search(
    cq: &CarQuery,
    start: Pose,
    goal: Pose,
    res: Resolution,
    budget: usize,
) -> Result<(Vec<Path>, Outcome), Error> {
    let (world, fp, radius, opt) = (cq.world, cq.fp, cq.radius, cq.opt);
    let h = res.cell;
    let b = world.bounds();
    let nx = ((b[2] - b[0]) / h).ceil().max(1.0) as i64;
    let dtheta = std::f64::consts::TAU / HEADINGS as f64;
    // Long enough to leave the cell, and to turn by at least one bin.
    let step = (1.5 * h).max(radius * dtheta);
    // Search cost of a gear change: the car's cusp penalty, plus one step
    // as a tie-break (the search cost is ≥ the car's, so the heuristic
    // stays a lower bound of it).
    let gear_cost = opt.cusp_penalty + step;
    // The heuristic's holonomic part: the footprint centre's map with the
    // inscribed disk; the rear axle's length is at least the centre's
    // divided by √(1 + d²/R²) (the centre moves at |v|√(1 + d²κ²), |κ| ≤ 1/R).
    let d = fp.center_offset();
    let map = DistanceMap::new(
        world,
        [goal.x + d * goal.theta.cos(), goal.y + d * goal.theta.sin()],
        fp.inner_radius(),
        h,
        opt.margin,
    );
    let centre_factor = (1.0 + (d / radius).powi(2)).sqrt();
    let sweep = fp.outer_radius() + step * centre_factor;
    let mut rs_calls = 0usize;
    let heuristic = |q: Pose, rs_calls: &mut usize| -> f64 {
        let c = [q.x + d * q.theta.cos(), q.y + d * q.theta.sin()];
        let hol = map.lower_bound(c) / centre_factor;
        if !hol.is_finite() {
            return f64::INFINITY;
        }
        *rs_calls += 1;
        let rs = reeds_shepp::distance(q, goal, radius).unwrap_or(0.0);
        hol.max(rs)
    };
    let key = |q: Pose| -> i64 {
        let i = ((q.x - b[0]) / h).floor() as i64;
        let j = ((q.y - b[1]) / h).floor() as i64;
        let t =
            ((q.theta.rem_euclid(std::f64::consts::TAU) / dtheta).round() as i64) % HEADINGS as i64;
        (t * 1_000_003 + j) * (nx + 1) + i
    };
    let prims: Vec<Segment> = [Gear::Forward, Gear::Backward]
        .into_iter()
        .flat_map(|gear| {
            [Steer::Straight, Steer::Left, Steer::Right]
                .into_iter()
                .map(move |steer| Segment {
                    steer,
                    gear,
                    length: step,
                })
        })
        .collect();
    let mut nodes = vec![Node {
        q: start,
        g: 0.0,
        parent: u32::MAX,
        seg: Segment {
            steer: Steer::Straight,
            gear: Gear::Forward,
            length: 0.0,
        },
        closed: false,
    }];
    let h0 = heuristic(start, &mut rs_calls);
    let mut cells: HashMap<i64, u32> = HashMap::new();
    cells.insert(key(start), 0);
    let mut open = OpenList::new();
    open.push(WEIGHT * h0, 0);
    let mut closed = 0usize;
    let mut analytic = 0usize;
    while let Some((_, ni)) = open.pop() {
        if nodes[ni].closed {
            continue;
        }
        let (q, g) = (nodes[ni].q, nodes[ni].g);
        if cells.get(&key(q)) != Some(&(ni as u32)) {
            continue; // replaced by a cheaper node of its cell
        }
        nodes[ni].closed = true;
        closed += 1;
        if closed > budget {
            return Err(Error::NoPath {
                reason: format!(
                    "hybrid A*: expansion budget of {budget} spent at resolution {h:.3} m ({closed} states closed)"
                ),
            });
        }
        if cq.deadline.expired() {
            return Err(Error::NoPath {
                reason: format!(
                    "time limit reached before a first feasible path (hybrid A*, {closed} states closed)"
                ),
            });
        }
        // Analytic expansion: every expansion near the goal, sparser far
        // from it (every 1 + ⌊h/(8·step)⌋ expansions, at most every 16th).
        let hq = heuristic(q, &mut rs_calls);
        let every = 1 + ((hq / (8.0 * step)) as usize).min(15);
        if closed.is_multiple_of(every) || closed == 1 {
            analytic += 1;
            rs_calls += 1;
            if let Ok(p) = reeds_shepp::shortest(q, goal, radius)
                && check_path(world, fp, &p, opt.margin).is_some()
            {
                let mut out = vec![p];
                let mut k = ni;
                while nodes[k].parent != u32::MAX {
                    out.push(Path::from_segments(
                        nodes[nodes[k].parent as usize].q,
                        radius,
                        Model::ReedsShepp,
                        &[nodes[k].seg],
                    ));
                    k = nodes[k].parent as usize;
                }
                out.reverse();
                out.retain(|p| p.length() > 0.0);
                return Ok((
                    out,
                    Outcome {
                        closed,
                        steer_calls: rs_calls,
                        analytic,
                    },
                ));
            }
        }
        let last_gear = (nodes[ni].parent != u32::MAX).then_some(nodes[ni].seg.gear);
        // The clearance at `q`, the first sample of every primitive's walk,
        // evaluated once for all of them (when one needs a walk).
        let c = [q.x + d * q.theta.cos(), q.y + d * q.theta.sin()];
        let walk = map.clearance_bound(c) < sweep + opt.margin;
        let mut c0: Option<f64> = None;
        for seg in &prims {
            let q1 = seg.end(q, radius);
            let k1 = key(q1);
            let existing = cells.get(&k1).copied();
            if let Some(e) = existing
                && nodes[e as usize].closed
            {
                continue;
            }
            let g1 = g
                + step
                + if last_gear.is_some_and(|l| l != seg.gear) {
                    gear_cost
                } else {
                    0.0
                };
            if let Some(e) = existing
                && nodes[e as usize].g <= g1
            {
                continue;
            }
            // The holonomic bound first (a look-up): a cell the footprint's
            // disk cannot leave for the goal is dropped unchecked.
            let c1 = [q1.x + d * q1.theta.cos(), q1.y + d * q1.theta.sin()];
            let hol = map.lower_bound(c1) / centre_factor;
            if !hol.is_finite() {
                continue;
            }
            // Every body point stays within `outer + step·√(1 + d²/R²)` of
            // the centre at `q` along the primitive: where the obstacles are
            // farther than that plus the margin, every sample of
            // `check_path` would pass; elsewhere it is run.
            if walk {
                let c = *c0.get_or_insert_with(|| start_clearance(world, fp, q, opt.margin));
                let piece = Path::from_segments(q, radius, Model::ReedsShepp, &[*seg]);
                if check_path_from(world, fp, &piece, opt.margin, Some(c)).is_none() {
                    continue;
                }
            }
            rs_calls += 1;
            let h1 = hol.max(reeds_shepp::distance(q1, goal, radius).unwrap_or(0.0));
            let idx = nodes.len() as u32;
            nodes.push(Node {
                q: q1,
                g: g1,
                parent: ni as u32,
                seg: *seg,
                closed: false,
            });
            cells.insert(k1, idx);
            open.push(g1 + WEIGHT * h1, idx as usize);
        }
    }
    Err(Error::NoPathAtResolution {
        resolution: h,
        closed,
    })
}

/// The clearance of the footprint at `q` as [`check_path`] takes its
/// first sample: the distance field's bound where it reaches the margin
/// (worlds of many obstacles), else the exact clearance.
fn start_clearance(world: &World, fp: &Footprint, q: Pose, margin: f64) -> f64 {
    if world.prefers_field() {
        let lb = world.clearance_lower_bound(fp, q);
        if lb >= margin {
            return lb;
        }
    }
    world.clearance(fp, q)
}

/// `true` when the footprint's inscribed disk cannot reach the goal
/// (`+∞` holonomic bound at the start on the finest level's map): the
/// map blocks only cells no point of which can hold the disk's centre
/// ([`crate::hybrid`], "The heuristic"), so no path exists at all.
pub(crate) fn disk_sealed(cq: &CarQuery, start: Pose, goal: Pose) -> bool {
    let (fp, d) = (cq.fp, cq.fp.center_offset());
    let h = 0.5 * cell_size(cq.world, fp, cq.opt);
    let map = DistanceMap::new(
        cq.world,
        [goal.x + d * goal.theta.cos(), goal.y + d * goal.theta.sin()],
        fp.inner_radius(),
        h,
        cq.opt.margin,
    );
    map.lower_bound([
        start.x + d * start.theta.cos(),
        start.y + d * start.theta.sin(),
    ])
    .is_infinite()
}

/// Hybrid A* by levels ([`super::by_levels`]; `cap`: an expansion budget
/// per level below the level's state count): the pieces and the
/// Reeds–Shepp evaluations made.
pub(crate) fn plan(
    cq: &CarQuery,
    start: Pose,
    goal: Pose,
    cap: Option<usize>,
) -> Result<(Vec<Path>, usize), Error> {
    let b = cq.world.bounds();
    let area = (b[2] - b[0]) * (b[3] - b[1]);
    let h = cell_size(cq.world, cq.fp, cq.opt);
    let mut calls = 0;
    let got = super::by_levels(
        h,
        cap,
        |h| ((area / (h * h)).ceil() as usize + 1).saturating_mul(HEADINGS),
        |res, budget| {
            let r = search(cq, start, goal, res, budget);
            if let Ok((_, o)) = &r {
                calls += o.steer_calls;
            }
            r
        },
    )?;
    Ok((got.0, calls))
}
