//! Plans every shipped car scenario and checks the result independently of
//! the planner's own certificate: dense re-sampling (every 1 mm) of the
//! exact pieces against the world's exact collision predicate, bounds,
//! continuity between pieces, the curvature bound, and the goal to 1e-6.

use hitch_motion::car::plan_scenario as plan;
use hitch_motion::{CarPlan, Options};
use hitch_world::{Scenario, Vehicle};

fn load(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Independent check (`hitch_testkit::check_car_plan`); returns the least
/// dense clearance.
fn verify(sc: &Scenario, p: &CarPlan) -> f64 {
    hitch_testkit::check_car_plan(sc, p).unwrap_or_else(|e| panic!("independent check: {e}"))
}

fn run(name: &str) -> CarPlan {
    let sc = load(name);
    let p = plan(&sc, &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
    let least = verify(&sc, &p);
    // Deterministic for a seed.
    let again = plan(&sc, &Options::default()).expect("replan");
    assert_eq!(again.pieces.len(), p.pieces.len());
    assert!((again.length - p.length).abs() < 1e-12);
    eprintln!(
        "{name}: length {:.3} (initial {:.3}), cusps {}, clearance {:.3} sampled / {:.3} certified / {least:.3} dense, {} pieces, holonomic {}, {:.1} ms",
        p.length,
        p.initial_length,
        p.cusps,
        p.clearance.sampled,
        p.clearance.certified,
        p.pieces.len(),
        p.holonomic_method,
        p.seconds * 1e3
    );
    p
}

#[test]
fn parallel_parking() {
    let p = run("parallel_parking");
    assert!(p.cusps >= 1, "parking into the gap needs reverse");
}

#[test]
fn cluttered_field() {
    let p = run("cluttered");
    let sc = load("cluttered");
    let (a, b) = (sc.start.pose, sc.goal.pose);
    let straight = (b.x - a.x).hypot(b.y - a.y);
    assert!(p.length >= straight && p.length < 2.0 * straight);
}

#[test]
fn warehouse_map() {
    let sc = load("warehouse");
    let map = sc.map.as_ref().expect("the scenario has a map");
    assert_eq!((map.width, map.height), (80, 60));
    run("warehouse");
}

/// The trailer scenarios load and pass every check (bounds, polygons,
/// joint limit, start and goal clear for both bodies); the car planner
/// refuses them with a typed error (they are planned in `trailer.rs`).
#[test]
fn trailer_scenarios_load_and_the_car_planner_refuses_them() {
    for name in ["trailer_loading_bay", "trailer_corridor"] {
        let sc = load(name);
        assert!(matches!(sc.vehicle, Vehicle::Trailer { .. }));
        assert_eq!(sc.vehicle.bodies(sc.goal).len(), 2);
        assert!(matches!(
            plan(&sc, &Options::default()),
            Err(hitch_motion::Error::Unsupported(_))
        ));
    }
}

/// The second car method, RRT-Connect with Reeds–Shepp steering, on every
/// car scenario: the same independent check, deterministic for a seed.
#[test]
fn rrt_connect_plans_every_car_scenario() {
    use hitch_motion::CarMethod;
    for name in ["parallel_parking", "cluttered", "warehouse"] {
        let sc = load(name);
        let o = Options {
            method: CarMethod::RrtConnect,
            ..Options::default()
        };
        let p = plan(&sc, &o).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(p.holonomic_method, "rrt-connect");
        let least = verify(&sc, &p);
        let again = plan(&sc, &o).expect("replan");
        assert_eq!(again.length.to_bits(), p.length.to_bits(), "deterministic");
        eprintln!(
            "{name} (rrt-connect): length {:.3} (initial {:.3}), cusps {}, clearance {:.3} certified / {least:.3} dense, {} steering calls, {:.1} ms",
            p.length,
            p.initial_length,
            p.cusps,
            p.clearance.certified,
            p.steer_calls,
            p.seconds * 1e3
        );
    }
}
