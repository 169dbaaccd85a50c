//! The error type of the crate.

/// Errors of this crate (only the [`Parameter`](crate::Parameter) and [`Pendulum`](crate::Pendulum)
/// constructors return them; the free functions return NaN).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EllipticError {
    /// The parameter is outside [0, 1] (or NaN): m or m_c, whichever was
    /// given or derived.
    #[error("elliptic parameter out of its domain: m = {m}, m_c = {mc} (both must be in [0, 1])")]
    ParameterOutOfRange {
        /// m as given or derived.
        m: f64,
        /// m_c as given or derived.
        mc: f64,
    },
    /// A value that must be finite is not.
    #[error("{what} is not finite")]
    NotFinite {
        /// What was not finite.
        what: &'static str,
    },
    /// The pendulum constant α must be finite and ≥ 0.
    #[error("pendulum constant alpha = {alpha} must be finite and >= 0")]
    InvalidPendulum {
        /// α as given.
        alpha: f64,
    },
}
