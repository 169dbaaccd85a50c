//! The benchmark of families: every method on every problem of the
//! committed set `scenarios/families` (crate `hitch-scenarios`), one
//! problem at a time, and a table per family, vehicle and method.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Result, anyhow, bail};
use hitch_motion::{CarMethod, Options, Plan, TrailerMethod};
use hitch_world::{Scenario, Vehicle};
use serde_json::json;

use crate::Probe;

pub(crate) fn probes() -> Vec<Probe> {
    vec![Probe {
        area: "families",
        name: "report",
        about: "every method on every family problem, per family/vehicle/method: success, times, length or cost vs the best, cusps: [--family F] [--limit N] [--methods a,b] [--json FILE] [--vehicle car|trailer|truck] [--seed S] [--car-limit S] [--trailer-limit S] [--root DIR]",
        run: report,
    }]
}

/// A planning method by its `hitch plan --method` name, with what it is
/// for each vehicle (`None`: not offered for that vehicle). The default
/// method of each vehicle is marked; adding a method is one line.
struct Method {
    name: &'static str,
    car: Option<CarMethod>,
    trailer: Option<TrailerMethod>,
}

/// The methods of the report, in its column order.
const METHODS: &[Method] = &[
    Method {
        name: "laumond",
        car: Some(CarMethod::Laumond),
        trailer: Some(TrailerMethod::Laumond),
    },
    Method {
        name: "rrt-connect",
        car: Some(CarMethod::RrtConnect),
        trailer: Some(TrailerMethod::RrtConnect),
    },
    Method {
        name: "auto",
        car: Some(CarMethod::Auto),
        trailer: Some(TrailerMethod::Auto),
    },
    Method {
        name: "lattice",
        car: None,
        trailer: Some(TrailerMethod::Lattice),
    },
    Method {
        name: "hybrid-a*",
        car: Some(CarMethod::HybridAStar),
        trailer: Some(TrailerMethod::HybridAStar),
    },
];

/// `hitch plan`'s default method per vehicle (marked `*` in the table).
const DEFAULT_CAR: &str = "auto";
const DEFAULT_TRAILER: &str = "auto";
/// The methods offered for a truck (`hitch_motion::truck`), its default first.
const TRUCK_METHODS: &[&str] = &["hybrid-a*"];

