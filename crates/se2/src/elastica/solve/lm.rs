//! Levenberg–Marquardt on the boundary equations of one domain.

use super::domain::Dom;
use crate::Pose;
use crate::elastica::exp::Ext;
use crate::lm3::{damped_step, normal_equations};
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

pub(super) fn lm(dom: Dom, z0: [f64; 3], target: Pose, tol: f64) -> Option<(Ext, [f64; 3])> {
    let mut z = z0;
    let mut e = dom.ext(z[0], z[1], z[2]);
    let (mut r, mut nr) = residual(&e, target);
    let mut mu = 1e-8;
    for _ in 0..40 {
        if nr.sqrt() < 0.01 * tol {
            break;
        }
        let mut j = [[0.0; 3]; 3];
        let par = match e {
            Ext::C1 { par, .. } | Ext::C2 { par, .. } => par,
            _ => param_of_logit(z[0]),
        };
        for c in 0..3 {
            let h = if c == 0 {
                1e-6
            } else {
                1e-7 * z[c].abs().max(1.0)
            };
            let mut zp = z;
            zp[c] += h;
            let ep = if c == 0 {
                dom.ext(zp[0], zp[1], zp[2])
            } else {
                dom.ext_par(par, zp[1], zp[2])
            };
            let (rp, _) = residual(&ep, target);
            for row in 0..3 {
                j[row][c] = (rp[row] - r[row]) / h;
            }
        }
        let (a, g) = normal_equations(&j, &r);
        let mut accepted = false;
        for _ in 0..8 {
            let Some(mut d) = damped_step(&a, g, mu) else {
                mu = mu * 10.0 + 1e-6;
                continue;
            };
            let lim = (d[0].abs() / 2.0)
                .max(d[1].abs() / 1.0)
                .max(d[2].abs() / 1.0);
            if lim > 1.0 {
                d.iter_mut().for_each(|v| *v /= lim);
            }
            let zn = [
                (z[0] + d[0]).clamp(W_MIN, W_MAX),
                z[1] + d[1],
                (z[2] + d[2]).max(1e-12),
            ];
            let en = dom.ext(zn[0], zn[1], zn[2]);
            let (rn, nrn) = residual(&en, target);
            if nrn < nr {
                z = zn;
                e = en;
                r = rn;
                nr = nrn;
                mu = (mu * 0.1).max(1e-12);
                accepted = true;
                break;
            }
            mu = mu * 10.0 + 1e-6;
        }
        if !accepted {
            break;
        }
        // Far beyond the Maxwell bound: would be rejected.
        let kk = match e {
            Ext::C1 { par, .. } | Ext::C2 { par, .. } => par.complete_k(),
            _ => f64::INFINITY,
        };
        if z[2] > 1.3 * 4.0 * kk {
            return None;
        }
    }
    let res = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (res <= tol).then_some((e, z))
}
