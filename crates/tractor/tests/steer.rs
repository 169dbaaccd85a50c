//! The local planner against an independent re-simulation of the true
//! system (hitch-trailer's adaptive Dormand–Prince integrator, not this
//! crate's fixed-step RK4), and its typed errors.

use hitch_core::Rng;
use hitch_tractor::{
    Error, State, SteerOptions, Tractor, TractorPath, refine, steer, steer_accepting,
};
use hitch_trailer::{ControlTable, SimOptions, TrailerPose, TrailerRobot};
use hitch_world::Footprint;
use proptest::prelude::*;

fn rect(length: f64, width: f64, rear_overhang: f64) -> Footprint {
    Footprint::Rectangle {
        length,
        width,
        rear_overhang,
    }
}

/// A car with a caravan on a tow ball, a semi-trailer truck, a farm tractor.
fn vehicles() -> Vec<Tractor> {
    let v = vec![
        Tractor::car_with_caravan(),
        Tractor::semi_trailer(),
        Tractor::farm_tractor(),
    ];
    for t in &v {
        t.validate().expect("a consistent vehicle");
    }
    v
}

/// Re-simulate `path` on the true system; return the end state and whether
/// the joint limit held.
fn resimulate(v: &Tractor, start: State, s: &hitch_tractor::Steered) -> (TrailerPose, bool) {
    let robot = TrailerRobot::new(v.hitch_offset, v.trailer_length).expect("valid lengths");
    let pieces: Vec<_> = s.path.pieces.iter().filter(|p| p.length != 0.0).collect();
    let start = TrailerPose::new(start.x, start.y, start.theta, start.phi);
    if pieces.is_empty() {
        return (start, true);
    }
    let durations: Vec<f64> = pieces.iter().map(|p| p.length.abs()).collect();
    let controls: Vec<(f64, f64)> = pieces
        .iter()
        .map(|p| {
            let u1 = p.length.signum();
            (u1, u1 * p.curvature)
        })
        .collect();
    let table = ControlTable::piecewise_constant(&durations, &controls).expect("a control table");
    let traj = robot
        .simulate_with(
            start,
            &table,
            &SimOptions::default().with_phi_max(v.phi_max),
        )
        .expect("simulation");
    (traj.end(), traj.phi_violation().is_none())
}

#[test]
fn seeded_queries_reach_the_goal_on_the_true_system() {
    let mut reached = 0;
    let mut total = 0;
    for (k, v) in vehicles().iter().enumerate() {
        let scale = v.min_radius() + v.trailer_length;
        let mut rng = Rng::stream(11, k as u64);
        for _ in 0..8 {
            total += 1;
            let goal = State::new(
                rng.uniform(-2.0, 2.0) * scale,
                rng.uniform(-2.0, 2.0) * scale,
                rng.uniform(-3.1, 3.1),
                rng.uniform(-0.8, 0.8) * v.phi_max,
            );
            let start = State::new(0.0, 0.0, 0.0, rng.uniform(-0.5, 0.5) * v.phi_max);
            let Ok(s) = steer(v, start, goal, &SteerOptions::default()) else {
                continue;
            };
            reached += 1;
            assert!(s.error <= 1e-9, "own integrator: {}", s.error);
            assert!(
                s.path.max_curvature() <= v.max_curvature(),
                "curvature bound"
            );
            let (end, within) = resimulate(v, start, &s);
            let g = TrailerPose::new(goal.x, goal.y, goal.theta, goal.phi);
            let err = State::new(end.x, end.y, end.theta, end.phi).error_to(goal);
            assert!(err <= 1e-6, "re-simulated goal error {err:.2e} to {g:?}");
            assert!(within, "the joint limit is broken on the true system");
        }
    }
    eprintln!("reached {reached}/{total}");
    // Deterministic (seeded): 24/24 when this was written; a regression
    // below 5/6 fails.
    assert!(6 * reached >= 5 * total, "reached {reached}/{total}");
}

