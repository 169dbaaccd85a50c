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
        let cs = match (self.body.corners(pr), self.trailer.corners(pt)) {
            (Some(a), Some(b)) => {
                if geom::polygons_overlap(&a, &b) {
                    0.0
                } else {
                    geom::polygon_distance(&a, &b)
                }
            }
            _ => f64::INFINITY,
        };
        [cr, ct, cj, cs]
    }
}
