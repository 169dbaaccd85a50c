//! The simulator against closed forms, an independent RK4, reversibility,
//! finite differences (sensitivities) and the joint limit.

use hitch_trailer::control::Reversed;
/// Forward-then-backward simulation must return within this distance.
const REVERSIBILITY_TOL: f64 = 1e-10;
use hitch_trailer::{
    ControlFn, ControlTable, Interpolation, SimOptions, TrailerPose, TrailerRobot,
};

/// Fixed-step classical RK4 of the true system (independent of the crate's
/// integrator).
fn rk4(
    r: &TrailerRobot,
    q0: TrailerPose,
    u: impl Fn(f64) -> (f64, f64),
    t1: f64,
    n: usize,
) -> TrailerPose {
    let h = t1 / n as f64;
    let f = |t: f64, q: &TrailerPose| {
        let (u1, u2) = u(t);
        r.velocity(q, u1, u2)
    };
    let mut q = q0.to_vector();
    for k in 0..n {
        let t = k as f64 * h;
        let p = |v: nalgebra::Vector4<f64>| TrailerPose::from_vector(&v);
        let k1 = f(t, &p(q));
        let k2 = f(t + h / 2.0, &p(q + h / 2.0 * k1));
        let k3 = f(t + h / 2.0, &p(q + h / 2.0 * k2));
        let k4 = f(t + h, &p(q + h * k3));
        q += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    TrailerPose::from_vector(&q)
}

#[test]
fn straight_motion_matches_the_closed_form() {
    // u2 = 0: tan(φ/2) = tan(φ0/2) e^{−u1 t / l_t}.
    let mut worst: f64 = 0.0;
    for &(lr, lt, u1, phi0) in &[
        (1.0, 2.0, 1.0, 2.5),
        (0.0, 0.7, -1.0, 0.3),
        (2.0, 1.0, 0.5, -1.0),
    ] {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q0 = TrailerPose::new(0.3, -0.2, 0.7, phi0);
        let traj = r
            .simulate(q0, &ControlFn::new(0.0, 10.0, move |_| (u1, 0.0)).unwrap())
            .unwrap();
        for i in 0..=200 {
            let t = 0.05 * i as f64;
            let q = traj.pose_at(t).unwrap();
            let phi = 2.0 * ((phi0 / 2.0).tan() * (-u1 * t / lt).exp()).atan();
            let e = [
                q.x - (0.3 + u1 * t * 0.7f64.cos()),
                q.y - (-0.2 + u1 * t * 0.7f64.sin()),
                q.theta - 0.7,
                q.phi - phi,
            ];
            worst = worst.max(e.iter().fold(0.0f64, |m, x| m.max(x.abs())));
        }
    }
    eprintln!("straight motion: worst error {worst:.1e} (dense output included)");
    assert!(worst < 1e-10);
}

#[test]
fn arcs_match_closed_form_and_rk4() {
    let mut worst_xyt: f64 = 0.0;
    let mut worst_phi: f64 = 0.0;
    for &(lr, lt, u1, u2) in &[
        (1.0, 2.0, 1.0, 0.4),
        (0.0, 1.0, -0.7, 1.3),
        (2.5, 2.0, 1.2, -0.9),
    ] {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q0 = TrailerPose::new(1.0, 2.0, -0.4, 0.6);
        let end = r
            .simulate(q0, &ControlFn::new(0.0, 10.0, move |_| (u1, u2)).unwrap())
            .unwrap()
            .end();
        let th = q0.theta + u2 * 10.0;
        let x = q0.x + u1 / u2 * (th.sin() - q0.theta.sin());
        let y = q0.y - u1 / u2 * (th.cos() - q0.theta.cos());
        worst_xyt = worst_xyt
            .max((end.x - x).abs())
            .max((end.y - y).abs())
            .max((end.theta - th).abs());
        // Independent RK4 with 2e5 and 4e5 steps: their difference bounds RK4's own error.
        let a = rk4(&r, q0, move |_| (u1, u2), 10.0, 200_000);
        let b = rk4(&r, q0, move |_| (u1, u2), 10.0, 400_000);
        assert!((a.phi - b.phi).abs() < 1e-12);
        worst_phi = worst_phi.max((end.phi - b.phi).abs());
    }
    eprintln!(
        "arcs: worst (x, y, θ) error vs closed form {worst_xyt:.1e}, φ vs RK4 {worst_phi:.1e}"
    );
    assert!(worst_xyt < 1e-10);
    assert!(worst_phi < 1e-10);
}

#[test]
fn piecewise_constant_switches_are_exact() {
    // Straight, left arc, reverse right arc: (x, y, θ) are exact circles.
    let r = TrailerRobot::new(1.0, 2.0).unwrap();
    let table = ControlTable::piecewise_constant(
        &[1.3, 2.1, 0.77],
        &[(1.0, 0.0), (1.0, 0.8), (-0.6, -1.1)],
    )
    .unwrap();
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, 0.2);
    let end = r.simulate(q0, &table).unwrap().end();
    let (mut x, mut y, mut th) = (0.0f64, 0.0f64, 0.0f64);
    for (d, (u1, u2)) in [(1.3, (1.0, 0.0)), (2.1, (1.0, 0.8)), (0.77, (-0.6, -1.1))] {
        if u2 == 0.0 {
            x += u1 * d * th.cos();
            y += u1 * d * th.sin();
        } else {
            let t2 = th + u2 * d;
            x += u1 / u2 * (t2.sin() - th.sin());
            y -= u1 / u2 * (t2.cos() - th.cos());
            th = t2;
        }
    }
    let e = (end.x - x)
        .abs()
        .max((end.y - y).abs())
        .max((end.theta - th).abs());
    eprintln!("piecewise constant: error {e:.1e}");
    assert!(e < 1e-11);
    // The same table through a closure without break points is much worse:
    // the integrator must step over the jumps.
    let f = ControlFn::new(0.0, 4.17, |t| {
        if t < 1.3 {
            (1.0, 0.0)
        } else if t < 3.4 {
            (1.0, 0.8)
        } else {
            (-0.6, -1.1)
        }
    })
    .unwrap();
    let g = ControlFn::with_breakpoints(0.0, 4.17, &[1.3, 3.4], |t| {
        if t < 1.3 {
            (1.0, 0.0)
        } else if t < 3.4 {
            (1.0, 0.8)
        } else {
            (-0.6, -1.1)
        }
    })
    .unwrap();
    let eg = r.simulate(q0, &g).unwrap().end();
    assert!((eg.x - x).abs() < 1e-11);
    let ef = r.simulate(q0, &f).unwrap();
    assert!(ef.stats().rejected > r.simulate(q0, &g).unwrap().stats().rejected);
}