/// `steer_accepting` returns only a path its predicate accepts: with every
/// path refused it is `NotReached`; with the paths through the upper half
/// plane refused, the path returned stays below it (re-simulated) and
/// differs from `steer`'s when `steer`'s goes above.
#[test]
fn steer_accepting_returns_only_accepted_paths() {
    let v = vehicles()[0];
    let start = State::new(0.0, 0.0, 0.0, 0.0);
    let goal = State::new(-2.0, -9.0, 0.3, 0.1);
    let opts = SteerOptions::default();
    assert!(matches!(
        steer_accepting(&v, start, goal, &opts, |_| false),
        Err(Error::NotReached { .. })
    ));
    let max_y = |p: &hitch_tractor::TractorPath| {
        p.sample(&v, 0.05)
            .iter()
            .map(|s| s.1.y)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let below = |p: &hitch_tractor::TractorPath| max_y(p) <= 0.5;
    let mut offered = 0;
    let s = steer_accepting(&v, start, goal, &opts, |p| {
        offered += 1;
        below(p)
    })
    .expect("a path below y = 0.5");
    assert!(offered >= 1 && below(&s.path) && s.error <= 1e-9);
    let (end, within) = resimulate(&v, start, &s);
    let err = State::new(end.x, end.y, end.theta, end.phi).error_to(goal);
    assert!(err <= 1e-6 && within, "{err:.2e}");
    let free = steer(&v, start, goal, &opts).expect("unconstrained");
    if max_y(&free.path) > 0.5 {
        assert_ne!(free.path, s.path);
    }
}

/// `refine` brings a path whose pieces drifted by 1e-6 m back to the goal
/// within its tolerance (re-simulated on the true system), moving its
/// pieces by about the drift; with no iteration allowed it refuses.
#[test]
fn refine_repairs_a_drifted_path() {
    let v = vehicles()[1];
    let start = State::new(0.0, 0.0, 0.0, 0.1);
    let goal = State::new(-18.0, 6.0, 0.4, -0.2);
    let s = steer(&v, start, goal, &SteerOptions::default()).expect("steered");
    let drifted: Vec<_> = s
        .path
        .pieces
        .iter()
        .enumerate()
        .map(|(i, p)| hitch_tractor::Piece {
            length: p.length + if i % 2 == 0 { 1e-6 } else { -1e-6 },
            curvature: p.curvature,
        })
        .collect();
    let off = TractorPath {
        start,
        pieces: drifted.clone(),
    }
    .end(&v)
    .error_to(goal);
    assert!(off > 1e-8, "the drift moves the end: {off:.2e}");
    assert!(refine(&v, start, &drifted, goal, 1e-10, 0).is_none());
    let r = refine(&v, start, &drifted, goal, 1e-10, 8).expect("refined");
    let path = TractorPath { start, pieces: r };
    assert!(path.end(&v).error_to(goal) <= 1e-10);
    assert!(path.max_curvature() <= v.max_curvature());
    for (a, b) in path.pieces.iter().zip(&s.path.pieces) {
        assert!((a.length - b.length).abs() < 1e-4 && (a.curvature - b.curvature).abs() < 1e-4);
    }
    let steered = hitch_tractor::Steered {
        path: path.clone(),
        ..s.clone()
    };
    let (end, within) = resimulate(&v, start, &steered);
    let err = State::new(end.x, end.y, end.theta, end.phi).error_to(goal);
    assert!(err <= 1e-6 && within, "{err:.2e}");
}

#[test]
fn a_straight_drive_is_the_straight_line() {
    let v = vehicles()[1];
    let goal = State::new(25.0, 0.0, 0.0, 0.0);
    let s = steer(
        &v,
        State::new(0.0, 0.0, 0.0, 0.0),
        goal,
        &SteerOptions::default(),
    )
    .expect("straight");
    assert!(
        (s.path.length() - 25.0).abs() <= 1e-9,
        "{}",
        s.path.length()
    );
    assert_eq!(s.path.cusps(), 0);
}

#[test]
fn the_start_itself_is_reached_without_moving() {
    let v = vehicles()[0];
    let q = State::new(1.0, 2.0, 0.5, 0.2);
    let s = steer(&v, q, q, &SteerOptions::default()).expect("identity");
    assert!(s.path.length() <= 1e-9);
}

#[test]
fn inconsistent_vehicles_name_the_field() {
    let base = vehicles()[0];
    let field = |t: Tractor| match t.validate() {
        Err(Error::Vehicle { field, .. }) => field,
        Err(Error::Body { field, .. }) => field,
        other => panic!("expected a vehicle error, got {other:?}"),
    };
    assert_eq!(
        field(Tractor {
            max_steer: std::f64::consts::FRAC_PI_2,
            ..base
        }),
        "max_steer"
    );
    assert_eq!(
        field(Tractor {
            max_steer: f64::NAN,
            ..base
        }),
        "max_steer"
    );
    assert_eq!(
        field(Tractor {
            wheelbase: -1.0,
            ..base
        }),
        "wheelbase"
    );
    assert_eq!(
        field(Tractor {
            phi_max: 3.2,
            ..base
        }),
        "phi_max"
    );
    assert_eq!(
        field(Tractor {
            trailer_length: 0.0,
            ..base
        }),
        "trailer_length"
    );
    // A caravan whose box would start ahead of the car's rear bumper.
    assert_eq!(
        field(Tractor {
            trailer_body: rect(8.0, 2.2, 1.5),
            ..base
        }),
        "trailer_body"
    );
    assert_eq!(
        field(Tractor {
            tractor_body: rect(1.0, 1.0, 2.0),
            ..base
        }),
        "tractor_body"
    );
    // l_t + l_r cos φ = 0 inside the limit.
    let singular = Tractor {
        hitch_offset: 5.0,
        trailer_length: 1.0,
        phi_max: 2.5,
        trailer_body: rect(0.5, 0.5, 0.25),
        ..base
    };
    assert_eq!(field(singular), "phi_max");
}

#[test]
fn states_out_of_the_domain_are_typed_errors() {
    let v = vehicles()[0];
    let ok = State::new(0.0, 0.0, 0.0, 0.0);
    let o = SteerOptions::default();
    for (bad, name) in [
        (State::new(f64::NAN, 0.0, 0.0, 0.0), "goal.x"),
        (State::new(0.0, f64::INFINITY, 0.0, 0.0), "goal.y"),
        (State::new(0.0, 0.0, 0.0, 1.0), "goal.phi"),
        (State::new(1e9, 0.0, 0.0, 0.0), "goal"),
    ] {
        match steer(&v, ok, bad, &o) {
            Err(Error::State { field, .. }) => assert_eq!(field, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    let bad_opts = SteerOptions {
        tolerance: -1.0,
        ..o
    };
    assert!(matches!(
        steer(&v, ok, ok, &bad_opts),
        Err(Error::Option {
            field: "tolerance",
            ..
        })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 10,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(5),
        ..ProptestConfig::default()
    })]

    /// Any finite query: a verified path or a typed error, never a panic
    /// or a NaN.
    #[test]
    fn any_query_gives_a_checked_path_or_an_error(
        x in -60.0f64..60.0, y in -60.0f64..60.0, th in -10.0f64..10.0,
        phi in -1.5f64..1.5, phi0 in -1.0f64..1.0, k in 0usize..3,
    ) {
        let v = vehicles()[k];
        let start = State::new(0.0, 0.0, 0.0, phi0);
        let goal = State::new(x, y, th, phi);
        let o = SteerOptions { starts: 4, max_iterations: 40, ..SteerOptions::default() };
        if let Ok(s) = steer(&v, start, goal, &o) {
            prop_assert!(s.error <= 1e-9);
            prop_assert!(s.cost.is_finite());
            prop_assert!(s.path.max_curvature() <= v.max_curvature());
            prop_assert!(s.path.max_abs_phi(&v) <= v.phi_max);
        }
    }
}
