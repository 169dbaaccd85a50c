//! # hitch-motion: planners among obstacles
//!
//! The planners of hitch for a vehicle in a [`hitch_world::World`]: a car
//! (Reeds–Shepp steering) and a robot towing a trailer (hitch's exact
//! steering of the true system, the crate `hitch-planner`, as the local
//! planner). In OMPL's words this crate holds the *planners*; the
//! *steering methods* are `hitch_car::reeds_shepp` and `hitch-planner`, the
//! *state validity checker* is `hitch-world`.
//!
//! | vehicle | methods ([`Options`]) | module |
//! |---|---|---|
//! | car | Laumond, Jacobs, Taïx & Murray (1994): holonomic path, subdivision, shortcuts ([`CarMethod::Laumond`]); RRT-Connect ([`CarMethod::RrtConnect`]); Hybrid A* in `(x, y, θ)` with analytic Reeds–Shepp expansion, resolution-complete ([`CarMethod::HybridAStar`]); or, the default, Hybrid A* on a budget, then the others in turn on budgets of work ([`CarMethod::Auto`]) | [`car`], [`hybrid`] |
//! | robot + trailer | Laumond's scheme along robot or axle guides ([`TrailerMethod::Laumond`]), direct exact steering, RRT-Connect over motion primitives ([`TrailerMethod::RrtConnect`]), Hybrid A* in `(x, y, θ, φ)` with analytic expansion by exact steering, resolution-complete ([`TrailerMethod::HybridAStar`]), a bidirectional primitive lattice ([`TrailerMethod::Lattice`]), or all in turn on budgets of work ([`TrailerMethod::Auto`]) | [`trailer`], [`hybrid`] |
//! | truck (car-like tractor + trailer, `kind = "truck"`) | Hybrid A* in `(x, y, θ, φ)` with steering-limited primitives and analytic expansion by `hitch_tractor::steer`, resolution-complete | [`truck`] |
//!
//! The CLI names (`hitch plan --method`) are [`CarMethod::name`] and
//! [`TrailerMethod::name`] (`laumond`, `rrt-connect`, `hybrid-a*`, …; all
//! in [`CarMethod::ALL`] and [`TrailerMethod::ALL`], parsed by
//! `from_name`, which also takes `hybrid`). Where Hybrid A* closes every
//! state it can reach at its finest resolution, the answer is
//! [`Error::NoPathAtResolution`].
//!
//! [`plan`] takes a [`hitch_world::Scenario`] and returns a typed [`Plan`]
//! (a [`CarPlan`] or a [`TrailerPlan`]); [`car::plan_car`] and
//! [`trailer::plan_trailer`] plan one vehicle in a world without a
//! scenario file. Every path is certified collision-free with a margin
//! ([`Options::margin`]: samples keep `≥ m`, the whole path `≥ m/2`) and
//! ends at the goal (car `< 1e-6`, trailer `≤ 1e-7` in all four
//! coordinates).
//!
//! The search pieces both vehicles share are modules of their own:
//! the 8-connected grid (`grid.rs`), the open list of the best-first
//! searches (`open.rs`), RRT-Connect over a state-space trait
//! (`rrt_connect.rs`), one shortcut pass (`shortcut.rs`).
//!
//! Progress is reported through a callback ([`Progress`]); a time limit
//! ([`Options::time_limit`]) ends the optimization with the best path so
//! far, and is [`Error::NoPath`] ("time limit reached before a first
//! feasible path") before one. Results do not depend on the number of
//! threads (parallel candidates are collected in order) nor on the
//! machine's load: every budget inside the planners is a count of work
//! (steering calls, iterations, expansions); only the time limit is a
//! clock.
//!
//! ## Conventions
//!
//! * Units: metres and radians; angles counter-clockwise from `+x`.
//! * A car pose `(x, y, θ)` is the rear-axle midpoint and heading; a
//!   trailer state `(x, y, θ, φ)` adds the joint angle `φ` (trailer heading
//!   `θ + φ`), with the joint limit `|φ| ≤ φ_max`.
//! * Car cost: length `+ cusp_penalty · cusps`; trailer cost: the
//!   sub-Riemannian length `∫√(u₁² + u₂²) dt` (unit-speed controls: the
//!   duration).
//! * Randomness is seeded ([`Options::seed`]): the same seed gives the same
//!   path unless the time limit is hit.
//!
//! ## Example
//!
//! ```
//! use hitch_motion::{Options, car};
//! use hitch_world::{Footprint, Obstacle, World};
//! use hitch_car::Pose;
//!
//! let mut world = World::new([0.0, 0.0, 30.0, 20.0])?;
//! world.add(Obstacle::Disk { center: [15.0, 6.0], radius: 3.0 }, "rock")?;
//! let body = Footprint::Rectangle { length: 2.0, width: 1.0, rear_overhang: 0.5 };
//! let (a, b) = (Pose::new(4.0, 6.0, 0.0), Pose::new(26.0, 6.0, 0.0));
//! let p = car::plan_car(&world, &body, 2.0, a, b, &Options::default())?;
//! assert!(p.end_pose().distance(b) < 1e-6);
//! assert!(p.clearance.certified > 0.0 && p.length > 22.0);
//! println!("{:.2} m, {} cusps, clearance ≥ {:.3} m", p.length, p.cusps, p.clearance.certified);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Where next
//!
//! * `examples/plan_scenario.rs`: plan a shipped scenario and print its
//!   cost, cusps and goal error; `hitch plan SCENARIO.toml` on the command
//!   line;
//! * the [`car`] and [`trailer`] module docs for the schemes step by step;
//! * `RESULTS.md` beside this crate for measured costs, times and success
//!   rates, with the commands that measure them.

