//! The robot with its trailer: kinematics, bodies, joint limit, clearances.

use crate::error::Error;
use hitch_car::Pose;
use hitch_trailer::{TrailerPose, TrailerRobot, wrap_angle};
use hitch_world::{Footprint, Vehicle, World, geom};

/// The robot with its trailer: kinematics, bodies, joint limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rig {
    /// `l_r`, `l_t`.
    pub robot: TrailerRobot,
    /// The robot's body (frame at its reference point).
    pub body: Footprint,
    /// The trailer's body (frame at its axle, heading `θ + φ`).
    pub trailer: Footprint,
    /// Joint limit `|φ| ≤ φ_max`.
    pub phi_max: f64,
    /// The local steering method ([`crate::Options::steering`] sets it).
    pub steering: super::steer::Steering,
}

impl Rig {
    /// The rig of a trailer vehicle (`None` for a car; a truck is
    /// [`Error::Unsupported`]: `hitch_motion::truck` plans it).
    pub fn of(vehicle: &Vehicle) -> Result<Option<Rig>, Error> {
        match *vehicle {
            Vehicle::Car { .. } => Ok(None),
            Vehicle::Truck { .. } => Err(Error::Unsupported(
                "a truck (a car-like tractor) is planned by hitch_motion::truck, not by the trailer planners".into(),
            )),
            Vehicle::Trailer {
                l_r,
                l_t,
                phi_max,
                robot,
                trailer,
            } => Ok(Some(Rig {
                robot: TrailerRobot::new(l_r, l_t)?,
                body: robot,
                trailer,
                phi_max,
                steering: super::steer::Steering::default(),
            })),
        }
    }

    /// The two bodies' poses at `q`: the robot at `(x, y, θ)`, the trailer
    /// at its axle `(x, y) − l_r u(θ) − l_t u(θ + φ)` with heading `θ + φ`.
    pub fn poses(&self, q: &TrailerPose) -> (Pose, Pose) {
        let (l_r, l_t) = (self.robot.l_r(), self.robot.l_t());
        let (s, c) = q.theta.sin_cos();
        let (st, ct) = (q.theta + q.phi).sin_cos();
        (
            Pose::new(q.x, q.y, q.theta),
            Pose::new(
                q.x - l_r * c - l_t * ct,
                q.y - l_r * s - l_t * st,
                q.theta + q.phi,
            ),
        )
    }

    /// Displacement bounds `(K_r, K_t, K_φ)` per unit `|u|` (module docs).
    pub fn speed_bounds(&self) -> (f64, f64, f64) {
        let (l_r, l_t) = (self.robot.l_r(), self.robot.l_t());
        let k_r = (1.0 + self.body.reach().powi(2)).sqrt();
        // The trailer's axle moves along its heading at |u₁cos φ − l_r u₂ sin φ|
        // and the heading turns at |u₁ sin φ + l_r u₂ cos φ|/l_t: together a
        // rotation of (u₁, l_r u₂) (module docs).
        let k_t = (1.0 + (self.trailer.reach() / l_t).powi(2)).sqrt() * l_r.max(1.0);
        let k_phi = (1.0 / (l_t * l_t) + (1.0 + l_r / l_t).powi(2)).sqrt();
        (k_r, k_t, k_phi)
    }

    /// Clearances at `q`: robot body, trailer body, joint `φ_max − |φ|`,
    /// and the distance between the two bodies (`+∞` unless both are
    /// rectangles).
    pub fn clearances(&self, world: &World, q: &TrailerPose) -> [f64; 4] {
        let (pr, pt) = self.poses(q);
        let cr = world.clearance(&self.body, pr);
        let ct = if cr > 0.0 {
            world.clearance(&self.trailer, pt)
        } else {
            0.0
        };
        let cj = self.phi_max - wrap_angle(q.phi).abs();
        [cr, ct, cj, self.clearances_gap(q)]
    }
}

/// The robot–trailer distance (the fourth of [`Rig::clearances`]) as a
/// function of the joint angle alone — it is the distance between the
/// robot's body and the trailer's turned by `φ` about the hitch, the same
/// at every `(x, y, θ)` — tabulated on `BODY_GAP_BINS` angles over
/// `[−φ_max, φ_max]` with a Lipschitz bound between them: turning the
/// trailer by `Δφ` about the hitch moves each of its points by at most
/// `r·|Δφ|`, `r = l_t +` the trailer's reach about its axle, so the
/// distance at `φ` is at least the value at the nearest tabulated angle
/// less `r·|Δφ|`. Built only when both bodies are rectangles.
#[derive(Debug, Clone)]
pub(crate) struct BodyGap {
    phi0: f64,
    step: f64,
    lip: f64,
    values: Vec<f64>,
}

/// Tabulated angles of [`BodyGap`].
const BODY_GAP_BINS: usize = 512;

impl BodyGap {
    /// The table of `rig` (`None` unless both bodies are rectangles).
    pub(crate) fn new(rig: &Rig) -> Option<BodyGap> {
        if rig.body.corners(Pose::new(0.0, 0.0, 0.0)).is_none()
            || rig.trailer.corners(Pose::new(0.0, 0.0, 0.0)).is_none()
            || !(rig.phi_max.is_finite() && rig.phi_max > 0.0)
        {
            return None;
        }
        let t = &rig.trailer;
        let lip = rig.robot.l_t() + t.reach().max(t.outer_radius() + t.center_offset().abs());
        let phi0 = -rig.phi_max;
        let step = 2.0 * rig.phi_max / (BODY_GAP_BINS - 1) as f64;
        let values = (0..BODY_GAP_BINS)
            .map(|i| {
                let q = TrailerPose::new(0.0, 0.0, 0.0, phi0 + i as f64 * step);
                rig.clearances_gap(&q)
            })
            .collect();
        Some(BodyGap {
            phi0,
            step,
            lip,
            values,
        })
    }

    /// A lower bound of the robot–trailer distance at joint angle `phi`
    /// (`−∞` outside the tabulated range), within `r·step/2` of the exact
    /// value (`step = 2φ_max/511`: 1–2 cm for a 3–5 m trailer).
    pub(crate) fn lower_bound(&self, phi: f64) -> f64 {
        let phi = wrap_angle(phi);
        let x = (phi - self.phi0) / self.step;
        if x.is_nan() || x < -0.5 || x > self.values.len() as f64 - 0.5 {
            return f64::NEG_INFINITY;
        }
        let i = (x.round() as usize).min(self.values.len() - 1);
        let d = (phi - (self.phi0 + i as f64 * self.step)).abs();
        // An allowance for the rounding of the two evaluations.
        self.values[i] - self.lip * d - 1e-9 * (1.0 + self.lip)
    }
}

impl Rig {
    /// The robot–trailer distance at `q` (the fourth of
    /// [`Rig::clearances`]).
    pub(crate) fn clearances_gap(&self, q: &TrailerPose) -> f64 {
        let (pr, pt) = self.poses(q);
        match (self.body.corners(pr), self.trailer.corners(pt)) {
            (Some(a), Some(b)) => {
                if geom::polygons_overlap(&a, &b) {
                    0.0
                } else {
                    geom::polygon_distance(&a, &b)
                }
            }
            _ => f64::INFINITY,
        }
    }
}