#[test]
fn forward_then_backward_returns() {
    let mut worst: f64 = 0.0;
    for &(lr, lt) in &[(0.0, 1.0), (1.0, 2.0), (3.0, 2.0)] {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let u = ControlFn::new(0.0, 10.0, |t| {
            (1.2 * (0.7 * t).cos(), 0.8 * (1.3 * t).sin() + 0.2)
        })
        .unwrap();
        let q0 = TrailerPose::new(0.5, -1.0, 0.3, -0.4);
        let fwd = r.simulate(q0, &u).unwrap();
        let back = r.simulate(fwd.end(), &Reversed(&u)).unwrap();
        worst = worst.max(back.end().distance(&q0));
        // A linear-interpolated table too.
        let t: Vec<f64> = (0..=50).map(|i| 0.2 * i as f64).collect();
        let table = ControlTable::new(
            t.clone(),
            t.iter().map(|t| t.cos()).collect(),
            t.iter().map(|t| 0.5 - 0.1 * t).collect(),
            Interpolation::Linear,
        )
        .unwrap();
        let fwd = r.simulate(q0, &table).unwrap();
        let back = r.simulate(fwd.end(), &Reversed(&table)).unwrap();
        worst = worst.max(back.end().distance(&q0));
    }
    eprintln!("reversibility: worst return error {worst:.1e}");
    assert!(worst < REVERSIBILITY_TOL);
}

