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
//! | [`engel`] | `hitch-engel` | the nilpotent (Engel) problem: exponential map, cut time, optimal geodesics to any point |
//! | [`se2`] | `hitch-se2` | differential drive: sub-Riemannian geodesics on SE(2), optimal Euler elasticae |
//! | [`trailer`] | `hitch-trailer` | robot with trailer: brackets, simulator, symmetries, Engel charts, SVG |
//! | [`planner`] | `hitch-planner` | parking and reparking: the paper's nilpotent planner and exact steering |
//! | [`world`] | `hitch-world` | obstacles, maps, TOML scenarios, footprint collision checks, the car planner among obstacles |
//!
//! Later layers (the car models, the Engel group, the trailer, the planner)
//! are added here as they land; see `docs/ARCHITECTURE.md`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub use hitch_car as car;
pub use hitch_elliptic as elliptic;
pub use hitch_engel as engel;
pub use hitch_planner as planner;
pub use hitch_se2 as se2;
pub use hitch_trailer as trailer;
pub use hitch_world as world;
