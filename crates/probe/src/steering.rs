//! Probes of the steering methods side by side: hitch's exact
//! sub-Riemannian steering and Laumond's piecewise-constant and sinusoidal
//! steering (`hitch_planner::steer`), on the seed paper's eight examples and
//! on seeded random queries. Run as `cargo run --release -p hitch-probe --
//! steering compare [--limit N] [--seed S]`.

use std::time::Instant;

use hitch_planner::prec::TARGET_ERROR;
use hitch_planner::steer::{SteerMethod, SteerOptions, law_figures, max_abs_phi, steer};
use hitch_planner::{PlanOptions, Query};
use hitch_trailer::TrailerRobot;

use crate::Probe;

// The paper's examples and the seeded query distribution, as the planner
// probes include them.
use crate::planner::{paper_examples, random_queries_data};

pub(crate) fn probes() -> Vec<Probe> {
    vec![Probe {
        area: "steering",
        name: "compare",
        about: "exact SR vs piecewise-constant vs sinusoidal steering: paper examples and seeded random queries [--limit N] [--seed S]",
        run: compare,
    }]
}

/// What one method did on one query.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    ok: bool,
    iterations: usize,
    cost: f64,
    box_time: f64,
    cusps: usize,
    max_phi: f64,
    seconds: f64,
}

const METHODS: [&str; 3] = ["exact SR", "piecewise", "sinusoidal"];

fn run_one(q: &Query, m: usize) -> Outcome {
    let t = Instant::now();
    let fail = |s: f64| Outcome {
        ok: false,
        iterations: 0,
        cost: f64::NAN,
        box_time: f64::NAN,
        cusps: 0,
        max_phi: f64::NAN,
        seconds: s,
    };
    if m == 0 {
        let Ok(p) = q.plan(&PlanOptions::default()) else {
            return fail(t.elapsed().as_secs_f64());
        };
        let seconds = t.elapsed().as_secs_f64();
        let (Ok(law), Ok(traj)) = (p.law(), p.trajectory()) else {
            return fail(seconds);
        };
        let f = law_figures(&law);
        return Outcome {
            ok: p.error <= TARGET_ERROR,
            iterations: p.iterations,
            cost: p.cost,
            box_time: f.box_time,
            cusps: f.cusps,
            max_phi: max_abs_phi(&traj),
            seconds,
        };
    }
    let method = if m == 1 {
        SteerMethod::Piecewise
    } else {
        SteerMethod::Sinusoidal
    };
    let Ok(p) = steer(q, method, &SteerOptions::default()) else {
        return fail(t.elapsed().as_secs_f64());
    };
    let seconds = t.elapsed().as_secs_f64();
    let f = law_figures(&p.law);
    let max_phi = match p.trajectory() {
        Ok(Some(tr)) => max_abs_phi(&tr),
        _ => hitch_trailer::wrap_angle(q.start.phi).abs(),
    };
    Outcome {
        ok: p.error <= TARGET_ERROR,
        iterations: p.iterations,
        cost: f.cost,
        box_time: f.box_time,
        cusps: f.cusps,
        max_phi,
        seconds,
    }
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn summary(name: &str, rows: &[Outcome]) {
    let n = rows.len();
    let ok: Vec<&Outcome> = rows.iter().filter(|o| o.ok).collect();
    let med = |f: &dyn Fn(&Outcome) -> f64| {
        let mut v: Vec<f64> = ok.iter().map(|o| f(o)).collect();
        quantile(&mut v, 0.5)
    };
    let mut t: Vec<f64> = rows.iter().map(|o| o.seconds * 1e3).collect();
    println!(
        "| {name} | {}/{n} ({:.1} %) | {:.0} | {:.3} | {:.3} | {:.0} | {:.3} | {:.2} / {:.2} / {:.1} |",
        ok.len(),
        100.0 * ok.len() as f64 / n.max(1) as f64,
        med(&|o| o.iterations as f64),
        med(&|o| o.cost),
        med(&|o| o.box_time),
        med(&|o| o.cusps as f64),
        med(&|o| o.max_phi),
        quantile(&mut t, 0.5),
        quantile(&mut t, 0.9),
        quantile(&mut t, 1.0),
    );
}

fn compare(args: &[String]) -> anyhow::Result<()> {
    let mut limit = 1000usize;
    let mut to_limit = 50usize;
    let mut seed = 7u64;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--limit" => limit = it.next().and_then(|s| s.parse().ok()).unwrap_or(limit),
            "--seed" => seed = it.next().and_then(|s| s.parse().ok()).unwrap_or(seed),
            "--time-optimal-limit" => {
                to_limit = it.next().and_then(|s| s.parse().ok()).unwrap_or(to_limit)
            }
            other => anyhow::bail!(
                "unknown argument {other} (--limit N, --seed S, --time-optimal-limit M)"
            ),
        }
    }
    hitch_planner::warm_up();
    println!(
        "command: cargo run --release -p hitch-probe -- steering compare --limit {limit} --seed {seed} --time-optimal-limit {to_limit}\n"
    );
    println!(
        "Paper's eight examples (cost ∫√(u₁²+u₂²) with α = 1; ✗ = ε > 1e-9 after iteration):\n"
    );
    println!("| figure | l_r, l_t | exact SR | piecewise | sinusoidal |");
    println!("|---|---|---|---|---|");
    for ex in paper_examples::examples() {
        let robot = TrailerRobot::new(ex.lengths.0, ex.lengths.1)?;
        let q = Query::new(robot, ex.start, ex.goal);
        let cells: Vec<String> = (0..3)
            .map(|m| {
                let o = run_one(&q, m);
                if o.ok {
                    format!("{:.3} ({} it, {} cusps)", o.cost, o.iterations, o.cusps)
                } else {
                    "✗".to_string()
                }
            })
            .collect();
        println!(
            "| {} | {}, {} | {} | {} | {} |",
            ex.figure, ex.lengths.0, ex.lengths.1, cells[0], cells[1], cells[2]
        );
    }
    // The random set as drawn, and the same queries with l_r = 0 (where
    // the chained form applies; a drawn l_r is never exactly 0).
    for zero in [false, true] {
        let mut rows: Vec<Vec<Outcome>> = vec![vec![]; 3];
        for i in 0..limit {
            let (robot, q0, q1) = random_queries_data::random_query(seed, i as u64);
            let robot = if zero {
                TrailerRobot::new(0.0, robot.l_t())?
            } else {
                robot
            };
            let q = Query::new(robot, q0, q1);
            for (m, r) in rows.iter_mut().enumerate() {
                r.push(run_one(&q, m));
            }
        }
        println!(
            "\n{limit} random queries (seed {seed}; {}, l_t ∈ [1, 5], goals as in the planner's random set). Medians over the successes; time per query median / p90 / worst over all:\n",
            if zero {
                "the same with l_r = 0"
            } else {
                "l_r ∈ [0, 3]"
            }
        );
        println!(
            "| method | success | iterations | cost | time at abs(u)∞ ≤ 1 | cusps | max abs φ | ms per query |"
        );
        println!("|---|---|---|---|---|---|---|---|");
        for (m, r) in rows.iter().enumerate() {
            summary(METHODS[m], r);
        }
    }
    time_optimal_table(seed, to_limit)
}

