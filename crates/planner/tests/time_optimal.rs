//! The numerical time-optimal solver (`hitch_planner::time_optimal`): the
//! goal within 1e-9 on the true system, the lower bound, the known time of
//! straight moves, the Pontryagin checks.

use hitch_core::Rng;
use hitch_planner::time_optimal::{TimeOptimalOptions, lower_bound, robot, time_optimal};
use hitch_trailer::{SimOptions, TrailerPose};

fn check(start: TrailerPose, goal: TrailerPose) -> hitch_planner::time_optimal::TimeOptimal {
    let r = time_optimal(&start, &goal, &TimeOptimalOptions::default()).unwrap();
    // Independent re-simulation of the table at a tighter tolerance.
    let t = robot()
        .unwrap()
        .simulate_with(
            start,
            &r.table().unwrap(),
            &SimOptions::default().with_tolerance(1e-13),
        )
        .unwrap();
    assert!(
        t.end().error_to(&goal) <= 1e-9,
        "{}",
        t.end().error_to(&goal)
    );
    // The box.
    assert!(
        r.controls
            .iter()
            .all(|u| u.0.abs() <= 1.0 && u.1.abs() <= 1.0)
    );
    assert!(r.time >= lower_bound(&start, &goal) - 1e-12);
    assert!(r.time <= r.sr_time * 1.35, "{} vs SR {}", r.time, r.sr_time);
    r
}

#[test]
fn straight_moves_take_their_length() {
    for d in [0.5, 1.5, -1.0] {
        let goal = TrailerPose::new(d, 0.0, 0.0, 0.0);
        let r = check(TrailerPose::new(0.0, 0.0, 0.0, 0.0), goal);
        // Optimal: u = (±1, 0) for |d|; the bound is |d|.
        assert!((r.time - d.abs()).abs() < 1e-3 * d.abs(), "{d}: {}", r.time);
        eprintln!("{d}: {} {}", r.time, r.structure_text());
    }
}

#[test]
fn random_queries_reach_the_goal_above_the_bound() {
    let mut g = Rng(2013);
    for _ in 0..4 {
        let goal = TrailerPose::new(
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
            g.uniform(-0.8, 0.8),
            g.uniform(-0.5, 0.5),
        );
        let r = check(TrailerPose::new(0.0, 0.0, 0.0, 0.0), goal);
        let p = &r.pontryagin;
        // Every saturated control has the sign of the maximum principle's
        // switching function; the Hamiltonian is constant up to the direct
        // method's discretization (equal intervals cannot place switches).
        assert_eq!(p.sign_agreement.0, p.sign_agreement.1);
        assert!(p.sign_agreement.1 > 0);
        assert!(p.hamiltonian_spread < 0.5, "{}", p.hamiltonian_spread);
        eprintln!(
            "T {} lb {} sr {} {} kkt {:.2e} signs {:?} H spread {:.2e} H0 {:.3}",
            r.time,
            r.lower_bound,
            r.sr_time,
            r.structure_text(),
            p.stationarity,
            p.sign_agreement,
            p.hamiltonian_spread,
            p.hamiltonian[0]
        );
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let q = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
    let bad = TrailerPose::new(f64::INFINITY, 0.0, 0.0, 0.0);
    let o = TimeOptimalOptions::default();
    assert!(time_optimal(&bad, &q, &o).is_err());
    assert!(time_optimal(&q, &bad, &o).is_err());
    for intervals in [0, 3, 401] {
        let o = TimeOptimalOptions { intervals, ..o };
        assert!(matches!(
            time_optimal(&q, &TrailerPose::new(1.0, 0.0, 0.0, 0.0), &o),
            Err(hitch_planner::PlannerError::InvalidInput {
                name: "intervals",
                ..
            })
        ));
    }
    // Start = goal: nothing to do.
    assert!(lower_bound(&q, &q) <= 0.0);
    let r = time_optimal(&q, &q, &o).unwrap();
    assert!(r.time <= 0.0 && r.controls.is_empty() && r.error <= 0.0);
}
