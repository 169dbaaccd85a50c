//! `hitch_motion::truck` on the committed truck family files
//! (`scenarios/families/truck`, or the files given) or on shipped truck
//! scenarios: per problem the outcome, wall and CPU time, cost, cusps and the search's
//! counts (states closed, analytic expansions), then the success rate and
//! the median / p90 / worst time.
//!
//! ```sh
//! cargo run --release -p hitch-motion --example truck_family_files -- [TIME_LIMIT_S] [FILE...]
//! ```
//!
//! The search is the library's, with its count budgets; the time limit is
//! the user's clock only. `TRUCK_GRID=H` sets `Options::grid` (the first
//! level's planar cell, metres); `TRUCK_CAP=N` caps the states each level
//! may close ([`truck::plan_truck_counted`]).

use std::time::Instant;

use hitch_motion::{Options, truck};
use hitch_world::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let limit: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let mut files: Vec<String> = args.collect();
    if files.is_empty() {
        let dir = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/families/truck"
        );
        let mut v: Vec<String> = std::fs::read_dir(dir)?
            .filter_map(|e| e.ok())
            .map(|e| e.path().to_string_lossy().into_owned())
            .filter(|p| p.ends_with(".toml"))
            .collect();
        v.sort();
        files = v;
    }
    let opt = Options {
        time_limit: Some(limit),
        grid: std::env::var("TRUCK_GRID")
            .ok()
            .and_then(|s| s.parse().ok()),
        ..Options::default()
    };
    let mut times = Vec::new();
    let mut ok = 0;
    for f in &files {
        let sc = Scenario::from_file(f)?;
        let t0 = Instant::now();
        let cpu0 = cpu_seconds();
        let cap = std::env::var("TRUCK_CAP").ok().and_then(|s| s.parse().ok());
        let r = match hitch_motion::truck::tractor_of(&sc.vehicle)? {
            Some(v) => {
                let st = |st: &hitch_world::State| {
                    hitch_tractor::State::new(
                        st.pose.x,
                        st.pose.y,
                        st.pose.theta,
                        st.phi.unwrap_or(0.0),
                    )
                };
                truck::plan_truck_counted(&sc.world, &v, st(&sc.start), st(&sc.goal), &opt, cap)
            }
            None => truck::plan_scenario(&sc, &opt),
        };
        let secs = t0.elapsed().as_secs_f64();
        let cpu = cpu_seconds() - cpu0;
        times.push(secs);
        let name = std::path::Path::new(f)
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        match r {
            Ok(p) => {
                ok += 1;
                println!(
                    "{name:36} ok   {secs:7.3} s  cpu {cpu:6.2} s  cost {:8.3}  cusps {:2}  closed {:6}  analytic {:4}  h {:.3}  err {:.1e}",
                    p.cost, p.cusps, p.expansions, p.analytic, p.resolution, p.goal_error
                );
            }
            Err(e) => println!("{name:36} FAIL {secs:7.3} s  cpu {cpu:6.2} s  {e}"),
        }
    }
    times.sort_by(f64::total_cmp);
    let q = |f: f64| times[((times.len() - 1) as f64 * f).round() as usize];
    if !times.is_empty() {
        println!(
            "solved {ok}/{}  median {:.3} s  p90 {:.3} s  worst {:.3} s",
            times.len(),
            q(0.5),
            q(0.9),
            q(1.0)
        );
    }
    Ok(())
}

/// The process's CPU time so far (user + system, all threads), from
/// `/proc/self/stat` at the kernel's 100 Hz tick (0 where there is none):
/// on a loaded machine a better measure of the work than the wall clock.
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let rest = &s[s.rfind(')')? + 2..];
            let f: Vec<&str> = rest.split_whitespace().collect();
            let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
            Some(ticks / 100.0)
        })
        .unwrap_or(0.0)
}
