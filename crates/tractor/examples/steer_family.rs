//! Steer seeded random queries for three vehicles (a car with a caravan, a
//! semi-trailer truck, a tractor with a farm trailer) and print the
//! success rate, goal errors and costs: `cargo run --release -p
//! hitch-tractor --example steer_family -- [N]` (N queries per vehicle,
//! default 20; the README quotes N = 200).

use hitch_core::Rng;
use hitch_tractor::{State, SteerOptions, Tractor, steer};

/// The three vehicles of the family.
fn vehicles() -> Vec<(&'static str, Tractor)> {
    vec![
        ("caravan", Tractor::car_with_caravan()),
        ("semi", Tractor::semi_trailer()),
        ("farm", Tractor::farm_tractor()),
    ]
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    for (name, v) in vehicles() {
        let scale = v.min_radius() + v.trailer_length;
        let mut rng = Rng::new(7);
        let (mut ok, mut errs, mut lens, mut worst) = (0, Vec::new(), Vec::new(), 0.0f64);
        let t0 = std::time::Instant::now();
        for _ in 0..n {
            let goal = State::new(
                rng.uniform(-2.0, 2.0) * scale,
                rng.uniform(-2.0, 2.0) * scale,
                rng.uniform(-3.1, 3.1),
                rng.uniform(-0.8, 0.8) * v.phi_max,
            );
            let start = State::new(0.0, 0.0, 0.0, rng.uniform(-0.5, 0.5) * v.phi_max);
            match steer(&v, start, goal, &SteerOptions::default()) {
                Ok(s) => {
                    ok += 1;
                    errs.push(s.error);
                    lens.push(s.path.length() / (goal.x.hypot(goal.y)).max(1e-9));
                    worst = worst.max(s.error);
                }
                Err(e) => {
                    if std::env::var("VERBOSE").is_ok() {
                        eprintln!("{name} {goal:?} from {:.2}: {e}", start.phi);
                    }
                }
            }
        }
        lens.sort_by(f64::total_cmp);
        let med = lens.get(lens.len() / 2).copied().unwrap_or(f64::NAN);
        println!(
            "{name}: {ok}/{n} reached, worst error {worst:.1e}, median length/distance {med:.2}, {:.1} ms/query",
            t0.elapsed().as_secs_f64() * 1e3 / n as f64
        );
    }
}
