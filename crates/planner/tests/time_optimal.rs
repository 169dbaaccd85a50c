//! The numerical time-optimal solver (`hitch_planner::time_optimal`): the
//! goal within 1e-9 on the true system, the lower bound (checked as a bound
//! on random feasible motions), the known time and structure of moves whose
//! bound is attained, the Pontryagin checks on the refined switching
//! structure, and why the Reeds–Shepp length of the projection is not a
//! bound under the box.

use hitch_core::Rng;
use hitch_planner::time_optimal::{
    MIN_WORK, Termination, TimeOptimalOptions, elementary_lower_bound, lower_bound, robot,
    time_optimal, trailer_distance,
};
use hitch_trailer::{ControlTable, SimOptions, TrailerPose};

fn check(start: TrailerPose, goal: TrailerPose) -> hitch_planner::time_optimal::TimeOptimal {
    check_with(start, goal, &TimeOptimalOptions::default())
}

fn check_with(
    start: TrailerPose,
    goal: TrailerPose,
    o: &TimeOptimalOptions,
) -> hitch_planner::time_optimal::TimeOptimal {
    let r = time_optimal(&start, &goal, o).unwrap();
    // Independent re-simulation of the answer's law (singular arcs
    // included) at a tighter tolerance; a table where no phase is singular.
    let t = robot()
        .unwrap()
        .simulate_with(
            start,
            &r.law().unwrap(),
            &SimOptions::default().with_tolerance(1e-13),
        )
        .unwrap();
    assert_eq!(r.table().is_ok(), r.phases.iter().all(|p| !p.singular));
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
    assert!(
        r.phases
            .iter()
            .all(|p| p.u1.abs() <= 1.0 && p.u2.abs() <= 1.0 && p.duration >= 0.0)
    );
    let sum: f64 = r.phases.iter().map(|p| p.duration).sum();
    assert!((sum - r.time).abs() <= 1e-12 * (1.0 + r.time));
    assert!(r.time >= lower_bound(&start, &goal) - 1e-12);
    assert!(r.time <= r.direct_time * (1.0 + 1e-9));
    assert!(r.time <= r.sr_time * 1.35, "{} vs SR {}", r.time, r.sr_time);
    // The termination and the per-answer verdict agree with the check's
    // residuals, and the work stays within the budget.
    assert_eq!(r.extremal, r.check.as_ref().is_some_and(|c| c.passed()));
    match r.termination {
        Termination::Extremal => assert!(r.extremal),
        Termination::NotCertified => assert!(!r.extremal),
        Termination::BudgetExhausted | Termination::TimeLimit => {}
    }
    assert!(r.work <= o.work, "{} > {}", r.work, o.work);
    if let Some(c) = &r.check {
        assert_eq!(
            c.passed(),
            c.minimum_gap <= 1e-6
                && c.hamiltonian_spread <= 1e-6
                && (c.hamiltonian.0 + 1.0).abs() <= 1e-6
                && (c.hamiltonian.1 + 1.0).abs() <= 1e-6
                && c.sign_agreement.0 == c.sign_agreement.1
        );
    }
    r
}

/// The goal reached by constant controls `u` for `t` (true simulator).
fn end_of(u: (f64, f64), t: f64) -> TrailerPose {
    let table = ControlTable::piecewise_constant(&[t], &[u]).unwrap();
    robot()
        .unwrap()
        .simulate_with(
            TrailerPose::new(0.0, 0.0, 0.0, 0.0),
            &table,
            &SimOptions::default().with_tolerance(1e-13),
        )
        .unwrap()
        .end()
}

#[test]
fn turning_at_full_speed_takes_the_heading_change() {
    // u = (1, ±1) for t turns the heading by t, so T ≥ |Δθ| = t is attained:
    // the optimum is the single bang arc, and the solver must find it.
    for (u2, t) in [(1.0, 0.7), (-1.0, 1.2)] {
        let goal = end_of((1.0, u2), t);
        let r = check(TrailerPose::new(0.0, 0.0, 0.0, 0.0), goal);
        assert!(r.refined, "{}", r.word);
        assert!((r.time - t).abs() < 1e-6, "{t}: {} ({})", r.time, r.word);
        let s = if u2 > 0.0 { "B+" } else { "B-" };
        assert_eq!(r.word, format!("u1: B+; u2: {s}"));
    }
}

