//! Seeded samplers of free states (the random queries of the tests and
//! the probes). The draws use [`hitch_core::Rng`] (SplitMix64), so a seed
//! gives the same states on every platform.

use hitch_car::Pose;
use hitch_core::Rng;
use hitch_motion::trailer::Rig;
use hitch_trailer::TrailerPose;
use hitch_world::{Scenario, State};

/// A state drawn uniformly (`x, y` in the bounds, `θ ∈ [0, 2π)`,
/// `φ ∈ [−φ_max, φ_max]`), redrawn until every clearance of the rig is
/// `≥ 2 margin`.
pub fn draw(sc: &Scenario, rig: &Rig, rng: &mut Rng, margin: f64) -> State {
    let b = sc.world.bounds();
    loop {
        let q = TrailerPose::new(
            b[0] + rng.unit() * (b[2] - b[0]),
            b[1] + rng.unit() * (b[3] - b[1]),
            rng.unit() * std::f64::consts::TAU,
            (2.0 * rng.unit() - 1.0) * rig.phi_max,
        );
        if rig
            .clearances(&sc.world, &q)
            .iter()
            .all(|c| *c >= 2.0 * margin)
        {
            return State {
                pose: Pose::new(q.x, q.y, q.theta),
                phi: Some(q.phi),
            };
        }
    }
}

/// In the corridor (`trailer_corridor`: an L of 4 m, horizontal arm
/// `y ∈ (2, 6)` up to `x = 26`, vertical arm `x ∈ (22, 26)` from `y = 2`):
/// `true` if the robot's heading has a positive component along the
/// corridor towards the goal (`+x` in the horizontal arm, `+y` in the
/// vertical one, `(1, 1)/√2` in the corner square). A start facing the other
/// way has to turn the rig round in the corridor.
pub fn faces_the_goal(s: &State) -> bool {
    let (x, y, th) = (s.pose.x, s.pose.y, s.pose.theta);
    let d = if x < 22.0 {
        [1.0, 0.0]
    } else if y > 6.0 {
        [0.0, 1.0]
    } else {
        [1.0, 1.0]
    };
    d[0] * th.cos() + d[1] * th.sin() > 0.0
}
