//! Poses ([`hitch_core::Pose`], re-exported) and the pose metric of the
//! solvers.

use crate::Error;
pub use hitch_core::Pose;
pub use hitch_core::angle::wrap_pi;

/// The distance the solvers accept end points by:
/// `max(|Δx|, |Δy|, |wrap_pi(Δθ)|)` (the max norm on SE(2), heading mod 2π).
///
/// [`Pose::distance`] is the Euclidean distance of the positions only.
pub fn max_distance(a: Pose, b: Pose) -> f64 {
    (a.x - b.x)
        .abs()
        .max((a.y - b.y).abs())
        .max(wrap_pi(a.theta - b.theta).abs())
}

/// `Ok(q)` if all three coordinates are finite, else
/// [`Error::NotFinite`] with the first non-finite one.
pub(crate) fn check(q: Pose, what: &'static str) -> Result<Pose, Error> {
    for v in [q.x, q.y, q.theta] {
        if !v.is_finite() {
            return Err(Error::NotFinite { what, value: v });
        }
    }
    Ok(q)
}
