//! Probes of the planners among obstacles (`hitch-motion`) and their
//! worlds (`hitch-world`).

use std::collections::BTreeMap;
use std::time::Instant;

use anyhow::{Result, anyhow, bail};
use hitch_car::Pose;
use hitch_core::Rng;
use hitch_motion::trailer::{Rig, plan_scenario};
use hitch_motion::{Error, Options, TrailerMethod};
use hitch_testkit::{check_plan, draw, faces_the_goal};
use hitch_world::Scenario;

use crate::Probe;

pub(crate) fn probes() -> Vec<Probe> {
    vec![
        Probe {
            area: "motion",
            name: "trailer-random",
            about: "trailer planner on seeded random starts (and goals), every path re-checked: [N] [--seed S] [--time-limit T] [--random-goals] [--method M] [--only SCENARIO] [-v]",
            run: trailer_random,
        },
        Probe {
            area: "motion",
            name: "trailer-start",
            about: "plan a trailer scenario from another start, median time: <scenario.toml> [x y θ φ] [runs] [auto|laumond|lattice]",
            run: trailer_start,
        },
    ]
}

/// Reliability of the trailer planner on random queries: for each shipped
/// trailer scenario's world (`scenarios/trailer_*.toml`), draws `N`
/// (default 50) start states seeded by `S` (default 1; `x, y` uniform in
/// the bounds, `θ ∈ [0, 2π)`, `φ ∈ [−φ_max, φ_max]`, redrawn until every
/// clearance is at least twice the planner's margin), plans each to the
/// scenario's goal (`--random-goals`: to a goal drawn the same way) with
/// the method (default `auto`) under the time limit (default 5 s), and
/// checks every returned path independently ([`hitch_testkit::check`]).
/// Prints per world: successes, failure kinds, median / p90 / max wall
/// time (all runs, and solved runs), the winning methods, and in the
/// corridor the success rate of the starts facing the goal along it.
fn trailer_random(args: &[String]) -> Result<()> {
    let mut n = 50usize;
    let mut seed = 1u64;
    let mut limit = 5.0f64;
    let mut random_goals = false;
    let mut verbose = false;
    let mut only: Option<String> = None;
    let mut method = TrailerMethod::Auto;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = || it.next().ok_or_else(|| anyhow!("{a} needs a value"));
        match a.as_str() {
            "--seed" => seed = val()?.parse()?,
            "--time-limit" => limit = val()?.parse()?,
            "--random-goals" => random_goals = true,
            "-v" => verbose = true,
            "--only" => only = Some(val()?.clone()),
            "--method" => {
                method = match val()?.as_str() {
                    "auto" => TrailerMethod::Auto,
                    "laumond" => TrailerMethod::Laumond,
                    "rrt-connect" => TrailerMethod::RrtConnect,
                    "lattice" => TrailerMethod::Lattice,
                    m => bail!("method {m}"),
                }
            }
            s => n = s.parse()?,
        }
    }
    let opt = Options {
        time_limit: Some(limit),
        trailer_method: method,
        ..Options::default()
    };
    for name in ["trailer_loading_bay", "trailer_corridor"] {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let base = Scenario::from_file(&path)?;
        let rig = Rig::of(&base.vehicle)?.ok_or_else(|| anyhow!("a trailer scenario"))?;
        let mut rng = Rng(seed ^ name.len() as u64);
        let (mut ok, mut no_path, mut time_limit, mut error, mut invalid) = (0, 0, 0, 0, 0);
        let mut times = Vec::new();
        let mut solved_times = Vec::new();
        let mut methods: BTreeMap<String, usize> = BTreeMap::new();
        let mut failures = Vec::new();
        // (starts facing the goal along the corridor, solved among them)
        let (mut facing, mut facing_ok) = (0, 0);
        for i in 0..n {
            let mut sc = base.clone();
            sc.start = draw(&sc, &rig, &mut rng, opt.margin);
            if random_goals {
                sc.goal = draw(&sc, &rig, &mut rng, opt.margin);
            }
            let fwd = name == "trailer_corridor" && faces_the_goal(&sc.start);
            facing += usize::from(fwd);
            let t0 = Instant::now();
            let r = plan_scenario(&sc, &opt);
            let dt = t0.elapsed().as_secs_f64();
            times.push(dt);
            let fmt = |s: &hitch_world::State| {
                format!(
                    "[{:?}, {:?}, {:?}, {:?}]",
                    s.pose.x,
                    s.pose.y,
                    s.pose.theta,
                    s.phi.unwrap_or(0.0)
                )
            };
            let q = if random_goals {
                format!("{} → {}", fmt(&sc.start), fmt(&sc.goal))
            } else {
                fmt(&sc.start)
            };
            let outcome = match r {
                Ok(p) => match check_plan(&sc, &p) {
                    Ok(_) => {
                        ok += 1;
                        facing_ok += usize::from(fwd);
                        solved_times.push(dt);
                        let m = p.method.split(" (").next().unwrap_or("").to_string();
                        *methods.entry(m).or_default() += 1;
                        format!("ok: {} cost {:.2} cusps {}", p.method, p.cost, p.cusps)
                    }
                    Err(e) => {
                        invalid += 1;
                        failures.push(format!("{q} invalid: {e}"));
                        format!("INVALID: {e}")
                    }
                },
                Err(Error::NoPath { reason }) if reason.contains("time limit") => {
                    time_limit += 1;
                    failures.push(format!("{q} time limit: {reason}"));
                    format!("TIME LIMIT: {reason}")
                }
                Err(Error::NoPath { reason }) => {
                    no_path += 1;
                    failures.push(format!("{q} no path: {reason}"));
                    format!("NO PATH: {reason}")
                }
                Err(e) => {
                    error += 1;
                    failures.push(format!("{q} error: {e}"));
                    format!("ERROR: {e}")
                }
            };
            if verbose {
                eprintln!("{name} #{i} {q}: {dt:.3} s {outcome}");
            }
        }
        times.sort_by(f64::total_cmp);
        solved_times.sort_by(f64::total_cmp);
        println!(
            "{name} ({n} random starts{}, seed {seed}, {} limit {limit} s): solved {ok}/{n}; no path {no_path}, time limit {time_limit}, error {error}, failed check {invalid}; time median {:.3} s, p90 {:.3} s, max {:.3} s; methods {:?}",
            if random_goals { " and goals" } else { "" },
            method.name(),
            pct(&times, 0.5),
            pct(&times, 0.9),
            pct(&times, 1.0),
            methods
        );
        println!(
            "  solved runs: time median {:.3} s, p90 {:.3} s, max {:.3} s",
            pct(&solved_times, 0.5),
            pct(&solved_times, 0.9),
            pct(&solved_times, 1.0)
        );
        if name == "trailer_corridor" {
            println!(
                "  facing the goal along the corridor: solved {facing_ok}/{facing}; facing the other way: solved {}/{}",
                ok - facing_ok,
                n - facing
            );
        }
        for f in &failures {
            println!("  {f}");
        }
    }
    Ok(())
}

