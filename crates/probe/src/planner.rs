//! Probes of `hitch-planner`: the random-query success rate, the short-arc
//! sweep of exact steering, the optimal refinement on the paper's examples
//! and one small query. Run as `cargo run --release -p hitch-probe --
//! planner NAME [ARGS…]`.

use crate::Probe;

// The seeded query distribution and the paper's examples, shared with
// hitch-planner's tests (one source file each).
#[path = "../../../src/cli/paper/paper_examples.rs"]
pub(crate) mod paper_examples;
#[path = "../../planner/tests/common/random_queries.rs"]
pub(crate) mod random_queries_data;

pub(crate) fn probes() -> Vec<Probe> {
    vec![
        Probe {
            area: "planner",
            name: "random-queries",
            about: "exact (or optimal) steering of seeded random queries: success rate, plan times [N SEED exact|optimal]",
            run: random_queries::run,
        },
        Probe {
            area: "planner",
            name: "short-arcs",
            about: "exact steering of short pieces along steady arcs [all | one L_R L_T KAPPA GEAR S]",
            run: short_arcs::run,
        },
        Probe {
            area: "planner",
            name: "optimal-paper",
            about: "optimal refinement on the paper's eight examples: exact, direct method, extremal",
            run: optimal_paper::run,
        },
        Probe {
            area: "planner",
            name: "small-query",
            about: "one small query: Engel target, nilpotent steps, exact plan [X Y THETA PHI [L_R L_T]]",
            run: small_query::run,
        },
        Probe {
            area: "planner",
            name: "second-kind-sweep",
            about: "hitch-trailer's second-kind chart on seeded queries and their plane-moved copies: where it solves one but not the other [N SEED]",
            run: second_kind_sweep::run,
        },
    ]
}

/// Seeded random queries (the benchmark distribution of `random_queries_data`): success rate of exact
/// steering and plan times. `cargo run --release -p hitch-probe --
/// planner random-queries [N] [SEED] [exact|optimal]` (`optimal`: also the mean
/// ratio of the extremal's cost to the exact plan's).
mod random_queries {
    use super::random_queries_data::random_query;
    use hitch_planner::prec::TARGET_ERROR;
    use hitch_planner::{Method, PlanOptions, plan};
    use std::time::Instant;

    /// CPU time of the whole process (all threads) in seconds, from
    /// `/proc/self/task/*/schedstat` (Linux; nanosecond resolution). `None`
    /// elsewhere. Used to report plan times independent of the machine's load.
    fn cpu_seconds() -> Option<f64> {
        let mut ns = 0u64;
        for e in std::fs::read_dir("/proc/self/task").ok()? {
            let p = e.ok()?.path().join("schedstat");
            let s = std::fs::read_to_string(p).ok()?;
            ns += s.split_whitespace().next()?.parse::<u64>().ok()?;
        }
        Some(ns as f64 * 1e-9)
    }

