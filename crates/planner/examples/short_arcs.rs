//! Exact steering of short pieces along steady arcs (the obstacle
//! planner's subdivision queries): both states on an arc of curvature `κ`,
//! heading along the arc, joint angle at its rest value `φ*(κ)`, the piece
//! `s` metres long, forward (goal ahead) or reverse (goal behind), turning
//! left or right. Steered as hitch-world's `quick_steer` does: the nilpotent
//! step in the corrected chart split in 3 pieces, refined by
//! [`hitch_planner::exact::refine`]; prints `ε`, the cost and the time.
//!
//! `cargo run --release -p hitch-planner --example short_arcs [-- all]`
//! (`all`: one line per query; otherwise only the failures and a summary;
//! `-- one L_R L_T KAPPA GEAR S`: one query, with the refined pieces).
//! Environment: `SPLIT=n` splits the nilpotent step in `n` pieces (default
//! 3); `OFFSETS=1e-8,1e-6` also moves the goal's joint angle off the rest
//! angle by these amounts (near-steady queries); `PLAN=1` runs the whole
//! exact steering ([`hitch_planner::plan()`]) instead of one refinement.
//!
//! `|κ| = 0.5` is beyond the steady domain `|κ| < 1/√(l_t² − l_r²)` of
//! three of the four robots (the rest angle is clamped, the states are not
//! steady and the query needs a manoeuvre): those queries are steered but
//! their cost is not close to `s` (cost/s up to ≈ 200 for `s = 0.01`).
use hitch_planner::exact::{Refined, refine};
use hitch_planner::prec::TARGET_ERROR;
use hitch_planner::step::nilpotent_step;
use hitch_planner::{PlanOptions, plan};
use hitch_trailer::coords::Coords;
use hitch_trailer::{TrailerPose, TrailerRobot};
use std::time::Instant;

/// Rest angle of the joint on an arc of curvature `κ` (hitch-world's
/// `guide::steady_phi`, clamped where no rest point exists).
fn steady_phi(robot: &TrailerRobot, kappa: f64) -> f64 {
    let (l_r, l_t) = (robot.l_r(), robot.l_t());
    let s = (kappa * l_t / (1.0 + kappa * kappa * l_r * l_r).sqrt()).clamp(-1.0, 1.0);
    -s.asin() - (kappa * l_r).atan()
}

/// The state `s` metres along the arc of curvature `κ` from `(x₀, y₀, θ₀)`.
fn along(x0: f64, y0: f64, th0: f64, kappa: f64, s: f64, phi: f64) -> TrailerPose {
    let (dx, dy) = if kappa == 0.0 {
        (s, 0.0)
    } else {
        ((kappa * s).sin() / kappa, (1.0 - (kappa * s).cos()) / kappa)
    };
    let (st, ct) = th0.sin_cos();
    TrailerPose::new(
        x0 + ct * dx - st * dy,
        y0 + st * dx + ct * dy,
        th0 + kappa * s,
        phi,
    )
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let all = args.first().map(String::as_str) == Some("all");
    let _ = hitch_engel::solve([0.1, 0.2, 0.3, 0.4]); // build the solver's table
    let num = |i: usize| args.get(i).and_then(|a| a.parse::<f64>().ok());
    // `one L_R L_T KAPPA GEAR S`: a single query.
    let one = match (num(1), num(2), num(3), num(4), num(5)) {
        (Some(a), Some(b), Some(k), Some(g), Some(s)) if args[0] == "one" => Some((a, b, k, g, s)),
        _ => None,
    };
    let robots = match one {
        Some((a, b, ..)) => vec![(a, b)],
        None => vec![(0.6, 2.5), (1.0, 4.0), (0.3, 1.5), (1.2, 3.0)],
    };
    let lengths = match one {
        Some((.., s)) => vec![s],
        None => vec![0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0],
    };
    // Offsets of the goal's joint angle from the rest angle (near-steady
    // queries): `offsets` env var, comma separated; default exact arcs.
    let offsets: Vec<f64> = std::env::var("OFFSETS")
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.parse().ok()).collect())
        .unwrap_or_else(|| vec![0.0]);
    // `PLAN=1`: the whole exact steering (`plan()`) instead of one refine.
    let full = std::env::var_os("PLAN").is_some();
    let mut n = 0;
    let mut bad = 0;
    let mut worst = 0.0f64;
    let mut worst_ratio = 0.0f64;
    let mut times = vec![];
    for (lr, lt) in robots {
        let robot = TrailerRobot::new(lr, lt).expect("valid robot");
        for k0 in [0.0, 0.1, 0.25, 0.5] {
            for turn in [1.0, -1.0] {
                if k0 == 0.0 && turn < 0.0 {
                    continue;
                }
                let kappa = turn * k0;
                if one.is_some_and(|o| o.2 != kappa) {
                    continue;
                }
                let phi = steady_phi(&robot, kappa);
                for gear in [1.0, -1.0] {
                    if one.is_some_and(|o| o.3 != gear) {
                        continue;
                    }
                    for (&s, &dphi) in lengths
                        .iter()
                        .flat_map(|s| offsets.iter().map(move |d| (s, d)))
                    {
                        let a = TrailerPose::new(0.4, -0.3, 0.7, phi);
                        let b = along(a.x, a.y, a.theta, kappa, gear * s, phi + dphi);
                        n += 1;
                        let t = Instant::now();
                        let r = if full {
                            // The whole exact steering (all stages).
                            plan(&robot, &a, &b, &PlanOptions::default()).map(|p| Refined {
                                pieces: p.pieces,
                                reached: b,
                                error: p.error,
                                iterations: 0,
                                via: vec![],
                            })
                        } else {
                            nilpotent_step(&robot, &a, &b, Coords::Privileged, 1.0)
                                .and_then(|st| {
                                    st.piece.split(
                                        std::env::var("SPLIT")
                                            .ok()
                                            .and_then(|v| v.parse().ok())
                                            .unwrap_or(3),
                                    )
                                })
                                .and_then(|ps| refine(&robot, a, b, &ps))
                        };
                        let dt = t.elapsed().as_secs_f64();
                        times.push(dt);
                        if one.is_some()
                            && let Ok(r) = &r
                        {
                            for p in &r.pieces {
                                println!("{p:?}");
                            }
                        }
                        let (err, cost, it) = match &r {
                            Ok(r) => (
                                r.error,
                                r.pieces.iter().map(|p| p.weighted_cost(1.0)).sum::<f64>(),
                                r.iterations,
                            ),
                            Err(_) => (f64::INFINITY, f64::NAN, 0),
                        };
                        let ok = err <= TARGET_ERROR;
                        if !ok {
                            bad += 1;
                        }
                        worst = worst.max(err);
                        worst_ratio = worst_ratio.max(cost / s);
                        if all || !ok {
                            println!(
                                "l_r {lr} l_t {lt} κ {kappa:+.2} {} s {s:<5} Δφ {dphi:e} ε {err:.2e} cost/s {:.4} it {it} {:.2} ms{}",
                                if gear > 0.0 { "fwd" } else { "rev" },
                                cost / s,
                                1e3 * dt,
                                if ok { "" } else { "  FAIL" }
                            );
                        }
                    }
                }
            }
        }
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{} / {n} reached ε ≤ {TARGET_ERROR:e}; worst ε {worst:.2e}; worst cost/s {worst_ratio:.4}; median {:.2} ms, max {:.2} ms",
        n - bad,
        1e3 * times[times.len() / 2],
        1e3 * times[times.len() - 1]
    );
}