mod cusps;
mod error;
mod grid;
mod open;
mod options;
mod rrt_connect;
mod shortcut;
mod trajectory;

pub mod car;
pub mod hybrid;
pub mod trailer;
pub mod truck;

pub use car::CarPlan;
pub use error::Error;
pub use options::{CarMethod, Options, Progress, TrailerMethod};
pub use trailer::TrailerPlan;
pub use truck::TruckPlan;

/// The trailer's guide paths and their subdivision (the old path
/// `hitch_world::guide`).
#[doc(hidden)]
pub mod guide {
    pub use crate::trailer::guide::*;
    pub use crate::trailer::motion::SteerCall;
    pub use crate::trailer::subdivide::{Hooks, Steered, subdivide};
}

use hitch_world::{Scenario, Vehicle};

/// A planned path, by vehicle.
#[derive(Debug, Clone)]
pub enum Plan {
    /// A car's path: Reeds–Shepp pieces.
    Car(CarPlan),
    /// A robot with a trailer: motions (constant controls and pieces of
    /// exact steering). Boxed: the plan is large.
    Trailer(Box<TrailerPlan>),
    /// A truck (a car-like tractor towing a trailer): pieces of constant
    /// curvature ([`truck`]).
    Truck(Box<TruckPlan>),
}

/// Plans the scenario's vehicle from its start to its goal: a car by
/// [`Options::method`], a robot with a trailer by
/// [`Options::trailer_method`], a truck by [`truck`]'s Hybrid A*.
pub fn plan(scenario: &Scenario, options: &Options) -> Result<Plan, Error> {
    plan_with_progress(scenario, options, None)
}

/// [`plan`] with progress reports.
pub fn plan_with_progress(
    scenario: &Scenario,
    options: &Options,
    progress: Option<Progress>,
) -> Result<Plan, Error> {
    match scenario.vehicle {
        Vehicle::Car { .. } => {
            car::plan_scenario_with_progress(scenario, options, progress).map(Plan::Car)
        }
        Vehicle::Trailer { .. } => {
            trailer::plan_scenario_with_progress(scenario, options, progress)
                .map(|p| Plan::Trailer(Box::new(p)))
        }
        Vehicle::Truck { .. } => {
            truck::plan_scenario(scenario, options).map(|p| Plan::Truck(Box::new(p)))
        }
    }
}