/// The time-optimal solver against the SR plan's time at `|u|∞ = 1` and the
/// lower bound: the paper's `l_r = 0` examples scaled to `l_t = 1`, and the
/// first `m` random queries with `l_r = 0, l_t = 1`.
fn time_optimal_table(seed: u64, m: usize) -> anyhow::Result<()> {
    use hitch_planner::time_optimal::{TimeOptimalOptions, time_optimal};
    use hitch_trailer::TrailerPose;
    let scale = |q: &TrailerPose, l: f64| TrailerPose::new(q.x / l, q.y / l, q.theta, q.phi);
    let mut cases: Vec<(String, TrailerPose, TrailerPose)> = vec![];
    for ex in paper_examples::examples() {
        if ex.lengths.0 == 0.0 {
            let l = ex.lengths.1;
            cases.push((
                format!("{} (scaled by 1/{l})", ex.figure),
                scale(&ex.start, l),
                scale(&ex.goal, l),
            ));
        }
    }
    for i in 0..m {
        let (_, q0, q1) = random_queries_data::random_query(seed, i as u64);
        cases.push((format!("random {i}"), q0, q1));
    }
    println!(
        "\nTime-optimal, l_r = 0, l_t = 1, |u₁|, |u₂| ≤ 1 (direct method, 24 intervals): the paper's l_r = 0 examples scaled to l_t = 1, and {m} random queries (seed {seed}, goals as drawn):\n"
    );
    println!("| case | T | lower bound | SR at abs(u)∞ ≤ 1 | structure | signs | H spread |");
    println!("|---|---|---|---|---|---|---|");
    let (mut ok, mut ratios, mut spreads, mut ms, mut signs) = (0, vec![], vec![], vec![], (0, 0));
    for (k, (name, q0, q1)) in cases.iter().enumerate() {
        let t = Instant::now();
        let r = time_optimal(q0, q1, &TimeOptimalOptions::default());
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        match r {
            Ok(r) if r.error <= TARGET_ERROR => {
                ok += 1;
                ratios.push(r.time / r.sr_time);
                spreads.push(r.pontryagin.hamiltonian_spread);
                signs.0 += r.pontryagin.sign_agreement.0;
                signs.1 += r.pontryagin.sign_agreement.1;
                if k < cases.len() - m || k < cases.len() - m + 5 {
                    println!(
                        "| {name} | {:.4} | {:.4} | {:.4} | {} | {}/{} | {:.2} |",
                        r.time,
                        r.lower_bound,
                        r.sr_time,
                        r.structure_text(),
                        r.pontryagin.sign_agreement.0,
                        r.pontryagin.sign_agreement.1,
                        r.pontryagin.hamiltonian_spread
                    );
                }
            }
            Ok(r) => println!("| {name} | ✗ error {:.1e} | | | | | |", r.error),
            Err(e) => println!("| {name} | ✗ {e} | | | | | |"),
        }
    }
    println!(
        "\n{ok}/{} reached ε ≤ 1e-9; T / SR time: median {:.3}, max {:.3}; switching signs {}/{} agree; H spread median {:.2}; ms per query median / p90 / worst {:.0} / {:.0} / {:.0}",
        cases.len(),
        quantile(&mut ratios.clone(), 0.5),
        quantile(&mut ratios, 1.0),
        signs.0,
        signs.1,
        quantile(&mut spreads, 0.5),
        quantile(&mut ms.clone(), 0.5),
        quantile(&mut ms.clone(), 0.9),
        quantile(&mut ms, 1.0),
    );
    Ok(())
}
