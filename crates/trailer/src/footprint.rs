//! Rectangular footprints of the robot and its trailer, for drawing and
//! collision checks.
//!
//! Geometry at a pose `(x, y, θ, φ)` (see [`TrailerRobot::hitch_and_axle`]):
//! the robot's body frame sits at its reference point `(x, y)` with heading
//! `θ`; the hitch is `l_r` behind it, `h = (x, y) − l_r(cos θ, sin θ)`; the
//! trailer's body frame sits at its axle `a = h − l_t(cos(θ+φ), sin(θ+φ))`
//! with heading `θ + φ`.

use serde::{Deserialize, Serialize};

use crate::{TrailerError, TrailerPose, TrailerRobot};

/// A rectangle in a body frame: it spans `[−rear_overhang, length −
/// rear_overhang]` along the heading and `[−width/2, width/2]` across.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyRect {
    /// Extent along the heading.
    pub length: f64,
    /// Extent across the heading.
    pub width: f64,
    /// How far the rectangle reaches behind the body frame's origin.
    pub rear_overhang: f64,
}

impl BodyRect {
    fn validate(&self, which: &'static str) -> Result<(), TrailerError> {
        if !(self.length.is_finite() && self.length > 0.0) {
            return Err(TrailerError::InvalidInput {
                name: which,
                value: self.length,
                reason: "length must be finite and > 0",
            });
        }
        if !(self.width.is_finite() && self.width > 0.0) {
            return Err(TrailerError::InvalidInput {
                name: which,
                value: self.width,
                reason: "width must be finite and > 0",
            });
        }
        if !self.rear_overhang.is_finite() {
            return Err(TrailerError::InvalidInput {
                name: which,
                value: self.rear_overhang,
                reason: "overhang must be finite",
            });
        }
        Ok(())
    }

    /// Corners (counter-clockwise from rear right) at origin `o`, heading `h`.
    pub fn corners(&self, o: [f64; 2], heading: f64) -> [[f64; 2]; 4] {
        let (s, c) = heading.sin_cos();
        let (r, f, w) = (
            -self.rear_overhang,
            self.length - self.rear_overhang,
            0.5 * self.width,
        );
        let at = |a: f64, b: f64| [o[0] + c * a - s * b, o[1] + s * a + c * b];
        [at(r, -w), at(f, -w), at(f, w), at(r, w)]
    }
}

/// Footprint of the robot and its trailer (deserialising validates, as
/// [`Footprint::new`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawFootprint")]
pub struct Footprint {
    /// The robot's rectangle, in the frame at its reference point.
    pub robot: BodyRect,
    /// The trailer's rectangle, in the frame at its axle.
    pub trailer: BodyRect,
}

#[derive(Deserialize)]
struct RawFootprint {
    robot: BodyRect,
    trailer: BodyRect,
}

impl TryFrom<RawFootprint> for Footprint {
    type Error = TrailerError;
    fn try_from(v: RawFootprint) -> Result<Self, TrailerError> {
        Footprint::new(v.robot, v.trailer)
    }
}

/// The footprint placed at a pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FootprintCorners {
    /// Robot rectangle corners (counter-clockwise).
    pub robot: [[f64; 2]; 4],
    /// Trailer rectangle corners (counter-clockwise).
    pub trailer: [[f64; 2]; 4],
    /// The hitch point.
    pub hitch: [f64; 2],
    /// The trailer's axle midpoint.
    pub axle: [f64; 2],
}

/// Whether two convex polygons (corner lists, either orientation) overlap,
/// by the separating-axis theorem; touching counts as overlap.
pub fn convex_polygons_overlap(a: &[[f64; 2]], b: &[[f64; 2]]) -> bool {
    for poly in [a, b] {
        let n = poly.len();
        for i in 0..n {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            let axis = [q[1] - p[1], p[0] - q[0]];
            let proj = |pts: &[[f64; 2]]| {
                pts.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
                        let d = c[0] * axis[0] + c[1] * axis[1];
                        (lo.min(d), hi.max(d))
                    })
            };
            let (a0, a1) = proj(a);
            let (b0, b1) = proj(b);
            if a1 < b0 || b1 < a0 {
                return false;
            }
        }
    }
    true
}

impl FootprintCorners {
    /// Whether the robot's and the trailer's rectangles overlap (a
    /// jackknife collision of the two bodies).
    pub fn bodies_overlap(&self) -> bool {
        convex_polygons_overlap(&self.robot, &self.trailer)
    }
}

impl Footprint {
    /// A validated footprint.
    ///
    /// # Errors
    /// [`TrailerError::InvalidInput`] for non-positive or non-finite sizes.
    pub fn new(robot: BodyRect, trailer: BodyRect) -> Result<Self, TrailerError> {
        robot.validate("robot")?;
        trailer.validate("trailer")?;
        Ok(Self { robot, trailer })
    }

    /// A plausible footprint proportional to the robot's lengths (the
    /// drawings' default): with `s = 0.35 (l_r + l_t)`, the robot is
    /// `0.8s × 0.5s`, reaching `0.15s` behind its reference point; the
    /// trailer is `min(0.45 l_t, s) × 0.5s`, reaching `30%` of its length
    /// behind its axle.
    pub fn for_robot(r: &TrailerRobot) -> Self {
        let s = 0.35 * (r.l_r() + r.l_t());
        let tl = (0.45 * r.l_t()).min(s);
        Self {
            robot: BodyRect {
                length: 0.8 * s,
                width: 0.5 * s,
                rear_overhang: 0.15 * s,
            },
            trailer: BodyRect {
                length: tl,
                width: 0.5 * s,
                rear_overhang: 0.3 * tl,
            },
        }
    }

    /// Corner points of both rectangles at pose `q`.
    pub fn corners(&self, r: &TrailerRobot, q: &TrailerPose) -> FootprintCorners {
        let (hitch, axle) = r.hitch_and_axle(q);
        FootprintCorners {
            robot: self.robot.corners([q.x, q.y], q.theta),
            trailer: self.trailer.corners(axle, q.theta + q.phi),
            hitch,
            axle,
        }
    }
}
