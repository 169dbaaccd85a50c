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
//! a named slack (`FEAS_TOL = 1e-12`), and the chosen path is integrated and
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
use crate::raw::{Raw, fast_hypot, sqrt_diff_sq};
use std::f64::consts::{FRAC_PI_2, PI};

pub use crate::markov::shortest as shortest_to_point;

use Steer::{Left as L, Right as R, Straight as S};

/// The six Dubins words, in the order of [`candidates`] before sorting.
pub const WORDS: [&str; 6] = ["LSL", "RSR", "LSR", "RSL", "LRL", "RLR"];

/// Below this centre distance the direction of `polar` is noise: try the
/// single-arc reading too.
const SAME_CIRCLE: f64 = 1e-6;

/// How the last arc follows from the first in a word.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// `CSC` with equal letters: `v = φ − t`.
    Same,
    /// `CSC` with opposite letters: `v = t − φ`.
    Cross,
    /// `CCC`: `v = φ − t + u`.
    Ccc,
    /// The single-arc reading of `LSL`/`RSR` (goal on the start circle):
    /// `t = 0`, `v = φ`.
    Arc,
}

/// One Dubins candidate, prepared up to the single `atan2` that fixes its
/// first arc: `t = wrap(atan2(ay, ax) + add)`.
#[derive(Debug, Clone, Copy)]
struct Prep {
    word: usize,
    kind: Kind,
    ay: f64,
    ax: f64,
    add: f64,
    u: f64,
    phi: f64,
}

const STEER: [[Steer; 3]; 6] = [
    [L, S, L],
    [R, S, R],
    [L, S, R],
    [R, S, L],
    [L, R, L],
    [R, L, R],
];

impl Prep {
    /// The three lengths, given the value of the `atan2` (exact, or the
    /// approximation for a lower bound).
    #[inline]
    fn lens(&self, angle: f64) -> [f64; 3] {
        match self.kind {
            Kind::Same => {
                let t = wrap_2pi(angle);
                [t, self.u, wrap_2pi(self.phi - t)]
            }
            Kind::Cross => {
                let t = wrap_2pi(angle);
                [t, self.u, wrap_2pi(t - self.phi)]
            }
            Kind::Ccc => {
                let t = wrap_2pi(angle + self.add);
                [t, self.u, wrap_2pi(self.phi - t + self.u)]
            }
            Kind::Arc => [0.0, self.u, wrap_2pi(self.phi)],
        }
    }

    /// The exact `atan2` (unused for the single-arc reading).
    #[inline]
    fn angle(&self) -> f64 {
        if self.kind == Kind::Arc {
            0.0
        } else {
            self.ay.atan2(self.ax)
        }
    }

    #[inline]
    fn exact(&self) -> Raw {
        Raw::new(&STEER[self.word], &self.lens(self.angle()))
    }
}

