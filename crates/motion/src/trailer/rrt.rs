//! RRT-Connect (Kuffner & LaValle 2000) for the robot with a trailer, the
//! sampling-based method of [`super::TrailerMethod::RrtConnect`] (module
//! docs of [`crate::trailer`], "RRT-Connect").
//!
//! The configuration space is `(x, y, θ, φ)` with the joint limit
//! `|φ| ≤ φ_max`, the bodies and the robot–trailer distance as obstacles
//! ([`super::Rig::clearances`]). Two trees grow from the start and from the
//! goal by short closed-form primitives of the true system
//! ([`super::primitive_pose`]), each certified by the no-tunnelling walk;
//! the trees are joined by the first stage of hitch's exact steering
//! (`quick_steer`, end error `ε ≤ 1e-9`, certified) once a node of
//! one tree is close to a node of the other.

use std::collections::HashSet;

use super::certify::walk;
use super::ctx::Ctx;
use super::lattice::key;
use super::motion::{Motion, MotionLaw, SteerCall, primitive_pose, simulate};
use super::rig::Rig;
use super::steer::quick_steer;
use crate::error::Error;
use hitch_core::Rng;
use hitch_trailer::{TrailerPose, wrap_angle};

/// Control time of one extension (a constant unit-speed control).
pub(crate) const RRT_STEP: f64 = 1.0;

/// Iteration cap of RRT-Connect when run alone
/// ([`super::TrailerMethod::RrtConnect`]).
pub(crate) const RRT_ITERATIONS: usize = 20_000;

/// Iteration cap of RRT-Connect in [`super::TrailerMethod::Auto`]
/// (after Laumond's scheme and direct steering, before the lattice).
pub(crate) const AUTO_ITERATIONS: usize = 4_000;

/// Shortcut draws of an RRT-Connect path, per
/// [`crate::Options::trailer_shortcuts`].
pub(crate) const SHORTCUT_FACTOR: usize = 4;

/// Controls tried per extension (the nearest to the target first).
pub(crate) const EXTEND_TRIES: usize = 6;

/// Extensions of the other tree in one connect step.
pub(crate) const CONNECT_STEPS: usize = 40;

/// Exact steering attempts evaluated together (rayon) per bridge.
pub(crate) const BRIDGE_BATCH: usize = 4;

/// Cap on exact steering attempts between the trees.
pub(crate) const MAX_BRIDGES: usize = 600;

/// Gate for a bridge of exact steering: `|Δp| ≤ GATE_XY` (metres),
/// `|Δθ| ≤ GATE_THETA`, `|Δφ| ≤ GATE_PHI` (radians).
pub(crate) const GATE_XY: f64 = 1.5;
pub(crate) const GATE_THETA: f64 = 0.25;
pub(crate) const GATE_PHI: f64 = 0.15;

/// Steering angles `a` of the extension controls `u = (±cos a, sin a)`.
pub(crate) const ANGLES: [f64; 7] = [0.0, 0.25, -0.25, 0.5, -0.5, 0.8, -0.8];

/// The nearest-neighbour metric (module docs of [`crate::trailer`]):
/// `d² = Δx² + Δy² + (w_θ Δθ)² + (w_φ Δφ)²`, angles mod 2π.
#[derive(Debug, Clone, Copy)]
pub struct Metric {
    /// Metres per radian of heading: the least turning radius of the
    /// extension controls, `1/tan 0.8` (the arc length that turns by `Δθ`).
    pub w_theta: f64,
    /// Metres per radian of joint angle: `l_t` (the trailer's axle moves
    /// by `l_t Δφ`; `φ` relaxes over a length `l_t` of travel).
    pub w_phi: f64,
}

impl Metric {
    /// The metric of `rig`.
    pub fn of(rig: &Rig) -> Metric {
        Metric {
            w_theta: 1.0 / ANGLES[5].tan(),
            w_phi: rig.robot.l_t(),
        }
    }

