//! `hitch park --steer piecewise|sinusoidal` and `hitch time-optimal`: the
//! JSON answers reach the goal, and the time-optimal controls, re-simulated
//! here on the true system, end within 1e-9 of it.

use std::process::Command;

use hitch_trailer::{ControlTable, SimOptions, TrailerPose, TrailerRobot};

fn run_json(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn pose(v: &serde_json::Value) -> TrailerPose {
    let c = |k: &str| v[k].as_f64().unwrap();
    TrailerPose::new(c("x"), c("y"), c("theta"), c("phi"))
}

#[test]
fn park_steer_reaches_the_goal() {
    for (lr, steer) in [("0", "sinusoidal"), ("0", "piecewise"), ("1", "piecewise")] {
        let v = run_json(&[
            "park",
            "--lr",
            lr,
            "--lt",
            "2",
            "--from",
            "0,0,0,0",
            "--to",
            "-0.2,0.1,0.1,0",
            "--steer",
            steer,
            "--json",
        ]);
        assert_eq!(v["stop"], "converged", "{steer}: {}", v["stop"]);
        assert!(v["error"].as_f64().unwrap() <= 1e-9);
        assert_eq!(v["schema"], "hitch/1");
        let path = v["samples"]["rows"].as_array().unwrap();
        let last: Vec<f64> = serde_json::from_value(path[path.len() - 1].clone()).unwrap();
        let end = TrailerPose::new(last[1], last[2], last[3], last[4]);
        assert!(end.error_to(&pose(&v["goal"])) <= 1e-9);
    }
}

/// `park --steer piecewise|sinusoidal --time-limit` with a limit that has
/// passed before the first round (1 ns; the clock starts after the one-off
/// table build) stops with the time-limit error, not an answer.
#[test]
fn park_steer_stops_at_a_passed_time_limit() {
    for steer in ["sinusoidal", "piecewise"] {
        let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
            .args([
                "park",
                "--lr",
                "0",
                "--lt",
                "2",
                "--from",
                "0,0,0,0",
                "--to",
                "-0.2,0.1,0.1,0",
                "--steer",
                steer,
                "--time-limit",
                "1e-9",
            ])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{steer}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("time limit"), "{steer}: {err}");
    }
}

#[test]
fn time_optimal_controls_resimulate_to_the_goal() {
    let v = run_json(&[
        "time-optimal",
        "--from",
        "0,0,0,0",
        "--to",
        "0.6,0.3,0.2,0.1",
        "--json",
    ]);
    let dt = v["controls"]["dt"].as_f64().unwrap();
    let u1: Vec<f64> = serde_json::from_value(v["controls"]["u1"].clone()).unwrap();
    let u2: Vec<f64> = serde_json::from_value(v["controls"]["u2"].clone()).unwrap();
    let u: Vec<(f64, f64)> = u1.into_iter().zip(u2).collect();
    let table = ControlTable::piecewise_constant(&vec![dt; u.len()], &u).unwrap();
    let end = TrailerRobot::new(0.0, 1.0)
        .unwrap()
        .simulate_with(
            TrailerPose::new(0.0, 0.0, 0.0, 0.0),
            &table,
            &SimOptions::default().with_tolerance(1e-13),
        )
        .unwrap()
        .end();
    assert!(end.error_to(&pose(&v["goal"])) <= 1e-9);
    assert!(v["time"].as_f64().unwrap() >= v["lower_bound"].as_f64().unwrap());
    assert!(u.iter().all(|u| u.0.abs() <= 1.0 && u.1.abs() <= 1.0));
    // The answer's phases (refined or not), re-simulated, end at the goal
    // and take the reported time: constant phases as a table, singular
    // arcs of u2 through the library's law of the JSON phases.
    let phases: Vec<hitch_planner::time_optimal::Phase> =
        serde_json::from_value(v["phases"].clone()).unwrap();
    let d: Vec<f64> = phases.iter().map(|p| p.duration).collect();
    let start = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
    let sim = SimOptions::default().with_tolerance(1e-13);
    let robot = TrailerRobot::new(0.0, 1.0).unwrap();
    let end = if phases.iter().any(|p| p.singular) {
        let law = hitch_planner::time_optimal::PhaseLaw::new(&start, &phases);
        robot.simulate_with(start, &law, &sim).unwrap().end()
    } else {
        let u: Vec<(f64, f64)> = phases.iter().map(|p| (p.u1, p.u2)).collect();
        let table = ControlTable::piecewise_constant(&d, &u).unwrap();
        robot.simulate_with(start, &table, &sim).unwrap().end()
    };
    assert!(end.error_to(&pose(&v["goal"])) <= 1e-9);
    let t: f64 = d.iter().sum();
    assert!((t - v["time"].as_f64().unwrap()).abs() <= 1e-12 * (1.0 + t));
    assert!(t <= v["direct_time"].as_f64().unwrap() * (1.0 + 1e-9));
    assert!(v["refined"].is_boolean() && v["word"].as_str().unwrap().starts_with("u1: "));
}

