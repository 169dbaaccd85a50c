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
    vec![
        Probe {
            area: "steering",
            name: "compare",
            about: "exact SR vs piecewise-constant vs sinusoidal steering: paper examples and seeded random queries [--limit N] [--seed S]",
            run: compare,
        },
        Probe {
            area: "steering",
            name: "families",
            about: "the trailer planner among obstacles with each local steering (sr, piecewise, sinusoidal) on the trailer problems of scenarios/families: success, median cost, cost vs SR [--limit N per family] [--method M] [--trailer-limit S] [--family F]",
            run: families,
        },
    ]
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
    let mut to_work = hitch_planner::time_optimal::DEFAULT_WORK;
    let mut seed = 7u64;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--limit" => limit = it.next().and_then(|s| s.parse().ok()).unwrap_or(limit),
            "--seed" => seed = it.next().and_then(|s| s.parse().ok()).unwrap_or(seed),
            "--time-optimal-limit" => {
                to_limit = it.next().and_then(|s| s.parse().ok()).unwrap_or(to_limit)
            }
            "--time-optimal-work" => {
                let v = it.next().map(String::as_str).unwrap_or("");
                to_work = v.parse::<f64>().ok().filter(|w| *w >= 1.0).ok_or_else(|| {
                    anyhow::anyhow!("--time-optimal-work {v}: not a positive count")
                })? as u64;
            }
            other => anyhow::bail!(
                "unknown argument {other} (--limit N, --seed S, --time-optimal-limit M, --time-optimal-work W)"
            ),
        }
    }
    hitch_planner::warm_up();
    println!(
        "command: cargo run --release -p hitch-probe -- steering compare --limit {limit} --seed {seed} --time-optimal-limit {to_limit}{}\n",
        if to_work == hitch_planner::time_optimal::DEFAULT_WORK {
            String::new()
        } else {
            format!(" --time-optimal-work {to_work}")
        }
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
    time_optimal_table(seed, to_limit, to_work)
}

