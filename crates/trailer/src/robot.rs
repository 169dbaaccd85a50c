//! The robot, its poses, its vector fields and their Lie brackets.

use std::f64::consts::PI;
use std::fmt;

use nalgebra::{Matrix4, Vector4};
use serde::{Deserialize, Serialize};

use crate::TrailerError;
use crate::prec::FRAME_SINGULAR_REL;

/// Wrap an angle to `(−π, π]` as `(a + π) mod 2π − π`.
///
/// This is not `hitch_core::angle::wrap_pi`, which returns angles already
/// in range unchanged: the shift by `π` here rounds a small angle to a
/// multiple of `ulp(π)` (`wrap_angle(1e-17) == 0`). Every end-point
/// residual of the trailer goes through it ([`TrailerPose::difference`]),
/// so exact steering's Newton iterations, and the plans chosen from them,
/// depend on these last bits: measured with `wrap_pi` instead, the optimal
/// refinement of the paper's reparking 3 ends at another extremal (cost
/// 23.3274 instead of 21.1497) and the shipped trailer scenarios' clearances
/// move in the 13th digit. The published results are made with this
/// rounding, so it stays.
pub fn wrap_angle(a: f64) -> f64 {
    let r = (a + PI).rem_euclid(2.0 * PI) - PI;
    // rem_euclid maps to [0, 2π); shift the lower end −π to +π.
    if r <= -PI { r + 2.0 * PI } else { r }
}

/// A pose `q = (x, y, θ, φ)` of the robot with its trailer.
///
/// * `(x, y)`: the robot's reference point (midpoint of its rear axle);
/// * `θ`: the robot's heading, counter-clockwise from the x-axis;
/// * `φ`: the trailer angle relative to the robot; the trailer's heading
///   (from its axle towards the hitch) is `θ + φ`, so `φ = 0` is the
///   trailer straight behind the robot.
///
/// Angles are in radians and are not wrapped: a simulated `θ` accumulates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrailerPose {
    /// x of the robot's reference point.
    pub x: f64,
    /// y of the robot's reference point.
    pub y: f64,
    /// Heading of the robot (rad).
    pub theta: f64,
    /// Trailer angle relative to the robot (rad).
    pub phi: f64,
}

impl TrailerPose {
    /// A pose from its four coordinates (not validated; see
    /// [`TrailerPose::validate`]).
    pub const fn new(x: f64, y: f64, theta: f64, phi: f64) -> Self {
        Self { x, y, theta, phi }
    }

    /// The pose as the column vector `(x, y, θ, φ)`.
    pub fn to_vector(&self) -> Vector4<f64> {
        Vector4::new(self.x, self.y, self.theta, self.phi)
    }

    /// The pose from a column vector `(x, y, θ, φ)`.
    pub fn from_vector(v: &Vector4<f64>) -> Self {
        Self::new(v[0], v[1], v[2], v[3])
    }

    /// The pose as an array `[x, y, θ, φ]`.
    pub fn to_array(&self) -> [f64; 4] {
        [self.x, self.y, self.theta, self.phi]
    }

    /// Check that every coordinate is finite.
    ///
    /// # Errors
    /// [`TrailerError::NonFinitePose`] naming the first bad coordinate.
    pub fn validate(&self) -> Result<(), TrailerError> {
        for (name, value) in [
            ("x", self.x),
            ("y", self.y),
            ("theta", self.theta),
            ("phi", self.phi),
        ] {
            if !value.is_finite() {
                return Err(TrailerError::NonFinitePose { name, value });
            }
        }
        Ok(())
    }

    /// `q − q1` with the angle differences wrapped to `(−π, π]`: the
    /// difference used by the Engel charts.
    pub fn difference(&self, q1: &TrailerPose) -> Vector4<f64> {
        Vector4::new(
            self.x - q1.x,
            self.y - q1.y,
            wrap_angle(self.theta - q1.theta),
            wrap_angle(self.phi - q1.phi),
        )
    }

    /// Euclidean distance in `R⁴` with wrapped angle differences.
    pub fn distance(&self, other: &TrailerPose) -> f64 {
        self.difference(other).norm()
    }

    /// The end error `ε = |self − other|`: the max-norm over
    /// `(x, y, θ, φ)` with the angle differences wrapped to `(−π, π]`
    /// (the error a steering method reports between the reached pose and
    /// its goal).
    pub fn error_to(&self, other: &TrailerPose) -> f64 {
        self.difference(other).amax()
    }
}

impl fmt::Display for TrailerPose {
    /// `(x, y, θ, φ)` with the requested precision (default 6 digits).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = f.precision().unwrap_or(6);
        write!(
            f,
            "(x = {:.p$}, y = {:.p$}, theta = {:.p$}, phi = {:.p$})",
            self.x, self.y, self.theta, self.phi
        )
    }
}

