//! Precision policy: the simulator's default tolerances and the accuracy
//! promises of the crate, named and in one place.

/// Default relative tolerance of the simulator (Dormand–Prince 5(4) error
/// control, per component, RMS norm).
pub const SIM_RTOL: f64 = 1e-12;
/// Default absolute tolerance of the simulator.
pub const SIM_ATOL: f64 = 1e-12;
/// Default step budget of one simulation.
pub const SIM_MAX_STEPS: usize = 2_000_000;

/// The simulator checks its deadline ([`crate::SimOptions::deadline`])
/// after every this many attempted steps (not before the first: a short
/// simulation always finishes): a count, so where it may stop depends on
/// no clock but the user's limit.
/// A step of the 4-state system costs ≈ 0.1–0.3 µs, of the variational
/// system a few µs: the overrun past a deadline is well under a
/// millisecond.
pub const DEADLINE_CHECK_STEPS: usize = 256;
/// The frame `[X1 X2 X3 X4]` is treated as singular when
/// `|l_t + l_r cos φ| ≤ FRAME_SINGULAR_REL · (l_t + l_r)`.
pub const FRAME_SINGULAR_REL: f64 = 1e-12;
/// Joint-limit crossing times are located to this absolute accuracy on the
/// dense output.
pub const CROSSING_TOL: f64 = 1e-13;
