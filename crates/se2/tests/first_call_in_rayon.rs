//! The shared solvers' tables are built on the first call; that call may
//! come from inside a rayon job (a planner solving targets in parallel).
//! This binary makes sure it is the very first call of the process, on a
//! 2-thread pool with every worker asking at once, and that the answers
//! equal those of a solver built outside rayon.

use hitch_se2::{Pose, elastica, se2};
use rayon::prelude::*;

#[test]
fn first_call_from_inside_a_rayon_job() {
    let targets: Vec<Pose> = (0..16)
        .map(|i| {
            let a = 0.4 * i as f64;
            Pose::new(0.5 * a.cos(), 0.5 * a.sin(), 0.3 * a - 1.0)
        })
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let (d, j): (Vec<f64>, Vec<f64>) = pool.install(|| {
        targets
            .par_iter()
            .map(|&q| {
                (
                    se2::solve(q, 1.0).unwrap().distance(),
                    elastica::solve(q, 1.0).unwrap().energy(),
                )
            })
            .unzip()
    });
    let (s, e) = (se2::Solver::new(), elastica::Solver::new());
    for (k, &q) in targets.iter().enumerate() {
        assert_eq!(
            s.solve(q, 1.0).unwrap().distance().to_bits(),
            d[k].to_bits()
        );
        assert_eq!(e.solve(q, 1.0).unwrap().energy().to_bits(), j[k].to_bits());
    }
}
