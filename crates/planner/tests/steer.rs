//! Laumond's steering methods (`hitch_planner::steer`): re-simulation of
//! the true system, the chained form's conjugation, the iteration.

use hitch_core::Rng;
use hitch_planner::Query;
use hitch_planner::steer::{
    ChainedChart, SteerMethod, SteerOptions, SteerStop, law_figures, steer,
};
use hitch_trailer::{SimOptions, TrailerPose, TrailerRobot};
use nalgebra::Vector4;

/// A local query: goal at a seeded random pose (`φ = 0` when `l_r > 0`),
/// start within `r` of it in every coordinate.
fn local_query(g: &mut Rng, lr: f64, r: f64) -> Query {
    let robot = TrailerRobot::new(lr, g.uniform(1.0, 5.0)).unwrap();
    let goal = TrailerPose::new(
        g.uniform(-3.0, 3.0),
        g.uniform(-3.0, 3.0),
        g.uniform(-1.5, 1.5),
        if lr == 0.0 { g.uniform(-0.8, 0.8) } else { 0.0 },
    );
    let start = TrailerPose::new(
        goal.x + g.uniform(-r, r),
        goal.y + g.uniform(-r, r),
        goal.theta + g.uniform(-r, r),
        goal.phi + g.uniform(-r, r),
    );
    Query::new(robot, start, goal)
}

/// The plan's law, re-simulated independently at a tighter tolerance than
/// the planner's, ends where the plan says, within 1e-9 of the goal when
/// the plan claims success.
fn check_resimulation(q: &Query, p: &hitch_planner::steer::SteerPlan) {
    if p.law.is_empty() {
        assert!(p.reached.error_to(&q.start) <= 0.0);
        if p.stop == SteerStop::Converged {
            assert!(q.start.error_to(&q.goal) <= 1e-9);
        }
        return;
    }
    let t = q
        .robot
        .simulate_with(
            q.start,
            &p.law,
            &SimOptions::default().with_tolerance(1e-13),
        )
        .unwrap();
    assert!(
        t.end().error_to(&p.reached) < 1e-10,
        "{} vs {}",
        t.end(),
        p.reached
    );
    if p.stop == SteerStop::Converged {
        assert!(
            t.end().error_to(&q.goal) <= 1e-9,
            "{}",
            t.end().error_to(&q.goal)
        );
    }
}

/// Local queries converge for `l_r = 0` (any goal) and for `l_r > 0` with
/// the goal's `φ = 0` (`φ_goal ≠ 0`: the next test).
#[test]
fn local_queries_converge_and_resimulate() {
    let mut g = Rng(18);
    for method in [SteerMethod::Piecewise, SteerMethod::Sinusoidal] {
        for lr in [0.0, 1.0] {
            let mut ok = 0;
            let n = 20;
            for _ in 0..n {
                let q = local_query(&mut g, lr, 0.05);
                let p = steer(&q, method, &SteerOptions::default()).unwrap();
                check_resimulation(&q, &p);
                // Every kept round ends below the start's error or below
                // its homogeneous norm in the chart at the goal.
                assert!(p.history.iter().all(|e| e.is_finite()));
                if p.stop == SteerStop::Converged {
                    ok += 1;
                }
            }
            if method == SteerMethod::Sinusoidal && lr > 0.0 {
                // Sinusoids on the chart's Engel system: not exact, the
                // iteration stops (Diverged) on some queries; measured in
                // RESULTS.md, here only "mostly".
                assert!(2 * ok >= n, "{method:?} l_r = {lr}: {ok}/{n} converged");
            } else {
                assert!(ok == n, "{method:?} l_r = {lr}: {ok}/{n} converged");
            }
        }
    }
}

