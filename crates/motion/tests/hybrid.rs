//! Hybrid A* ([`hitch_motion::hybrid`]) for both vehicles: its paths on the
//! shipped scenarios and on seeded generated worlds are re-checked by the
//! independent checker of `hitch-testkit` (dense re-sampling against the
//! exact polygon predicate; the trailer's controls re-simulated); a world
//! whose goal is walled off gives `NoPathAtResolution`; `auto` returns
//! byte-identical paths on one and two threads and beside a busy thread.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use hitch_car::Pose;
use hitch_core::Rng;
use hitch_motion::{CarMethod, Error, Options, TrailerMethod, car, trailer};
use hitch_world::{Footprint, Obstacle, Scenario, State, Vehicle, World};

fn load(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn hybrid_car() -> Options {
    Options {
        method: CarMethod::HybridAStar,
        ..Options::default()
    }
}

fn hybrid_trailer() -> Options {
    Options {
        trailer_method: TrailerMethod::HybridAStar,
        ..Options::default()
    }
}

#[test]
fn method_names_round_trip() {
    for &m in CarMethod::ALL {
        assert_eq!(CarMethod::from_name(m.name()), Some(m));
    }
    for &m in TrailerMethod::ALL {
        assert_eq!(TrailerMethod::from_name(m.name()), Some(m));
    }
    assert_eq!(CarMethod::from_name("hybrid"), Some(CarMethod::HybridAStar));
    assert_eq!(
        TrailerMethod::from_name("hybrid"),
        Some(TrailerMethod::HybridAStar)
    );
    assert_eq!(CarMethod::from_name("astar"), None);
}

#[test]
fn car_hybrid_on_the_shipped_scenarios() {
    for name in ["parallel_parking", "cluttered", "warehouse"] {
        let sc = load(name);
        let p = car::plan_scenario(&sc, &hybrid_car()).unwrap_or_else(|e| panic!("{name}: {e}"));
        hitch_testkit::check_car_plan(&sc, &p).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(p.end_pose().distance(sc.goal.pose) < 1e-6, "{name}");
        assert_eq!(p.holonomic_method, "hybrid-a*");
        eprintln!("{name}: hybrid A* {:.3} m, {} cusps", p.length, p.cusps);
    }
}

/// A seeded small world: disks and boxes in the middle of a 24 × 16 m
/// field, a car of drawn size and turning radius, start on the left and
/// goal on the right with drawn headings (both clear of the obstacles).
fn car_world(seed: u64) -> Scenario {
    let mut rng = Rng::stream(0x6879_6272_6964, seed);
    let mut world = World::new([0.0, 0.0, 24.0, 16.0]).unwrap();
    for k in 0..5 {
        let c = [rng.uniform(7.0, 17.0), rng.uniform(1.0, 15.0)];
        let r = rng.uniform(0.6, 1.6);
        world
            .add(
                Obstacle::Disk {
                    center: c,
                    radius: r,
                },
                &format!("disk {k}"),
            )
            .unwrap();
    }
    for k in 0..2 {
        let (x, y) = (rng.uniform(7.0, 16.0), rng.uniform(1.0, 13.0));
        let (w, h) = (rng.uniform(1.0, 3.0), rng.uniform(1.0, 3.0));
        let points = vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]];
        world
            .add(Obstacle::Polygon { points }, &format!("box {k}"))
            .unwrap();
    }
    let footprint = Footprint::Rectangle {
        length: rng.uniform(2.0, 3.0),
        width: rng.uniform(1.0, 1.4),
        rear_overhang: rng.uniform(0.4, 0.7),
    };
    let turning_radius = rng.uniform(1.8, 3.0);
    let mut pose = |x0: f64, x1: f64| {
        for _ in 0..200 {
            let p = Pose::new(
                rng.uniform(x0, x1),
                rng.uniform(2.0, 14.0),
                rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
            );
            if world.clearance(&footprint, p) >= 0.1 {
                return p;
            }
        }
        panic!("seed {seed}: no free pose");
    };
    let (start, goal) = (pose(1.5, 4.5), pose(19.5, 22.5));
    Scenario {
        name: format!("generated car world {seed}"),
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
        explicit_obstacles: 7,
    }
}

/// On 24 generated worlds every answer is a path that passes the
/// independent check or a proof of no path at the resolution; most are
/// paths (the fields are open enough).
#[test]
fn car_hybrid_on_generated_worlds() {
    let mut found = 0;
    for seed in 0..24 {
        let sc = car_world(seed);
        match car::plan_scenario(&sc, &hybrid_car()) {
            Ok(p) => {
                hitch_testkit::check_car_plan(&sc, &p)
                    .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
                found += 1;
            }
            Err(Error::NoPathAtResolution { .. }) => {}
            Err(e) => panic!("seed {seed}: {e}"),
        }
    }
    assert!(found >= 20, "{found} of 24");
}

