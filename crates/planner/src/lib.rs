//! # hitch-planner: the local planner of a robot with a trailer
//!
//! Given a [`Query`] — a [`TrailerRobot`](hitch_trailer::TrailerRobot), a
//! start and a goal pose `(x, y, θ, φ)` — the planner returns a [`Plan`]:
//! controls that drive the robot from the start to the goal, and what they
//! achieve. It is the **local planner** (the *steering method*, in OMPL's
//! words) of the planners among obstacles of the hitch workspace
//! (`hitch-world`), which call it for every connection they try; it knows
//! of no obstacle other than the joint limit `|φ| ≤ φ_max`.
//!
//! It reproduces the planner of the seed paper (A. A. Ardentov,
//! *Controlling of a mobile robot with a trailer and its nilpotent
//! approximation*, RCD 2016, §4–5) — Bellaïche's algorithm with the optimal
//! geodesics of the nilpotent problem on the Engel group — as published,
//! runs it also with a corrected chart, and refines it to **exact steering**
//! (the goal within `1e-9`) and to **normal extremals** of the true
//! sub-Riemannian problem. Non-goals: obstacles; a certificate of global
//! optimality (the extremals are candidates).
//!
//! ## Conventions
//!
//! * Lengths in metres, angles in radians; poses and robots are those of
//!   [`hitch_trailer`] (`q̇ = u₁X₁(q) + u₂X₂(q)`, `u₁` the robot's speed,
//!   `u₂` its turning rate).
//! * The **end error** `ε` is the max-norm of `reached − goal` over
//!   `(x, y, θ, φ)`, the angles compared mod 2π
//!   ([`TrailerPose::error_to`](hitch_trailer::TrailerPose::error_to)),
//!   measured by a simulation at `rtol = atol = 1e-12`
//!   ([`prec::SIM_TOL`]). An exact plan has `ε ≤ 1e-9`
//!   ([`prec::TARGET_ERROR`]), or the planner returns an error.
//! * The **cost** is the sub-Riemannian length `∫√(u₁² + u₂²) dt`; with the
//!   weight `α` of [`PlanOptions::alpha`], `∫√(u₁² + α²u₂²) dt`
//!   ([`Plan::weighted_cost`]).
//! * Results do not depend on the number of threads: the multi-start
//!   stages run on the caller's rayon pool and the winner is the cheapest
//!   converged candidate, ties broken by index.
//!
//! ## Domain
//! * Robot: `l_r ≥ 0`, `l_t > 0` finite ([`hitch_trailer::TrailerRobot::new`]);
//!   the command line narrows this to `l_r ∈ [0, 1e6]`, `l_t ∈ [1e-6, 1e6]`,
//!   `l_t ≥ 1e-3 (l_r + l_t)`, goals within `1e3 (l_r + l_t)` of the start.
//! * Poses finite, and not where the frame is singular
//!   (`l_t + l_r cos φ = 0`: [`PlannerError::Singular`]).
//! * [`PlanOptions::alpha`] accepted by the dilation check (finite, > 0;
//!   the command line takes `[1e-3, 1e3]`), [`PlanOptions::phi_max`]
//!   finite and > 0 — for [`plan()`] and [`repark_plan`] alike
//!   ([`PlannerError::InvalidInput`] naming the field).
//! * Work: [`PlanOptions::deadline`] bounds the whole search (checked
//!   before every start and stage, and between Newton iterations; not yet
//!   inside the optimal shooting of [`Method::Optimal`]);
//!   [`Plan::sample`] returns at most [`MAX_SAMPLES`] samples.
//!
//! ## Example
//!
//! ```
//! use hitch_planner::{Method, PlanOptions, Query};
//! use hitch_trailer::coords::Coords;
//! use hitch_trailer::{TrailerPose, TrailerRobot};
//! use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};
//!
//! // Fig. parking1 of the paper.
//! let query = Query::new(
//!     TrailerRobot::new(1.0, 4.0)?,
//!     TrailerPose::new(0.0, 0.0, 0.0, FRAC_PI_3),
//!     TrailerPose::new(-1.0, 1.0, FRAC_PI_2, 0.0),
//! );
//! // The paper's algorithm in the paper's chart: one nilpotent step.
//! let paper = query.plan(&PlanOptions {
//!     method: Method::Nilpotent,
//!     coords: Coords::Paper,
//!     ..PlanOptions::default()
//! })?;
//! assert!(paper.error > 0.72); // the paper: ε > 0.72
//! // Exact steering (the default).
//! let exact = query.plan(&PlanOptions::default())?;
//! assert!(exact.error <= 1e-9);
//! let samples = exact.sample(1e-3)?; // controls and path for a robot
//! assert_eq!(samples.t.len(), samples.path.len());
//! # Ok::<(), hitch_planner::PlannerError>(())
//! ```
//!
//! The free functions with positional arguments ([`plan()`],
//! [`repark_plan`], [`step::nilpotent_step`], [`exact::refine`], …) do the
//! same as the methods of [`Query`] and remain for existing callers.
//!
//! ## Methods
//!
//! [`Method`] selects the algorithm of [`Query::plan`]:
//!
//! 1. [`Method::Nilpotent`] — one **nilpotent step** ([`step`], paper §4):
//!    the chart at the goal maps the start to the Engel end point
//!    `q̃₁ = chart_{q₁}(q₀)` (the paper's linear chart or the corrected one,
//!    [`hitch_trailer::coords::Coords`]); the optimal Engel geodesic
//!    `0 → q̃₁` is reversed in time and sign, rotated by the chart's `β`
//!    and applied to the true system. It ends near the goal only.
//! 2. [`Method::Improved`] — the paper's **improved parking** ([`park`],
//!    §5.2): restarts from poses along the curve while the error
//!    decreases. Reparkings ([`repark_plan`], §5.1) search the phase of the
//!    **figure-eight** family instead ([`repark`]).
//! 3. [`Method::Exact`] (default) — **exact steering** ([`exact`]): each
//!    piece of a plan is a forward pendulum with four parameters, and
//!    Levenberg–Marquardt on the true system drives the end residual to
//!    `1e-10`. The starts come in the stages of
//!    [`plan::EXACT_STAGES`] (the nilpotent step; alternatives; dilations;
//!    seeded via points); [`Plan::stage`] records which stage answered.
//! 4. [`Method::Optimal`] — **optimal refinement** ([`optimal`]): a normal
//!    extremal of the true problem, shot from the exact plan by the direct
//!    method, multiple and single shooting, and from the nilpotent steps'
//!    covectors; [`Plan::extremal`] then drives the robot.
//!
//! ## Modules, bottom to top
//!
//! [`piece`] (pendulum pieces, their control laws and end points) →
//! [`step`] (the nilpotent step) → [`park`], [`repark`] (the parking
//! iterations and the figure-eight search) → [`exact`] (exact steering) →
//! [`optimal`] (normal extremals) → [`plan`](mod@plan) (the staged multi-start front
//! end). Each module imports only from those before it.
//!
//! ## The Engel solver's tables
//!
//! The Engel solver (`hitch-engel`) builds start tables once per process
//! (about 1 s), lazily and deadlock-free from any thread, including from
//! inside a rayon job. Every entry point builds them before its clock
//! starts ([`Plan::seconds`] excludes them); [`warm_up`] builds them at a
//! moment of the caller's choosing.
//!
//! ## Where next
//!
//! * `docs/math/trailer.md` in the repository: the charts, the figure-eight
//!   family, the parking iterations and exact steering as a Newton problem,
//!   with the paper's equation numbers.
//! * `RESULTS.md` beside this crate: the paper's eight examples, success
//!   rates and plan times, with the commands that measure them.
//! * [`hitch_trailer`] for the model and its simulator; `hitch-world` for
//!   the planners among obstacles that use this crate.
//! * [`steer`]: Laumond's piecewise-constant and sinusoidal steering
//!   methods, iterated as the paper does; [`time_optimal`]: the
//!   time-optimal trailer with box controls (`l_r = 0`, `l_t = 1`).

mod error;
pub mod exact;
mod extremal;
mod fast;
pub mod optimal;
mod par;
pub mod park;
pub mod piece;
pub mod plan;
pub mod prec;
mod query;
pub mod repark;
mod samples;
pub mod steer;
pub mod step;
pub mod time_optimal;

pub use error::PlannerError;
pub use plan::{Method, Plan, PlanOptions, Samples, plan, repark_plan};
pub use query::{MAX_SAMPLES, Query, StepOptions};

/// Build the Engel solver's lazily initialized tables now, on the calling
/// thread (a one-off ≈ 1 s; every entry point does it before its clock
/// starts, so calling it is optional). Deadlock-free from any thread,
/// including from inside a rayon job.
pub fn warm_up() {
    par::warm_up();
}
