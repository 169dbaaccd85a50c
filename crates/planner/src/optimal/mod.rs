//! Optimal refinement: shooting on the normal Hamiltonian system of the
//! true trailer sub-Riemannian problem, started from a nilpotent/exact
//! plan.
//!
//! With `h_i = ⟨p, X_i(q)⟩`, `H = ½(h₁² + h₂²)` and the time normalized to
//! `[0, 1]` (then `|h| ≡ L`, the length), a normal extremal solves
//!
//! ```text
//! q̇ = h₁X₁ + h₂X₂,     ṗ = −(h₁ DX₁ᵀ + h₂ DX₂ᵀ) p,     u = (h₁, h₂).
//! ```
//!
//! The unknown is `p(0) ∈ R⁴`; the equations `q(1) = q₁` (4). The initial
//! covector is read off the first piece of a plan: `h₁, h₂` from `u(0)`,
//! `h₃ = ⟨p, X₃⟩` from the turning rate of `u` and `h₄` from its second
//! derivative (both signs tried, since only `|h₃|`-consistent data are
//! certain), then `p = Γ(q₀)⁻ᵀ h`. The shooting runs on a fixed-step RK4
//! model with finite-difference Jacobians; the result is verified by the
//! adaptive simulator applied to the interpolated controls (4-point
//! Lagrange on the RK4 nodes) and corrected by chord steps.
//!
//! The result is a normal extremal (a geodesic candidate: locally optimal
//! when short enough; its global optimality is not certified).
//!
//! The shooting loops run on `hitch_core::lm::damped`: single shooting is
//! a `SingleShooting` problem (Levenberg–Marquardt steps capped at
//! max-norm 1, starts that do not approach the goal after 10 and 20
//! iterations abandoned), multiple shooting a `MultipleShooting` problem
//! (the square Newton step, LU of `J`, with backtracking, then damped
//! steps). Both keep their own `λ` (divided by 10 on acceptance) and
//! number their trials through the schedule. See
//! `docs/math/trailer.md#optimal-refinement`.

mod covectors;
mod direct;
mod shooting;

use crate::PlannerError;
use crate::query::Plan;
use hitch_core::Deadline;

pub use crate::extremal::{Extremal, endpoint};
pub use direct::{Direct, direct_covector};
pub use shooting::multiple_shooting;

use covectors::covector_starts;
use shooting::finish_shooting;

/// Plans ending within this end error of the goal seed the direct method.
pub(crate) const DIRECT_START_ERROR: f64 = 1e-3;

/// Shoot a normal extremal from `plan` (module doc): the direct method
/// started from its controls, and the covectors read off its first piece.
///
/// # Errors
/// Simulation failures; [`PlannerError::Unreached`] when no start
/// converges.
pub fn refine_optimal(plan: &Plan) -> Result<Extremal, PlannerError> {
    refine_optimal_from(std::slice::from_ref(plan))
}

/// [`refine_optimal`] from several plans of the same query: every plan
/// that ends within `DIRECT_START_ERROR` of the goal seeds the direct
/// method ([`direct_covector`]), every plan seeds the covectors of its first
/// piece; all shooting runs go through the crate's pool and the cheapest
/// converged extremal wins (ties by start index), so the result does not
/// depend on the number of threads.
///
/// # Errors
/// As [`refine_optimal`]; an empty list.
pub fn refine_optimal_from(plans: &[Plan]) -> Result<Extremal, PlannerError> {
    refine_optimal_until(plans, Deadline::none())
}

/// [`refine_optimal_from`] under a deadline: checked before every direct
/// solve, shooting iteration and verification step. Once it has passed the
/// result is [`PlannerError::TimeLimit`] (never an extremal chosen among
/// the runs the clock let finish), and a deadline passed on entry does no
/// work at all.
///
/// # Errors
/// As [`refine_optimal_from`]; [`PlannerError::TimeLimit`] as above.
pub fn refine_optimal_until(plans: &[Plan], deadline: Deadline) -> Result<Extremal, PlannerError> {
    let first = plans.first().ok_or(PlannerError::InvalidInput {
        name: "plans",
        value: 0.0,
        reason: "no plan to start from",
    })?;
    let best_error = plans.iter().map(|p| p.error).fold(f64::INFINITY, f64::min);
    let time_limit = || PlannerError::TimeLimit { best_error };
    if deadline.expired() {
        return Err(time_limit());
    }
    let robot = first.robot;
    let (q0, q1) = (first.start, first.goal);
    // Direct-method starts first (in plan order), then the covectors.
    let direct_plans: Vec<&Plan> = plans
        .iter()
        .filter(|p| p.error <= DIRECT_START_ERROR && p.extremal.is_none())
        .collect();
    let direct = crate::par::par_map(&direct_plans, |p| {
        let d = direct::direct_covector_until(p, deadline).ok()?;
        let ms = shooting::multiple_shooting_until(&robot, &q0, &q1, &d.nodes, deadline);
        Some((d, ms))
    });
    let mut starts: Vec<[f64; 4]> = vec![];
    for (d, ms) in direct.iter().flatten() {
        if let Some(p) = ms {
            starts.push(*p);
        }
        starts.push(d.p0);
    }
    let start_cost = plans
        .iter()
        .filter(|p| p.error <= crate::prec::TARGET_ERROR)
        .map(|p| p.cost)
        .fold(f64::INFINITY, f64::min);
    for p in plans {
        if p.extremal.is_none() {
            starts.extend(covector_starts(p)?);
        }
    }
    if deadline.expired() {
        return Err(time_limit());
    }
    let mut e = match finish_shooting(&robot, &q0, &q1, &starts, deadline) {
        Err(PlannerError::TimeLimit { .. }) => return Err(time_limit()),
        r => r?,
    };
    e.start_cost = start_cost.is_finite().then_some(start_cost);
    Ok(e)
}
