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
        match lm_weighted(w, qs, 10, rw) {
            Some(l) if l.res <= 1e-10 && l.w[3] > 0.0 => {
                its += l.iterations;
                w = l.w;
                s = sn;
                h = (2.0 * h).min(0.5);
            }
            _ => {
                h *= 0.5;
                if h < 1e-3 {
                    return None;
                }
            }
        }
    }
    let mut l = lm_weighted(w, q, max_it, rw)?;
    l.iterations += its;
    Some(l)
}