/// Plans a trailer scenario, optionally from another start, `runs` times:
/// prints the method, cost, cusps, steering calls and the median time.
fn trailer_start(args: &[String]) -> Result<()> {
    let a: Vec<String> = args.to_vec();
    let path = a
        .first()
        .ok_or_else(|| anyhow!("usage: hitch-probe motion trailer-start <scenario.toml> [x y θ φ] [runs] [auto|laumond|lattice]"))?;
    let mut sc = Scenario::from_file(path)?;
    if a.len() >= 5 {
        let v: Vec<f64> = a[1..5]
            .iter()
            .map(|s| s.parse())
            .collect::<Result<_, _>>()?;
        sc.start.pose = Pose::new(v[0], v[1], v[2]);
        sc.start.phi = Some(v[3]);
    }
    let runs: usize = a.get(5).map(|s| s.parse()).transpose()?.unwrap_or(1);
    let trailer_method = match a.get(6).map(String::as_str) {
        None | Some("auto") => TrailerMethod::Auto,
        Some("laumond") => TrailerMethod::Laumond,
        Some("lattice") => TrailerMethod::Lattice,
        Some(m) => bail!("method {m}: expected auto, laumond or lattice"),
    };
    let opt = Options {
        trailer_method,
        ..Options::default()
    };
    let mut times = vec![];
    for _ in 0..runs {
        let p = plan_scenario(&sc, &opt)?;
        println!(
            "{}: cost {:.3} (initial {:.3}), cusps {}, motions {}, steer calls {}, shortcuts {}, {:.3} s",
            p.method,
            p.cost,
            p.initial_cost,
            p.cusps,
            p.motions.len(),
            p.steer_calls,
            p.shortcuts,
            p.seconds
        );
        times.push(p.seconds);
    }
    times.sort_by(f64::total_cmp);
    println!("median {:.3} s over {runs} runs", times[times.len() / 2]);
    Ok(())
}

fn pct(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}