    pub(super) fn run(args: &[String]) -> anyhow::Result<()> {
        let mut args = args.iter().cloned();
        let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(1000);
        let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(7);
        let method = match args.next().as_deref() {
            Some("optimal") => Method::Optimal,
            _ => Method::Exact,
        };
        let opts = PlanOptions {
            method,
            ..PlanOptions::default()
        };
        let mut ratios = vec![];
        let _ = hitch_engel::solve([0.1, 0.2, 0.3, 0.4]); // build the solver's table
        let mut times = vec![];
        let mut cpu = vec![];
        let mut fails = vec![];
        let t_all = Instant::now();
        for i in 0..n {
            let (robot, q0, q1) = random_query(seed, i as u64);
            let c0 = cpu_seconds();
            let t = Instant::now();
            let r = plan(&robot, &q0, &q1, &opts);
            let dt = t.elapsed().as_secs_f64();
            times.push(dt);
            if let (Some(a), Some(b)) = (c0, cpu_seconds()) {
                cpu.push(b - a);
            }
            match r {
                Ok(p) if p.error <= TARGET_ERROR => {
                    if let Some(c) = p.extremal.as_ref().and_then(|e| e.start_cost) {
                        ratios.push(p.cost / c);
                    }
                }
                Ok(p) => fails.push((i, format!("error {:e}", p.error))),
                Err(e) => fails.push((i, e.to_string())),
            }
        }
        let total = t_all.elapsed().as_secs_f64();
        times.sort_by(f64::total_cmp);
        let med = times[times.len() / 2];
        let p90 = times[times.len() * 9 / 10];
        let max = times[times.len() - 1];
        println!(
            "{n} queries (seed {seed}, {}): reached {} ({:.1} %), median {:.2} ms, p90 {:.2} ms, max {:.1} ms, total {total:.1} s",
            method.name(),
            n - fails.len(),
            100.0 * (n - fails.len()) as f64 / n as f64,
            med * 1e3,
            p90 * 1e3,
            max * 1e3
        );
        if cpu.len() == n {
            cpu.sort_by(f64::total_cmp);
            println!(
                "CPU time per query (all threads): median {:.2} ms, p90 {:.2} ms, max {:.1} ms",
                cpu[n / 2] * 1e3,
                cpu[n * 9 / 10] * 1e3,
                cpu[n - 1] * 1e3
            );
        }
        if !ratios.is_empty() {
            ratios.sort_by(f64::total_cmp);
            println!(
                "optimal / exact cost over {} extremals: mean {:.4}, min {:.4}, max {:.4}",
                ratios.len(),
                ratios.iter().sum::<f64>() / ratios.len() as f64,
                ratios[0],
                ratios[ratios.len() - 1]
            );
        }
        for (i, f) in &fails {
            let (robot, q0, q1) = random_query(seed, *i as u64);
            println!(
                "  failure #{i}: l_r = {:.3}, l_t = {:.3}, goal {q1} from {q0}: {f}",
                robot.l_r(),
                robot.l_t()
            );
        }
        Ok(())
    }
}

/// Exact steering of short pieces along steady arcs (the obstacle
/// planner's subdivision queries): both states on an arc of curvature `κ`,
/// heading along the arc, joint angle at its rest value `φ*(κ)`, the piece
/// `s` metres long, forward (goal ahead) or reverse (goal behind), turning
/// left or right. Steered as hitch-world's `quick_steer` does: the nilpotent
/// step in the corrected chart split in 3 pieces, refined by
/// [`hitch_planner::exact::refine`]; prints `ε`, the cost and the time.
///
/// `cargo run --release -p hitch-probe -- planner short-arcs [all]`
/// (`all`: one line per query; otherwise only the failures and a summary;
/// `-- one L_R L_T KAPPA GEAR S`: one query, with the refined pieces).
/// Environment: `SPLIT=n` splits the nilpotent step in `n` pieces (default
/// 3); `OFFSETS=1e-8,1e-6` also moves the goal's joint angle off the rest
/// angle by these amounts (near-steady queries); `PLAN=1` runs the whole
/// exact steering ([`hitch_planner::plan()`]) instead of one refinement.
///
/// `|κ| = 0.5` is beyond the steady domain `|κ| < 1/√(l_t² − l_r²)` of
/// three of the four robots (the rest angle is clamped, the states are not
/// steady and the query needs a manoeuvre): those queries are steered but
/// their cost is not close to `s` (cost/s up to ≈ 200 for `s = 0.01`).
// `one` picks the grid query whose κ and gear equal the given ones exactly.
#[allow(clippy::float_cmp)]
mod short_arcs {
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

