//! Homotopies: from a seed's own end point to the target, and along a ray
//! of targets in the plane.

use super::domain::Dom;
use super::lm::lm;
use super::table::Seed;
use crate::Pose;
use crate::elastica::exp::Ext;
use crate::pose::wrap_pi;
/// Homotopy from the seed's own end point to the target (adaptive steps).
pub(super) fn continuation(dom: Dom, s: Seed, q: Pose, tol: f64) -> Option<(Ext, [f64; 3])> {
    let o = dom.ext(s.z[0], s.z[1], s.z[2]).eval(1.0);
    let dth = wrap_pi(q.theta - o.theta);
    let (mut f, mut df) = (0.0f64, 0.25f64);
    let mut z = s.z;
    let mut last = None;
    while f < 1.0 {
        let fnew = (f + df).min(1.0);
        let g = Pose::new(
            o.x + fnew * (q.x - o.x),
            o.y + fnew * (q.y - o.y),
            o.theta + fnew * dth,
        );
        match lm(dom, z, g, if fnew < 1.0 { 1e-9 } else { tol }) {
            Some((e, zn)) => {
                z = zn;
                f = fnew;
                df *= 1.5;
                last = Some((e, zn));
            }
            None => {
                df *= 0.5;
                if df < 1e-3 {
                    return None;
                }
            }
        }
    }
    last
}

/// Continuation of the extremal z (reaching `from`) along the straight
/// segment from `from` to `to` in the plane (θ fixed), adaptive steps.
pub(super) fn ray(dom: Dom, z0: [f64; 3], from: Pose, to: Pose, tol: f64) -> Option<[f64; 3]> {
    let (mut f, mut df) = (0.0f64, 0.25f64);
    let mut z = z0;
    while f < 1.0 {
        let fnew = (f + df).min(1.0);
        let g = Pose::new(
            from.x + fnew * (to.x - from.x),
            from.y + fnew * (to.y - from.y),
            to.theta,
        );
        match lm(dom, z, g, if fnew < 1.0 { 1e-9 } else { tol }) {
            Some((_, zn)) => {
                z = zn;
                f = fnew;
                df *= 1.5;
            }
            None => {
                df *= 0.5;
                if df < 1e-4 {
                    return None;
                }
            }
        }
    }
    Some(z)
}
