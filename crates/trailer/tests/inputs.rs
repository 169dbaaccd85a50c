//! Bad input gives typed errors that name the value; nothing panics.

use hitch_trailer::coords::{
    Coords, EngelChart, PrivilegedFrame, engel_end_point, paper_coordinates_inverse,
};
use hitch_trailer::{
    ControlFn, ControlTable, Interpolation, SimOptions, TrailerError, TrailerPose, TrailerRobot,
};
use nalgebra::Vector4;
use proptest::prelude::*;

#[test]
fn errors_name_the_value() {
    let e = TrailerRobot::new(1.0, -2.0).unwrap_err();
    assert_eq!(
        e,
        TrailerError::InvalidLength {
            name: "l_t",
            value: -2.0
        }
    );
    assert!(e.to_string().contains("l_t = -2"));
    let r = TrailerRobot::new(1.0, 2.0).unwrap();
    let u = ControlFn::new(0.0, 1.0, |_| (1.0, 0.0)).unwrap();
    let e = r
        .simulate(TrailerPose::new(0.0, f64::NAN, 0.0, 0.0), &u)
        .unwrap_err();
    assert!(matches!(e, TrailerError::NonFinitePose { name: "y", .. }));
    let bad = ControlFn::new(0.0, 1.0, |t| {
        if t > 0.5 {
            (f64::INFINITY, 0.0)
        } else {
            (1.0, 0.0)
        }
    })
    .unwrap();
    assert!(matches!(
        r.simulate(TrailerPose::new(0.0, 0.0, 0.0, 0.0), &bad),
        Err(TrailerError::NonFiniteControl { .. })
    ));
    let opts = SimOptions {
        rtol: -1.0,
        ..SimOptions::default()
    };
    assert!(matches!(
        r.simulate_with(TrailerPose::new(0.0, 0.0, 0.0, 0.0), &u, &opts),
        Err(TrailerError::InvalidInput { name: "rtol", .. })
    ));
    assert!(matches!(
        ControlTable::new(
            vec![0.0, 1.0, 1.0],
            vec![0.0; 3],
            vec![0.0; 3],
            Interpolation::Linear
        ),
        Err(TrailerError::InvalidControlTable { index: 2, .. })
    ));
    // The singular frame l_t + l_r cos φ = 0 (needs l_r ≥ l_t).
    let s = TrailerRobot::new(2.0, 1.0).unwrap();
    let q1 = TrailerPose::new(0.0, 0.0, 0.0, (-0.5f64).acos());
    for coords in [Coords::Paper, Coords::Privileged, Coords::SecondKind] {
        assert!(matches!(
            EngelChart::new(&s, &q1, coords),
            Err(TrailerError::SingularFrame { .. })
        ));
        assert!(matches!(
            engel_end_point(&s, &q1, &q1, coords),
            Err(TrailerError::SingularFrame { .. })
        ));
    }
    assert!(matches!(
        PrivilegedFrame::new(&s, &q1),
        Err(TrailerError::SingularFrame { .. })
    ));
    assert!(paper_coordinates_inverse(&r, &Vector4::new(0.0, f64::NAN, 0.0, 0.0), &q1).is_err());
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        -10.0..10.0f64,
        any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(crate::fixed(300))]
    /// Any numbers at all: the API returns `Ok` or `Err`, never panics.
    #[test]
    fn never_panics(lr in any_f64(), lt in any_f64(), x in any_f64(), th in any_f64(), ph in any_f64(),
                    u1 in any_f64(), t1 in any_f64()) {
        if let Ok(r) = TrailerRobot::new(lr, lt) {
            let q = TrailerPose::new(x, 0.5, th, ph);
            let q1 = TrailerPose::new(0.0, 0.0, 0.0, ph);
            for coords in [Coords::Paper, Coords::Privileged, Coords::SecondKind] {
                let _ = engel_end_point(&r, &q, &q1, coords);
            }
            let opts = SimOptions { max_steps: 2000, ..SimOptions::default() };
            if let Ok(u) = ControlFn::new(0.0, t1.min(100.0), move |_| (u1, 0.3)) {
                let _ = r.simulate_with(q, &u, &opts).map(|t| t.pose_at(x));
            }
            let _ = r.bracket_c(ph);
        }
    }
}

/// A deadline that has already passed stops a long simulation with the
/// typed time-limit error after at most `DEADLINE_CHECK_STEPS` steps (a
/// count), while a simulation of fewer steps finishes, and the same long
/// simulation without a deadline runs to its end (no timed test: the
/// deadline is in the past, whatever the machine's speed).
#[test]
fn a_passed_deadline_stops_a_long_simulation() {
    use hitch_core::Deadline;
    use hitch_trailer::prec::DEADLINE_CHECK_STEPS;
    let r = TrailerRobot::new(0.6, 2.5).unwrap();
    let q = TrailerPose::new(0.0, 0.0, 0.0, 0.1);
    let wiggle = |t: f64| (1.0, (3.0 * t).sin());
    let gone = SimOptions::default().with_deadline(Deadline::at(std::time::Instant::now()));
    let long = ControlFn::new(0.0, 1e4, wiggle).unwrap();
    match r.simulate_with(q, &long, &gone) {
        Err(TrailerError::TimeLimit { t, steps }) => {
            assert!(steps <= DEADLINE_CHECK_STEPS && t < 1e4, "{t} {steps}")
        }
        other => panic!("expected the time-limit error, got {other:?}"),
    }
    let short = ControlFn::new(0.0, 0.1, wiggle).unwrap();
    let a = r.simulate_with(q, &short, &gone).unwrap();
    let s = a.stats();
    assert!(s.steps + s.rejected < DEADLINE_CHECK_STEPS, "{s:?}");
    let b = r.simulate_with(q, &short, &SimOptions::default()).unwrap();
    assert_eq!(a.end(), b.end());
    let full = r.simulate_with(q, &long, &SimOptions::default()).unwrap();
    assert!(full.stats().steps > DEADLINE_CHECK_STEPS);
}
