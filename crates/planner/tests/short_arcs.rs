//! Exact steering of short pieces along steady arcs (the obstacle
//! planner's subdivision queries; the bug: ε stalled at 2e-9 … 3.5e-7 for
//! 0.05–0.5 m pieces). Both states on an arc of curvature `κ`, heading
//! along it, the joint at its rest angle `φ*(κ)`; steered as hitch-world's
//! `quick_steer` does (the nilpotent step in the corrected chart split in 3
//! pieces, refined by `exact::refine`). Asserted: `ε ≤ 1e-9` both as
//! reported and re-simulated independently (hitch-trailer's adaptive
//! integrator at `rtol = atol = 1e-12` over the concatenated controls), and
//! the cost within 10 % of the arc's sub-Riemannian length `|s|√(1 + κ²)`
//! (the constant control's cost; locality). Goals whose joint angle is
//! 1e-8 off the rest angle (next to the abnormal curve) reach `ε ≤ 1e-9`
//! too, at a cost `≤ 8‖q̃‖` (`‖q̃‖` the homogeneous norm of the query in
//! the corrected Engel chart at the goal, as in `locality.rs`).

use hitch_core::Rng;
use hitch_planner::exact::refine;
use hitch_planner::piece::PlanLaw;
use hitch_planner::prec::TARGET_ERROR;
use hitch_planner::step::nilpotent_step;
use hitch_trailer::coords::{Coords, EngelChart};
use hitch_trailer::{SimOptions, TrailerPose, TrailerRobot};

/// Rest angle of the joint on an arc of curvature `κ` (the root of
/// `(X₁ + κX₂)_φ = −sin φ/l_t − κ(1 + l_r cos φ/l_t) = 0` near 0, for
/// `|κ| < 1/√(l_t² − l_r²)`); checked against the vector fields below.
fn steady_phi(robot: &TrailerRobot, kappa: f64) -> f64 {
    let (l_r, l_t) = (robot.l_r(), robot.l_t());
    -(kappa * l_t / (1.0 + kappa * kappa * l_r * l_r).sqrt()).asin() - (kappa * l_r).atan()
}

/// The state `s` metres along the arc of curvature `κ` from `q`, with the
/// joint angle `phi`.
fn along(q: &TrailerPose, kappa: f64, s: f64, phi: f64) -> TrailerPose {
    let (dx, dy) = if kappa == 0.0 {
        (s, 0.0)
    } else {
        ((kappa * s).sin() / kappa, (1.0 - (kappa * s).cos()) / kappa)
    };
    let (st, ct) = q.theta.sin_cos();
    TrailerPose::new(
        q.x + ct * dx - st * dy,
        q.y + st * dx + ct * dy,
        q.theta + kappa * s,
        phi,
    )
}

/// Steer `a → b` as `quick_steer` does; `(ε, ε re-simulated, cost)`.
fn steer(robot: &TrailerRobot, a: TrailerPose, b: TrailerPose) -> (f64, f64, f64) {
    let st = nilpotent_step(robot, &a, &b, Coords::Privileged, 1.0).unwrap();
    let r = refine(robot, a, b, &st.piece.split(3).unwrap()).unwrap();
    let law = PlanLaw::new(&r.pieces).unwrap();
    let o = SimOptions::default().with_tolerance(1e-12);
    let end = robot.simulate_with(a, &law, &o).unwrap().end();
    let cost: f64 = r.pieces.iter().map(|p| p.weighted_cost(1.0)).sum();
    (r.error, end.difference(&b).amax(), cost)
}

