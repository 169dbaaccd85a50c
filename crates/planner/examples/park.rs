//! Park a robot with a trailer: plan Fig. parking1 of the paper by exact
//! steering, then read the controls a robot would follow.
//!
//! `cargo run --release -p hitch-planner --example park`

use hitch_planner::{Method, PlanOptions, Query};
use hitch_trailer::{TrailerPose, TrailerRobot};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};

fn main() -> Result<(), hitch_planner::PlannerError> {
    // l_r = 1 m from the robot's reference point to the hitch, l_t = 4 m
    // from the hitch to the trailer's axle.
    let robot = TrailerRobot::new(1.0, 4.0)?;
    // (x, y, θ, φ): position and heading of the robot, joint angle.
    let start = TrailerPose::new(0.0, 0.0, 0.0, FRAC_PI_3);
    let goal = TrailerPose::new(-1.0, 1.0, FRAC_PI_2, 0.0);
    let query = Query::new(robot, start, goal);

    // The paper's algorithm: one nilpotent step, reaching only near the goal.
    let nilpotent = query.plan(&PlanOptions {
        method: Method::Nilpotent,
        ..PlanOptions::default()
    })?;
    println!(
        "nilpotent step: error {:.3e}, cost {:.4}",
        nilpotent.error, nilpotent.cost
    );

    // Exact steering (the default): the goal within 1e-9.
    let plan = query.plan(&PlanOptions::default())?;
    println!(
        "exact steering: error {:.1e}, cost {:.4}, {} pieces, {} cusps",
        plan.error,
        plan.cost,
        plan.pieces.len(),
        plan.cusps()?
    );

    // Controls (u₁ speed, u₂ turning rate) and poses at ten of the samples.
    let s = plan.sample(0.5)?;
    for i in (0..s.t.len()).step_by((s.t.len() / 10).max(1)) {
        let [t, x, y, th, phi] = s.path[i];
        println!(
            "t = {t:6.3}  u = ({:+.3}, {:+.3})  pose = ({x:+.3}, {y:+.3}, {th:+.3}, {phi:+.3})",
            s.u1[i], s.u2[i]
        );
    }
    Ok(())
}
