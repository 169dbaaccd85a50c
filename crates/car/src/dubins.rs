//! The Dubins car: forward motion `u₁ = 1`, curvature `|u₂| ≤ 1/R`, fixed
//! final heading (Dubins 1957).
//!
//! Every shortest path is one of the six words `LSL, RSR, LSR, RSL, RLR,
//! LRL`. In the normalized frame (start `(0, 0, 0)`, `R = 1`, goal
//! `(x, y, φ)`), with the left turning circle of the start centred at
//! `(0, 1)`:
//!
//! * `LSL`: the goal's left circle is centred at `(x − sin φ, y + cos φ)`;
//!   `(u, t) = polar(x − sin φ, y − 1 + cos φ)`, then `t ← t mod 2π`,
//!   `v = (φ − t) mod 2π`.
//! * `LSR`: `(u₁, t₁) = polar(x + sin φ, y − 1 − cos φ)`, feasible iff
//!   `u₁ ≥ 2`; `u = √(u₁² − 4)`, `t = (t₁ + atan2(2, u)) mod 2π`,
//!   `v = (t − φ) mod 2π`.
//! * `LRL`: the middle circle is centred at distance 2 from both end
//!   circles (feasible iff their distance `d ≤ 4`); both placements are
//!   tried (the optimal one has a middle arc `> π`).
//! * `RSR`, `RSL`, `RLR`: the same in the mirrored query `(x, −y, −φ)`.
//!
//! Arc lengths are wrapped to `[0, 2π)` by [`crate::angle::wrap_2pi`]
//! (which maps `−1e-17` to `0`, not to a full loop), feasibility tests have
//! the slack [`crate::prec::FEAS_TOL`], and the chosen path is integrated and
//! must end within [`crate::prec::END_TOL`] of the goal; if it does not,
//! the next shortest candidate is taken.
//!
//! Markov's problem (final heading free) is [`shortest_to_point`], see
//! [`crate::markov`].

use crate::angle::wrap_2pi;
use crate::error::Error;
use crate::path::{Candidates, Goal, Model, Path, Steer};
use crate::pose::{Pose, normalize_query};
use crate::prec::FEAS_TOL;
use crate::raw::{Raw, RawList, fast_hypot, polar, sqrt_diff_sq};
use std::f64::consts::{FRAC_PI_2, PI};

pub use crate::markov::shortest as shortest_to_point;

use Steer::{Left as L, Right as R, Straight as S};

/// The six Dubins words, in the order of [`candidates`] before sorting.
pub const WORDS: [&str; 6] = ["LSL", "RSR", "LSR", "RSL", "LRL", "RLR"];

/// Below this centre distance the direction of `polar` is noise: try the
/// single-arc reading too.
const SAME_CIRCLE: f64 = 1e-6;

fn lsl(x: f64, y: f64, phi: f64, sp: f64, cp: f64, out: &mut RawList<12>, mirror: bool) {
    let (u, t) = polar(x - sp, y - 1.0 + cp);
    let t = wrap_2pi(t);
    let v = wrap_2pi(phi - t);
    push(out, Raw::new(&[L, S, L], &[t, u, v]), mirror);
    if u < SAME_CIRCLE {
        push(out, Raw::new(&[L, S, L], &[0.0, u, wrap_2pi(phi)]), mirror);
    }
}

fn lsr(x: f64, y: f64, phi: f64, sp: f64, cp: f64, out: &mut RawList<12>, mirror: bool) {
    let (cx, cy) = (x + sp, y - 1.0 - cp);
    let u1 = fast_hypot(cx, cy);
    let Some(u) = sqrt_diff_sq(u1, 2.0) else {
        return;
    };
    // t = ∠(cx, cy) + atan2(2, u), as one atan2 of the product (cx + i cy)(u + 2i).
    let t = wrap_2pi((cy * u + 2.0 * cx).atan2(cx * u - 2.0 * cy));
    let v = wrap_2pi(t - phi);
    push(out, Raw::new(&[L, S, R], &[t, u, v]), mirror);
}

fn lrl(x: f64, y: f64, phi: f64, sp: f64, cp: f64, out: &mut RawList<12>, mirror: bool) {
    // Centres: c1 = (0, 1), c3 = (x − sin φ, y + cos φ).
    let (d, psi) = polar(x - sp, y + cp - 1.0);
    if d > 4.0 * (1.0 + FEAS_TOL) {
        return;
    }
    // The middle centre c2 = c1 + 2 e(ψ ± γ), cos γ = d/4. The triangle
    // c1 c2 c3 is isosceles, so c3 − c2 = 2 e(ψ ∓ γ): the middle arc runs
    // clockwise from the direction ψ ± γ + π to ψ ∓ γ, a length π ± 2γ.
    let g = (d / 4.0).min(1.0).acos();
    for s in [1.0, -1.0] {
        let beta = psi + s * g;
        let t = wrap_2pi(beta + FRAC_PI_2);
        let u = wrap_2pi(PI + 2.0 * s * g);
        let v = wrap_2pi(phi - t + u);
        push(out, Raw::new(&[L, R, L], &[t, u, v]), mirror);
    }
}

