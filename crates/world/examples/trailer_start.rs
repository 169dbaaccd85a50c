//! Plans a trailer scenario, optionally from another start:
//! `cargo run --release -p hitch-world --example trailer_start -- <scenario.toml> [x y θ φ] [runs] [auto|laumond|lattice]`
//! prints the method, cost, cusps, steering calls and the median time.
use hitch_car::Pose;
use hitch_world::Scenario;
use hitch_world::plan::Options;
use hitch_world::trailer::{TrailerMethod, plan_scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let path = a
        .first()
        .ok_or("usage: trailer_start <scenario.toml> [x y θ φ] [runs]")?;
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
        Some(m) => return Err(format!("method {m}: expected auto, laumond or lattice").into()),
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
