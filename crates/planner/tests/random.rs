//! Seeded random queries of the benchmark distribution (a subset;
//! `hitch-probe planner random-queries` runs 1,000).

use crate::common::random_queries::random_query;
use hitch_planner::prec::TARGET_ERROR;
use hitch_planner::{PlanOptions, plan};

#[test]
fn seeded_random_queries_reach_the_goal() {
    let n = 40;
    let mut fails = vec![];
    let mut worst_time = 0.0f64;
    for i in 0..n {
        let (r, q0, q1) = random_query(7, i);
        match plan(&r, &q0, &q1, &PlanOptions::default()) {
            Ok(p) => {
                assert!(p.error <= TARGET_ERROR);
                worst_time = worst_time.max(p.seconds);
            }
            Err(e) => fails.push(format!("#{i}: {e}")),
        }
    }
    eprintln!(
        "{} of {n} reached; slowest {worst_time:.3} s; failures: {fails:?}",
        n as usize - fails.len()
    );
    assert!(fails.len() <= 1, "{fails:?}");
}

#[test]
fn plans_are_deterministic_for_a_seed() {
    let (r, q0, q1) = random_query(3, 5);
    let o = PlanOptions {
        seed: 11,
        ..PlanOptions::default()
    };
    let a = plan(&r, &q0, &q1, &o).unwrap();
    let b = plan(&r, &q0, &q1, &o).unwrap();
    assert_eq!(a.pieces, b.pieces);
    assert_eq!(a.candidate, b.candidate);
}
