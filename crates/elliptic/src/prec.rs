//! Precision policy: the named tolerances that the tests of this crate (and
//! of the crates above it) assert. One place, searchable.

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

/// The asserted (max, median) excess-error bound for a function name used in
/// the reference test: the targets ([`MAX_EXCESS_EPS`],
/// [`MEDIAN_EXCESS_EPS`]) unless a measured shortfall is recorded here.
pub fn excess_target(_func: &str) -> (f64, f64) {
    // Every function meets the targets in the reference test (this
    // commit); a measured shortfall would be recorded here by name.
    (MAX_EXCESS_EPS, MEDIAN_EXCESS_EPS)
}
