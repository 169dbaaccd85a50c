//! The default car method against RRT-Connect on the generated families
//! of `tests/optimize_fixtures.rs` (perpendicular stalls between parked
//! cars; L-islands and a U-bay): per family, the median and worst ratio
//! of the default method's length to RRT-Connect's, cusps above the
//! fewer of the two, problems off target (the default path longer than
//! twice RRT-Connect's or more than 2 cusps above the fewer, or not found
//! where RRT-Connect found one), and times.
//!
//! `cargo run --release -p hitch-motion --example optimize_families -- [N]`
//! (`N` problems per family, default 30; `-v` prints every problem).

#[path = "../tests/optimize_fixtures.rs"]
mod fixtures;

use hitch_motion::{CarMethod, CarPlan, Options, car};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let verbose = args.iter().any(|a| a == "-v");
    let n: u64 = args.iter().find_map(|a| a.parse().ok()).unwrap_or(30);
    println!(
        "| family | problems | both solved | median L/L_rrt | worst L/L_rrt | median cusps (default / rrt) | worst cusps − best | off target | median ms (default / rrt) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for family in fixtures::FAMILIES {
        let (mut ratio, mut ca, mut cb, mut ta, mut tb) = (vec![], vec![], vec![], vec![], vec![]);
        let mut worst_cusp = 0i64;
        let mut solved = 0;
        // Default path > 2 × RRT-Connect's length or > 2 cusps above the
        // fewer, or not found where RRT-Connect found one.
        let mut off = 0;
        for seed in 0..n {
            let sc = fixtures::problem(family, seed);
            let run = |method| -> Option<CarPlan> {
                let o = Options {
                    method,
                    ..Options::default()
                };
                car::plan_scenario(&sc, &o).ok()
            };
            let (a, b) = (run(CarMethod::Laumond), run(CarMethod::RrtConnect));
            if verbose {
                let f = |p: &Option<CarPlan>| {
                    p.as_ref().map_or("fail".to_string(), |p| {
                        format!(
                            "{:.2} m {} cusps {:.0} ms",
                            p.length,
                            p.cusps,
                            p.seconds * 1e3
                        )
                    })
                };
                println!("{}: laumond {} | rrt-connect {}", sc.name, f(&a), f(&b));
            }
            let (a, b) = match (a, b) {
                (Some(a), Some(b)) => (a, b),
                (None, Some(_)) => {
                    off += 1;
                    continue;
                }
                _ => continue,
            };
            off += usize::from(a.length > 2.0 * b.length || a.cusps > a.cusps.min(b.cusps) + 2);
            solved += 1;
            ratio.push(a.length / b.length);
            ca.push(a.cusps as f64);
            cb.push(b.cusps as f64);
            ta.push(a.seconds * 1e3);
            tb.push(b.seconds * 1e3);
            worst_cusp = worst_cusp.max(a.cusps as i64 - a.cusps.min(b.cusps) as i64);
        }
        let worst = ratio.iter().copied().fold(f64::NAN, f64::max);
        println!(
            "| {family} | {n} | {solved} | {:.3} | {:.3} | {} / {} | {worst_cusp} | {off} | {:.0} / {:.0} |",
            median(&mut ratio),
            worst,
            median(&mut ca),
            median(&mut cb),
            median(&mut ta),
            median(&mut tb),
        );
    }
}