/// `l_r > 0` with `φ_goal ≠ 0`: the chart methods contract the homogeneous
/// norm of the privileged chart at the goal, while the max-norm error of a
/// round can grow (docs/math/steering.md); keeping rounds that decrease
/// either, piecewise-constant steering converges on every seeded local
/// query, sinusoidal steering (not exact on the chart's Engel system) on
/// most at `l_r = 1`.
#[test]
fn off_axle_goals_with_a_joint_angle_converge() {
    let mut g = Rng(5);
    for (lr, lt) in [(1.0, 2.0), (2.0, 1.5)] {
        let robot = TrailerRobot::new(lr, lt).unwrap();
        for method in [SteerMethod::Piecewise, SteerMethod::Sinusoidal] {
            let (mut ok, n) = (0, 12);
            for _ in 0..n {
                let goal = TrailerPose::new(0.0, 0.0, 0.0, g.uniform(-0.8, 0.8));
                let start = TrailerPose::new(
                    g.uniform(-0.3, 0.3),
                    g.uniform(-0.3, 0.3),
                    g.uniform(-0.3, 0.3),
                    goal.phi + g.uniform(-0.3, 0.3),
                );
                let q = Query::new(robot, start, goal);
                let p = steer(&q, method, &SteerOptions::default()).unwrap();
                check_resimulation(&q, &p);
                if p.stop == SteerStop::Converged {
                    ok += 1;
                }
            }
            if method == SteerMethod::Piecewise {
                assert_eq!(ok, n, "{method:?} l_r = {lr}");
            } else if lr <= 1.0 {
                // Sinusoids: most at l_r = 1; at l_r = 2 a minority (13/40
                // in docs/math/steering.md), checked here by re-simulation
                // only.
                assert!(3 * ok >= 2 * n, "{method:?} l_r = {lr}: {ok}/{n}");
            }
        }
    }
}

#[test]
fn chained_form_is_exact_for_lr_zero() {
    // Through the chained form the trailer follows the model exactly: the
    // first round already ends within the RK4 error of the model path, far
    // from the goal too.
    let mut g = Rng(181);
    for _ in 0..10 {
        let q = local_query(&mut g, 0.0, 0.6);
        let p = steer(
            &q,
            SteerMethod::Sinusoidal,
            &SteerOptions {
                max_iterations: 1,
                ..SteerOptions::default()
            },
        )
        .unwrap();
        if p.stop == SteerStop::OutOfDomain {
            continue;
        }
        assert!(p.history[0] < 1e-6, "{:?}", p.history);
        let full = steer(&q, SteerMethod::Sinusoidal, &SteerOptions::default()).unwrap();
        assert_eq!(full.stop, SteerStop::Converged);
        assert!(full.iterations <= 3, "{:?}", full.history);
        check_resimulation(&q, &full);
    }
}

fn field(robot: &TrailerRobot, q: &TrailerPose, u: (f64, f64)) -> Vector4<f64> {
    robot.velocity(q, u.0, u.1)
}

#[test]
fn chained_form_conjugates_the_fields() {
    // D z(q) · (u₁X₁ + u₂X₂)(q) = (w₁, w₂, z₂w₁, z₃w₁) with w the chained
    // controls of u, by central differences of the chart; and the feedback
    // maps w back to u.
    let mut g = Rng(1818);
    for _ in 0..100 {
        let robot = TrailerRobot::new(0.0, g.uniform(0.5, 5.0)).unwrap();
        let goal = TrailerPose::new(
            g.uniform(-2.0, 2.0),
            g.uniform(-2.0, 2.0),
            g.uniform(-3.0, 3.0),
            g.uniform(-1.0, 1.0),
        );
        let chart = ChainedChart::new(&robot, &goal).unwrap();
        let q = TrailerPose::new(
            goal.x + g.uniform(-1.0, 1.0),
            goal.y + g.uniform(-1.0, 1.0),
            goal.theta + g.uniform(-0.6, 0.6),
            (goal.phi + g.uniform(-0.4, 0.4)).clamp(-1.2, 1.2),
        );
        let Some(z) = chart.to_chained(&q) else {
            continue;
        };
        let u = (g.uniform(-1.0, 1.0), g.uniform(-1.0, 1.0));
        let v = field(&robot, &q, u);
        let h = 1e-6;
        let qa = TrailerPose::from_vector(&(q.to_vector() + v * h));
        let qb = TrailerPose::from_vector(&(q.to_vector() - v * h));
        let dz = (chart.to_chained(&qa).unwrap() - chart.to_chained(&qb).unwrap()) / (2.0 * h);
        let w = chart.chained_controls(&q, u).unwrap();
        let expect = Vector4::new(w.0, w.1, z[1] * w.0, z[2] * w.0);
        let scale = 1.0 + expect.amax();
        assert!((dz - expect).amax() < 1e-6 * scale, "{dz} vs {expect}");
        let back = chart.trailer_controls(&z, w);
        assert!((back.0 - u.0).abs() < 1e-12 && (back.1 - u.1).abs() < 1e-12);
        let q2 = chart.from_chained(&z);
        assert!(q2.error_to(&q) < 1e-12);
    }
}

