//! Precision policy: the named tolerances of the crate, in one searchable
//! place. Public: the accuracy promises a user relies on ([`TARGET_ERROR`],
//! [`SIM_TOL`]); the solvers' internal tolerances are private.

/// Target end error of exact steering, max-norm over `(x, y, θ, φ)` with the
/// angles compared mod 2π: every exact plan ends within it of its goal.
pub const TARGET_ERROR: f64 = 1e-9;

/// Newton stops when the verified end error is below this (a margin of 10
/// under [`TARGET_ERROR`]).
pub(crate) const NEWTON_TOL: f64 = 1e-10;

/// Tolerance (rtol = atol) of the simulations that measure an end error:
/// every reported error comes from a simulation at this tolerance.
pub const SIM_TOL: f64 = 1e-12;

/// Tolerance of the simulations with variational equations (Jacobians of
/// Newton steps; an inexact Jacobian only slows convergence).
pub(crate) const JAC_TOL: f64 = 1e-9;

/// Central-difference step for the derivatives of the pendulum state with
/// respect to its initial data (errors ≈ 1e-12 in the controls' derivatives).
pub(crate) const PENDULUM_FD_STEP: f64 = 1e-6;

/// The RK4 model of exact steering checks the caller's deadline every
/// this many steps of a piece (not before the first: a short piece always
/// finishes; a count, so where it may stop depends on no clock but the
/// user's limit). One step of the model
/// with its variational equations costs ≈ 1 µs, so the overrun past a
/// deadline is ≈ 1 ms.
pub const RK4_DEADLINE_CHECK_STEPS: usize = 1024;

/// Maximum Levenberg–Marquardt iterations of one refinement.
pub(crate) const MAX_NEWTON_ITERATIONS: usize = 40;

/// Absolute tolerance of the reparking phase bisection (in units of the
/// phase, i.e. time).
pub(crate) const PHASE_TOL: f64 = 1e-13;
