//! A fixed-step RK4 integrator of one piece with the pendulum integrated
//! alongside the trailer (no elliptic functions) and the variational
//! equations, for the Jacobians of Newton steps. Accuracy ≈ 1e-5 relative
//! (step `h` with `h · rate ≤` `RATE_STEP`); every end error that is
//! reported comes from the adaptive simulator instead.
//!
//! Augmented state `z = (x, y, θ, φ, ψ, ω)`:
//!
//! ```text
//! ż = (A cos θ, A sin θ, B, −A sin φ/l_t − B(l_r cos φ/l_t + 1), ω, −α sin ψ),
//! (A/μ, B) = R(β)(sin ψ, −cos ψ)
//! ```

use hitch_core::Deadline;
use hitch_trailer::{TrailerPose, TrailerRobot};
use nalgebra::Matrix4;

use crate::PlannerError;
use crate::piece::Piece;
use crate::prec::RK4_DEADLINE_CHECK_STEPS;

/// Product of the fastest rate and the RK4 step (0.2: half the cost of 0.1;
/// the model only drives phase 1 to 1e-5 and supplies chord Jacobians).
pub(crate) const RATE_STEP: f64 = 0.2;

/// State: 6 + 6 × 7 tangent columns (4 start directions, ψ₀, ω₀, α).
const N: usize = 6 + 6 * 7;

struct Rhs {
    lr: f64,
    lt: f64,
    cb: f64,
    sb: f64,
    mu: f64,
    alpha: f64,
}

impl Rhs {
    #[inline]
    fn eval(&self, z: &[f64; N], dz: &mut [f64; N], tangent: bool) {
        let (st, ct) = z[2].sin_cos();
        let (sp, cp) = z[3].sin_cos();
        let (s, c) = z[4].sin_cos();
        let (a1, a2) = (s, -c);
        let a = self.mu * (self.cb * a1 - self.sb * a2);
        let b = self.sb * a1 + self.cb * a2;
        let (lr, lt) = (self.lr, self.lt);
        dz[0] = a * ct;
        dz[1] = a * st;
        dz[2] = b;
        dz[3] = -a * sp / lt - b * (lr * cp / lt + 1.0);
        dz[4] = z[5];
        dz[5] = -self.alpha * s;
        if !tangent {
            return;
        }
        // ∂(A, B)/∂ψ.
        let (d1, d2) = (c, s);
        let da = self.mu * (self.cb * d1 - self.sb * d2);
        let db = self.sb * d1 + self.cb * d2;
        let j_xt = -a * st;
        let j_yt = a * ct;
        let j_pp = -a * cp / lt + b * lr * sp / lt;
        let j_xs = da * ct;
        let j_ys = da * st;
        let j_ts = db;
        let j_ps = -da * sp / lt - db * (lr * cp / lt + 1.0);
        let j_ws = -self.alpha * c;
        for k in 0..7 {
            let m = &z[6 + 6 * k..12 + 6 * k];
            let (mt, mp, ms, mw) = (m[2], m[3], m[4], m[5]);
            let o = 6 + 6 * k;
            dz[o] = j_xt * mt + j_xs * ms;
            dz[o + 1] = j_yt * mt + j_ys * ms;
            dz[o + 2] = j_ts * ms;
            dz[o + 3] = j_pp * mp + j_ps * ms;
            dz[o + 4] = mw;
            dz[o + 5] = j_ws * ms;
        }
        // Forcing of the α column.
        dz[6 + 6 * 6 + 5] -= s;
    }
}

/// End pose of a chain of pieces by RK4 (no derivatives).
///
/// # Errors
/// [`PlannerError::TimeLimit`] once `deadline` has passed (checked every
/// [`RK4_DEADLINE_CHECK_STEPS`] steps of a piece).
pub(crate) fn chain_end_rk4(
    robot: &TrailerRobot,
    start: TrailerPose,
    pieces: &[Piece],
    deadline: Deadline,
) -> Result<TrailerPose, PlannerError> {
    let mut q = start;
    for p in pieces {
        q = integrate(robot, q, p, false, deadline)?.0;
    }
    Ok(q)
}

/// End pose, `Φ = ∂q(T)/∂q(0)` and `S = ∂q(T)/∂(ψ₀, ω₀, α, T)` by RK4.
///
/// # Errors
/// As [`chain_end_rk4`].
pub(crate) fn piece_sensitivity_rk4(
    robot: &TrailerRobot,
    start: TrailerPose,
    piece: &Piece,
    deadline: Deadline,
) -> Result<(TrailerPose, Matrix4<f64>, Matrix4<f64>), PlannerError> {
    integrate(robot, start, piece, true, deadline)
}

