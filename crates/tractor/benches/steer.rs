//! Time of one curvature-bounded steering query, per vehicle, over a fixed
//! seeded set of goals (the test's generator):
//! `cargo bench -p hitch-tractor --bench steer`.

// criterion_group! generates an undocumented function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use hitch_core::Rng;
use hitch_tractor::{State, SteerOptions, Tractor, steer};

fn bench(c: &mut Criterion) {
    let vehicles = [
        ("caravan", Tractor::car_with_caravan()),
        ("semi", Tractor::semi_trailer()),
    ];
    let mut g = c.benchmark_group("tractor_steer");
    g.sample_size(10);
    for (name, v) in vehicles {
        let scale = v.min_radius() + v.trailer_length;
        let mut rng = Rng::new(3);
        let queries: Vec<(State, State)> = (0..8)
            .map(|_| {
                let goal = State::new(
                    rng.uniform(-2.0, 2.0) * scale,
                    rng.uniform(-2.0, 2.0) * scale,
                    rng.uniform(-3.1, 3.1),
                    rng.uniform(-0.8, 0.8) * v.phi_max,
                );
                (State::new(0.0, 0.0, 0.0, 0.0), goal)
            })
            .collect();
        g.bench_function(format!("{name}_8_queries"), |b| {
            b.iter(|| {
                queries
                    .iter()
                    .filter(|(a, q)| steer(&v, *a, *q, &SteerOptions::default()).is_ok())
                    .count()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
