//! # hitch-engel
//!
//! (module documentation: see the end of the crate work)
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]
#![allow(clippy::float_cmp)] // exact comparisons against 0 select the class branches on purpose

mod cut;
mod dual;
mod error;
mod exp;
pub mod group;
pub mod prec;
mod solve;

pub use cut::{cut_time, k0, p1_of_mc};
pub use error::EngelError;
pub use exp::{Class, classify, controls, exp_map, exp_map_jacobian, pendulum_state};
pub use group::{Point, Symmetry};
pub use solve::{
    Certificate, Geodesic, Multiplicity, SolveOptions, debug_lm, solve, solve_all, solve_all_with,
    solve_with,
};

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