#[test]
fn near_steady_arc_pieces_reach_the_target_error() {
    let mut rng = Rng(77);
    let mut fails = vec![];
    for (lr, lt) in [(0.6, 2.5), (1.0, 4.0)] {
        let robot = TrailerRobot::new(lr, lt).unwrap();
        let kmax = 0.95 / (lt * lt - lr * lr).sqrt();
        for i in 0..6 {
            let s = 0.02 + 0.28 * rng.unit();
            let kappa = kmax * (2.0 * rng.unit() - 1.0);
            let gear = if i % 2 == 0 { 1.0 } else { -1.0 };
            let dphi = if i % 3 == 0 { -1e-8 } else { 1e-8 };
            let phi = steady_phi(&robot, kappa);
            let a = TrailerPose::new(0.5, -0.5, 6.0 * rng.unit() - 3.0, phi);
            let b = along(&a, kappa, gear * s, phi + dphi);
            let chart = EngelChart::new(&robot, &b, Coords::Privileged).unwrap();
            let e = chart.to_engel(&a).unwrap();
            let norm = hitch_engel::group::homogeneous_norm([e[0], e[1], e[2], e[3]]);
            let (err, resim, cost) = steer(&robot, a, b);
            if err > TARGET_ERROR || resim > TARGET_ERROR || cost > 8.0 * norm {
                fails.push(format!(
                    "l_r {lr} l_t {lt} κ {kappa:.3} s {:.3} Δφ {dphi:e}: ε {err:e}, \
                     re-simulated {resim:e}, cost {cost} vs ‖q̃‖ {norm}",
                    gear * s
                ));
            }
        }
    }
    assert!(fails.is_empty(), "{fails:#?}");
}

/// Goals whose joint angle is 1e-6 or 1e-4 off its rest angle (the
/// near-steady queries where Newton from the nilpotent step used to stall
/// at 3e-9 … 1e-6: about half of them failed): 24 seeded pieces on the
/// four robots, `κ` across the steady range, both gears, both signs of the
/// offset. Asserted: `ε ≤ 1e-9` as reported and re-simulated at 1e-12, and
/// the cost within the locality bound `8‖q̃‖` of `locality.rs`.
#[test]
fn near_steady_goals_off_by_1e6_and_1e4_reach_the_target_error() {
    let mut rng = Rng(4242);
    let mut fails = vec![];
    let mut worst = 0.0f64;
    for (lr, lt) in [(0.6, 2.5), (1.0, 4.0), (0.3, 1.5), (1.2, 3.0)] {
        let robot = TrailerRobot::new(lr, lt).unwrap();
        let kmax = 0.95 / (lt * lt - lr * lr).sqrt();
        for i in 0..6 {
            let s = 0.01 + 0.29 * rng.unit();
            let kappa = if i == 0 {
                0.0
            } else {
                kmax * (2.0 * rng.unit() - 1.0)
            };
            let gear = if i % 2 == 0 { 1.0 } else { -1.0 };
            let dphi = [1e-6, -1e-4, -1e-6, 1e-4][(i + (lr * 10.0) as usize) % 4];
            let phi = steady_phi(&robot, kappa);
            let a = TrailerPose::new(0.5, -0.5, 6.0 * rng.unit() - 3.0, phi);
            let b = along(&a, kappa, gear * s, phi + dphi);
            let chart = EngelChart::new(&robot, &b, Coords::Privileged).unwrap();
            let e = chart.to_engel(&a).unwrap();
            let norm = hitch_engel::group::homogeneous_norm([e[0], e[1], e[2], e[3]]);
            let (err, resim, cost) = steer(&robot, a, b);
            worst = worst.max(err.max(resim));
            if err > TARGET_ERROR || resim > TARGET_ERROR || cost > 8.0 * norm {
                fails.push(format!(
                    "l_r {lr} l_t {lt} κ {kappa:.3} s {:.3} Δφ {dphi:e}: ε {err:e}, \
                     re-simulated {resim:e}, cost {cost} vs ‖q̃‖ {norm}",
                    gear * s
                ));
            }
        }
    }
    eprintln!("24 near-steady pieces, worst ε {worst:e}");
    assert!(fails.is_empty(), "{fails:#?}");
}

