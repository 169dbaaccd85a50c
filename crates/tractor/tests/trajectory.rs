//! The steering output (`TractorPath::resample`, `TractorPath::trajectory`)
//! against an independent re-integration: the sampled controls (gear and
//! steering angle δ between consecutive samples) driven through
//! hitch-trailer's adaptive Dormand–Prince integrator at 1e-12 reproduce
//! every sample's tractor pose, trailer angle and trailer axle pose.

use hitch_core::Rng;
use hitch_core::trajectory::Limits;
use hitch_tractor::{Piece, State, Tractor, TractorPath, Trajectory};
use hitch_trailer::{ControlTable, SimOptions, TrailerPose, TrailerRobot};

/// Largest coordinate error of a re-integrated sample (m, rad) allowed by
/// the test: the samples are in closed form (`Piece::state_at`), the
/// reference from an adaptive integrator at 1e-12.
const BOUND: f64 = 1e-7;

fn vehicles() -> Vec<Tractor> {
    vec![
        Tractor::car_with_caravan(),
        Tractor::semi_trailer(),
        Tractor::farm_tractor(),
    ]
}

/// A seeded path of 1–7 pieces: straight or curved up to the curvature
/// bound (some at it), each forward or reverse, 0.2–12 m long (a few tiny
/// pieces below a millimetre too).
fn random_path(rng: &mut Rng, v: &Tractor) -> TractorPath {
    let n = 1 + (rng.uniform(0.0, 7.0) as usize);
    let k = v.max_curvature();
    let pieces = (0..n)
        .map(|_| {
            let r = rng.unit();
            let curvature = if r < 0.25 {
                0.0
            } else if r < 0.5 {
                if rng.unit() < 0.5 { k } else { -k }
            } else {
                rng.uniform(-k, k)
            };
            let len = if rng.unit() < 0.1 {
                rng.uniform(1e-6, 1e-3)
            } else {
                rng.uniform(0.2, 12.0)
            };
            let sign = if rng.unit() < 0.5 { 1.0 } else { -1.0 };
            Piece {
                length: sign * len,
                curvature,
            }
        })
        .collect();
    TractorPath {
        start: State::new(
            rng.uniform(-5.0, 5.0),
            rng.uniform(-5.0, 5.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-0.5, 0.5) * v.phi_max,
        ),
        pieces,
    }
}

/// Drive the sampled controls on the true system: between samples `i` and
/// `i + 1` (`Δs > 0`) the speed is `gear_i`, the curvature `tan δ_i / L`.
/// Returns the largest error of a sample's state and trailer pose.
fn reintegrate(v: &Tractor, tr: &Trajectory) -> f64 {
    let s = tr.samples();
    let robot = TrailerRobot::new(v.hitch_offset, v.trailer_length).expect("valid lengths");
    let mut durations = vec![];
    let mut controls = vec![];
    for w in s.windows(2) {
        let ds = w[1].s - w[0].s;
        if ds > 0.0 {
            // The control is constant between two samples of one piece.
            assert_eq!(w[0].delta, w[1].delta, "δ changes between samples");
            assert_eq!(w[0].gear, w[1].gear, "gear changes between samples");
            let u1 = f64::from(w[0].gear);
            let kappa = w[0].delta.expect("δ").tan() / v.wheelbase;
            durations.push(ds);
            controls.push((u1, u1 * kappa));
        }
    }
    let p0 = s[0];
    let phi0 = p0.trailer.expect("trailer").phi;
    let start = TrailerPose::new(p0.x, p0.y, p0.theta, phi0);
    if durations.is_empty() {
        return 0.0;
    }
    let table = ControlTable::piecewise_constant(&durations, &controls).expect("a control table");
    let sim = robot
        .simulate_with(start, &table, &SimOptions::default())
        .expect("simulation");
    let (_, t1) = sim.span();
    let mut worst: f64 = 0.0;
    for p in s {
        let q = sim.pose_at(p.s.min(t1)).expect("inside the span");
        let t = p.trailer.expect("trailer");
        let st = State::new(q.x, q.y, q.theta, q.phi);
        let tp = st.trailer_pose(v);
        let errs = [
            p.x - q.x,
            p.y - q.y,
            p.theta - q.theta,
            t.phi - q.phi,
            t.x - tp[0],
            t.y - tp[1],
            t.theta - tp[2],
        ];
        worst = errs.iter().fold(worst, |m, e| m.max(e.abs()));
    }
    worst
}

