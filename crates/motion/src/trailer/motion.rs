//! The motions of a trailer plan: constant controls and pieces of exact
//! steering, their concatenated control law, simulation, cusps, and the
//! closed-form flow of a constant control.

use super::rig::Rig;
use crate::error::Error;
use hitch_planner::piece::{Piece, PieceLaw};
use hitch_trailer::{ControlLaw, SimOptions, TrailerPose, TrailerRobot, Trajectory, wrap_angle};

/// Duration (= arc length of the controls) of one motion primitive.
pub(crate) const PRIMITIVE_TIME: f64 = 0.75;

/// One motion of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// Constant controls `(u₁, u₂)` for `duration` (a primitive).
    Constant {
        /// Linear speed.
        u1: f64,
        /// Angular speed.
        u2: f64,
        /// Duration `≥ 0`.
        duration: f64,
    },
    /// A piece of exact steering ([`hitch_planner::piece::Piece`]).
    Steered(Piece),
}

impl Motion {
    /// Duration.
    pub fn duration(&self) -> f64 {
        match self {
            Motion::Constant { duration, .. } => *duration,
            Motion::Steered(p) => p.length,
        }
    }

    /// Bound of `|u|` over the motion (`max(μ, 1)` for a steered piece,
    /// whose controls are `(μa₁, a₂)` with `|a| = 1`).
    pub fn speed_bound(&self) -> f64 {
        match self {
            Motion::Constant { u1, u2, .. } => u1.hypot(*u2),
            Motion::Steered(p) => p.mu.abs().max(1.0),
        }
    }

    /// Sub-Riemannian cost `∫|u| dt`.
    pub fn cost(&self) -> f64 {
        match self {
            Motion::Constant { u1, u2, duration } => u1.hypot(*u2) * duration,
            Motion::Steered(p) => p.weighted_cost(1.0),
        }
    }
}

pub(crate) enum Law {
    Constant(f64, f64),
    Steered(PieceLaw),
}

/// The concatenated control law of a sequence of motions.
pub struct MotionLaw {
    laws: Vec<Law>,
    knots: Vec<f64>,
}

impl MotionLaw {
    /// The law of `motions` (at least one).
    pub fn new(motions: &[Motion]) -> Result<MotionLaw, Error> {
        if motions.is_empty() {
            return Err(Error::Invalid {
                field: "motions".into(),
                reason: "a plan needs at least one motion".into(),
            });
        }
        let mut knots = vec![0.0];
        let mut laws = Vec::with_capacity(motions.len());
        for m in motions {
            let d = m.duration();
            if !(d.is_finite() && d >= 0.0) {
                return Err(Error::Invalid {
                    field: "motions".into(),
                    reason: format!("duration {d} is not finite and ≥ 0"),
                });
            }
            laws.push(match m {
                Motion::Constant { u1, u2, .. } => Law::Constant(*u1, *u2),
                Motion::Steered(p) => Law::Steered(p.law()?),
            });
            knots.push(knots[knots.len() - 1] + d);
        }
        Ok(MotionLaw { laws, knots })
    }

    /// Start times of the motions and the total duration.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }
}

impl ControlLaw for MotionLaw {
    fn segments(&self) -> usize {
        self.laws.len()
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        (self.knots[k], self.knots[k + 1])
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        match &self.laws[k] {
            Law::Constant(a, b) => (*a, *b),
            Law::Steered(l) => l.u(t - self.knots[k]),
        }
    }
}

pub(crate) fn simulate(
    rig: &Rig,
    start: TrailerPose,
    motions: &[Motion],
) -> Result<Trajectory, Error> {
    let law = MotionLaw::new(motions)?;
    let o = SimOptions::default().with_tolerance(1e-12);
    Ok(rig.robot.simulate_with(start, &law, &o)?)
}

