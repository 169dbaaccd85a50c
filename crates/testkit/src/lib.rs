//! # hitch-testkit: the test kit of the hitch workspace
//!
//! Not published. What the integration tests of `hitch-motion` and the
//! probes of `hitch-probe` share, written independently of the planners
//! they check:
//!
//! * [`check`]: the independent checks of a car plan (exact pieces
//!   re-sampled every 1 mm) and of a trailer plan (re-simulation by
//!   `hitch-trailer`'s adaptive integrator, dense samples, the exact
//!   polygon overlap predicate of `hitch-world::geom`, bounds, joint
//!   limit, start and goal);
//! * [`sample`]: seeded samplers of free trailer states.
//!
//! Units are metres and radians, as everywhere in hitch.
//!
//! ```
//! use hitch_core::Rng;
//! use hitch_testkit::sample::faces_the_goal;
//! use hitch_world::State;
//! use hitch_car::Pose;
//!
//! let s = State { pose: Pose::new(5.0, 4.0, 0.0), phi: Some(0.0) };
//! assert!(faces_the_goal(&s));
//! let mut rng = Rng(1);
//! assert!((0.0..1.0).contains(&rng.unit()));
//! ```

pub mod check;
pub mod sample;

pub use check::{check_car_plan, check_plan, ends, polygon_of};
pub use sample::{draw, faces_the_goal};
