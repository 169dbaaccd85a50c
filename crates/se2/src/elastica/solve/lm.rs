//! Levenberg–Marquardt on the boundary equations of one domain: a
//! [`Boundary`] problem ([`crate::lm3::Equations`]) run on
//! `hitch_core::lm::damped`; this module keeps its arithmetic (Jacobian,
//! step limit, clamps of w and σ, the abandon beyond the Maxwell bound).

use super::domain::Dom;
use crate::Pose;
use crate::elastica::exp::Ext;
use crate::lm3::{self, At, Equations};
use crate::pose::wrap_pi;
use crate::se2::exp::param_of_logit;
pub(super) fn residual(e: &Ext, target: Pose) -> ([f64; 3], f64) {
    let s = e.eval(1.0);
    let r = [
        s.x - target.x,
        s.y - target.y,
        wrap_pi(s.theta - target.theta),
    ];
    (r, r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
}

/// Range of the logit w = ln(m/m_c) in the boundary equations: k ≈ 2e-9
/// up to m_c = 1/(1 + e^{690}) ≈ 3e-300 (hitch-elliptic keeps full relative
/// precision down to m_c = 1e-300). Targets near the reachable boundary
/// |q₁| → L are loops with k → 1 and Δφ ≈ 2K ≈ ln(16/m_c), i.e. m_c ~
/// e^{−Δφ}: m_c must be carried far below the double spacing at 1.
const W_MIN: f64 = -40.0;
/// See [`W_MIN`].
pub(super) const W_MAX: f64 = 690.0;

/// The boundary equations of one domain in z = (w, φ₀, σ), solved by
/// [`lm`].
struct Boundary {
    dom: Dom,
    target: Pose,
}

impl Equations for Boundary {
    type Ext = Ext;

    fn eval(&self, z: [f64; 3]) -> Option<(Ext, [f64; 3])> {
        let e = self.dom.ext(z[0], z[1], z[2]);
        Some((e, residual(&e, self.target).0))
    }

    fn jacobian(&self, p: &At<Ext>) -> Option<[[f64; 3]; 3]> {
        let par = match p.e {
            Ext::C1 { par, .. } | Ext::C2 { par, .. } => par,
            _ => param_of_logit(p.z[0]),
        };
        let step = |c, v: f64| {
            if c == 0 {
                1e-6
            } else {
                1e-7 * v.abs().max(1.0)
            }
        };
        lm3::forward_jacobian(p.z, &p.r, step, |c, zp| {
            let ep = if c == 0 {
                self.dom.ext(zp[0], zp[1], zp[2])
            } else {
                self.dom.ext_par(par, zp[1], zp[2])
            };
            Some(residual(&ep, self.target).0)
        })
    }

    fn next(&self, z: [f64; 3], d: [f64; 3]) -> [f64; 3] {
        let d = lm3::limit_step(d, [2.0, 1.0, 1.0]);
        [
            (z[0] + d[0]).clamp(W_MIN, W_MAX),
            z[1] + d[1],
            (z[2] + d[2]).max(1e-12),
        ]
    }

    fn abandon(&self, q: &At<Ext>) -> bool {
        // Far beyond the Maxwell bound: would be rejected.
        let kk = match q.e {
            Ext::C1 { par, .. } | Ext::C2 { par, .. } => par.complete_k(),
            _ => f64::INFINITY,
        };
        q.z[2] > 1.3 * 4.0 * kk
    }
}

/// Levenberg–Marquardt ([`Boundary`] on `hitch_core::lm::damped`) from z0
/// in domain `dom`: the extremal and z with max |residual| ≤ tol, or `None`.
pub(super) fn lm(dom: Dom, z0: [f64; 3], target: Pose, tol: f64) -> Option<(Ext, [f64; 3])> {
    let p = lm3::solve(&Boundary { dom, target }, z0, tol, 40, 8).ok()?;
    Some((p.e, p.z))
}
