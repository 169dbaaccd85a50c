//! Where a trailer plan's time goes, and what the optimization pass gains:
//! for every trailer problem of the given scenario files or directories,
//! the time to the first path, the time of the optimization pass (merge
//! and greedy shortcuts, then the random shortcuts), the cost before and
//! after the pass, and a per-family summary (medians).
//!
//! `cargo run --release -p hitch-motion --example trailer_stages --
//! scenarios/families/dock scenarios/families/yard` (method `auto`, seed
//! 0, time limit 5 s, as `hitch-probe families report`; `--method M` and
//! `--limit S` change them). The phases are read from the planner's own
//! progress reports (`hybrid a*`, `rrt-connect`, …, `optimize`,
//! `shortcuts`).

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use hitch_motion::{Options, Plan, TrailerMethod, plan_with_progress};
use hitch_world::{Scenario, Vehicle};

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The process's CPU time (user + system, all threads) in milliseconds,
/// from `/proc/self/stat` (Linux; NaN elsewhere): on a loaded machine a
/// steadier measure of the work than the wall time.
fn cpu_ms() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // Fields after the command name (which ends with the last ')'):
    // utime and stime are the 12th and 13th, in clock ticks (100 Hz).
    let f: Vec<&str> = s
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok());
    match (tick(11), tick(12)) {
        (Some(u), Some(k)) => (u + k) * 10.0,
        _ => f64::NAN,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut method = TrailerMethod::Auto;
    let mut limit = 5.0;
    let mut files = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--method" => {
                let m = args.next().ok_or("--method needs a value")?;
                method = TrailerMethod::from_name(&m).ok_or("--method: not a trailer method")?;
            }
            "--limit" => limit = args.next().ok_or("--limit needs a value")?.parse()?,
            _ => {
                let p = PathBuf::from(&a);
                if p.is_dir() {
                    let mut v: Vec<PathBuf> = std::fs::read_dir(&p)?
                        .filter_map(|e| e.ok().map(|e| e.path()))
                        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                        .collect();
                    v.sort();
                    files.extend(v);
                } else {
                    files.push(p);
                }
            }
        }
    }
    // The one-off warm-up of the Engel solver's tables, not in any
    // problem's time.
    hitch_planner::warm_up();
    // (first ms, pass ms, total ms, cost / initial cost, CPU ms) per family.
    type Row = (f64, f64, f64, f64, f64);
    let mut fam: BTreeMap<String, Vec<Row>> = BTreeMap::new();
    println!(
        "| problem | first path ms | merge + greedy ms | random ms | total ms | CPU ms | initial cost | cost | ratio | method |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for file in files {
        let sc = Scenario::from_file(&file)?;
        if !matches!(sc.vehicle, Vehicle::Trailer { .. }) {
            continue;
        }
        let name = file
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let options = Options {
            trailer_method: method,
            time_limit: Some(limit),
            ..Options::default()
        };
        let c0 = cpu_ms();
        let t0 = Instant::now();
        let marks: RefCell<Vec<(String, f64)>> = RefCell::new(Vec::new());
        let report = |stage: &str, _: f64| {
            let mut m = marks.borrow_mut();
            if m.last().is_none_or(|l| l.0 != stage) {
                m.push((stage.to_string(), t0.elapsed().as_secs_f64() * 1e3));
            }
        };
        let r = plan_with_progress(&sc, &options, Some(&report));
        let total = t0.elapsed().as_secs_f64() * 1e3;
        let cpu = cpu_ms() - c0;
        let m = marks.borrow();
        let at = |n: &str| m.iter().find(|x| x.0 == n).map(|x| x.1);
        match r {
            Ok(Plan::Trailer(p)) => {
                let first = at("optimize").unwrap_or(total);
                let random = at("shortcuts").unwrap_or(total);
                let ratio = p.cost / p.initial_cost;
                println!(
                    "| {name} | {first:.0} | {:.0} | {:.0} | {total:.0} | {cpu:.0} | {:.3} | {:.3} | {ratio:.3} | {} |",
                    random - first,
                    total - random,
                    p.initial_cost,
                    p.cost,
                    p.method
                );
                let family = name.split('-').next().unwrap_or("").to_string();
                fam.entry(family)
                    .or_default()
                    .push((first, total - first, total, ratio, cpu));
            }
            Ok(_) => {}
            Err(e) => {
                // Where a failure's time went: each stage's start (ms).
                let stages: Vec<String> = m.iter().map(|(s, t)| format!("{s} @{t:.0}")).collect();
                println!(
                    "| {name} | – | – | – | {total:.0} | {cpu:.0} | – | – | – | failed: {e} [{}] |",
                    stages.join(", ")
                )
            }
        }
    }
    println!();
    println!(
        "| family | solved | median first path ms | median pass ms | median total ms | median CPU ms | pass share of the total | median cost / initial | best cost / initial |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (f, v) in &fam {
        let pass: f64 = v.iter().map(|x| x.1).sum();
        let all: f64 = v.iter().map(|x| x.2).sum();
        println!(
            "| {f} | {} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} % | {:.3} | {:.3} |",
            v.len(),
            median(v.iter().map(|x| x.0).collect()),
            median(v.iter().map(|x| x.1).collect()),
            median(v.iter().map(|x| x.2).collect()),
            median(v.iter().map(|x| x.4).collect()),
            100.0 * pass / all.max(1e-9),
            median(v.iter().map(|x| x.3).collect()),
            v.iter().map(|x| x.3).fold(f64::INFINITY, f64::min),
        );
    }
    Ok(())
}
