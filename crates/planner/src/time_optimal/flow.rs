//! The exact flow of a constant control for `l_r = 0`, `l_t = 1`:
//! `x, y, θ` an arc or a segment, and `φ` by the linear (projective) form
//! of `φ̇ = −u₁ sin φ − u₂` in `(sin φ/2, cos φ/2)`
//! (`docs/math/time-optimal.md`, "Exact flow").

use hitch_trailer::wrap_angle;
use nalgebra::Vector4;

/// Longest piece one closed-form step takes: `|φ̇| ≤ 2`, so `φ` moves by
/// less than `π` and the angle is recovered without ambiguity.
const MAX_PIECE: f64 = 1.0;

/// The state after the constant control `(u₁, u₂)` for `h ≥ 0` from `q`.
pub(crate) fn flow(q: &Vector4<f64>, u1: f64, u2: f64, h: f64) -> Vector4<f64> {
    flow_log(q, u1, u2, h).0
}

/// [`flow`] and `∫₀ʰ u₁ cos φ dt` (the log-growth of the costate's `λ₄`):
/// the linear system below grows `|(p, r)|` at the rate `(u₁/2) cos φ`, so
/// the integral is `2 ln |(p, r)(h)|` from a unit start, exactly.
pub(crate) fn flow_log(q: &Vector4<f64>, u1: f64, u2: f64, h: f64) -> (Vector4<f64>, f64) {
    let n = ((h / MAX_PIECE).ceil() as usize).max(1);
    let dt = h / n as f64;
    let mut q = *q;
    let mut i = 0.0;
    for _ in 0..n {
        let (a, l) = piece(&q, u1, u2, dt);
        q = a;
        i += l;
    }
    (q, i)
}

fn piece(q: &Vector4<f64>, u1: f64, u2: f64, h: f64) -> (Vector4<f64>, f64) {
    let th1 = q[2] + u2 * h;
    let (dx, dy) = if (u2 * h).abs() > 1e-4 {
        (
            u1 * (th1.sin() - q[2].sin()) / u2,
            -u1 * (th1.cos() - q[2].cos()) / u2,
        )
    } else {
        // sin(w/2)/(w/2) to O(w⁶) about the mid heading.
        let w = u2 * h;
        let m = q[2] + 0.5 * w;
        let s = 1.0 - w * w / 24.0 + w.powi(4) / 1920.0;
        (u1 * h * s * m.cos(), u1 * h * s * m.sin())
    };
    // (p, r) = (sin φ/2, cos φ/2): ṗ = −u₁/2 p − u₂/2 r, ṙ = u₂/2 p + u₁/2 r,
    // a trace-free linear system M with M² = λ² I, λ² = (u₁² − u₂²)/4.
    let (m11, m12, m21) = (-0.5 * u1, -0.5 * u2, 0.5 * u2);
    let lam2 = 0.25 * (u1 * u1 - u2 * u2);
    let z = lam2 * h * h;
    let (ch, sh) = if z.abs() < 1e-4 {
        (
            1.0 + z / 2.0 + z * z / 24.0 + z * z * z / 720.0,
            h * (1.0 + z / 6.0 + z * z / 120.0 + z * z * z / 5040.0),
        )
    } else if z > 0.0 {
        let l = lam2.sqrt();
        ((l * h).cosh(), (l * h).sinh() / l)
    } else {
        let l = (-lam2).sqrt();
        ((l * h).cos(), (l * h).sin() / l)
    };
    let ph = wrap_angle(q[3]);
    let (p0, r0) = (0.5 * ph).sin_cos();
    let p = (ch + sh * m11) * p0 + sh * m12 * r0;
    let r = sh * m21 * p0 + (ch - sh * m11) * r0;
    let phi = 2.0 * p.atan2(r);
    (
        Vector4::new(q[0] + dx, q[1] + dy, th1, q[3] + wrap_angle(phi - ph)),
        2.0 * p.hypot(r).ln(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_trailer::{ControlTable, SimOptions, TrailerPose, TrailerRobot};

    /// The closed form against the adaptive simulator at 1e-13, for bang,
    /// singular-like and mixed controls, long and short times.
    #[test]
    fn flow_matches_the_simulator() {
        let robot = TrailerRobot::new(0.0, 1.0).unwrap();
        let mut worst = 0.0f64;
        for (u1, u2) in [
            (1.0, 1.0),
            (1.0, -1.0),
            (-1.0, 1.0),
            (0.3, -1.0),
            (1.0, 0.2),
            (0.0, 1.0),
            (-0.7, 0.0),
            (1.0, 1.0 - 1e-9),
        ] {
            for phi in [0.0, 1.2, -2.9, 3.1] {
                for h in [1e-6, 0.3, 2.7] {
                    let q = TrailerPose::new(0.4, -1.0, 0.7, phi);
                    let a = TrailerPose::from_vector(&flow(&q.to_vector(), u1, u2, h));
                    let t = ControlTable::piecewise_constant(&[h], &[(u1, u2)]).unwrap();
                    let b = robot
                        .simulate_with(q, &t, &SimOptions::default().with_tolerance(1e-13))
                        .unwrap()
                        .end();
                    worst = worst.max(a.error_to(&b));
                }
            }
        }
        assert!(worst < 1e-10, "{worst:e}");
    }

    /// `∫ u₁ cos φ` of the closed form against composite Simpson on the
    /// closed-form states.
    #[test]
    fn log_growth_matches_quadrature() {
        for (u1, u2) in [(1.0, 1.0), (-1.0, 0.3), (0.6, -1.0), (1.0, 0.0)] {
            let q = Vector4::new(0.0, 0.0, 0.3, 1.1);
            let h = 2.3;
            let n = 2000;
            let f = |t: f64| u1 * flow(&q, u1, u2, t)[3].cos();
            let mut s = f(0.0) + f(h);
            for k in 1..n {
                let w = if k % 2 == 1 { 4.0 } else { 2.0 };
                s += w * f(h * k as f64 / n as f64);
            }
            let simpson = s * h / (3.0 * n as f64);
            let (_, i) = flow_log(&q, u1, u2, h);
            assert!((i - simpson).abs() < 1e-10, "{u1} {u2}: {i} vs {simpson}");
        }
    }
}