    /// `d(a, b)`.
    pub fn dist(&self, a: &TrailerPose, b: &TrailerPose) -> f64 {
        let (dx, dy) = (a.x - b.x, a.y - b.y);
        let dt = self.w_theta * wrap_angle(a.theta - b.theta);
        let dp = self.w_phi * wrap_angle(a.phi - b.phi);
        (dx * dx + dy * dy + dt * dt + dp * dp).sqrt()
    }
}

/// `true` when exact steering between `a` and `b` is worth a try (short
/// and cheap for gaps small in `θ` and in `φ`, the fourth-order
/// direction).
pub(crate) fn gated(a: &TrailerPose, b: &TrailerPose) -> bool {
    (a.x - b.x).hypot(a.y - b.y) <= GATE_XY
        && wrap_angle(a.theta - b.theta).abs() <= GATE_THETA
        && wrap_angle(a.phi - b.phi).abs() <= GATE_PHI
}

pub(crate) struct RNode {
    pub(crate) q: TrailerPose,
    pub(crate) parent: usize,
    /// Control applied from the parent for [`RRT_STEP`] (`(0, 0)` at the
    /// root).
    pub(crate) u: (f64, f64),
}

pub(crate) struct RTree {
    pub(crate) nodes: Vec<RNode>,
    pub(crate) cells: HashSet<(i64, i64, i64, i64)>,
}

impl RTree {
    pub(crate) fn new(root: TrailerPose) -> RTree {
        let mut cells = HashSet::new();
        cells.insert(key(&root));
        RTree {
            nodes: vec![RNode {
                q: root,
                parent: usize::MAX,
                u: (0.0, 0.0),
            }],
            cells,
        }
    }

    /// Nearest node (ties: the lower index).
    pub(crate) fn nearest(&self, metric: &Metric, q: &TrailerPose) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, n) in self.nodes.iter().enumerate() {
            let d = metric.dist(&n.q, q);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    /// The controls from the root to node `k`, in order.
    pub(crate) fn chain(&self, mut k: usize) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        while k != 0 && k < self.nodes.len() {
            out.push(self.nodes[k].u);
            k = self.nodes[k].parent;
        }
        out.reverse();
        out
    }
}

/// The two trees and what they share.
pub(crate) struct Rrt<'c, 'a> {
    pub(crate) cx: &'c mut Ctx<'a>,
    pub(crate) metric: Metric,
    pub(crate) controls: Vec<(f64, f64)>,
    pub(crate) trees: [RTree; 2],
    pub(crate) tried: HashSet<(usize, usize)>,
    pub(crate) bridges: usize,
}

impl Rrt<'_, '_> {
    /// Extends tree `t` from node `from` towards `target`: of the
    /// [`EXTEND_TRIES`] extension controls whose ends are nearest to the
    /// target (metric; ties by index), the first whose end lies in a new
    /// cell of the tree (`0.4 m × 5° × 0.1 rad`, as the lattice's) and
    /// whose motion the walk certifies.
    fn extend(&mut self, t: usize, from: usize, target: &TrailerPose) -> Option<usize> {
        let (rig, world, margin) = (self.cx.rig, self.cx.world, self.cx.opt.margin);
        let q = self.trees[t].nodes[from].q;
        let mut cands: Vec<(f64, usize, TrailerPose)> = self
            .controls
            .iter()
            .enumerate()
            .map(|(i, &(u1, u2))| {
                let e = primitive_pose(&rig.robot, &q, u1, u2, RRT_STEP);
                (self.metric.dist(&e, target), i, e)
            })
            .collect();
        cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (_, i, e) in cands.into_iter().take(EXTEND_TRIES) {
            // The end first (cheap): most blocked controls end blocked.
            if self.trees[t].cells.contains(&key(&e))
                || rig
                    .clearances(world, &e)
                    .iter()
                    .any(|c| c.is_nan() || *c < margin)
            {
                continue;
            }
            let (u1, u2) = self.controls[i];
            let free = walk(world, &rig, margin, RRT_STEP, 1.0, |s| {
                Some(primitive_pose(&rig.robot, &q, u1, u2, s))
            });
            if free.is_none() {
                continue;
            }
            let tree = &mut self.trees[t];
            tree.cells.insert(key(&e));
            tree.nodes.push(RNode {
                q: e,
                parent: from,
                u: (u1, u2),
            });
            return Some(tree.nodes.len() - 1);
        }
        None
    }

