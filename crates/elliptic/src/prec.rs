//! Precision policy: the accuracy promises of the crate, in units of
//! [`EPS`], which its reference tests assert (measured values:
//! `crates/elliptic/RESULTS.md`).

/// Machine epsilon 2⁻⁵².
pub const EPS: f64 = f64::EPSILON;

/// Target: maximum relative error of K and E, in units of [`EPS`].
pub const COMPLETE_MAX_EPS: f64 = 2.0;

/// Target: maximum excess error (error / max(1, κ)) of every other function,
/// in units of [`EPS`].
pub const MAX_EXCESS_EPS: f64 = 4.0;

/// Target: median excess error, in units of [`EPS`].
pub const MEDIAN_EXCESS_EPS: f64 = 0.5;

/// Tolerance of the identities sn² + cn² = 1 and dn² + m sn² = 1, in units of [`EPS`].
pub const PYTHAGORAS_EPS: f64 = 2.0;