#[test]
fn dense_output_between_nodes() {
    let r = TrailerRobot::new(1.0, 2.0).unwrap();
    let u = ControlFn::new(0.0, 10.0, |_| (1.0, 0.4)).unwrap();
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, 0.6);
    let traj = r.simulate(q0, &u).unwrap();
    let mut worst: f64 = 0.0;
    for i in 0..1000 {
        let t = 0.01 * i as f64 + 0.00371;
        let q = traj.pose_at(t).unwrap();
        let th = 0.4 * t;
        worst = worst
            .max((q.x - th.sin() / 0.4).abs())
            .max((q.y + (th.cos() - 1.0) / 0.4).abs())
            .max((q.theta - th).abs());
        let reference = r
            .simulate(q0, &ControlFn::new(0.0, t, |_| (1.0, 0.4)).unwrap())
            .unwrap()
            .end();
        worst = worst.max((q.phi - reference.phi).abs());
    }
    eprintln!(
        "dense output: worst error {worst:.1e} over {} steps",
        traj.stats().steps
    );
    assert!(worst < 1e-10);
    assert!(traj.pose_at(10.5).is_err());
    assert!(traj.pose_at(f64::NAN).is_err());
}

#[test]
fn sensitivities_match_finite_differences() {
    let r = TrailerRobot::new(1.0, 2.0).unwrap();
    let q0 = TrailerPose::new(0.2, 0.1, 0.3, 0.5);
    let p = [0.8, -0.1, 0.6, 0.2];
    let law = |p: [f64; 4]| {
        ControlFn::new(0.0, 3.0, move |t: f64| {
            (p[0] + p[1] * t, p[2] * t.sin() + p[3])
        })
        .unwrap()
    };
    let opts = SimOptions::default().with_tolerance(1e-13);
    let du = |_k: usize, t: f64, d1: &mut [f64], d2: &mut [f64]| {
        d1.copy_from_slice(&[1.0, t, 0.0, 0.0]);
        d2.copy_from_slice(&[0.0, 0.0, t.sin(), 1.0]);
    };
    let s = r
        .simulate_with_sensitivity(q0, &law(p), 4, du, &opts)
        .unwrap();
    let plain = r.simulate_with(q0, &law(p), &opts).unwrap().end();
    assert!(s.end.distance(&plain) < 1e-11);
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for j in 0..4 {
        let (mut a, mut b) = (p, p);
        a[j] += h;
        b[j] -= h;
        let qa = r
            .simulate_with(q0, &law(a), &opts)
            .unwrap()
            .end()
            .to_vector();
        let qb = r
            .simulate_with(q0, &law(b), &opts)
            .unwrap()
            .end()
            .to_vector();
        let fd = (qa - qb) / (2.0 * h);
        worst = worst.max((fd - s.d_end_d_params.column(j)).amax());
    }
    for j in 0..4 {
        let (mut a, mut b) = (q0.to_vector(), q0.to_vector());
        a[j] += h;
        b[j] -= h;
        let qa = r
            .simulate_with(TrailerPose::from_vector(&a), &law(p), &opts)
            .unwrap()
            .end()
            .to_vector();
        let qb = r
            .simulate_with(TrailerPose::from_vector(&b), &law(p), &opts)
            .unwrap()
            .end()
            .to_vector();
        worst = worst.max(((qa - qb) / (2.0 * h) - s.d_end_d_start.column(j)).amax());
    }
    // End time.
    let law_t = |t1: f64| {
        ControlFn::new(0.0, t1, move |t: f64| {
            (p[0] + p[1] * t, p[2] * t.sin() + p[3])
        })
        .unwrap()
    };
    let qa = r
        .simulate_with(q0, &law_t(3.0 + h), &opts)
        .unwrap()
        .end()
        .to_vector();
    let qb = r
        .simulate_with(q0, &law_t(3.0 - h), &opts)
        .unwrap()
        .end()
        .to_vector();
    worst = worst.max(((qa - qb) / (2.0 * h) - s.d_end_d_time).amax());
    eprintln!("sensitivities: worst FD mismatch {worst:.1e}");
    assert!(worst < 1e-7);
}

