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
