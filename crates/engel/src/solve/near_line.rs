//! The neighbourhood of the abnormal lines (0, ±T, 0, ±T³/6): the test
//! that a target is near one, the row weights of the blow-up, and the
//! linearized starts (`docs/math/engel.md#abnormal-lines`).

use super::accept::acceptable;
use super::continuation::continuation_w;
use super::newton::{Lm, lm_weighted};
use super::normal::{W, norm_inf, residual_of, residual_w};
use crate::exp::unit_map;
use crate::group::Point;
use std::f64::consts::PI;

/// Deviation of a normalized target from the abnormal lines
/// (0, ±T, 0, ±T³/6) (the X₂ lines, C4/C5 limits), and the weights of the
/// blow-up: x, z are first order in the deviation, y, v second order.
pub(super) fn near_line(q: Point) -> Option<(f64, [f64; 4])> {
    near_line_within(q, 0.05)
}

pub(super) fn near_line_within(q: Point, tol: f64) -> Option<(f64, [f64; 4])> {
    let eps = q[0].abs().max(q[2].abs() / q[1].abs().max(1e-300));
    let t = q[1].abs();
    let dv = (q[3] - q[1].powi(3) / 6.0).abs();
    if eps < tol && t > 0.5 && dv < 0.2 {
        let e = eps.max(1e-300);
        // Rows (x, y, z, v): 1/ε on the first-order x, z; 1/ε² on the
        // second-order y − T, v − T³/6.
        Some((eps, [1.0 / e, 1.0 / (e * e), 1.0 / e, 1.0 / (e * e)]))
    } else {
        None
    }
}

/// Starts near the abnormal line along ±y: for a scan of α̂, the first-order
/// (θ, ĉ) from the linearization of G at the line (θ = 0 or π, ĉ = 0), then
/// the blown-up Levenberg–Marquardt. Returns the accepted candidates.
pub(super) fn line_starts(q: Point, rw: [f64; 4], max_it: usize) -> Vec<Lm> {
    let th0 = if q[1] > 0.0 { 0.0 } else { PI };
    let t = q[1].abs();
    let mut out = Vec::new();
    let mut guesses: Vec<(f64, W)> = Vec::new();
    for i in 0..=48 {
        let s = -7.0 + 14.0 * i as f64 / 48.0;
        let ah = s.sinh() * 10.0;
        let Some((g, j)) = unit_map(th0, 0.0, ah) else {
            continue;
        };
        // (x/T, z/T²) = A (δθ, ĉ).
        let (a11, a12, a21, a22) = (j[0][0], j[1][0], j[0][2], j[1][2]);
        let det = a11 * a22 - a12 * a21;
        if det == 0.0 || !det.is_finite() {
            continue;
        }
        let (bx, bz) = (q[0] / t, q[2] / (t * t));
        let dth = (bx * a22 - a12 * bz) / det;
        let dc = (a11 * bz - a21 * bx) / det;
        let w = [th0 + dth, dc, ah, t / g[1].abs().max(1e-300)];
        if let Some((r, _)) = residual_w(w, q, rw) {
            guesses.push((norm_inf(&r), w));
        }
    }
    guesses.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (_, w) in guesses.into_iter().take(6) {
        let Some(l) = lm_weighted(w, q, max_it, rw) else {
            continue;
        };
        if acceptable(&l) {
            out.push(l);
            break;
        }
        // Stuck: continue from the point it reaches.
        if l.res < 1e-2
            && let Some((r, _)) = residual_of(l.w, q)
        {
            let key0 = [q[0] + r[0], q[1] + r[1], q[2] + r[2], q[3] + r[3]];
            if let Some(c) = continuation_w(l.w, key0, q, max_it, rw)
                && acceptable(&c)
            {
                out.push(c);
                break;
            }
        }
    }
    out
}
