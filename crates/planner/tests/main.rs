//! The one integration-test binary of hitch-planner.

mod contract;
mod locality;
mod optimal;
mod paper;
mod random;
mod short_arcs;
