//! The truck planner (`hitch_motion::truck`) on generated problems among
//! obstacles, every path checked independently: re-simulated by
//! hitch-trailer's adaptive Dormand–Prince integrator (not the planner's
//! closed form), goal within 1e-6 in all four coordinates, `|κ| ≤ 1/R_min`
//! on every piece, `|φ| ≤ φ_max` along the path, and both bodies sampled
//! every few millimetres against the obstacles (hitch-testkit's polygon
//! of each obstacle, the exact overlap predicate), the bounds and — for a
//! hitch behind the axle — each other. Typed errors, and the same plan on
//! 1 and 2 threads.

#[path = "../examples/common/truck_family.rs"]
mod family;

use hitch_car::Pose;
use hitch_motion::{Error, Options, Plan, TruckPlan, truck};
use hitch_tractor::{State, Tractor};
use hitch_trailer::{ControlTable, SimOptions, TrailerPose, TrailerRobot};
use hitch_world::{Obstacle, Scenario, World, geom};

/// The per-level expansion cap of the tests (a count: the tests never
/// depend on the clock).
const CAP: usize = 3000;

/// Independent check of `p` in `world` (module docs); `Ok(least sampled
/// body clearance)`.
fn check(world: &World, v: &Tractor, p: &TruckPlan) -> Result<f64, String> {
    let kmax = v.max_curvature();
    for (i, piece) in p.pieces.iter().enumerate() {
        if piece.curvature.abs() > kmax * (1.0 + 1e-12) {
            return Err(format!(
                "piece {i}: |κ| = {} > {kmax}",
                piece.curvature.abs()
            ));
        }
    }
    let pieces: Vec<_> = p.pieces.iter().filter(|x| x.length != 0.0).collect();
    let start = TrailerPose::new(p.start.x, p.start.y, p.start.theta, p.start.phi);
    let robot = TrailerRobot::new(v.hitch_offset, v.trailer_length).map_err(|e| e.to_string())?;
    let durations: Vec<f64> = pieces.iter().map(|x| x.length.abs()).collect();
    let controls: Vec<(f64, f64)> = pieces
        .iter()
        .map(|x| (x.length.signum(), x.length.signum() * x.curvature))
        .collect();
    let polys: Vec<_> = world
        .obstacles()
        .iter()
        .map(hitch_testkit::check::polygon_of)
        .collect();
    let b = world.bounds();
    let mut samples = vec![start];
    let mut end = start;
    if !pieces.is_empty() {
        let table =
            ControlTable::piecewise_constant(&durations, &controls).map_err(|e| e.to_string())?;
        let traj = robot
            .simulate_with(
                start,
                &table,
                &SimOptions::default().with_phi_max(v.phi_max),
            )
            .map_err(|e| e.to_string())?;
        if let Some(t) = traj.phi_violation() {
            return Err(format!("joint limit broken at t = {t}"));
        }
        end = traj.end();
        let total: f64 = durations.iter().sum();
        let n = (total / 0.005).ceil() as usize;
        for k in 0..=n {
            let t = (total * k as f64 / n as f64).min(total);
            samples.push(traj.pose_at(t).map_err(|e| e.to_string())?);
        }
    }
    let e = State::new(end.x, end.y, end.theta, end.phi).error_to(p.goal);
    if e.is_nan() || e > 1e-6 {
        return Err(format!("re-simulated goal error {e:e}"));
    }
    let mut least = f64::INFINITY;
    for q in samples {
        if q.phi.abs() > v.phi_max {
            return Err(format!("φ = {} beyond the joint limit", q.phi));
        }
        let s = State::new(q.x, q.y, q.theta, q.phi);
        let a = s.trailer_pose(v);
        let bodies = [
            (v.tractor_body, Pose::new(q.x, q.y, q.theta)),
            (v.trailer_body, Pose::new(a[0], a[1], a[2])),
        ];
        let mut corners = Vec::new();
        for (fp, pose) in bodies {
            let c = fp.corners(pose).ok_or("rectangular bodies expected")?;
            if c.iter()
                .any(|p| !(p[0] > b[0] && p[0] < b[2] && p[1] > b[1] && p[1] < b[3]))
            {
                return Err(format!("outside the bounds at {q:?}"));
            }
            for (i, poly) in polys.iter().enumerate() {
                if geom::polygons_overlap(&c, poly) {
                    return Err(format!("hits {} at {q:?}", world.name(i)));
                }
            }
            least = least.min(world.clearance(&fp, pose));
            corners.push(c);
        }
        if v.hitch_offset > 0.0 && geom::polygons_overlap(&corners[0], &corners[1]) {
            return Err(format!("tractor and trailer overlap at {q:?}"));
        }
    }
    if least < p.clearance.certified - 1e-9 {
        return Err(format!(
            "the certificate {} is not below the sampled clearance {least}",
            p.clearance.certified
        ));
    }
    Ok(least)
}

