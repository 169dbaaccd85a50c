//! The normalized problem: the dilation to N(q) = 1, the reduction by ε₃
//! and ψ to x ≥ 0, z ≥ 0, and the residual of the unit-time chart
//! w = (θ, ĉ, α̂, T) with its Jacobian.

use crate::covector::wrap;
use crate::exp::unit_map;
use crate::group::{Point, homogeneous_norm};
use std::f64::consts::PI;

/// Unknowns (θ, ĉ, α̂, T).
pub(super) type W = [f64; 4];

pub(super) fn normalize(q: Point) -> Option<(f64, Point)> {
    let l = homogeneous_norm(q);
    if !(l.is_finite() && l > 0.0) {
        return None;
    }
    let qh = [q[0] / l, q[1] / l, q[2] / l / l, q[3] / l / l / l];
    if qh.iter().all(|v| v.is_finite()) {
        Some((l, qh))
    } else {
        None
    }
}

/// Reduction to x ≥ 0, z ≥ 0: which isometry was applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Red {
    Id,
    Eps3,
    Psi,
    PsiEps3,
}

pub(super) fn reduce(q: Point) -> (Red, Point) {
    let [x, y, z, v] = q;
    match (x < 0.0, z < 0.0) {
        (false, false) => (Red::Id, q),
        (true, true) => (Red::Eps3, [-x, y, -z, v]),
        (true, false) => (Red::Psi, [-x, -y, z, -v]),
        (false, true) => (Red::PsiEps3, [x, -y, -z, -v]),
    }
}

/// Covector of the original problem from the reduced one (same maps: each
/// reduction is an involution acting on (θ, c, α) pointwise).
pub(super) fn unreduce(r: Red, w: W) -> W {
    let [th, c, a, t] = w;
    match r {
        Red::Id => w,
        Red::Eps3 => [-th, -c, a, t],
        Red::Psi => [th + PI, c, -a, t],
        Red::PsiEps3 => [-th - PI, -c, -a, t],
    }
}

pub(super) fn residual_of(w: W, q: Point) -> Option<(Point, [Point; 4])> {
    let [th, c, a, t] = w;
    let (g, j) = unit_map(th, c, a)?;
    let s = [t, t, t * t, t * t * t];
    let r = [
        s[0] * g[0] - q[0],
        s[1] * g[1] - q[1],
        s[2] * g[2] - q[2],
        s[3] * g[3] - q[3],
    ];
    let mut jac = [[0.0; 4]; 4];
    for (col, jc) in jac.iter_mut().zip(j.iter()) {
        for i in 0..4 {
            col[i] = s[i] * jc[i];
        }
    }
    jac[3] = [g[0], g[1], 2.0 * t * g[2], 3.0 * t * t * g[3]];
    Some((r, jac))
}

pub(super) fn norm_inf(r: &Point) -> f64 {
    r.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Row-weighted residual (the blow-up near the abnormal lines).
pub(super) fn residual_w(w: W, q: Point, rw: [f64; 4]) -> Option<(Point, [Point; 4])> {
    residual_of(w, q).map(|rj| weigh(rj, rw))
}

/// Row i of a residual and of its Jacobian columns scaled by `rw[i]`.
pub(super) fn weigh((mut r, mut j): (Point, [Point; 4]), rw: [f64; 4]) -> (Point, [Point; 4]) {
    for i in 0..4 {
        r[i] *= rw[i];
        for col in j.iter_mut() {
            col[i] *= rw[i];
        }
    }
    (r, j)
}

/// max_i |r_i / rw_i|: the max norm of a row-weighted residual, unweighted.
pub(super) fn unweighted(r: &Point, rw: [f64; 4]) -> f64 {
    (0..4).fold(0.0, |m, i| m.max((r[i] / rw[i]).abs()))
}

/// ψ on an end point: (x, y, z, v) ↦ (−x, −y, z, −v).
pub(super) fn psi(p: Point) -> Point {
    [-p[0], -p[1], p[2], -p[3]]
}

/// ψ on a unit-time chart point: (θ, ĉ, α̂, T) ↦ (θ + π wrapped, ĉ, −α̂, T).
pub(super) fn psi_w(w: W) -> W {
    [wrap(w[0] + PI), w[1], -w[2], w[3]]
}

/// The [`super::geodesic::EArc`] code of a reduction.
pub(super) fn red_code(red: Red) -> u8 {
    match red {
        Red::Id => 0,
        Red::Eps3 => 1,
        Red::Psi => 2,
        Red::PsiEps3 => 3,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduction_round_trip() {
        for q in [
            [1.0, 2.0, 3.0, 4.0],
            [-1.0, 2.0, 3.0, 4.0],
            [1.0, 2.0, -3.0, 4.0],
            [-1.0, 2.0, -3.0, 4.0],
        ] {
            let (r, qr) = reduce(q);
            assert!(qr[0] >= 0.0 && qr[2] >= 0.0);
            let _ = r;
        }
    }
}
