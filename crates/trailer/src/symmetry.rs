//! Symmetries of the trailer problem (paper §2, eq. (sym)).
//!
//! * **Plane motions** `g = (ψ, a, b)`: `(x, y) ↦ R(ψ)(x, y) + (a, b)`,
//!   `θ ↦ θ + ψ`, `φ ↦ φ`. They map trajectories to trajectories with the
//!   same controls and cost, so every query can start at the origin
//!   `(0, 0, 0, φ₀)` ([`reduce_query`]) and be mapped back.
//! * **Dilations** `δ_μ: (x, y, θ, φ, l_t, l_r, u₁, u₂) ↦ (μx, μy, θ, φ,
//!   μl_t, μl_r, μu₁, u₂)`. A trajectory of the robot `(l_r, l_t)` under
//!   `(u₁, u₂)` is mapped to a trajectory of `(μl_r, μl_t)` under
//!   `(μu₁, u₂)`; the sub-Riemannian length `∫√(u₁² + u₂²)` becomes, up to
//!   the factor `μ`, the weighted length `∫√(u₁'² + α² u₂'²)` with `α = μ`:
//!   `∫√((μu₁)² + μ²u₂²) = μ ∫√(u₁² + u₂²)`.

use crate::robot::check_mu;
use crate::{TrailerError, TrailerPose, TrailerRobot};

/// A rigid motion of the plane acting on poses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneMotion {
    /// Rotation angle `ψ` (rad).
    pub rotation: f64,
    /// Translation along x (applied after the rotation).
    pub dx: f64,
    /// Translation along y (applied after the rotation).
    pub dy: f64,
}

impl PlaneMotion {
    /// A validated motion.
    ///
    /// # Errors
    /// [`TrailerError::InvalidInput`] for a non-finite parameter.
    pub fn new(rotation: f64, dx: f64, dy: f64) -> Result<Self, TrailerError> {
        for (name, value) in [("rotation", rotation), ("dx", dx), ("dy", dy)] {
            if !value.is_finite() {
                return Err(TrailerError::InvalidInput {
                    name,
                    value,
                    reason: "must be finite",
                });
            }
        }
        Ok(Self { rotation, dx, dy })
    }

    /// The identity.
    pub const fn identity() -> Self {
        Self {
            rotation: 0.0,
            dx: 0.0,
            dy: 0.0,
        }
    }

    /// The motion taking `q` to `(0, 0, 0, φ)`.
    pub fn to_origin(q: &TrailerPose) -> Self {
        let (s, c) = q.theta.sin_cos();
        // R(−θ)(p − q) = R(−θ)p − R(−θ)q.
        Self {
            rotation: -q.theta,
            dx: -(c * q.x + s * q.y),
            dy: -(-s * q.x + c * q.y),
        }
    }

    /// Apply to a pose.
    pub fn apply(&self, q: &TrailerPose) -> TrailerPose {
        let (s, c) = self.rotation.sin_cos();
        TrailerPose::new(
            c * q.x - s * q.y + self.dx,
            s * q.x + c * q.y + self.dy,
            q.theta + self.rotation,
            q.phi,
        )
    }

    /// The inverse motion.
    pub fn inverse(&self) -> Self {
        let (s, c) = self.rotation.sin_cos();
        Self {
            rotation: -self.rotation,
            dx: -(c * self.dx + s * self.dy),
            dy: -(-s * self.dx + c * self.dy),
        }
    }

    /// The composition `self ∘ other` (apply `other` first).
    pub fn compose(&self, other: &PlaneMotion) -> Self {
        let (s, c) = self.rotation.sin_cos();
        Self {
            rotation: self.rotation + other.rotation,
            dx: c * other.dx - s * other.dy + self.dx,
            dy: s * other.dx + c * other.dy + self.dy,
        }
    }
}

/// Reduce a query `(q₀, q₁)` to a start at the origin: returns the motion
/// `g` with `g(q₀) = (0, 0, 0, φ₀)` and the reduced goal `g(q₁)`. Solve the
/// reduced query, then map its path back with `g.inverse()`.
pub fn reduce_query(q0: &TrailerPose, q1: &TrailerPose) -> (PlaneMotion, TrailerPose) {
    let g = PlaneMotion::to_origin(q0);
    (g, g.apply(q1))
}

/// The dilation `δ_μ` of the paper's eq. (sym).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dilation {
    mu: f64,
}

impl Dilation {
    /// `δ_μ` for `μ > 0`.
    ///
    /// # Errors
    /// [`TrailerError::InvalidInput`] unless `μ` is finite and `> 0`.
    pub fn new(mu: f64) -> Result<Self, TrailerError> {
        check_mu(mu)?;
        Ok(Self { mu })
    }
    /// The factor `μ`.
    pub fn mu(&self) -> f64 {
        self.mu
    }
    /// The inverse dilation `δ_{1/μ}`.
    pub fn inverse(&self) -> Self {
        Self { mu: 1.0 / self.mu }
    }
    /// `(x, y, θ, φ) ↦ (μx, μy, θ, φ)`.
    pub fn apply_pose(&self, q: &TrailerPose) -> TrailerPose {
        TrailerPose::new(self.mu * q.x, self.mu * q.y, q.theta, q.phi)
    }
    /// `(l_r, l_t) ↦ (μl_r, μl_t)`.
    ///
    /// # Errors
    /// [`TrailerError::InvalidLength`] if the product overflows.
    pub fn apply_robot(&self, r: &TrailerRobot) -> Result<TrailerRobot, TrailerError> {
        r.dilated(self.mu)
    }
    /// `(u₁, u₂) ↦ (μu₁, u₂)`.
    pub fn apply_controls(&self, u: (f64, f64)) -> (f64, f64) {
        (self.mu * u.0, u.1)
    }
    /// The weight `α = μ` of the induced functional `∫√(u₁² + α²u₂²)`.
    pub fn alpha(&self) -> f64 {
        self.mu
    }
}
