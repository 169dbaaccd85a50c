//! The approximation-order test of `docs/math/trailer.md#approximation-order`: apply a dilated Engel control
//! `û(t/ε)`, `t ∈ [0, ε]`, to the trailer from `q₁`, map the end point to
//! Engel coordinates and compare with `δ_ε` of the Engel end point. A
//! nilpotent approximation makes an error `O(ε^{wᵢ+1})`, `w = (1, 1, 2, 3)`.

use hitch_trailer::coords::{Coords, EngelChart, QueryControls, engel_dilation, integrate_engel};
use hitch_trailer::{ControlFn, SimOptions, TrailerPose, TrailerRobot};
use nalgebra::Vector4;

const EPS: [f64; 4] = [0.04, 0.02, 0.01, 0.005];

/// A horizontal Engel control on [0, 1]: `(cos(a+bs), sin(a+bs))` (a C6
/// geodesic) plus an optional non-geodesic wiggle.
fn engel_control(a: f64, b: f64, wiggle: f64) -> impl Fn(f64) -> (f64, f64) + Copy {
    move |s: f64| {
        (
            (a + b * s).cos() + wiggle * s * s,
            (a + b * s).sin() - wiggle * s,
        )
    }
}

/// Errors per coordinate for each ε, and the least-squares slopes.
fn errors(
    robot: &TrailerRobot,
    q1: &TrailerPose,
    coords: Coords,
    u: impl Fn(f64) -> (f64, f64) + Copy,
) -> (Vec<[f64; 4]>, [f64; 4]) {
    let unit = ControlFn::new(0.0, 1.0, u).unwrap();
    let p = integrate_engel(&unit, &Vector4::zeros(), 1e-14).unwrap();
    let chart = EngelChart::new(robot, q1, coords).unwrap();
    let opts = SimOptions::default().with_tolerance(1e-15);
    let mut errs = Vec::new();
    for &eps in &EPS {
        let chart = &chart;
        let ctl = ControlFn::new(0.0, eps, move |t| chart.trailer_controls(u(t / eps))).unwrap();
        let end = robot.simulate_with(*q1, &ctl, &opts).unwrap().end();
        let got = chart.to_engel(&end).unwrap();
        let want = engel_dilation(eps, &p);
        let e = got - want;
        errs.push([e[0].abs(), e[1].abs(), e[2].abs(), e[3].abs()]);
    }
    let mut slopes = [0.0; 4];
    for (i, s) in slopes.iter_mut().enumerate() {
        let xs: Vec<f64> = EPS.iter().map(|e| e.ln()).collect();
        let ys: Vec<f64> = errs.iter().map(|e| e[i].max(1e-300).ln()).collect();
        let n = xs.len() as f64;
        let mx = xs.iter().sum::<f64>() / n;
        let my = ys.iter().sum::<f64>() / n;
        let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
        *s = sxy / sxx;
    }
    (errs, slopes)
}

/// Test geometries: (l_r, l_t, φ₁).
const CASES: [(f64, f64, f64); 4] = [
    (0.0, 2.0, 0.8),
    (1.0, 2.0, 0.0),
    (1.0, 2.0, 0.8),
    (2.0, 3.0, -1.2),
];

/// An error this small is round-off, not a rate.
const ROUND_OFF: f64 = 1e-14;

#[test]
fn privileged_chart_is_a_nilpotent_approximation() {
    for &(lr, lt, phi1) in &CASES {
        let robot = TrailerRobot::new(lr, lt).unwrap();
        let q1 = TrailerPose::new(0.7, -0.3, 0.4, phi1);
        for u in [engel_control(0.3, 2.0, 0.0), engel_control(-1.1, -3.0, 0.7)] {
            let (errs, slopes) = errors(&robot, &q1, Coords::Privileged, u);
            eprintln!(
                "privileged lr={lr} lt={lt} phi1={phi1}: slopes {slopes:.2?} errors at eps=0.005 {:?}",
                errs[3].map(|e| format!("{e:.1e}"))
            );
            for i in 0..4 {
                let w = [1.0, 1.0, 2.0, 3.0][i];
                let tiny = errs.iter().all(|e| e[i] < ROUND_OFF);
                assert!(
                    tiny || slopes[i] >= w + 1.0 - 0.1,
                    "coordinate {i}: slope {} < {}",
                    slopes[i],
                    w + 1.0
                );
            }
        }
    }
}

