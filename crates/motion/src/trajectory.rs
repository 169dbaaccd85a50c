//! Planned paths as trajectories a controller can follow
//! ([`hitch_core::trajectory`]).

use hitch_core::trajectory::{Trajectory, TrajectoryError};

use crate::trailer::motion::MotionLaw;
use crate::{CarPlan, Plan, TrailerPlan};

impl CarPlan {
    /// The path sampled at the arc-length spacing `ds` (m) of the rear-axle
    /// midpoint, with curvature and gear ([`hitch_car::Path::resample_chain`]
    /// over the pieces).
    ///
    /// # Errors
    /// [`TrajectoryError`] for an invalid `ds` or too many samples.
    pub fn resample(&self, ds: f64) -> Result<Trajectory, TrajectoryError> {
        hitch_car::Path::resample_chain(&self.pieces, ds)
    }
}

impl TrailerPlan {
    /// The path sampled at the arc-length spacing `ds` (m) of the robot's
    /// reference point, with curvature, gear, `φ` and the trailer's axle
    /// pose ([`hitch_planner::plan::resample_law`] over the motions).
    ///
    /// # Errors
    /// [`TrajectoryError`] for an invalid `ds`, too many samples, or motions
    /// that cannot be simulated.
    pub fn resample(&self, ds: f64) -> Result<Trajectory, TrajectoryError> {
        let fail = |e: crate::Error| TrajectoryError::Evaluation {
            s: 0.0,
            reason: e.to_string(),
        };
        let law = MotionLaw::new(&self.motions).map_err(fail)?;
        let traj = self.trajectory().map_err(fail)?;
        hitch_planner::plan::resample_law(&self.rig.robot, &traj, &law, ds)
    }
}

impl Plan {
    /// The planned path sampled at the arc-length spacing `ds` (m) of the
    /// vehicle's reference point ([`CarPlan::resample`],
    /// [`TrailerPlan::resample`]); time-parametrize it with
    /// [`Trajectory::time_parametrize`].
    ///
    /// # Errors
    /// As [`CarPlan::resample`] and [`TrailerPlan::resample`].
    pub fn trajectory(&self, ds: f64) -> Result<Trajectory, TrajectoryError> {
        match self {
            Plan::Car(c) => c.resample(ds),
            Plan::Trailer(t) => t.resample(ds),
        }
    }
}
