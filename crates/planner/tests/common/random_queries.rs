//! Seeded random queries of the planner's benchmark distribution:
//! `l_r ∈ [0, 3]`, `l_t ∈ [1, 5]`, start at the origin, goal
//! `x, y ∈ [−3, 3]`, `θ, φ ∈ [−π/2, π/2]` (uniform, `hitch_core::Rng`).
//!
//! Not part of the hitch-planner library: shared by the planner's tests,
//! its bench and `hitch-probe planner random-queries`, each of which
//! includes it as a module (`#[path = …] mod random_queries;`).

#![allow(dead_code)]

use hitch_trailer::{TrailerPose, TrailerRobot};
use std::f64::consts::FRAC_PI_2;

use hitch_core::Rng;

/// Query number `index` of the stream `seed`: `(robot, start, goal)`.
/// Independent of any other index (the generator is re-seeded per query),
/// so subsets and parallel runs see the same queries.
pub(crate) fn random_query(seed: u64, index: u64) -> (TrailerRobot, TrailerPose, TrailerPose) {
    let mut g = Rng(seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ index.wrapping_mul(0x9E37_79B9));
    for _ in 0..4 {
        g.next_u64();
    }
    loop {
        let lr = g.uniform(0.0, 3.0);
        let lt = g.uniform(1.0, 5.0);
        let goal = TrailerPose::new(
            g.uniform(-3.0, 3.0),
            g.uniform(-3.0, 3.0),
            g.uniform(-FRAC_PI_2, FRAC_PI_2),
            g.uniform(-FRAC_PI_2, FRAC_PI_2),
        );
        // l_t ≥ 1 > 0 and l_r ≥ 0 finite: always a valid robot; the loop
        // only guards the invariant without a panic.
        if let Ok(r) = TrailerRobot::new(lr, lt) {
            return (r, TrailerPose::new(0.0, 0.0, 0.0, 0.0), goal);
        }
    }
}
