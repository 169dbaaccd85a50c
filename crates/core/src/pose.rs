//! Poses in the plane, `(x, y, θ)`, and the rigid motions of the plane.
//!
//! One [`Pose`] serves the car, the differential-drive robot and the
//! elastica (the robot with a trailer adds its joint angle in
//! `hitch-trailer`). Convention: `(x, y)` is the reference point (for a car,
//! the rear-axle midpoint), `θ` the heading in radians, counter-clockwise
//! from the x axis.

use crate::angle::wrap_pi;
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
    #[inline]
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Pose { x, y, theta }
    }

    /// The origin `(0, 0, 0)`, the start of every normalized query.
    pub const ORIGIN: Pose = Pose::new(0.0, 0.0, 0.0);

    /// `true` if all three coordinates are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }

    /// `Ok(self)` if finite, else a [`NonFinitePose`] naming `which`.
    #[inline]
    pub fn check_finite(self, which: &'static str) -> Result<Self, NonFinitePose> {
        if self.is_finite() {
            Ok(self)
        } else {
            Err(NonFinitePose {
                which,
                x: self.x,
                y: self.y,
                theta: self.theta,
            })
        }
    }

    /// `[x, y, θ]`.
    #[inline]
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.theta]
    }

    /// The same pose with its heading wrapped to `(−π, π]`.
    #[inline]
    pub fn normalized(self) -> Self {
        Pose {
            theta: wrap_pi(self.theta),
            ..self
        }
    }

    /// Compose rigid motions, `self ∘ local`: the pose that has coordinates
    /// `local` in the frame of `self`,
    /// `(x + x_l cos θ − y_l sin θ, y + x_l sin θ + y_l cos θ, θ + θ_l)`.
    #[inline]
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
    #[inline]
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
    #[inline]
    pub fn inverse(self) -> Pose {
        Pose::ORIGIN.relative_to(self)
    }

    /// Scale the position by `k` (heading unchanged): the change of units
    /// that maps turning radius `R` to `1` is `scaled(1/R)`.
    #[inline]
    pub fn scaled(self, k: f64) -> Pose {
        Pose {
            x: self.x * k,
            y: self.y * k,
            theta: self.theta,
        }
    }

    /// Mirror in the x axis: `(x, −y, −θ)`. Exchanges left and right turns.
    #[inline]
    pub fn reflected(self) -> Pose {
        Pose {
            x: self.x,
            y: -self.y,
            theta: -self.theta,
        }
    }

    /// Euclidean distance of the positions.
    #[inline]
    pub fn distance(self, other: Pose) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }

    /// Distance of the headings on the circle, in `[0, π]`.
    #[inline]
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

/// A pose with a NaN or infinite coordinate, named by the caller.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the {which} pose ({x}, {y}, {theta}) is not finite")]
pub struct NonFinitePose {
    /// Which pose: `"start"`, `"goal"`, `"frame"`, …
    pub which: &'static str,
    /// The x coordinate given.
    pub x: f64,
    /// The y coordinate given.
    pub y: f64,
    /// The heading given.
    pub theta: f64,
}

impl From<[f64; 3]> for Pose {
    fn from(a: [f64; 3]) -> Self {
        Pose::new(a[0], a[1], a[2])
    }
}

impl From<Pose> for [f64; 3] {
    fn from(p: Pose) -> Self {
        p.to_array()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compose_and_relative_are_inverse() {
        let a = Pose::new(1.0, -2.0, 0.7);
        let b = Pose::new(-3.0, 0.5, -2.9);
        let back = a.compose(b.relative_to(a));
        assert!(back.distance(b) < 1e-14 && back.heading_distance(b) < 1e-14);
        let i = a.compose(a.inverse());
        assert!(i.distance(Pose::ORIGIN) < 1e-14 && i.heading_distance(Pose::ORIGIN) < 1e-15);
    }

    #[test]
    fn display_and_checks() {
        assert_eq!(
            format!("{:.2}", Pose::new(1.0, 2.0, 0.5)),
            "(1.00, 2.00, 0.50)"
        );
        let bad = Pose::new(f64::NAN, 0.0, 0.0);
        assert_eq!(bad.check_finite("goal").unwrap_err().which, "goal");
        assert!(Pose::ORIGIN.check_finite("start").is_ok());
    }
}
