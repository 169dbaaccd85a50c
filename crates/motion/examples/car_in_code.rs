//! Build a world in code (bounds, a disk, a polygon) and plan a car through
//! it with each car method; print length, cusps and the sampled poses'
//! count.
//!
//! `cargo run --release -p hitch-motion --example car_in_code`

use hitch_car::Pose;
use hitch_motion::{CarMethod, Options, car};
use hitch_world::{Footprint, Obstacle, World};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A 30 m × 20 m yard (metres; angles in radians).
    let mut world = World::new([0.0, 0.0, 30.0, 20.0])?;
    world.add(
        Obstacle::Disk {
            center: [15.0, 6.0],
            radius: 3.0,
        },
        "rock",
    )?;
    let wall = vec![[9.0, 12.0], [11.0, 12.0], [11.0, 20.0], [9.0, 20.0]];
    world.add(Obstacle::Polygon { points: wall }, "wall")?;
    // 4 m × 1.8 m, the rear axle 0.9 m from the back; turning radius 4 m.
    let body = Footprint::Rectangle {
        length: 4.0,
        width: 1.8,
        rear_overhang: 0.9,
    };
    let (start, goal) = (
        Pose::new(4.0, 6.0, 0.0),
        Pose::new(26.0, 15.0, std::f64::consts::PI),
    );
    for method in [CarMethod::Laumond, CarMethod::RrtConnect] {
        let options = Options {
            method,
            ..Options::default()
        };
        let p = car::plan_car(&world, &body, 4.0, start, goal, &options)?;
        let poses = p.sample(0.05)?;
        println!(
            "{}: {:.3} m, {} cusps, clearance ≥ {:.3} m, {} poses every 5 cm",
            method.name(),
            p.length,
            p.cusps,
            p.clearance.certified,
            poses.len()
        );
    }
    Ok(())
}