    /// Tries to join node `k` of tree `t` to the other tree by exact
    /// steering: the other tree's nodes within the gate, nearest first (by
    /// the metric, ties by index), not tried before, at most
    /// [`BRIDGE_BATCH`] steered in parallel; the first certified in that
    /// order wins (independent of the number of threads). Returns the
    /// start-tree node, the goal-tree node and the bridge.
    fn bridge(&mut self, t: usize, k: usize) -> Option<(usize, usize, Vec<Motion>)> {
        use rayon::prelude::*;
        if self.bridges >= MAX_BRIDGES {
            return None;
        }
        let q = self.trees[t].nodes[k].q;
        let o = 1 - t;
        let mut near: Vec<(f64, usize)> = self.trees[o]
            .nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| gated(&n.q, &q))
            .map(|(i, n)| (self.metric.dist(&n.q, &q), i))
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let pairs: Vec<(usize, usize)> = near
            .into_iter()
            .map(|(_, i)| if t == 0 { (k, i) } else { (i, k) })
            .filter(|p| !self.tried.contains(p))
            .take(BRIDGE_BATCH.min(MAX_BRIDGES - self.bridges))
            .collect();
        if pairs.is_empty() {
            return None;
        }
        self.bridges += pairs.len();
        self.cx.calls += pairs.len();
        self.tried.extend(pairs.iter().copied());
        let (world, rig, margin) = (self.cx.world, self.cx.rig, self.cx.opt.margin);
        let deadline = self.cx.deadline();
        let (t0, t1) = (&self.trees[0], &self.trees[1]);
        let got: Vec<Option<Vec<Motion>>> = pairs
            .par_iter()
            .map(|&(a, b)| {
                quick_steer(
                    world,
                    &rig,
                    margin,
                    &t0.nodes[a].q,
                    &t1.nodes[b].q,
                    deadline,
                )
            })
            .collect();
        pairs
            .into_iter()
            .zip(got)
            .find_map(|((a, b), m)| m.map(|m| (a, b, m)))
    }

    /// A configuration drawn uniformly in the bounds, `θ ∈ [0, 2π)`,
    /// `φ ∈ [−φ_max, φ_max]`, with every clearance `≥` the margin (up to
    /// 100 draws; else the last draw).
    fn sample(&self, rng: &mut Rng) -> TrailerPose {
        let b = self.cx.world.bounds();
        let rig = self.cx.rig;
        let mut q = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
        for _ in 0..100 {
            q = TrailerPose::new(
                b[0] + rng.unit() * (b[2] - b[0]),
                b[1] + rng.unit() * (b[3] - b[1]),
                rng.unit() * std::f64::consts::TAU,
                (2.0 * rng.unit() - 1.0) * rig.phi_max,
            );
            if rig
                .clearances(self.cx.world, &q)
                .iter()
                .all(|c| *c >= self.cx.opt.margin)
            {
                break;
            }
        }
        q
    }
}

/// Motion groups of a path found by [`rrt_connect`]: one primitive per
/// group, the bridge as one group.
pub(crate) type Groups = Vec<Vec<Motion>>;

