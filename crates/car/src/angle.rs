//! Angle wrapping that never turns a rounding error into a full loop: the
//! functions of [`hitch_core::angle`], re-exported under the crate's old
//! path.

pub use hitch_core::angle::{WRAP_TOL, diff, wrap_2pi, wrap_pi};
