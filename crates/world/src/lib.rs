//! # hitch-world: planning among obstacles
//!
//! The obstacle side of the seed paper's §3: a [`World`] (bounds, disks,
//! simple polygons, occupancy bitmaps from PGM or PNG) with the paper's
//! function `R² → {true, false}` ([`World::occupied`]), footprints and their
//! clearance, collision checking of whole paths without tunnelling
//! ([`check::check_path`] for cars, [`trailer::check_motion`] for the robot
//! with its trailer: both bodies, the joint limit `|φ| ≤ φ_max` as a
//! configuration-space obstacle, and the robot–trailer distance), TOML
//! scenarios ([`Scenario`]), and three planners:
//!
//! * the car planner of Laumond, Jacobs, Taïx & Murray (1994) with
//!   Reeds–Shepp steering ([`plan::plan_car`], [`plan::CarMethod::Laumond`]);
//! * RRT-Connect with Reeds–Shepp steering as the second car method
//!   ([`plan::CarMethod::RrtConnect`]);
//! * the trailer planner ([`trailer::plan_scenario`]): Laumond's scheme
//!   with hitch's exact steering of the true system (`hitch-planner`,
//!   `ε ≤ 1e-9`) as the local method ([`trailer::TrailerMethod::Laumond`]:
//!   a guide path for the robot or for the trailer's axle with the states
//!   of the true system along it ([`guide`]), recursive subdivision,
//!   shortcuts); direct exact
//!   steering; as the sampling-based fallback, RRT-Connect in
//!   `(x, y, θ, φ)` over closed-form motion primitives, its trees joined by
//!   exact steering ([`trailer::TrailerMethod::RrtConnect`],
//!   [`trailer::rrt`]); and a bidirectional search over the same kind of
//!   primitives ([`trailer::TrailerMethod::Lattice`]); then shortcuts. The
//!   path reaches the goal in all four coordinates (measured goal errors
//!   ≤ 1e-8).
//!
//! Progress is reported through a callback ([`plan::Progress`],
//! [`plan::plan_with_progress`], [`trailer::plan_scenario_with_progress`];
//! `hitch plan` draws an indicatif bar on stderr for runs over a second). A
//! time limit ([`plan::Options::time_limit`]) ends the optimization with
//! the best path so far, and is [`Error::NoPath`] ("time limit reached
//! before a first feasible path") before one.
//!
//! rayon: the trailer's two guide kinds run as parallel candidates, and
//! its subdivision pieces, RRT-Connect's bridge candidates and shortcut
//! candidates are steered in parallel
//! (results collected in order: the same path on any number of threads).
//! Not parallel: the collision check of one path (walking the motions of
//! paths of ≥ 8 motions in parallel measured no gain on the two shared
//! cores: at load 4–6 0.24–0.43 s both ways on the bay; at load 3, medians
//! of 7 runs, bay 0.103–0.196 s parallel vs 0.106–0.193 s sequential,
//! corridor 0.118–0.167 vs 0.121–0.180 s).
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
//! --measurement-time 5` on the 2-core machine, idle (load average ≈ 1.0,
//! commit 2f93aec; an earlier run at load ≈ 5 gave 2.4 / 57 / 17 ms, at
//! load ≈ 8 up to 5× higher):
//!
//! | scenario | holonomic stage | length | cusps | clearance (certified / sampled) | median time |
//! |---|---|---|---|---|---|
//! | `parallel_parking` | footprint `(x, y, θ)` | 7.233 m | 1 | 0.010 / 0.031 m | 1.48 ms |
//! | `cluttered` (20 random polygons) | mid disk | 44.836 m | 1 | 0.010 / 0.041 m | 41.4 ms |
//! | `warehouse` (80 × 60 PGM) | outer disk | 25.924 m | 1 | 0.010 / 0.021 m | 12.6 ms |
//!
//! RRT-Connect (`--method rrt-connect`, seed 0, one run of the test
//! `rrt_connect_plans_every_car_scenario` at load ≈ 8): parking 7.222 m,
//! 1 cusp, 1.5 ms; cluttered 52.018 m, 6 cusps, 116 ms; warehouse
//! 27.278 m, 3 cusps, 34 ms (all certified ≥ 0.010 m).
//!
//! The robot with a trailer (`l_r = 0.6`, `l_t = 2.5`, `φ_max = 1.2`; cost
//! = sub-Riemannian length `∫|u|`; "joint" = certified `φ_max − |φ|`),
//! default method `auto`, `cargo bench --bench plan -- --warm-up-time 1
//! --measurement-time 5`, idle (load ≈ 1.0, commit 2f93aec, the same run
//! as the car table; at load 1.7–2.6: bay 154 ms, corridor 195 ms; at load
//! 3–4: bay 355 ms, corridor 278 ms):
//!
//! | scenario | method | cost | cusps | clearance (certified / sampled) | joint | goal error | median time |
//! |---|---|---|---|---|---|---|---|
//! | `trailer_loading_bay` (from `[6, 5, 0, 0]`) | Laumond: robot guide `R = 4 m`, pad 0.3 m (18.63 m, 1 cusp), 18 exact-steering pieces | 27.187 | 1 | 0.464 / 0.733 m | 0.140 rad | 6e-10 | 143 ms |
//! | `trailer_corridor` | Laumond: axle guide `R = 4 m`, pad 0.2 m (34.31 m), 34 exact-steering pieces | 36.158 | 1 | 0.093 / 0.237 m | 0.395 rad | 3e-10 | 136 ms |
//!
//! `--method rrt-connect`, seed 0, same command (`plan_trailer/*_rrt_connect`;
//! idle run above: bay 116 ms, corridor 439 ms; the figures below are from
//! a run at load ≈ 1–2, where `auto` took bay 247 ms, corridor 260 ms):
//! bay 208 ms median (cost 27.602, 1 cusp, 104 tree nodes,
//! clearance ≥ 0.556 m, joint ≥ 0.036 rad, goal error 1e-10); corridor
//! 473 ms (cost 41.527, 2 cusps, 545 nodes, ≥ 0.010 m, joint ≥ 0.069 rad,
//! goal error 4e-10). Both under the issue's 1 s.
//!
//! RRT-Connect alone (`--method rrt-connect`) and the other methods over
//! seeds 1–20 (`hitch plan scenarios/<name>.toml --method <m> --seed <s>
//! --json`, the JSON's `seconds`, `cost`, `cusps`; one run each at load
//! average ≈ 2.4–2.7; the lattice's search is seed-independent, its
//! shortcuts are not):
//!
//! | scenario | method | solved | median time (max) | cost median (min–max) | cusps median (range) | certified clearance, least |
//! |---|---|---|---|---|---|---|
//! | `trailer_loading_bay` | `rrt-connect` | 20/20 | 0.186 s (0.255) | 32.68 (26.86–50.18) | 1.5 (1–4) | 0.010 m |
//! | `trailer_loading_bay` | `laumond` | 20/20 | 0.233 s (0.262) | 27.21 (27.15–27.28) | 1 (1–1) | 0.460 m |
//! | `trailer_loading_bay` | `lattice` | seed 1 only | 9.9 s | 28.85 | 3 | 0.010 m |
//! | `trailer_corridor` | `rrt-connect` | 20/20 | 0.276 s (0.780) | 39.62 (35.38–50.40) | 2 (0–6) | 0.010 m |
//! | `trailer_corridor` | `laumond` | 20/20 | 0.245 s (0.460) | 36.17 (35.63–38.19) | 0 (0–2) | 0.010 m |
//! | `trailer_corridor` | `lattice` | 20/20 | 0.093 s (0.170) | 41.10 (38.75–41.11) | 2 (1–2) | 0.010 m |
//!
//! Without the extra shortcut draws of RRT-Connect's paths
//! ([`trailer::rrt::SHORTCUT_FACTOR`] = 1 instead of 4) the medians were
//! 0.055 s, cost 40.57, 5 cusps (bay) and 0.151 s, 46.51, 4 cusps
//! (corridor); before the goal-error repair 2 bay seeds of 20 missed the
//! goal by `2e-7`/`3e-6`, and before the extension tried ends first some
//! corridor seeds took 4.5 s. `auto` tries RRT-Connect (≤ 4,000
//! iterations) after Laumond's scheme and direct steering and before the
//! lattice (on the bay 0.19 s against the lattice's 9.9 s); on the shipped
//! scenarios Laumond's scheme already succeeds. In the bay's yard from
//! `[10, 10, −0.8, 0.5]` (next to the pillar, trailer bent; the test
//! `auto_falls_back_to_rrt_connect_where_laumond_fails`) no guide works:
//! `auto` falls through to RRT-Connect, seeds 1–20 all solved, median
//! 0.283 s (max 0.359; RRT-Connect alone 0.178 s), cost median 22.74
//! (20.35–42.52), 1 cusp; before, `auto` went on to the lattice there:
//! 6.2 s (one run, seed 0: cost 26.392, 3 cusps; RRT-Connect seed 0:
//! 26.171, 1 cusp). A start the corridor
//! cannot turn round from (`[8, 4, π, 0]`, facing the dead end) defeats
//! every method (RRT-Connect: 20,000 iterations, 5,373 nodes, the trees
//! never within the bridge gate) (so does every random corridor start
//! facing away from the goal, below).
//!
//! **Random queries** (issue 8's probe: `cargo run --release -p
//! hitch-world --example trailer_random -- 50`; seeded uniform starts
//! `(x, y, θ, φ)` in the bounds and the joint limit with every clearance
//! `≥ 2 ×` the margin, planned by `auto` to the scenario's goal with
//! `--time-limit 5`, every path re-checked independently by
//! `tests/trailer_check.rs`; seed 1, load ≈ 2–3):
//!
//! | world | solved | failures | time median / p90 / max (solved) | won by |
//! |---|---|---|---|---|
//! | `trailer_loading_bay` | 50/50 | — | 0.277 / 0.633 / 1.681 s | Laumond 44, RRT-Connect 6 |
//! | `trailer_corridor` | 22/50 | 28 time limit (5 s) | 0.123 / 0.446 / 0.948 s | Laumond 10, RRT-Connect 9, direct steering 3 |
//!
//! (The corridor's row is from the run before the budget, whose solved
//! runs all took < 1.5 s; rerun with it during a compile, load ≈ 3: the
//! same 22/50, 0.214 / 0.862 / 1.104 s.) The test
//! `random_starts_plan_and_pass_the_check` asserts 100 % on six seeded
//! random starts per world (in the corridor, facing the goal). The shipped
//! scenarios plan the same paths as before (bay 27.187, corridor 36.158);
//! `cargo bench --bench plan -- --warm-up-time 1 --measurement-time 3
//! plan_trailer` after these changes at load 1.7–3.3 (not idle): bay
//! 243 ms, corridor 240 ms, `rrt-connect` 168 / 544 ms (the run at load
//! ≈ 1–2 above: 247 / 260 ms, 208 / 473 ms). Idle again (load ≈ 1.5, the
//! final merged tree, `--measurement-time 5 plan_trailer`): bay **129
//! ms**, corridor **127 ms**, `rrt-connect` 116 / 445 ms.
//!
//! Before the goal-error repair of Laumond paths ([`trailer`] module docs)
//! the bay was 49/50 (one path ended `1.1e-7` from the goal: "no path");
//! before [`trailer::LAUMOND_BUDGET`] (1.5 s for the scheme in `auto`) the
//! bay's max was 2.494 s (median 0.295 s), and with random goals too
//! (`-- 20 --random-goals`) one query took 18.7 s under `--time-limit 30`,
//! nearly all in the scheme, before RRT-Connect (173 nodes) solved it
//! (19/20 within 5 s); now 20/20 within 5 s, median 0.274 s,
//! p90 0.766 s, max 2.288 s (Laumond 15, RRT-Connect 5).
//! In the corridor the 22 starts facing the goal along it (`+x` in the
//! horizontal arm, `+y` in the vertical one) were all solved and the 28
//! facing the other way all failed: those need the rig turned round in the
//! 4 m L (rig 5.7 m long), which no method finds — the lattice alone from
//! `[20, 4, π, 0]` ran its 200,000 expansions (71 s) without the trees ever
//! meeting; whether such a turn exists at all with `φ_max = 1.2` is open
//! (no guide, no turn-around manoeuvre yet). A turn must swing the
//! trailer's heading `ψ = θ + φ` across an anti-diagonal of the corner;
//! between two free states there with the hitch at `(22.8, 5.1)` and
//! `ψ = 3π/4`, the robot facing `−x` (`[22.2, 5.1, π, −π/4]`: drives off
//! facing away) and facing `+y` (`[22.8, 5.7, π/2, π/4]`: drives off
//! towards the goal), `hitch plan --method auto --time-limit 20` and
//! `--method rrt-connect` (20,000 iterations, 8,728 nodes) found nothing.
//!
//! With `--method lattice` (the primitive search alone) the bay took
//! 14–16 s (cost 28.8) and the corridor ≈ 0.2 s (cost 41.087, 2 cusps);
//! next to the bay (`[21, 9, 0, 0]`, the start used for a while) Laumond's
//! scheme gives 13.322, 2 cusps (direct exact steering: 12.509). Alone,
//! the axle guides plan the bay in 0.06 s (28.153) and the corridor in
//! 0.15 s; the parallel candidates cost time on the shared cores and buy
//! the bay's better path. In an open world Laumond's cost is 1.0–2.3× the
//! quasi-norm of the query (`tests/trailer.rs`, seven queries).
//!
//! A larger margin buys clearance for length and cusps (`hitch plan
//! --margin`): parking with 0.2 m → 8.844 m, 4 cusps, ≥ 0.100 m certified,
//! 12 ms; the cluttered field with 0.2 m → 55.751 m, 4 cusps, 48 ms. Other
//! seeds change the optimization only (cluttered, seeds 1–3: 44.6–46.6 m,
//! 1–5 cusps).
//!
//! Every path is re-checked independently of the certificates: car pieces
//! sampled every 1 mm (`tests/scenarios.rs`), trailer controls re-simulated
//! by `hitch-trailer` and sampled every 2 ms of control time
//! (`tests/trailer.rs`; both bodies placed by [`Vehicle::bodies`]), against
//! the exact polygon overlap predicate and the bounds; pieces continuous,
//! goal reached to `1e-6`, joint limit held, same result on a second run
//! (for the trailer on one and on two threads); every exact-steering call
//! of a Laumond plan re-simulated from its own start reaches its target to
//! `1e-9` (measured worst 7e-11). The geometry agrees with the `geo`
//! crate on 2,000 random cases per property (`tests/geometry.rs`); PNG maps
//! decode like the PGM they were encoded from (`tests/png_maps.rs`).
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod bitmap;
pub mod check;
mod error;
pub mod geom;
pub mod guide;
pub mod plan;
pub mod scenario;
pub mod trailer;
mod world;

pub use error::Error;
pub use scenario::{Scenario, State, Vehicle};
pub use world::{Footprint, Obstacle, World};
