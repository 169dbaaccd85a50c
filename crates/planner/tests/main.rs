//! The one integration-test binary of hitch-planner.

mod contract;
mod paper;
mod random;
