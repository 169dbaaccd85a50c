//! The initial covector of a normal geodesic and its pendulum: the state
//! (θ_t, c_t) and the controls u = (−sin θ_t, cos θ_t)
//! (`docs/math/engel.md#the-pendulum`). The bottom of the crate: the group,
//! the exponential map and the solver all build on it.

use std::f64::consts::PI;

/// An initial covector λ = (θ, c, α) on the level H = ½ of T*₀M:
/// h₁ = −sin θ, h₂ = cos θ, h₃ = c, h₄ = α (so the canonical momentum at 0 is
/// p = (−sin θ, cos θ, c, α)). The pendulum is θ' = c, c' = −α sin θ and the
/// controls are u₁ = −sin θ_t, u₂ = cos θ_t.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Covector {
    /// θ, the angle of the initial velocity: (u₁, u₂)(0) = (−sin θ, cos θ).
    pub theta: f64,
    /// c = h₃(0), the initial angular velocity θ'(0).
    pub c: f64,
    /// α = h₄, the pendulum constant (a Casimir).
    pub alpha: f64,
}

impl Covector {
    /// λ = (θ, c, α).
    pub const fn new(theta: f64, c: f64, alpha: f64) -> Self {
        Self { theta, c, alpha }
    }
}

/// Wrap to (−π, π] as `a − 2π·round(a/2π)`.
///
/// Not `hitch_core::angle::wrap_pi`: for |a| > 3π that one takes an exact
/// remainder, this one rounds the product 2π·round(a/2π), so the two can
/// differ in the last bit — and every stored answer of the solver (table
/// entries, midpoint states) passes through this function. It is kept so
/// that the solver's results stay bit for bit what they are.
pub(crate) fn wrap(a: f64) -> f64 {
    let r = a - 2.0 * PI * (a / (2.0 * PI)).round();
    if r <= -PI { r + 2.0 * PI } else { r }
}

/// (θ(t), c(t)) of the pendulum θ'' = −α sin θ, θ' = c, from λ (exact, via
/// `hitch_elliptic::Pendulum`; α < 0 by θ ↦ θ + π). NaN for non-finite input.
pub fn pendulum_state(lambda: Covector, t: f64) -> (f64, f64) {
    let Covector { theta, c, alpha } = lambda;
    let (a, shift) = if alpha >= 0.0 {
        (alpha, 0.0)
    } else {
        (-alpha, PI)
    };
    let Ok(p) = hitch_elliptic::Pendulum::new(a) else {
        return (f64::NAN, f64::NAN);
    };
    match p.motion(theta + shift, c) {
        Ok(m) => {
            let (th, ct) = m.state_at(t);
            (th - shift, ct)
        }
        Err(_) => (f64::NAN, f64::NAN),
    }
}

/// The controls (u₁, u₂)(t) = (−sin θ_t, cos θ_t) of the unit-speed
/// geodesic with initial covector λ.
pub fn controls(lambda: Covector, t: f64) -> (f64, f64) {
    let (th, _) = pendulum_state(lambda, t);
    let (s, c) = th.sin_cos();
    (-s, c)
}
