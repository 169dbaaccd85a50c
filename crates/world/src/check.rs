//! Collision checking of footprints along whole paths, without tunnelling.
//!
//! **Bound.** Along a car path parametrized by arc length `s` the reference
//! point moves at unit speed and the heading at rate `|θ'| ≤ 1/R`. A body
//! point at distance `≤ ρ` ([`Footprint::reach`]) from the reference point
//! therefore moves by at most `δ(1 + ρ/R)` while `s` advances by `δ`. The
//! clearance (distance between the footprint and the obstacles ∪ the
//! complement of the bounds) is 1-Lipschitz in that displacement, so from a
//! sample with clearance `c`
//!
//! ```text
//! clearance(s + σ) ≥ c − σ(1 + ρ/R)   for 0 ≤ σ ≤ δ.
//! ```
//!
//! [`check_path`] steps by `δ = (c − m/2)/(1 + ρ/R)` and rejects a sample
//! with `c < m` (the margin `m > 0`), so every step is at least
//! `m / (2(1 + ρ/R))` (the walk terminates) and the clearance along the
//! *whole* path, not only at samples, is at least `m/2`; the exact lower
//! bound `min (c − δ(1 + ρ/R))` is reported as
//! [`Clearance::certified`]. No tolerance, no tunnelling.
//!
//! **Cheap samples.** Any lower bound of the clearance serves as `c` in
//! the step above. In a world of many obstacles
//! ([`World::prefers_field`]), each sample first takes the distance field's bound
//! ([`World::clearance_lower_bound`], a few dozen look-ups); when it is at
//! least the margin it is used as it is (a smaller step, at a fraction of
//! the cost of an exact evaluation), otherwise the
//! exact clearance ([`World::clearance`]) is evaluated. Exact evaluations
//! are thus made only near obstacles, where they decide; a sample is
//! rejected only on an exact clearance below `m`.

use crate::world::{Footprint, World};
use hitch_car::Path;

/// The clearance certificate of a collision-free path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Least exact clearance over the samples evaluated exactly and the
    /// sample of least bound (module docs): an upper bound of the true
    /// least clearance, close to it where samples are dense, i.e. near
    /// obstacles.
    pub sampled: f64,
    /// Proven lower bound of the clearance over the whole path (`≥ m/2`).
    pub certified: f64,
    /// Number of clearance evaluations.
    pub samples: usize,
}

impl Clearance {
    /// The certificate of an empty set of paths (`+∞` clearances).
    pub const NONE: Clearance = Clearance {
        sampled: f64::INFINITY,
        certified: f64::INFINITY,
        samples: 0,
    };

    /// The certificate of two consecutive pieces.
    pub fn merge(self, other: Clearance) -> Clearance {
        Clearance {
            sampled: self.sampled.min(other.sampled),
            certified: self.certified.min(other.certified),
            samples: self.samples + other.samples,
        }
    }
}

/// Checks `path` for the body `footprint` with margin `margin > 0` (see the
/// module docs): `Some` certificate if every sample has clearance `≥ margin`,
/// `None` at the first sample that does not (or for a non-positive or
/// non-finite margin or radius).
pub fn check_path(
    world: &World,
    footprint: &Footprint,
    path: &Path,
    margin: f64,
) -> Option<Clearance> {
    check_path_from(world, footprint, path, margin, None)
}

/// [`check_path`] with the clearance at the path's start already known:
/// `start`, a lower bound of [`World::clearance`] at `path.pose_at(0)`
/// (for instance its exact value, computed once for every path that
/// leaves one pose), is used as the first sample instead of evaluating
/// it (`None`: evaluated as in [`check_path`]). The certificate is as
/// sound as that bound; a search checking many short paths from one pose
/// saves one clearance evaluation per path.
pub fn check_path_from(
    world: &World,
    footprint: &Footprint,
    path: &Path,
    margin: f64,
    start: Option<f64>,
) -> Option<Clearance> {
    let radius = path.radius();
    if !(margin.is_finite() && margin > 0.0 && radius.is_finite() && radius > 0.0) {
        return None;
    }
    let k = 1.0 + footprint.reach() / radius;
    let length = path.length();
    if !length.is_finite() {
        return None;
    }
    let mut out = Clearance::NONE;
    let mut s = 0.0;
    // The sample of least bound, when bounds were used (re-evaluated
    // exactly at the end, so that `sampled` is an exact clearance).
    let mut least_bound: Option<(f64, f64)> = None;
    // A bound at or above the margin is used as it is.
    let enough = margin;
    let use_field = world.prefers_field();
    let mut first = start;
    loop {
        if let Some(c) = first.take() {
            // The caller's bound of the first sample.
            out.samples += 1;
            if c.is_nan() || c < margin {
                return None;
            }
            out.sampled = out.sampled.min(c);
            if s >= length {
                out.certified = out.certified.min(c);
                return Some(out);
            }
            let delta = ((c - 0.5 * margin) / k * (1.0 - 1e-9)).min(length - s);
            out.certified = out.certified.min(c - delta * k);
            s = if length - s - delta <= 1e-12 * (1.0 + length) {
                length
            } else {
                s + delta
            };
            continue;
        }
        let q = path.pose_at(s);
        let lb = if use_field {
            world.clearance_lower_bound(footprint, q)
        } else {
            0.0
        };
        let c = if use_field && lb >= enough {
            if least_bound.is_none_or(|(b, _)| lb < b) {
                least_bound = Some((lb, s));
            }
            lb
        } else {
            let c = world.clearance(footprint, q);
            out.sampled = out.sampled.min(c);
            c
        };
        out.samples += 1;
        if c.is_nan() || c < margin {
            return None;
        }
        if s >= length {
            if let Some((_, at)) = least_bound {
                out.sampled = out
                    .sampled
                    .min(world.clearance(footprint, path.pose_at(at)));
            }
            out.certified = out.certified.min(c);
            return Some(out);
        }
        // The factor 1 − 1e-9 keeps the certified bound ≥ m/2 under rounding.
        let delta = ((c - 0.5 * margin) / k * (1.0 - 1e-9)).min(length - s);
        out.certified = out.certified.min(c - delta * k);
        s = if length - s - delta <= 1e-12 * (1.0 + length) {
            length
        } else {
            s + delta
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Obstacle;
    use hitch_car::{Pose, reeds_shepp};

    #[test]
    fn a_thin_wall_is_not_tunnelled() {
        // A 1 mm wall across a straight drive: a fixed step of 0.5 would miss it.
        let mut w = World::new([-10.0, -10.0, 30.0, 10.0]).unwrap();
        w.add(
            Obstacle::Polygon {
                points: vec![[10.0, -5.0], [10.001, -5.0], [10.001, 5.0], [10.0, 5.0]],
            },
            "wall",
        )
        .unwrap();
        let car = Footprint::Rectangle {
            length: 1.0,
            width: 0.5,
            rear_overhang: 0.25,
        };
        let p = reeds_shepp::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(20.0, 0.0, 0.0), 2.0)
            .unwrap();
        assert!(check_path(&w, &car, &p, 1e-3).is_none());
        let q =
            reeds_shepp::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(8.0, 0.0, 0.0), 2.0).unwrap();
        let c = check_path(&w, &car, &q, 1e-3).unwrap();
        assert!(c.certified >= 0.5e-3 && c.certified <= c.sampled);
        assert!(c.samples > 1);
        assert!((c.sampled - (10.0 - 8.75)).abs() < 1e-9, "{c:?}");
    }
}