/// The fixed-step integration; `deadline` is checked every
/// [`RK4_DEADLINE_CHECK_STEPS`] steps (counted, so the steps taken never
/// depend on the clock while the deadline has not passed).
fn integrate(
    robot: &TrailerRobot,
    start: TrailerPose,
    piece: &Piece,
    tangent: bool,
    deadline: Deadline,
) -> Result<(TrailerPose, Matrix4<f64>, Matrix4<f64>), PlannerError> {
    let m = if tangent { N } else { 6 };
    let k = piece.kappa;
    let rhs = Rhs {
        lr: robot.l_r(),
        lt: robot.l_t(),
        cb: piece.beta.cos(),
        sb: piece.beta.sin(),
        mu: piece.mu,
        alpha: k.alpha,
    };
    let rate = 1.0f64
        .max(k.c.abs() + 2.0 * k.alpha.abs().sqrt())
        .max(piece.mu.abs() * (1.0 + 1.0 / robot.l_t()))
        .max(1.0 + robot.l_r() / robot.l_t());
    let t = piece.length;
    let n = ((t * rate / RATE_STEP).ceil() as usize).max(1);
    let h = t / n as f64;
    let mut z = [0.0; N];
    z[..4].copy_from_slice(&start.to_array());
    z[4] = k.theta;
    z[5] = k.c;
    for i in 0..6 {
        z[6 + 6 * i + i] = 1.0;
    }
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) =
        ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
    for step in 0..n {
        if step > 0 && step % RK4_DEADLINE_CHECK_STEPS == 0 && deadline.expired() {
            return Err(PlannerError::TimeLimit {
                best_error: f64::INFINITY,
            });
        }
        rhs.eval(&z, &mut k1, tangent);
        for i in 0..m {
            tmp[i] = z[i] + 0.5 * h * k1[i];
        }
        rhs.eval(&tmp, &mut k2, tangent);
        for i in 0..m {
            tmp[i] = z[i] + 0.5 * h * k2[i];
        }
        rhs.eval(&tmp, &mut k3, tangent);
        for i in 0..m {
            tmp[i] = z[i] + h * k3[i];
        }
        rhs.eval(&tmp, &mut k4, tangent);
        for i in 0..m {
            z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    let end = TrailerPose::new(z[0], z[1], z[2], z[3]);
    if !tangent {
        return Ok((end, Matrix4::zeros(), Matrix4::zeros()));
    }
    let mut phi = Matrix4::zeros();
    let mut s = Matrix4::zeros();
    for j in 0..4 {
        for i in 0..4 {
            phi[(i, j)] = z[6 + 6 * j + i];
        }
    }
    for j in 0..3 {
        for i in 0..4 {
            s[(i, j)] = z[6 + 6 * (4 + j) + i];
        }
    }
    let mut dz = [0.0; N];
    rhs.eval(&z, &mut dz, true);
    for i in 0..4 {
        s[(i, 3)] = dz[i];
    }
    Ok((end, phi, s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::piece::piece_sensitivity;
    use hitch_engel::Covector;

    /// RK4 Jacobian agrees with the adaptive variational equations.
    #[test]
    fn rk4_jacobian_matches_the_variational_equations() {
        let r = TrailerRobot::new(1.2, 3.0).unwrap();
        let q = TrailerPose::new(0.3, -0.2, 0.4, 0.5);
        let p = Piece {
            kappa: Covector::new(0.7, -0.4, 1.3),
            length: 4.0,
            beta: 0.2,
            mu: 1.3,
        };
        let (e1, f1, s1) = piece_sensitivity_rk4(&r, q, &p, Deadline::none()).unwrap();
        let (e2, f2, s2) = piece_sensitivity(&r, q, &p, 1e-11).unwrap();
        assert!(e1.distance(&e2) < 1e-5, "{e1} vs {e2}");
        assert!((f1 - f2).amax() < 1e-4, "{f1} {f2}");
        assert!((s1 - s2).amax() < 1e-4, "{s1} {s2}");
    }

    /// A deadline already passed stops a long piece after
    /// [`RK4_DEADLINE_CHECK_STEPS`] steps, with or without the variational
    /// equations; a piece of fewer steps finishes.
    #[test]
    fn a_passed_deadline_stops_the_model_at_once() {
        let r = TrailerRobot::new(0.6, 2.5).unwrap();
        let q = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
        let p = Piece {
            kappa: Covector::new(0.7, -0.4, 1.3),
            length: 1e4,
            beta: 0.0,
            mu: 1.0,
        };
        let gone = Deadline::at(std::time::Instant::now());
        for tangent in [false, true] {
            assert!(matches!(
                integrate(&r, q, &p, tangent, gone),
                Err(PlannerError::TimeLimit { .. })
            ));
        }
        // A short piece finishes, within the model's accuracy of the
        // adaptive simulator.
        let short = Piece { length: 0.5, ..p };
        let a = chain_end_rk4(&r, q, &[short], gone).unwrap();
        let b = crate::piece::piece_end(&r, q, &short, 1e-12).unwrap();
        assert!(a.distance(&b) < 1e-5, "{a} vs {b}");
    }
}
