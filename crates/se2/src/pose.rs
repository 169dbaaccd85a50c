//! Poses and angle helpers shared by both problems.

use std::f64::consts::PI;

/// A configuration (x, y, θ) of the robot: position of the axle midpoint and
/// heading θ (radians, counter-clockwise from the x axis). A pose returned as
/// an *end point* has θ ∈ (−π, π]; poses sampled along a path keep θ
/// continuous (unwrapped).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    /// x coordinate.
    pub x: f64,
    /// y coordinate.
    pub y: f64,
    /// Heading θ in radians.
    pub theta: f64,
}

impl Pose {
    /// The pose (x, y, θ).
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// `[x, y, θ]`.
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.theta]
    }

    /// The same pose with θ wrapped to (−π, π].
    pub fn wrapped(self) -> Self {
        Self::new(self.x, self.y, wrap_pi(self.theta))
    }

    /// Distance to `other` on SE(2): max(|Δx|, |Δy|, |wrap(Δθ)|).
    pub fn distance(self, other: Self) -> f64 {
        (self.x - other.x)
            .abs()
            .max((self.y - other.y).abs())
            .max(wrap_pi(self.theta - other.theta).abs())
    }

    pub(crate) fn check(self, what: &'static str) -> Result<Self, crate::Error> {
        for v in [self.x, self.y, self.theta] {
            if !v.is_finite() {
                return Err(crate::Error::NotFinite { what, value: v });
            }
        }
        Ok(self)
    }
}

impl From<[f64; 3]> for Pose {
    fn from(a: [f64; 3]) -> Self {
        Self::new(a[0], a[1], a[2])
    }
}

/// Wrap an angle to (−π, π]; tiny negative values stay tiny (no jump to 2π).
pub fn wrap_pi(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let two_pi = 2.0 * PI;
    let mut r = a - two_pi * (a / two_pi).round();
    if r <= -PI {
        r += two_pi;
    } else if r > PI {
        r -= two_pi;
    }
    r
}
