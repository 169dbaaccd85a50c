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
//! | [`world`] | `hitch-world` | the environment: obstacles, maps, TOML scenarios, footprints, collision checks along paths, clearance |
//! | [`motion`] | `hitch-motion` | the planners among obstacles: car and trailer (Laumond's scheme, RRT-Connect, a primitive lattice) |
//!
//! Later layers (the car models, the Engel group, the trailer, the planner)
//! are added here as they land; see `docs/ARCHITECTURE.md`.
//!
//! ## Figures
//!
//! Every figure is drawn by one module, [`hitch_core::draw::Scene`] (a
//! title, a legend, axes in metres, a scale bar, start green and goal red,
//! both labelled); `hitch … --svg FILE --png FILE` writes it. A car parking
//! between two parked cars (forward blue, reverse orange), planned by
//! [`motion::plan`]:
//!
//! ```sh
//! hitch plan scenarios/parallel_parking.toml --svg docs/figures/plan.svg
//! ```
//!
#![doc = include_str!("../docs/figures/plan.svg")]
//!
//! Exact parking of the robot with a trailer ([`planner::plan()`]): the
//! robot's path (blue), the trailer axle's (orange), robot and trailer at
//! seven poses:
//!
//! ```sh
//! hitch park --lr 1 --lt 4 --from 0,0,0,pi/3 --to -1,1,pi/2,0 --svg docs/figures/park.svg
//! ```
//!
#![doc = include_str!("../docs/figures/park.svg")]

pub use hitch_car as car;
pub use hitch_elliptic as elliptic;
pub use hitch_engel as engel;
pub use hitch_motion as motion;
pub use hitch_planner as planner;
pub use hitch_se2 as se2;
pub use hitch_trailer as trailer;

/// The environment (`hitch-world`), and, at their old paths, the planners
/// that moved to [`motion`] (`hitch-motion`): `world::plan` (the car
/// planner and the shared options), `world::trailer` and `world::guide`.
pub mod world {
    pub use hitch_world::*;

    /// The car planner and the planners' options, now
    /// [`crate::motion::car`] and [`crate::motion::Options`].
    pub mod plan {
        pub use hitch_motion::car::{
            CarPlan, plan_car, plan_scenario as plan,
            plan_scenario_with_progress as plan_with_progress,
        };
        pub use hitch_motion::{CarMethod, Options, Progress};
    }

    #[doc(no_inline)]
    pub use hitch_motion::trailer;

    #[doc(no_inline)]
    pub use hitch_motion::guide;
}
