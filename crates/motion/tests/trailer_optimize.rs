//! The trailer's path-optimization pass and Hybrid A*'s search from the
//! tighter end: every path is re-checked by `hitch-testkit`'s independent
//! checker (controls re-simulated by hitch-trailer's integrator, both
//! bodies against every obstacle with the exact polygon predicate, the
//! joint limit, the goal to 1e-6), the optimization never makes a path
//! dearer, leaves no run of equal primitives unmerged and no motion of
//! duration ≤ 1e-9, and gives the same motions on one and two threads.

use hitch_motion::trailer::{Motion, TrailerPlan, plan_scenario};
use hitch_motion::{Options, TrailerMethod};
use hitch_world::Scenario;

fn load(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn hybrid() -> Options {
    Options {
        trailer_method: TrailerMethod::HybridAStar,
        ..Options::default()
    }
}

fn check(sc: &Scenario, p: &TrailerPlan) {
    hitch_testkit::check_plan(sc, p).unwrap_or_else(|e| panic!("{}: {e}", sc.name));
    assert!(
        p.cost <= p.initial_cost + 1e-9,
        "{}: optimized {} > initial {}",
        sc.name,
        p.cost,
        p.initial_cost
    );
    assert!(
        p.motions.iter().all(|m| m.duration() > 1e-9),
        "{}: a negligible motion is left",
        sc.name
    );
    for w in p.motions.windows(2) {
        if let (Motion::Constant { u1, u2, .. }, Motion::Constant { u1: v1, u2: v2, .. }) =
            (&w[0], &w[1])
        {
            assert!(
                u1.to_bits() != v1.to_bits() || u2.to_bits() != v2.to_bits(),
                "{}: two equal primitives in a row were not merged",
                sc.name
            );
        }
    }
}

/// Hybrid A* then the optimization pass on both shipped trailer
/// scenarios: certified, no dearer than the first path, merged, and the
/// same on one and two threads (the greedy and random shortcuts steer in
/// parallel).
#[test]
fn optimized_hybrid_paths_pass_the_independent_check() {
    for name in ["trailer_loading_bay", "trailer_corridor"] {
        let sc = load(name);
        let runs: Vec<TrailerPlan> = [1, 2]
            .iter()
            .map(|&threads| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .expect("a thread pool");
                pool.install(|| plan_scenario(&sc, &hybrid()))
                    .unwrap_or_else(|e| panic!("{name}: {e}"))
            })
            .collect();
        check(&sc, &runs[0]);
        assert_eq!(runs[0].motions, runs[1].motions, "{name}: 1 vs 2 threads");
        eprintln!(
            "{name}: {} cost {:.3} (first path {:.3}), {} cusps, {} shortcuts, {} motions",
            runs[0].method,
            runs[0].cost,
            runs[0].initial_cost,
            runs[0].cusps,
            runs[0].shortcuts,
            runs[0].motions.len()
        );
    }
}

/// The same query both ways (start and goal swapped): one of the two
/// grows its tree from the goal (the tighter end) and drives its
/// primitives backwards; both paths pass the independent check.
#[test]
fn hybrid_plans_a_query_and_its_reverse() {
    let sc = load("trailer_loading_bay");
    let reversed = Scenario {
        start: sc.goal,
        goal: sc.start,
        ..sc.clone()
    };
    for s in [&sc, &reversed] {
        let p = plan_scenario(s, &hybrid()).unwrap_or_else(|e| panic!("{e}"));
        check(s, &p);
    }
}