/// The geometry of a robot towing a trailer (the paper's Fig. "trailer").
///
/// * `l_r ≥ 0`: distance from the robot's reference point back to the hitch;
/// * `l_t > 0`: distance from the hitch back to the trailer's axle.
///
/// The kinematics (paper eq. (sysgen)–(vf)) are `q̇ = u₁X₁(q) + u₂X₂(q)`:
///
/// ```text
/// X₁ = (cos θ, sin θ, 0, −sin φ / l_t),      X₂ = (0, 0, 1, −(l_r cos φ)/l_t − 1)
/// ```
///
/// with `u₁` the robot's linear speed and `u₂` its angular speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RobotLengths")]
pub struct TrailerRobot {
    l_r: f64,
    l_t: f64,
}

/// Unvalidated lengths, so that deserialising goes through
/// [`TrailerRobot::new`].
#[derive(Deserialize)]
struct RobotLengths {
    l_r: f64,
    l_t: f64,
}

impl TryFrom<RobotLengths> for TrailerRobot {
    type Error = TrailerError;
    fn try_from(v: RobotLengths) -> Result<Self, TrailerError> {
        TrailerRobot::new(v.l_r, v.l_t)
    }
}

impl TrailerRobot {
    /// A validated robot.
    ///
    /// # Errors
    /// [`TrailerError::InvalidLength`] unless `l_r` is finite and `≥ 0` and
    /// `l_t` is finite and `> 0`.
    pub fn new(l_r: f64, l_t: f64) -> Result<Self, TrailerError> {
        if !(l_r.is_finite() && l_r >= 0.0) {
            return Err(TrailerError::InvalidLength {
                name: "l_r",
                value: l_r,
            });
        }
        if !(l_t.is_finite() && l_t > 0.0) {
            return Err(TrailerError::InvalidLength {
                name: "l_t",
                value: l_t,
            });
        }
        Ok(Self { l_r, l_t })
    }

    /// Distance from the robot's reference point to the hitch.
    pub fn l_r(&self) -> f64 {
        self.l_r
    }

    /// Distance from the hitch to the trailer's axle.
    pub fn l_t(&self) -> f64 {
        self.l_t
    }

    /// `X₁(q) = (cos θ, sin θ, 0, −sin φ / l_t)`: driving forward.
    pub fn x1(&self, q: &TrailerPose) -> Vector4<f64> {
        let (s, c) = q.theta.sin_cos();
        Vector4::new(c, s, 0.0, -q.phi.sin() / self.l_t)
    }

    /// `X₂(q) = (0, 0, 1, −(l_r cos φ)/l_t − 1)`: turning in place.
    pub fn x2(&self, q: &TrailerPose) -> Vector4<f64> {
        Vector4::new(0.0, 0.0, 1.0, -self.l_r * q.phi.cos() / self.l_t - 1.0)
    }

    /// `X₃ = [X₁, X₂] = (sin θ, −cos θ, 0, −(l_r + l_t cos φ)/l_t²)`.
    ///
    /// Bracket convention `[X, Y] = DY·X − DX·Y` (so `[X,Y]f = X(Yf) − Y(Xf)`).
    /// With this convention the paper's printed `X₃` is right.
    pub fn x3(&self, q: &TrailerPose) -> Vector4<f64> {
        let (s, c) = q.theta.sin_cos();
        let lt = self.l_t;
        Vector4::new(s, -c, 0.0, -(self.l_r + lt * q.phi.cos()) / (lt * lt))
    }

    /// `X₄ = [X₁, X₃] = (0, 0, 0, −(l_t + l_r cos φ)/l_t³)`, as printed in
    /// the paper.
    pub fn x4(&self, q: &TrailerPose) -> Vector4<f64> {
        let lt = self.l_t;
        Vector4::new(
            0.0,
            0.0,
            0.0,
            -(lt + self.l_r * q.phi.cos()) / (lt * lt * lt),
        )
    }

    /// `[X₂, X₃] = (cos θ, sin θ, 0, (l_r² − l_t²) sin φ / l_t³) = X₁ + c X₄`
    /// with `c` from [`TrailerRobot::bracket_c`] (not in the paper).
    pub fn x2_x3(&self, q: &TrailerPose) -> Vector4<f64> {
        let (s, c) = q.theta.sin_cos();
        let lt = self.l_t;
        let lr = self.l_r;
        Vector4::new(
            c,
            s,
            0.0,
            (lr * lr - lt * lt) * q.phi.sin() / (lt * lt * lt),
        )
    }

