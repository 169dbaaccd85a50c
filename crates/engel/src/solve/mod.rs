//! The inverse problem: the optimal geodesic from 0 to a target q₁
//! (`docs/math/engel.md#the-inverse-problem`).
//!
//! ## How a target is solved
//! 1. **Normalize** by the dilation: L = N(q₁) (the homogeneous norm of
//!    [`crate::group::homogeneous_norm`]), q̂ = δ_{1/L} q₁ with N(q̂) = 1.
//! 2. **Reduce** by the isometries ε₃ and ψ to x̂ ≥ 0, ẑ ≥ 0.
//! 3. **Unknowns** w = (θ, ĉ, α̂, T): the covector of the unit-time map
//!    G(θ, ĉ, α̂) = Exp(θ, ĉ, α̂, 1) and the length T, with
//!    Exp(θ, ĉ/T, α̂/T², T) = δ_T G(θ, ĉ, α̂). This chart is analytic across
//!    all the classes C1–C7, so Newton never switches between the
//!    elliptic charts of C1 and C2 at the separatrix or at α = 0.
//! 4. **Stages**: the stages of [`STAGES`] run in order until one returns an
//!    accepted answer; the answer's [`Certificate::stage`] names it.
//! 5. **Accept** a candidate when its scaled residual is ≤
//!    [`prec::SOLVE_RESIDUAL`], T ≤ t_cut(λ)(1 + [`prec::CUT_SLACK`]) — or,
//!    in C1, p ≤ 2K(1 + CUT_SLACK) and f_z(p) ≥ −tol with tol the rounding
//!    bound of f_z (`cut::c1_within_cut`), which stays well-conditioned
//!    next to the figure-eight points where t_cut(λ) does not
//!    (`docs/math/engel.md#cut-time`) — and its length has converged: the
//!    T-component of a Newton step at the answer is ≤
//!    [`prec::LENGTH_CONVERGED`]·ℓ. A geodesic is optimal exactly up to its
//!    cut time, so an accepted candidate is a minimizer; off the cut locus
//!    the unique one.
//! 6. **Maxwell partners**: targets with x̂ = 0 or ẑ = 0 (to
//!    [`prec::MAXWELL_ZERO`]) get the ε₂ / ε₁ (and ε₃) images of the answer,
//!    which [`solve_all`] returns when they reach the target and differ
//!    from it (`docs/math/engel.md#maxwell-strata`).
//!
//! ## The stages
//! [`STAGES`], in the order they are tried; the crate docs show the list.
//!
//! The charts behind them: the table of starts (≈ 2·10⁵ geodesics of the
//! optimal domain bucketed by their normalized end points), the elliptic
//! chart (ln m_c, τ, p, ln σ), the midpoint chart of module `line` (the
//! pendulum state at ℓ/2, regular for arcs lingering at the unstable
//! equilibrium), the phase shootings of module `fig8`, and the glued
//! chart of module `glued` (`docs/math/engel.md#the-glued-chart`).
//! The parallel stage sorts its results by (length, start index), never
//! by arrival, so the answer is the same on any number of threads.

mod accept;
mod answer;
mod continuation;
mod elliptic;
mod fig8;
mod geodesic;
mod glued;
mod line;
mod near_line;
mod newton;
mod normal;
mod options;
mod scale;
mod search;
mod solver;
mod stage;
mod table;
mod tables;

pub use geodesic::{Certificate, Geodesic, Multiplicity};
pub use options::SolveOptions;
pub use solver::Solver;
pub use stage::{STAGES, Stage, StageId};

use crate::EngelError;
use crate::group::Point;
#[cfg(doc)]
use crate::prec;

/// The optimal geodesic from 0 to `target` (the shortest one; on the cut
/// locus one of the minimizers — use [`solve_all`] for all of them).
///
/// Errors: non-finite target ([`EngelError::NonFiniteTarget`]), a target
/// whose scale overflows ([`EngelError::Scale`]), or no convergence
/// ([`EngelError::NoConvergence`], not observed in the tests).
///
/// ```
/// let g = hitch_engel::solve([0.3, 1.0, 0.2, 0.1]).unwrap();
/// assert!(g.certificate().residual < 1e-12);
/// let q = g.point_at(g.length());
/// assert!((q[2] - 0.2).abs() < 1e-12);
/// ```
pub fn solve(target: Point) -> Result<Geodesic, EngelError> {
    solve_with(target, &SolveOptions::default())
}

/// [`solve`] with options.
pub fn solve_with(target: Point, opts: &SolveOptions) -> Result<Geodesic, EngelError> {
    Solver::global().solve_with(target, opts)
}

/// All optimal geodesics from 0 to `target`: one off the cut locus, two (or
/// four) at Maxwell points of ε₁/ε₂ (x = 0 or z = 0 with distinct images),
/// one representative of the figure-eight continuum at (0, 0, 0, v). Sorted
/// by length, then by covector.
///
/// Safe to call from inside rayon jobs, also the first call (the start
/// tables are built on plain threads):
/// ```
/// use rayon::prelude::*;
/// let lens: Vec<f64> = (1..5)
///     .into_par_iter()
///     .map(|i| hitch_engel::solve_all([0.2 * i as f64, 0.5, 0.1, 0.05]).unwrap()[0].length())
///     .collect();
/// assert!(lens.iter().all(|l| *l > 0.0));
/// ```
pub fn solve_all(target: Point) -> Result<Vec<Geodesic>, EngelError> {
    solve_all_with(target, &SolveOptions::default())
}

/// [`solve_all`] with options.
pub fn solve_all_with(target: Point, opts: &SolveOptions) -> Result<Vec<Geodesic>, EngelError> {
    Solver::global().solve_all_with(target, opts)
}
