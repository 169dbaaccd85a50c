//! Speed of the trailer simulator: one 10-second trajectory at tolerance
//! 1e-12 (Dormand–Prince 5(4) with dense output).
//!
//! Run: `cargo bench --bench trailer -- --warm-up-time 1 --measurement-time 3`
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use hitch_trailer::{ControlFn, ControlTable, SimOptions, TrailerPose, TrailerRobot};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = TrailerRobot::new(1.0, 2.0).expect("valid robot");
    let start = TrailerPose::new(0.0, 0.0, 0.0, 0.3);
    // Seeded inputs: fixed smooth controls (no randomness needed).
    let smooth = ControlFn::new(0.0, 10.0, |t: f64| {
        (1.2 * (0.7 * t).cos(), 0.8 * (1.3 * t).sin() + 0.2)
    })
    .expect("valid law");
    let table = ControlTable::piecewise_constant(
        &[1.0; 10],
        &[
            (1.0, 0.0),
            (1.0, 0.5),
            (-1.0, 0.5),
            (-1.0, -0.8),
            (0.5, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (-1.0, 0.0),
            (1.0, -0.3),
            (0.7, 0.7),
        ],
    )
    .expect("valid table");
    let opts = SimOptions::default().with_tolerance(1e-12);
    let mut g = c.benchmark_group("trailer_simulate_10s_tol1e-12");
    g.bench_function("smooth_closure", |b| {
        b.iter(|| {
            robot
                .simulate_with(black_box(start), &smooth, &opts)
                .map(|t| t.end())
        })
    });
    g.bench_function("piecewise_constant_table_10_pieces", |b| {
        b.iter(|| {
            robot
                .simulate_with(black_box(start), &table, &opts)
                .map(|t| t.end())
        })
    });
    g.bench_function("smooth_with_sensitivity_4_params", |b| {
        b.iter(|| {
            robot.simulate_with_sensitivity(
                black_box(start),
                &smooth,
                4,
                |_, t, d1, d2| {
                    d1.copy_from_slice(&[(0.7 * t).cos(), 0.0, 0.0, 0.0]);
                    d2.copy_from_slice(&[0.0, (1.3 * t).sin(), 1.0, t]);
                },
                &opts,
            )
        })
    });
    g.finish();
    let t = robot
        .simulate_with(start, &smooth, &opts)
        .expect("simulates");
    eprintln!("smooth closure: {:?}", t.stats());
    let t = robot
        .simulate_with(start, &table, &opts)
        .expect("simulates");
    eprintln!("table: {:?}", t.stats());
}

criterion_group!(benches, bench);
criterion_main!(benches);
