//! Homotopies: from a seed's own end point to the target, and along a ray
//! of targets in the plane: both on [`crate::homotopy::follow`] (a
//! `Homotopy` problem on `hitch_core::lm::damped`), each step solved by
//! [`lm`].

use super::domain::Dom;
use super::lm::lm;
use super::table::Seed;
use crate::Pose;
use crate::elastica::exp::Ext;
use crate::homotopy;
use crate::pose::wrap_pi;
/// Homotopy from the seed's own end point to the target (adaptive steps).
pub(super) fn continuation(dom: Dom, s: Seed, q: Pose, tol: f64) -> Option<(Ext, [f64; 3])> {
    let o = dom.ext(s.z[0], s.z[1], s.z[2]).eval(1.0);
    let dth = wrap_pi(q.theta - o.theta);
    let step = |&(z, _): &([f64; 3], Option<(Ext, [f64; 3])>), f: f64| {
        let g = Pose::new(
            o.x + f * (q.x - o.x),
            o.y + f * (q.y - o.y),
            o.theta + f * dth,
        );
        let (e, zn) = lm(dom, z, g, if f < 1.0 { 1e-9 } else { tol })?;
        Some((zn, Some((e, zn))))
    };
    homotopy::follow((s.z, None), 1e-3, step)?.1
}

/// Continuation of the extremal z (reaching `from`) along the straight
/// segment from `from` to `to` in the plane (θ fixed), adaptive steps.
pub(super) fn ray(dom: Dom, z0: [f64; 3], from: Pose, to: Pose, tol: f64) -> Option<[f64; 3]> {
    let step = |z: &[f64; 3], f: f64| {
        let g = Pose::new(
            from.x + f * (to.x - from.x),
            from.y + f * (to.y - from.y),
            to.theta,
        );
        Some(lm(dom, *z, g, if f < 1.0 { 1e-9 } else { tol })?.1)
    };
    homotopy::follow(z0, 1e-4, step)
}
