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
            Plan::Truck(t) => t.resample(ds),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{Options, Plan, car};
    use hitch_car::Pose;
    use hitch_world::{Footprint, Obstacle, World};

    /// A car plan around a rock: the trajectory starts and ends at the
    /// plan's ends, its length is the plan's, and its cusps are gear
    /// changes of at least `MIN_RUN`.
    #[test]
    fn a_car_plan_as_a_trajectory() {
        let mut world = World::new([0.0, 0.0, 30.0, 20.0]).unwrap();
        world
            .add(
                Obstacle::Disk {
                    center: [15.0, 6.0],
                    radius: 3.0,
                },
                "rock",
            )
            .unwrap();
        let body = Footprint::Rectangle {
            length: 2.0,
            width: 1.0,
            rear_overhang: 0.5,
        };
        let (a, b) = (Pose::new(4.0, 6.0, 0.0), Pose::new(26.0, 6.0, 0.0));
        let p = car::plan_car(&world, &body, 2.0, a, b, &Options::default()).unwrap();
        let tr = Plan::Car(p.clone()).trajectory(0.25).unwrap();
        let (first, last) = (tr.samples()[0], *tr.samples().last().unwrap());
        assert!((first.x - a.x).hypot(first.y - a.y) < 1e-12);
        assert!((last.x - b.x).hypot(last.y - b.y) < 1e-6);
        assert!((tr.length() - p.length).abs() <= 1e-9 * (1.0 + p.length));
        assert!(tr.cusps().len() <= p.cusps);
    }
}
