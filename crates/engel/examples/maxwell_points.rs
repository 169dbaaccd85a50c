//! Targets with more than one optimal curve. On the plane z = 0 the
//! reflection ε₁ maps an optimal geodesic to a curve of the same length to
//! the same point; where the two differ the target is a Maxwell point and
//! `solve_all` returns both. One [`Solver`] is built and shared by several
//! threads.
//!
//! `cargo run --release -p hitch-engel --example maxwell_points`

use hitch_engel::{Multiplicity, Solver};
use rayon::prelude::*;

fn main() -> Result<(), hitch_engel::EngelError> {
    let solver = Solver::new();
    let targets: Vec<[f64; 4]> = [0.2, 0.5, 1.0, 2.0]
        .iter()
        .map(|&x| [x, 0.3, 0.0, 0.4])
        .collect();
    // Answers do not depend on the number of threads.
    let answers: Vec<_> = targets
        .par_iter()
        .map(|&q| solver.solve_all(q))
        .collect::<Result<_, _>>()?;
    for (q, all) in targets.iter().zip(&answers) {
        let kind = match all[0].certificate().multiplicity {
            Multiplicity::Unique => "unique".to_string(),
            Multiplicity::Finite(n) => format!("{n} minimizers"),
            Multiplicity::Continuum => "a continuum".to_string(),
        };
        println!("{q:?}: {kind}");
        for g in all {
            let l = g.covector();
            println!(
                "  length {:.12}  theta {:+.6}  c {:+.6}  alpha {:+.6}  ({})",
                g.length(),
                l.theta,
                l.c,
                l.alpha,
                g.certificate().stage
            );
        }
    }
    Ok(())
}