/// RRT-Connect between `start` and `goal` (module docs of
/// [`crate::trailer`]): at most `iterations` iterations; the motion groups
/// from the start to the goal and the number of tree nodes.
pub(crate) fn rrt_connect(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    iterations: usize,
) -> Result<(Groups, usize), Error> {
    let mut controls = Vec::with_capacity(2 * ANGLES.len());
    for s in [1.0, -1.0] {
        for a in ANGLES {
            controls.push((s * a.cos(), a.sin()));
        }
    }
    let mut rng = Rng(cx.opt.seed ^ 0x7272_745f_7472_6c72);
    let metric = Metric::of(&cx.rig);
    let mut r = Rrt {
        cx,
        metric,
        controls,
        trees: [RTree::new(start), RTree::new(goal)],
        tried: HashSet::new(),
        bridges: 0,
    };
    let nodes = |r: &Rrt| r.trees[0].nodes.len() + r.trees[1].nodes.len();
    // The roots may already be close.
    let mut found = r.bridge(0, 0);
    let mut a = 0;
    let mut it = 0;
    while found.is_none() {
        if r.cx.out_of_time() {
            return Err(Error::NoPath {
                reason: format!(
                    "time limit reached before a first feasible path (RRT-Connect, {it} iterations, {} nodes, {} exact steering calls)",
                    nodes(&r),
                    r.cx.calls
                ),
            });
        }
        if it >= iterations {
            return Err(Error::NoPath {
                reason: format!(
                    "RRT-Connect: the trees did not connect in {it} iterations ({} nodes, {} exact steering attempts)",
                    nodes(&r),
                    r.bridges
                ),
            });
        }
        it += 1;
        if it.is_multiple_of(256) {
            r.cx.report("rrt-connect", it as f64 / iterations.max(1) as f64);
        }
        // Goal bias: every tenth draw (on average) is the other root.
        let target = if rng.below(10) == 0 {
            r.trees[1 - a].nodes[0].q
        } else {
            r.sample(&mut rng)
        };
        let n = r.trees[a].nearest(&r.metric, &target);
        if let Some(k) = r.extend(a, n, &target) {
            found = r.bridge(a, k);
            if found.is_none() {
                // Connect: extend the other tree towards the new node while
                // it gets closer, trying a bridge from every node it adds.
                let b = 1 - a;
                let qk = r.trees[a].nodes[k].q;
                let mut m = r.trees[b].nearest(&r.metric, &qk);
                let mut d = r.metric.dist(&r.trees[b].nodes[m].q, &qk);
                for _ in 0..CONNECT_STEPS {
                    if r.cx.out_of_time() {
                        break;
                    }
                    let Some(j) = r.extend(b, m, &qk) else { break };
                    found = r.bridge(b, j);
                    let dj = r.metric.dist(&r.trees[b].nodes[j].q, &qk);
                    if found.is_some() || dj >= d {
                        break;
                    }
                    (m, d) = (j, dj);
                }
            }
        }
        a = 1 - a;
    }
    let Some((ka, kb, bridge)) = found else {
        // The loop ends only with a bridge.
        return Err(Error::NoPath {
            reason: "internal: RRT-Connect ended without a bridge".into(),
        });
    };
    let step = |(u1, u2): (f64, f64)| {
        vec![Motion::Constant {
            u1,
            u2,
            duration: RRT_STEP,
        }]
    };
    let mut groups: Groups = r.trees[0].chain(ka).into_iter().map(step).collect();
    groups.push(bridge);
    // The goal tree's controls lead away from the goal: driven back with −u
    // (the flow of −u inverts that of u), from node kb to the root.
    groups.extend(
        r.trees[1]
            .chain(kb)
            .into_iter()
            .rev()
            .map(|(u1, u2)| step((-u1, -u2))),
    );
    Ok((groups, nodes(&r)))
}

