//! # hitch-tractor: a car-like tractor towing a trailer
//!
//! Trucks with semi-trailers, cars with caravans, tractors with farm
//! trailers: a *steered* vehicle with wheelbase `L` and steering limit
//! `|δ| ≤ δ_max` tows a trailer. Its path curvature is `κ = tan δ / L`, so
//! `|κ| ≤ 1/R_min`. In the state `(x, y, θ, φ)` of the seed paper's robot
//! with a trailer (`hitch-trailer`) this is the same system,
//!
//! ```text
//! ẋ = u₁ cos θ,  ẏ = u₁ sin θ,  θ̇ = u₂,
//! φ̇ = −u₁ sin φ / l_t − u₂ (l_r cos φ / l_t + 1),
//! ```
//!
//! under the control constraint `|u₂| ≤ |u₁| / R_min` — where the seed's
//! sub-Riemannian steering (which turns in place) is not admissible. This
//! crate holds the vehicle ([`Tractor`], with typed errors for inconsistent
//! geometry) and a **curvature-bounded local planner** ([`steer`]) that
//! reaches a goal `(x, y, θ, φ)` exactly (`≤ 1e-9` by its closed-form
//! solution of the trailer angle along pieces of constant curvature; the
//! tests re-simulate every path with `hitch-trailer`'s adaptive integrator
//! and check `≤ 1e-6`, `|κ| ≤ 1/R_min` and `|φ| ≤ φ_max`).
//!
//! ## Conventions
//!
//! * Metres and radians. `(x, y)` is the tractor's rear-axle midpoint, `θ`
//!   its heading, `φ` the trailer's heading relative to it (`φ = 0`:
//!   straight behind), as in `hitch-trailer`.
//! * A path is a list of [`Piece`]s of constant curvature with a *signed*
//!   length (`< 0`: reverse), the tractor's rear-axle travel.
//! * Cost: forward length `+ reverse_factor ·` reverse length
//!   `+ gear_change ·` gear changes, as Reeds–Shepp costs are given in
//!   `hitch-car`. Pieces shorter than [`MIN_PIECE`] (1 mm) never count as a
//!   gear change.
//!
//! ## Example
//!
//! ```
//! use hitch_tractor::{State, SteerOptions, Tractor, steer};
//! use hitch_world::Footprint;
//!
//! // A car (wheelbase 2.7 m, R_min 5 m) with a caravan on a tow ball 1 m
//! // behind its rear axle, 4 m to the caravan's axle.
//! let car = Footprint::Rectangle { length: 4.6, width: 1.8, rear_overhang: 0.9 };
//! let caravan = Footprint::Rectangle { length: 5.0, width: 2.2, rear_overhang: 1.5 };
//! let v = Tractor::with_min_radius(2.7, 5.0, 1.0, 4.0, 0.9, car, caravan)?;
//! let start = State::new(0.0, 0.0, 0.0, 0.0);
//! let goal = State::new(12.0, 4.0, 0.3, -0.2);
//! let s = steer(&v, start, goal, &SteerOptions::default())?;
//! assert!(s.path.end(&v).error_to(goal) <= 1e-9);
//! assert!(s.path.max_curvature() <= v.max_curvature());
//! println!("{:.2} m, {} gear changes", s.path.length(), s.path.cusps());
//! # Ok::<(), hitch_tractor::Error>(())
//! ```
//!
//! ## What is not here yet
//!
//! The second trailer, a steering-rate limit along the path, a
//! cost-optimal refinement: see the crate's README. Planning among
//! obstacles with this local planner is `hitch_motion::truck` (the
//! scenario kind `truck` of `hitch-world`).

mod error;
mod path;
mod steer;
mod trajectory;
mod vehicle;

pub use error::Error;
/// The trajectory types of [`TractorPath::resample`] and [`TractorPath::trajectory`].
pub use hitch_core::trajectory::{Limits, Sample, Trajectory, TrajectoryError};
pub use path::{MIN_PIECE, Piece, State, TractorPath};
pub use steer::{MAX_REACH, SteerOptions, Steered, refine, steer, steer_accepting};
pub use vehicle::Tractor;
