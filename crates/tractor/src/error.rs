//! Typed errors.

/// What went wrong, naming the field and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A vehicle parameter is out of its domain.
    #[error("vehicle {field} = {value}: {reason}")]
    Vehicle {
        /// The parameter.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// A body's footprint is malformed.
    #[error("{field}: {reason}")]
    Body {
        /// `tractor_body` or `trailer_body`.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A state (start or goal) is out of its domain.
    #[error("{field} = {value}: {reason}")]
    State {
        /// `start.x`, `goal.phi`, …
        field: String,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// An option is out of its domain.
    #[error("option {field} = {value}: {reason}")]
    Option {
        /// The option.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// No start of the local planner converged to the goal inside the
    /// limits (curvature, joint limit) within its work budget.
    #[error(
        "no curvature-bounded path found from {starts} starts ({iterations} solver iterations); best goal error {best_error:.3e}"
    )]
    NotReached {
        /// Starts tried.
        starts: usize,
        /// Solver iterations spent.
        iterations: usize,
        /// The smallest goal error reached by a start (`inf` if none ran).
        best_error: f64,
    },
}

impl Error {
    pub(crate) fn vehicle(field: &'static str, value: f64, reason: &'static str) -> Error {
        Error::Vehicle {
            field,
            value,
            reason,
        }
    }
}
