//! Malformed, inconsistent and colliding scenarios give typed errors that
//! name the field.

use hitch_world::{Error, Scenario};
use std::path::Path;

const GOOD: &str = r#"
bounds = [0.0, 0.0, 20.0, 10.0]
start = [2.0, 5.0, 0.0]
goal = [15.0, 5.0, 0.0]
[vehicle]
kind = "car"
turning_radius = 2.0
footprint = { shape = "rectangle", length = 2.0, width = 1.0, rear_overhang = 0.5 }
[[obstacles]]
kind = "disk"
center = [8.0, 5.0]
radius = 1.0
"#;

fn load(text: &str) -> Result<Scenario, Error> {
    Scenario::from_toml(text, Path::new("."), "test.toml")
}

fn field_of(text: &str) -> String {
    match load(text) {
        Err(Error::Invalid { field, .. }) => field,
        Err(Error::Collides { field, what }) => format!("collides:{field}:{what}"),
        Err(Error::Parse { message, .. }) => format!("parse:{message}"),
        Err(e) => format!("other:{e}"),
        Ok(_) => "ok".into(),
    }
}

#[test]
fn good_scenario_loads() {
    let sc = load(GOOD).unwrap();
    assert_eq!(sc.world.obstacles().len(), 1);
    assert!(sc.world.occupied(8.0, 5.0) && !sc.world.occupied(3.0, 3.0));
}

#[test]
fn errors_name_the_field() {
    assert_eq!(
        field_of(&GOOD.replace("turning_radius = 2.0", "turning_radius = -1.0")),
        "vehicle.turning_radius"
    );
    for r in ["1e-12", "1e308", "2e6"] {
        assert_eq!(
            field_of(&GOOD.replace("turning_radius = 2.0", &format!("turning_radius = {r}"))),
            "vehicle.turning_radius",
            "R = {r}"
        );
    }
    assert_eq!(
        field_of(&GOOD.replace("width = 1.0", "width = 0.0")),
        "vehicle.footprint.width"
    );
    assert_eq!(
        field_of(&GOOD.replace("rear_overhang = 0.5", "rear_overhang = 3.0")),
        "vehicle.footprint.rear_overhang"
    );
    assert_eq!(
        field_of(&GOOD.replace("radius = 1.0", "radius = 0.0")),
        "obstacles[0].radius"
    );
    assert_eq!(
        field_of(&GOOD.replace("start = [2.0, 5.0, 0.0]", "start = [2.0, 5.0]")),
        "start"
    );
    assert_eq!(
        field_of(&GOOD.replace("[0.0, 0.0, 20.0, 10.0]", "[0.0, 0.0, -20.0, 10.0]")),
        "bounds"
    );
    let bow = GOOD.to_string()
        + "[[obstacles]]\nkind = \"polygon\"\npoints = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]\n";
    assert_eq!(field_of(&bow), "obstacles[1].points");
    assert_eq!(
        field_of(&GOOD.replace("goal = [15.0, 5.0, 0.0]", "goal = [8.5, 5.0, 0.0]")),
        "collides:goal:obstacles[0]"
    );
    assert_eq!(
        field_of(&GOOD.replace("start = [2.0, 5.0, 0.0]", "start = [0.2, 5.0, 0.0]")),
        "collides:start:the bounds"
    );
    // Schema errors name the key (toml/serde messages).
    let f = field_of(&GOOD.replace("turning_radius", "turning_radios"));
    assert!(
        f.starts_with("parse:") && f.contains("turning_radios"),
        "{f}"
    );
    let f = field_of(&GOOD.replace("kind = \"disk\"", "kind = \"blob\""));
    assert!(f.starts_with("parse:") && f.contains("blob"), "{f}");
    let f = field_of("bounds = [0.0, 0.0");
    assert!(f.starts_with("parse:"), "{f}");
    let map = GOOD.to_string() + "[map]\npath = \"missing.pgm\"\nresolution = 0.1\n";
    assert!(matches!(load(&map), Err(Error::Io { .. })));
    let map = GOOD.to_string() + "[map]\npath = \"missing.pgm\"\nresolution = -0.1\n";
    assert_eq!(field_of(&map), "map.resolution");
}

#[test]
fn trailer_scenarios_check_the_joint_limit() {
    let t = r#"
bounds = [0.0, 0.0, 30.0, 10.0]
start = [10.0, 5.0, 0.0, 0.2]
goal = [20.0, 5.0, 0.0, 0.0]
[vehicle]
kind = "trailer"
l_r = 0.5
l_t = 2.0
phi_max = 1.0
robot = { shape = "rectangle", length = 2.0, width = 1.0, rear_overhang = 0.5 }
trailer = { shape = "rectangle", length = 2.5, width = 1.0, rear_overhang = 1.0 }
"#;
    assert!(load(t).is_ok());
    assert_eq!(field_of(&t.replace("0.0, 0.2]", "0.0, 1.2]")), "start");
    assert_eq!(
        field_of(&t.replace("phi_max = 1.0", "phi_max = 4.0")),
        "vehicle.phi_max"
    );
    // The trailer (2.5 m behind the hitch) leaves the bounds at x = 2.
    assert_eq!(
        field_of(&t.replace("start = [10.0", "start = [3.0")),
        "collides:start:the bounds"
    );
}