#[test]
fn rotation_in_place_beats_reeds_shepp() {
    // u = (0, 1) for π/2 turns the robot in place with the trailer's
    // heading fixed (φ̇ = −u₂): T = π/2 = |Δθ|, the bound. The projection
    // (0,0,0) → (0,0,π/2) needs a Reeds–Shepp path of length > π/2 (the car
    // cannot turn in place), so the Reeds–Shepp length of the projection is
    // not a lower bound under the box (docs/math/time-optimal.md).
    let goal = end_of((0.0, 1.0), std::f64::consts::FRAC_PI_2);
    assert!(goal.x.abs() < 1e-12 && goal.y.abs() < 1e-12);
    let r = check(TrailerPose::new(0.0, 0.0, 0.0, 0.0), goal);
    assert!(
        (r.time - std::f64::consts::FRAC_PI_2).abs() < 1e-6,
        "{}",
        r.time
    );
    assert!(r.lower_bound >= std::f64::consts::FRAC_PI_2 - 1e-9);
}

#[test]
fn the_lower_bound_is_below_every_feasible_motion() {
    // Random box controls: the time they take is an upper bound of the
    // optimum, so no lower bound may exceed it.
    let mut g = Rng(18);
    let mut better = 0;
    for _ in 0..60 {
        let k = 1 + (g.uniform(0.0, 5.0) as usize);
        let d: Vec<f64> = (0..k).map(|_| g.uniform(0.05, 1.2)).collect();
        let u: Vec<(f64, f64)> = (0..k)
            .map(|_| (g.uniform(-1.0, 1.0), g.uniform(-1.0, 1.0)))
            .collect();
        let start = TrailerPose::new(
            g.uniform(-1.0, 1.0),
            g.uniform(-1.0, 1.0),
            g.uniform(-3.0, 3.0),
            g.uniform(-1.5, 1.5),
        );
        let end = robot()
            .unwrap()
            .simulate_with(
                start,
                &ControlTable::piecewise_constant(&d, &u).unwrap(),
                &SimOptions::default().with_tolerance(1e-13),
            )
            .unwrap()
            .end();
        let t: f64 = d.iter().sum();
        let lb = lower_bound(&start, &end);
        let el = elementary_lower_bound(&start, &end);
        assert!(lb <= t + 1e-9, "bound {lb} above a feasible time {t}");
        assert!(lb >= el);
        let sr = trailer_distance(&start, &end).unwrap();
        if sr > el * 1.01 {
            better += 1;
        }
    }
    // The SE(2) distance of the trailer's axle is the better bound often.
    assert!(better >= 10, "{better}");
}

#[test]
fn straight_moves_take_their_length() {
    for d in [0.5, 1.5, -1.0] {
        let goal = TrailerPose::new(d, 0.0, 0.0, 0.0);
        let r = check(TrailerPose::new(0.0, 0.0, 0.0, 0.0), goal);
        // Optimal: u = (±1, 0) for |d|; the bound is |d|.
        assert!((r.time - d.abs()).abs() < 1e-9 * d.abs(), "{d}: {}", r.time);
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
        // The direct method: every saturated control has the sign of the
        // maximum principle's switching function (its Hamiltonian per
        // interval is not constant: equal intervals cannot place switches).
        assert_eq!(p.sign_agreement.0, p.sign_agreement.1);
        assert!(p.sign_agreement.1 > 0);
        // The refinement on the switching structure: H ≡ −1 along the
        // phases, the minimum condition, the switching signs.
        assert!(r.refined, "{goal}: {}", r.word);
        let c = r.check.as_ref().unwrap();
        assert!(c.hamiltonian_spread < 1e-6, "{}", c.hamiltonian_spread);
        assert!((c.hamiltonian.0 + 1.0).abs() < 1e-6);
        assert!(c.minimum_gap < 1e-6, "{}", c.minimum_gap);
        assert_eq!(c.sign_agreement.0, c.sign_agreement.1);
        assert!(c.sign_agreement.1 > 0);
        assert!(c.singular_h < 1e-4, "{}", c.singular_h);
        eprintln!(
            "T {} lb {} sr {} {} kkt {:.2e} signs {:?} H spread {:.2e} H0 {:.3}",
            r.time,
            r.lower_bound,
            r.sr_time,
            r.word,
            p.stationarity,
            p.sign_agreement,
            p.hamiltonian_spread,
            p.hamiltonian[0]
        );
    }
}

