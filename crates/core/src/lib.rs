//! # hitch-core
//!
//! The foundation every other crate of hitch stands on. It knows nothing
//! of cars, trailers or obstacles; it holds the few ideas that would
//! otherwise be written again in each crate:
//!
//! | module | what |
//! |---|---|
//! | [`angle`] | [`wrap_pi`](angle::wrap_pi) to `(−π, π]` and [`wrap_2pi`](angle::wrap_2pi) to `[0, 2π)`, exact inside the range |
//! | [`pose`] | [`Pose`] `(x, y, θ)` and the rigid motions of the plane |
//! | [`rng`] | [`Rng`], the one seeded, value-stable generator (SplitMix64) |
//! | [`deadline`] | [`Deadline`] (the user's wall-clock limit) and [`Budget`] (counted work) |
//! | [`lm`] | the one Levenberg–Marquardt / damped-Newton solver, with a typed [`Stop`](lm::Stop) reason |
//! | [`draw`] | the one SVG drawing module, [`Scene`](draw::Scene) |
//! | [`trajectory`] | a path sampled at a fixed arc-length spacing with curvature, gear and a speed profile ([`Trajectory`](trajectory::Trajectory)), shared by every vehicle |
//!
//! ## Conventions
//!
//! Angles are radians, counter-clockwise; headings returned by hitch are in
//! `(−π, π]`. Randomness is always seeded explicitly, and no decision of an
//! algorithm depends on the wall clock: budgets are counts of work, and the
//! only clock is a user's [`Deadline`].
//!
//! ## Example
//!
//! ```
//! use hitch_core::{Pose, Rng};
//! let mut rng = Rng::new(1);
//! let start = Pose::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.3);
//! let goal = Pose::new(2.0, 1.0, -2.9);
//! // The goal seen from the start, and back.
//! let local = goal.relative_to(start);
//! let back = start.compose(local);
//! assert!(back.distance(goal) < 1e-12 && back.heading_distance(goal) < 1e-12);
//! ```
//!
//! Next: `hitch-elliptic` (the special functions), then the model crates
//! (`hitch-car`, `hitch-se2`, `hitch-engel`, `hitch-trailer`); the layers are
//! described in the workspace's `docs/ARCHITECTURE.md`.

pub mod angle;
pub mod deadline;
pub mod draw;
pub mod lm;
pub mod pose;
pub mod rng;
pub mod trajectory;

pub use deadline::{Budget, Deadline};
pub use pose::{NonFinitePose, Pose};
pub use rng::Rng;