const TRUCK: &str = r#"
bounds = [0.0, 0.0, 40.0, 20.0]
start = [10.0, 10.0, 0.0, 0.1]
goal = [30.0, 10.0, 0.0, 0.0]
[vehicle]
kind = "truck"
wheelbase = 2.7
min_radius = 5.0
hitch_offset = 1.0
trailer_length = 4.0
phi_max = 0.9
tractor = { shape = "rectangle", length = 4.6, width = 1.8, rear_overhang = 0.9 }
trailer = { shape = "rectangle", length = 5.0, width = 2.2, rear_overhang = 1.5 }
"#;

#[test]
fn truck_scenarios_load_and_name_their_fields() {
    use hitch_world::Vehicle;
    let sc = load(TRUCK).unwrap();
    let Vehicle::Truck {
        wheelbase,
        max_steer,
        max_steer_rate,
        hitch_offset,
        trailer_length,
        phi_max,
        ..
    } = sc.vehicle
    else {
        panic!("a truck: {:?}", sc.vehicle)
    };
    // min_radius = 5 gives δ_max = atan(L / R): R = L / tan δ_max.
    assert!((wheelbase / max_steer.tan() - 5.0).abs() < 1e-12);
    assert_eq!(max_steer_rate, None);
    assert!(hitch_offset > 0.0 && trailer_length > hitch_offset && phi_max < 1.0);
    assert_eq!(sc.start.phi, Some(0.1));
    assert!(sc.vehicle.has_trailer() && sc.vehicle.phi_max() == Some(0.9));
    // The trailer body follows the tow ball and the trailer length.
    let bodies = sc.vehicle.bodies(sc.goal);
    assert_eq!(bodies.len(), 2);
    assert!((bodies[1].1.x - 25.0).abs() < 1e-12 && (bodies[1].1.y - 10.0).abs() < 1e-12);
    // max_steer instead of min_radius: the same vehicle.
    let d = (2.7f64 / 5.0).atan();
    let by_angle = load(&TRUCK.replace("min_radius = 5.0", &format!("max_steer = {d:?}"))).unwrap();
    assert_eq!(by_angle.vehicle, sc.vehicle);
    let rated = load(&TRUCK.replace("phi_max", "max_steer_rate = 0.4\nphi_max")).unwrap();
    assert!(
        matches!(rated.vehicle, Vehicle::Truck { max_steer_rate: Some(r), .. } if (r - 0.4).abs() < 1e-15)
    );

    let cases = [
        (
            "min_radius = 5.0",
            "max_steer = 1.5707963267948966",
            "vehicle.max_steer",
        ),
        ("min_radius = 5.0", "max_steer = 2.0", "vehicle.max_steer"),
        ("min_radius = 5.0", "max_steer = 0.0", "vehicle.max_steer"),
        (
            "min_radius = 5.0",
            "min_radius = -5.0",
            "vehicle.min_radius",
        ),
        (
            "min_radius = 5.0",
            "min_radius = 5.0\nmax_steer = 0.5",
            "vehicle.min_radius",
        ),
        ("min_radius = 5.0\n", "", "vehicle.max_steer"),
        ("wheelbase = 2.7", "wheelbase = 0.0", "vehicle.wheelbase"),
        (
            "hitch_offset = 1.0",
            "hitch_offset = -1.0",
            "vehicle.hitch_offset",
        ),
        (
            "trailer_length = 4.0",
            "trailer_length = 0.0",
            "vehicle.trailer_length",
        ),
        ("phi_max = 0.9", "phi_max = 3.5", "vehicle.phi_max"),
        (
            "phi_max = 0.9",
            "phi_max = 0.9\nmax_steer_rate = -1.0",
            "vehicle.max_steer_rate",
        ),
        ("length = 4.6", "length = -4.6", "vehicle.tractor.length"),
        ("width = 2.2", "width = 0.0", "vehicle.trailer.width"),
        ("0.0, 0.1]", "0.0, 1.0]", "start"),
        (
            "goal = [30.0, 10.0, 0.0, 0.0]",
            "goal = [30.0, 10.0, 0.0]",
            "goal",
        ),
        // The caravan (axle 5 m behind the car's axle, 1.5 m overhang) leaves the bounds.
        ("start = [10.0", "start = [5.0", "collides:start:the bounds"),
    ];
    for (from, to, field) in cases {
        let text = TRUCK.replace(from, to);
        assert_ne!(text, TRUCK, "{from}");
        assert_eq!(field_of(&text), field, "{from} → {to}");
    }
    // Unknown keys are named by the parser.
    let f = field_of(&TRUCK.replace("hitch_offset", "hitch_ofset"));
    assert!(f.starts_with("parse:") && f.contains("hitch_ofset"), "{f}");
}

#[test]
fn the_shipped_truck_scenario_loads() {
    use hitch_world::Vehicle;
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/truck_caravan_pitch.toml");
    let sc = Scenario::from_file(&path).unwrap();
    assert!(matches!(sc.vehicle, Vehicle::Truck { .. }));
    assert_eq!(sc.explicit_obstacles, 3);
    assert!(sc.start.phi.is_some() && sc.goal.phi.is_some());
}
