//! The planners moved from `hitch-world` to `hitch-motion`: their old paths
//! through the facade still resolve, and `hitch::motion::plan` returns a
//! typed plan by vehicle.

use hitch::motion::{Options, Plan, plan};
use hitch::world::Scenario;

fn load(name: &str) -> Scenario {
    let path = format!("{}/scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn old_paths_resolve_to_the_moved_items() {
    // Names only: the items behind the old paths are the new ones.
    let _: fn(&Scenario, &hitch::world::plan::Options) -> Result<_, _> = hitch::world::plan::plan;
    let _ = hitch::world::plan::plan_car;
    let _ = hitch::world::trailer::plan_scenario;
    let _ = hitch::world::trailer::check_motion;
    let _: Option<hitch::world::guide::Guide> = None;
    let _: hitch::world::plan::CarMethod = hitch::motion::CarMethod::Laumond;
    let _: hitch::world::trailer::TrailerMethod = hitch::motion::TrailerMethod::Auto;
}

#[test]
fn plan_is_typed_by_vehicle() {
    let car = load("parallel_parking");
    match plan(&car, &Options::default()) {
        Ok(Plan::Car(p)) => {
            // Never shorter than the Reeds–Shepp distance without
            // obstacles; never longer than the figure scenarios/README.md
            // states (the optimization may only improve it).
            let hitch::world::Vehicle::Car { turning_radius, .. } = car.vehicle else {
                panic!("a car scenario expected");
            };
            let free =
                hitch::car::reeds_shepp::distance(car.start.pose, car.goal.pose, turning_radius)
                    .expect("a Reeds–Shepp distance");
            assert!(
                p.length >= free - 1e-9 && p.length <= 7.231 + 1e-3,
                "{}",
                p.length
            );
            assert_eq!(p.cusps, 1);
        }
        Ok(Plan::Trailer(_) | Plan::Truck(_)) => {
            panic!("a car scenario gave another vehicle's plan")
        }
        Err(e) => panic!("{e}"),
    }
    // The per-vehicle function still refuses the other vehicle.
    let trailer = load("trailer_corridor");
    assert!(matches!(
        hitch::motion::car::plan_scenario(&trailer, &Options::default()),
        Err(hitch::motion::Error::Unsupported(_))
    ));
}