#[test]
fn sampled_controls_reproduce_the_path_on_the_true_system() {
    let mut worst: f64 = 0.0;
    for (j, v) in vehicles().iter().enumerate() {
        let mut rng = Rng::stream(15, j as u64);
        for case in 0..12 {
            let path = random_path(&mut rng, v);
            let ds = rng.uniform(0.05, 0.8);
            let tr = path.resample(v, ds).expect("resample");
            let s = tr.samples();
            // Ends exact, δ within its bound, the grid at k·ds.
            let end = path.end(v);
            let last = s[s.len() - 1];
            assert_eq!(
                (last.x, last.y, last.theta),
                (end.x, end.y, end.theta),
                "{j}/{case}"
            );
            assert_eq!(
                last.trailer.expect("trailer").phi.to_bits(),
                end.phi.to_bits()
            );
            assert!((last.s - path.length()).abs() <= 1e-12 * (1.0 + path.length()));
            for p in s {
                let d = p.delta.expect("every sample carries δ");
                assert!(d.abs() <= v.max_steer + 1e-12, "{j}/{case}: δ = {d}");
                assert_eq!(d.to_bits(), (v.wheelbase * p.kappa).atan().to_bits());
            }
            for w in s.windows(2) {
                let gap = w[1].s - w[0].s;
                assert!((0.0..=ds * (1.0 + 1e-12)).contains(&gap), "{j}/{case}");
            }
            let e = reintegrate(v, &tr);
            assert!(e <= BOUND, "vehicle {j}, case {case}: error {e:.3e}");
            worst = worst.max(e);
        }
    }
    eprintln!("worst re-integration error over 36 paths: {worst:.3e}");
}

#[test]
fn the_steering_rate_limit_stops_and_re_steers_at_rest() {
    let mut rng = Rng::new(16);
    for (j, base) in vehicles().iter().enumerate() {
        for case in 0..10 {
            let mut v = *base;
            let rate = rng.uniform(0.1, 1.0);
            v.max_steer_rate = Some(rate);
            let path = random_path(&mut rng, &v);
            let limits = Limits {
                v_forward: rng.uniform(0.5, 3.0),
                v_reverse: rng.uniform(0.3, 1.5),
                a_max: rng.uniform(0.2, 2.0),
                ..Limits::default()
            };
            let tr = path.trajectory(&v, 0.25, &limits).expect("trajectory");
            assert!(tr.is_timed());
            assert!(tr.limit_violation(&limits) <= 0.0, "{j}/{case}");
            assert!(tr.steer_rate_violation(rate) <= 0.0, "{j}/{case}");
            for w in tr.samples().windows(2) {
                let dd = (w[1].delta.expect("δ") - w[0].delta.expect("δ")).abs();
                assert!(w[1].t >= w[0].t);
                if dd > 0.0 {
                    // A jump of δ at one arc length: at rest, long enough.
                    assert!(w[1].s - w[0].s == 0.0 && w[0].v == 0.0 && w[1].v == 0.0);
                    assert!(w[1].t - w[0].t >= dd / rate * (1.0 - 1e-12));
                }
            }
            // Without a rate limit the profile is the core's plain one.
            v.max_steer_rate = None;
            let free = path.trajectory(&v, 0.25, &limits).expect("trajectory");
            let mut plain = path.resample(&v, 0.25).expect("resample");
            plain.time_parametrize(&limits).expect("timed");
            assert_eq!(free, plain);
            assert!(free.duration() <= tr.duration());
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let v = Tractor::semi_trailer();
    let path = TractorPath {
        start: State::new(0.0, 0.0, 0.0, 0.0),
        pieces: vec![Piece {
            length: 3.0,
            curvature: 0.1,
        }],
    };
    for ds in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(path.resample(&v, ds).is_err(), "ds = {ds}");
    }
    let mut bad = path.clone();
    bad.pieces[0].curvature = f64::NAN;
    let e = bad.resample(&v, 0.1).expect_err("NaN curvature");
    assert!(e.to_string().contains("curvature"), "{e}");
    bad.pieces[0] = Piece {
        length: f64::INFINITY,
        curvature: 0.0,
    };
    let e = bad.resample(&v, 0.1).expect_err("infinite length");
    assert!(e.to_string().contains("length"), "{e}");
    let empty = TractorPath {
        start: path.start,
        pieces: vec![],
    };
    assert!(empty.resample(&v, 0.1).is_err());
    let mut fast = v;
    fast.max_steer_rate = Some(0.5);
    let limits = Limits {
        a_max: -1.0,
        ..Limits::default()
    };
    assert!(path.trajectory(&fast, 0.1, &limits).is_err());
}