#[test]
fn short_steady_arc_pieces_reach_the_target_error() {
    let mut rng = Rng(2027);
    let mut fails = vec![];
    let mut worst = 0.0f64;
    let mut n = 0;
    for (lr, lt) in [(0.6, 2.5), (1.0, 4.0), (0.3, 1.5), (1.2, 3.0)] {
        let robot = TrailerRobot::new(lr, lt).unwrap();
        // Steady arcs exist for |κ| < 1/√(l_t² − l_r²).
        let kmax = 0.95 / (lt * lt - lr * lr).sqrt();
        for i in 0..12 {
            // Fixed lengths down to 0.01 m, then seeded ones in [0.01, 0.3).
            let s = match i {
                0 => 0.01,
                1 => 0.05,
                2 => 0.2,
                _ => 0.01 + 0.29 * rng.unit(),
            };
            let kappa = match i % 4 {
                0 => 0.0,
                1 => 0.25f64.min(kmax),
                _ => kmax * (2.0 * rng.unit() - 1.0),
            };
            let gear = if i % 2 == 0 { 1.0 } else { -1.0 };
            let phi = steady_phi(&robot, kappa);
            let a = TrailerPose::new(rng.unit(), rng.unit(), 6.0 * rng.unit() - 3.0, phi);
            // The states are steady: φ̇ = 0 on the arc.
            let v = robot.velocity(&a, 1.0, kappa);
            assert!(v[3].abs() < 1e-12, "κ {kappa}: φ̇ = {}", v[3]);
            let b = along(&a, kappa, gear * s, phi);
            n += 1;
            let tag = format!("l_r {lr} l_t {lt} κ {kappa:.3} s {:.3}", gear * s);
            let (err, resim, cost) = steer(&robot, a, b);
            let ratio = cost / (s * (1.0 + kappa * kappa).sqrt());
            worst = worst.max(err.max(resim));
            if err > TARGET_ERROR || resim > TARGET_ERROR || ratio > 1.1 {
                fails.push(format!(
                    "{tag}: ε {err:e}, re-simulated {resim:e}, cost ratio {ratio}"
                ));
            }
        }
    }
    eprintln!("{n} short arc pieces, worst ε {worst:e}");
    assert!(fails.is_empty(), "{fails:#?}");
}

/// The deadline of `exact::refine_with`: unset or in the future, the result
/// is exactly `refine`'s (same pieces, error, iterations); already passed,
/// a query that needs iterations returns the typed time-limit error (with
/// the best error so far, finite) instead of a result.
#[test]
fn refine_deadline_is_honoured_and_neutral_when_unset() {
    use hitch_planner::PlannerError;
    use hitch_planner::exact::{RefineOptions, refine_with};
    use std::time::{Duration, Instant};
    let robot = TrailerRobot::new(0.6, 2.5).unwrap();
    let kappa = 0.1;
    let phi = steady_phi(&robot, kappa);
    let a = TrailerPose::new(0.4, -0.3, 0.7, phi);
    // Near-steady: the quick start stalls and the fallbacks run.
    let b = along(&a, kappa, 0.05, phi + 1e-6);
    let pieces = nilpotent_step(&robot, &a, &b, Coords::Privileged, 1.0)
        .unwrap()
        .piece
        .split(3)
        .unwrap();
    let plain = refine(&robot, a, b, &pieces).unwrap();
    assert!(plain.error <= TARGET_ERROR, "ε {:e}", plain.error);
    let none = refine_with(&robot, a, b, &pieces, &RefineOptions::default()).unwrap();
    assert_eq!(none, plain);
    let later = RefineOptions::default().with_deadline(Instant::now() + Duration::from_secs(3600));
    assert_eq!(refine_with(&robot, a, b, &pieces, &later).unwrap(), plain);
    let past = RefineOptions::default().with_deadline(Instant::now());
    match refine_with(&robot, a, b, &pieces, &past) {
        Err(PlannerError::TimeLimit { best_error }) => {
            assert!(best_error.is_finite() && best_error > 0.0, "{best_error}")
        }
        other => panic!("expected the time-limit error, got {other:?}"),
    }
}
