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
//! * **Angles** in radians, counter-clockwise from the x axis. Headings
//!   returned by the crate are in `(−π, π]`. Inputs need not be normalized.
//! * **Radius** `R > 0` is the minimal turning radius, in the units of `x,
//!   y`. Lengths and segment lengths are in those units (not in units of
//!   `R`); a length divided by `R` is the "normalized" length of the
//!   literature.
//! * **Normalization** (the paper's eq. (4)): a query `(start, goal, R)` is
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
//! Tested (`cargo test -p hitch-car --release`): every path returned in the
//! tests ends within `1e-9 · max(1, L)` of its goal; identity → `0`; goals on
//! the turning circles and a rounding error away from the start; goals made
//! by driving random words are never beaten by more than `1e-9`; lengths
//! agree to `1e-9` with an independent 40-digit mpmath oracle on 2,000
//! random and 300 close-range queries, and Markov lengths on 1,000 points
//! (`tests/data/`, `tools/oracle.py`; measured: all agree, max deviation
//! 5.3e-15); the Reeds–Shepp
//! distance is symmetric, satisfies the triangle inequality and is invariant
//! under plane motions (proptest).
//!
//! Peer check (`cargo run --release -p hitch-car --example peer_check`): on
//! 1,000,000 goals made by driving random forward words, hitch is never
//! longer than the generating path + `1e-9`; the `dubins_paths` crate is
//! longer on 15.0 % of them, by up to 11.98 (spurious full loops).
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
//! ## Speed
//!
//! Measured on the 2-core shared development machine (other builds running,
//! load average 2.5–6, so absolute rates vary by ±40 %), seeded queries with
//! start and goal uniform in `[−10, 10]² × [−π, π)`, `R = 1`:
//!
//! | command | hitch Dubins | `dubins_paths` 3.3 (f64) | hitch Reeds–Shepp |
//! |---|---|---|---|
//! | `cargo bench --bench car -- --warm-up-time 1 --measurement-time 3` | 2.77 M/s | 2.47 M/s (hitch **1.12×**) | 0.48 M/s |
//! | `cargo run --release -p hitch-car --example rate` (9 interleaved rounds) | | median time ratio **1.18–1.25×** in hitch's favour | |
//!
//! Against OMPL 1.5 (Debian `libompl-dev`; optional harness
//! `crates/car/tools/ompl_compare.sh`, same queries, identical length
//! checksums), alternating runs:
//!
//! | | hitch | OMPL `DubinsStateSpace` / `ReedsSheppStateSpace::distance` | ratio |
//! |---|---|---|---|
//! | Dubins, lightly loaded | 4.1–4.2 M/s | 2.4–2.5 M/s | 1.6–1.7× |
//! | Reeds–Shepp, lightly loaded | 0.75 M/s | 0.24–0.29 M/s | 2.6–3.1× |
//! | Dubins, load ≈ 4.5 | 1.6–3.5 M/s | 1.2–1.7 M/s | 1.1–2.4× |
//! | Reeds–Shepp, load ≈ 4.5 | 0.35–0.52 M/s | 0.15–0.19 M/s | 2.3–3.4× |
//!
//! No allocation per query: candidates live in fixed-size arrays and a
//! [`Path`] stores its at most five segments inline. Where the time goes
//! (perf, Dubins): about half in libm (`atan2` once per word, three
//! `sin_cos` per query: the start frame, the goal heading, the end check); a
//! branch-and-bound that skips words by lower bounds was measured slower (its
//! branches cost more than the `atan2`s it saves) and was removed.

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
