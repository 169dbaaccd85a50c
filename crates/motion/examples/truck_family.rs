//! Success rate and planning time of `hitch_motion::truck` on a seeded
//! family of generated truck problems among obstacles
//! (`examples/common/truck_family.rs`):
//!
//! ```sh
//! cargo run --release -p hitch-motion --example truck_family -- [N] [SEED] [TIME_LIMIT_S]
//! ```
//!
//! Prints one line per problem and a table per vehicle: reached, median,
//! p90 and worst time, median cost / straight distance. `TRUCK_GRID=H`
//! sets `Options::grid` (the first level's planar cell, metres);
//! `TRUCK_CAP=N` caps the states each level may close
//! ([`truck::plan_truck_counted`]: success within a count of work, the
//! same on any machine load, for sweeps on a loaded machine).

#[path = "common/truck_family.rs"]
mod family;

use std::time::Instant;

use hitch_motion::{Options, truck};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(30);
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let limit: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let opt = Options {
        time_limit: Some(limit),
        grid: std::env::var("TRUCK_GRID")
            .ok()
            .and_then(|s| s.parse().ok()),
        ..Options::default()
    };
    let mut rows: Vec<(&str, bool, f64, f64)> = Vec::new();
    for i in 0..n {
        let p = family::problem(seed, i);
        let t0 = Instant::now();
        let cap = std::env::var("TRUCK_CAP").ok().and_then(|s| s.parse().ok());
        let r = truck::plan_truck_counted(&p.world, &p.vehicle, p.start, p.goal, &opt, cap);
        let secs = t0.elapsed().as_secs_f64();
        let dist = (p.goal.x - p.start.x).hypot(p.goal.y - p.start.y);
        match &r {
            Ok(plan) => {
                println!(
                    "{i:4} {:8} ok   {secs:7.3} s  cost {:8.2}  ratio {:5.2}  cusps {:2}  expansions {:6}  analytic {:4}  error {:.1e}",
                    p.name,
                    plan.cost,
                    plan.cost / dist,
                    plan.cusps,
                    plan.expansions,
                    plan.analytic,
                    plan.goal_error
                );
                rows.push((p.name, true, secs, plan.cost / dist));
            }
            Err(e) => {
                println!("{i:4} {:8} FAIL {secs:7.3} s  {e}", p.name);
                rows.push((p.name, false, secs, f64::NAN));
            }
        }
    }
    println!("\n| vehicle | reached | median s | p90 s | worst s | median cost / distance |");
    println!("|---|---|---|---|---|---|");
    for name in ["caravan", "semi", "farm", "all"] {
        let sel: Vec<_> = rows
            .iter()
            .filter(|r| name == "all" || r.0 == name)
            .collect();
        if sel.is_empty() {
            continue;
        }
        let mut times: Vec<f64> = sel.iter().map(|r| r.2).collect();
        times.sort_by(f64::total_cmp);
        let mut ratios: Vec<f64> = sel.iter().filter(|r| r.1).map(|r| r.3).collect();
        ratios.sort_by(f64::total_cmp);
        let q = |v: &[f64], f: f64| {
            if v.is_empty() {
                f64::NAN
            } else {
                v[((v.len() - 1) as f64 * f).round() as usize]
            }
        };
        println!(
            "| {name} | {}/{} | {:.3} | {:.3} | {:.3} | {:.2} |",
            sel.iter().filter(|r| r.1).count(),
            sel.len(),
            q(&times, 0.5),
            q(&times, 0.9),
            times.last().copied().unwrap_or(f64::NAN),
            q(&ratios, 0.5)
        );
    }
}
