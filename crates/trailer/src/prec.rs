//! Precision policy: every tolerance used by the crate and its tests, named
//! and in one place (statrs `prec.rs` style).

/// Default relative tolerance of the simulator (Dormand–Prince 5(4) error
/// control, per component, RMS norm).
pub const SIM_RTOL: f64 = 1e-12;
/// Default absolute tolerance of the simulator.
pub const SIM_ATOL: f64 = 1e-12;
/// Default step budget of one simulation.
pub const SIM_MAX_STEPS: usize = 2_000_000;
/// The frame `[X1 X2 X3 X4]` is treated as singular when
/// `|l_t + l_r cos φ| ≤ FRAME_SINGULAR_REL · (l_t + l_r)`.
pub const FRAME_SINGULAR_REL: f64 = 1e-12;
/// Tolerance for comparing closed-form brackets against central finite
/// differences with step `FD_STEP` (the truncation error is `O(FD_STEP²)`).
pub const FD_BRACKET_TOL: f64 = 1e-7;
/// Step of the central finite differences used in the tests.
pub const FD_STEP: f64 = 1e-5;
/// Forward-then-backward simulation must return within this distance.
pub const REVERSIBILITY_TOL: f64 = 1e-10;
/// Joint-limit crossing times are located to this absolute accuracy on the
/// dense output.
pub const CROSSING_TOL: f64 = 1e-13;