/// A wall across the field: the search closes what it can reach and says
/// so, for the car and for the trailer.
#[test]
fn a_walled_off_goal_is_no_path_at_resolution() {
    let mut w = World::new([0.0, 0.0, 16.0, 10.0]).unwrap();
    w.add(
        Obstacle::Polygon {
            points: vec![[7.5, 0.0], [8.5, 0.0], [8.5, 10.0], [7.5, 10.0]],
        },
        "wall",
    )
    .unwrap();
    let body = Footprint::Rectangle {
        length: 2.0,
        width: 1.0,
        rear_overhang: 0.5,
    };
    let (a, b) = (Pose::new(3.0, 5.0, 0.0), Pose::new(13.0, 5.0, 0.0));
    match car::plan_car(&w, &body, 2.0, a, b, &hybrid_car()) {
        Err(e @ Error::NoPathAtResolution { resolution, closed }) => {
            assert!(resolution > 0.0 && closed >= 1);
            assert!(e.to_string().contains("no path at resolution"), "{e}");
        }
        other => panic!("expected NoPathAtResolution, got {other:?}"),
    }
    let sc = load("trailer_corridor");
    let rig = trailer::Rig::of(&sc.vehicle).unwrap().unwrap();
    let (s, g) = (
        hitch_trailer::TrailerPose::new(4.0, 5.0, 0.0, 0.0),
        hitch_trailer::TrailerPose::new(14.0, 5.0, 0.0, 0.0),
    );
    let mut w2 = World::new([-4.0, 0.0, 18.0, 10.0]).unwrap();
    for o in w.obstacles() {
        w2.add(o.clone(), "wall").unwrap();
    }
    match trailer::plan_trailer(&w2, &rig, s, g, &hybrid_trailer()) {
        Err(Error::NoPathAtResolution { closed, .. }) => assert!(closed >= 1),
        other => panic!("expected NoPathAtResolution, got {other:?}"),
    }
}

#[test]
fn trailer_hybrid_on_the_corridor() {
    let sc = load("trailer_corridor");
    let p = trailer::plan_scenario(&sc, &hybrid_trailer()).expect("corridor");
    hitch_testkit::check_plan(&sc, &p).unwrap_or_else(|e| panic!("{e}"));
    assert!(p.goal_error <= 1e-7, "{}", p.goal_error);
    assert!(p.method.starts_with("hybrid A*"), "{}", p.method);
}

/// Small generated trailer worlds (a few disks between start and goal):
/// every path passes the independent re-simulation check.
#[test]
fn trailer_hybrid_on_generated_worlds() {
    let base = load("trailer_corridor");
    let mut found = 0;
    for seed in 0..3u64 {
        let mut rng = Rng::stream(0x7472_6169_6c65, seed);
        let mut world = World::new([0.0, 0.0, 30.0, 16.0]).unwrap();
        for k in 0..4 {
            let c = [rng.uniform(11.0, 19.0), rng.uniform(1.0, 15.0)];
            world
                .add(
                    Obstacle::Disk {
                        center: c,
                        radius: rng.uniform(0.5, 1.2),
                    },
                    &format!("disk {k}"),
                )
                .unwrap();
        }
        let sc = Scenario {
            name: format!("generated trailer world {seed}"),
            world,
            start: State {
                pose: Pose::new(6.0, rng.uniform(4.0, 12.0), 0.0),
                phi: Some(0.0),
            },
            goal: State {
                pose: Pose::new(25.0, rng.uniform(4.0, 12.0), rng.uniform(-0.5, 0.5)),
                phi: Some(0.0),
            },
            map: None,
            explicit_obstacles: 4,
            ..base.clone()
        };
        match trailer::plan_scenario(&sc, &hybrid_trailer()) {
            Ok(p) => {
                hitch_testkit::check_plan(&sc, &p).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
                found += 1;
            }
            Err(Error::Collides { .. }) => {}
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

/// The same scenario and seed give the same path (every motion, bit for
/// bit) on a 1-thread and a 2-thread pool and beside a busy thread: the
/// cascade of `auto` switches on counts, not on the clock.
#[test]
fn auto_is_deterministic_under_threads_and_load() {
    let sc = load("trailer_corridor");
    let opt = Options {
        seed: 1,
        ..Options::default()
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let p = pool
            .install(|| trailer::plan_scenario(&sc, &opt))
            .expect("auto");
        (
            format!("{:?}", p.motions),
            p.cost.to_bits(),
            p.method.clone(),
        )
    };
    let one = run(1);
    assert_eq!(run(2), one);
    let busy = Busy::start();
    let loaded = run(2);
    drop(busy);
    assert_eq!(loaded, one);
    // The car's Hybrid A* likewise.
    let sc = load("cluttered");
    let car_run = || {
        let p = car::plan_scenario(&sc, &hybrid_car()).expect("car");
        format!("{:?}", p.pieces)
    };
    let quiet = car_run();
    let busy = Busy::start();
    assert_eq!(car_run(), quiet);
    drop(busy);
}