    /// `c(φ) = −l_r² sin φ / (l_t + l_r cos φ)`, the coefficient in
    /// `[X₂, X₃] = X₁ + c X₄`.
    ///
    /// # Errors
    /// [`TrailerError::SingularFrame`] where `l_t + l_r cos φ = 0`.
    pub fn bracket_c(&self, phi: f64) -> Result<f64, TrailerError> {
        let d = self.frame_denominator(phi)?;
        Ok(-self.l_r * self.l_r * phi.sin() / d)
    }

    /// `u₁X₁(q) + u₂X₂(q)`.
    pub fn velocity(&self, q: &TrailerPose, u1: f64, u2: f64) -> Vector4<f64> {
        let (s, c) = q.theta.sin_cos();
        let (sp, cp) = q.phi.sin_cos();
        Vector4::new(
            u1 * c,
            u1 * s,
            u2,
            -u1 * sp / self.l_t - u2 * (self.l_r * cp / self.l_t + 1.0),
        )
    }

    /// `l_t + l_r cos φ`, checked against the singular set.
    ///
    /// # Errors
    /// [`TrailerError::SingularFrame`] when `|l_t + l_r cos φ|` is below
    /// [`crate::prec::FRAME_SINGULAR_REL`]` · (l_t + l_r)`, or `φ` is not finite.
    pub fn frame_denominator(&self, phi: f64) -> Result<f64, TrailerError> {
        if !phi.is_finite() {
            return Err(TrailerError::NonFinitePose {
                name: "phi",
                value: phi,
            });
        }
        let d = self.l_t + self.l_r * phi.cos();
        if d.abs() <= FRAME_SINGULAR_REL * (self.l_t + self.l_r) {
            return Err(TrailerError::SingularFrame {
                phi,
                value: d,
                l_r: self.l_r,
                l_t: self.l_t,
            });
        }
        Ok(d)
    }

    /// The frame `Γ(q) = [X₁ X₂ X₃ X₄](q)` (columns), with
    /// `det Γ = −(l_t + l_r cos φ)/l_t³`.
    pub fn frame(&self, q: &TrailerPose) -> Matrix4<f64> {
        Matrix4::from_columns(&[self.x1(q), self.x2(q), self.x3(q), self.x4(q)])
    }

    /// `det Γ(q) = −(l_t + l_r cos φ)/l_t³`.
    pub fn frame_determinant(&self, phi: f64) -> f64 {
        -(self.l_t + self.l_r * phi.cos()) / self.l_t.powi(3)
    }

    /// Solve `Γ(q) l = d` in closed form (the frame is block triangular:
    /// `l₁ = d_x cos θ + d_y sin θ`, `l₃ = d_x sin θ − d_y cos θ`,
    /// `l₂ = d_θ`, then `l₄` from the last row).
    ///
    /// # Errors
    /// [`TrailerError::SingularFrame`] where `l_t + l_r cos φ = 0`.
    pub fn frame_solve(
        &self,
        q: &TrailerPose,
        d: &Vector4<f64>,
    ) -> Result<Vector4<f64>, TrailerError> {
        let den = self.frame_denominator(q.phi)?;
        let (s, c) = q.theta.sin_cos();
        let (sp, cp) = q.phi.sin_cos();
        let lt = self.l_t;
        let lr = self.l_r;
        let l1 = d[0] * c + d[1] * s;
        let l3 = d[0] * s - d[1] * c;
        let l2 = d[2];
        // Row 4: a1 l1 + a2 l2 + a3 l3 + a4 l4 = d_φ.
        let a1 = -sp / lt;
        let a2 = -lr * cp / lt - 1.0;
        let a3 = -(lr + lt * cp) / (lt * lt);
        let a4 = -den / (lt * lt * lt);
        let l4 = (d[3] - a1 * l1 - a2 * l2 - a3 * l3) / a4;
        Ok(Vector4::new(l1, l2, l3, l4))
    }

    /// The Jacobians `(DX₁(q), DX₂(q))` (rows: components, columns:
    /// derivatives by `x, y, θ, φ`).
    pub fn field_jacobians(&self, q: &TrailerPose) -> (Matrix4<f64>, Matrix4<f64>) {
        let (s, c) = q.theta.sin_cos();
        let (sp, cp) = q.phi.sin_cos();
        let lt = self.l_t;
        let mut d1 = Matrix4::zeros();
        d1[(0, 2)] = -s;
        d1[(1, 2)] = c;
        d1[(3, 3)] = -cp / lt;
        let mut d2 = Matrix4::zeros();
        d2[(3, 3)] = self.l_r * sp / lt;
        (d1, d2)
    }

    /// The second derivatives `(D²X₁(q)[a, b], D²X₂(q)[a, b])`.
    pub fn field_hessians(
        &self,
        q: &TrailerPose,
        a: &Vector4<f64>,
        b: &Vector4<f64>,
    ) -> (Vector4<f64>, Vector4<f64>) {
        let (s, c) = q.theta.sin_cos();
        let (sp, cp) = q.phi.sin_cos();
        let lt = self.l_t;
        let tt = a[2] * b[2];
        let pp = a[3] * b[3];
        (
            Vector4::new(-c * tt, -s * tt, 0.0, sp / lt * pp),
            Vector4::new(0.0, 0.0, 0.0, self.l_r * cp / lt * pp),
        )
    }

