//! The paper's closed forms for the Engel end point (§5.1 reparking, §5.2
//! parking) against `Γ⁻¹(q₀ − q₁)`, and their reading in
//! `docs/math/trailer.md#the-papers-linear-chart`: the printed parking
//! formula uses the frame at q₀.

use hitch_trailer::coords::{Coords, engel_end_point, paper_coordinates};
use hitch_trailer::{TrailerPose, TrailerRobot};
use nalgebra::Vector4;

/// The parking formula of §5.2, with the frame angles (θf, φf) as a
/// parameter: the printed text has (θf, φf) = (θ0, φ0) (and the typo
/// `cos \phi_0` read as `cos φ0`); the corrected statement, for a
/// chart centred at the goal, has (θ1, φ1).
fn parking_formula(
    r: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    thf: f64,
    phf: f64,
) -> Vector4<f64> {
    let (lr, lt) = (r.l_r(), r.l_t());
    let (dx, dy, dth, dph) = (
        q0.x - q1.x,
        q0.y - q1.y,
        q0.theta - q1.theta,
        q0.phi - q1.phi,
    );
    let v = -lt / (lt + lr * phf.cos())
        * (lt * lt * (dth + dph)
            + lr * lt * dth * phf.cos()
            + lr * (dx * thf.sin() - dy * thf.cos())
            + lt * (dx * (phf + thf).sin() - dy * (phf + thf).cos()));
    Vector4::new(
        dx * thf.cos() + dy * thf.sin(),
        dth,
        dx * thf.sin() - dy * thf.cos(),
        v,
    )
}

const CASES: [(f64, f64); 4] = [(0.0, 2.0), (1.0, 5.0), (1.0, 4.0), (3.0, 2.0)];

#[test]
fn reparking_closed_form() {
    for &(lr, lt) in &CASES {
        let r = TrailerRobot::new(lr, lt).unwrap();
        for &(phi0, phi1) in &[(0.785, 1.571), (1.571, -1.047), (0.3, -0.2)] {
            let q0 = TrailerPose::new(0.0, 0.0, 0.0, phi0);
            let q1 = TrailerPose::new(0.0, 0.0, 0.0, phi1);
            // Paper (v), with the unspecified φ = φ1 (frame at the goal).
            let want = lt.powi(3) * (phi1 - phi0) / (lt + lr * phi1.cos());
            let got = paper_coordinates(&r, &q0, &q1).unwrap();
            assert!(
                (got - Vector4::new(0.0, 0.0, 0.0, want)).amax() < 1e-12 * (1.0 + want.abs()),
                "{got} vs {want}"
            );
            // With the frame at the start the same formula holds with φ0.
            let at_q0 = r.frame_solve(&q0, &q0.difference(&q1)).unwrap();
            let want0 = lt.powi(3) * (phi1 - phi0) / (lt + lr * phi0.cos());
            assert!((at_q0[3] - want0).abs() < 1e-12 * (1.0 + want0.abs()));
            // The privileged chart gives v_seed / √(1+c²) (`docs/math/trailer.md#the-corrected-privileged-chart`).
            let c = r.bracket_c(phi1).unwrap();
            let priv_ = engel_end_point(&r, &q0, &q1, Coords::Privileged).unwrap();
            assert!(
                (priv_ - Vector4::new(0.0, 0.0, 0.0, want / (1.0 + c * c).sqrt())).amax()
                    < 1e-12 * (1.0 + want.abs())
            );
        }
    }
}

#[test]
fn printed_parking_formula_uses_the_frame_at_the_start() {
    for &(lr, lt) in &CASES {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q0 = TrailerPose::new(0.3, -0.4, 0.5, 1.0);
        let q1 = TrailerPose::new(-0.2, 0.3, 0.1, -0.3);
        // As printed: (θ0, φ0) in the trigonometric factors = Γ(q0)⁻¹(q0 − q1).
        let printed = parking_formula(&r, &q0, &q1, q0.theta, q0.phi);
        let frame_q0 = r.frame_solve(&q0, &q0.difference(&q1)).unwrap();
        assert!(
            (printed - frame_q0).amax() < 1e-12,
            "printed formula vs Γ(q0)⁻¹Δ: {}",
            (printed - frame_q0).amax()
        );
        // Corrected statement: (θ1, φ1) = Γ(q1)⁻¹(q0 − q1), the paper's eq. (gamma).
        let corrected = parking_formula(&r, &q0, &q1, q1.theta, q1.phi);
        let gamma = paper_coordinates(&r, &q0, &q1).unwrap();
        assert!((corrected - gamma).amax() < 1e-12);
        // The two readings differ at O(1) for this query.
        assert!((printed - corrected).amax() > 1e-2);
    }
}
