//! RRT-Connect with Reeds–Shepp steering, the car's second method
//! ([`crate::CarMethod::RrtConnect`]).

use super::ctx::Ctx;
use super::pieces::{reversed, split_path};
use crate::error::Error;
use crate::rrt_connect::{self, Outcome, Space, Tree, Trees};
use hitch_car::{Path, Pose};
use hitch_core::Rng;
use hitch_core::angle::wrap_pi;

/// Step of an RRT-Connect extension (metres of Reeds–Shepp path).
pub(crate) const RRT_STEP: f64 = 2.0;

/// Cap on RRT-Connect iterations.
pub(crate) const RRT_ITERATIONS: usize = 20_000;

/// RRT-Connect (Kuffner & LaValle 2000) with Reeds–Shepp steering, the
/// second car method ([`crate::CarMethod::RrtConnect`]): trees from the start and
/// from the goal; each iteration draws a pose (uniform in the bounds and
/// in heading, seeded by [`crate::Options::seed`]; every tenth draw is the other
/// tree's root), extends the current tree towards it by at most
/// [`RRT_STEP`] of the Reeds–Shepp path from its nearest node (distance
/// `|Δp| + R|Δθ|`), then tries to connect the other tree to the new node
/// by the whole Reeds–Shepp path from its nearest node, else extends it one
/// step; the trees swap roles. Every edge is certified by [`hitch_world::check::check_path`].
/// Goal-tree edges are stored from parent to child and driven backwards
/// ([`reversed`]).
pub(crate) fn rrt_connect(cx: &mut Ctx, start: Pose, goal: Pose) -> Result<Vec<Path>, Error> {
    let b = cx.world.bounds();
    let mut space = CarSpace {
        rng: Rng(cx.opt.seed ^ 0x7272_745f_636f_6e6e),
        bounds: b,
        radius: cx.radius,
        cx,
    };
    let mut trees = [Tree::new(start), Tree::new(goal)];
    match rrt_connect::rrt_connect(&mut space, &mut trees, RRT_ITERATIONS) {
        Outcome::Joined((ks, kg)) => {
            let mut out = trees[0].chain(ks);
            out.extend(trees[1].chain(kg).iter().rev().map(reversed));
            // The goal tree's root is the goal exactly.
            Ok(out)
        }
        Outcome::OutOfTime { iterations } => Err(Error::NoPath {
            reason: format!(
                "time limit reached before a first feasible path (RRT-Connect, {iterations} iterations)"
            ),
        }),
        Outcome::Exhausted { .. } => Err(Error::NoPath {
            reason: format!(
                "RRT-Connect: the trees did not connect in {RRT_ITERATIONS} iterations"
            ),
        }),
    }
}

/// The car's configuration space for [`rrt_connect::rrt_connect`]: poses,
/// Reeds–Shepp edges, distance `|Δp| + R|Δθ|`.
struct CarSpace<'c, 'a> {
    cx: &'c mut Ctx<'a>,
    rng: Rng,
    bounds: [f64; 4],
    radius: f64,
}

impl CarSpace<'_, '_> {
    /// Extends tree `t` from its nearest node towards `q` by ≤ [`RRT_STEP`]
    /// (`whole`: by the whole Reeds–Shepp path).
    fn extend_towards(
        &mut self,
        trees: &mut Trees<Pose, Path>,
        t: usize,
        q: Pose,
        whole: bool,
    ) -> Option<usize> {
        let n = trees[t].nearest(&q, |x, y| self.distance(x, y));
        self.extend_from(trees, t, n, q, whole)
    }

    fn extend_from(
        &mut self,
        trees: &mut Trees<Pose, Path>,
        t: usize,
        n: usize,
        q: Pose,
        whole: bool,
    ) -> Option<usize> {
        let p = self.cx.steer(trees[t].state(n), q)?;
        let p = if !whole && p.length() > RRT_STEP {
            split_path(&p, RRT_STEP).0
        } else {
            p
        };
        if p.length() <= 1e-9 || !self.cx.free(&p) {
            return None;
        }
        Some(trees[t].add(n, p.end_pose(), p))
    }
}

impl Space for CarSpace<'_, '_> {
    type State = Pose;
    type Edge = Path;
    type Join = (usize, usize);

    fn out_of_time(&self) -> bool {
        self.cx.out_of_time()
    }

    /// Every tenth draw the other root, else uniform in the bounds and the
    /// heading; `None` where the footprint keeps less than the margin.
    fn target(&mut self, it: usize, other_root: &Pose) -> Option<Pose> {
        let b = self.bounds;
        let q = if it % 10 == 9 {
            *other_root
        } else {
            Pose::new(
                b[0] + self.rng.unit() * (b[2] - b[0]),
                b[1] + self.rng.unit() * (b[3] - b[1]),
                self.rng.unit() * std::f64::consts::TAU,
            )
        };
        self.cx.pose_free(q).then_some(q)
    }

    fn distance(&self, p: &Pose, q: &Pose) -> f64 {
        (p.x - q.x).hypot(p.y - q.y) + self.radius * wrap_pi(p.theta - q.theta).abs()
    }

    fn extend(
        &mut self,
        trees: &mut Trees<Pose, Path>,
        t: usize,
        from: usize,
        target: &Pose,
    ) -> Option<usize> {
        self.extend_from(trees, t, from, *target, false)
    }

    /// The whole Reeds–Shepp path from the other tree's nearest node, else
    /// one step of it.
    fn connect(
        &mut self,
        trees: &mut Trees<Pose, Path>,
        t: usize,
        k: usize,
    ) -> Option<(usize, usize)> {
        let qn = trees[t].state(k);
        let o = 1 - t;
        let m = match self.extend_towards(trees, o, qn, true) {
            Some(m) => Some(m),
            None => {
                let _ = self.extend_towards(trees, o, qn, false);
                None
            }
        };
        let m = m.filter(|&m| trees[o].state(m).distance(qn) < 1e-9)?;
        Some(if t == 0 { (k, m) } else { (m, k) })
    }
}