    pub(super) fn run(args: &[String]) -> anyhow::Result<()> {
        let args: Vec<String> = args.to_vec();
        let all = args.first().map(String::as_str) == Some("all");
        let _ = hitch_engel::solve([0.1, 0.2, 0.3, 0.4]); // build the solver's table
        let num = |i: usize| args.get(i).and_then(|a| a.parse::<f64>().ok());
        // `one L_R L_T KAPPA GEAR S`: a single query.
        let one = match (num(1), num(2), num(3), num(4), num(5)) {
            (Some(a), Some(b), Some(k), Some(g), Some(s)) if args[0] == "one" => {
                Some((a, b, k, g, s))
            }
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
                                    stop: hitch_core::lm::Stop::Converged,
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
        Ok(())
    }
}

/// Optimal refinement on the paper's eight examples: the exact plan's cost,
/// the direct method's discrete extremal and the shot normal extremal.
/// `cargo run --release -p hitch-probe -- planner optimal-paper`.
mod optimal_paper {
    use super::paper_examples::examples;
    use hitch_planner::optimal::direct_covector;
    use hitch_planner::{Method, PlanOptions, plan, repark_plan};
    use hitch_trailer::TrailerRobot;
    use std::time::Instant;

    pub(super) fn run(_args: &[String]) -> anyhow::Result<()> {
        hitch_planner::warm_up();
        for ex in examples() {
            let Ok(robot) = TrailerRobot::new(ex.lengths.0, ex.lengths.1) else {
                continue;
            };
            let run = |m: Method| {
                let o = PlanOptions {
                    method: m,
                    alpha: ex.alpha,
                    ..PlanOptions::default()
                };
                if ex.reparking {
                    repark_plan(&robot, ex.start.phi, ex.goal.phi, &o)
                } else {
                    plan(&robot, &ex.start, &ex.goal, &o)
                }
            };
            let Ok(exact) = run(Method::Exact) else {
                println!("{}: exact failed", ex.figure);
                continue;
            };
            let t = Instant::now();
            let d = direct_covector(&exact);
            let td = t.elapsed().as_secs_f64();
            if let Ok(d) = &d {
                let ms = hitch_planner::optimal::multiple_shooting(
                    &robot, &ex.start, &ex.goal, &d.nodes,
                );
                println!(
                    "   ms: {:?}",
                    ms.map(|p| hitch_planner::optimal::endpoint(&robot, &ex.start, &p)
                        .difference(&ex.goal)
                        .amax())
                );
            }
            let t = Instant::now();
            let o = run(Method::Optimal);
            let to = t.elapsed().as_secs_f64();
            print!("{:12} exact {:8.4} | direct ", ex.figure, exact.cost);
            match d {
                Ok(d) => print!(
                    "{:8.4} gram {:.1e} stat {:.1e} it {:3} ({:.3} s) shoot r0 {:.1e}",
                    d.cost,
                    d.gram_condition,
                    d.stationarity,
                    d.iterations,
                    td,
                    hitch_planner::optimal::endpoint(&robot, &ex.start, &d.p0)
                        .difference(&ex.goal)
                        .amax()
                ),
                Err(e) => print!("failed: {e}"),
            }
            match o {
                Ok(p) => {
                    let e = p
                        .extremal
                        .as_ref()
                        .map(|e| (e.speed_deviation, e.iterations));
                    println!(
                        " | optimal {:8.4} ε {:.1e} dev {:?} ({:.3} s)",
                        p.cost, p.error, e, to
                    )
                }
                Err(e) => println!(" | optimal failed: {e} ({to:.3} s)"),
            }
        }
        Ok(())
    }
}

/// Diagnose small queries: Engel target, nilpotent step and exact plan.
mod small_query {
    use hitch_planner::step::nilpotent_step;
    use hitch_planner::{PlanOptions, plan};
    use hitch_trailer::coords::Coords;
    use hitch_trailer::{TrailerPose, TrailerRobot};

