//! The car's `auto` (the default method) on seeded worlds of small
//! obstacles: every path passes the independent checker of `hitch-testkit`,
//! is no shorter than the Reeds–Shepp distance (the obstacle-free lower
//! bound) and ends at the goal; the same query gives the same pieces, bit
//! for bit, on one and two threads and beside a busy thread.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use hitch_car::{Pose, reeds_shepp};
use hitch_core::Rng;
use hitch_motion::{CarMethod, Error, Options, car};
use hitch_world::{Footprint, Obstacle, Scenario, State, Vehicle, World};

/// A 20 × 14 m field with 40 small boxes and disks in its middle, a car
/// of drawn size and turning radius, start on the left, goal on the right.
fn scattered(seed: u64) -> Scenario {
    let mut rng = Rng::stream(0x6361_725f_6175, seed);
    let mut world = World::new([0.0, 0.0, 20.0, 14.0]).unwrap();
    for k in 0..40 {
        let c = [rng.uniform(5.0, 15.0), rng.uniform(0.5, 13.5)];
        let s = rng.uniform(0.05, 0.15);
        let o = if k % 2 == 0 {
            Obstacle::Disk {
                center: c,
                radius: s,
            }
        } else {
            Obstacle::Polygon {
                points: vec![
                    [c[0] - s, c[1] - s],
                    [c[0] + s, c[1] - s],
                    [c[0] + s, c[1] + s],
                    [c[0] - s, c[1] + s],
                ],
            }
        };
        world.add(o, &format!("o{k}")).unwrap();
    }
    let footprint = Footprint::Rectangle {
        length: rng.uniform(2.0, 3.2),
        width: rng.uniform(1.0, 1.5),
        rear_overhang: rng.uniform(0.3, 0.7),
    };
    let turning_radius = rng.uniform(2.0, 3.5);
    let mut pose = |x0: f64, x1: f64| loop {
        let p = Pose::new(
            rng.uniform(x0, x1),
            rng.uniform(2.0, 12.0),
            rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
        );
        if world.clearance(&footprint, p) >= 0.1 {
            return p;
        }
    };
    let (start, goal) = (pose(1.5, 4.0), pose(16.0, 18.5));
    Scenario {
        name: format!("scattered {seed}"),
        description: String::new(),
        world,
        vehicle: Vehicle::Car {
            turning_radius,
            footprint,
        },
        start: State {
            pose: start,
            phi: None,
        },
        goal: State {
            pose: goal,
            phi: None,
        },
        map: None,
        explicit_obstacles: 40,
    }
}

#[test]
fn auto_is_the_default_and_its_paths_are_certified() {
    assert_eq!(Options::default().method, CarMethod::Auto);
    assert_eq!(CarMethod::from_name("auto"), Some(CarMethod::Auto));
    let mut found = 0;
    for seed in 0..3 {
        let sc = scattered(seed);
        let Vehicle::Car { turning_radius, .. } = sc.vehicle else {
            unreachable!()
        };
        match car::plan_scenario(&sc, &Options::default()) {
            Ok(p) => {
                hitch_testkit::check_car_plan(&sc, &p)
                    .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
                assert!(p.end_pose().distance(sc.goal.pose) < 1e-6, "seed {seed}");
                let rs =
                    reeds_shepp::distance(sc.start.pose, sc.goal.pose, turning_radius).unwrap();
                assert!(p.length >= rs - 1e-9, "seed {seed}: {} < RS {rs}", p.length);
                assert!(p.clearance.certified >= 0.5 * 0.02 && p.clearance.sampled >= 0.02);
                found += 1;
            }
            Err(Error::NoPathAtResolution { closed, .. }) => assert!(closed > 0),
            Err(Error::NoPath { reason }) if reason.starts_with("no path exists") => {}
            Err(e) => panic!("seed {seed}: {e}"),
        }
    }
    assert!(found >= 2, "{found} of 3");
}

/// A CPU-bound thread spinning until dropped (never timed).
struct Busy(Arc<AtomicBool>, Option<std::thread::JoinHandle<()>>);

impl Busy {
    fn start() -> Busy {
        let stop = Arc::new(AtomicBool::new(false));
        let s = stop.clone();
        let h = std::thread::spawn(move || {
            let mut x = 0u64;
            while !s.load(Ordering::Relaxed) {
                x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
            }
        });
        Busy(stop, Some(h))
    }
}

impl Drop for Busy {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
        if let Some(h) = self.1.take() {
            let _ = h.join();
        }
    }
}

/// A car 6 m long (1 m wide) in an L-shaped corridor 1.8 m wide: its
/// inscribed disk passes the corner, its body does not (a segment of
/// length ℓ turns a right-angled corner of two corridors of width W only
/// if ℓ ≤ 2√2·W = 5.09 m, the ladder problem), so `auto` ends with the
/// omnidirectional proof (that the proof claims nothing where a gap is
/// wide enough is tested with the proof itself, `car/holonomic/omni.rs`).
#[test]
fn auto_proves_a_corner_too_tight_for_the_body() {
    let corridor = |w: f64| {
        let mut world = World::new([0.0, 0.0, 20.0, 20.0]).unwrap();
        // Free: the arm y ∈ [1, 1 + w] for x ≤ 10 + w, and the arm
        // x ∈ [10, 10 + w] for y ≥ 1.
        let rect = |x0: f64, y0: f64, x1: f64, y1: f64| Obstacle::Polygon {
            points: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
        };
        world.add(rect(0.0, 0.0, 20.0, 1.0), "floor").unwrap();
        world.add(rect(0.0, 1.0 + w, 10.0, 20.0), "inner").unwrap();
        world.add(rect(10.0 + w, 1.0, 20.0, 20.0), "outer").unwrap();
        world
    };
    let car = Footprint::Rectangle {
        length: 6.0,
        width: 1.0,
        rear_overhang: 1.0,
    };
    let tight = corridor(1.8);
    let (a, b) = (
        Pose::new(2.0, 1.9, 0.0),
        Pose::new(10.9, 12.0, std::f64::consts::FRAC_PI_2),
    );
    match car::plan_car(&tight, &car, 3.0, a, b, &Options::default()) {
        Err(Error::NoPath { reason }) => {
            assert!(reason.starts_with("no path exists"), "{reason}")
        }
        other => panic!("expected the proof of no path, got {other:?}"),
    }
}

#[test]
fn car_auto_is_deterministic_under_threads_and_load() {
    for seed in [0, 2] {
        let sc = scattered(seed);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| car::plan_scenario(&sc, &Options::default()))
                .map(|p| {
                    (
                        format!("{:?}", p.pieces),
                        p.length.to_bits(),
                        p.holonomic_method,
                    )
                })
                .map_err(|e| e.to_string())
        };
        let one = run(1);
        assert_eq!(run(2), one, "seed {seed}");
        let busy = Busy::start();
        let loaded = run(2);
        drop(busy);
        assert_eq!(loaded, one, "seed {seed}");
    }
}