/// Seeded generated problems (all three vehicles): every plan found
/// passes the independent check; the others end with a typed search error
/// within the cap. (2 of these 4 are found within the cap when this was
/// written — the family's success rate at larger budgets is measured by
/// the `truck_family` example, `crates/motion/RESULTS.md`.)
#[test]
fn generated_problems_are_planned_and_pass_the_independent_check() {
    let opt = Options::default();
    let mut found = 0;
    let n = 4;
    for i in 0..n {
        let p = family::problem(5, i);
        match truck::plan_truck_counted(&p.world, &p.vehicle, p.start, p.goal, &opt, Some(CAP)) {
            Ok(plan) => {
                found += 1;
                assert!(plan.goal_error <= 1e-9, "{i}: {}", plan.goal_error);
                let least = check(&p.world, &p.vehicle, &plan)
                    .unwrap_or_else(|e| panic!("{i} ({}): {e}", p.name));
                assert!(least >= 0.5 * opt.margin && plan.clearance.certified >= 0.5 * opt.margin);
                assert!(plan.joint_clearance > 0.0 && plan.cost >= plan.length);
                assert_eq!(plan.reached, plan.path().end(&p.vehicle));
            }
            Err(e) => assert!(
                matches!(e, Error::NoPath { .. } | Error::NoPathAtResolution { .. }),
                "{i}: {e}"
            ),
        }
    }
    eprintln!("truck family: {found}/{n} within {CAP} expansions per level");
    assert!(found >= 2, "{found}/{n}");
}

/// The same plan, bit for bit, on 1 and 2 threads (the analytic
/// expansions run in parallel batches).
#[test]
fn plans_do_not_depend_on_the_thread_count() {
    let opt = Options::default();
    let run = |threads: usize, i: u64| {
        let p = family::problem(5, i);
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                truck::plan_truck_counted(&p.world, &p.vehicle, p.start, p.goal, &opt, Some(CAP))
                    .map(|mut x| {
                        x.seconds = 0.0;
                        x
                    })
                    .map_err(|e| e.to_string())
            })
    };
    for i in [0, 1] {
        assert_eq!(run(1, i), run(2, i), "problem {i}");
    }
}

/// A wall across the yard: both levels close every state reachable from
/// the start, and the answer says so.
#[test]
fn a_sealed_goal_is_no_path_at_resolution() {
    let v = Tractor::car_with_caravan();
    let mut w = World::new([0.0, 0.0, 60.0, 30.0]).unwrap();
    w.add(
        Obstacle::Polygon {
            points: vec![[30.0, 0.0], [31.0, 0.0], [31.0, 30.0], [30.0, 30.0]],
        },
        "wall",
    )
    .unwrap();
    let r = truck::plan_truck(
        &w,
        &v,
        State::new(12.0, 15.0, 0.0, 0.0),
        State::new(48.0, 15.0, 0.0, 0.0),
        &Options::default(),
    );
    assert!(matches!(r, Err(Error::NoPathAtResolution { .. })), "{r:?}");
}

