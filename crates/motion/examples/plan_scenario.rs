//! Plan a shipped scenario and print what a user looks at first: cost,
//! cusps, clearance and goal error.
//!
//! `cargo run --release -p hitch-motion --example plan_scenario [SCENARIO.toml]`
//! (default: `scenarios/parallel_parking.toml`, then
//! `scenarios/trailer_corridor.toml`).

use hitch_motion::{Options, Plan, plan};
use hitch_world::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let files: Vec<String> = match std::env::args().nth(1) {
        Some(f) => vec![f],
        None => vec![
            format!("{dir}/parallel_parking.toml"),
            format!("{dir}/trailer_corridor.toml"),
        ],
    };
    for file in files {
        let scenario = Scenario::from_file(&file)?;
        // Default options: seed 0, margin 0.02 m, no time limit.
        match plan(&scenario, &Options::default())? {
            Plan::Car(p) => println!(
                "{}: car, {:.3} m, {} cusps, clearance ≥ {:.3} m, goal error {:.1e}",
                scenario.name,
                p.length,
                p.cusps,
                p.clearance.certified,
                p.end_pose().distance(scenario.goal.pose),
            ),
            Plan::Trailer(p) => println!(
                "{}: trailer ({}), cost {:.3}, {} cusps, clearance ≥ {:.3} m, joint ≥ {:.3} rad, goal error {:.1e}",
                scenario.name,
                p.method,
                p.cost,
                p.cusps,
                p.clearance.certified,
                p.joint_clearance,
                p.goal_error,
            ),
            Plan::Truck(p) => println!(
                "{}: truck, {:.3} m, {} cusps, clearance ≥ {:.3} m, joint ≥ {:.3} rad, goal error {:.1e}, {} expansions",
                scenario.name,
                p.length,
                p.cusps,
                p.clearance.certified,
                p.joint_clearance,
                p.goal_error,
                p.expansions,
            ),
        }
    }
    Ok(())
}
