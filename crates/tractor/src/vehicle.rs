//! The vehicle: a car-like tractor, its hitch and its trailer.

use std::f64::consts::FRAC_PI_2;

use hitch_world::Footprint;
use serde::{Deserialize, Serialize};

use crate::Error;

/// A car-like tractor towing one trailer.
///
/// * The tractor's reference point is the midpoint of its rear axle; it
///   steers its front wheels, `wheelbase` ahead, by `|δ| ≤ max_steer`, so its
///   path curvature is `κ = tan δ / wheelbase` with `|κ| ≤ 1/R_min`,
///   `R_min = wheelbase / tan(max_steer)` ([`Tractor::min_radius`]).
/// * The hitch is `hitch_offset` behind the rear axle (`l_r`: `0` for a
///   fifth wheel over the axle, `> 0` for a tow ball behind the bumper).
/// * The trailer's axle is `trailer_length` (`l_t`) behind the hitch; the
///   trailer angle `φ` is its heading relative to the tractor's (`φ = 0`:
///   straight behind), limited by `|φ| ≤ phi_max` (jackknife).
///
/// In the state `(x, y, θ, φ)` this is the seed paper's robot with a
/// trailer under the control constraint `|u₂| ≤ |u₁| / R_min`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tractor {
    /// Distance from the rear axle to the front axle (m), `> 0`.
    pub wheelbase: f64,
    /// Steering limit `δ_max` (rad), in `(0, π/2)`.
    pub max_steer: f64,
    /// Steering-rate limit (rad/s), if any: used by the time
    /// parametrization; the local planner's curvature is piecewise constant
    /// and the vehicle re-steers at rest between pieces.
    #[serde(default)]
    pub max_steer_rate: Option<f64>,
    /// `l_r ≥ 0`: hitch distance behind the rear axle (m).
    pub hitch_offset: f64,
    /// `l_t > 0`: hitch to trailer axle (m).
    pub trailer_length: f64,
    /// Joint limit `φ_max` (rad), in `(0, π)`.
    pub phi_max: f64,
    /// The tractor's body around its rear axle.
    pub tractor_body: Footprint,
    /// The trailer's body around its axle.
    pub trailer_body: Footprint,
}

impl Tractor {
    /// A tractor with the given minimal turning radius instead of a steering
    /// limit (`max_steer = atan(wheelbase / r_min)`).
    ///
    /// # Errors
    /// As [`Tractor::validate`]; also when `r_min` is not positive and finite.
    #[allow(clippy::too_many_arguments)]
    pub fn with_min_radius(
        wheelbase: f64,
        r_min: f64,
        hitch_offset: f64,
        trailer_length: f64,
        phi_max: f64,
        tractor_body: Footprint,
        trailer_body: Footprint,
    ) -> Result<Tractor, Error> {
        if !(r_min.is_finite() && r_min > 0.0) {
            return Err(Error::vehicle("r_min", r_min, "must be a positive number"));
        }
        let t = Tractor {
            wheelbase,
            max_steer: (wheelbase / r_min).atan(),
            max_steer_rate: None,
            hitch_offset,
            trailer_length,
            phi_max,
            tractor_body,
            trailer_body,
        };
        t.validate()?;
        Ok(t)
    }

    /// The minimal turning radius of the rear axle, `wheelbase / tan δ_max`.
    pub fn min_radius(&self) -> f64 {
        self.wheelbase / self.max_steer.tan()
    }

    /// The curvature bound `1 / R_min`.
    pub fn max_curvature(&self) -> f64 {
        self.max_steer.tan() / self.wheelbase
    }

    /// The steering angle `δ = atan(κ · wheelbase)` for a curvature `κ`.
    pub fn steer_for(&self, curvature: f64) -> f64 {
        (curvature * self.wheelbase).atan()
    }

