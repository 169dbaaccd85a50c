//! # hitch-engel
//!
//! Shortest paths of the nilpotent sub-Riemannian problem on the Engel
//! group, solved exactly: for a target q₁ ∈ ℝ⁴ the crate returns the
//! optimal horizontal curve from 0, with its length, its initial covector,
//! its controls and a certificate of optimality.
//!
//! The control system is q' = u₁X₁(q) + u₂X₂(q), q = (x, y, z, v), with
//! X₁ = ∂x − (y/2)∂z, X₂ = ∂y + (x/2)∂z + ((x² + y²)/2)∂v, and the length
//! ℓ = ∫√(u₁² + u₂²) is minimized (the seed paper's eq. (16)–(18)). It is the
//! nilpotent approximation of a car towing a trailer: `hitch-planner` calls
//! [`solve_all`] for every step of its parking planner. The mathematics is
//! in `docs/math/engel.md` of the repository.
//!
//! Scope: the group ([`group`]), the exponential map and its Jacobian
//! ([`exp_map`], [`exp_map_jacobian`]), the cut time ([`cut_time`]) and the
//! inverse problem ([`solve`](fn@solve), [`solve_all`], [`Solver`]). Not here: the
//! trailer model (`hitch-trailer`), planning (`hitch-planner`).
//!
//! ## Example
//! ```
//! use hitch_engel::{Covector, StageId, cut_time, exp_map, solve};
//!
//! // Forward: an oscillating geodesic (class C1), inside its cut time.
//! let lambda = Covector::new(0.4, 0.9, 1.0);
//! assert!(cut_time(lambda) > 2.0);
//! let q = exp_map(lambda, 2.0).unwrap();
//!
//! // Inverse: the optimal geodesic back to q has the same length.
//! let g = solve(q).unwrap();
//! assert!((g.length() - 2.0).abs() < 1e-9);
//! let c = g.certificate();
//! assert!(c.residual < 1e-10 && c.t_over_tcut <= 1.0 + 1e-9);
//! assert_ne!(c.stage, StageId::Origin);
//! let (u1, u2) = g.controls_at(1.0);
//! assert!((u1 * u1 + u2 * u2 - 1.0).abs() < 1e-12);
//! ```
//!
//! ## Conventions
//! * **Curves** start at the identity 0 (the problem is left-invariant:
//!   the curve from a to b is a·(the curve from 0 to a⁻¹b), see
//!   [`group::product`]) and are parametrized by arc length, so the length
//!   is the time.
//! * **Covector** λ = (θ, c, α) ([`Covector`]): h₁ = −sin θ, h₂ = cos θ,
//!   h₃ = c, h₄ = α on the level H = ½. The pendulum is θ' = c,
//!   c' = −α sin θ, the controls are **u₁ = −sin θ_t, u₂ = cos θ_t**.
//!   The initial covectors of the solver's answers have θ ∈ (−π, π].
//! * **Classes** C1 … C7 ([`Class`]): oscillation, rotation, separatrix,
//!   stable and unstable equilibrium, α = 0 circles, rest. α < 0 is the
//!   image of α > 0 under ψ(x, y, z, v) = (−x, −y, z, −v).
//! * **Elliptic functions** take the parameter m = k²; the complementary
//!   m_c is computed from the pendulum state, never as 1 − k².
//! * **Weights** of (x, y, z, v) are (1, 1, 2, 3): the dilation
//!   δ_r(x, y, z, v) = (rx, ry, r²z, r³v) scales lengths by r. End points
//!   are compared by the scaled error max_i |Δq_i| / N(q)^{w_i}, N the
//!   homogeneous norm ([`group::homogeneous_norm`]).
//! * **Cut time** ([`cut_time`]): a geodesic is optimal exactly on
//!   [0, t_cut]; t_cut is the first Maxwell time of the reflections
//!   ε₁, ε₂ (C1: 2 min(2K, p_z(k))/σ; C2: 2kK/σ; C6: 2π/|c|; +∞ otherwise).
//!
//! ## What an answer promises
//! Every [`Geodesic`] returned satisfies its [`Certificate`]: scaled
//! residual ≤ [`prec::SOLVE_RESIDUAL`], length ≤ t_cut (to
//! [`prec::CUT_SLACK`], or by the better-conditioned elliptic-coordinate
//! test next to the figure-eight points), and a converged length (a Newton
//! step at the answer changes it by ≤ [`prec::LENGTH_CONVERGED`]
//! relatively). A target the solver cannot certify is an
//! [`EngelError::NoConvergence`], never a wrong geodesic. [`solve_all`]
//! returns every minimizer at the Maxwell points on x = 0 and z = 0 (where
//! |x|, |z| ≤ [`prec::MAXWELL_ZERO`] after normalization) and one member
//! of the figure-eight continuum at (0, 0, 0, v). Results do not depend
//! on the number of threads.
//!
//! ## The solver
//! [`solve`](fn@solve) normalizes the target by the dilation, reduces it by the
//! isometries to x ≥ 0, z ≥ 0, and runs the stages of [`STAGES`] in order
//! (table starts, phase shootings next to the figure-eight points, charts
//! next to the separatrix and the abnormal lines, wider parallel
//! searches); [`Certificate::stage`] records the one that answered.
//! [`STAGES`], in order (d₈ = max(\|x̂\|, \|ŷ\|, \|ẑ\|^½) is the distance of the
//! normalized, reduced target from the figure-eight points, ε its
//! distance from the abnormal lines):
//!
//! | name | what it does |
//! |---|---|
//! | `origin` | the target 0: the constant curve, length 0 |
//! | `figure-eight` | targets (0, 0, 0, v): the figure-eight family k = k₀ in closed form, phase 0 |
//! | `eight-shooting` | next to the figure-eight points (d₈ < 0.3): phase shootings in the elliptic chart |
//! | `nearest-starts` | Levenberg–Marquardt in the covector chart from the 8 nearest table starts |
//! | `segment-continuation` | continuation from the straight segment with the target's (x, y) to the target |
//! | `eight-shooting-wide` | the phase shootings farther from the figure-eight points (d₈ in [0.3, 0.6)) |
//! | `stuck-continuation` | continuation from the end point of the best stuck start to the target |
//! | `line-shooting` | near the abnormal lines: one-dimensional shooting in α̂ in the midpoint chart |
//! | `line-starts` | very near the abnormal lines (ε < 0.05): linearized starts, blown-up Levenberg–Marquardt |
//! | `glued-chart` | near the abnormal lines: two half-solitons and a straight run (the glued chart) |
//! | `elliptic-chart` | search in the elliptic chart (ln m_c, τ, p, ln σ) from the elliptic table |
//! | `midpoint-continuation` | near the abnormal lines: midpoint-chart continuation from both tables |
//! | `elliptic-wide` | near the abnormal lines: the elliptic chart with the plain metric and more entries |
//! | `wide-rings` | continuation from rings of table starts of radius 1, 2, 4, 8, in parallel |
//! | `scale-continuation` | near the abnormal lines: continuation in the blow-up scale from a far member |
//!
//! The precomputed tables of starts live in a [`Solver`]: the free functions
//! use [`Solver::global`], built on first use (safe from inside rayon
//! jobs); [`Solver::new`] builds a separate one. [`Geodesic::point_at`]
//! and [`Geodesic::controls_at`] evaluate the answer from its midpoint
//! state (or, for arcs lingering next to the separatrix, from the chart it
//! was solved in), which keeps long arcs accurate.
//!
//! ## Where next
//! * `examples/solve_target.rs` and `examples/maxwell_points.rs`;
//! * `docs/math/engel.md` for the formulas (exponential map, cut time,
//!   Maxwell strata, the charts of the solver);
//! * `crates/engel/RESULTS.md` for measured accuracy, success rates and
//!   timings, with the commands that reproduce them (`hitch-probe engel …`,
//!   `cargo bench --bench engel`);
//! * `hitch-planner`, which turns these geodesics into trailer manoeuvres.

mod covector;
mod cut;
mod dual;
mod error;
mod exp;
pub mod group;
pub mod prec;
mod solve;

pub use covector::{Covector, controls, pendulum_state};
pub use cut::{cut_time, k0, p1_of_mc};
pub use error::EngelError;
pub use exp::{Class, classify, exp_map, exp_map_jacobian};
pub use group::{Point, Symmetry};
pub use solve::{
    Certificate, Geodesic, Multiplicity, STAGES, SolveOptions, Solver, Stage, StageId, solve,
    solve_all, solve_all_with, solve_with,
};
