//! # hitch-planner
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]
#![allow(clippy::float_cmp)]

mod error;
pub mod exact;
pub mod paper;
pub mod park;
pub mod piece;
pub mod plan;
pub mod prec;
pub mod random;
pub mod repark;
pub mod step;

pub use error::PlannerError;
pub use plan::{Method, Plan, PlanOptions, Samples, plan, repark_plan};
