//! Small-time locality of exact steering (Laumond's subdivision needs it):
//! seeded random queries at the homogeneous scales `r = 1e-1 … 1e-4`
//! reach `ε ≤ 1e-9` at a cost `≤ C·‖q̃‖`, `‖q̃‖` the homogeneous norm
//! `(x⁴ + y⁴ + z² + |v|^{4/3})^{1/4}` of the query in the Engel chart at the
//! goal (the sub-Riemannian quasi-norm of the query; the weights 1, 1, 2, 3
//! of the privileged coordinates).

use hitch_core::Rng;
use hitch_planner::prec::TARGET_ERROR;
use hitch_planner::{PlanOptions, plan};
use hitch_trailer::coords::{Coords, EngelChart};
use hitch_trailer::{TrailerPose, TrailerRobot};
use nalgebra::Vector4;

/// The locality constant: the nilpotent distance of a point at
/// homogeneous norm 1 is at most ≈ 6.4 (the figure-eight to `(0, 0, 0, ±1)`,
/// length 6.37), and Newton adds a few percent.
const C: f64 = 8.0;

#[test]
fn small_queries_have_small_cost() {
    let robot = TrailerRobot::new(1.0, 4.0).unwrap();
    let goal = TrailerPose::new(0.3, -0.2, 0.5, 0.2);
    let chart = EngelChart::new(&robot, &goal, Coords::Privileged).unwrap();
    let mut rng = Rng(2026);
    let mut worst = 0.0f64;
    let mut fails = vec![];
    for r in [1e-1, 1e-2, 1e-3, 1e-4] {
        for i in 0..4 {
            // A random direction at homogeneous norm 1, dilated by r; the
            // last query of each scale lies next to the figure-eight line
            // (0, 0, 0, v), where the Engel solver fails.
            let mut u = [0.0; 4];
            for v in &mut u {
                *v = rng.uniform(-1.0, 1.0);
            }
            if i == 3 {
                u = [1e-3 * u[0], 0.0, 0.0, u[3].signum()];
            }
            let n = hitch_engel::group::homogeneous_norm(u);
            let e = Vector4::new(
                r * u[0] / n,
                r * u[1] / n,
                r * r * u[2] / n.powi(2),
                r.powi(3) * u[3] / n.powi(3),
            );
            let q0 = chart.from_engel(&e).unwrap();
            let norm = hitch_engel::group::homogeneous_norm([e[0], e[1], e[2], e[3]]);
            match plan(&robot, &q0, &goal, &PlanOptions::default()) {
                Ok(p) => {
                    assert!(p.error <= TARGET_ERROR, "r {r} #{i}: ε = {:e}", p.error);
                    let ratio = p.cost / norm;
                    eprintln!(
                        "r {r:e} #{i}: cost {:.3e} norm {norm:.3e} ratio {ratio:.3} ({:.3} s)",
                        p.cost, p.seconds
                    );
                    worst = worst.max(ratio);
                    if ratio > C {
                        fails.push(format!("r {r} #{i}: cost/‖q̃‖ = {ratio}"));
                    }
                }
                Err(e) => fails.push(format!("r {r} #{i}: {e}")),
            }
        }
    }
    eprintln!("worst cost/‖q̃‖ = {worst:.3}");
    assert!(fails.is_empty(), "{fails:?}");
}

/// A tiny query next to the figure-eight line: `(0, 0, 0, 0) → (1e-4, 0, 0, 1e-4)`
/// (`l_r = 1, l_t = 4`); its chart point is `(−1e-4, −2e-9, 0, 1.28e-3)`,
/// next to the figure-eight line, `‖q̃‖ = 0.1086`. Before the fix the Engel
/// solver failed on it and a fallback won: cost 5.04 (46 ‖q̃‖), 5 cusps.
/// Also for `l_r = 0.6, l_t = 2.5` (the trailer scenarios' rig), where it
/// cost 5.04 with 5 cusps.
#[test]
fn the_reported_tiny_query_is_local() {
    for (l_r, l_t) in [(1.0, 4.0), (0.6, 2.5)] {
        let robot = TrailerRobot::new(l_r, l_t).unwrap();
        let q0 = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
        let q1 = TrailerPose::new(1e-4, 0.0, 0.0, 1e-4);
        let chart = EngelChart::new(&robot, &q1, Coords::Privileged).unwrap();
        let e = chart.to_engel(&q0).unwrap();
        let norm = hitch_engel::group::homogeneous_norm([e[0], e[1], e[2], e[3]]);
        let p = plan(&robot, &q0, &q1, &PlanOptions::default()).unwrap();
        eprintln!(
            "tiny query ({l_r}, {l_t}): cost {} norm {norm} ({} s)",
            p.cost, p.seconds
        );
        assert!(p.error <= TARGET_ERROR);
        assert!(p.cost <= C * norm, "cost {} > {C}·{norm}", p.cost);
    }
}