/// Closed-form end state of the constant control `(u1, u2)` for time `t`
/// from `q` (module docs).
pub fn primitive_pose(
    robot: &TrailerRobot,
    q: &TrailerPose,
    u1: f64,
    u2: f64,
    t: f64,
) -> TrailerPose {
    let th = q.theta + u2 * t;
    let (x, y) = if (u2 * t).abs() < 1e-9 {
        // Second-order expansion of the arc (error O((u2 t)^3 u1 t)).
        let a = q.theta + 0.5 * u2 * t;
        (q.x + u1 * t * a.cos(), q.y + u1 * t * a.sin())
    } else {
        let r = u1 / u2;
        (
            q.x + r * (th.sin() - q.theta.sin()),
            q.y - r * (th.cos() - q.theta.cos()),
        )
    };
    let (l_r, l_t) = (robot.l_r(), robot.l_t());
    let a = -0.5 * u2 * (1.0 + l_r / l_t);
    let b = -u1 / l_t;
    let c = -0.5 * u2 * (1.0 - l_r / l_t);
    let lam2 = 0.25 * b * b - a * c;
    // exp(Mt) = ch·I + sh·M with ch = cosh(λt), sh = sinh(λt)/λ.
    let (ch, sh) = if lam2 > 1e-14 {
        let l = lam2.sqrt();
        ((l * t).cosh(), (l * t).sinh() / l)
    } else if lam2 < -1e-14 {
        let l = (-lam2).sqrt();
        ((l * t).cos(), (l * t).sin() / l)
    } else {
        (1.0 + 0.5 * lam2 * t * t, t * (1.0 + lam2 * t * t / 6.0))
    };
    let ph = wrap_angle(q.phi);
    let (p0, q0) = (0.5 * ph).sin_cos();
    let p = (ch + sh * 0.5 * b) * p0 + sh * a * q0;
    let qq = -sh * c * p0 + (ch - sh * 0.5 * b) * q0;
    let phi = 2.0 * p.atan2(qq);
    // Keep φ continuous with the start (the unwrapped start value).
    let phi = q.phi + wrap_angle(phi - ph);
    TrailerPose::new(x, y, th, phi)
}

/// Gear changes along the motions as a driver feels them
/// (`crate::cusps`: a run of one sign of `u₁` shorter than 1 mm of the
/// robot's path is not felt; steered pieces sampled every `1e-2`).
pub fn cusps(motions: &[Motion]) -> usize {
    let mut moves: Vec<(f64, f64)> = Vec::new();
    for m in motions {
        match m {
            Motion::Constant { u1, duration, .. } => moves.push((*u1, u1.abs() * duration)),
            Motion::Steered(p) => {
                if let Ok(l) = p.law() {
                    let k = ((p.length / 1e-2).ceil() as usize).max(1);
                    let dt = p.length / k as f64;
                    for i in 0..k {
                        let u1 = l.u(p.length * (i as f64 + 0.5) / k as f64).0;
                        moves.push((u1, u1.abs() * dt));
                    }
                }
            }
        }
    }
    crate::cusps::count(moves)
}

/// One exact steering call of a plan: motions `first .. first + len` drive
/// `from` to `to` (end error `≤ 1e-9` for a steered call).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteerCall {
    /// Index of the call's first motion.
    pub first: usize,
    /// Number of motions.
    pub len: usize,
    /// The state the call starts from.
    pub from: TrailerPose,
    /// The state it was asked to reach.
    pub to: TrailerPose,
}

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_trailer::ControlTable;

    #[test]
    fn closed_form_primitives_match_the_simulator() {
        let robot = TrailerRobot::new(0.6, 2.5).unwrap();
        for (u1, u2) in [
            (1.0, 0.0),
            (-0.8, 0.6),
            (0.0, 1.0),
            (0.9, -0.43),
            (-1.0, 0.0),
        ] {
            for phi in [0.0, 0.7, -1.1] {
                let q = TrailerPose::new(1.0, -2.0, 0.4, phi);
                let t = 1.3;
                let u = ControlTable::piecewise_constant(&[t], &[(u1, u2)]).unwrap();
                let tr = robot
                    .simulate_with(q, &u, &SimOptions::default().with_tolerance(1e-12))
                    .unwrap();
                let a = primitive_pose(&robot, &q, u1, u2, t);
                let e = hitch_planner::piece::pose_error(&a, &tr.end());
                assert!(e < 1e-9, "u = ({u1}, {u2}), φ0 = {phi}: {e}");
            }
        }
    }
}
