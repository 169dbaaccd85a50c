//! Hybrid A* for the robot with a trailer in `(x, y, θ, φ)` (module docs
//! of [`crate::hybrid`]).

use std::collections::HashMap;

use super::field::DistanceMap;
use super::{Outcome, Resolution};
use crate::error::Error;
use crate::open::OpenList;
use crate::options::Options;
use crate::trailer::rig::BodyGap;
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
const WEIGHT: f64 = 2.5;
/// Far from the goal (module docs) the analytic expansion is tried on the
/// start and then once the closed count reaches `FAR_FIRST · 2^k`, `k =
/// 0, 1, …`: a logarithmic number of attempts. On the families a far
/// attempt (6–11 m, large `Δθ`, `Δφ`) almost never succeeds where the
/// way is not open, and a failed exact steering call costs as much as
/// hundreds of expansions (`crates/motion/RESULTS.md`).
const FAR_FIRST: usize = 256;
/// A node is *near* the goal when its gap is within this many times
/// RRT-Connect's bridge gate ([`crate::trailer::rrt`]: `|Δp| ≤ 1.5 m`,
/// `|Δθ| ≤ 0.25`, `|Δφ| ≤ 0.15`, where exact steering is short and
/// cheap). Near nodes get the analytic expansion on a schedule of their
/// own: after the `n`-th failed near attempt the next waits `n`
/// expansions.
const NEAR_GATE: f64 = 2.0;
/// The analytic expansion is tried only where the holonomic distance map
/// says the way to the goal is nearly straight: its bound at most
/// `DETOUR × straight + DETOUR_SLACK` metres, for the robot's reference
/// point and for the trailer's axle (exact steering knows no obstacles;
/// the same gate as the trailer planner's direct stage).
const DETOUR: f64 = 1.1;
/// See [`DETOUR`] (metres).
const DETOUR_SLACK: f64 = 1.0;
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
    /// The clearances at `q` ([`fast_clearances`]), where the walks of
    /// its primitives start.
    clear: [f64; 4],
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

