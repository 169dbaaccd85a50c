//! # hitch-se2
//!
//! (docs written below)
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]
#![allow(clippy::float_cmp)] // exact comparisons against 0 and ±π are intended in the class logic

mod error;
mod pose;
pub mod prec;
pub mod elastica;
pub mod se2;
pub mod svg;

pub use error::Error;
pub use pose::{Pose, wrap_pi};