/// The time-optimal solver against the SR plan's time at `|u|∞ = 1` and the
/// lower bound: the paper's `l_r = 0` examples scaled to `l_t = 1`, and the
/// first `m` random queries with `l_r = 0, l_t = 1`.
fn time_optimal_table(seed: u64, m: usize, work: u64) -> anyhow::Result<()> {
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
        "\nTime-optimal, l_r = 0, l_t = 1, |u₁|, |u₂| ≤ 1 (direct method on 24 intervals, then Newton on the bang/singular structure, shooting and structure rounds): the paper's l_r = 0 examples scaled to l_t = 1, and {m} random queries (seed {seed}, goals as drawn):\n"
    );
    println!(
        "| case | T | direct T | bound (elementary) | SR at abs(u)∞ ≤ 1 | structure | H spread | min. gap | signs | Pontryagin | termination | Newton | work (10⁶) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let (mut ok, mut refined, mut ratios, mut gains, mut spreads, mut ms, mut signs, mut its) =
        (0, 0, vec![], vec![], vec![], vec![], (0, 0), vec![]);
    let mut over_bound = vec![];
    let (mut extremal, mut singular, mut singular_extremal) = (0, 0, 0);
    let mut works = vec![];
    let mut ends: std::collections::BTreeMap<&'static str, usize> = Default::default();
    for (k, (name, q0, q1)) in cases.iter().enumerate() {
        let t = Instant::now();
        let r = time_optimal(
            q0,
            q1,
            &TimeOptimalOptions {
                work,
                ..TimeOptimalOptions::default()
            },
        );
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        match r {
            Ok(r) if r.error <= TARGET_ERROR => {
                ok += 1;
                works.push(r.work as f64);
                *ends.entry(r.termination.name()).or_default() += 1;
                ratios.push(r.time / r.sr_time);
                gains.push(r.time / r.direct_time);
                over_bound.push(r.time / r.lower_bound);
                let el = hitch_planner::time_optimal::elementary_lower_bound(q0, q1);
                let (spread, gap, sg) = match &r.check {
                    Some(c) => {
                        refined += 1;
                        let sing = r.phases.iter().any(|p| p.singular);
                        singular += usize::from(sing);
                        if r.extremal {
                            extremal += 1;
                            singular_extremal += usize::from(sing);
                        }
                        spreads.push(c.hamiltonian_spread);
                        its.push(r.newton_iterations as f64);
                        signs.0 += c.sign_agreement.0;
                        signs.1 += c.sign_agreement.1;
                        (
                            format!("{:.1e}", c.hamiltonian_spread),
                            format!("{:.1e}", c.minimum_gap),
                            format!("{}/{}", c.sign_agreement.0, c.sign_agreement.1),
                        )
                    }
                    None => ("not refined".to_string(), String::new(), String::new()),
                };
                if k < cases.len() - m || k < cases.len() - m + 8 {
                    println!(
                        "| {name} | {:.6} | {:.6} | {:.4} ({:.4}) | {:.4} | {} | {spread} | {gap} | {sg} | {} | {} | {} | {:.1} |",
                        r.time,
                        r.direct_time,
                        r.lower_bound,
                        el,
                        r.sr_time,
                        r.word,
                        if r.extremal { "passed" } else { "failed" },
                        r.termination.name(),
                        r.newton_iterations,
                        r.work as f64 * 1e-6
                    );
                }
            }
            Ok(r) => println!("| {name} | ✗ error {:.1e} | | | | | | | | | | | |", r.error),
            Err(e) => println!("| {name} | ✗ {e} | | | | | | | | | | | |"),
        }
    }
    println!(
        "\n{ok}/{} reached ε ≤ 1e-9, {refined} refined, {extremal} of them passed the maximum principle's check (minimum-condition gap, H + 1 and H spread ≤ 1e-6, all switching signs); {singular} refined with a singular arc of u2, {singular_extremal} of them extremals; T / direct T median {:.4} (max {:.4}); T / SR time median {:.3} (max {:.3}); T / bound median {:.3} (min {:.3}); refined H spread median {:.1e}, max {:.1e}; switching signs {}/{} agree; Newton iterations median {:.0}; ms per query median / p90 / worst {:.0} / {:.0} / {:.0}",
        cases.len(),
        quantile(&mut gains.clone(), 0.5),
        quantile(&mut gains, 1.0),
        quantile(&mut ratios.clone(), 0.5),
        quantile(&mut ratios, 1.0),
        quantile(&mut over_bound.clone(), 0.5),
        quantile(&mut over_bound, 0.0),
        quantile(&mut spreads.clone(), 0.5),
        quantile(&mut spreads, 1.0),
        signs.0,
        signs.1,
        quantile(&mut its, 0.5),
        quantile(&mut ms.clone(), 0.5),
        quantile(&mut ms.clone(), 0.9),
        quantile(&mut ms, 1.0),
    );
    println!(
        "termination: {}; work (10⁶ units, budget {:.0}) median / p90 / worst {:.2} / {:.2} / {:.2}",
        ends.iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect::<Vec<_>>()
            .join(", "),
        TimeOptimalOptions::default().work as f64 * 1e-6,
        quantile(&mut works.clone(), 0.5) * 1e-6,
        quantile(&mut works.clone(), 0.9) * 1e-6,
        quantile(&mut works, 1.0) * 1e-6,
    );
    Ok(())
}

/// Per problem: `Some((cost, cusps))` when solved.
type Runs = Vec<Option<(f64, usize)>>;
/// (steering index, runs, ms per run).
type FamilyRuns = (usize, Runs, Vec<f64>);

