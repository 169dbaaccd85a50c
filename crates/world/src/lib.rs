//! # hitch-world: planning among obstacles
//!
//! The obstacle side of the seed paper's §3: a [`World`] (bounds, disks,
//! simple polygons, occupancy bitmaps) with the paper's function
//! `R² → {true, false}` ([`World::occupied`]), footprints and their
//! clearance, collision checking of whole paths without tunnelling
//! ([`check::check_path`]), TOML scenarios ([`Scenario`]) and the car
//! planner of Laumond, Jacobs, Taïx & Murray (1994) with Reeds–Shepp
//! steering ([`plan::plan_car`]).
//!
//! Non-goals (for now): planning for the robot with a trailer (scenarios
//! load and are checked, [`plan::plan`] returns [`Error::Unsupported`]);
//! PNG maps (PGM only).
//!
//! ## Conventions
//!
//! * Units: metres and radians; angles counter-clockwise from `+x`.
//! * A car pose `(x, y, θ)` is the rear-axle midpoint and heading
//!   ([`hitch_car::Pose`]); a footprint is given in the body frame (`x`
//!   forward, `y` left) relative to that point ([`Footprint`]).
//! * Obstacles are **closed** sets, the bounds an **open** box: touching is
//!   a collision. Clearance is the Euclidean distance between the footprint
//!   and obstacles ∪ complement of the bounds.
//! * Maps: PGM row 0 is the top; the origin is the lower-left corner
//!   ([`bitmap`]).
//!
//! ## Example
//!
//! ```
//! use hitch_world::{Footprint, Obstacle, World, plan};
//! use hitch_car::Pose;
//!
//! let mut world = World::new([0.0, 0.0, 30.0, 20.0])?;
//! world.add(Obstacle::Disk { center: [15.0, 6.0], radius: 3.0 }, "rock")?;
//! let car = Footprint::Rectangle { length: 2.0, width: 1.0, rear_overhang: 0.5 };
//! let (a, b) = (Pose::new(4.0, 6.0, 0.0), Pose::new(26.0, 6.0, 0.0));
//! let p = plan::plan_car(&world, &car, 2.0, a, b, &plan::Options::default())?;
//! assert!(p.end_pose().distance(b) < 1e-6);
//! assert!(p.clearance.certified > 0.0 && p.length > 22.0);
//! println!("{:.2} m, {} cusps, clearance ≥ {:.3} m", p.length, p.cusps, p.clearance.certified);
//! # Ok::<(), hitch_world::Error>(())
//! ```
//!
//! ## Measured
//!
//! Shipped scenarios (`scenarios/*.toml`), default [`plan::Options`]
//! (margin 0.02 m), seed 0; `cargo bench --bench plan -- --warm-up-time 1
//! --measurement-time 4` on the shared 2-core machine (load average ≈ 5;
//! at load ≈ 8 the times were up to 2× higher):
//!
//! | scenario | holonomic stage | length | cusps | clearance (certified / sampled) | median time |
//! |---|---|---|---|---|---|
//! | `parallel_parking` | footprint `(x, y, θ)` | 7.233 m | 1 | 0.010 / 0.031 m | 2.4 ms |
//! | `cluttered` (20 random polygons) | mid disk | 44.836 m | 1 | 0.010 / 0.041 m | 57 ms |
//! | `warehouse` (80 × 60 PGM) | outer disk | 25.924 m | 1 | 0.010 / 0.021 m | 17 ms |
//!
//! A larger margin buys clearance for length and cusps (`hitch plan
//! --margin`): parking with 0.2 m → 8.844 m, 4 cusps, ≥ 0.100 m certified,
//! 12 ms; the cluttered field with 0.2 m → 55.751 m, 4 cusps, 48 ms. Other
//! seeds change the optimization only (cluttered, seeds 1–3: 44.6–46.6 m,
//! 1–5 cusps).
//!
//! Every path is re-checked in `tests/scenarios.rs` independently of the
//! certificate: exact pieces sampled every 1 mm against the exact polygon
//! overlap predicate and the bounds, pieces continuous to `1e-8`, goal
//! reached to `1e-6`, same result on a second run. The geometry agrees with
//! the `geo` crate on 2,000 random cases per property (`tests/geometry.rs`).
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod bitmap;
pub mod check;
mod error;
pub mod geom;
pub mod plan;
pub mod scenario;
pub mod trailer;
mod world;

pub use error::Error;
pub use scenario::{Scenario, State, Vehicle};
pub use world::{Footprint, Obstacle, World};