/// A small work budget ends the solve early, deterministically (the same
/// answer twice), within the budget, and the answer still reaches the goal
/// (re-simulated in `check_with`) no slower than the direct method's.
#[test]
fn a_small_budget_ends_early_and_still_reaches_the_goal() {
    use crate::common::random_queries::random_query;
    // Random query 4 of seed 7 needs about 1.2e7 units (RESULTS.md).
    let (_, start, goal) = random_query(7, 4);
    let o = TimeOptimalOptions {
        work: 3 * MIN_WORK,
        ..TimeOptimalOptions::default()
    };
    let a = check_with(start, goal, &o);
    assert_eq!(a.termination, Termination::BudgetExhausted);
    assert!(a.work <= o.work, "{}", a.work);
    let b = time_optimal(&start, &goal, &o).unwrap();
    assert_eq!(a, b);
}

/// The caller's deadline is honoured: one that has passed before the
/// solve ends it with the time-limit error (there is no answer yet), and
/// a budget below the minimum is refused by name.
#[test]
fn a_passed_deadline_and_a_tiny_budget_are_typed_errors() {
    let (q, g) = (
        TrailerPose::new(0.0, 0.0, 0.0, 0.0),
        TrailerPose::new(0.5, 0.3, 0.4, -0.2),
    );
    let o = TimeOptimalOptions {
        deadline: hitch_core::Deadline::after_secs(Some(0.0)),
        ..TimeOptimalOptions::default()
    };
    assert!(matches!(
        time_optimal(&q, &g, &o),
        Err(hitch_planner::PlannerError::TimeLimit { .. })
    ));
    let o = TimeOptimalOptions {
        work: MIN_WORK - 1,
        ..TimeOptimalOptions::default()
    };
    assert!(matches!(
        time_optimal(&q, &g, &o),
        Err(hitch_planner::PlannerError::InvalidInput { name: "work", .. })
    ));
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
    assert!(r.phases.is_empty() && r.check.is_none());
}

/// A singular arc of `u₂` (`h₂ ≡ 0`, `u₂ = −λ₄`): on seeded queries whose
/// answer has one and is reported an extremal, the costate of the check
/// keeps `h₂` at zero along the arc and `H ≡ −1`, and the arc's law obeys
/// the singular control `u̇₂ = u₁u₂ cos φ` on the true simulator's
/// trajectory: `u₂(t) = u₂(t₀) exp ∫ u₁ cos φ` by an independent quadrature
/// of the simulated `φ`.
#[test]
fn singular_arcs_are_extremal_and_follow_the_singular_control() {
    use crate::common::random_queries::random_query;
    use hitch_trailer::ControlLaw;
    let mut seen = 0;
    // Seed 7 of the comparison table; queries 40 and 3 end as extremals
    // with a singular arc of u2 (RESULTS.md).
    for i in [40, 3, 22] {
        let (_, start, goal) = random_query(7, i);
        let r = check(start, goal);
        let Some(c) = r.check.as_ref() else { continue };
        if c.minimum_gap > 1e-6 || !r.phases.iter().any(|p| p.singular) {
            continue;
        }
        seen += 1;
        assert!(c.singular_h < 1e-6, "{}", c.singular_h);
        assert!((c.hamiltonian.0 + 1.0).abs() < 1e-6 && (c.hamiltonian.1 + 1.0).abs() < 1e-6);
        let law = r.law().unwrap();
        let traj = robot()
            .unwrap()
            .simulate_with(start, &law, &SimOptions::default().with_tolerance(1e-13))
            .unwrap();
        let mut t0 = 0.0;
        for p in &r.phases {
            if p.singular && p.duration > 0.05 {
                // Simpson on 400 panels of the simulated φ.
                let n = 400;
                let f = |t: f64| p.u1 * traj.pose_at(t0 + t).unwrap().phi.cos();
                let h = p.duration / n as f64;
                let mut acc = f(0.0) + f(p.duration);
                for k in 1..n {
                    acc += if k % 2 == 1 { 4.0 } else { 2.0 } * f(k as f64 * h);
                }
                let integral = acc * h / 3.0;
                let end = law.at(t0 + p.duration * (1.0 - 1e-12)).1;
                let want = p.u2 * integral.exp();
                assert!((end - want).abs() < 1e-7, "{end} vs {want}");
                assert!(end.abs() <= 1.0 + 1e-12);
            }
            t0 += p.duration;
        }
    }
    assert!(seen >= 1, "no singular extremal among the seeded queries");
}