/// Bad input: typed errors naming the field.
#[test]
fn bad_input_gives_typed_errors() {
    let v = Tractor::car_with_caravan();
    let w = World::new([0.0, 0.0, 60.0, 30.0]).unwrap();
    let a = State::new(12.0, 15.0, 0.0, 0.0);
    let b = State::new(40.0, 15.0, 0.0, 0.0);
    let field = |r: Result<TruckPlan, Error>| match r {
        Err(Error::Invalid { field, .. }) => field,
        Err(Error::Collides { field, .. }) => format!("collides:{field}"),
        other => format!("{other:?}"),
    };
    let o = Options::default();
    assert_eq!(
        field(truck::plan_truck(&w, &v, State { phi: 1.5, ..a }, b, &o)),
        "start"
    );
    assert_eq!(
        field(truck::plan_truck(&w, &v, a, State { x: f64::NAN, ..b }, &o)),
        "goal"
    );
    assert_eq!(
        field(truck::plan_truck(&w, &v, State { x: 3.0, ..a }, b, &o)),
        "collides:start"
    );
    let bad = Tractor {
        max_steer: 2.0,
        ..v
    };
    assert_eq!(
        field(truck::plan_truck(&w, &bad, a, b, &o)),
        "vehicle.max_steer"
    );
    let m = Options { margin: -1.0, ..o };
    assert_eq!(field(truck::plan_truck(&w, &v, a, b, &m)), "margin");
    // A scenario whose caravan overlaps the car straight behind: the
    // scenario loads (fields are fine), the planner's conversion names it.
    let text = r#"
bounds = [0.0, 0.0, 60.0, 30.0]
start = [12.0, 15.0, 0.0, 0.0]
goal = [40.0, 15.0, 0.0, 0.0]
[vehicle]
kind = "truck"
wheelbase = 2.7
min_radius = 5.0
hitch_offset = 1.0
trailer_length = 1.5
phi_max = 0.9
tractor = { shape = "rectangle", length = 4.6, width = 1.8, rear_overhang = 0.9 }
trailer = { shape = "rectangle", length = 5.0, width = 2.2, rear_overhang = 1.5 }
"#;
    let sc = Scenario::from_toml(text, std::path::Path::new("."), "t.toml").unwrap();
    assert_eq!(field(truck::plan_scenario(&sc, &o)), "vehicle.trailer");
    let r = hitch_motion::plan(&sc, &o);
    assert!(matches!(r, Err(Error::Invalid { .. })), "{r:?}");
    // A straight drive in the open through hitch_motion::plan: a truck plan.
    let ok = text.replace("trailer_length = 1.5", "trailer_length = 4.0");
    let sc = Scenario::from_toml(&ok, std::path::Path::new("."), "t.toml").unwrap();
    let Ok(Plan::Truck(p)) = hitch_motion::plan(&sc, &o) else {
        panic!("a truck plan")
    };
    let v = truck::tractor_of(&sc.vehicle).unwrap().unwrap();
    check(&sc.world, &v, &p).unwrap();
    assert!((p.length - 28.0).abs() < 1e-6 && p.cusps == 0);
    let tr = Plan::Truck(p).trajectory(0.25).unwrap();
    assert!(tr.samples().iter().all(|s| s.trailer.is_some()));
}

/// The optimization pass never trades gear changes for length for free:
/// with the default zero cusp penalty the plan has at most the search's
/// cusps and at most its cost; with a positive penalty it has at most the
/// search's cost with that penalty (and may have more cusps only then).
/// On the shipped pull-out (a shortcut once took it from 1 cusp to 4) and
/// seeded family problems, every plan re-simulated.
#[test]
fn the_optimization_pass_adds_no_cusp_for_free() {
    let sc = Scenario::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/caravan_pull_out.toml"
    ))
    .unwrap();
    let v = truck::tractor_of(&sc.vehicle).unwrap().unwrap();
    let st =
        |s: &hitch_world::State| State::new(s.pose.x, s.pose.y, s.pose.theta, s.phi.unwrap_or(0.0));
    let mut cases = vec![(sc.world.clone(), v, st(&sc.start), st(&sc.goal))];
    for i in 0..2 {
        let p = family::problem(5, i);
        cases.push((p.world, p.vehicle, p.start, p.goal));
    }
    let mut planned = 0;
    for (k, (world, v, a, b)) in cases.iter().enumerate() {
        for penalty in [0.0, 5.0] {
            let opt = Options {
                cusp_penalty: penalty,
                ..Options::default()
            };
            let Ok(p) = truck::plan_truck_counted(world, v, *a, *b, &opt, Some(CAP)) else {
                continue;
            };
            planned += 1;
            check(world, v, &p).unwrap_or_else(|e| panic!("{k}, penalty {penalty}: {e}"));
            let tol = 1e-9 * (1.0 + p.searched_cost);
            assert!(
                p.cost <= p.searched_cost + tol,
                "{k}: {} > {}",
                p.cost,
                p.searched_cost
            );
            if penalty == 0.0 {
                assert!(
                    p.cusps <= p.searched_cusps,
                    "{k}: {} > {} cusps",
                    p.cusps,
                    p.searched_cusps
                );
            }
        }
    }
    assert!(planned >= 4, "{planned} plans");
}

/// Every shipped truck scenario plans (no time limit: the counts decide)
/// and its path passes the independent check.
#[test]
fn shipped_truck_scenarios_plan_and_pass_the_independent_check() {
    for file in [
        "caravan_pull_out.toml",
        "truck_dock_reverse.toml",
        "truck_dock_side.toml",
        "truck_caravan_pitch.toml",
        "truck_yard_slot.toml",
        "caravan_campsite.toml",
        "farm_gate.toml",
        "truck_alley_dock.toml",
    ] {
        let path = format!("{}/../../scenarios/{file}", env!("CARGO_MANIFEST_DIR"));
        let sc = Scenario::from_file(&path).unwrap();
        let v = truck::tractor_of(&sc.vehicle).unwrap().unwrap();
        let p = truck::plan_scenario(&sc, &Options::default())
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        check(&sc.world, &v, &p).unwrap_or_else(|e| panic!("{file}: {e}"));
    }
}
