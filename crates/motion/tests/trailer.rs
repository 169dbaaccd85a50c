//! Plans both trailer scenarios and checks each path independently of the
//! planner's certificate: the controls are re-simulated by hitch-trailer's
//! adaptive integrator and sampled every 2 ms of control time (≤ 6 mm of
//! body motion); at every sample both bodies, placed by the scenario's own
//! geometry (`Vehicle::bodies`), are tested with the exact polygon
//! overlap predicate against every obstacle and against each other, the
//! bounds and the joint limit are checked, and the end is the goal to 1e-6
//! in all four coordinates. Runs on one and on two threads give the same
//! path. The Laumond method's pieces are checked to be exact steering
//! solutions (each call re-simulated from its own start state), and in an
//! open world its cost is compared with two independent references: the
//! straight distance (a lower bound, `|ẋ| ≤ |u|`) and the sub-Riemannian
//! quasi-norm of the query.

use hitch_motion::Options;
use hitch_motion::trailer::{TrailerPlan, plan_scenario};
use hitch_trailer::TrailerPose;
use hitch_world::{Scenario, State};

fn load(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn verify(sc: &Scenario, p: &TrailerPlan) {
    if let Err(e) = hitch_testkit::check_plan(sc, p) {
        panic!("independent check: {e}");
    }
}

fn run(name: &str) -> TrailerPlan {
    let sc = load(name);
    let p = plan_scenario(&sc, &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
    verify(&sc, &p);
    // Deterministic on one and on two threads (guides, pieces and
    // shortcuts are steered in parallel with rayon).
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        let again = pool
            .install(|| plan_scenario(&sc, &Options::default()))
            .expect("replan");
        assert_eq!(
            again.motions, p.motions,
            "deterministic on {threads} threads"
        );
    }
    eprintln!(
        "{name}: {}, cost {:.3} (initial {:.3}), cusps {}, clearance {:.3} certified / {:.3} sampled, joint ≥ {:.3}, goal error {:.1e}, {} motions, {:.0} ms",
        p.method,
        p.cost,
        p.initial_cost,
        p.cusps,
        p.clearance.certified,
        p.clearance.sampled,
        p.joint_clearance,
        p.goal_error,
        p.motions.len(),
        p.seconds * 1e3
    );
    p
}

#[test]
fn trailer_reverses_into_the_loading_bay() {
    let p = run("trailer_loading_bay");
    // From the far start the manoeuvre has a cusp (whichever stage of
    // `auto` found it): it pulls past and reverses in.
    assert!(p.cusps >= 1);
    // The robot ends facing out of the bay, so the trailer went in first:
    // the robot's speed is negative at the end.
    let law = hitch_motion::trailer::MotionLaw::new(&p.motions).expect("law");
    let t1 = *law.knots().last().expect("knots");
    let (u1, _) = hitch_trailer::ControlLaw::at(&law, t1 - 1e-6);
    assert!(u1 < 0.0, "arrives reversing, u1 = {u1}");
}

#[test]
fn trailer_through_the_corridor() {
    let p = run("trailer_corridor");
    // Start and goal are 16 + 20 m apart along the corridor's centre line,
    // less the corner: the straight distance bounds the cost below.
    assert!(p.cost >= (24.0f64 - 8.0).hypot(24.0 - 4.0));
}

#[test]
fn a_sealed_corridor_is_no_path() {
    let mut sc = load("trailer_corridor");
    sc.world
        .add(
            hitch_world::Obstacle::Polygon {
                points: vec![[22.0, 14.0], [26.0, 14.0], [26.0, 15.0], [22.0, 15.0]],
            },
            "plug",
        )
        .expect("valid polygon");
    // No time limit: `auto`'s budgets are counts, and when no stage finds
    // a path it returns Hybrid A*'s proof that none exists at its
    // resolution (not the last stage's error), whatever the machine's load.
    let r = plan_scenario(&sc, &Options::default());
    match r {
        Err(hitch_motion::Error::NoPathAtResolution { .. }) => {}
        other => panic!(
            "expected a proof of no path at resolution, got {:?}",
            other.err()
        ),
    }
}

/// A time limit too short for a first path is a clear error.
#[test]
fn a_time_limit_before_a_first_path_is_a_clear_error() {
    let sc = load("trailer_corridor");
    let o = Options {
        time_limit: Some(1e-9),
        ..Options::default()
    };
    match plan_scenario(&sc, &o) {
        Err(hitch_motion::Error::NoPath { reason }) => {
            assert!(reason.contains("time limit"), "{reason}")
        }
        other => panic!("expected a time-limit error, got {other:?}"),
    }
}

/// The displacement bounds behind the no-tunnelling certificate: for
/// random configurations and unit-speed controls, every corner of both
/// bodies (placed by the scenario's geometry) moves, by a central finite
/// difference of the true flow (closed-form primitives, checked against
/// the simulator in the unit tests), no faster than `K_r` (robot) and
/// `K_t` (trailer), and `φ` no faster than `K_φ`.
#[test]
fn displacement_bounds_hold() {
    use hitch_motion::trailer::{Rig, primitive_pose};
    let sc = load("trailer_corridor");
    let rig = Rig::of(&sc.vehicle).expect("valid").expect("a trailer");
    let (k_r, k_t, k_phi) = rig.speed_bounds();
    let mut seed = 7u64;
    let mut unit = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let h = 1e-6;
    let mut worst = [0.0f64; 3];
    for _ in 0..5000 {
        let q = TrailerPose::new(0.0, 0.0, unit() * 6.3, (unit() - 0.5) * 2.4);
        let a = unit() * std::f64::consts::TAU;
        let (u1, u2) = (a.cos(), a.sin());
        let corners = |q: &TrailerPose| {
            let st = State {
                pose: hitch_car::Pose::new(q.x, q.y, q.theta),
                phi: Some(q.phi),
            };
            let b = sc.vehicle.bodies(st);
            [
                b[0].0.corners(b[0].1).expect("rectangle"),
                b[1].0.corners(b[1].1).expect("rectangle"),
            ]
        };
        let (qa, qb) = (
            primitive_pose(&rig.robot, &q, -u1, -u2, h),
            primitive_pose(&rig.robot, &q, u1, u2, h),
        );
        let (ca, cb) = (corners(&qa), corners(&qb));
        for body in 0..2 {
            for k in 0..4 {
                let v = (cb[body][k][0] - ca[body][k][0]).hypot(cb[body][k][1] - ca[body][k][1])
                    / (2.0 * h);
                worst[body] = worst[body].max(v / [k_r, k_t][body]);
            }
        }
        worst[2] = worst[2].max(((qb.phi - qa.phi) / (2.0 * h)).abs() / k_phi);
    }
    // Ratios ≤ 1 (up to the finite difference), and not vacuous.
    for (w, what) in worst.iter().zip(["robot", "trailer", "φ"]) {
        assert!(*w <= 1.0 + 1e-6, "{what}: speed / bound = {w}");
        assert!(*w > 0.7, "{what}: the bound is far from tight ({w})");
    }
}

/// Every steering call of a Laumond plan (both scenarios), re-simulated on
/// its own from the
/// state it starts from (`rtol = atol = 1e-12`), ends at the state it was
/// asked to reach within `1e-9` (max-norm, angles mod 2π); the calls chain
/// (each starts at the previous one's target) from the start to the goal
/// and cover the motions in order.
#[test]
fn laumond_pieces_are_exact_steering_solutions() {
    use hitch_motion::trailer::{MotionLaw, Rig, TrailerMethod};
    use hitch_trailer::{SimOptions, TrailerPose};
    for name in ["trailer_loading_bay", "trailer_corridor"] {
        let sc = load(name);
        let o = Options {
            trailer_method: TrailerMethod::Laumond,
            ..Options::default()
        };
        let p = plan_scenario(&sc, &o).unwrap_or_else(|e| panic!("{name}: {e}"));
        verify(&sc, &p);
        let rig = Rig::of(&sc.vehicle).expect("valid").expect("a trailer");
        let pose =
            |s: &State| TrailerPose::new(s.pose.x, s.pose.y, s.pose.theta, s.phi.unwrap_or(0.0));
        let (start, goal) = (pose(&sc.start), pose(&sc.goal));
        // The greedy shortcuts of the optimization pass join calls: a few
        // remain (each still one exact steering call).
        assert!(p.calls.len() >= 2, "{name}: {} calls", p.calls.len());
        assert_eq!(p.calls[0].from, start);
        assert_eq!(p.calls.last().expect("calls").to, goal);
        let mut next = 0;
        let mut worst = 0.0f64;
        for (k, c) in p.calls.iter().enumerate() {
            assert_eq!(
                c.first, next,
                "{name}: call {k} starts where the previous ends"
            );
            next = c.first + c.len;
            if k > 0 {
                assert_eq!(c.from, p.calls[k - 1].to, "{name}: call {k} chains");
            }
            let m = &p.motions[c.first..c.first + c.len];
            let law = MotionLaw::new(m).expect("law");
            let tr = rig
                .robot
                .simulate_with(c.from, &law, &SimOptions::default().with_tolerance(1e-12))
                .expect("simulates");
            let e = hitch_planner::piece::pose_error(&tr.end(), &c.to);
            worst = worst.max(e);
            assert!(e <= 1e-9, "{name}: call {k}: end error {e:e}");
        }
        assert_eq!(next, p.motions.len());
        eprintln!(
            "{name}: {}, {} calls, worst end error {worst:.1e}",
            p.method,
            p.calls.len()
        );
    }
}

/// In an open world (no obstacles, 80 m × 80 m) Laumond's scheme is near
/// the sub-Riemannian size of the query: for seven start–goal pairs (ahead,
/// ahead with a turn, sideways, turned round, behind, a jack-knifed start,
/// a diagonal), the cost is at least the straight distance (`|ẋ| ≤ |u|`)
/// and at most `2.5 ×` the quasi-norm `‖q̃‖ = (x⁴ + y⁴ + z² + |v|^{4/3})^{1/4}`
/// of the start in the Engel chart at the goal (hitch-trailer's privileged
/// coordinates; for these queries `‖q̃‖` is 1–1.7 × the straight distance).
#[test]
fn laumond_in_the_open_is_near_the_quasi_norm() {
    use hitch_motion::trailer::{Rig, TrailerMethod, plan_trailer};
    use hitch_trailer::TrailerPose;
    use hitch_trailer::coords::{Coords, EngelChart};
    let sc = load("trailer_loading_bay");
    let rig = Rig::of(&sc.vehicle).expect("valid").expect("a trailer");
    let world = hitch_world::World::new([0.0, 0.0, 80.0, 80.0]).expect("bounds");
    let o = Options {
        trailer_method: TrailerMethod::Laumond,
        ..Options::default()
    };
    let a = TrailerPose::new(30.0, 40.0, 0.0, 0.0);
    let goals = [
        TrailerPose::new(45.0, 40.0, 0.0, 0.0),
        TrailerPose::new(44.0, 45.0, 0.7, 0.0),
        TrailerPose::new(36.0, 48.0, 1.5, -0.3),
        TrailerPose::new(40.0, 40.0, std::f64::consts::PI, 0.0),
        TrailerPose::new(20.0, 40.0, 0.0, 0.0),
        TrailerPose::new(42.0, 34.0, -0.5, 0.8),
        TrailerPose::new(38.0, 30.0, -1.0, 0.2),
    ];
    let mut fails = vec![];
    for (i, b) in goals.iter().enumerate() {
        let chart = EngelChart::new(&rig.robot, b, Coords::Privileged).expect("chart");
        let e = chart.to_engel(&a).expect("in the chart");
        let q =
            (e[0].powi(4) + e[1].powi(4) + e[2].powi(2) + e[3].abs().powf(4.0 / 3.0)).powf(0.25);
        let d = (b.x - a.x).hypot(b.y - a.y);
        match plan_trailer(&world, &rig, a, *b, &o) {
            Ok(p) => {
                assert!(p.goal_error < 1e-6, "#{i}: goal error {:e}", p.goal_error);
                eprintln!(
                    "#{i}: cost {:.3}, straight {d:.3}, ‖q̃‖ {q:.3}, cost/‖q̃‖ {:.3}, {} cusps, {}",
                    p.cost,
                    p.cost / q,
                    p.cusps,
                    p.method
                );
                if p.cost < d - 1e-9 || p.cost > 2.5 * q {
                    fails.push(format!("#{i}: cost {} vs straight {d}, ‖q̃‖ {q}", p.cost));
                }
            }
            Err(e) => fails.push(format!("#{i}: {e}")),
        }
    }
    assert!(fails.is_empty(), "{fails:?}");
}

/// RRT-Connect alone (`--method rrt-connect`, seed 3) plans both trailer
/// scenarios; each path passes the independent check above (re-simulated
/// controls sampled every 2 ms, exact polygon overlap, bounds, joint limit,
/// goal to 1e-6 on all four coordinates), and the same seed gives the same
/// motions on one and on two threads (the bridges of exact steering are
/// evaluated in parallel, chosen in a fixed order).
#[test]
fn rrt_connect_plans_both_trailer_scenarios() {
    use hitch_motion::trailer::TrailerMethod;
    let o = Options {
        trailer_method: TrailerMethod::RrtConnect,
        seed: 3,
        ..Options::default()
    };
    for name in ["trailer_loading_bay", "trailer_corridor"] {
        let sc = load(name);
        let p = plan_scenario(&sc, &o).unwrap_or_else(|e| panic!("{name}: {e}"));
        verify(&sc, &p);
        assert!(!p.method.starts_with("laumond"), "{}", p.method);
        assert!(p.expansions >= 2 && !p.timed_out);
        // The straight distance bounds any path's cost below (|ẋ| ≤ |u|).
        let (a, b) = (sc.start.pose, sc.goal.pose);
        assert!(p.cost >= (b.x - a.x).hypot(b.y - a.y));
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool");
            let again = pool.install(|| plan_scenario(&sc, &o)).expect("replan");
            assert_eq!(
                again.motions, p.motions,
                "{name}: deterministic on {threads} threads"
            );
        }
        eprintln!(
            "{name}: {}, cost {:.3} (initial {:.3}), {} cusps, clearance {:.3}, joint ≥ {:.3}, goal error {:.1e}, {:.0} ms",
            p.method,
            p.cost,
            p.initial_cost,
            p.cusps,
            p.clearance.certified,
            p.joint_clearance,
            p.goal_error,
            p.seconds * 1e3
        );
    }
}

