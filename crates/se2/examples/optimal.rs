//! The two problems of hitch-se2 from the origin: the shortest path of a
//! differential-drive robot (sub-Riemannian length on SE(2)) and the
//! elastica of least bending energy.
//!
//! `cargo run --release -p hitch-se2 --example optimal`

use hitch_se2::{Pose, elastica, se2};

fn main() -> Result<(), hitch_se2::Error> {
    // Sideways by one unit: a Maxwell point, two minimisers.
    let target = Pose::new(0.0, 1.0, 0.0);
    let sol = se2::solve(target, 1.0)?;
    println!(
        "SE(2) to {target:.3}: length {:.9}, {} minimiser(s) (stage {:?})",
        sol.distance(),
        sol.minimizers().len(),
        sol.stage()
    );
    for g in sol.minimizers() {
        println!(
            "  class {:?}, cusps at {:?}, ends at {:.12}",
            g.class(),
            g.cusps(),
            g.end()
        );
    }

    // An elastica of length 1 to (0.3, 0.4) arriving with heading 2 rad.
    let target = Pose::new(0.3, 0.4, 2.0);
    let el = elastica::solve(target, 1.0)?;
    let best = el.best();
    println!(
        "elastica to {target:.3}: energy {:.9} ({:?}, stage {:?}, {} candidates compared)",
        el.energy(),
        best.class(),
        el.stage(),
        el.candidates()
    );
    for p in best.sample(5) {
        println!("  ({:+.4}, {:+.4}, {:+.4})", p.x, p.y, p.theta);
    }
    Ok(())
}
