//! `hitch plan` on the shipped truck scenarios, checked independently of
//! the planner: the trajectory's sampled controls (gear and steering angle
//! δ between rows) are driven through hitch-trailer's adaptive
//! Dormand–Prince integrator from the scenario's start; the re-simulated
//! path must end at the scenario's goal within 1e-6 in all four
//! coordinates, pass every row, keep `|δ| ≤ δ_max` and `|φ| ≤ φ_max`, keep
//! both bodies off the obstacles at every row, and respect the steering
//! rate. The JSON's schema is checked in `tests/cli_schema.rs`.

use std::process::Command;

use hitch_trailer::{ControlTable, SimOptions, TrailerPose, TrailerRobot};
use hitch_world::{Scenario, Vehicle};
use serde_json::Value;

fn scenario(name: &str) -> String {
    format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn run(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args(args)
        .output()
        .expect("run the hitch binary");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

fn num(v: &Value) -> f64 {
    match v {
        Value::String(s) if s == "inf" => f64::INFINITY,
        Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        Value::String(_) => f64::NAN,
        _ => v.as_f64().expect("a number"),
    }
}

/// The trajectory's rows as maps from column names.
fn rows(v: &Value) -> (Vec<String>, Vec<Vec<f64>>) {
    let tr = &v["trajectory"];
    let cols: Vec<String> = tr["columns"]
        .as_array()
        .expect("columns")
        .iter()
        .map(|c| c.as_str().expect("a name").to_string())
        .collect();
    let rows = tr["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| r.as_array().expect("a row").iter().map(num).collect())
        .collect();
    (cols, rows)
}

/// Plan `file` and check the plan against the re-simulated true system.
fn check(file: &str) {
    let path = scenario(file);
    let sc = Scenario::from_file(&path).expect("the scenario loads");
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
        panic!("{file}: not a truck");
    };
    let v: Value = serde_json::from_str(&run(&["plan", &path, "--json", "--ds", "0.05"]))
        .expect("JSON on stdout");
    assert_eq!(v["vehicle"], "truck");
    let (cols, rows) = rows(&v);
    let at = |name: &str| {
        cols.iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("column {name}"))
    };
    let (s, x, y, th, gear, t, phi, delta) = (
        at("s"),
        at("x"),
        at("y"),
        at("theta"),
        at("gear"),
        at("t"),
        at("phi"),
        at("delta"),
    );
    assert_eq!(cols.last().map(String::as_str), Some("delta"));
    // The controls between rows; |δ| within its limit on every row.
    let mut durations = vec![];
    let mut controls = vec![];
    for w in rows.windows(2) {
        assert!(
            w[0][delta].abs() <= max_steer + 1e-12,
            "{file}: δ {}",
            w[0][delta]
        );
        let ds = w[1][s] - w[0][s];
        if ds > 0.0 {
            let u1 = w[0][gear];
            durations.push(ds);
            controls.push((u1, u1 * w[0][delta].tan() / wheelbase));
        }
    }
    let robot = TrailerRobot::new(hitch_offset, trailer_length).expect("valid lengths");
    let phi0 = sc.start.phi.expect("a truck state has φ");
    let start = TrailerPose::new(sc.start.pose.x, sc.start.pose.y, sc.start.pose.theta, phi0);
    let table = ControlTable::piecewise_constant(&durations, &controls).expect("controls");
    let sim = robot
        .simulate_with(start, &table, &SimOptions::default().with_phi_max(phi_max))
        .expect("simulation");
    assert!(sim.phi_violation().is_none(), "{file}: joint limit");
    // The goal, in all four coordinates.
    let end = sim.end();
    let g = sc.goal;
    let dth = hitch_core::angle::wrap_pi(end.theta - g.pose.theta);
    let err = (end.x - g.pose.x)
        .abs()
        .max((end.y - g.pose.y).abs())
        .max(dth.abs())
        .max((end.phi - g.phi.expect("φ")).abs());
    assert!(err <= 1e-6, "{file}: re-simulated goal error {err:.3e}");
    // Every row on the re-simulated path, both bodies free there.
    let (_, t1) = sim.span();
    for r in &rows {
        let q = sim.pose_at(r[s].min(t1)).expect("in the span");
        let e = (q.x - r[x])
            .abs()
            .max((q.y - r[y]).abs())
            .max((q.theta - r[th]).abs())
            .max((q.phi - r[phi]).abs());
        assert!(e <= 1e-6, "{file}: row at s = {}: {e:.3e}", r[s]);
        let st = hitch_world::State {
            pose: hitch_core::Pose::new(q.x, q.y, q.theta),
            phi: Some(q.phi),
        };
        for (fp, pose) in sc.vehicle.bodies(st) {
            let c = sc.world.clearance(&fp, pose);
            assert!(c > 0.0, "{file}: a body collides at s = {} ({c})", r[s]);
        }
    }
    // The steering rate, where the scenario has one: the wheel turns only
    // at rest, never faster than the limit.
    if let Some(rate) = max_steer_rate {
        assert_eq!(
            num(&v["trajectory"]["limits"]["max_steer_rate"]).to_bits(),
            rate.to_bits()
        );
        // The time between two rows is a difference of two times of
        // seconds, each rounded: a re-steer of a few microradians (between
        // pieces of nearly equal curvature) is within the limit up to that
        // rounding, `1e-12 · (1 + t)` seconds.
        for w in rows.windows(2) {
            let dd = (w[1][delta] - w[0][delta]).abs();
            if dd > 0.0 {
                let dt = (w[1][t] - w[0][t]) * (1.0 + 1e-9) + 1e-12 * (1.0 + w[1][t].abs());
                assert!(
                    dd <= rate * dt,
                    "{file}: δ changes by {dd:.3e} in {dt:.3e} s"
                );
            }
        }
    }
}

#[test]
fn shipped_truck_scenarios_plan_and_re_simulate() {
    // The shipped truck scenarios the planner answers within seconds (the
    // others are listed in scenarios/README.md with what they need).
    for file in ["caravan_pull_out.toml", "truck_dock_reverse.toml"] {
        check(file);
    }
}

#[test]
fn truck_svg_and_csv() {
    let path = scenario("caravan_pull_out.toml");
    let dir = std::env::temp_dir().join(format!("hitch-cli-truck-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temp dir");
    let svg = dir.join("truck.svg");
    let text = run(&["plan", &path, "--svg", svg.to_str().expect("UTF-8 path")]);
    assert!(text.contains("δ") && text.contains("reverse"), "{text}");
    let drawing = std::fs::read_to_string(&svg).expect("the SVG");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(drawing.starts_with("<svg"));
    for label in [
        ">start<", ">goal<", "tractor", "trailer", "#c0392b", "#2a9d3a",
    ] {
        assert!(drawing.contains(label), "{label} not in the drawing");
    }
    let csv = run(&["plan", &path, "--format", "csv"]);
    let mut lines = csv.lines();
    let head = lines.next().expect("a header");
    assert!(
        head.starts_with("s [m],") && head.ends_with(",delta [rad]"),
        "{head}"
    );
    let n = head.split(',').count();
    assert!(lines.all(|l| l.split(',').count() == n));
}

#[test]
fn a_car_method_on_a_truck_is_refused() {
    let path = scenario("caravan_campsite.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args(["plan", &path, "--method", "lattice"])
        .output()
        .expect("run the hitch binary");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--method lattice") && err.contains("truck"),
        "{err}"
    );
}
