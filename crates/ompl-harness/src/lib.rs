//! # hitch-ompl-harness: hitch's problems and certificate for OMPL
//!
//! A small library, built as a C shared library (`cdylib`), that lets an
//! OMPL program plan on *exactly* the problems hitch plans on and accept
//! *exactly* the motions hitch accepts: it loads a hitch scenario file (the
//! TOML of `scenarios/`, car vehicles only) and answers
//!
//! * is this pose valid: the footprint's clearance at the pose is at least
//!   the margin `m` (`hitch plan`'s default, [`hitch_motion::Options`]'s
//!   `margin`, 0.02 m), the test hitch's car planners apply to a pose;
//! * is this Reeds–Shepp motion valid: the shortest Reeds–Shepp path
//!   between two poses ([`hitch_car::reeds_shepp::shortest`], the same
//!   curve as OMPL's `ReedsSheppStateSpace` up to ties between words of
//!   equal length) is certified by [`hitch_world::check::check_path`] with
//!   margin `m`: every sample keeps `≥ m`, the whole curve `≥ m/2`;
//! * hitch's own plan of the problem ([`Problem::plan`]: a method of
//!   `hitch plan --method`, a seed, a time limit), so that a C++ program
//!   times hitch and OMPL with one clock in one process;
//! * the start, the goal, the turning radius and the bounds;
//! * the re-check of a whole path given by its waypoints (consecutive
//!   waypoints joined by Reeds–Shepp shortest paths): valid or not, its
//!   length and its cusps counted as [`hitch_motion::car::cusps`] counts
//!   them for hitch's own plans.
//!
//! The Rust API is [`Problem`]; the C ABI is [`ffi`] (declared for C and
//! C++ in `include/hitch_ompl.h`). The C++ program `cpp/ompl_families.cpp`
//! and the script `compare.sh` beside this crate use it to run OMPL 1.5's
//! RRTConnect + `simplifySolution()` and RRT* on every car problem of
//! `scenarios/families` and to compare them with `hitch-probe families
//! report`; they need OMPL (Debian's `libompl-dev`) and are never built by
//! cargo or CI. This crate itself links no OMPL.
//!
//! Conventions: metres and radians; a pose is the rear-axle midpoint and
//! heading ([`hitch_car::Pose`]); bounds are `[x_min, y_min, x_max, y_max]`.
//!
//! ## Example
//!
//! ```
//! use hitch_car::Pose;
//! use hitch_ompl_harness::Problem;
//!
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/families/parallel");
//! let p = Problem::from_file(format!("{dir}/parallel-000-car-behind.toml"))?;
//! assert!(p.pose_valid(p.start()) && p.pose_valid(p.goal()));
//! // Far outside the bounds no pose is valid.
//! assert!(!p.pose_valid(Pose::new(-1e3, 0.0, 0.0)));
//! // The straight motion from a pose to itself is the pose.
//! assert!(p.motion_valid(p.start(), p.start()));
//! # Ok::<(), hitch_ompl_harness::Error>(())
//! ```

use std::fmt;
use std::path::Path as FsPath;

use hitch_car::{Path, Pose, reeds_shepp};
use hitch_motion::{CarMethod, CarPlan};
use hitch_world::check::check_path;
use hitch_world::{Footprint, Scenario, Vehicle, World};

pub mod ffi;

/// Why a scenario cannot be loaded.
#[derive(Debug)]
pub enum Error {
    /// The file does not parse or check as a hitch scenario.
    Scenario(hitch_world::Error),
    /// The scenario's vehicle is not a car (`vehicle.kind`).
    NotACar {
        /// The file.
        path: String,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Scenario(e) => write!(f, "{e}"),
            Error::NotACar { path } => write!(
                f,
                "{path}: vehicle.kind: trailer is not a car (the harness plans cars only)"
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Scenario(e) => Some(e),
            Error::NotACar { .. } => None,
        }
    }
}

/// The result of re-checking a path given by its waypoints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathCheck {
    /// `true` if every piece is certified (and the first waypoint is valid).
    pub valid: bool,
    /// Sum of the pieces' Reeds–Shepp lengths (metres).
    pub length: f64,
    /// Gear changes as a driver feels them ([`hitch_motion::car::cusps`]).
    pub cusps: usize,
}

/// A car problem of a hitch scenario with hitch's collision certificate.
#[derive(Debug, Clone)]
pub struct Problem {
    world: World,
    footprint: Footprint,
    radius: f64,
    start: Pose,
    goal: Pose,
    margin: f64,
}