#[test]
fn joint_limit_first_violation() {
    // Reversing straight: tan(φ/2) = tan(φ0/2) e^{t/l_t} grows.
    let (lt, phi0, phi_max) = (2.0f64, 0.1f64, 0.5f64);
    let r = TrailerRobot::new(1.0, lt).unwrap();
    let u = ControlFn::new(0.0, 10.0, |_| (-1.0, 0.0)).unwrap();
    let opts = SimOptions::default().with_phi_max(phi_max);
    let traj = r
        .simulate_with(TrailerPose::new(0.0, 0.0, 0.0, phi0), &u, &opts)
        .unwrap();
    let want = lt * ((phi_max / 2.0).tan() / (phi0 / 2.0).tan()).ln();
    let got = traj.phi_violation().unwrap();
    eprintln!(
        "joint limit: crossing at {got}, closed form {want}, error {:.1e}",
        (got - want).abs()
    );
    assert!((got - want).abs() < 1e-9);
    // Forward: the trailer straightens, no violation.
    let fwd = ControlFn::new(0.0, 10.0, |_| (1.0, 0.0)).unwrap();
    assert!(
        r.simulate_with(TrailerPose::new(0.0, 0.0, 0.0, phi0), &fwd, &opts)
            .unwrap()
            .phi_violation()
            .is_none()
    );
    // Starting outside the limit: violation at t0.
    assert_eq!(
        r.simulate_with(TrailerPose::new(0.0, 0.0, 0.0, 0.7), &fwd, &opts)
            .unwrap()
            .phi_violation(),
        Some(0.0)
    );
}

// Ranges: l_r ∈ [0, 2], l_t ∈ [0.5, 3], φ₀ ∈ [−1, 1], parameters in [−1, 1],
// horizon 2 s.
proptest::proptest! {
    #![proptest_config(crate::fixed(24))]
    #[test]
    fn sensitivity_property(lr in 0.0..2.0f64, lt in 0.5..3.0f64, ph in -1.0..1.0f64,
                            p0 in -1.0..1.0f64, p1 in -1.0..1.0f64, p2 in -1.0..1.0f64) {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q0 = TrailerPose::new(0.1, -0.2, 0.3, ph);
        let opts = SimOptions::default().with_tolerance(1e-13);
        let law = |p: [f64; 3]| ControlFn::new(0.0, 2.0, move |t: f64| (p[0] + p[1] * t * t, p[2] * (2.0 * t).cos())).unwrap();
        let p = [p0, p1, p2];
        let du = |_k: usize, t: f64, d1: &mut [f64], d2: &mut [f64]| {
            d1.copy_from_slice(&[1.0, t * t, 0.0]);
            d2.copy_from_slice(&[0.0, 0.0, (2.0 * t).cos()]);
        };
        let s = r.simulate_with_sensitivity(q0, &law(p), 3, du, &opts).unwrap();
        let h = 1e-6;
        for j in 0..3 {
            let (mut a, mut b) = (p, p);
            a[j] += h;
            b[j] -= h;
            let qa = r.simulate_with(q0, &law(a), &opts).unwrap().end().to_vector();
            let qb = r.simulate_with(q0, &law(b), &opts).unwrap().end().to_vector();
            let fd = (qa - qb) / (2.0 * h);
            let err = (fd - s.d_end_d_params.column(j)).amax();
            proptest::prop_assert!(err < 1e-6 * (1.0 + fd.amax()), "param {j}: {err}");
        }
    }
}