    pub(super) fn run(args: &[String]) -> anyhow::Result<()> {
        let a: Vec<f64> = args.iter().map(|s| s.parse().unwrap_or(0.0)).collect();
        let q1 = if a.len() >= 4 {
            TrailerPose::new(a[0], a[1], a[2], a[3])
        } else {
            TrailerPose::new(1e-4, 0.0, 0.0, 1e-4)
        };
        let r = if a.len() >= 6 {
            TrailerRobot::new(a[4], a[5])?
        } else {
            TrailerRobot::new(1.0, 4.0)?
        };
        let q0 = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
        hitch_planner::warm_up();
        for c in [Coords::Privileged, Coords::Paper] {
            match nilpotent_step(&r, &q0, &q1, c, 1.0) {
                Ok(s) => println!(
                    "{c:?}: target {:?} cost {} err {:e}",
                    s.engel_target, s.cost, s.error
                ),
                Err(e) => println!("{c:?}: step error {e}"),
            }
        }
        let p = plan(&r, &q0, &q1, &PlanOptions::default())?;
        println!(
            "exact: cost {} err {:e} cand {} attempts {} pieces {} cusps {} s {}",
            p.cost,
            p.error,
            p.candidate,
            p.attempts,
            p.pieces.len(),
            p.cusps()?,
            p.seconds
        );
        Ok(())
    }
}

/// The plane-motion invariance of hitch-trailer's second-kind chart, as a
/// seeded sweep over the ranges of its property test
/// (`symmetry::engel_end_point_is_plane_motion_invariant`): counts the
/// queries where the chart solves the original but not the moved or the
/// reduced query, and the mismatches above `1e-11`.
/// `cargo run --release -p hitch-probe -- planner second-kind-sweep [N] [SEED]`.
mod second_kind_sweep {
    use hitch_core::Rng;
    use hitch_trailer::coords::{Coords, engel_end_point};
    use hitch_trailer::symmetry::{PlaneMotion, reduce_query};
    use hitch_trailer::{TrailerPose, TrailerRobot};

    pub(super) fn run(args: &[String]) -> anyhow::Result<()> {
        let n: usize = args.first().map_or(Ok(1000), |s| s.parse())?;
        let seed: u64 = args.get(1).map_or(Ok(1), |s| s.parse())?;
        let mut rng = Rng(seed);
        let (mut undefined, mut moved, mut reduced, mut mismatch) = (0, 0, 0, 0);
        for i in 0..n {
            let lr = rng.uniform(0.0, 2.0);
            let lt = rng.uniform(0.5, 3.0);
            let (x, y, th) = (
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            );
            let (ph0, ph1) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
            let (psi, dx, dy) = (
                rng.uniform(-3.1, 3.1),
                rng.uniform(-5.0, 5.0),
                rng.uniform(-5.0, 5.0),
            );
            let r = TrailerRobot::new(lr, lt)?;
            let q0 = TrailerPose::new(x, y, th, ph0);
            let q1 = TrailerPose::new(0.2, -0.3, 0.1, ph1);
            let g = PlaneMotion::new(psi, dx, dy)?;
            let Ok(a) = engel_end_point(&r, &q0, &q1, Coords::SecondKind) else {
                undefined += 1;
                continue;
            };
            let (h, q1r) = reduce_query(&q0, &q1);
            for (what, p0, p1) in [
                ("moved", g.apply(&q0), g.apply(&q1)),
                ("reduced", h.apply(&q0), q1r),
            ] {
                match engel_end_point(&r, &p0, &p1, Coords::SecondKind) {
                    Ok(b) if (a - b).amax() < 1e-11 * (1.0 + a.amax()) => {}
                    Ok(b) => {
                        mismatch += 1;
                        println!("query {i}, {what}: {a} vs {b}");
                    }
                    Err(e) => {
                        if what == "moved" {
                            moved += 1;
                        } else {
                            reduced += 1;
                        }
                        println!(
                            "query {i}, {what} fails: l_r = {lr}, l_t = {lt}, q0 = {q0:?}, phi1 = {ph1}, motion ({psi}, {dx}, {dy}): {e}"
                        );
                    }
                }
            }
        }
        println!(
            "{n} queries (seed {seed}): chart undefined at {undefined}; of the others, moved fails {moved}, reduced fails {reduced}, mismatches {mismatch}"
        );
        Ok(())
    }
}