#[test]
fn outside_the_chained_domain_is_a_typed_stop() {
    let robot = TrailerRobot::new(0.0, 1.0).unwrap();
    let q = Query::new(
        robot,
        TrailerPose::new(0.0, 0.0, 2.5, 0.0),
        TrailerPose::new(0.0, 0.0, 0.0, 0.0),
    );
    let p = steer(&q, SteerMethod::Sinusoidal, &SteerOptions::default()).unwrap();
    assert_eq!(p.stop, SteerStop::OutOfDomain);
    assert!(p.law.is_empty());
}

#[test]
fn bad_options_are_typed_errors() {
    let mut g = Rng(3);
    let q = local_query(&mut g, 0.5, 0.1);
    for o in [
        SteerOptions {
            tolerance: f64::NAN,
            ..SteerOptions::default()
        },
        SteerOptions {
            max_iterations: 0,
            ..SteerOptions::default()
        },
    ] {
        assert!(steer(&q, SteerMethod::Piecewise, &o).is_err());
    }
    let bad = Query::new(q.robot, TrailerPose::new(f64::NAN, 0.0, 0.0, 0.0), q.goal);
    assert!(steer(&bad, SteerMethod::Sinusoidal, &SteerOptions::default()).is_err());
}

#[test]
fn figures_of_a_known_law() {
    // Piecewise-constant: cost and box time in closed form.
    let u = hitch_trailer::ControlTable::piecewise_constant(
        &[1.0, 2.0, 0.5],
        &[(1.0, 0.0), (-0.6, 0.8), (0.3, -0.4)],
    )
    .unwrap();
    let f = law_figures(&u);
    assert!((f.cost - (1.0 + 2.0 + 0.25)).abs() < 1e-12);
    assert!((f.box_time - (1.0 + 1.6 + 0.2)).abs() < 1e-12);
    assert_eq!(f.cusps, 2);
}

/// A deadline that has already passed stops both methods with the
/// time-limit error before any round, for seeded queries of both robot
/// kinds (on-axle and off-axle); without a deadline the same queries run.
/// The start = goal query needs no round, so it converges whatever the
/// deadline (the limit stops work, it does not fail a finished answer).
#[test]
fn a_passed_deadline_is_the_time_limit_error() {
    let passed = hitch_core::Deadline::at(std::time::Instant::now());
    let mut g = Rng(1818);
    for lr in [0.0, 1.0] {
        for _ in 0..3 {
            let q = local_query(&mut g, lr, 0.4);
            for m in [SteerMethod::Piecewise, SteerMethod::Sinusoidal] {
                let o = SteerOptions::default().with_deadline(passed);
                match steer(&q, m, &o) {
                    Err(hitch_planner::PlannerError::TimeLimit { best_error }) => {
                        // No round ran: the best error is the start's.
                        let e0 = q.error_of(&q.start);
                        assert!((best_error - e0).abs() <= 1e-15 * e0, "{m:?}");
                    }
                    other => panic!("{m:?} l_r = {lr}: {other:?}"),
                }
                let free = steer(&q, m, &SteerOptions::default()).unwrap();
                assert!(free.iterations >= 1, "{m:?}: {:?}", free.stop);
            }
            let same = Query::new(q.robot, q.goal, q.goal);
            let p = steer(
                &same,
                SteerMethod::Sinusoidal,
                &SteerOptions::default().with_deadline(passed),
            )
            .unwrap();
            assert_eq!(p.stop, SteerStop::Converged);
        }
    }
}
