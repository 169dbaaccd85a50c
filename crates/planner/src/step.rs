//! One nilpotent step (paper §4): the query `(q₀, q₁)` → the Engel end point
//! `q̃₁ = chart_{q₁}(q₀)` → the optimal Engel geodesic `0 → q̃₁` → its
//! controls reversed and rotated → the true trailer system from `q₀`.

use hitch_engel::Geodesic;
use hitch_trailer::coords::{Coords, EngelChart};
use hitch_trailer::symmetry::Dilation;
use hitch_trailer::{TrailerError, TrailerPose, TrailerRobot};
use serde::{Deserialize, Serialize};

use crate::PlannerError;
use crate::piece::{Piece, piece_end, pose_error};
use crate::prec::SIM_TOL;

/// The result of one nilpotent step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// The Engel end point `q̃₁` of the (dilated) query.
    pub engel_target: [f64; 4],
    /// The piece (controls) of the step.
    pub piece: Piece,
    /// The pose `q̂₁` reached by the true system.
    pub reached: TrailerPose,
    /// `ε = |q̂₁ − q₁|` (max-norm, angles mod 2π).
    pub error: f64,
    /// `∫ √(u₁² + u₂²) dt`.
    pub cost: f64,
}

/// The frame rotation `β` of a chart, read off its control map
/// (`R(β)(1, 0) = (cos β, sin β)`).
pub(crate) fn chart_beta(chart: &EngelChart) -> f64 {
    let (c, s) = chart.trailer_controls((1.0, 0.0));
    s.atan2(c)
}

/// Map a trailer error on the singular set to [`PlannerError::Singular`].
pub(crate) fn map_singular(robot: &TrailerRobot, phi: f64, e: TrailerError) -> PlannerError {
    match e {
        TrailerError::SingularFrame { .. } => PlannerError::Singular {
            phi,
            denominator: robot.l_t() + robot.l_r() * phi.cos(),
        },
        e => PlannerError::Trailer(e),
    }
}

/// The Engel geodesics of the nilpotent problem of a query, for the robot
/// dilated by `1/μ` (the weight `α = μ` of the cost `∫√(u₁² + α²u₂²)`,
/// paper §5.1). Returns the geodesics (all minimizers, shortest first), the
/// rotation `β` of the chart and the Engel end point.
pub(crate) fn nilpotent_geodesics(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    coords: Coords,
    mu: f64,
) -> Result<(Vec<Geodesic>, f64, [f64; 4]), PlannerError> {
    let d = Dilation::new(1.0 / mu)?;
    let r = d.apply_robot(robot)?;
    let (a, b) = (d.apply_pose(q0), d.apply_pose(q1));
    let chart = EngelChart::new(&r, &b, coords).map_err(|e| map_singular(robot, q1.phi, e))?;
    let p = chart.to_engel(&a)?;
    let target = [p[0], p[1], p[2], p[3]];
    let gs = solve_near(target)?;
    Ok((gs, chart_beta(&chart), target))
}

/// Relative distance `max(|x|, |y|)/‖q‖, |z|/‖q‖²` below which
/// [`solve_near`] steers to the figure-eight point `(0, 0, 0, v)` instead.
const NEAR_LINE: f64 = 0.01;

/// Relative sizes `η` of the target perturbations of [`solve_near`].
const PERTURB: [f64; 4] = [0.01, 0.03, 0.1, 0.3];

