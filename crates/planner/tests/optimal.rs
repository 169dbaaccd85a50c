//! Optimal refinement: the extremals are normal extremals of the true
//! system (Hamiltonian first integral, discrete Pontryagin condition of an
//! independent direct discretization), reach the goal (checked by an
//! independent re-simulation of the sampled controls) and cost no more
//! than the exact plans they start from; the planner is deterministic on a
//! one- and a two-thread pool.

use crate::common::paper_examples::examples;
use crate::common::random_queries::random_query;
use hitch_planner::optimal::direct_covector;
use hitch_planner::prec::TARGET_ERROR;
use hitch_planner::{Method, PlanOptions, plan};
use hitch_trailer::control::{ControlTable, Interpolation};
use hitch_trailer::{SimOptions, TrailerRobot};

#[test]
fn optimal_plans_are_normal_extremals_no_costlier_than_exact() {
    for figure in ["parking 1", "parking 4", "parking 5"] {
        let ex = examples().into_iter().find(|e| e.figure == figure).unwrap();
        let robot = TrailerRobot::new(ex.lengths.0, ex.lengths.1).unwrap();
        let o = |m| PlanOptions {
            method: m,
            ..PlanOptions::default()
        };
        let exact = plan(&robot, &ex.start, &ex.goal, &o(Method::Exact)).unwrap();
        let opt = plan(&robot, &ex.start, &ex.goal, &o(Method::Optimal)).unwrap();
        let e = opt.extremal.as_ref().unwrap();
        eprintln!(
            "{figure}: exact {:.6}, optimal {:.6}, ε {:.1e}, |u| deviation {:.1e}",
            exact.cost, opt.cost, opt.error, e.speed_deviation
        );
        assert_eq!(opt.method, Method::Optimal);
        assert!(opt.error <= TARGET_ERROR, "{figure}: {}", opt.error);
        // No costlier than the exact plan it starts from.
        assert!(opt.cost <= exact.cost + 1e-9, "{figure}");
        // The cheapest exact start (the default exact plan or another
        // converged candidate of exact steering's first two stages).
        let sc = e.start_cost.unwrap();
        assert!(sc <= exact.cost && opt.cost <= sc + 1e-9, "{figure}: {sc}");
        // H = ½|u|² is a first integral: unit speed on [0, L].
        assert!(e.speed_deviation < 1e-8, "{figure}: {}", e.speed_deviation);
        // Re-simulate the sampled controls (step 1e-3, linear interpolation,
        // rtol 1e-10): lands on the goal within the sampling error.
        let s = opt.sample(1e-3).unwrap();
        let law = ControlTable::new(s.t, s.u1, s.u2, Interpolation::Linear).unwrap();
        let end = robot
            .simulate_with(ex.start, &law, &SimOptions::default().with_tolerance(1e-10))
            .unwrap()
            .end();
        assert!(end.difference(&ex.goal).amax() < 1e-5, "{figure}: {end}");
        // The discrete Pontryagin condition of the direct method (piecewise
        // constant controls, RK4 per interval — a different discretization)
        // holds on the extremal up to the discretization, but not on the
        // exact plan; and the direct method cannot shorten the extremal.
        let d_opt = direct_covector(&opt).unwrap();
        let d_ex = direct_covector(&exact).unwrap();
        eprintln!(
            "  initial stationarity: optimal {:.1e}, exact {:.1e}",
            d_opt.initial_stationarity, d_ex.initial_stationarity
        );
        assert!(d_opt.initial_stationarity < 2e-2, "{figure}");
        assert!(d_ex.initial_stationarity > 5.0 * d_opt.initial_stationarity);
        assert!(d_opt.cost > opt.cost * (1.0 - 1e-3), "{figure}");
    }
}

#[test]
fn plans_are_the_same_on_one_and_two_threads() {
    hitch_planner::warm_up();
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let (p1, p2) = (pool(1), pool(2));
    for i in 0..3 {
        let (r, q0, q1) = random_query(11, i);
        // The optimal method (≈ 1 s) on the first query only.
        let methods: &[Method] = if i == 0 {
            &[Method::Exact, Method::Optimal]
        } else {
            &[Method::Exact]
        };
        for &m in methods {
            let o = PlanOptions {
                method: m,
                seed: 5,
                ..PlanOptions::default()
            };
            let a = p1.install(|| plan(&r, &q0, &q1, &o));
            let b = p2.install(|| plan(&r, &q0, &q1, &o));
            match (a, b) {
                (Ok(a), Ok(b)) => {
                    assert_eq!(a.pieces, b.pieces, "query {i} {m:?}");
                    assert_eq!(a.candidate, b.candidate);
                    assert_eq!(a.extremal, b.extremal);
                    assert_eq!(a.error.to_bits(), b.error.to_bits());
                }
                (Err(a), Err(b)) => assert_eq!(a, b),
                (a, b) => panic!("query {i} {m:?}: {a:?} vs {b:?}"),
            }
        }
    }
}
