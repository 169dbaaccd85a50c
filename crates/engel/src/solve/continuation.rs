//! Continuation in the target: from a start that reaches its own end point
//! κ₀ exactly, follow κ₀ → q, halving the step when the corrector does not
//! converge.

use super::newton::{Lm, lm_weighted};
use super::normal::W;
use crate::group::Point;

/// Predictor–corrector continuation from a start w₀ (which reaches κ₀) to
/// the target q along the segment κ₀ → q, halving the step when the
/// corrector does not converge; polishes on q at the end.
pub(super) fn continuation(w0: W, key0: Point, q: Point, max_it: usize) -> Option<Lm> {
    continuation_w(w0, key0, q, max_it, [1.0; 4])
}

/// [`continuation`] with row weights (the blow-up near the abnormal lines).
pub(super) fn continuation_w(
    w0: W,
    key0: Point,
    q: Point,
    max_it: usize,
    rw: [f64; 4],
) -> Option<Lm> {
    let (w, its) = follow(w0, key0, q, 1e-3, |w, qs| {
        lm_weighted(w, qs, 10, rw).filter(|l| l.res <= 1e-10 && l.w[3] > 0.0)
    })?;
    let mut l = lm_weighted(w, q, max_it, rw)?;
    l.iterations += its;
    Some(l)
}

/// The homotopy of every continuation of the solver: follow the targets
/// q_s = κ₀ + s(q − κ₀), s from 0 to 1, from a point `w0` that reaches κ₀.
/// Each step is corrected by `correct(w, q_s)`, which returns the corrected
/// point only if it accepts it; steps in s start at ¼, double after a
/// success (up to ½) and halve after a failure, and the path is given up
/// when a step falls below `min_step`. Returns the point at s = 1 and the
/// iterations the corrections spent.
pub(super) fn follow(
    w0: W,
    key0: Point,
    q: Point,
    min_step: f64,
    mut correct: impl FnMut(W, Point) -> Option<Lm>,
) -> Option<(W, usize)> {
    let mut w = w0;
    let (mut s, mut h) = (0.0_f64, 0.25_f64);
    let mut its = 0;
    while s < 1.0 {
        let sn = (s + h).min(1.0);
        let qs = [
            key0[0] + sn * (q[0] - key0[0]),
            key0[1] + sn * (q[1] - key0[1]),
            key0[2] + sn * (q[2] - key0[2]),
            key0[3] + sn * (q[3] - key0[3]),
        ];
        match correct(w, qs) {
            Some(l) => {
                its += l.iterations;
                w = l.w;
                s = sn;
                h = (2.0 * h).min(0.5);
            }
            None => {
                h *= 0.5;
                if h < min_step {
                    return None;
                }
            }
        }
    }
    Some((w, its))
}