/// RRT-Connect's time limit: before a first path it is the clear
/// "no path found" error naming the limit; a limit that falls after the
/// first path returns that path (checked independently), marked
/// `timed_out` if the shortcuts were cut short.
#[test]
fn rrt_connect_honours_the_time_limit() {
    use hitch_motion::trailer::TrailerMethod;
    let sc = load("trailer_loading_bay");
    let o = |t: f64| Options {
        trailer_method: TrailerMethod::RrtConnect,
        time_limit: Some(t),
        ..Options::default()
    };
    match plan_scenario(&sc, &o(1e-9)) {
        Err(hitch_motion::Error::NoPath { reason }) => {
            assert!(
                reason.contains("time limit") && reason.contains("RRT-Connect"),
                "{reason}"
            )
        }
        other => panic!("expected a time-limit error, got {other:?}"),
    }
    match plan_scenario(&sc, &o(0.05)) {
        Ok(p) => verify(&sc, &p),
        Err(hitch_motion::Error::NoPath { reason }) => {
            assert!(reason.contains("time limit"), "{reason}")
        }
        Err(e) => panic!("unexpected error {e}"),
    }
}

/// Where Laumond's scheme fails `auto` falls back to the other stages: in
/// the loading bay's yard from `[10, 10, −0.8, 0.5]` (next to the pillar,
/// trailer bent) no guide's states are free, so `--method laumond` is
/// "no path found"; `auto` plans it by another stage (Hybrid A* or
/// RRT-Connect), and the path passes the independent check.
#[test]
fn auto_falls_back_where_laumond_fails() {
    use hitch_motion::trailer::TrailerMethod;
    let mut sc = load("trailer_loading_bay");
    sc.start = State {
        pose: hitch_car::Pose::new(10.0, 10.0, -0.8),
        phi: Some(0.5),
    };
    let laumond = Options {
        trailer_method: TrailerMethod::Laumond,
        ..Options::default()
    };
    assert!(matches!(
        plan_scenario(&sc, &laumond),
        Err(hitch_motion::Error::NoPath { .. })
    ));
    let p = plan_scenario(&sc, &Options::default()).expect("auto plans it");
    assert!(!p.method.starts_with("laumond"), "{}", p.method);
    verify(&sc, &p);
    eprintln!(
        "auto from [10, 10, −0.8, 0.5]: {}, cost {:.3}, {} cusps, {:.0} ms",
        p.method,
        p.cost,
        p.cusps,
        p.seconds * 1e3
    );
}

