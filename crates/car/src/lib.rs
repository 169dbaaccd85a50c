//! # hitch-car: the kinematic car, Dubins, Markov and Reeds–Shepp paths
//!
//! The car of section 1 of the seed paper: a configuration
//! `q = (x, y, θ)` (rear-axle midpoint and heading) moves by
//!
//! ```text
//! ẋ = u₁ cos θ,   ẏ = u₁ sin θ,   θ̇ = u₂,
//! ```
//!
//! with a minimal turning radius `R`, i.e. `|u₂| ≤ |u₁|/R`. This crate
//! solves, exactly and without allocation per query:
//!
//! | problem | controls | words | entry point |
//! |---|---|---|---|
//! | Dubins (1957) | `u₁ = 1` | `LSL RSR LSR RSL RLR LRL` | [`dubins::shortest`], [`dubins::candidates`] |
//! | Markov (1887), final heading free | `u₁ = 1` | `LS RS LR RL` | [`dubins::shortest_to_point`] ([`markov`]) |
//! | Reeds–Shepp (1990) | `u₁ = ±1` | 48 words, ≤ 5 segments, ≤ 2 cusps | [`reeds_shepp::shortest`], [`reeds_shepp::shortest_with_cost`] |
//!
//! Non-goals: obstacles (the planner crate), the trailer, speed profiles.
//!
//! ## Conventions (stated once, used everywhere)
//!
//! * **Poses** are [`hitch_core::Pose`] (re-exported as [`Pose`]).
//! * **Angles** in radians, counter-clockwise from the x axis. Headings
//!   returned by the crate are in `(−π, π]`. Inputs need not be normalized.
//! * **Radius** `R > 0` is the minimal turning radius, in the units of `x,
//!   y`. Lengths and segment lengths are in those units (not in units of
//!   `R`); a length divided by `R` is the "normalized" length of the
//!   literature.
//! * **Normalization** (the seed paper's eq. (3)): a query `(start, goal, R)` is
//!   solved as `goal` expressed in the frame of `start`
//!   ([`Pose::relative_to`]) and scaled by `1/R` ([`Pose::scaled`]), i.e.
//!   from `(0, 0, 0)` with `R = 1`.
//! * **Segments**: `L` (wheels left, `u₂ = u₁/R`), `S` (`u₂ = 0`), `R`
//!   (wheels right, `u₂ = −u₁/R`); gear `+` is `u₁ = +1`, `−` is `u₁ = −1`.
//!   So `L−` backs along the *left* circle and the heading decreases. A
//!   [`Segment`] stores steering, gear and a length `≥ 0`; words are written
//!   `LSR` (Dubins, Markov) and `L+S−R−` with ASCII `-` (Reeds–Shepp).
//! * **Integration** of each segment is in closed form (chord formula, no
//!   cancellation for short arcs): [`Path::end_pose`], [`Path::pose_at`],
//!   [`Path::sample`].
//!
//! ## Correctness policy
//!
//! Peer implementations add spurious loops when an angle of `−1e-17` wraps
//! to `2π`, reject the right word from rounding, and return `π` or `2π` for
//! the identity. Here: decisions wrap to `(−π, π]` ([`angle::wrap_pi`] keeps
//! tiny negatives tiny), Dubins arc lengths wrap to `[0, 2π)` with "within
//! `1e-12` of `2π` → `0`" ([`angle::wrap_2pi`]), feasibility tests have
//! named slack ([`prec`]), and the shortest candidate is *integrated* and
//! must land on the goal within `1e-10 · (1 + L/R)` (else the next is
//! taken). Bad input (non-finite poses, `R ≤ 0` or non-finite, overflow) is
//! an [`Error`]; no finite input panics.
//!
//! **Domain.** The solvers ([`dubins`], [`reeds_shepp`], [`markov`]) answer
//! for `|x|, |y| ≤ 1e6` and `|θ| ≤ 1e6` at both ends and `R ∈ [1e-6, 1e6]`
//! ([`prec::MAX_COORDINATE`], [`prec::MAX_HEADING`], [`prec::MIN_RADIUS`],
//! [`prec::MAX_RADIUS`]); a finite input outside is
//! [`Error::OutOfDomain`], naming the field (`"goal.x"`, `"radius"`, …), the
//! value and the domain — never a path that misses its goal.
//!
//! Inside the domain the end tolerance is absolute (`1e-10 · (R + L)`,
//! [`prec::END_TOL`]), so a goal very close to the start is answered to
//! that tolerance and not relative to its offset: a goal `1e-8 R` away gets
//! a path that ends within about `1e-2` of the offset itself. The answers
//! there are still the shortest verified word (a seeded property test
//! over offsets `1e-10 R … 1e-6 R` with heading changes `1e-8 … 1e-2`:
//! `shortest` is the least of the verified `candidates`). The `hitch` CLI,
//! whose users read the numbers, refuses an offset in `(0, 1e-6 R)` for
//! that reason (the end error would exceed `1e-4` of the offset); callers
//! of the library that need relative accuracy there should scale the
//! query.
//!
//! Every path returned by the tests ends within `1e-9 · max(1, L)` of its
//! goal, and lengths agree with an independent 40-digit oracle to `1e-9`;
//! the `dubins_paths` crate, on the same goals, returns spurious full loops
//! (measured figures, with the commands that produce them:
//! `crates/car/RESULTS.md`).
//!
//! ## Example
//!
//! ```
//! use hitch_car::{Pose, dubins, reeds_shepp};
//! use std::f64::consts::FRAC_PI_2;
//!
//! let start = Pose::new(0.0, 0.0, 0.0);
//! let goal = Pose::new(4.0, 3.0, FRAC_PI_2);
//! let d = dubins::shortest(start, goal, 1.0)?;
//! let rs = reeds_shepp::shortest(start, goal, 1.0)?;
//! assert!(rs.length() <= d.length() + 1e-12);
//! assert!(d.end_pose().distance(goal) < 1e-9);
//! println!("{} {:.3}, {} {:.3}", d.word(), d.length(), rs.word(), rs.length());
//! for p in d.sample(0.5)? {
//!     // poses every 0.5 along the path, then the goal
//!     let _ = (p.x, p.y, p.theta);
//! }
//! # Ok::<(), hitch_car::Error>(())
//! ```
//!
//! ## Where to go next
//!
//! * [`dubins`], [`markov`], [`reeds_shepp`]: the solvers, their words and
//!   candidates; [`Path`] and [`Segment`] for integration and sampling.
//! * [`svg`]: drawing paths ([`svg::DrawPath`] on `hitch_core::draw::Scene`).
//! * `hitch-trailer` and `hitch-planner` for the car with a trailer, and
//!   the planners among obstacles above them.
//! * `examples/shortest.rs` (`cargo run --release -p hitch-car --example
//!   shortest`); measured accuracy and speed in `crates/car/RESULTS.md`.

pub mod angle;
pub mod dubins;
mod error;
pub mod markov;
mod path;
pub mod pose;
pub mod prec;
mod raw;
pub mod reeds_shepp;
pub mod svg;

pub use error::Error;
pub use path::{Candidates, Gear, MAX_SEGMENTS, Model, Path, Segment, Steer, Word};
pub use pose::Pose;
