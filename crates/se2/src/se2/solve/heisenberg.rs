//! The Heisenberg (nilpotent) seed of targets near the origin.

use crate::Pose;
use std::f64::consts::PI;

/// Targets with max(|x|, |y|, |θ|) below this also get the Heisenberg seed.
pub(super) const HEIS_RADIUS: f64 = 1.0;

/// Heisenberg (nilpotent) approximation of SE(2) at the origin: with
/// sin θ ≈ θ, cos θ ≈ 1 the system is ẋ = u₁, θ̇ = u₂, ẏ = θu₁ and its
/// geodesics are circles in the (x, θ) plane: (u₁, u₂) = (cos(φ + ct),
/// sin(φ + ct)), z = x + iθ = e^{iφ}(e^{ict} − 1)/(ic), while
/// Y = x₁θ₁/2 − y₁ = ½∫(x dθ − θ dx) = (τ − sin τ)/(2c²) (τ = ct, the
/// signed area between the arc and its chord). With ℓ = |z₁| = 2 sin(τ/2)/c,
/// F(τ) = (τ − sin τ)/(8 sin²(τ/2)) = Y/ℓ² is odd and increasing on (−2π, 2π),
/// so τ is found by bisection; then c = 2 sin(τ/2)/ℓ, t = τ/c,
/// φ = arg z₁ − τ/2 and the SE(2) covector seed is (h₁, h₂, h₃) = (cos φ,
/// sin φ, c) (ḣ₁ = −h₂h₃, ḣ₂ = h₁h₃: (h₁, h₂) turns at the rate h₃).
/// Exact in the limit of small targets (x ~ θ ~ ε, y ~ ε²).
pub(super) fn heisenberg_seed(target: Pose) -> Option<([f64; 3], f64)> {
    let (x, y, th) = (target.x, target.y, target.theta);
    let l = x.hypot(th);
    if !(l > 0.0) {
        return None;
    }
    let big_y = 0.5 * x * th - y;
    let goal = big_y / (l * l);
    let f = |tau: f64| {
        if tau.abs() < 1e-4 {
            // (τ − sin τ)/(8 sin²(τ/2)) = τ/12 + O(τ³).
            tau / 12.0
        } else {
            (tau - tau.sin()) / (8.0 * (0.5 * tau).sin().powi(2))
        }
    };
    let (mut lo, mut hi) = (-2.0 * PI * (1.0 - 1e-9), 2.0 * PI * (1.0 - 1e-9));
    if !(goal > f(lo) && goal < f(hi)) {
        return None;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < goal {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let tau = 0.5 * (lo + hi);
    let (c, t) = if tau.abs() < 1e-12 {
        (0.0, l)
    } else {
        let c = 2.0 * (0.5 * tau).sin() / l;
        (c, tau / c)
    };
    let phi = th.atan2(x) - 0.5 * tau;
    Some(([phi.cos(), phi.sin(), c], t))
}