#[inline]
fn push(out: &mut RawList<12>, r: Raw, mirror: bool) {
    out.push(if mirror { r.mirrored() } else { r });
}

/// All raw candidates for the normalized goal `g`.
fn raw_candidates(goal: &Goal) -> RawList<12> {
    let mut out = RawList::new();
    let (g, sp, cp) = (goal.pose, goal.sp, goal.cp);
    // The mirrored query (x, −y, −φ) has sin(−φ) = −sin φ.
    let (x, y, phi) = (g.x, g.y, g.theta);
    lsl(x, y, phi, sp, cp, &mut out, false);
    lsl(x, -y, -phi, -sp, cp, &mut out, true);
    lsr(x, y, phi, sp, cp, &mut out, false);
    lsr(x, -y, -phi, -sp, cp, &mut out, true);
    lrl(x, y, phi, sp, cp, &mut out, false);
    lrl(x, -y, -phi, -sp, cp, &mut out, true);
    out
}

/// The shortest Dubins path from `start` to `goal` with minimal turning
/// radius `radius`.
///
/// The length is `R` times the length of the normalized query
/// `((goal ∘ start⁻¹)/R)`; the returned path, integrated from `start`, ends
/// at `goal` within `1e-10 · (R + length)`.
///
/// # Errors
/// [`Error::NonFinitePose`], [`Error::InvalidRadius`], [`Error::Overflow`]
/// for bad input; [`Error::NoPath`] never in practice (it would be a bug).
///
/// # Example
/// ```
/// use hitch_car::{Pose, dubins};
/// let p = dubins::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(1.0, 1.0, std::f64::consts::FRAC_PI_2), 1.0)?;
/// assert_eq!(p.word(), "LSL");
/// assert!((p.length() - std::f64::consts::FRAC_PI_2).abs() < 1e-12); // a quarter turn, no loop
/// # Ok::<(), hitch_car::Error>(())
/// ```
pub fn shortest(start: Pose, goal: Pose, radius: f64) -> Result<Path, Error> {
    let g = normalize_query(start, goal, radius)?;
    let goal = Goal::new(g);
    let mut list = raw_candidates(&goal);
    match list.best_by(|r| r.total, |r| r.verify(&goal)) {
        Some(r) => r.to_path(start, radius, Model::Dubins),
        None => Err(Error::NoPath {
            x: g.x,
            y: g.y,
            theta: g.theta,
        }),
    }
}

/// The length of the shortest Dubins path (see [`shortest`]).
pub fn distance(start: Pose, goal: Pose, radius: f64) -> Result<f64, Error> {
    shortest(start, goal, radius).map(|p| p.length())
}

/// Every feasible Dubins word (at most one path per word, the shortest of
/// its variants), each verified by integration, sorted by length.
pub fn candidates(start: Pose, goal: Pose, radius: f64) -> Result<Candidates<6>, Error> {
    let g = normalize_query(start, goal, radius)?;
    let goal = Goal::new(g);
    let list = raw_candidates(&goal);
    let mut best: [Option<Raw>; 6] = [None; 6];
    for r in list.as_slice() {
        if !r.verify(&goal) {
            continue;
        }
        let path = r.to_path(start, radius, Model::Dubins)?;
        let w = path.word();
        if let Some(i) = WORDS.iter().position(|x| w == *x)
            && best[i].is_none_or(|b| r.total < b.total)
        {
            best[i] = Some(*r);
        }
    }
    let mut out = Candidates::new();
    for r in best.iter().flatten() {
        out.push(r.to_path(start, radius, Model::Dubins)?);
    }
    out.sort_by_length();
    Ok(out)
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these tests
mod tests {
    use super::*;

    #[test]
    fn quarter_turn_has_no_loop() {
        let p = shortest(Pose::ORIGIN, Pose::new(1.0, 1.0, FRAC_PI_2), 1.0).unwrap();
        assert!((p.length() - FRAC_PI_2).abs() < 1e-12, "{p}");
    }

    #[test]
    fn identity_is_zero() {
        let p = shortest(Pose::new(3.0, -2.0, 1.0), Pose::new(3.0, -2.0, 1.0), 2.0).unwrap();
        assert_eq!(p.length(), 0.0);
        let c = candidates(Pose::ORIGIN, Pose::ORIGIN, 1.0).unwrap();
        assert_eq!(c[0].length(), 0.0);
    }

    #[test]
    fn straight_ahead() {
        let p = shortest(Pose::ORIGIN, Pose::new(5.0, 0.0, 0.0), 1.0).unwrap();
        assert!((p.length() - 5.0).abs() < 1e-12);
    }

    #[test]
    fn candidates_sorted_and_verified() {
        let s = Pose::new(1.0, 2.0, 0.3);
        let g = Pose::new(-4.0, 1.0, -2.0);
        let c = candidates(s, g, 1.5).unwrap();
        assert!(c.len() >= 4);
        for w in c.windows(2) {
            assert!(w[0].length() <= w[1].length());
        }
        for p in c.iter() {
            assert!(p.reaches(g, 1e-10));
        }
        let best = shortest(s, g, 1.5).unwrap();
        assert!((best.length() - c[0].length()).abs() < 1e-12);
    }
}
