//! The shortest path of a car between two poses: forward only (Dubins) and
//! with reverse (Reeds–Shepp), with its segments and poses along it.
//!
//! `cargo run --release -p hitch-car --example shortest`

use hitch_car::{Pose, dubins, reeds_shepp};
use std::f64::consts::FRAC_PI_2;

fn main() -> Result<(), hitch_car::Error> {
    // Rear-axle midpoint and heading (radians); turning radius 2 m.
    let start = Pose::new(0.0, 0.0, 0.0);
    let goal = Pose::new(-3.0, 4.0, FRAC_PI_2);
    let radius = 2.0;

    let forward = dubins::shortest(start, goal, radius)?;
    let both = reeds_shepp::shortest(start, goal, radius)?;
    for (name, path) in [("Dubins", &forward), ("Reeds-Shepp", &both)] {
        println!(
            "{name}: {} length {:.4} m, {} cusp(s), ends at {:.6}",
            path.word(),
            path.length(),
            path.cusps(),
            path.end_pose()
        );
        for s in path.segments() {
            println!("  {:?} {:?} {:.4} m", s.steer, s.gear, s.length);
        }
    }

    // Poses every metre along the Reeds–Shepp path (the goal last).
    for p in both.sample(1.0)? {
        println!("  ({:7.3}, {:7.3}, {:7.3})", p.x, p.y, p.theta);
    }

    // The final heading free (Markov's problem): the nearest way to a point.
    let to_point = dubins::shortest_to_point(start, -3.0, 4.0, radius)?;
    println!(
        "to the point (-3, 4): {} length {:.4} m",
        to_point.word(),
        to_point.length()
    );
    Ok(())
}
