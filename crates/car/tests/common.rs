//! Helpers: a seeded generator, random poses and paths, the end-pose check.

use hitch_car::{Gear, Model, Path, Pose, Segment, Steer};
use std::f64::consts::PI;

/// Tolerances of the contract (see `hitch_car::prec`).
pub(crate) use hitch_car::prec::{TEST_END_TOL, TEST_LEN_TOL};

/// The workspace's seeded generator (SplitMix64).
pub(crate) use hitch_core::Rng;

/// Random poses for the tests.
pub(crate) trait RandomPose {
    /// A pose uniform in `[−half, half)² × [−π, π)`.
    fn pose(&mut self, half: f64) -> Pose;
}

impl RandomPose for Rng {
    fn pose(&mut self, half: f64) -> Pose {
        Pose::new(
            self.uniform(-half, half),
            self.uniform(-half, half),
            self.uniform(-PI, PI),
        )
    }
}

/// A random path of 1–5 segments from `start`. Lengths in `[0, max_len)`
/// (units of R); some lengths are made exactly 0 or tiny.
pub(crate) fn random_path(
    rng: &mut Rng,
    start: Pose,
    radius: f64,
    reverse: bool,
    max_len: f64,
) -> Path {
    let n = 1 + rng.below(5);
    let mut segs = Vec::new();
    for _ in 0..n {
        let steer = [Steer::Left, Steer::Straight, Steer::Right][rng.below(3)];
        let gear = if reverse && rng.below(2) == 1 {
            Gear::Backward
        } else {
            Gear::Forward
        };
        let mut len = rng.uniform(0.0, max_len);
        match rng.below(10) {
            0 => len = 0.0,
            1 => len = 1e-12 * rng.unit(),
            2 => len = std::f64::consts::FRAC_PI_2,
            _ => {}
        }
        segs.push(Segment {
            steer,
            gear,
            length: len * radius,
        });
    }
    let model = if reverse {
        Model::ReedsShepp
    } else {
        Model::Dubins
    };
    Path::from_segments(start, radius, model, &segs)
}

/// The contract: the path ends within `TEST_END_TOL · max(R, L)` of `goal`
/// in position and `TEST_END_TOL · max(1, L/R)` in heading.
#[track_caller]
pub(crate) fn assert_reaches(p: &Path, goal: Pose, what: &str) {
    let e = p.end_pose();
    let l = p.length();
    let r = p.radius();
    let pos_tol = TEST_END_TOL * r.max(l);
    let ang_tol = TEST_END_TOL * (l / r).max(1.0);
    assert!(
        e.distance(goal) <= pos_tol && e.heading_distance(goal) <= ang_tol,
        "{what}: path {p} from {} ends at {e:.17}, goal {goal:.17} (pos err {:e}, heading err {:e})",
        p.start(),
        e.distance(goal),
        e.heading_distance(goal)
    );
    assert!(
        l.is_finite()
            && p.segments()
                .iter()
                .all(|s| s.length >= 0.0 && s.length.is_finite())
    );
}
