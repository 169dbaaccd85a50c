//! Markov's problem (Markov 1887, the first of his four railway problems):
//! the shortest forward path of curvature `≤ 1/R` from a pose to a **point**,
//! the final heading free.
//!
//! The answer is a word `CS` (an arc, then the tangent line to the point) or
//! `CC` (two arcs; used when the point is inside a turning circle, where no
//! tangent exists). In the normalized frame (start `(0, 0, 0)`, `R = 1`,
//! point `p`), with the left circle centred at `c₁ = (0, 1)`:
//!
//! * `LS`: `D = |p − c₁| ≥ 1`, straight length `u = √(D² − 1)`, arc
//!   `t = (∠(p − c₁) + atan2(1, u)) mod 2π`.
//! * `LR`: the right circle after the switch is centred at
//!   `c₂ = c₁ + 2(cos β, sin β)` with `|p − c₂| = 1`, so
//!   `β = ∠(p − c₁) ± γ`, `cos γ = (3 + D²)/(4D)`, feasible for
//!   `1 ≤ D ≤ 3`; `t = (β + π/2) mod 2π`, and the second arc runs clockwise
//!   from the switch to `p`.
//! * `RS`, `RL`: mirrored.
//!
//! All candidates are integrated and must reach the point.

use crate::angle::wrap_2pi;
use crate::error::Error;
use crate::path::{Candidates, Model, Path, Steer};
use crate::pose::{Pose, check_point, check_pose, check_radius};
use crate::prec::FEAS_TOL;
use crate::raw::{Raw, RawList, polar, sqrt_diff_sq};
use std::f64::consts::{FRAC_PI_2, PI};

use Steer::{Left as L, Right as R, Straight as S};

/// The four Markov words, in the order of [`candidates`] before sorting.
pub const WORDS: [&str; 4] = ["LS", "RS", "LR", "RL"];

fn ls(x: f64, y: f64, out: &mut RawList<12>, mirror: bool) {
    let (d, psi) = polar(x, y - 1.0);
    let Some(u) = sqrt_diff_sq(d, 1.0) else {
        return;
    };
    let t = wrap_2pi(psi + 1.0f64.atan2(u));
    push(out, Raw::new(&[L, S], &[t, u]), mirror);
}

fn lr(x: f64, y: f64, out: &mut RawList<12>, mirror: bool) {
    let (d, psi) = polar(x, y - 1.0);
    if !(1.0 - FEAS_TOL..=3.0 + FEAS_TOL).contains(&d) || d == 0.0 {
        return;
    }
    let g = ((3.0 + d * d) / (4.0 * d)).min(1.0).acos();
    for beta in [psi + g, psi - g] {
        let (sb, cb) = beta.sin_cos();
        let (c2x, c2y) = (2.0 * cb, 1.0 + 2.0 * sb);
        let t = wrap_2pi(beta + FRAC_PI_2);
        let a = (y - c2y).atan2(x - c2x);
        let v = wrap_2pi(beta + PI - a);
        push(out, Raw::new(&[L, R], &[t, v]), mirror);
    }
}

#[inline]
fn push(out: &mut RawList<12>, r: Raw, mirror: bool) {
    out.push(if mirror { r.mirrored() } else { r });
}

fn normalize(start: Pose, x: f64, y: f64, radius: f64) -> Result<(f64, f64), Error> {
    check_pose("start", start)?;
    if !(x.is_finite() && y.is_finite()) {
        return Err(Error::NonFinitePoint { x, y });
    }
    check_point("goal.x", "goal.y", x, y)?;
    check_radius(radius)?;
    let g = Pose::new(x, y, start.theta)
        .relative_to(start)
        .scaled(1.0 / radius);
    if !(g.x.is_finite() && g.y.is_finite()) {
        return Err(Error::Overflow {
            dx: x - start.x,
            dy: y - start.y,
            radius,
        });
    }
    Ok((g.x, g.y))
}

fn raw_candidates(x: f64, y: f64) -> RawList<12> {
    let mut out = RawList::new();
    ls(x, y, &mut out, false);
    ls(x, -y, &mut out, true);
    lr(x, y, &mut out, false);
    lr(x, -y, &mut out, true);
    // The start itself: the empty word (kept as a zero-length `LS`).
    if x == 0.0 && y == 0.0 {
        out.push(Raw::new(&[L, S], &[0.0, 0.0]));
    }
    out
}

/// The shortest forward path of curvature `≤ 1/radius` from `start` to the
/// point `(x, y)`, any final heading: a word `LS`, `RS`, `LR` or `RL`.
///
/// # Errors
/// [`Error::NonFinitePose`], [`Error::NonFinitePoint`],
/// [`Error::InvalidRadius`], [`Error::Overflow`].
///
/// # Example
/// ```
/// use hitch_car::{Pose, dubins};
/// // A point behind the car and close: two arcs.
/// let p = dubins::shortest_to_point(Pose::new(0.0, 0.0, 0.0), -0.5, 0.2, 1.0)?;
/// assert!(p.word() == "RL" || p.word() == "LR");
/// let e = p.end_pose();
/// assert!((e.x + 0.5).abs() < 1e-9 && (e.y - 0.2).abs() < 1e-9);
/// # Ok::<(), hitch_car::Error>(())
/// ```
pub fn shortest(start: Pose, x: f64, y: f64, radius: f64) -> Result<Path, Error> {
    let (gx, gy) = normalize(start, x, y, radius)?;
    let mut list = raw_candidates(gx, gy);
    match list.best_by(|r| r.total, |r| r.verify_point(gx, gy)) {
        Some(r) => r.to_path(start, radius, Model::Markov),
        None => Err(Error::NoPath {
            x: gx,
            y: gy,
            theta: f64::NAN,
        }),
    }
}

/// Every feasible Markov word (the shortest variant of each), verified,
/// sorted by length.
pub fn candidates(start: Pose, x: f64, y: f64, radius: f64) -> Result<Candidates<4>, Error> {
    let (gx, gy) = normalize(start, x, y, radius)?;
    let list = raw_candidates(gx, gy);
    let mut best: [Option<Raw>; 4] = [None; 4];
    for r in list.as_slice() {
        if !r.verify_point(gx, gy) {
            continue;
        }
        let w = r.to_path(start, radius, Model::Markov)?.word();
        if let Some(i) = WORDS.iter().position(|x| w == *x)
            && best[i].is_none_or(|b| r.total < b.total)
        {
            best[i] = Some(*r);
        }
    }
    let mut out = Candidates::new();
    for r in best.iter().flatten() {
        out.push(r.to_path(start, radius, Model::Markov)?);
    }
    out.sort_by_length();
    Ok(out)
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these tests
mod tests {
    use super::*;

    #[test]
    fn ahead_behind_inside() {
        let p = shortest(Pose::ORIGIN, 3.0, 0.0, 1.0).unwrap();
        assert!((p.length() - 3.0).abs() < 1e-12, "{p}");
        let p = shortest(Pose::ORIGIN, 0.0, 0.0, 1.0).unwrap();
        assert_eq!(p.length(), 0.0);
        // Inside the left circle: LS impossible, CC or RS.
        let p = shortest(Pose::ORIGIN, 0.1, 0.5, 1.0).unwrap();
        assert!(p.word() == "RL" || p.word() == "RS", "{p}");
        // On the left circle: a pure arc.
        let p = shortest(Pose::ORIGIN, 1.0, 1.0, 1.0).unwrap();
        assert!((p.length() - FRAC_PI_2).abs() < 1e-9, "{p}");
    }
}
