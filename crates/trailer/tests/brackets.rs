//! Closed-form Lie brackets against central finite differences, and the
//! span of X₁..X₄.

/// Step of the central finite differences.
const FD_STEP: f64 = 1e-5;
/// Closed-form brackets against central differences with step
/// [`FD_STEP`] (the truncation error is `O(FD_STEP²)`).
const FD_BRACKET_TOL: f64 = 1e-7;
use hitch_trailer::{TrailerPose, TrailerRobot};
use nalgebra::{Matrix4, Vector4};
use proptest::prelude::*;

type Field<'a> = &'a dyn Fn(&TrailerPose) -> Vector4<f64>;

/// Central-difference Jacobian of a field.
fn jac(f: Field, q: &TrailerPose) -> Matrix4<f64> {
    let mut j = Matrix4::zeros();
    for k in 0..4 {
        let mut a = q.to_vector();
        let mut b = q.to_vector();
        a[k] += FD_STEP;
        b[k] -= FD_STEP;
        let d =
            (f(&TrailerPose::from_vector(&a)) - f(&TrailerPose::from_vector(&b))) / (2.0 * FD_STEP);
        j.set_column(k, &d);
    }
    j
}

/// `[X, Y] = DY·X − DX·Y`.
fn fd_bracket(x: Field, y: Field, q: &TrailerPose) -> Vector4<f64> {
    jac(y, q) * x(q) - jac(x, q) * y(q)
}

// Ranges: l_r ∈ [0, 3], l_t ∈ [0.2, 4], |x|, |y| ≤ 5, θ, φ ∈ [−π, π].
proptest! {
    #![proptest_config(crate::fixed(200))]
    #[test]
    fn brackets_match_finite_differences(lr in 0.0..3.0f64, lt in 0.2..4.0f64, x in -5.0..5.0f64, y in -5.0..5.0f64,
                                         th in -3.2..3.2f64, ph in -3.2..3.2f64) {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q = TrailerPose::new(x, y, th, ph);
        let x1 = |q: &TrailerPose| r.x1(q);
        let x2 = |q: &TrailerPose| r.x2(q);
        let x3 = |q: &TrailerPose| r.x3(q);
        let e3 = (fd_bracket(&x1, &x2, &q) - r.x3(&q)).amax();
        let e4 = (fd_bracket(&x1, &x3, &q) - r.x4(&q)).amax();
        let e23 = (fd_bracket(&x2, &x3, &q) - r.x2_x3(&q)).amax();
        let scale = 1.0 + 1.0 / (lt * lt * lt);
        prop_assert!(e3 < FD_BRACKET_TOL * scale, "X3 error {e3}");
        prop_assert!(e4 < FD_BRACKET_TOL * scale, "X4 error {e4}");
        prop_assert!(e23 < FD_BRACKET_TOL * scale, "[X2,X3] error {e23}");
        // [X2, X3] = X1 + c X4 away from the singular set.
        if let Ok(c) = r.bracket_c(ph) {
            let d = (r.x2_x3(&q) - r.x1(&q) - c * r.x4(&q)).amax();
            prop_assert!(d < 1e-12 * (1.0 + c.abs()) * scale, "[X2,X3] - X1 - cX4 = {d}");
        }
        // Analytic Jacobians used by the variational equations.
        let (d1, d2) = r.field_jacobians(&q);
        prop_assert!((d1 - jac(&x1, &q)).amax() < FD_BRACKET_TOL * scale);
        prop_assert!((d2 - jac(&x2, &q)).amax() < FD_BRACKET_TOL * scale);
    }

    #[test]
    fn frame_spans_where_regular(lr in 0.0..3.0f64, lt in 0.2..4.0f64, th in -3.2..3.2f64, ph in -3.2..3.2f64) {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q = TrailerPose::new(0.3, -0.1, th, ph);
        let det = r.frame(&q).determinant();
        let want = -(lt + lr * ph.cos()) / lt.powi(3);
        prop_assert!((det - want).abs() < 1e-12 * (1.0 + want.abs()));
        if r.frame_denominator(ph).is_ok() {
            prop_assert!(det != 0.0);
            let svd = r.frame(&q).svd(false, false);
            prop_assert_eq!(svd.rank(1e-14 * svd.singular_values.max()), 4);
        }
    }
}

/// Worst finite-difference bracket error over a fixed grid (the figure of
/// `RESULTS.md`).
#[test]
fn worst_bracket_error_on_a_grid() {
    let mut worst: f64 = 0.0;
    for &(lr, lt) in &[(0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 2.0)] {
        let r = TrailerRobot::new(lr, lt).unwrap();
        for i in 0..7 {
            for j in 0..7 {
                let q = TrailerPose::new(0.5, 1.0, -3.0 + i as f64, -3.0 + j as f64);
                let x1 = |q: &TrailerPose| r.x1(q);
                let x2 = |q: &TrailerPose| r.x2(q);
                let x3 = |q: &TrailerPose| r.x3(q);
                worst = worst.max((fd_bracket(&x1, &x2, &q) - r.x3(&q)).amax());
                worst = worst.max((fd_bracket(&x1, &x3, &q) - r.x4(&q)).amax());
                worst = worst.max((fd_bracket(&x2, &x3, &q) - r.x2_x3(&q)).amax());
            }
        }
    }
    eprintln!("worst FD bracket error: {worst:.1e}");
    assert!(worst < FD_BRACKET_TOL);
}