/// The optimal Engel geodesics to `target`, or — within [`NEAR_LINE`] of
/// the figure-eight line `(0, 0, 0, v)` — the figure-eight to
/// `(0, 0, 0, v)`, or — where the Engel solver fails (no such target is
/// known) — the geodesics to the first of the perturbed targets
/// `target + η‖q‖^{w_k} e_k` (`η` in [`PERTURB`], `k = 1, 2, 3` with the
/// weights `w = (1, 1, 2)`, both signs; `‖·‖` the homogeneous norm of the
/// Engel group) that it solves.
/// The geodesic then misses the target by `O(η‖q‖)` in the homogeneous
/// norm — a start for Newton, which absorbs the offset — and its length is
/// still `O(‖q‖)`: this keeps exact steering small-time local (a tiny
/// query gets a tiny start instead of a global fallback).
///
/// The Engel solver solves the targets next to the figure-eight line too;
/// steering them to the line stays because the figure-eight is the better
/// Newton start there (without it, `tests/locality.rs`'s tiny query costs
/// more than `8‖q̃‖` for `l_r = 0.6, l_t = 2.5`) and costs ≈ 10 µs against
/// ≈ 0.1 ms for the exact solve. The perturbed retries are a fallback for
/// a target the Engel solver fails on (none is known).
///
/// # Errors
/// The solver's error on the unperturbed target when every perturbation
/// fails too.
pub(crate) fn solve_near(target: [f64; 4]) -> Result<Vec<Geodesic>, PlannerError> {
    let n = hitch_engel::group::homogeneous_norm(target);
    let [x, y, z, v] = target;
    if n.is_finite()
        && n > 0.0
        && x.abs().max(y.abs()) <= NEAR_LINE * n
        && z.abs() <= NEAR_LINE * n * n
        && v != 0.0
    {
        // The figure-eight to (0, 0, 0, v) misses the target by
        // ≤ NEAR_LINE·‖q‖, is solved in ~10 µs and is the better Newton
        // start here (see above).
        if let Ok(gs) = hitch_engel::solve_all([0.0, 0.0, 0.0, v]) {
            return Ok(gs);
        }
    }
    let first = match hitch_engel::solve_all(target) {
        Ok(gs) => return Ok(gs),
        Err(e) => e,
    };
    if !(n.is_finite() && n > 0.0) {
        return Err(first.into());
    }
    for eta in PERTURB {
        for (k, w) in [(0usize, 1), (1, 1), (2, 2)] {
            for sg in [1.0, -1.0] {
                let mut p = target;
                p[k] += sg * eta * n.powi(w);
                if let Ok(gs) = hitch_engel::solve_all(p) {
                    return Ok(gs);
                }
            }
        }
    }
    Err(first.into())
}

/// One nilpotent step of the paper's algorithm with the chart `coords` and
/// the dilation `μ` (`μ = 1`: the plain sub-Riemannian length).
///
/// ```
/// use hitch_planner::step::nilpotent_step;
/// use hitch_trailer::coords::Coords;
/// use hitch_trailer::{TrailerPose, TrailerRobot};
/// let r = TrailerRobot::new(1.0, 4.0)?;
/// let q0 = TrailerPose::new(0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_3);
/// let q1 = TrailerPose::new(-1.0, 1.0, std::f64::consts::FRAC_PI_2, 0.0);
/// let s = nilpotent_step(&r, &q0, &q1, Coords::Privileged, 1.0)?;
/// assert!(s.error < 0.2 && s.cost > 0.0);
/// # Ok::<(), hitch_planner::PlannerError>(())
/// ```
///
/// # Errors
/// Singular or non-finite query, Engel solver failure, simulation failure.
pub fn nilpotent_step(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    coords: Coords,
    mu: f64,
) -> Result<Step, PlannerError> {
    crate::par::warm_up();
    check_mu(mu)?;
    let (gs, beta, target) = nilpotent_geodesics(robot, q0, q1, coords, mu)?;
    // solve_all never returns an empty list (it errors instead).
    let g = gs.first().ok_or(PlannerError::Unreached {
        goal: *q1,
        best_error: f64::INFINITY,
        attempts: 0,
        reason: "the Engel solver returned no geodesic",
    })?;
    let piece = Piece::from_geodesic(g, beta, mu)?;
    let reached = piece_end(robot, *q0, &piece, SIM_TOL)?;
    Ok(Step {
        engel_target: target,
        piece,
        reached,
        error: pose_error(&reached, q1),
        cost: piece.weighted_cost(1.0),
    })
}

/// The piece of the nilpotent step without simulating it (for starts of
/// exact steering).
pub(crate) fn nilpotent_piece(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    coords: Coords,
    mu: f64,
) -> Result<Piece, PlannerError> {
    crate::par::warm_up();
    check_mu(mu)?;
    let (gs, beta, _) = nilpotent_geodesics(robot, q0, q1, coords, mu)?;
    let g = gs.first().ok_or(PlannerError::Unreached {
        goal: *q1,
        best_error: f64::INFINITY,
        attempts: 0,
        reason: "the Engel solver returned no geodesic",
    })?;
    Piece::from_geodesic(g, beta, mu)
}

pub(crate) fn check_mu(mu: f64) -> Result<(), PlannerError> {
    if mu.is_finite() && mu > 0.0 {
        Ok(())
    } else {
        Err(PlannerError::InvalidInput {
            name: "alpha",
            value: mu,
            reason: "the weight must be finite and > 0",
        })
    }
}

impl crate::query::Query {
    /// One nilpotent step from the start towards the goal
    /// ([`nilpotent_step`]).
    ///
    /// # Errors
    /// As [`nilpotent_step`].
    pub fn nilpotent_step(&self, opts: &crate::query::StepOptions) -> Result<Step, PlannerError> {
        nilpotent_step(&self.robot, &self.start, &self.goal, opts.coords, opts.mu)
    }
}
