//! # hitch-se2: the differential-drive robot and Euler elasticae
//!
//! Two optimal control problems for the kinematic model of sections 1.3–1.4
//! of the seed paper (Ardentov et al.), `ẋ = u₁ cos θ, ẏ = u₁ sin θ, θ̇ = u₂`,
//! from `(0, 0, 0)`:
//!
//! | problem | controls | cost | module |
//! |---|---|---|---|
//! | sub-Riemannian problem on SE(2) (Sachkov 2010–2011) | `(u₁, u₂) ∈ ℝ²` | length `∫√(u₁² + α²u₂²)` | [`se2`]: [`se2::exp_map`], [`se2::cut_time`], [`se2::solve`] |
//! | Euler's elastic problem (Sachkov, Ardentov 2008–2018) | `u₁ = 1`, length L fixed | energy `∫₀ᴸ u₂²` | [`elastica`]: [`elastica::solve`], [`elastica::Elastica`] |
//!
//! Every extremal is written in closed form in Jacobi functions
//! ([`hitch_elliptic`]); the inverse problems are solved by a seed table plus
//! Levenberg–Marquardt in elliptic coordinates and the candidates of every
//! class and domain are compared. Non-goals: obstacles, start poses other
//! than the origin (translate and rotate the goal into the start frame).
//!
//! ## Conventions (stated once, used everywhere)
//! * Parameter `m = k²`, complementary `m_c = 1 − m` formed directly from the
//!   covector (never `1 − k·k`); the Newton coordinate of the modulus is the
//!   logit `w = ln(m/m_c)`, so `k → 0` and the separatrix `k → 1` are both at
//!   finite, well-scaled distance.
//! * SE(2) frame `X₁ = cos θ ∂x + sin θ ∂y`, `X₂ = ∂θ`,
//!   **`X₃ = [X₁, X₂] = sin θ ∂x − cos θ ∂y`** (the opposite sign flips `c`);
//!   `hᵢ = ⟨λ, Xᵢ⟩`, `u₁ = h₁`, `u₂ = h₂` on `H = ½`.
//! * **Double cover**: the SE(2) pendulum angle `γ ∈ ℝ/4πℤ` with
//!   `h₁ = sin(γ/2)`, `h₂ = −cos(γ/2)`, `h₃ = c/2`; the oscillation class C1
//!   has two wells (`s₁ = sign cos(γ/2)`, the direction of rotation
//!   `θ̇ = −s₁ dn φ`). Positions come from the Noether integrals
//!   `x + iy = (∫₀ᵗh₁² − i(h₂(0) − h₂(t)))/(h₁(0) + i h₃(0))`, with
//!   `∫sn²` through Carlson's R_D and `Δdn = m(sn₀² − snₜ²)/(dn₀ + dnₜ)` (no
//!   cancellation as k → 0).
//! * **Weight α** by the dilation of the plane: `d_α(x, y, θ) = α·d₁(x/α, y/α, θ)`.
//! * **Energy** of the elastica is `∫u²` **without** the factor ½ of
//!   Sachkov's papers; under dilation `J_L(q) = J₁(q/L)/L`. The elastica
//!   pendulum is `γ = θ − β` on the circle (no double cover).
//! * Angles in radians; end poses have `θ ∈ (−π, π]` ([`wrap_pi`]), sampled
//!   poses keep θ continuous.
//! * Poses are [`hitch_core::Pose`] (re-exported as [`Pose`]); the solvers
//!   compare end points by [`max_distance`] (max norm, θ mod 2π).
//! * Tolerances by name in [`prec`]. Bad input is an [`Error`]; no input
//!   panics.
//!
//! ## Example
//! ```
//! use hitch_se2::{Pose, elastica, max_distance, se2};
//!
//! // Sideways by one unit: on the cut locus, two minimisers of length 3.3404.
//! let sol = se2::solve(Pose::new(0.0, 1.0, 0.0), 1.0)?;
//! assert!((sol.distance() - 3.340383019).abs() < 1e-8);
//! assert_eq!(sol.minimizers().len(), 2);
//! let g = &sol.minimizers()[0];
//! assert!(max_distance(g.end(), Pose::new(0.0, 1.0, 0.0)) < 1e-9);
//! assert_eq!(g.cusps().len(), 2); // C2 minimisers can have two cusps
//!
//! // The closed circle of length 1 is an optimal elastica (two of them),
//! // found in closed form.
//! let el = elastica::solve(Pose::new(0.0, 0.0, 0.0), 1.0)?;
//! assert!((el.energy() - 4.0 * std::f64::consts::PI.powi(2)).abs() < 1e-8);
//! assert_eq!(el.stage(), elastica::Stage::Circle);
//! # Ok::<(), hitch_se2::Error>(())
//! ```
//!
//! ## Algorithms and where the formulas live
//! The mathematics, in the repository: `docs/math/se2-elastica.md`.
//! * [`se2::exp_map`]: the closed forms per class (C1 oscillation, C2
//!   rotation, C3 separatrix, C4 rotation in place, C5 line;
//!   `docs/math/se2-elastica.md#13-extremals-in-jacobi-functions`).
//! * [`se2::cut_time`]: 2K (C1), 2k·p₁(k) (C2, p₁ ∈ (K, 2K) the root of
//!   `cn p (E(p) − p) − dn p sn p`, **not** 2kK), ∞ (C3, C5), π (C4)
//!   (`#14-cut-time`).
//! * [`se2::solve`] ([`se2::Solver`]): every geodesic is optimal up to its
//!   cut time, so a solution of `Exp(λ, t) = q₁` with `t ≤ t_cut` is a
//!   minimiser; the stages of [`se2::STAGES`] seed the four domains
//!   {C1, C2} × {±} from a table, refine by damped Newton, keep the least
//!   `t`, and search the Maxwell partners of a candidate at its cut time
//!   (all minimisers are reported; `#18-the-inverse-problem`).
//! * [`elastica::solve`] ([`elastica::Solver`]): all extremals of the three
//!   domains C1, C2± and circles with `L ≤ t₁^MAX` (the Maxwell bound,
//!   `#23-the-maxwell-bound`), found by the stages of [`elastica::STAGES`]
//!   (a seed table per quarter-period sheet, mirror and Maxwell partners,
//!   near the reachable boundary asymptotic bend–straight–bend seeds, the
//!   glued-separatrix limit and a ray continuation), the unstable ones
//!   dropped (conjugate-point test), the least energy kept: there is no
//!   closed-form cut time (`#24-optimality`).
//!
//! Each solution records the stage that found each optimum
//! ([`se2::Se2Solution::stages`], [`elastica::ElasticaSolution::stages`]).
//! The free functions use one shared solver per problem, built on first use
//! (about 30 ms, without rayon, so a first call may come from a rayon job);
//! call [`se2::warm_up`] / [`elastica::warm_up`] to build it earlier, or
//! hold your own [`se2::Solver::new`].
//!
//! ## Accuracy, success rate and speed
//! Every returned path, integrated forward, ends within
//! [`prec::TEST_END_TOL`] of its target; the solvers agree with independent
//! multi-start searches (no cut time, no tables) on every target tested,
//! and the seeded sweeps have no failures. The measured tables, with the
//! commands that produce them, are in `crates/se2/RESULTS.md`.
//!
//! ## Where to go next
//! * `examples/optimal.rs` (`cargo run --release -p hitch-se2 --example
//!   optimal`);
//! * [`svg`] to draw the paths; `hitch se2` and `hitch elastica` on the
//!   command line;
//! * `hitch-elliptic` for the functions the extremals are written in;
//!   `hitch-car` for the car with a bounded turning radius.
#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > 0.0)` rejects NaN on purpose

pub mod elastica;
mod error;
mod homotopy;
mod lm3;
mod pose;
pub mod prec;
mod root;
pub mod se2;
pub mod svg;

pub use error::Error;
pub use pose::{Pose, max_distance, wrap_pi};
