//! Stage 1 of the car planner: the holonomic path (grid A* for a disk or
//! for the footprint in `(x, y, θ)`, string pulling).
//!
//! The stages, in the order of [`HOLONOMIC_STAGES`]: a disk of the
//! circumscribed radius and one of the mean radius on a 2-D grid
//! (`disk.rs`), and the footprint itself on an `(x, y, θ)` grid
//! (`footprint.rs`); the result is a [`Path3`] (`path3.rs`).

mod disk;
mod footprint;
mod omni;
mod path3;

pub(crate) use disk::FIELD;
pub(crate) use omni::{Omni, omni_sealed};
pub(crate) use path3::Path3;

use crate::error::Error;
use crate::options::Options;
use disk::grid_2d;
use footprint::grid_se2;
use hitch_car::Pose;
use hitch_core::Deadline;
use hitch_core::angle::wrap_pi;
use hitch_world::{Footprint, World};

/// The holonomic path in `(x, y, θ)` of the footprint centre for `stage`:
/// a string-pulled 2-D grid path of a disk with headings from the segment
/// directions, or the `(x, y, θ)` grid path of the footprint.
pub(crate) fn holonomic_path(
    world: &World,
    fp: &Footprint,
    start: Pose,
    goal: Pose,
    opt: &Options,
    stage: Stage,
    deadline: Deadline,
) -> Result<Vec<[f64; 3]>, Error> {
    let d = fp.center_offset();
    let center = |q: Pose| [q.x + d * q.theta.cos(), q.y + d * q.theta.sin()];
    let (cs, cg) = (center(start), center(goal));
    let r = match stage {
        Stage::OuterDisk => fp.outer_radius(),
        Stage::MidDisk => 0.5 * (fp.outer_radius() + fp.inner_radius()),
        Stage::Footprint => {
            // Coarse first (cell ½ inner radius, 32 headings), then fine
            // (¼ inner radius, 64 headings) where the coarse grid is blocked.
            let ri = fp.inner_radius().min(1.0);
            return grid_se2(world, fp, start, goal, opt, ri / 2.0, 32, deadline).or_else(|_| {
                if deadline.expired() {
                    return Err(Error::NoPath {
                        reason: "time limit reached in the (x, y, θ) grid".into(),
                    });
                }
                grid_se2(world, fp, start, goal, opt, ri / 4.0, 64, deadline)
            });
        }
    };
    let pts = grid_2d(world, r, cs, cg, opt)?;
    // The heading at each segment's midpoint is the segment direction or
    // its reverse (driving backward), chosen by dynamic programming to
    // minimize the total turning `Σ |wrap_pi(θᵢ₊₁ − θᵢ)|` from the start
    // heading to the goal heading, plus 0.1 rad per change of direction;
    // linear in between (the corners get the mean), unwrapped.
    let dirs: Vec<f64> = pts
        .windows(2)
        .map(|w| (w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0]))
        .collect();
    let n = dirs.len();
    let pi = std::f64::consts::PI;
    let turn = |a: f64, b: f64| wrap_pi(b - a).abs();
    // cost[i][k]: best cost up to segment i driven with sign k (0 fwd, 1 rev).
    let mut cost = vec![[f64::INFINITY; 2]; n];
    let mut from = vec![[0usize; 2]; n];
    for i in 0..n {
        for k in 0..2 {
            let th = dirs[i] + k as f64 * pi;
            if i == 0 {
                cost[i][k] = turn(start.theta, th);
                continue;
            }
            for j in 0..2 {
                let prev = dirs[i - 1] + j as f64 * pi;
                let c = cost[i - 1][j] + turn(prev, th) + if j == k { 0.0 } else { 0.1 };
                if c < cost[i][k] {
                    cost[i][k] = c;
                    from[i][k] = j;
                }
            }
        }
    }
    let mut signs = vec![0usize; n];
    if n > 0 {
        let last = |k: usize| cost[n - 1][k] + turn(dirs[n - 1] + k as f64 * pi, goal.theta);
        signs[n - 1] = if last(1) < last(0) { 1 } else { 0 };
        for i in (1..n).rev() {
            signs[i - 1] = from[i][signs[i]];
        }
    }
    let mut th = start.theta;
    let mut out = vec![[cs[0], cs[1], th]];
    for i in 0..n {
        let (a, b) = (pts[i], pts[i + 1]);
        let t = th + wrap_pi(dirs[i] + signs[i] as f64 * pi - th);
        if i > 0 {
            // The corner between two midpoints: the mean heading.
            out.push([a[0], a[1], 0.5 * (th + t)]);
        }
        out.push([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), t]);
        th = t;
    }
    out.push([cg[0], cg[1], th + wrap_pi(goal.theta - th)]);
    Ok(out)
}

/// The holonomic stages of the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stage {
    /// A disk of the circumscribed radius about the footprint centre on a
    /// 2-D grid: every heading is free along it, so subdivision converges.
    OuterDisk,
    /// A disk of the mean of the inscribed and circumscribed radii:
    /// cheap, not guaranteed (tried with a tenth of the steering budget).
    MidDisk,
    /// The footprint itself on an `(x, y, θ)` grid (an omnidirectional
    /// robot of the same shape): complete at the grid resolution.
    Footprint,
}

/// The holonomic stages in the order the planner tries them.
pub(crate) const HOLONOMIC_STAGES: [Stage; 3] =
    [Stage::OuterDisk, Stage::MidDisk, Stage::Footprint];

impl Stage {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Stage::OuterDisk => "outer disk",
            Stage::MidDisk => "mid disk",
            Stage::Footprint => "footprint (x, y, θ)",
        }
    }
}
