//! The local solvers of the covector chart: Levenberg–Marquardt with a
//! step-size limit and a positivity constraint ([`lm_core`]), and full
//! Newton steps with column equilibration ([`scaled_newton_step`],
//! [`newton_polish`]).
//!
//! These loops are not `hitch_core::lm`: they measure the residual in the
//! max norm of the *unweighted* rows while stepping on the weighted ones,
//! damp by μ(diag JᵀJ + 1e-12) with an LU solve, limit each step by a
//! radius that grows with |ĉ| and √|α̂|, halve a coordinate that would turn
//! non-positive, give up after 12 damping trials, and wrap θ at the end.
//! The core solver expresses none of these, and every answer of the
//! solver depends on them bit for bit. [`newton_polish`] is no core solve
//! either: it takes full column-equilibrated Newton steps only while the
//! max-norm residual falls and returns the relative T-component of the
//! last step computed — the length-convergence test of the certificate.

use super::normal::{W, norm_inf, residual_w, unweighted};
use crate::covector::wrap;
use crate::group::Point;

/// One Newton step `d` solving `J d = −r` for a 4 × 4 Jacobian given by its
/// columns `j[k] = ∂r/∂w_k`, with column equilibration (each column scaled
/// by 1/‖column‖∞ before the LU solve, the step scaled back after): the
/// columns of the blown-up Jacobians differ by many orders of magnitude.
/// `None` when the scaled matrix is singular.
pub(super) fn scaled_newton_step(j: &[Point; 4], r: &Point) -> Option<[f64; 4]> {
    use nalgebra::{Matrix4, Vector4};
    let mut cs = [1.0; 4];
    for (k, col) in j.iter().enumerate() {
        let n = norm_inf(col);
        if n > 0.0 && n.is_finite() {
            cs[k] = 1.0 / n;
        }
    }
    let jm = Matrix4::from_fn(|i, k| j[k][i] * cs[k]);
    let d = jm.lu().solve(&Vector4::from_fn(|i, _| -r[i]))?;
    Some([d[0] * cs[0], d[1] * cs[1], d[2] * cs[2], d[3] * cs[3]])
}

pub(super) struct Lm {
    pub(super) w: W,
    pub(super) res: f64,
    pub(super) iterations: usize,
}

/// Levenberg–Marquardt on r(w) = δ_T G(θ, ĉ, α̂) − q.
pub(super) fn lm(w0: W, q: Point, max_it: usize) -> Option<Lm> {
    lm_weighted(w0, q, max_it, [1.0; 4])
}
/// Levenberg–Marquardt on diag(rw) r(w); the returned `res` is unweighted.
pub(super) fn lm_weighted(w0: W, q: Point, max_it: usize, rw: [f64; 4]) -> Option<Lm> {
    lm_core(w0, max_it, rw, |w| residual_w(*w, q, rw), 3, true)
}

/// Levenberg–Marquardt on a residual function `f` (already weighted by
/// `rw`); unknown `pos` must stay positive; `wrap0` wraps `w[0]` at the end.
pub(super) fn lm_core<F>(
    w0: W,
    max_it: usize,
    rw: [f64; 4],
    f: F,
    pos: usize,
    wrap0: bool,
) -> Option<Lm>
where
    F: Fn(&W) -> Option<(Point, [Point; 4])>,
{
    use nalgebra::{Matrix4, Vector4};
    let mut w = w0;
    let (mut r, mut j) = f(&w)?;
    let mut cost = norm_inf(&r);
    let mut mu = 1e-6;
    let mut it = 0;
    while it < max_it {
        it += 1;
        if unweighted(&r, rw) <= 1e-15 {
            break;
        }
        let jm = Matrix4::from_fn(|i, k| j[k][i]);
        let rv = Vector4::from_fn(|i, _| r[i]);
        let jtj = jm.transpose() * jm;
        let g = jm.transpose() * rv;
        let mut accepted = false;
        for _ in 0..12 {
            let mut a = jtj;
            for d in 0..4 {
                a[(d, d)] += mu * (jtj[(d, d)] + 1e-12);
            }
            let Some(step) = a.lu().solve(&(-g)) else {
                mu *= 10.0;
                continue;
            };
            // Trust region on the step, and T > 0.
            let mut sc = 1.0_f64;
            let size = step.amax();
            let lim = 2.0 + 0.5 * w[1].abs().max(w[2].abs().sqrt());
            if size > lim {
                sc = lim / size;
            }
            let mut nw = [
                w[0] + sc * step[0],
                w[1] + sc * step[1],
                w[2] + sc * step[2],
                w[3] + sc * step[3],
            ];
            if nw[pos] <= 0.0 {
                nw[pos] = 0.5 * w[pos];
            }
            if let Some((nr, nj)) = f(&nw) {
                let nc = norm_inf(&nr);
                if nc < cost || unweighted(&nr, rw) <= 1e-15 {
                    let small = (0..4).all(|i| (nw[i] - w[i]).abs() <= 1e-15 * (1.0 + w[i].abs()));
                    w = nw;
                    r = nr;
                    j = nj;
                    cost = nc;
                    mu = (mu / 5.0).max(1e-12);
                    accepted = true;
                    if small {
                        if wrap0 {
                            w[0] = wrap(w[0]);
                        }
                        return Some(Lm {
                            w,
                            res: unweighted(&r, rw),
                            iterations: it,
                        });
                    }
                    break;
                }
            }
            mu *= 8.0;
        }
        if !accepted {
            break;
        }
    }
    if wrap0 {
        w[0] = wrap(w[0]);
    }
    Some(Lm {
        w,
        res: unweighted(&r, rw),
        iterations: it,
    })
}

/// Full Newton steps on the row-weighted residual from w₀ while the weighted
/// residual falls. Returns the final point, its unweighted residual and the
/// relative length correction |δT|/T of the Newton step computed there (a
/// first-order estimate of the remaining length error: the length is only
/// accepted as converged when this is ≤ [`crate::prec::LENGTH_CONVERGED`]).
pub(super) fn newton_polish(w0: W, q: Point, rw: [f64; 4], steps: usize) -> Option<(W, f64, f64)> {
    let mut w = w0;
    let (mut r, mut j) = residual_w(w, q, rw)?;
    let mut cost = norm_inf(&r);
    let mut est = f64::INFINITY;
    for _ in 0..steps {
        // Rows are already weighted; columns are equilibrated in the step.
        let Some(d) = scaled_newton_step(&j, &r) else {
            break;
        };
        est = (d[3] / w[3]).abs();
        if !est.is_finite() {
            est = f64::INFINITY;
            break;
        }
        if est <= 1e-15 {
            break;
        }
        let nw = [w[0] + d[0], w[1] + d[1], w[2] + d[2], w[3] + d[3]];
        if nw[3] <= 0.0 {
            break;
        }
        let Some((nr, nj)) = residual_w(nw, q, rw) else {
            break;
        };
        let nc = norm_inf(&nr);
        if nc.is_nan() || nc >= cost {
            break;
        }
        w = nw;
        r = nr;
        j = nj;
        cost = nc;
    }
    w[0] = wrap(w[0]);
    Some((w, unweighted(&r, rw), est))
}
