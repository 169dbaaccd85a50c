//! The first call into the planner (and so the first build of the Engel
//! solver's tables) happens from inside rayon jobs of a two-thread pool,
//! several at once: it must not deadlock and must give the same plans as a
//! sequential call. This file is its own test binary, so that no other test
//! builds the tables first.

use hitch_planner::{PlanOptions, plan};
use hitch_trailer::{TrailerPose, TrailerRobot};
use rayon::prelude::*;

#[test]
fn first_call_from_inside_rayon_jobs() {
    let robot = TrailerRobot::new(1.0, 4.0).unwrap();
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, 0.3);
    let goals: Vec<TrailerPose> = (0..4)
        .map(|i| TrailerPose::new(-1.0 + 0.1 * i as f64, 0.5, 0.4, 0.0))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let parallel: Vec<f64> = pool.install(|| {
        goals
            .par_iter()
            .map(|q1| plan(&robot, &q0, q1, &PlanOptions::default()).unwrap().cost)
            .collect()
    });
    let sequential: Vec<f64> = goals
        .iter()
        .map(|q1| plan(&robot, &q0, q1, &PlanOptions::default()).unwrap().cost)
        .collect();
    assert_eq!(parallel.len(), 4);
    for (a, b) in parallel.iter().zip(&sequential) {
        assert!(a.to_bits() == b.to_bits(), "{a} vs {b}");
    }
}
