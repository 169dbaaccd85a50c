//! The one error type of the crate.

use hitch_engel::EngelError;
use hitch_trailer::{TrailerError, TrailerPose};

/// Errors of hitch-planner. No public function panics; every failure is one
/// of these.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlannerError {
    /// An input number (pose coordinate, length, weight, tolerance) is not
    /// finite or out of its range.
    #[error("invalid input {name} = {value}: {reason}")]
    InvalidInput {
        /// Which input.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// The query touches the singular set `l_t + l_r cos φ = 0`, where the
    /// frame `X₁, X₂, [X₁,X₂], [X₁,[X₁,X₂]]` degenerates and no nilpotent
    /// approximation exists.
    #[error(
        "singular query: l_t + l_r cos(phi) = {denominator:e} at phi = {phi} (frame degenerates)"
    )]
    Singular {
        /// The trailer angle at which the frame degenerates.
        phi: f64,
        /// The value of `l_t + l_r cos φ`.
        denominator: f64,
    },
    /// A reparking query must have `x = y = θ = 0` at both ends (after the
    /// plane motion that puts the start at the origin: equal positions and
    /// headings).
    #[error("not a reparking query: start {start} and goal {goal} differ in (x, y, theta)")]
    NotReparking {
        /// The start pose.
        start: TrailerPose,
        /// The goal pose.
        goal: TrailerPose,
    },
    /// No candidate plan reached the goal within the tolerance (or every
    /// one violated the joint limit). The best attempt is described.
    #[error(
        "no plan reached the goal {goal}: best error {best_error:e} after {attempts} attempts ({reason})"
    )]
    Unreached {
        /// The goal pose.
        goal: TrailerPose,
        /// The smallest end error of any attempt (max-norm, angles mod 2π).
        best_error: f64,
        /// How many candidate plans were tried.
        attempts: usize,
        /// Why the best attempt was rejected.
        reason: &'static str,
    },
    /// The caller's deadline passed before the planner reached the goal:
    /// exact steering ([`crate::exact::RefineOptions::deadline`], checked
    /// between Levenberg–Marquardt iterations and between starts, and
    /// inside every integration of a chain: every
    /// [`crate::prec::RK4_DEADLINE_CHECK_STEPS`] RK4 steps and every
    /// [`hitch_trailer::prec::DEADLINE_CHECK_STEPS`] steps of the adaptive
    /// simulator), the
    /// improved iteration (between rounds) or the optimal refinement
    /// (between its stages).
    #[error("time limit reached before the goal (best end error so far {})", best_so_far(*best_error))]
    TimeLimit {
        /// The smallest end error reached before the deadline (max-norm,
        /// angles mod 2π; the RK4 model's in the first phase); `+∞` when
        /// no simulation of a chain finished before it.
        best_error: f64,
    },
    /// The trailer layer failed (invalid robot, simulation failure). Its
    /// [`TrailerError::TimeLimit`] (a simulation stopped by the deadline)
    /// becomes [`PlannerError::TimeLimit`] instead.
    #[error("trailer: {0}")]
    Trailer(TrailerError),
    /// The Engel solver failed.
    #[error("engel: {0}")]
    Engel(#[from] EngelError),
}

impl From<TrailerError> for PlannerError {
    /// [`PlannerError::Trailer`], except that a simulation stopped by the
    /// caller's deadline is [`PlannerError::TimeLimit`] (with an unknown
    /// best error, `+∞`, that the callers that know one fill in).
    fn from(e: TrailerError) -> Self {
        match e {
            TrailerError::TimeLimit { .. } => PlannerError::TimeLimit {
                best_error: f64::INFINITY,
            },
            e => PlannerError::Trailer(e),
        }
    }
}

/// The best error of [`PlannerError::TimeLimit`] for its message.
fn best_so_far(e: f64) -> String {
    if e.is_finite() {
        format!("{e:e}")
    } else {
        "none: no simulation of the chain finished".into()
    }
}
