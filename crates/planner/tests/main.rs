//! The one integration-test binary of hitch-planner.

mod common;
mod contract;
mod locality;
mod optimal;
mod paper;
mod random;
mod short_arcs;
mod steer;
mod time_optimal;
mod trajectory;