impl Problem {
    /// Loads a scenario file ([`Scenario::from_file`]); the margin is
    /// `hitch plan`'s default.
    pub fn from_file(path: impl AsRef<FsPath>) -> Result<Problem, Error> {
        let path = path.as_ref();
        let sc = Scenario::from_file(path).map_err(Error::Scenario)?;
        Problem::from_scenario(&sc).ok_or_else(|| Error::NotACar {
            path: path.display().to_string(),
        })
    }

    /// The car problem of a loaded scenario (`None` for a trailer), with
    /// `hitch plan`'s default margin.
    pub fn from_scenario(sc: &Scenario) -> Option<Problem> {
        let Vehicle::Car {
            turning_radius,
            footprint,
        } = sc.vehicle
        else {
            return None;
        };
        Some(Problem {
            world: sc.world.clone(),
            footprint,
            radius: turning_radius,
            start: sc.start.pose,
            goal: sc.goal.pose,
            margin: hitch_motion::Options::default().margin,
        })
    }

    /// The world (bounds and obstacles).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The car's body.
    pub fn footprint(&self) -> &Footprint {
        &self.footprint
    }

    /// Minimal turning radius `R` (metres).
    pub fn turning_radius(&self) -> f64 {
        self.radius
    }

    /// Clearance margin `m` (metres).
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// Start pose.
    pub fn start(&self) -> Pose {
        self.start
    }

    /// Goal pose.
    pub fn goal(&self) -> Pose {
        self.goal
    }

    /// Bounds `[x_min, y_min, x_max, y_max]`.
    pub fn bounds(&self) -> [f64; 4] {
        self.world.bounds()
    }

    /// `true` if the footprint at `q` keeps clearance `≥ m` (`false` for a
    /// non-finite pose).
    pub fn pose_valid(&self, q: Pose) -> bool {
        q.x.is_finite()
            && q.y.is_finite()
            && q.theta.is_finite()
            && self.world.clearance(&self.footprint, q) >= self.margin
    }

    /// The Reeds–Shepp shortest path from `a` to `b` (`None` for
    /// non-finite poses).
    pub fn steer(&self, a: Pose, b: Pose) -> Option<Path> {
        reeds_shepp::shortest(a, b, self.radius).ok()
    }

    /// `true` if the Reeds–Shepp shortest path from `a` to `b` is certified
    /// collision-free with margin `m` ([`check_path`]).
    pub fn motion_valid(&self, a: Pose, b: Pose) -> bool {
        self.steer(a, b)
            .is_some_and(|p| check_path(&self.world, &self.footprint, &p, self.margin).is_some())
    }

    /// Plans the problem with hitch's car planner
    /// ([`hitch_motion::car::plan_car`]) by `method`, with `seed` and an
    /// optional time limit (seconds), every other option `hitch plan`'s
    /// default: the run `hitch plan --method M --seed S` makes, on the
    /// problem OMPL sees.
    pub fn plan(
        &self,
        method: CarMethod,
        seed: u64,
        time_limit: Option<f64>,
    ) -> Result<CarPlan, hitch_motion::Error> {
        let options = hitch_motion::Options {
            seed,
            time_limit,
            method,
            ..hitch_motion::Options::default()
        };
        hitch_motion::car::plan_car(
            &self.world,
            &self.footprint,
            self.radius,
            self.start,
            self.goal,
            &options,
        )
    }

    /// Re-checks the path through `waypoints` (consecutive ones joined by
    /// Reeds–Shepp shortest paths): validity by [`Problem::motion_valid`]'s
    /// certificate on every piece, total length and cusps. `None` if a
    /// waypoint is not finite; a single waypoint is a path of length 0,
    /// valid if the pose is.
    pub fn check_waypoints(&self, waypoints: &[Pose]) -> Option<PathCheck> {
        let mut pieces = Vec::with_capacity(waypoints.len().saturating_sub(1));
        for w in waypoints.windows(2) {
            pieces.push(self.steer(w[0], w[1])?);
        }
        if waypoints
            .iter()
            .any(|q| !(q.x.is_finite() && q.y.is_finite() && q.theta.is_finite()))
        {
            return None;
        }
        let valid = waypoints.first().is_some_and(|&q| self.pose_valid(q))
            && pieces
                .iter()
                .all(|p| check_path(&self.world, &self.footprint, p, self.margin).is_some());
        Some(PathCheck {
            valid,
            length: pieces.iter().map(Path::length).sum(),
            cusps: hitch_motion::car::cusps(&pieces),
        })
    }
}

#[cfg(test)]
mod tests;