/// All candidates of the normalized goal (`word` indexes [`WORDS`]): at
/// most 4 `CSC`, 4 `CCC` and 2 single-arc readings.
fn prepare(goal: &Goal) -> ([Prep; 10], usize) {
    let none = Prep {
        word: 0,
        kind: Kind::Arc,
        ay: 0.0,
        ax: 0.0,
        add: 0.0,
        u: f64::INFINITY,
        phi: 0.0,
    };
    let mut out = [none; 10];
    let mut n = 0;
    let (g, sp0, cp) = (goal.pose, goal.sp, goal.cp);
    // The mirrored query (x, −y, −φ) has sin(−φ) = −sin φ.
    for (mirror, y, phi, sp) in [(0, g.y, g.theta, sp0), (1, -g.y, -g.theta, -sp0)] {
        let x = g.x;
        // LSL (RSR mirrored): the centres (0, 1) and (x − sin φ, y + cos φ);
        // `(u, t) = polar(x − sin φ, y − 1 + cos φ)`.
        let (ex, ey) = (x - sp, y - 1.0 + cp);
        let u = fast_hypot(ex, ey);
        out[n] = Prep {
            word: mirror,
            kind: Kind::Same,
            ay: ey,
            ax: ex,
            add: 0.0,
            u,
            phi,
        };
        n += 1;
        if u < SAME_CIRCLE {
            out[n] = Prep {
                word: mirror,
                kind: Kind::Arc,
                ay: 0.0,
                ax: 0.0,
                add: 0.0,
                u,
                phi,
            };
            n += 1;
        }
        // LSR (RSL mirrored): `(u₁, t₁) = polar(x + sin φ, y − 1 − cos φ)`,
        // `u = √(u₁² − 4)`, `t = t₁ + atan2(2, u)`, as one atan2 of the
        // product `(cx + i cy)(u + 2i)`.
        let (cx, cy) = (x + sp, y - 1.0 - cp);
        let q = cx * cx + cy * cy;
        let u_lsr = if q > 1e-290 && q < 1e290 {
            // One square root: u = √(u₁² − 4).
            if q >= 4.0 * (1.0 - 2.0 * FEAS_TOL) {
                Some((q - 4.0).max(0.0).sqrt())
            } else {
                None
            }
        } else {
            sqrt_diff_sq(cx.hypot(cy), 2.0)
        };
        if let Some(u) = u_lsr {
            let (ax, ay) = (cx * u - 2.0 * cy, cy * u + 2.0 * cx);
            out[n] = Prep {
                word: 2 + mirror,
                kind: Kind::Cross,
                ay,
                ax,
                add: 0.0,
                u,
                phi,
            };
            n += 1;
        }
        // LRL (RLR mirrored): the middle centre c2 = c1 + 2 e(ψ ± γ),
        // cos γ = d/4, d = |c3 − c1|. The triangle c1 c2 c3 is isosceles, so
        // c3 − c2 = 2 e(ψ ∓ γ): the middle arc runs clockwise from the
        // direction ψ ± γ + π to ψ ∓ γ, a length π ± 2γ; t = ψ ± γ + π/2.
        // c3 − c1 is the LSL vector (ex, ey), of length u.
        let (dx, dy, d) = (ex, ey, u);
        if d <= 4.0 * (1.0 + FEAS_TOL) {
            let gam = (d / 4.0).min(1.0).acos();
            for s in [1.0, -1.0] {
                let um = wrap_2pi(PI + 2.0 * s * gam);
                out[n] = Prep {
                    word: 4 + mirror,
                    kind: Kind::Ccc,
                    ay: dy,
                    ax: dx,
                    add: s * gam + FRAC_PI_2,
                    u: um,
                    phi,
                };
                n += 1;
            }
        }
    }
    (out, n)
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
    let (preps, n) = prepare(&goal);
    // Exact lengths (one atan2 each) for every candidate, then the shortest
    // is integrated and must reach the goal, else the next is tried. (Lower
    // bounds to skip candidates were measured slower: the branches cost
    // more than the atan2s they save.)
    let mut lens = [[0.0f64; 3]; 10];
    let mut tot = [f64::INFINITY; 10];
    for k in 0..n {
        lens[k] = preps[k].lens(preps[k].angle());
        tot[k] = lens[k][0] + lens[k][1] + lens[k][2];
    }
    let mut best: Option<Raw> = None;
    for _ in 0..n {
        let mut i = 0;
        for k in 1..n {
            if tot[k] < tot[i] {
                i = k;
            }
        }
        if !tot[i].is_finite() {
            break;
        }
        tot[i] = f64::INFINITY;
        let r = Raw::new(&STEER[preps[i].word], &lens[i]);
        if r.verify(&goal) {
            best = Some(r);
            break;
        }
    }
    match best {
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
    let (preps, n) = prepare(&goal);
    let mut best: [Option<Raw>; 6] = [None; 6];
    for p in &preps[..n] {
        let r = p.exact();
        if !r.verify(&goal) {
            continue;
        }
        if best[p.word].is_none_or(|b| r.total < b.total) {
            best[p.word] = Some(r);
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
