//! The one error type of the crate.

use crate::Covector;
use crate::solve::StageId;

/// Errors of hitch-engel. No public function panics; every failure is one of
/// these.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EngelError {
    /// A target end point has a NaN or infinite coordinate.
    #[error("target end point {target:?} is not finite")]
    NonFiniteTarget {
        /// The target as given.
        target: [f64; 4],
    },
    /// A covector has a NaN or infinite component.
    #[error("covector (theta, c, alpha) = ({theta}, {c}, {alpha}) is not finite")]
    NonFiniteCovector {
        /// θ as given.
        theta: f64,
        /// c as given.
        c: f64,
        /// α as given.
        alpha: f64,
    },
    /// A time must be finite and ≥ 0.
    #[error("time t = {t} must be finite and >= 0")]
    InvalidTime {
        /// t as given.
        t: f64,
    },
    /// The exponential map could not be evaluated (overflow, or an arc too
    /// long for the series branch).
    #[error("exponential map not evaluable at {lambda:?}, t = {t}")]
    Evaluation {
        /// The covector.
        lambda: Covector,
        /// The time.
        t: f64,
    },
    /// The target is so large or so small that its normalization overflows.
    #[error("target {target:?} is outside the representable scale range")]
    Scale {
        /// The target.
        target: [f64; 4],
    },
    /// No start converged to a geodesic within the cut time (never observed
    /// in the tests; reported rather than returning a wrong answer).
    #[error(
        "no optimal geodesic found for {target:?} (best scaled residual {best_residual:e} after {starts} starts)"
    )]
    NoConvergence {
        /// The target.
        target: [f64; 4],
        /// Best residual reached.
        best_residual: f64,
        /// Number of starts tried.
        starts: usize,
        /// The stages of [`STAGES`](crate::STAGES) that applied to the
        /// target and found no certified answer, in the order tried.
        stages: Vec<StageId>,
    },
}
