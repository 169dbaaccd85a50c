//! Precision policy: the accuracy promises of the crate, by name.
//!
//! All values are in units of the turning radius (the solvers work with
//! `R = 1` after scaling; see the crate docs). The slack of the feasibility
//! tests inside the solvers is private to them.

/// A computed segment length in `[-SIGN_TOL, 0)` where the word needs a
/// non-negative length is taken as `0` (it is a rounding error, not a
/// different word). Also the slack allowed in sign tests on lengths.
pub(crate) const SIGN_TOL: f64 = 1e-10;

/// An arc length in `[0, 2π)` within this distance of `2π` is taken as `0`:
/// an angle of `−1e-17` must not become a full loop (the constant of
/// [`hitch_core::angle`]).
pub use hitch_core::angle::WRAP_TOL;

/// Slack on feasibility tests of squared distances and cosines (e.g. the
/// distance of two circle centres `≥ 2`, `|cos| ≤ 1`). Values outside the
/// domain by less than this are clamped onto it; the clamped path is then
/// checked by integration like every other candidate.
pub(crate) const FEAS_TOL: f64 = 1e-12;

/// A candidate path is accepted only if, integrated from the start, it ends
/// within `END_TOL · (1 + L)` of the goal in position and within
/// `END_TOL · (1 + L)` in heading (mod 2π), where `L` is its length.
pub const END_TOL: f64 = 1e-10;

/// The contract checked by the tests: every returned path ends within
/// `TEST_END_TOL · max(1, L)` of the goal, and lengths agree with the
/// oracle to `TEST_LEN_TOL` (absolute, `R = 1`).
pub const TEST_END_TOL: f64 = 1e-9;

/// Absolute tolerance on lengths against the 40-digit oracle and in the
/// "never beaten by the generating word" tests (`R = 1`).
pub const TEST_LEN_TOL: f64 = 1e-9;

/// The most poses [`crate::Path::sample`] returns; more is an error.
pub const MAX_SAMPLES: usize = 10_000_000;

/// The input domain of the solvers ([`crate::dubins`], [`crate::reeds_shepp`],
/// [`crate::markov`]): `|x|, |y| ≤ MAX_COORDINATE` for the start and the goal.
/// Outside it a query is refused with [`crate::Error::OutOfDomain`] (the
/// answers are certified inside it; beyond, the scaled problem loses the
/// digits the end check needs).
pub const MAX_COORDINATE: f64 = 1e6;

/// Headings of the start and the goal: `|θ| ≤ MAX_HEADING` (rad), reduced
/// mod 2π inside.
pub const MAX_HEADING: f64 = 1e6;

/// Turning radii: `R ∈ [MIN_RADIUS, MAX_RADIUS]` (the units of the poses).
pub const MIN_RADIUS: f64 = 1e-6;

/// See [`MIN_RADIUS`].
pub const MAX_RADIUS: f64 = 1e6;
