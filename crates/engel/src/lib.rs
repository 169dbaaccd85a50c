//! # hitch-engel
//!
//! The nilpotent sub-Riemannian problem on the Engel group, solved exactly:
//! q' = u₁X₁(q) + u₂X₂(q), q = (x, y, z, v) ∈ ℝ⁴, q(0) = 0, q(ℓ) = q₁,
//! length ℓ = ∫√(u₁² + u₂²) → min, with
//! X₁ = ∂x − (y/2)∂z, X₂ = ∂y + (x/2)∂z + ((x² + y²)/2)∂v
//! (seed paper §4.2, eq. (syse)–(vfe)). It is the nilpotent approximation of
//! the robot with a trailer; the planner calls it for every step.
//!
//! Scope: the group ([`group`]), the exponential map with its Jacobian
//! ([`exp_map`], [`exp_map_jacobian`]), the cut time ([`cut_time`]) and the
//! inverse problem ([`solve`], [`solve_all`]). Non-goals: the trailer itself
//! (`hitch-trailer`), planning (`hitch-planner`).
//!
//! ## Conventions
//! * **Covector** λ = (θ, c, α) on H = ½ at 0: h₁ = −sin θ, h₂ = cos θ,
//!   h₃ = c, h₄ = α ([`Covector`]). The pendulum is θ' = c, c' = −α sin θ
//!   (θ'' = −α sin θ), energy E = c²/2 − α cos θ; the unit-speed controls are
//!   **u₁ = −sin θ_t, u₂ = cos θ_t**; x_t = (c_t − c₀)/α.
//! * **Classes** ([`Class`], digest §2.1): C1 oscillation (|E| < |α|), C2
//!   rotation (E > |α|), C3 separatrix, C4/C5 stable/unstable equilibrium,
//!   C6 α = 0 with c ≠ 0 (circles), C7 rest (lines). α < 0 is ψ of α > 0:
//!   Exp(θ, c, α, t) = ψ(Exp(θ − π, c, −α, t)), ψ(x, y, z, v) = (−x, −y, z, −v).
//! * **Elliptic functions** take the parameter m = k²; the complementary
//!   m_c is computed from the pendulum state without cancellation,
//!   m_c = cos²(θ/2) − c²/(4|α|) (C1; C2 divides by sin²(θ/2) + c²/(4|α|)),
//!   never as 1 − k². With σ = √|α|: C1 u = u₀ + σt, sin(θ/2) = k sn u,
//!   cos(θ/2) = dn u, c = 2kσ cn u; C2 w = w₀ + σt/k, sin(θ/2) = s sn w,
//!   cos(θ/2) = cn w, c = 2sσ dn w/k (s = sign c).
//! * **Weights** of (x, y, z, v) are (1, 1, 2, 3): the dilation
//!   δ_r(x, y, z, v) = (rx, ry, r²z, r³v) maps geodesics of length ℓ to length
//!   rℓ, Exp(θ, c/r, α/r², rt) = δ_r Exp(θ, c, α, t). Errors of end points are
//!   measured as max_i |Δq_i| / s^{w_i} at the scale s (the length, or the
//!   homogeneous norm N(q) = (x⁴ + y⁴ + z² + |v|^{4/3})^{1/4}).
//! * **Cut time** (digest §7; Ardentov–Sachkov 2015: the first Maxwell time
//!   of the discrete symmetries): C1 2 min(2K, p_z(k))/σ with p_z the root
//!   of sn p dn p − (2E(p) − p) cn p in (K, 3K) (so 4K/σ for k ≤ k₀ =
//!   0.9089085575…, the root of 2E = K); C2 2kK/σ; C6 2π/|c|; +∞ in C3, C4,
//!   C5, C7. A geodesic is optimal exactly on [0, t_cut].
//!
//! ## Example
//! ```
//! use hitch_engel::{Covector, cut_time, exp_map, solve};
//!
//! // Forward: an oscillating geodesic (C1), well inside its cut time.
//! let lambda = Covector::new(0.4, 0.9, 1.0);
//! assert!(cut_time(lambda) > 2.0);
//! let q = exp_map(lambda, 2.0).unwrap();
//!
//! // Inverse: the optimal geodesic back to q has the same length.
//! let g = solve(q).unwrap();
//! assert!((g.length() - 2.0).abs() < 1e-9);
//! assert!(g.certificate().residual < 1e-10 && g.certificate().t_over_tcut <= 1.0 + 1e-9);
//! let (u1, u2) = g.controls_at(1.0);
//! assert!((u1 * u1 + u2 * u2 - 1.0).abs() < 1e-12);
//! ```
//!
//! ## Algorithms
//! * Exp: closed forms of digest §4 per class, rewritten without 1/k²
//!   (∫sn² through Carlson's R_D); short arcs (σt < 0.3, C2 with k < 0.3, C6
//!   with |ct| < 1), where the closed forms cancel catastrophically (digest
//!   §4.2), by the exact Taylor series of the full system composed by the
//!   group law (order 24, sub-steps σh ≤ ¼, |c|h ≤ 1.2) — see [`exp_map`].
//!   Derivatives by forward-mode dual numbers through the same code.
//! * Inverse: dilation to N(q) = 1, reduction by ε₃ and ψ to x ≥ 0, z ≥ 0,
//!   Levenberg–Marquardt with the analytic Jacobian in the normalized chart
//!   (θ, ĉ = cℓ, α̂ = αℓ², ℓ) from a lazily built table of starts, then (if
//!   needed) continuation from the point a stuck start reaches, a blown-up
//!   residual near the abnormal lines, the elliptic chart (ln m_c, τ, p,
//!   ln σ) near the separatrix (with the same continuation), and
//!   continuation from wider
//!   rings of starts in parallel (rayon; deterministic choice by (length,
//!   index)). Accepted: scaled residual ≤ 1e-10 and ℓ ≤ t_cut(λ)(1 + 1e-9).
//!   Maxwell partners by ε₁ (z = 0) / ε₂ (x = 0); the figure-eight continuum
//!   at (0, 0, 0, v) in closed form.
//!
//! ## Accuracy and speed (measured; commands below)
//! All figures from this machine (2 shared cores, release build).
//!
//! | check | result | command |
//! |---|---|---|
//! | Exp vs RK4 of the full 8-dim Hamiltonian system (scaled error) | C1 ≤ 1.7e-13, C2 ≤ 8.9e-14, C3 ≤ 3.7e-16, C4/C5/C7 ≤ 1.6e-16, C6 ≤ 1.9e-16 (k from 1e-6 to 1 − 1e-6, σt from 1e-4 to 9; near the separatrix 1 − k down to 1e-12) | `cargo test -p hitch-engel --release --test main exp_ode -- --nocapture` |
//! | Jacobian vs central differences | worst relative difference 5.6e-7 (300 covectors; the difference is the FD error) | same |
//! | round trips solve(Exp(λ, t)), t < t_cut, 2 200 seeded covectors (5 regions: generic, 1 − k ∈ [1e-9, 1e-2], k ∈ [1e-6, 1e-2], t/t_cut ∈ [0.99, 0.99999], x z = 0; σ ∈ [1e-3, 1e3]) | **2 150 / 2 200 (97.7 %)**; every solved case has length error ≤ 7.7e-10 (relative) and its controls, integrated independently by RK4, reach the target within 1.0e-11. Away from the abnormal lines: 1 052 / 1 053 (99.9 %; the miss is next to the figure-eight point at t/t_cut = 0.99998); within ε < 0.3 of them: 1 098 / 1 147 (95.7 %) | `cargo test -p hitch-engel --release --test main round_trips -- --nocapture` |
//! | Maxwell points (C1 ε₂ k = 0.5, 0.8, 0.9; C1 ε₁ k = 0.92, 0.95, 0.99; C2 k = 0.3, 0.8; C6) | `solve_all` returns 2 minimizers of equal length (= t_cut to 1e-9), both reach the target, max separation 0.15–0.57 | `… --test main maxwell -- --nocapture` |
//! | brute force (plain LM, forward differences, 60 random covectors per target, no table, no symmetry, no cut filter) on 20 random targets in [−1, 1]⁴ | 476 geodesics found, 407 equal to the solver's, **none shorter** | `… --test main optimality -- --nocapture` |
//! | random targets in [−2, 2]⁴ (seed 7), single thread | **3 000 / 3 000 solved**; worst certificate residual 1.1e-12; median 18 µs, p90 43 µs, p99 0.62 ms (load ≈ 5 on the 2 shared cores; 0.6–2 ms between runs at load 4–8) (the tail is ≈ 1 % of targets solved by the elliptic chart or by continuation at ≈ 1 ms, plus preemption); max 0.16 s; tables built once in 0.2 s | `cargo run --release -p hitch-engel --example percentiles -- 3000` |
//! | criterion, 1 024 of the same targets, cycled | mean 83.5 µs per solve (95 % CI 75.7–92.4 µs): the mean carries the ≈ 1 % slow tail; the median is the figure above | `cargo bench --bench engel -- --warm-up-time 1 --measurement-time 5` |
//!
//! **Known limitation (not 100 %).** Two kinds of targets still fail:
//! (1) targets near the abnormal lines (0, ±T, 0, ±T³/6) — the X₂ lines
//! where the exponential map degenerates; the optimal geodesics there are
//! near-separatrix arcs lingering at the top of the pendulum or small
//! oscillations about it, the inverse is ill-conditioned in every chart used
//! here, and the length is sensitive (residual 1e-9 ↔ length error 1e-5);
//! (2) targets next to the figure-eight point (0, 0, 0, v) at t ≈ t_cut
//! (conjugate and cut times coincide at k = k₀). A failure is reported as
//! [`EngelError::NoConvergence`], never as a wrong geodesic: an accepted
//! answer always satisfies the residual and cut-time certificate.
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
    Certificate, Geodesic, Multiplicity, SolveOptions, solve, solve_all, solve_all_with, solve_with,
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