/// One run of one method on one problem.
struct Run {
    family: String,
    file: String,
    vehicle: &'static str,
    method: &'static str,
    /// `Some((length or cost, cusps))` when a path was returned.
    path: Option<(f64, usize)>,
    seconds: f64,
    timed_out: bool,
    error: Option<String>,
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

/// Plans one problem with one method under the time limit, timing the call.
fn run_one(
    sc: &Scenario,
    m: &Method,
    seed: u64,
    limit: f64,
) -> Option<(f64, Result<Plan, String>)> {
    let trailer = matches!(sc.vehicle, Vehicle::Trailer { .. });
    if matches!(sc.vehicle, Vehicle::Truck { .. }) && !TRUCK_METHODS.contains(&m.name) {
        return None;
    }
    let mut options = Options {
        seed,
        time_limit: Some(limit),
        ..Options::default()
    };
    if trailer {
        options.trailer_method = m.trailer?;
    } else {
        options.method = m.car?;
    }
    let t0 = Instant::now();
    let r = std::panic::catch_unwind(|| hitch_motion::plan(sc, &options));
    let secs = t0.elapsed().as_secs_f64();
    Some((
        secs,
        match r {
            Ok(Ok(p)) => Ok(p),
            Ok(Err(e)) => Err(e.to_string()),
            Err(_) => Err("panicked".to_string()),
        },
    ))
}

/// `hitch-probe families report`: plans every problem of
/// `scenarios/families` (`--root`) with every method of [`METHODS`]
/// offered for its vehicle (`--methods` to choose), under a time limit per
/// problem (`--car-limit`, default 2 s; `--trailer-limit`, default 5 s,
/// also for trucks, which are offered `hybrid-a*` only; the user's clock),
/// one problem at a time, seed `--seed` (default 0), the first `--limit N`
/// problems of each family (`--family` for one; `--vehicle
/// car|trailer|truck` for the problems of one vehicle).
/// Prints, per family, vehicle and method: problems, success rate,
/// median / p90 / worst wall time (all runs), median and worst length
/// (car) or cost (trailer) relative to the best path any method found on
/// the problem, median cusps and median cusps above the fewest any method
/// needed; then the problems no method solved. `--json FILE` writes every
/// run and the summary.
fn report(args: &[String]) -> Result<()> {
    let mut root = PathBuf::from("scenarios/families");
    let mut only: Option<String> = None;
    let mut limit = usize::MAX;
    let mut methods: Vec<&'static str> = METHODS.iter().map(|m| m.name).collect();
    let mut json_out: Option<PathBuf> = None;
    let mut seed = 0u64;
    let mut car_limit = 2.0f64;
    let mut trailer_limit = 5.0f64;
    let mut vehicle_only: Option<&'static str> = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = || it.next().ok_or_else(|| anyhow!("{a} needs a value"));
        match a.as_str() {
            "--root" => root = PathBuf::from(val()?),
            "--family" => only = Some(val()?.clone()),
            "--limit" => limit = val()?.parse()?,
            "--json" => json_out = Some(PathBuf::from(val()?)),
            "--seed" => seed = val()?.parse()?,
            "--car-limit" => car_limit = val()?.parse()?,
            "--trailer-limit" => trailer_limit = val()?.parse()?,
            "--vehicle" => {
                vehicle_only = Some(match val()?.as_str() {
                    "car" => "car",
                    "trailer" => "trailer",
                    "truck" => "truck",
                    v => bail!("--vehicle {v}: not car, trailer or truck"),
                })
            }
            "--methods" => {
                let v = val()?;
                methods = v
                    .split(',')
                    .map(|n| {
                        METHODS
                            .iter()
                            .find(|m| m.name == n)
                            .map(|m| m.name)
                            .ok_or_else(|| {
                                anyhow!(
                                    "--methods: {n} is not one of {}",
                                    METHODS
                                        .iter()
                                        .map(|m| m.name)
                                        .collect::<Vec<_>>()
                                        .join(", ")
                                )
                            })
                    })
                    .collect::<Result<_>>()?;
            }
            s => bail!("unexpected argument {s}"),
        }
    }
    for (name, v) in [
        ("--car-limit", car_limit),
        ("--trailer-limit", trailer_limit),
    ] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{name} {v} is not a positive number of seconds");
        }
    }
    let families: Vec<&str> = match &only {
        Some(f) => {
            if !hitch_scenarios::FAMILIES.iter().any(|x| x.name == f) {
                bail!("--family {f}: not a family of hitch-scenarios");
            }
            vec![f.as_str()]
        }
        None => hitch_scenarios::FAMILIES.iter().map(|f| f.name).collect(),
    };
    let t_all = Instant::now();
    let mut runs: Vec<Run> = Vec::new();
    for fam in &families {
        let files = hitch_scenarios::files(&root, fam)?;
        for file in files.into_iter().take(limit) {
            let sc = Scenario::from_file(&file)?;
            let trailer = matches!(sc.vehicle, Vehicle::Trailer { .. });
            let truck = matches!(sc.vehicle, Vehicle::Truck { .. });
            let vehicle = match (trailer, truck) {
                (_, true) => "truck",
                (true, _) => "trailer",
                _ => "car",
            };
            if vehicle_only.is_some_and(|v| v != vehicle) {
                continue;
            }
            let tl = if trailer || truck {
                trailer_limit
            } else {
                car_limit
            };
            let name = file
                .file_stem()
                .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
            for m in METHODS.iter().filter(|m| methods.contains(&m.name)) {
                let Some((secs, r)) = run_one(&sc, m, seed, tl) else {
                    continue;
                };
                let stats = match &r {
                    Ok(Plan::Trailer(p)) => format!(
                        " [{}; {} expansions, {} steering calls, {} shortcuts]",
                        p.method, p.expansions, p.steer_calls, p.shortcuts
                    ),
                    _ => String::new(),
                };
                let (path, timed_out, error) = match &r {
                    Ok(Plan::Car(p)) => (Some((p.length, p.cusps)), p.timed_out, None),
                    Ok(Plan::Trailer(p)) => (Some((p.cost, p.cusps)), p.timed_out, None),
                    Ok(Plan::Truck(p)) => (Some((p.cost, p.cusps)), false, None),
                    Err(e) => (None, false, Some(e.clone())),
                };
                eprintln!(
                    "[{:7.1} s] {name} {}: {}",
                    t_all.elapsed().as_secs_f64(),
                    m.name,
                    match (&path, &error) {
                        (Some((v, c)), _) => {
                            format!("{v:.3}, {c} cusps, {:.0} ms{stats}", secs * 1e3)
                        }
                        (None, Some(e)) => format!("failed after {:.0} ms: {e}", secs * 1e3),
                        (None, None) => String::new(),
                    }
                );
                runs.push(Run {
                    family: fam.to_string(),
                    file: name.clone(),
                    vehicle,
                    method: m.name,
                    path,
                    seconds: secs,
                    timed_out,
                    error,
                });
            }
        }
    }
    // The best length or cost and the fewest cusps any method found, per problem.
    let mut best: BTreeMap<&str, (f64, usize)> = BTreeMap::new();
    for r in &runs {
        if let Some((v, c)) = r.path {
            let e = best.entry(&r.file).or_insert((v, c));
            e.0 = e.0.min(v);
            e.1 = e.1.min(c);
        }
    }
    println!(
        "hitch-probe families report: {} runs, {} problems, seed {seed}, time limit {car_limit} s car / {trailer_limit} s trailer, one problem at a time, {:.0} s in all",
        runs.len(),
        runs.iter()
            .map(|r| &r.file)
            .collect::<std::collections::BTreeSet<_>>()
            .len(),
        t_all.elapsed().as_secs_f64()
    );
    println!();
    println!(
        "| family | vehicle | method | problems | success | median ms | p90 ms | worst ms | median rel. | worst rel. | median cusps | median cusps above best |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut summary = Vec::new();
    for fam in &families {
        for vehicle in ["car", "trailer", "truck"] {
            for m in METHODS.iter().filter(|m| methods.contains(&m.name)) {
                let rs: Vec<&Run> = runs
                    .iter()
                    .filter(|r| r.family == *fam && r.vehicle == vehicle && r.method == m.name)
                    .collect();
                if rs.is_empty() {
                    continue;
                }
                let ok: Vec<&&Run> = rs.iter().filter(|r| r.path.is_some()).collect();
                let times = sorted(rs.iter().map(|r| r.seconds * 1e3).collect());
                let rel = sorted(
                    ok.iter()
                        .map(|r| r.path.map_or(f64::NAN, |p| p.0) / best[r.file.as_str()].0)
                        .collect(),
                );
                let cusps = sorted(
                    ok.iter()
                        .map(|r| r.path.map_or(0, |p| p.1) as f64)
                        .collect(),
                );
                let above = sorted(
                    ok.iter()
                        .map(|r| (r.path.map_or(0, |p| p.1) - best[r.file.as_str()].1) as f64)
                        .collect(),
                );
                let default = match vehicle {
                    "car" => DEFAULT_CAR,
                    "truck" => TRUCK_METHODS[0],
                    _ => DEFAULT_TRAILER,
                };
                let label = if m.name == default {
                    format!("{}*", m.name)
                } else {
                    m.name.to_string()
                };
                let f2 = |v: f64| {
                    if v.is_nan() {
                        "–".to_string()
                    } else {
                        format!("{v:.2}")
                    }
                };
                let f0 = |v: f64| {
                    if v.is_nan() {
                        "–".to_string()
                    } else {
                        format!("{v:.0}")
                    }
                };
                println!(
                    "| {fam} | {vehicle} | {label} | {} | {}/{} = {:.0} % | {} | {} | {} | {} | {} | {} | {} |",
                    rs.len(),
                    ok.len(),
                    rs.len(),
                    100.0 * ok.len() as f64 / rs.len() as f64,
                    f0(quantile(&times, 0.5)),
                    f0(quantile(&times, 0.9)),
                    f0(quantile(&times, 1.0)),
                    f2(quantile(&rel, 0.5)),
                    f2(quantile(&rel, 1.0)),
                    f0(quantile(&cusps, 0.5)),
                    f0(quantile(&above, 0.5)),
                );
                let num = |v: f64| if v.is_finite() { json!(v) } else { json!(null) };
                summary.push(json!({
                    "family": fam, "vehicle": vehicle, "method": m.name,
                    "default": m.name == default,
                    "problems": rs.len(), "solved": ok.len(),
                    "median_ms": num(quantile(&times, 0.5)), "p90_ms": num(quantile(&times, 0.9)),
                    "worst_ms": num(quantile(&times, 1.0)),
                    "median_relative": num(quantile(&rel, 0.5)), "worst_relative": num(quantile(&rel, 1.0)),
                    "median_cusps": num(quantile(&cusps, 0.5)),
                    "median_cusps_above_best": num(quantile(&above, 0.5)),
                }));
            }
        }
    }
    let mut unsolved: Vec<&str> = runs
        .iter()
        .map(|r| r.file.as_str())
        .filter(|f| !best.contains_key(f))
        .collect();
    unsolved.dedup();
    println!();
    println!(
        "solved by no method ({}): {}",
        unsolved.len(),
        if unsolved.is_empty() {
            "none".to_string()
        } else {
            unsolved.join(", ")
        }
    );
    if let Some(file) = json_out {
        let runs_json: Vec<_> = runs
            .iter()
            .map(|r| {
                json!({
                    "family": r.family, "problem": r.file, "vehicle": r.vehicle, "method": r.method,
                    "solved": r.path.is_some(),
                    "value": r.path.map(|p| p.0), "cusps": r.path.map(|p| p.1),
                    "seconds": r.seconds, "timed_out": r.timed_out, "error": r.error,
                })
            })
            .collect();
        let doc = json!({
            "seed": seed, "car_limit": car_limit, "trailer_limit": trailer_limit,
            "summary": summary, "unsolved": unsolved, "runs": runs_json,
        });
        std::fs::write(&file, serde_json::to_string_pretty(&doc)? + "\n")
            .map_err(|e| anyhow!("writing {}: {e}", file.display()))?;
    }
    Ok(())
}
