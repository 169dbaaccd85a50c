//! Reliability probe of the trailer planner on random queries (issue 8):
//! `cargo run --release -p hitch-world --example trailer_random -- [N] [--seed S] [--time-limit T] [--random-goals] [--method auto|laumond|rrt-connect|lattice] [--only <scenario>] [-v]`
//!
//! For each shipped trailer scenario's world (`scenarios/trailer_*.toml`),
//! draws `N` (default 50) start states from a SplitMix64 generator seeded
//! by `S` (default 1): `x, y` uniform in the bounds, `θ ∈ [0, 2π)`,
//! `φ ∈ [−φ_max, φ_max]`, redrawn until every clearance (bodies, joint,
//! robot–trailer) is at least twice the planner's margin. Each is planned
//! to the scenario's goal (`--random-goals`: to a goal drawn the same way)
//! with the method (default `auto`) under the time limit (default 5 s), and
//! every returned path is checked independently of the planner's
//! certificate (`tests/trailer_check.rs`: re-simulation, 2 ms samples,
//! exact polygon overlap, bounds, joint limit, ends to 1e-6). Prints per
//! world: successes, failure kinds (no path / time limit / other error /
//! path failing the check), median / p90 / max wall time (all runs, and
//! solved runs), the winning methods, and in the corridor the success
//! rate of the starts facing the goal along it and of the others.

#[path = "../tests/trailer_check.rs"]
mod trailer_check;

use trailer_check::{Rng, draw, faces_the_goal};

use std::collections::BTreeMap;
use std::time::Instant;

use hitch_world::plan::Options;
use hitch_world::trailer::{Rig, TrailerMethod, plan_scenario};
use hitch_world::{Error, Scenario};

fn pct(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut n = 50usize;
    let mut seed = 1u64;
    let mut limit = 5.0f64;
    let mut random_goals = false;
    let mut verbose = false;
    let mut only: Option<String> = None;
    let mut method = TrailerMethod::Auto;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = || it.next().ok_or(format!("{a} needs a value"));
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
                    m => return Err(format!("method {m}").into()),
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
        let rig = Rig::of(&base.vehicle)?.ok_or("a trailer scenario")?;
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
                Ok(p) => match trailer_check::check_plan(&sc, &p) {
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
