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
use super::motion::{Motion, primitive_pose};
use super::rig::Rig;
use super::steer::quick_steer_screened;
use crate::error::Error;
use crate::rrt_connect::{self, Outcome, Space, Tree};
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

/// A tree of configurations; an edge is the control applied from the
/// parent for [`RRT_STEP`].
type RTree = Tree<TrailerPose, (f64, f64)>;

/// The robot with its trailer as RRT-Connect's space
/// ([`rrt_connect::Space`]): what the trees share.
struct TrailerSpace<'c, 'a> {
    cx: &'c mut Ctx<'a>,
    rng: Rng,
    metric: Metric,
    controls: Vec<(f64, f64)>,
    /// The cells of each tree's nodes (`0.4 m × 5° × 0.1 rad`).
    cells: [HashSet<(i64, i64, i64, i64)>; 2],
    tried: HashSet<(usize, usize)>,
    bridges: usize,
}

impl TrailerSpace<'_, '_> {
    /// Tries to join node `k` of tree `t` to the other tree by exact
    /// steering: the other tree's nodes within the gate, nearest first (by
    /// the metric, ties by index), not tried before, at most
    /// [`BRIDGE_BATCH`] steered in parallel; the first certified in that
    /// order wins (independent of the number of threads). Returns the
    /// start-tree node, the goal-tree node and the bridge.
    fn bridge(
        &mut self,
        trees: &[RTree; 2],
        t: usize,
        k: usize,
    ) -> Option<(usize, usize, Vec<Motion>)> {
        use rayon::prelude::*;
        if self.bridges >= MAX_BRIDGES {
            return None;
        }
        let q = trees[t].state(k);
        let o = 1 - t;
        let mut near: Vec<(f64, usize)> = trees[o]
            .nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| gated(&n.state, &q))
            .map(|(i, n)| (self.metric.dist(&n.state, &q), i))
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
        let deadline = self.cx.deadline;
        let (t0, t1) = (&trees[0], &trees[1]);
        let got: Vec<Option<Vec<Motion>>> = pairs
            .par_iter()
            .map(|&(a, b)| {
                quick_steer_screened(
                    world,
                    &rig,
                    margin,
                    &t0.state(a),
                    &t1.state(b),
                    deadline,
                    None,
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
    fn sample(&mut self) -> TrailerPose {
        let b = self.cx.world.bounds();
        let rig = self.cx.rig;
        let rng = &mut self.rng;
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

impl Space for TrailerSpace<'_, '_> {
    type State = TrailerPose;
    type Edge = (f64, f64);
    type Join = (usize, usize, Vec<Motion>);

    fn out_of_time(&self) -> bool {
        self.cx.out_of_time()
    }

    fn progress(&self, it: usize, max: usize) {
        if it.is_multiple_of(256) {
            self.cx.report("rrt-connect", it as f64 / max.max(1) as f64);
        }
    }

    /// Goal bias: every tenth draw (on average) is the other root.
    fn target(&mut self, _it: usize, other_root: &TrailerPose) -> Option<TrailerPose> {
        Some(if self.rng.below(10) == 0 {
            *other_root
        } else {
            self.sample()
        })
    }

    fn distance(&self, a: &TrailerPose, b: &TrailerPose) -> f64 {
        self.metric.dist(a, b)
    }

    /// Extends tree `t` from node `from` towards `target`: of the
    /// [`EXTEND_TRIES`] extension controls whose ends are nearest to the
    /// target (metric; ties by index), the first whose end lies in a new
    /// cell of the tree (`0.4 m × 5° × 0.1 rad`, as the lattice's) and
    /// whose motion the walk certifies.
    fn extend(
        &mut self,
        trees: &mut [RTree; 2],
        t: usize,
        from: usize,
        target: &TrailerPose,
    ) -> Option<usize> {
        let (rig, world, margin) = (self.cx.rig, self.cx.world, self.cx.opt.margin);
        let q = trees[t].state(from);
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
            if self.cells[t].contains(&key(&e))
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
            self.cells[t].insert(key(&e));
            return Some(trees[t].add(from, e, (u1, u2)));
        }
        None
    }

    /// A bridge from the new node; else extend the other tree towards it
    /// while it gets closer, trying a bridge from every node it adds.
    fn connect(
        &mut self,
        trees: &mut [RTree; 2],
        a: usize,
        k: usize,
    ) -> Option<(usize, usize, Vec<Motion>)> {
        let found = self.bridge(trees, a, k);
        if found.is_some() {
            return found;
        }
        let b = 1 - a;
        let qk = trees[a].state(k);
        let mut m = trees[b].nearest(&qk, |x, y| self.metric.dist(x, y));
        let mut d = self.metric.dist(&trees[b].state(m), &qk);
        for _ in 0..CONNECT_STEPS {
            if self.cx.out_of_time() {
                break;
            }
            let j = self.extend(trees, b, m, &qk)?;
            let found = self.bridge(trees, b, j);
            let dj = self.metric.dist(&trees[b].state(j), &qk);
            if found.is_some() || dj >= d {
                return found;
            }
            (m, d) = (j, dj);
        }
        None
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
    let metric = Metric::of(&cx.rig);
    let mut space = TrailerSpace {
        rng: Rng(cx.opt.seed ^ 0x7272_745f_7472_6c72),
        cx,
        metric,
        controls,
        cells: [HashSet::from([key(&start)]), HashSet::from([key(&goal)])],
        tried: HashSet::new(),
        bridges: 0,
    };
    let mut trees: [RTree; 2] = [Tree::new(start), Tree::new(goal)];
    // The roots may already be close.
    let found = match space.bridge(&trees, 0, 0) {
        Some(j) => Outcome::Joined(j),
        None => rrt_connect::rrt_connect(&mut space, &mut trees, iterations),
    };
    let nodes = trees[0].len() + trees[1].len();
    let (ka, kb, bridge) = match found {
        Outcome::Joined(j) => j,
        Outcome::OutOfTime { iterations: it } => {
            return Err(Error::NoPath {
                reason: format!(
                    "time limit reached before a first feasible path (RRT-Connect, {it} iterations, {nodes} nodes, {} exact steering calls)",
                    space.cx.calls
                ),
            });
        }
        Outcome::Exhausted { iterations: it } => {
            return Err(Error::NoPath {
                reason: format!(
                    "RRT-Connect: the trees did not connect in {it} iterations ({nodes} nodes, {} exact steering attempts)",
                    space.bridges
                ),
            });
        }
    };
    let step = |(u1, u2): (f64, f64)| {
        vec![Motion::Constant {
            u1,
            u2,
            duration: RRT_STEP,
        }]
    };
    let mut groups: Groups = trees[0].chain(ka).into_iter().map(step).collect();
    groups.push(bridge);
    // The goal tree's controls lead away from the goal: driven back with −u
    // (the flow of −u inverts that of u), from node kb to the root.
    groups.extend(
        trees[1]
            .chain(kb)
            .into_iter()
            .rev()
            .map(|(u1, u2)| step((-u1, -u2))),
    );
    Ok((groups, nodes))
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
            steering: Default::default(),
        };
        let m = Metric::of(&rig);
        let a = TrailerPose::new(1.0, 2.0, 0.3, 0.1);
        let b = TrailerPose::new(1.0, 2.0, 0.3 + std::f64::consts::TAU, 0.6);
        assert!((m.dist(&a, &b) - 2.5 * 0.5).abs() < 1e-12);
        assert!((m.dist(&a, &b) - m.dist(&b, &a)).abs() < 1e-15);
        assert!(m.dist(&a, &a) < 1e-15);
    }
}
