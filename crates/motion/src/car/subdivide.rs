//! Stage 2 of the car planner: recursive subdivision of the holonomic path
//! with Reeds–Shepp steering.

use super::ctx::Ctx;
use super::holonomic::Path3;
use hitch_car::{Path, Pose};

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
    if cx.calls >= cx.budget || cx.out_of_time() {
        return false;
    }
    if let Some(p) = cx.steer(a.0, b.0)
        && cx.free(&p)
    {
        out.push(p);
        return true;
    }
    if depth == 0 {
        return false;
    }
    let tm = 0.5 * (a.1 + b.1);
    let q = poly.pose(tm, d);
    let mark = out.len();
    if subdivide(cx, poly, d, a, (q, tm), depth - 1, out)
        && subdivide(cx, poly, d, (q, tm), b, depth - 1, out)
    {
        return true;
    }
    out.truncate(mark);
    false
}