    /// Checks the geometry.
    ///
    /// # Errors
    /// [`Error::Vehicle`] naming the field: a non-finite or non-positive
    /// length; `max_steer` outside `(0, π/2)`; `phi_max` outside `(0, π)`;
    /// `l_t + l_r cos φ` vanishing for some `|φ| ≤ φ_max` (the trailer's
    /// equations are singular there); a body of bad dimensions; a trailer
    /// body that, straight behind (`φ = 0`), reaches past the tractor's
    /// front, or — for a hitch behind the axle (`l_r > 0`) — reaches
    /// forward of the hitch point into the tractor's rear overhang.
    pub fn validate(&self) -> Result<(), Error> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::vehicle(name, v, "must be a positive number"))
            }
        };
        positive("wheelbase", self.wheelbase)?;
        positive("trailer_length", self.trailer_length)?;
        if !(self.max_steer.is_finite() && self.max_steer > 0.0 && self.max_steer < FRAC_PI_2) {
            return Err(Error::vehicle(
                "max_steer",
                self.max_steer,
                "must be in (0, π/2) rad",
            ));
        }
        if let Some(r) = self.max_steer_rate {
            positive("max_steer_rate", r)?;
        }
        if !(self.hitch_offset.is_finite() && self.hitch_offset >= 0.0) {
            return Err(Error::vehicle(
                "hitch_offset",
                self.hitch_offset,
                "must be a finite number ≥ 0",
            ));
        }
        if !(self.phi_max.is_finite() && self.phi_max > 0.0 && self.phi_max < std::f64::consts::PI)
        {
            return Err(Error::vehicle(
                "phi_max",
                self.phi_max,
                "must be in (0, π) rad",
            ));
        }
        let (lr, lt) = (self.hitch_offset, self.trailer_length);
        if lt + lr * self.phi_max.cos() <= 1e-9 * (lt + lr) {
            return Err(Error::vehicle(
                "phi_max",
                self.phi_max,
                "l_t + l_r cos φ vanishes inside the joint limit (the trailer's equations are singular there)",
            ));
        }
        self.tractor_body
            .validate("tractor_body")
            .map_err(|e| Error::Body {
                field: "tractor_body",
                reason: e.to_string(),
            })?;
        self.trailer_body
            .validate("trailer_body")
            .map_err(|e| Error::Body {
                field: "trailer_body",
                reason: e.to_string(),
            })?;
        // Straight behind: positions along the tractor's axis, x forward of
        // the rear axle. The trailer axle is at −(l_r + l_t).
        let (t_rear, t_front) = extent(&self.tractor_body);
        let (_, r_front) = extent(&self.trailer_body);
        let trailer_front = -(lr + lt) + r_front;
        if trailer_front > t_front {
            return Err(Error::vehicle(
                "trailer_body",
                trailer_front,
                "straight behind, the trailer's front reaches past the tractor's front",
            ));
        }
        if lr > 0.0 && trailer_front > t_rear + 1e-9 * (lr + lt) {
            // A tow ball behind the axle: the trailer's body (its drawbar
            // aside) must stay behind the tractor's rear bumper.
            return Err(Error::vehicle(
                "trailer_body",
                trailer_front,
                "straight behind, the trailer's body overlaps the tractor's (its front is ahead of the tractor's rear bumper)",
            ));
        }
        Ok(())
    }
}

/// `(rear, front)` of a body along its own axis, from its reference point.
fn extent(body: &Footprint) -> (f64, f64) {
    match *body {
        Footprint::Rectangle {
            length,
            rear_overhang,
            ..
        } => (-rear_overhang, length - rear_overhang),
        Footprint::Disk { radius } => (-radius, radius),
    }
}

fn rect(length: f64, width: f64, rear_overhang: f64) -> Footprint {
    Footprint::Rectangle {
        length,
        width,
        rear_overhang,
    }
}

impl Tractor {
    /// A car (wheelbase 2.7 m, `R_min` 5 m, 4.6 × 1.8 m) towing a caravan
    /// (5.0 × 2.2 m) on a tow ball 1 m behind its rear axle, 4 m to the
    /// caravan's axle, `φ_max = 0.9`.
    pub fn car_with_caravan() -> Tractor {
        Tractor {
            wheelbase: 2.7,
            max_steer: (2.7f64 / 5.0).atan(),
            max_steer_rate: None,
            hitch_offset: 1.0,
            trailer_length: 4.0,
            phi_max: 0.9,
            tractor_body: rect(4.6, 1.8, 0.9),
            trailer_body: rect(5.0, 2.2, 1.5),
        }
    }

    /// A tractor unit (wheelbase 3.8 m, `R_min` 7 m, 6.0 × 2.5 m) with a
    /// semi-trailer (13 × 2.5 m) on a fifth wheel over its rear axle
    /// (`l_r = 0`), 10 m to the trailer's axle, `φ_max = 1.2`.
    pub fn semi_trailer() -> Tractor {
        Tractor {
            wheelbase: 3.8,
            max_steer: (3.8f64 / 7.0).atan(),
            max_steer_rate: None,
            hitch_offset: 0.0,
            trailer_length: 10.0,
            phi_max: 1.2,
            tractor_body: rect(6.0, 2.5, 1.0),
            trailer_body: rect(13.0, 2.5, 2.0),
        }
    }

    /// A farm tractor (wheelbase 2.5 m, `R_min` 4.5 m, 4.0 × 2.2 m) with a
    /// trailer (4.0 × 2.2 m) on a drawbar hitched 0.8 m behind its rear
    /// axle, 3.5 m to the trailer's axle, `φ_max = 1.0`.
    pub fn farm_tractor() -> Tractor {
        Tractor {
            wheelbase: 2.5,
            max_steer: (2.5f64 / 4.5).atan(),
            max_steer_rate: None,
            hitch_offset: 0.8,
            trailer_length: 3.5,
            phi_max: 1.0,
            tractor_body: rect(4.0, 2.2, 0.8),
            trailer_body: rect(4.0, 2.2, 1.0),
        }
    }
}