/// Laumond's scheme checks the limit inside its subdivision passes: with
/// 0.05 s on the loading bay it returns a path (checked independently) or
/// the "no path found" error naming the time limit, never another error.
#[test]
fn laumond_honours_the_time_limit() {
    use hitch_motion::trailer::TrailerMethod;
    let sc = load("trailer_loading_bay");
    let o = Options {
        trailer_method: TrailerMethod::Laumond,
        time_limit: Some(0.05),
        ..Options::default()
    };
    match plan_scenario(&sc, &o) {
        Ok(p) => verify(&sc, &p),
        Err(hitch_motion::Error::NoPath { reason }) => {
            assert!(reason.contains("time limit"), "{reason}")
        }
        Err(e) => panic!("unexpected error {e}"),
    }
}

/// Reliability on random queries (the probe `hitch-probe motion
/// trailer-random` measures 50 per world): six seeded random
/// collision-free starts per world, planned by `auto` to the scenario's
/// goal (no time limit: the budgets are counts), every path passing the independent check. In
/// the corridor only starts facing the goal along it are drawn (a start
/// facing the other way must turn the rig round in the 4 m corridor, which
/// no method finds: the probe's 28 failures of 50 are all such starts).
#[test]
fn random_starts_plan_and_pass_the_check() {
    use hitch_core::Rng;
    use hitch_motion::trailer::Rig;
    use hitch_testkit::{check_plan, draw, faces_the_goal};
    // No time limit: `auto`'s budgets are counts, so the outcome does not
    // depend on the machine's load (a wall-clock limit made this test fail
    // by chance on a loaded machine).
    let opt = Options {
        time_limit: None,
        ..Options::default()
    };
    for name in ["trailer_loading_bay", "trailer_corridor"] {
        let base = load(name);
        let rig = Rig::of(&base.vehicle).unwrap().expect("a trailer");
        let mut rng = Rng(0x5eed ^ name.len() as u64);
        let (mut solved, mut failures) = (0, Vec::new());
        // Six per world: 8.0 s at load 3.5 (ten took 12.4 s).
        for _ in 0..6 {
            let mut sc = base.clone();
            sc.start = loop {
                let s = draw(&sc, &rig, &mut rng, opt.margin);
                if name != "trailer_corridor" || faces_the_goal(&s) {
                    break s;
                }
            };
            let s = sc.start;
            match plan_scenario(&sc, &opt) {
                Ok(p) => match check_plan(&sc, &p) {
                    Ok(_) => solved += 1,
                    Err(e) => failures.push(format!("{s:?}: failed the check: {e}")),
                },
                Err(e) => failures.push(format!("{s:?}: {e}")),
            }
        }
        eprintln!("{name}: {solved}/6 random starts");
        assert!(failures.is_empty(), "{name}: {failures:#?}");
    }
}
