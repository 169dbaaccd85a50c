//! Drive a robot with a trailer: back up while turning, then drive forward,
//! with a joint limit; then look at the query from the goal's chart.
//!
//! `cargo run --release -p hitch-trailer --example simulate`

use hitch_trailer::coords::{Coords, engel_end_point};
use hitch_trailer::{ControlTable, SimOptions, TrailerPose, TrailerRobot};

fn main() -> Result<(), hitch_trailer::TrailerError> {
    // l_r = 1 m from the robot's reference point back to the hitch,
    // l_t = 4 m from the hitch back to the trailer's axle.
    let robot = TrailerRobot::new(1.0, 4.0)?;
    // (x, y, θ, φ): the robot at the origin heading along x, the trailer
    // folded by 0.5 rad.
    let start = TrailerPose::new(0.0, 0.0, 0.0, 0.5);

    // Piecewise-constant controls (u₁ speed, u₂ turning rate): 2 s backwards
    // while turning left, then 1 s straight ahead.
    let u = ControlTable::piecewise_constant(&[2.0, 1.0], &[(-1.0, 0.3), (1.0, 0.0)])?;
    let opts = SimOptions::default().with_phi_max(1.2);
    let traj = robot.simulate_with(start, &u, &opts)?;
    for t in [0.0, 1.0, 2.0, 3.0] {
        println!("t = {t}: {}", traj.pose_at(t)?);
    }
    match traj.phi_violation() {
        Some(v) => println!("joint limit crossed: {v:?}"),
        None => println!("joint angle within |φ| ≤ 1.2 throughout"),
    }

    // The Engel end point of the query (start → goal) in each chart at the
    // goal: the nilpotent approximation's view of how far apart they are.
    let goal = TrailerPose::new(-1.0, 1.0, std::f64::consts::FRAC_PI_2, 0.0);
    for coords in [Coords::Paper, Coords::Privileged, Coords::SecondKind] {
        match engel_end_point(&robot, &start, &goal, coords) {
            Ok(p) => println!("{coords:?} chart: q̃₁ = {:.4?}", p.as_slice()),
            Err(e) => println!("{coords:?} chart: {e}"),
        }
    }
    Ok(())
}