    /// The dilated robot `δ_μ`: `(l_r, l_t) ↦ (μ l_r, μ l_t)`.
    ///
    /// # Errors
    /// [`TrailerError::InvalidInput`] unless `μ` is finite and `> 0`.
    pub fn dilated(&self, mu: f64) -> Result<Self, TrailerError> {
        check_mu(mu)?;
        Self::new(mu * self.l_r, mu * self.l_t)
    }

    /// Positions of the hitch and of the trailer axle at a pose:
    /// `hitch = (x, y) − l_r (cos θ, sin θ)`,
    /// `axle = hitch − l_t (cos(θ+φ), sin(θ+φ))`.
    pub fn hitch_and_axle(&self, q: &TrailerPose) -> ([f64; 2], [f64; 2]) {
        let (s, c) = q.theta.sin_cos();
        let (st, ct) = (q.theta + q.phi).sin_cos();
        let h = [q.x - self.l_r * c, q.y - self.l_r * s];
        (h, [h[0] - self.l_t * ct, h[1] - self.l_t * st])
    }
}

pub(crate) fn check_mu(mu: f64) -> Result<(), TrailerError> {
    if !(mu.is_finite() && mu > 0.0) {
        return Err(TrailerError::InvalidInput {
            name: "mu",
            value: mu,
            reason: "a dilation factor must be finite and > 0",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_range() {
        for a in [-10.0, -PI, -1.0, 0.0, 1.0, PI, 3.5, 10.0, 1e6] {
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert!(((a - w) / (2.0 * PI)).round() * 2.0 * PI - (a - w) < 1e-9);
        }
        assert!((wrap_angle(-PI) - PI).abs() < 1e-15);
    }

    #[test]
    fn rejects_bad_lengths() {
        assert!(matches!(
            TrailerRobot::new(-1.0, 1.0),
            Err(TrailerError::InvalidLength { name: "l_r", .. })
        ));
        assert!(matches!(
            TrailerRobot::new(1.0, 0.0),
            Err(TrailerError::InvalidLength { name: "l_t", .. })
        ));
        assert!(matches!(
            TrailerRobot::new(f64::NAN, 1.0),
            Err(TrailerError::InvalidLength { name: "l_r", .. })
        ));
        assert!(matches!(
            TrailerRobot::new(1.0, f64::INFINITY),
            Err(TrailerError::InvalidLength { name: "l_t", .. })
        ));
        assert!(TrailerRobot::new(0.0, 1.0).is_ok());
    }

    #[test]
    fn deserialising_validates() {
        let r: TrailerRobot = serde_json::from_str(r#"{"l_r": 1.0, "l_t": 2.0}"#).unwrap();
        assert_eq!(r, TrailerRobot::new(1.0, 2.0).unwrap());
        assert!(serde_json::from_str::<TrailerRobot>(r#"{"l_r": 1.0, "l_t": -2.0}"#).is_err());
        let q: TrailerPose = serde_json::from_str(
            &serde_json::to_string(&TrailerPose::new(1.0, 2.0, 0.5, -0.25)).unwrap(),
        )
        .unwrap();
        assert_eq!(q, TrailerPose::new(1.0, 2.0, 0.5, -0.25));
        assert_eq!(
            format!("{:.2}", q),
            "(x = 1.00, y = 2.00, theta = 0.50, phi = -0.25)"
        );
    }

    #[test]
    fn frame_solve_matches_matrix_inverse() {
        let r = TrailerRobot::new(1.3, 2.1).unwrap();
        let q = TrailerPose::new(0.3, -0.2, 1.1, -0.7);
        let d = Vector4::new(0.1, -0.4, 0.25, 0.9);
        let l = r.frame_solve(&q, &d).unwrap();
        let back = r.frame(&q) * l;
        assert!((back - d).norm() < 1e-14);
        let det = r.frame(&q).determinant();
        assert!((det - r.frame_determinant(q.phi)).abs() < 1e-14);
    }

    #[test]
    fn singular_frame_is_an_error() {
        let r = TrailerRobot::new(2.0, 1.0).unwrap();
        let phi = (-0.5f64).acos();
        let q = TrailerPose::new(0.0, 0.0, 0.0, phi);
        assert!(matches!(
            r.frame_solve(&q, &Vector4::zeros()),
            Err(TrailerError::SingularFrame { .. })
        ));
        assert!(matches!(
            r.bracket_c(phi),
            Err(TrailerError::SingularFrame { .. })
        ));
    }
}
