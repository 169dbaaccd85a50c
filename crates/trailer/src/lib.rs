//! hitch-trailer (doc to be written)
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod control;
mod error;
mod ode;
pub mod prec;
mod robot;
mod simulate;

pub use control::{ControlFn, ControlLaw, ControlTable, Interpolation};
pub use error::TrailerError;
pub use robot::{TrailerPose, TrailerRobot, wrap_angle};
pub use simulate::{Sensitivity, SimOptions, SimStats, Trajectory};
pub mod coords;
pub mod footprint;
pub mod svg;
pub mod symmetry;
