//! # hitch
//!
//! Optimal motion planning for wheeled robots — a car, and a car towing a
//! trailer — built on sub-Riemannian geometry.
//!
//! This facade re-exports the layer crates so that applications depend on one
//! crate:
//!
//! | module | crate | job |
//! |---|---|---|
//! | [`elliptic`] | `hitch-elliptic` | Jacobi elliptic functions, elliptic integrals, the pendulum |
//! | [`car`] | `hitch-car` | the kinematic car: exact integration, Dubins, Markov and Reeds–Shepp shortest paths, SVG |
//! | [`trailer`] | `hitch-trailer` | robot with trailer: brackets, simulator, symmetries, Engel charts, SVG |
//!
//! Later layers (the car models, the Engel group, the trailer, the planner)
//! are added here as they land; see `docs/ARCHITECTURE.md`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub use hitch_car as car;
pub use hitch_elliptic as elliptic;
pub use hitch_trailer as trailer;
