//! Precision policy: the accuracy promises of the solvers, by name.

/// A solution of the boundary equations is accepted when the end point is
/// within `SOLVE_TOL · max(1, |q₁|)` of the target (max norm, θ mod 2π).
pub const SOLVE_TOL: f64 = 1e-11;

/// The contract checked by the tests: the returned path, integrated
/// forward, ends within `TEST_END_TOL` of the target.
pub const TEST_END_TOL: f64 = 1e-9;

/// A candidate with time `t` is kept when `t ≤ t_cut · (1 + CUT_RTOL) + CUT_ATOL`
/// (cut-locus targets have their minimisers exactly at the cut time).
pub(crate) const CUT_RTOL: f64 = 1e-8;
/// See [`CUT_RTOL`].
pub(crate) const CUT_ATOL: f64 = 1e-9;

/// Two candidates whose lengths (energies) differ by less than
/// `TIE_RTOL · value + TIE_ATOL` are reported as simultaneous optima
/// (Maxwell points).
pub const TIE_RTOL: f64 = 1e-8;
/// See [`TIE_RTOL`].
pub const TIE_ATOL: f64 = 1e-9;