#[test]
fn second_kind_chart_is_a_nilpotent_approximation() {
    for &(lr, lt, phi1) in &CASES {
        let robot = TrailerRobot::new(lr, lt).unwrap();
        let q1 = TrailerPose::new(0.7, -0.3, 0.4, phi1);
        let (errs, slopes) = errors(
            &robot,
            &q1,
            Coords::SecondKind,
            engel_control(-1.1, -3.0, 0.7),
        );
        eprintln!(
            "second kind lr={lr} lt={lt} phi1={phi1}: slopes {slopes:.2?} errors at eps=0.005 {:?}",
            errs[3].map(|e| format!("{e:.1e}"))
        );
        for i in 0..4 {
            let w = [1.0, 1.0, 2.0, 3.0][i];
            let tiny = errs.iter().all(|e| e[i] < ROUND_OFF);
            assert!(
                tiny || slopes[i] >= w + 1.0 - 0.1,
                "coordinate {i}: slope {} < {}",
                slopes[i],
                w + 1.0
            );
        }
    }
}

#[test]
fn paper_chart_fails_the_order_test() {
    for &(lr, lt, phi1) in &CASES {
        let robot = TrailerRobot::new(lr, lt).unwrap();
        let q1 = TrailerPose::new(0.7, -0.3, 0.4, phi1);
        let (errs, slopes) = errors(&robot, &q1, Coords::Paper, engel_control(0.3, 2.0, 0.0));
        eprintln!(
            "paper lr={lr} lt={lt} phi1={phi1}: slopes {slopes:.2?} errors at eps=0.005 {:?}",
            errs[3].map(|e| format!("{e:.1e}"))
        );
        // x̃, ỹ are fine; z is off at order ε² (slope 2 instead of 3), v at
        // order ε² or ε³ (slope 2, or 3 when φ₁ = 0, instead of 4).
        assert!(slopes[2] < 2.5, "z slope {}", slopes[2]);
        assert!(slopes[3] < 3.5, "v slope {}", slopes[3]);
    }
}

/// The whole query pipeline in miniature: put the start at the chart
/// preimage of `δ_ε(p)`, drive the trailer with the reversed, rotated Engel
/// control that steers `0 → δ_ε(p)`, and measure where it ends in the chart
/// at the goal: `O(ε^{wᵢ+1})` for the privileged chart.
#[test]
fn query_controls_reach_the_goal_to_the_right_order() {
    let robot = TrailerRobot::new(1.0, 2.0).unwrap();
    let q1 = TrailerPose::new(1.0, -2.0, 0.5, 0.8);
    let u = engel_control(-1.1, -3.0, 0.7);
    let p = integrate_engel(
        &ControlFn::new(0.0, 1.0, u).unwrap(),
        &Vector4::zeros(),
        1e-14,
    )
    .unwrap();
    let opts = SimOptions::default().with_tolerance(1e-15);
    for coords in [Coords::Privileged, Coords::Paper] {
        let chart = EngelChart::new(&robot, &q1, coords).unwrap();
        let mut errs = Vec::new();
        for &eps in &EPS {
            let q0 = chart.from_engel(&engel_dilation(eps, &p)).unwrap();
            let w = ControlFn::new(0.0, eps, move |t| u(t / eps)).unwrap();
            let end = robot
                .simulate_with(q0, &QueryControls::new(&chart, w), &opts)
                .unwrap()
                .end();
            let e = chart.to_engel(&end).unwrap();
            errs.push([e[0].abs(), e[1].abs(), e[2].abs(), e[3].abs()]);
        }
        let slope = |i: usize| (errs[0][i] / errs[3][i]).ln() / (EPS[0] / EPS[3]).ln();
        let s = [slope(0), slope(1), slope(2), slope(3)];
        eprintln!(
            "query pipeline {coords:?}: slopes {s:.2?}, chart error at eps=0.005 {:?}",
            errs[3].map(|e| format!("{e:.1e}"))
        );
        if coords == Coords::Privileged {
            for (i, w) in [1.0, 1.0, 2.0, 3.0].iter().enumerate() {
                assert!(
                    errs.iter().all(|e| e[i] < ROUND_OFF) || s[i] >= w + 1.0 - 0.1,
                    "coordinate {i}: slope {}",
                    s[i]
                );
            }
        } else {
            assert!(s[2] < 2.5, "the paper chart should fail in z: {s:?}");
        }
    }
}
