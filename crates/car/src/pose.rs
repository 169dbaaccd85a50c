//! Poses of the car and the rigid motions of the plane.

use crate::angle::wrap_pi;
use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A configuration `q = (x, y, θ)` of the car: the midpoint of the rear axle
/// `(x, y)` and the heading `θ` (radians, counter-clockwise from the x axis).
///
/// Headings are not normalized on construction; functions of this crate
/// return headings in `(−π, π]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// x coordinate of the rear-axle midpoint.
    pub x: f64,
    /// y coordinate of the rear-axle midpoint.
    pub y: f64,
    /// Heading θ in radians, counter-clockwise from the x axis.
    pub theta: f64,
}

impl Pose {
    /// The pose `(x, y, θ)`.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Pose { x, y, theta }
    }

    /// The origin `(0, 0, 0)`, the start of every normalized query.
    pub const ORIGIN: Pose = Pose::new(0.0, 0.0, 0.0);

    /// `true` if all three coordinates are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }

    /// `Ok(self)` if finite, else [`Error::NonFinitePose`] naming `which`.
    pub fn check_finite(self, which: &'static str) -> Result<Self, Error> {
        if self.is_finite() {
            Ok(self)
        } else {
            Err(Error::NonFinitePose {
                which,
                x: self.x,
                y: self.y,
                theta: self.theta,
            })
        }
    }

    /// The same pose with its heading wrapped to `(−π, π]`.
    pub fn normalized(self) -> Self {
        Pose {
            theta: wrap_pi(self.theta),
            ..self
        }
    }

    /// Compose rigid motions, `self ∘ local`: the pose that has coordinates
    /// `local` in the frame of `self`,
    /// `(x + x_l cos θ − y_l sin θ, y + x_l sin θ + y_l cos θ, θ + θ_l)`.
    pub fn compose(self, local: Pose) -> Pose {
        let (s, c) = self.theta.sin_cos();
        Pose {
            x: self.x + c * local.x - s * local.y,
            y: self.y + s * local.x + c * local.y,
            theta: wrap_pi(self.theta + local.theta),
        }
    }

    /// The coordinates of `self` in the frame of `origin` (the inverse of
    /// [`Pose::compose`]): `origin.compose(self.relative_to(origin)) == self`.
    /// This is the paper's reduction of a query to a start at `(0, 0, 0)`.
    pub fn relative_to(self, origin: Pose) -> Pose {
        let (s, c) = origin.theta.sin_cos();
        let dx = self.x - origin.x;
        let dy = self.y - origin.y;
        Pose {
            x: c * dx + s * dy,
            y: -s * dx + c * dy,
            theta: wrap_pi(self.theta - origin.theta),
        }
    }

    /// The inverse rigid motion: `self.compose(self.inverse()) == ORIGIN`.
    pub fn inverse(self) -> Pose {
        Pose::ORIGIN.relative_to(self)
    }

    /// Scale the position by `k` (heading unchanged): the change of units
    /// that maps turning radius `R` to `1` is `scaled(1/R)`.
    pub fn scaled(self, k: f64) -> Pose {
        Pose {
            x: self.x * k,
            y: self.y * k,
            theta: self.theta,
        }
    }

    /// Mirror in the x axis: `(x, −y, −θ)`. Exchanges left and right turns.
    pub fn reflected(self) -> Pose {
        Pose {
            x: self.x,
            y: -self.y,
            theta: -self.theta,
        }
    }

    /// Euclidean distance of the positions.
    pub fn distance(self, other: Pose) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    /// Distance of the headings on the circle, in `[0, π]`.
    pub fn heading_distance(self, other: Pose) -> f64 {
        wrap_pi(self.theta - other.theta).abs()
    }
}

impl fmt::Display for Pose {
    /// `(x, y, θ)`; the precision flag applies to each number.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match f.precision() {
            Some(p) => write!(f, "({:.p$}, {:.p$}, {:.p$})", self.x, self.y, self.theta),
            None => write!(f, "({}, {}, {})", self.x, self.y, self.theta),
        }
    }
}

/// Normalize a query: the goal in the start frame, scaled to radius 1.
pub(crate) fn normalize_query(start: Pose, goal: Pose, radius: f64) -> Result<Pose, Error> {
    start.check_finite("start")?;
    goal.check_finite("goal")?;
    check_radius(radius)?;
    let rel = goal.relative_to(start).scaled(1.0 / radius);
    if !rel.is_finite() {
        return Err(Error::Overflow {
            dx: goal.x - start.x,
            dy: goal.y - start.y,
            radius,
        });
    }
    Ok(rel)
}

/// `Ok(())` if the radius is finite and positive.
pub(crate) fn check_radius(radius: f64) -> Result<(), Error> {
    if radius.is_finite() && radius > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidRadius { radius })
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these tests
mod tests {
    use super::*;

    #[test]
    fn compose_and_relative_are_inverse() {
        let a = Pose::new(1.0, -2.0, 0.7);
        let b = Pose::new(-3.0, 0.5, -2.9);
        let r = b.relative_to(a);
        let back = a.compose(r);
        assert!(back.distance(b) < 1e-14 && back.heading_distance(b) < 1e-14);
        let i = a.compose(a.inverse());
        assert!(i.distance(Pose::ORIGIN) < 1e-14 && i.heading_distance(Pose::ORIGIN) < 1e-15);
    }

    #[test]
    fn display() {
        assert_eq!(
            format!("{:.2}", Pose::new(1.0, 2.0, 0.5)),
            "(1.00, 2.00, 0.50)"
        );
    }

    #[test]
    fn normalize_rejects_bad_input() {
        let p = Pose::ORIGIN;
        assert!(matches!(
            normalize_query(p, p, 0.0),
            Err(Error::InvalidRadius { .. })
        ));
        assert!(matches!(
            normalize_query(p, p, f64::NAN),
            Err(Error::InvalidRadius { .. })
        ));
        let bad = Pose::new(f64::INFINITY, 0.0, 0.0);
        assert!(matches!(
            normalize_query(bad, p, 1.0),
            Err(Error::NonFinitePose { which: "start", .. })
        ));
        let big = Pose::new(f64::MAX, 0.0, 0.0);
        let small = Pose::new(-f64::MAX, 0.0, 0.0);
        assert!(matches!(
            normalize_query(small, big, 1.0),
            Err(Error::Overflow { .. })
        ));
    }
}
