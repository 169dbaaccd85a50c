//! # hitch-world: the environment of planning among obstacles
//!
//! A [`World`] is the workspace of the seed paper's §3: an open bounding
//! box with closed obstacles (disks, simple polygons, and the cells of an
//! occupancy map), with the paper's occupancy function `R² → {true, false}`
//! ([`World::occupied`]). On it this crate answers the questions every
//! planner among obstacles asks, and nothing else:
//!
//! * **clearance** of a body: [`World::clearance`] (Euclidean distance
//!   between a [`Footprint`] at a pose and obstacles ∪ the complement of
//!   the bounds), [`World::collides`], [`World::disk_clearance`];
//! * **whole car paths** without tunnelling: [`check::check_path`]
//!   certifies a Reeds–Shepp (or any [`hitch_car::Path`]) path by a walk
//!   whose steps are bounded by the clearance, returning a [`check::Clearance`]
//!   certificate;
//! * **maps**: binary PGM (P2/P5) and 8/16-bit grey PNG images as occupancy
//!   grids ([`bitmap`]), ROS `map.yaml` files with unknown cells and
//!   inflation ([`ros`]);
//! * **speed**: an obstacle index (a bucket grid over the obstacles'
//!   bounding boxes) makes every query cost what the obstacles *near* it
//!   cost, with the numbers of the linear scans (kept as
//!   [`World::clearance_detail_linear`] and siblings, the test oracles);
//!   figures in `crates/world/RESULTS.md`;
//! * **bounded input**: caps on file sizes, pixels, vertices, obstacles and
//!   the world's size, checked before the work ([`limits`]);
//! * **problems**: a TOML [`Scenario`] names a world, a [`Vehicle`] (a car
//!   with a turning radius and a footprint, a robot towing a trailer, or a
//!   truck: a car-like tractor with a steering limit towing a trailer),
//!   a start and a goal [`State`]; parsing checks every field and reports
//!   typed [`Error`]s naming it.
//!
//! The planners that use these answers (Laumond's scheme, RRT-Connect, the
//! trailer planner) are in the crate `hitch-motion`; this crate does not
//! depend on any planner.
//!
//! ## Conventions
//!
//! * Units: metres and radians; angles counter-clockwise from `+x`.
//! * A car pose `(x, y, θ)` is the rear-axle midpoint and heading
//!   ([`hitch_car::Pose`]); a footprint is given in the body frame (`x`
//!   forward, `y` left) relative to that point ([`Footprint`]).
//! * Obstacles are **closed** sets, the bounds an **open** box: touching is
//!   a collision. Clearance is the Euclidean distance between the footprint
//!   and obstacles ∪ complement of the bounds (`0` when colliding).
//! * Maps: PGM row 0 is the top; the origin is the lower-left corner
//!   ([`bitmap`]).
//! * A trailer state adds the joint angle `φ` (trailer heading `θ + φ`,
//!   `φ = 0` straight behind); [`Vehicle::bodies`] places both bodies.
//!
//! ## Example
//!
//! ```
//! use hitch_world::{Footprint, Obstacle, World, check};
//! use hitch_car::{Pose, reeds_shepp};
//!
//! let mut world = World::new([0.0, 0.0, 30.0, 20.0])?;
//! world.add(Obstacle::Disk { center: [15.0, 6.0], radius: 3.0 }, "rock")?;
//! let car = Footprint::Rectangle { length: 2.0, width: 1.0, rear_overhang: 0.5 };
//! assert!(world.collides(&car, Pose::new(15.0, 6.0, 0.0)));
//! // A straight drive along y = 14 passes the rock with room to spare.
//! let path = reeds_shepp::shortest(Pose::new(4.0, 14.0, 0.0), Pose::new(26.0, 14.0, 0.0), 2.0)?;
//! let c = check::check_path(&world, &car, &path, 0.02).expect("free");
//! // Least clearance 2.5 m: the front to the right bound at the end.
//! assert!(c.certified >= 0.01 && (c.sampled - 2.5).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Where next
//!
//! * [`Scenario::from_file`] and the shipped `scenarios/*.toml` (their
//!   format is described in `scenarios/README.md`);
//! * [`geom`] for the exact polygon predicates the checks are built on;
//! * the crate `hitch-motion` to plan paths in a world (`hitch plan
//!   SCENARIO.toml` on the command line).

pub mod bitmap;
pub mod check;
mod error;
pub mod geom;
mod index;
pub mod limits;
pub mod ros;
pub mod scenario;
mod world;

pub use error::Error;
pub use ros::MapYaml;
pub use scenario::{Scenario, State, Vehicle};
pub use world::{FIELD_OBSTACLES, Footprint, Obstacle, World};