/// The radius of the largest disk about a body's frame (the robot's
/// reference point, the trailer's axle) inside the body: `min(w/2, r,
/// ℓ − r)` for a rectangle, the radius for a disk.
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
    backward: bool,
) -> Result<(Vec<Vec<Motion>>, Outcome), Error> {
    let (world, rig, opt) = (tq.world, tq.rig, tq.opt);
    // Backward: the tree grows from the goal (the root) and its analytic
    // expansions steer from the start (the target) to its nodes.
    let (start, goal) = if backward {
        (goal, start)
    } else {
        (start, goal)
    };
    let h = res.cell;
    let b = world.bounds();
    let nx = ((b[2] - b[0]) / h).ceil().max(1.0) as i64;
    let ny = ((b[3] - b[1]) / h).ceil().max(1.0) as i64;
    let dtheta = std::f64::consts::TAU / HEADINGS as f64;
    let nphi = (2.0 * rig.phi_max / PHI_BIN).ceil() as i64 + 2;
    let step = (1.5 * h).max(0.5);
    let gear_cost = opt.cusp_penalty + step;
    let prims = primitives();
    let reach = (Cover::of(&rig.body), Cover::of(&rig.trailer));
    let reach = &reach;
    let gap = BodyGap::new(&rig);
    let map = DistanceMap::new(
        world,
        [goal.x, goal.y],
        frame_disk(&rig.body),
        h,
        opt.margin,
    );
    let (_, goal_axle) = rig.poses(&goal);
    let axle_map = DistanceMap::new(
        world,
        [goal_axle.x, goal_axle.y],
        frame_disk(&rig.trailer),
        h,
        opt.margin,
    );
    let (l_r, l_t) = (rig.robot.l_r(), rig.robot.l_t());
    let heuristic = |q: &TrailerPose| -> f64 {
        let d = map.lower_bound([q.x, q.y]);
        let robot = d.hypot(wrap_angle(q.theta - goal.theta));
        let (_, axle) = rig.poses(q);
        let da = axle_map.lower_bound([axle.x, axle.y]);
        let trailer = da.hypot(l_t * wrap_angle(axle.theta - goal_axle.theta)) / l_r.max(1.0);
        robot.max(trailer)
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
        clear: fast_clearances(world, &rig, &map, gap.as_ref(), reach, &start, opt.margin),
    }];
    let mut cells: HashMap<i64, u32> = HashMap::new();
    cells.insert(key(&start), 0);
    let mut open = OpenList::new();
    open.push(WEIGHT * heuristic(&start), 0);
    let mut out = Outcome::default();
    // The count schedules of the analytic expansion: the closed counts
    // before which no far (no near) attempt is made, and the failed near
    // attempts so far.
    let (mut next_far, mut next_near, mut near_failed) = (FAR_FIRST, 0usize, 0usize);
    let straight_way = |q: &TrailerPose| -> bool {
        let (_, axle) = rig.poses(q);
        let d_r = (goal.x - q.x).hypot(goal.y - q.y);
        let d_t = (goal_axle.x - axle.x).hypot(goal_axle.y - axle.y);
        map.lower_bound([q.x, q.y]) <= DETOUR * d_r + DETOUR_SLACK
            && axle_map.lower_bound([axle.x, axle.y]) <= DETOUR * d_t + DETOUR_SLACK
    };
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
        let small_gap = (q.x - goal.x).hypot(q.y - goal.y)
            <= NEAR_GATE * crate::trailer::rrt::GATE_XY
            && wrap_angle(q.theta - goal.theta).abs()
                <= NEAR_GATE * crate::trailer::rrt::GATE_THETA
            && wrap_angle(q.phi - goal.phi).abs() <= NEAR_GATE * crate::trailer::rrt::GATE_PHI;
        let far_turn = out.closed == 1 || (hq <= near && out.closed >= next_far);
        let near_turn = small_gap && out.closed >= next_near;
        if out.analytic < ANALYTIC_CAP && (near_turn || far_turn) && straight_way(&q) {
            out.analytic += 1;
            out.steer_calls += 1;
            let (from, to) = if backward { (goal, q) } else { (q, goal) };
            // Not screened (`quick_steer_screened`): an analytic expansion
            // ends the search, and on the parking families the screen
            // refused bridges from the start that refine clear (paths up
            // to 1.6 × the cost).
            let bridge = quick_steer(world, &rig, opt.margin, &from, &to, tq.deadline);
            if let Some(bridge) = bridge {
                // The primitives from the node back to the root; driven
                // backwards (`−u` inverts the flow of `u`) after the
                // bridge when the tree grew from the goal.
                let sign = if backward { -1.0 } else { 1.0 };
                let mut groups = vec![bridge];
                let mut k = ni;
                while nodes[k].parent != u32::MAX {
                    let (u1, u2) = prims[nodes[k].prim as usize];
                    groups.push(vec![Motion::Constant {
                        u1: sign * u1,
                        u2: sign * u2,
                        duration: step,
                    }]);
                    k = nodes[k].parent as usize;
                }
                if !backward {
                    groups.reverse();
                }
                return Ok((groups, out));
            }
            if near_turn {
                near_failed += 1;
                next_near = out.closed + near_failed;
            } else if out.closed > 1 {
                next_far *= 2;
            }
        }
        let last = (nodes[ni].prim != u8::MAX).then(|| prims[nodes[ni].prim as usize].0 > 0.0);
        for (pi, &(u1, u2)) in prims.iter().enumerate() {
            // Past the limit the expansion stops; the next pop reports it.
            if tq.deadline.expired() {
                break;
            }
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
            // The end first: a jackknifed or colliding end is refused
            // without the walk (the joint limit costs no world query).
            if rig.phi_max - wrap_angle(q1.phi).abs() < opt.margin {
                continue;
            }
            let end = fast_clearances(world, &rig, &map, gap.as_ref(), reach, &q1, opt.margin);
            if end.iter().any(|c| c.is_nan() || *c < opt.margin) {
                continue;
            }
            let walk = |t| primitive_pose(&rig.robot, &q, u1, u2, t);
            let fast = Fast {
                world,
                rig: &rig,
                map: &map,
                gap: gap.as_ref(),
                margin: opt.margin,
            };
            if !fast_walk(&fast, step, tq.deadline, walk, nodes[ni].clear, end) {
                continue;
            }
            let idx = nodes.len() as u32;
            nodes.push(Node {
                q: q1,
                g: g1,
                parent: ni as u32,
                prim: pi as u8,
                closed: false,
                clear: end,
            });
            cells.insert(k1, idx);
            open.push(g1 + WEIGHT * h1, idx as usize);
        }
    }
    // An expansion cut short by the limit proves nothing (else the next
    // level started, distance maps and all, after the limit).
    if tq.deadline.expired() {
        return Err(Error::NoPath {
            reason: format!(
                "time limit reached before a first feasible path (hybrid A*, {} states closed)",
                out.closed
            ),
        });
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
    // The tree grows from the tighter end (the smaller body clearance;
    // ties: the start), so that the analytic expansion, which knows no
    // obstacles, steers towards the open one.
    let tight = |q: &TrailerPose| {
        let c = tq.rig.clearances(tq.world, q);
        c[0].min(c[1])
    };
    let backward = tight(&goal) < tight(&start);
    let mut spent = 0;
    super::by_levels(
        h,
        cap,
        |h| states(tq.world, &tq.rig, h),
        |res, budget| {
            let r = search(tq, start, goal, res, budget, backward);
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

/// Disks covering a body: centres on its axis at `offsets` (metres ahead
/// of its frame), each of radius `r`. A rectangle `ℓ × w` is cut across
/// its axis into `k = ⌈2ℓ/w⌉` (at most [`COVER_MAX`]) slabs of length
/// `s = ℓ/k`; each slab lies in the disk of radius `√((s/2)² + (w/2)²)`
/// about its centre (`r` exceeds `w/2` by at most 12 %). A disk body is
/// its own cover.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cover {
    offsets: [f64; COVER_MAX],
    n: usize,
    r: f64,
}

/// Most disks of a [`Cover`].
const COVER_MAX: usize = 16;

impl Cover {
    fn of(f: &hitch_world::Footprint) -> Cover {
        let mut offsets = [0.0; COVER_MAX];
        match *f {
            hitch_world::Footprint::Rectangle {
                length,
                width,
                rear_overhang,
            } => {
                let k = if width > 0.0 {
                    ((2.0 * length / width).ceil() as usize).clamp(1, COVER_MAX)
                } else {
                    COVER_MAX
                };
                let s = length / k as f64;
                for (i, o) in offsets.iter_mut().take(k).enumerate() {
                    *o = -rear_overhang + (i as f64 + 0.5) * s;
                }
                Cover {
                    offsets,
                    n: k,
                    // An allowance for the rounding of the centres.
                    r: (0.5 * s).hypot(0.5 * width) * (1.0 + 1e-12) + 1e-12,
                }
            }
            hitch_world::Footprint::Disk { .. } => Cover {
                offsets,
                n: 1,
                r: within(f),
            },
        }
    }

    /// A lower bound of the body's clearance at `pose` from the map's
    /// bound at each disk's centre; `None` as soon as one falls below
    /// `floor`.
    fn bound(&self, map: &DistanceMap, pose: hitch_car::Pose, floor: f64) -> Option<f64> {
        let (sn, cs) = pose.theta.sin_cos();
        let mut c = f64::INFINITY;
        for &o in &self.offsets[..self.n] {
            let v = map.clearance_bound([pose.x + o * cs, pose.y + o * sn]) - self.r;
            if v.is_nan() || v < floor {
                return None;
            }
            c = c.min(v);
        }
        Some(c)
    }
}

/// A lower bound of a body's clearance at `pose`, exact where it matters:
/// the map's bound over the body's disk cover ([`Cover`]: every point of
/// the body is within `r` of a disk's centre) when that keeps the margin;
/// else, in a world of many obstacles ([`World::prefers_field`]), the
/// distance field's bound ([`World::clearance_lower_bound`], a few dozen
/// look-ups whatever the number of obstacles) when that keeps it; else
/// the exact clearance. So the answer is `≥ margin` exactly when the
/// exact clearance is, and the cost per pose does not grow with the map.
fn body_clearance(
    world: &World,
    map: &DistanceMap,
    body: &hitch_world::Footprint,
    cover: &Cover,
    pose: hitch_car::Pose,
    margin: f64,
) -> f64 {
    if let Some(c) = cover.bound(map, pose, margin) {
        return c;
    }
    if world.prefers_field() {
        let c = world.clearance_lower_bound(body, pose);
        if c >= margin {
            return c;
        }
    }
    world.clearance(body, pose)
}

/// The clearances of [`Rig::clearances`] at `q` with each body's world
/// clearance from [`body_clearance`]: every value is `≥ margin` exactly
/// when the exact one is. The robot–trailer distance likewise comes from
/// `gap`'s table ([`BodyGap`], a function of `φ` alone) when that keeps
/// the margin, else it is exact. The joint limit and that distance are
/// evaluated first, then the robot's body, then the trailer's; once one
/// is below the margin the rest are 0 (not evaluated: every caller
/// refuses a pose with any value below the margin).
fn fast_clearances(
    world: &World,
    rig: &Rig,
    map: &DistanceMap,
    gap: Option<&BodyGap>,
    reach: &(Cover, Cover),
    q: &TrailerPose,
    margin: f64,
) -> [f64; 4] {
    // The cheap ones first; once one is below the margin the pose is
    // refused whatever the others, which are not evaluated (0).
    let cj = rig.phi_max - wrap_angle(q.phi).abs();
    if cj.is_nan() || cj < margin {
        return [0.0, 0.0, cj, 0.0];
    }
    let cs = match gap.map(|g| g.lower_bound(q.phi)) {
        Some(c) if c >= margin => c,
        _ => rig.clearances_gap(q),
    };
    if cs.is_nan() || cs < margin {
        return [0.0, 0.0, cj, cs];
    }
    let (pr, pt) = rig.poses(q);
    let cr = body_clearance(world, map, &rig.body, &reach.0, pr, margin);
    if cr.is_nan() || cr < margin {
        return [cr, 0.0, cj, cs];
    }
    let ct = body_clearance(world, map, &rig.trailer, &reach.1, pt, margin);
    [cr, ct, cj, cs]
}

/// What [`fast_walk`] evaluates clearances with.
struct Fast<'a> {
    world: &'a World,
    rig: &'a Rig,
    map: &'a DistanceMap,
    gap: Option<&'a BodyGap>,
    margin: f64,
}

/// Every point of a body is within `outer + |d|` of its frame (a disk's
/// `reach` is 0: it ignores rotation-invariant points).
fn within(f: &hitch_world::Footprint) -> f64 {
    f.reach().max(f.outer_radius() + f.center_offset().abs())
}

/// The certified walk of [`crate::trailer::check_motion`] over one
/// primitive of unit speed (the same steps `δ = min (c − m/2)/K`, the same
/// rejection of a sample with a clearance `< m`), with each body's world
/// clearance from [`body_clearance`] (a lower bound, exact where it is
/// below the margin); `start` and `end` hold the clearances at `t = 0`
/// (the expanded node's, evaluated once when it was reached) and at
/// `t = duration`, already evaluated by the caller. A sample's clearances
/// keep every pose within `δ` of it, before or after, at half the margin,
/// so the walk goes forward from the start until its steps reach the
/// end's `δ`. The joint limit is exact; the robot–trailer distance comes
/// from [`BodyGap`] where that keeps the margin. A lower bound only shortens the steps
/// (the final path is certified again by [`crate::trailer::check_motion`]).
/// Past `deadline` the walk refuses (the search then reports the time
/// limit).
fn fast_walk(
    fast: &Fast,
    duration: f64,
    deadline: Deadline,
    pose_at: impl Fn(f64) -> TrailerPose,
    start: [f64; 4],
    end: [f64; 4],
) -> bool {
    let (rig, margin) = (fast.rig, fast.margin);
    let (k_r, k_t, k_phi) = rig.speed_bounds();
    let ks = [k_r, k_t, k_phi, k_r + k_t];
    let reach = &(Cover::of(&rig.body), Cover::of(&rig.trailer));
    let bad = |c: &[f64; 4]| c.iter().any(|v| v.is_nan() || *v < margin);
    // The time over which a sample's clearances keep half the margin.
    let ball = |c: &[f64; 4]| {
        c.iter().zip(ks).fold(f64::INFINITY, |d, (ci, ki)| {
            d.min((ci - 0.5 * margin) / ki * (1.0 - 1e-9))
        })
    };
    if bad(&start) || bad(&end) {
        return false;
    }
    // The end's ball covers `[duration − ball(end), duration]`: the walk
    // from the start stops where its balls reach that.
    let covered = duration - ball(&end);
    let (mut t, mut c) = (0.0, start);
    loop {
        let delta = ball(&c);
        if t + delta >= covered {
            return true;
        }
        t += delta;
        if deadline.expired() {
            return false;
        }
        c = fast_clearances(
            fast.world,
            rig,
            fast.map,
            fast.gap,
            reach,
            &pose_at(t),
            margin,
        );
        if bad(&c) {
            return false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_core::Rng;

    fn rig_of(file: &str) -> (hitch_world::Scenario, Rig) {
        let sc = hitch_world::Scenario::from_file(format!("../../scenarios/families/{file}"))
            .expect("a committed scenario");
        let rig = Rig::of(&sc.vehicle).expect("a vehicle").expect("a trailer");
        (sc, rig)
    }

    /// The disk cover's bound never exceeds the exact clearance of the
    /// body (hitch-world's), at random poses of both bodies in a corridor
    /// and a clutter world, and is tight to within the cover's and the
    /// map's slack where the body is clear.
    #[test]
    fn cover_bound_is_below_the_exact_clearance() {
        for file in [
            "corridor/corridor-005-trailer-turnaround.toml",
            "clutter/clutter-023-trailer-clutter.toml",
        ] {
            let (sc, rig) = rig_of(file);
            let world = &sc.world;
            let b = world.bounds();
            let h = 0.2;
            let map = DistanceMap::new(world, [b[0] + 1.0, b[1] + 1.0], 0.1, h, 0.02);
            let mut rng = Rng::new(5);
            let (mut bounded, mut clear) = (0, 0);
            for body in [rig.body, rig.trailer] {
                let cover = Cover::of(&body);
                for _ in 0..3000 {
                    let pose = hitch_car::Pose::new(
                        rng.uniform(b[0], b[2]),
                        rng.uniform(b[1], b[3]),
                        rng.uniform(-3.2, 3.2),
                    );
                    let exact = world.clearance(&body, pose);
                    let c = cover.bound(&map, pose, f64::NEG_INFINITY);
                    let c = c.expect("no floor: always a bound");
                    assert!(c <= exact + 1e-12, "{file}: bound {c} > exact {exact}");
                    if exact >= 0.4 {
                        clear += 1;
                        if c >= 0.02 {
                            bounded += 1;
                        }
                    }
                }
            }
            // Where a body keeps 0.4 m, the bound keeps the margin mostly.
            assert!(
                2 * bounded >= clear && clear > 50,
                "{file}: the bound keeps the margin at {bounded} of {clear} clear poses"
            );
        }
    }

    /// The robot–trailer distance table's bound never exceeds the exact
    /// distance of the two bodies' polygons (at random full poses, the
    /// table being built at the origin) and is within its Lipschitz slack
    /// (`r·step/2`, under 3 cm for these rigs) of it.
    #[test]
    fn body_gap_is_a_tight_lower_bound() {
        for file in [
            "corridor/corridor-005-trailer-turnaround.toml",
            "clutter/clutter-023-trailer-clutter.toml",
            "dock/dock-001-trailer-side.toml",
        ] {
            let (_, rig) = rig_of(file);
            let gap = BodyGap::new(&rig).expect("rectangles");
            let mut rng = Rng::new(9);
            for _ in 0..2000 {
                let q = TrailerPose::new(
                    rng.uniform(-50.0, 50.0),
                    rng.uniform(-50.0, 50.0),
                    rng.uniform(-7.0, 7.0),
                    rng.uniform(-rig.phi_max, rig.phi_max),
                );
                let exact = rig.clearances_gap(&q);
                let c = gap.lower_bound(q.phi);
                assert!(c <= exact + 1e-12, "{file}: {c} > {exact} at {q:?}");
                assert!(c >= exact - 0.03, "{file}: {c} far below {exact} at {q:?}");
            }
            let outside = gap.lower_bound(rig.phi_max + 0.1);
            assert!(
                outside.is_infinite() && outside < 0.0,
                "outside the table: no bound"
            );
        }
    }
}
