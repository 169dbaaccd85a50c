//! Stage 2 of the car planner: recursive subdivision of the holonomic path
//! with Reeds–Shepp steering.

use super::ctx::Ctx;
use super::holonomic::Path3;
use hitch_car::{Path, Pose};
use hitch_core::angle::wrap_pi;
use std::f64::consts::PI;

/// Recursive subdivision: connect `a` to `b` (poses with their parameters
/// on the holonomic path); the midpoint configuration is taken on the
/// holonomic path, which is collision-free with the margin.
pub(crate) fn subdivide(
    cx: &mut Ctx,
    poly: &Path3,
    d: f64,
    a: (Pose, f64),
    b: (Pose, f64),
    depth: u32,
    out: &mut Vec<Path>,
) -> bool {
    split(cx, poly, d, a, b, depth, true, out)
}

/// One subdivision step; `along` tries the heading along the motion first
/// (off inside that attempt, so the extra search stays bounded).
#[allow(clippy::too_many_arguments)]
fn split(
    cx: &mut Ctx,
    poly: &Path3,
    d: f64,
    a: (Pose, f64),
    b: (Pose, f64),
    depth: u32,
    along: bool,
    out: &mut Vec<Path>,
) -> bool {
    if cx.calls >= cx.budget || cx.out_of_time() {
        return false;
    }
    if let Some(p) = steer_free(cx, a.0, b.0) {
        out.push(p);
        return true;
    }
    if depth == 0 {
        return false;
    }
    let tm = 0.5 * (a.1 + b.1);
    let q = poly.pose(tm, d);
    let mark = out.len();
    // A heading along the motion first where the holonomic one is across
    // it (the footprint stage's grid headings): crabbing sideways is what
    // a car does by shuffling back and forth.
    if along
        && depth > 1
        && let Some(alt) = along_heading(poly, a.1, b.1, tm)
    {
        let [x, y, _] = poly.at(tm);
        let qa = Pose::new(x - d * alt.cos(), y - d * alt.sin(), alt).normalized();
        let shallow = (depth - 1).min(ALONG_DEPTH);
        if cx.pose_free(qa)
            && split(cx, poly, d, a, (qa, tm), shallow, false, out)
            && split(cx, poly, d, (qa, tm), b, shallow, false, out)
        {
            return true;
        }
        out.truncate(mark);
    }
    if split(cx, poly, d, a, (q, tm), depth - 1, along, out)
        && split(cx, poly, d, (q, tm), b, depth - 1, along, out)
    {
        return true;
    }
    out.truncate(mark);
    false
}

/// Reeds–Shepp words tried per subdivision step.
const WORDS: usize = 4;

/// The shortest Reeds–Shepp path from `a` to `b` if it is certified, else
/// the first certified of the next best words by `length + R · cusps`
/// (among those at most twice the shortest; [`WORDS`] tried in all).
fn steer_free(cx: &mut Ctx, a: Pose, b: Pose) -> Option<Path> {
    cx.calls += 1;
    let cands = hitch_car::reeds_shepp::candidates(a, b, cx.radius).ok()?;
    let (first, rest) = cands.split_first()?;
    if cx.free(first) {
        return Some(*first);
    }
    let shortest = first.length();
    let r = cx.radius;
    let mut order: Vec<&Path> = rest
        .iter()
        .filter(|p| p.length() <= 2.0 * shortest + 1e-9)
        .collect();
    order.sort_by(|p, q| {
        let c = |p: &Path| p.length() + r * p.cusps() as f64;
        c(p).total_cmp(&c(q))
    });
    order
        .into_iter()
        .take(WORDS - 1)
        .find(|p| cx.free(p))
        .copied()
}

/// Depth of the subdivision through a heading along the motion (a failure
/// falls back to the holonomic heading, which converges).
const ALONG_DEPTH: u32 = 4;

/// Headings this far (radians) from both the motion's direction and its
/// reverse count as across the motion.
const ACROSS: f64 = 0.35;

/// The heading along the chord of the holonomic path's centre from `ta` to
/// `tb` (or its reverse, whichever is nearer the holonomic heading at `tm`)
/// if the holonomic heading at `tm` is across it by more than [`ACROSS`];
/// `None` for a chord shorter than a millimetre (a turn in place).
fn along_heading(poly: &Path3, ta: f64, tb: f64, tm: f64) -> Option<f64> {
    let (p, q) = (poly.at(ta), poly.at(tb));
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    if dx.hypot(dy) < 1e-3 {
        return None;
    }
    let chord = dy.atan2(dx);
    let th = poly.at(tm)[2];
    let fwd = wrap_pi(th - chord).abs();
    let back = wrap_pi(th - chord - PI).abs();
    if fwd.min(back) <= ACROSS {
        return None;
    }
    Some(if fwd <= back { chord } else { chord + PI })
}
