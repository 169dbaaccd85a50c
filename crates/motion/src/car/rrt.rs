//! RRT-Connect with Reeds–Shepp steering, the car's second method
//! ([`crate::CarMethod::RrtConnect`]).

use super::ctx::Ctx;
use super::holonomic::wrap;
use super::pieces::{reversed, split_path};
use crate::error::Error;
use hitch_car::{Path, Pose};
use hitch_core::Rng;

/// Step of an RRT-Connect extension (metres of Reeds–Shepp path).
pub(crate) const RRT_STEP: f64 = 2.0;

/// Cap on RRT-Connect iterations.
pub(crate) const RRT_ITERATIONS: usize = 20_000;

/// RRT-Connect (Kuffner & LaValle 2000) with Reeds–Shepp steering, the
/// second car method ([`CarMethod::RrtConnect`]): trees from the start and
/// from the goal; each iteration draws a pose (uniform in the bounds and
/// in heading, seeded by [`Options::seed`]; every tenth draw is the other
/// tree's root), extends the current tree towards it by at most
/// [`RRT_STEP`] of the Reeds–Shepp path from its nearest node (distance
/// `|Δp| + R|Δθ|`), then tries to connect the other tree to the new node
/// by the whole Reeds–Shepp path from its nearest node, else extends it one
/// step; the trees swap roles. Every edge is certified by [`check_path`].
/// Goal-tree edges are stored from parent to child and driven backwards
/// ([`reversed`]).
pub(crate) fn rrt_connect(cx: &mut Ctx, start: Pose, goal: Pose) -> Result<Vec<Path>, Error> {
    struct Tree {
        poses: Vec<Pose>,
        parent: Vec<usize>,
        edge: Vec<Option<Path>>,
    }
    impl Tree {
        fn nearest(&self, q: Pose, r: f64) -> usize {
            let mut best = (f64::INFINITY, 0);
            for (i, p) in self.poses.iter().enumerate() {
                let d = (p.x - q.x).hypot(p.y - q.y) + r * wrap(p.theta - q.theta).abs();
                if d < best.0 {
                    best = (d, i);
                }
            }
            best.1
        }
        fn add(&mut self, parent: usize, edge: Path) -> usize {
            self.poses.push(edge.end_pose());
            self.parent.push(parent);
            self.edge.push(Some(edge));
            self.poses.len() - 1
        }
        /// Edges from the root to node `k`.
        fn chain(&self, mut k: usize) -> Vec<Path> {
            let mut out = Vec::new();
            while let Some(Some(e)) = self.edge.get(k) {
                out.push(*e);
                k = self.parent[k];
            }
            out.reverse();
            out
        }
    }
    let root = |q: Pose| Tree {
        poses: vec![q],
        parent: vec![usize::MAX],
        edge: vec![None],
    };
    let mut trees = [root(start), root(goal)];
    let mut rng = Rng(cx.opt.seed ^ 0x7272_745f_636f_6e6e);
    let b = cx.world.bounds();
    let r = cx.radius;
    // Extends tree `t` from its nearest node towards `q` by ≤ RRT_STEP.
    let extend = |cx: &mut Ctx, tree: &mut Tree, q: Pose, whole: bool| -> Option<usize> {
        let n = tree.nearest(q, r);
        let p = cx.steer(tree.poses[n], q)?;
        let p = if !whole && p.length() > RRT_STEP {
            split_path(&p, RRT_STEP).0
        } else {
            p
        };
        if p.length() <= 1e-9 || !cx.free(&p) {
            return None;
        }
        Some(tree.add(n, p))
    };
    let mut a = 0;
    for it in 0..RRT_ITERATIONS {
        if cx.out_of_time() {
            return Err(Error::NoPath {
                reason: format!(
                    "time limit reached before a first feasible path (RRT-Connect, {it} iterations)"
                ),
            });
        }
        let q = if it % 10 == 9 {
            trees[1 - a].poses[0]
        } else {
            Pose::new(
                b[0] + rng.unit() * (b[2] - b[0]),
                b[1] + rng.unit() * (b[3] - b[1]),
                rng.unit() * std::f64::consts::TAU,
            )
        };
        if !cx.pose_free(q) {
            a = 1 - a;
            continue;
        }
        let (ta, tb) = if a == 0 {
            let (x, y) = trees.split_at_mut(1);
            (&mut x[0], &mut y[0])
        } else {
            let (x, y) = trees.split_at_mut(1);
            (&mut y[0], &mut x[0])
        };
        if let Some(k) = extend(cx, ta, q, false) {
            let qn = ta.poses[k];
            // Connect: the whole Reeds–Shepp path from the other tree.
            let m = match extend(cx, tb, qn, true) {
                Some(m) => Some(m),
                None => {
                    let _ = extend(cx, tb, qn, false);
                    None
                }
            };
            if let Some(m) = m
                && tb.poses[m].distance(qn) < 1e-9
            {
                let (ks, kg) = if a == 0 { (k, m) } else { (m, k) };
                let mut out = trees[0].chain(ks);
                out.extend(trees[1].chain(kg).iter().rev().map(reversed));
                // The goal tree's root is the goal exactly.
                return Ok(out);
            }
        }
        a = 1 - a;
    }
    Err(Error::NoPath {
        reason: format!("RRT-Connect: the trees did not connect in {RRT_ITERATIONS} iterations"),
    })
}