#[test]
fn plan_steer_flag_is_checked() {
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args([
            "plan",
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/scenarios/trailer_corridor.toml"
            ),
            "--steer",
            "exact",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--steer") && err.contains("piecewise"),
        "{err}"
    );
}

/// `hitch time-optimal --work`: the smallest budget ends the solve early
/// (termination `budget-exhausted` when the default run needed more, the
/// work within the budget), and the
/// answer's phases, re-simulated here, still end within 1e-9 of the goal;
/// the JSON carries the per-answer verdict of the maximum principle's
/// check. `--time-limit` with a limit already passed is the time-limit
/// error, and a bad limit is refused by name.
#[test]
fn time_optimal_budget_and_time_limit() {
    let v = run_json(&[
        "time-optimal",
        "--from",
        "0,0,0,0",
        "--to",
        "0.6,0.3,0.2,0.1",
        "--work",
        "1e6",
        "--json",
    ]);
    assert!(v["work"].as_u64().unwrap() <= 1_000_000);
    // The same query on the default budget: if it needed more than the
    // small budget, the small run must say it ran out.
    let full = run_json(&[
        "time-optimal",
        "--from",
        "0,0,0,0",
        "--to",
        "0.6,0.3,0.2,0.1",
        "--json",
    ]);
    if full["work"].as_u64().unwrap() > 1_000_000 {
        assert_eq!(v["termination"], "budget-exhausted", "{}", v["termination"]);
    }
    let names = [
        "extremal",
        "not-certified",
        "budget-exhausted",
        "time-limit",
    ];
    assert!(names.contains(&full["termination"].as_str().unwrap()));
    match full["termination"].as_str().unwrap() {
        "extremal" => assert!(full["extremal"].as_bool().unwrap()),
        "not-certified" => assert!(!full["extremal"].as_bool().unwrap()),
        _ => {}
    }
    assert!(v["extremal"].is_boolean());
    assert!(v["error"].as_f64().unwrap() <= 1e-9);
    let phases: Vec<hitch_planner::time_optimal::Phase> =
        serde_json::from_value(v["phases"].clone()).unwrap();
    let start = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
    let law = hitch_planner::time_optimal::PhaseLaw::new(&start, &phases);
    let end = TrailerRobot::new(0.0, 1.0)
        .unwrap()
        .simulate_with(start, &law, &SimOptions::default().with_tolerance(1e-13))
        .unwrap()
        .end();
    assert!(end.error_to(&pose(&v["goal"])) <= 1e-9);
    for (limit, want) in [("1e-9", "time limit"), ("-1", "--time-limit")] {
        let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
            .args([
                "time-optimal",
                "--from",
                "0,0,0,0",
                "--to",
                "0.6,0.3,0.2,0.1",
                "--time-limit",
                limit,
            ])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{limit}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{limit}: {err}");
    }
}