/// Closes the goal error of an assembled RRT-Connect path (and of any
/// path of `auto` or `laumond` that misses the goal by more than `1e-7`,
/// the acceptance bound: measured once over 50 random bay starts). The goal
/// tree's primitives are driven back from the bridge to the goal, and
/// where that drives the trailer in its unstable direction (reversing)
/// the `≈ 1e-9` end error of the bridge grows (measured up to `3e-6`
/// over 20 primitives). If the simulated end misses the goal by more than
/// `1e-9`, the last `k = 1, 2, 3, 4, 6, 8` calls are replaced by the first
/// stage of exact steering ([`quick_steer`], certified) from the
/// simulated state where they begin straight to the goal: the first whose
/// end is within `1e-9` is kept, else the closest within `1e-7` (the
/// planner's acceptance bound). An error if none is.
pub(crate) fn repair_tail(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    motions: Vec<Motion>,
    calls: Vec<SteerCall>,
) -> Result<(Vec<Motion>, Vec<SteerCall>), Error> {
    let (world, rig, margin) = (cx.world, cx.rig, cx.opt.margin);
    let tr = simulate(&rig, start, &motions)?;
    let miss = hitch_planner::piece::pose_error(&tr.end(), &goal);
    if miss <= 1e-9 {
        return Ok((motions, calls));
    }
    let law = MotionLaw::new(&motions)?;
    let knots = law.knots();
    let mut second: Option<(f64, Vec<Motion>, Vec<SteerCall>)> = None;
    for k in [1, 2, 3, 4, 6, 8] {
        if k > calls.len() {
            break;
        }
        let c = calls[calls.len() - k];
        // From the simulated state where the call begins (a Laumond call's
        // `from` is the guide's state, off by the errors accumulated so far).
        let from = if c.first == 0 {
            start
        } else {
            tr.pose_at(knots[c.first])?
        };
        cx.calls += 1;
        // No deadline: the path is found, only its end is mended.
        let Some(m) = quick_steer(world, &rig, margin, &from, &goal, None) else {
            continue;
        };
        let mut out = motions[..c.first].to_vec();
        let mut cc = calls[..calls.len() - k].to_vec();
        cc.push(SteerCall {
            first: c.first,
            len: m.len(),
            from,
            to: goal,
        });
        out.extend(m);
        let end = simulate(&rig, start, &out)?.end();
        let e = hitch_planner::piece::pose_error(&end, &goal);
        if e <= 1e-9 {
            return Ok((out, cc));
        }
        if e < miss && e <= 1e-7 && second.as_ref().is_none_or(|s| e < s.0) {
            second = Some((e, out, cc));
        }
    }
    // Else the closest repair within the planner's acceptance bound 1e-7.
    if let Some((_, out, cc)) = second {
        return Ok((out, cc));
    }
    Err(Error::NoPath {
        reason: format!(
            "the assembled path ends {miss:.1e} from the goal and no exact steering from its last 8 calls closes the gap"
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_trailer::TrailerRobot;

    /// The goal tree's edges are driven back with `−u`: from the end of
    /// `u` the closed-form flow of `−u` for the same time returns to the
    /// start (every extension control, joint angles up to the limit).
    #[test]
    fn minus_u_inverts_every_extension() {
        let robot = TrailerRobot::new(0.6, 2.5).unwrap();
        let mut worst = 0.0f64;
        for s in [1.0, -1.0] {
            for a in ANGLES {
                let (u1, u2) = (s * a.cos(), a.sin());
                for phi in [-1.1, -0.3, 0.0, 0.6, 1.15] {
                    let q = TrailerPose::new(3.0, -1.0, 2.0, phi);
                    let e = primitive_pose(&robot, &q, u1, u2, RRT_STEP);
                    let back = primitive_pose(&robot, &e, -u1, -u2, RRT_STEP);
                    worst = worst.max(hitch_planner::piece::pose_error(&back, &q));
                    // Not vacuous: the extension moves the rig.
                    assert!(hitch_planner::piece::pose_error(&e, &q) > 0.1);
                }
            }
        }
        assert!(worst < 1e-12, "{worst:e}");
    }

    /// The metric is symmetric, zero only on equal configurations (angles
    /// mod 2π), and weighs a radian of `φ` as `l_t` metres.
    #[test]
    fn metric_is_a_weighted_distance() {
        let robot = TrailerRobot::new(0.6, 2.5).unwrap();
        let fp = hitch_world::Footprint::Disk { radius: 0.5 };
        let rig = Rig {
            robot,
            body: fp,
            trailer: fp,
            phi_max: 1.2,
        };
        let m = Metric::of(&rig);
        let a = TrailerPose::new(1.0, 2.0, 0.3, 0.1);
        let b = TrailerPose::new(1.0, 2.0, 0.3 + std::f64::consts::TAU, 0.6);
        assert!((m.dist(&a, &b) - 2.5 * 0.5).abs() < 1e-12);
        assert!((m.dist(&a, &b) - m.dist(&b, &a)).abs() < 1e-15);
        assert!(m.dist(&a, &a) < 1e-15);
    }
}