/// `hitch-probe steering families`: the trailer problems of
/// `scenarios/families` (the first `--limit N` trailer problems of each
/// family, default 6; `--family F` for one), each planned by the trailer
/// planner `--method` (default `laumond`: the paper's scheme, whose step
/// "(b) replace each piece" is the steering) once with every local
/// steering, under the user's time limit `--trailer-limit` (default 5 s),
/// seed 0, one problem at a time. Per family and steering: success, median
/// cost `∫|u|`, median cost relative to SR on the problems both solved,
/// median cusps, median wall time.
fn families(args: &[String]) -> anyhow::Result<()> {
    use hitch_motion::trailer::Steering;
    use hitch_motion::{Options, Plan, TrailerMethod};
    use hitch_world::{Scenario, Vehicle};
    let mut limit = 6usize;
    let mut only: Option<String> = None;
    let mut method = TrailerMethod::Laumond;
    let mut time_limit = 5.0f64;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = || {
            it.next()
                .ok_or_else(|| anyhow::anyhow!("{a} needs a value"))
        };
        match a.as_str() {
            "--limit" => limit = val()?.parse()?,
            "--family" => only = Some(val()?.clone()),
            "--trailer-limit" => time_limit = val()?.parse()?,
            "--method" => {
                let v = val()?;
                method = TrailerMethod::from_name(v)
                    .ok_or_else(|| anyhow::anyhow!("--method {v}: not a trailer method"))?
            }
            other => anyhow::bail!(
                "unknown argument {other} (--limit N, --family F, --method M, --trailer-limit S)"
            ),
        }
    }
    if !(time_limit.is_finite() && time_limit > 0.0) {
        anyhow::bail!("--trailer-limit {time_limit} is not a positive number of seconds");
    }
    let root = std::path::PathBuf::from("scenarios/families");
    let fams: Vec<&str> = hitch_scenarios::FAMILIES
        .iter()
        .map(|f| f.name)
        .filter(|f| only.as_deref().is_none_or(|o| o == *f))
        .collect();
    if fams.is_empty() {
        anyhow::bail!("--family: not a family of hitch-scenarios");
    }
    println!(
        "command: cargo run --release -p hitch-probe -- steering families --limit {limit} --method {} --trailer-limit {time_limit}{}\n",
        method.name(),
        only.as_ref()
            .map_or(String::new(), |f| format!(" --family {f}"))
    );
    println!(
        "| family | steering | problems | success | median cost | median cost / SR (both solved) | median cusps | median ms |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    // (family, steering) → per problem: Some((cost, cusps)) and ms.
    let mut all: Vec<FamilyRuns> = vec![];
    for fam in &fams {
        let files: Vec<_> = hitch_scenarios::files(&root, fam)?
            .into_iter()
            .filter(|f| f.to_string_lossy().contains("trailer"))
            .take(limit)
            .collect();
        let mut per: Vec<(Runs, Vec<f64>)> = vec![(vec![], vec![]); Steering::ALL.len()];
        for file in &files {
            let sc = Scenario::from_file(file)?;
            if !matches!(sc.vehicle, Vehicle::Trailer { .. }) {
                continue;
            }
            for (k, s) in Steering::ALL.iter().enumerate() {
                let o = Options {
                    time_limit: Some(time_limit),
                    trailer_method: method,
                    steering: *s,
                    ..Options::default()
                };
                let t = Instant::now();
                let r = hitch_motion::plan(&sc, &o);
                let ms = t.elapsed().as_secs_f64() * 1e3;
                let (got, why) = match r {
                    Ok(Plan::Trailer(p)) if p.goal_error <= 1e-6 => {
                        (Some((p.cost, p.cusps)), p.method.to_string())
                    }
                    Ok(_) => (None, "no trailer plan within 1e-6".to_string()),
                    Err(e) => (None, e.to_string()),
                };
                eprintln!(
                    "{} {}: {:?} {ms:.0} ms {why}",
                    file.file_stem()
                        .map_or_else(String::new, |x| x.to_string_lossy().into_owned()),
                    s.name(),
                    got
                );
                per[k].0.push(got);
                per[k].1.push(ms);
            }
        }
        for (k, s) in Steering::ALL.iter().enumerate() {
            let n = per[k].0.len();
            let ok: Vec<(f64, usize)> = per[k].0.iter().flatten().copied().collect();
            let mut cost: Vec<f64> = ok.iter().map(|c| c.0).collect();
            let mut cusps: Vec<f64> = ok.iter().map(|c| c.1 as f64).collect();
            let mut rel: Vec<f64> = per[k]
                .0
                .iter()
                .zip(&per[0].0)
                .filter_map(|(a, b)| Some(a.as_ref()?.0 / b.as_ref()?.0))
                .collect();
            let mut ms = per[k].1.clone();
            println!(
                "| {fam} | {} | {n} | {}/{n} | {:.2} | {:.2} | {:.0} | {:.0} |",
                s.name(),
                ok.len(),
                quantile(&mut cost, 0.5),
                quantile(&mut rel, 0.5),
                quantile(&mut cusps, 0.5),
                quantile(&mut ms, 0.5)
            );
            all.push((k, per[k].0.clone(), per[k].1.clone()));
        }
    }
    println!();
    for (k, s) in Steering::ALL.iter().enumerate() {
        let rows: Vec<&FamilyRuns> = all.iter().filter(|r| r.0 == k).collect();
        let sr: Vec<&Option<(f64, usize)>> = all
            .iter()
            .filter(|r| r.0 == 0)
            .flat_map(|r| r.1.iter())
            .collect();
        let mine: Vec<&Option<(f64, usize)>> = rows.iter().flat_map(|r| r.1.iter()).collect();
        let n = mine.len();
        let ok = mine.iter().filter(|c| c.is_some()).count();
        let mut rel: Vec<f64> = mine
            .iter()
            .zip(&sr)
            .filter_map(|(a, b)| Some(a.as_ref()?.0 / b.as_ref()?.0))
            .collect();
        let both = rel.len();
        println!(
            "all families, {}: {ok}/{n} solved; cost / SR median {:.2} (max {:.2}) over the {both} problems both solved",
            s.name(),
            quantile(&mut rel.clone(), 0.5),
            quantile(&mut rel, 1.0)
        );
    }
    Ok(())
}
