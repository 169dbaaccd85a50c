//! Diagnose small queries: Engel target, nilpotent step and exact plan.
use hitch_planner::step::nilpotent_step;
use hitch_planner::{PlanOptions, plan};
use hitch_trailer::coords::Coords;
use hitch_trailer::{TrailerPose, TrailerRobot};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap_or(0.0))
        .collect();
    let q1 = if a.len() >= 4 {
        TrailerPose::new(a[0], a[1], a[2], a[3])
    } else {
        TrailerPose::new(1e-4, 0.0, 0.0, 1e-4)
    };
    let r = if a.len() >= 6 {
        TrailerRobot::new(a[4], a[5])?
    } else {
        TrailerRobot::new(1.0, 4.0)?
    };
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
    hitch_planner::warm_up();
    for c in [Coords::Privileged, Coords::Paper] {
        match nilpotent_step(&r, &q0, &q1, c, 1.0) {
            Ok(s) => println!(
                "{c:?}: target {:?} cost {} err {:e}",
                s.engel_target, s.cost, s.error
            ),
            Err(e) => println!("{c:?}: step error {e}"),
        }
    }
    let p = plan(&r, &q0, &q1, &PlanOptions::default())?;
    println!(
        "exact: cost {} err {:e} cand {} attempts {} pieces {} cusps {} s {}",
        p.cost,
        p.error,
        p.candidate,
        p.attempts,
        p.pieces.len(),
        p.cusps()?,
        p.seconds
    );
    Ok(())
}
