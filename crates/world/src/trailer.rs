//! The planner for the robot towing a trailer among obstacles.
//!
//! The system is the paper's (1), `q̇ = u₁X₁(q) + u₂X₂(q)`,
//! `q = (x, y, θ, φ)` ([`hitch_trailer`]); the cost of a path is its
//! sub-Riemannian length `∫√(u₁² + u₂²) dt`. Every motion of a plan has
//! unit-speed controls (`u₁² + u₂² = 1`), so the cost is the duration.
//!
//! ## Scheme
//!
//! [`Options::trailer_method`] chooses ([`TrailerMethod`], `hitch plan
//! --method`): `laumond` (1, then 5), `rrt-connect` (3, then 5),
//! `lattice` (4, then 5), or `auto`, the default: 1 (given at most
//! [`LAUMOND_BUDGET`] = 1.5 s), else 2, else 3 (capped at
//! [`rrt::AUTO_ITERATIONS`]), else 4, then 5 (the first that finds a
//! path).
//!
//! 1. **Laumond's scheme with exact steering** ([`crate::guide`]): a
//!    holonomic guide path — the car planner of [`crate::plan`] (holonomic
//!    path of a disk or of the footprint, subdivision with Reeds–Shepp
//!    steering, shortcuts) on the rectangle covering the straight rig,
//!    widened by a pad — so its headings lie along the motion and its cusps
//!    are placed, with the states of the true system along it: for a
//!    *robot guide* (the car is the robot) the trailer angle integrated in
//!    the stable direction (forward sections from their start, reverse
//!    sections back from their end; `φ*(κ)`, the steady angle of an arc,
//!    is their rest point); for an *axle guide* (the car is the trailer's
//!    axle) the robot's heading from its no-slip condition, integrated in
//!    its stable direction. Robot and axle guides run as two candidates in
//!    parallel (`rayon::join`), the cheaper result is kept (ties: robot).
//!    Within a kind the guides ([`guide::GUIDES`], [`guide::AXLE_GUIDES`],
//!    `(R, pad)`) are tried in order, the first whose
//!    states are free (all clearances `≥` the margin) and that subdivides
//!    wins. Exact steering (the first stage: the nilpotent step in 3 pieces
//!    refined by [`hitch_planner::exact::refine`] to `ε ≤ 1e-9`) joins
//!    waypoints 1 m apart; a piece refused by [`check_motion`] (bodies,
//!    joint limit) is split at the guide state halfway, recursively, and
//!    the pieces of each pass are steered in parallel (rayon). Consecutive
//!    waypoints differ along the heading, so the pieces are near-straight
//!    and cheap (measured: a 1 m piece on an arc of curvature 0.25 with its
//!    steady `φ` costs 1.037 = `√(1 + κ²)`, 0.4 ms). Where the natural
//!    angles of two sections do not meet (a forward-to-reverse cusp: the
//!    trailer arrives at the angle of the forward arc but the reverse arc
//!    needs its own; a reversing start; a forward arrival at a goal angle
//!    the section does not relax to) one piece spans 1 m (then 2, 3.5 m)
//!    past the junction and makes up the difference: exact steering, then
//!    the full exact steering of [`hitch_planner::plan()`], then the
//!    primitive search of 3 (capped at 20,000 expansions) between its ends
//!    — a search-based fallback where the steering fails. The time
//!    limit is checked between guides (the guide's car planner gets what
//!    is left of it), before every piece of a subdivision pass and before
//!    a junction's fallbacks; a steering call in flight is not interrupted,
//!    except that the quick exact steering gets the limit as a deadline
//!    (hitch-planner's `exact::refine_with`, `RefineOptions::deadline`:
//!    it stops within one Newton iteration; the full `plan()` steering of
//!    the junctions and the goal repair run to their end). Measured: `--time-limit 0.05` on
//!    the loading bay used to return the first path after 0.29 s; it now
//!    stops with [`Error::NoPath`] ("time limit reached before a first
//!    feasible path") ≈ 0.10 s after the start (0.24–0.25 s wall for the
//!    whole command, of which 0.15 s is the process and the warm-up of the
//!    Engel tables: 0.15 s wall with `--time-limit 1e-9`).
//! 2. **Direct exact steering**: [`hitch_planner::plan()`] with
//!    [`Method::Exact`] (end error `ε ≤ 1e-9`, joint limit `φ_max`) from the
//!    start to the goal; accepted if [`check_motion`] certifies it. Tried
//!    only when the 2-D grid distance between start and goal (obstacles
//!    excluded) is at most `1.1 ×` the straight distance `+ 1 m` (a failing
//!    call costs up to 1 s).
//! 3. **RRT-Connect** (Kuffner & LaValle 2000; [`rrt`]), the
//!    sampling-based fallback: two trees in `(x, y, θ, φ)`, rooted at the
//!    start and at the goal, the joint limit `|φ| ≤ φ_max`, the bodies and
//!    the robot–trailer distance as configuration-space obstacles. Each
//!    iteration draws a target from a generator seeded by
//!    [`Options::seed`] — with probability 1/10 the other tree's root (goal
//!    bias), else uniform in the bounds, `θ ∈ [0, 2π)`, `φ ∈ [−φ_max,
//!    φ_max]`, redrawn (≤ 100 times) until every clearance is `≥` the
//!    margin — and extends the current tree from its nearest node by one
//!    closed-form primitive `u = (±cos a, sin a)`, `a ∈ {0, ±0.25, ±0.5,
//!    ±0.8}`, for a control time [`rrt::RRT_STEP`] = 1 (the 6 ends nearest
//!    to the target tried in order; the first whose end is in a new cell of
//!    the tree and whose motion the walk below certifies). Nearest by the
//!    weighted distance [`rrt::Metric`],
//!    `d² = Δx² + Δy² + (w_θΔθ)² + (w_φΔφ)²`, `w_θ = 1/tan 0.8 ≈ 0.97 m`
//!    (the arc length of the tightest extension that turns by `Δθ`),
//!    `w_φ = l_t` (a radian of `φ` moves the trailer's axle by `l_t`, and
//!    `φ` relaxes over `l_t` of travel): each term is about the travel a
//!    change of that coordinate costs. (Not the Engel quasi-norm: it is
//!    local to a chart at one end, costs a chart per pair, and grows as
//!    `|Δ|^{1/3}`, `|Δ|^{1/4}` across the heading, where a short primitive
//!    cannot follow anyway.) *Connect*: every new node is first offered to
//!    the other tree by exact steering — its nodes within the gate
//!    `|Δp| ≤ 1.5 m`, `|Δθ| ≤ 0.25`, `|Δφ| ≤ 0.15` (short, cheap gaps for
//!    the steering: small in `φ`, the fourth-order direction), nearest
//!    first, four at a time steered in parallel (rayon) by the first stage
//!    of exact steering (ε ≤ 1e-9, certified), the first certified in that
//!    order wins; else the other tree is extended towards the new node
//!    while it gets closer (≤ 40 steps), each of its new nodes offered
//!    likewise; then the trees swap roles. Goal-tree edges are driven back
//!    with `−u` (the flow of `−u` inverts that of `u`); where that
//!    reverses the trailer (its unstable direction) the bridge's `1e-9`
//!    grows (measured to `3e-6`), so an end missing the goal by `> 1e-9` is
//!    closed by exact steering from one of the last 1–8 call boundaries
//!    ([`rrt`]'s `repair_tail`). The path gets
//!    [`rrt::SHORTCUT_FACTOR`]` × `[`Options::trailer_shortcuts`] shortcut
//!    draws (its detours are long: over seeds 1–20 the median cost fell
//!    from 40.6 to 32.7 on the bay, 46.5 to 39.6 in the corridor, for median times 0.055 → 0.19 s and 0.15 → 0.28 s). The
//!    limit is checked every iteration and every connect step.
//! 4. **Bidirectional search with motion primitives of the true system**
//!    (a search-based fallback): a weighted A* from the start and one
//!    from the goal, expanded alternately, over the primitives
//!    `u = (±cos a, sin a)`, `a ∈ {0, ±0.25, ±0.5}`, for a time
//!    [`PRIMITIVE_TIME`], on cells of `0.4 m × 5° × 0.1 rad` in
//!    `(x, y, θ, φ)`. The primitives are integrated in closed form: `x, y, θ`
//!    are arcs, and `w = tan(φ/2)` obeys the Riccati equation
//!    `w' = A + Bw + Cw²` with constant `A = −u₂(1 + l_r/l_t)/2`,
//!    `B = −u₁/l_t`, `C = −u₂(1 − l_r/l_t)/2`, i.e. `w = p/q` with
//!    `(p, q)' = M(p, q)`, `M = [[B/2, A], [−C, −B/2]]`, whose exponential is
//!    `cosh(λt)I + sinh(λt)M/λ`, `λ² = B²/4 − AC` (cos/sin when `λ² < 0`).
//!    The goal tree stands for motions *into* the goal: a primitive `u`
//!    simulated from a goal-tree node is driven backwards in the plan with
//!    `−u` (the flow of `−u` inverts the flow of `u`). The heuristic is the
//!    larger of the 2-D grid distance of the robot's reference point to the
//!    other tree's root and the Reeds–Shepp length to it at the primitives'
//!    least turning radius `1/tan 0.5` (weight 2; reversing costs 1.5×, a
//!    cusp `2 m + cusp_penalty`). When a new node falls in a coarse cell
//!    (`1 m × 1 m × 15°`) holding a node of the other tree with
//!    `|Δφ| ≤ 0.12`, `|Δθ| ≤ 0.2`, `|Δp| ≤ 1.2 m` (exact steering is short
//!    and cheap for gaps small in `φ`, the fourth-order direction), the gap
//!    to the nearest such node is closed by the first stage of exact
//!    steering (the nilpotent step in 3 pieces refined by
//!    [`hitch_planner::exact::refine`] to `ε ≤ 1e-9`), accepted if
//!    certified; at most 60 attempts and 200,000 expansions.
//! 5. **Shortcut optimization**: pairs of steering-call boundaries
//!    ([`TrailerPlan::calls`]) at most 8 calls apart drawn from a seeded generator
//!    ([`Options::trailer_shortcuts`] draws, in rounds of 4 steered in
//!    parallel with rayon); the stretch is replaced by the exact steering
//!    path (first stage) between its end states when that is certified and
//!    cheaper (`cost + cusp_penalty · cusps`); the round's best candidate
//!    (ties by draw order: independent of the thread count) is kept only if
//!    the re-simulated plan still reaches the goal to `1e-7`.
//!
//! Before 5, a path of Laumond's scheme or of the lattice whose simulated
//! end misses the goal by more than `1e-7` gets the tail repair of
//! RRT-Connect
//! ([`rrt`]'s `repair_tail`: exact steering to the goal from the
//! *simulated* state at one of the last 1–8 call boundaries). A Laumond
//! path's pieces each reach their targets to `1e-9` from their planned
//! starts, but reversing pieces amplify the small offsets of the states
//! they actually start from: one of 50 random bay starts of issue 8's probe
//! (`examples/trailer_random.rs`) ended `1.1e-7` from the goal and was
//! "no path" before this repair. If the repair fails too, `auto` goes on
//! to 2–4 (`laumond` alone reports the error).
//!
//! The plan is re-simulated with the adaptive integrator of
//! `hitch-trailer` (`rtol = atol = 1e-12`) and every segment certified
//! again on that trajectory; the goal error is the max-norm over
//! `(x, y, θ, φ)`, angles mod 2π.
//!
//! Why the guide carries headings and the trailer angle: the steering is
//! small-time local in the sub-Riemannian quasi-norm (cost `≤ 8‖q̃‖`,
//! hitch-planner `tests/locality.rs`), but the quasi-norm of a piece
//! displaced *across* the heading is not small — sideways motion of the
//! aligned rig is the weight-3 direction, `‖q̃‖ ∝ d^{1/3}`: an earlier trial
//! with a 2-D grid path, headings from a shortest path over 5° layers and
//! `φ` interpolated refused every first piece down to 0.10 m (exact cost
//! 7.6; 0.01 m: 3.3). On the guide the pieces are displaced along the
//! heading with the true system's `φ`, and cost about their length.
//! Measured (`cargo run --release -p hitch-world --example trailer_start`,
//! load ≈ 4): the loading bay from `[6, 5, 0, 0]`, robot guide: 18
//! pieces, cost 27.187 (guide 18.63 m; the cusp's junction piece costs
//! 8.0), 1 cusp, arrives reversing (the axle guide: 28.153, 2 cusps, the
//! goal junction nudges forward at the end); the primitive search alone
//! took 14–16 s (cost 28.8) and a direct exact steering call fails there
//! after 0.9 s. The corridor, axle guide: 34 pieces, cost 36.158, 1 cusp
//! (the primitive search: 41.087, 2 cusps); every robot guide's states
//! collide there (the trailer cuts the inner corner).
//!
//! ## No tunnelling: the displacement bound
//!
//! With `|u| = √(u₁² + u₂²)`, every point of the robot's body moves at
//! speed `≤ |u₁| + ρ_r|u₂| ≤ K_r|u|`, `K_r = √(1 + ρ_r²)`
//! (`ρ_r` = [`Footprint::reach`] of the robot). The trailer's axle moves
//! along the trailer's heading at `v = u₁ cos φ − l_r u₂ sin φ` and the
//! heading `θ + φ` turns at `ω = −(u₁ sin φ + l_r u₂ cos φ)/l_t`, so
//! `(v, l_t ω)` is a rotation of `(u₁, l_r u₂)` and
//! `v² + l_t²ω² = u₁² + l_r²u₂² ≤ max(1, l_r)²|u|²`; a point of the
//! trailer's body within `ρ_t` ([`Footprint::reach`]) of the axle moves at
//! `≤ |v| + ρ_t|ω| ≤ K_t|u|`, `K_t = √(1 + ρ_t²/l_t²)·max(1, l_r)`; and
//! `|φ̇| ≤ K_φ|u|`, `K_φ = √(1/l_t² + (1 + l_r/l_t)²)`. Clearances are
//! 1-Lipschitz in the displacement, the joint clearance `φ_max − |φ|` in
//! `φ`, and the distance between the two bodies in the displacement of
//! either, so the walk of [`crate::check`] applies to each of
//! `(c_r, K_r)`, `(c_t, K_t)`, `(c_φ, K_φ)`, `(c_s, K_r + K_t)`: step
//! `δ = min (c − m/2)/(K|u|)`, reject a sample with any `c < m`; the
//! certified lower bound of every clearance over the whole motion is
//! `≥ m/2` (the margin `m` is in metres for the bodies and radians for the
//! joint). The poses come from a closed form (primitives) or a dense output
//! at tolerance `1e-12` (whose interpolation error, `< 1e-9`, is far below
//! `m/2`).

use std::collections::{BinaryHeap, HashMap, HashSet};
use std::time::Instant;

pub mod rrt;

use crate::check::Clearance;
use crate::error::Error;
use crate::geom;
use crate::guide::{self, SteerCall};
use crate::plan::{Options, Progress, grid_neighbours};
use crate::scenario::{Scenario, Vehicle};
use crate::world::{Footprint, World};
use hitch_car::Pose;
use hitch_planner::piece::{Piece, PieceLaw};
use hitch_planner::{Method, PlanOptions};
use hitch_trailer::{ControlLaw, SimOptions, TrailerPose, TrailerRobot, Trajectory, wrap_angle};

/// Duration (= arc length of the controls) of one motion primitive.
pub const PRIMITIVE_TIME: f64 = 0.75;

/// Shortcut candidates steered in parallel per round.
const SHORTCUT_BATCH: usize = 4;

/// Longest stretch (in motions) a shortcut replaces.
const MAX_SHORTCUT_SPAN: usize = 8;

/// Expansion cap of the primitive search (both trees).
const MAX_EXPANSIONS: usize = 200_000;

/// Expansion cap of the local primitive search at a junction of the guide.
const LOCAL_EXPANSIONS: usize = 20_000;

/// Seconds Laumond's scheme may take in [`TrailerMethod::Auto`] before
/// `auto` moves on to direct steering and RRT-Connect (checked where the
/// time limit is: between guides, before pieces and junction fallbacks).
/// Issue 8's probe (`examples/trailer_random.rs`): a bay query with a
/// random goal took 18.7 s, nearly all in the scheme, before RRT-Connect
/// solved it; with the budget ≤ 1.87 s. Shipped scenarios: ≈ 0.14 s.
pub const LAUMOND_BUDGET: f64 = 1.5;

/// Least turning radius of the primitives, `1/tan 0.5` (heuristic only).
const RS_RADIUS: f64 = 1.830_487_721_712_452;

/// The robot with its trailer: kinematics, bodies, joint limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rig {
    /// `l_r`, `l_t`.
    pub robot: TrailerRobot,
    /// The robot's body (frame at its reference point).
    pub body: Footprint,
    /// The trailer's body (frame at its axle, heading `θ + φ`).
    pub trailer: Footprint,
    /// Joint limit `|φ| ≤ φ_max`.
    pub phi_max: f64,
}

impl Rig {
    /// The rig of a trailer vehicle (`None` for a car).
    pub fn of(vehicle: &Vehicle) -> Result<Option<Rig>, Error> {
        match *vehicle {
            Vehicle::Car { .. } => Ok(None),
            Vehicle::Trailer {
                l_r,
                l_t,
                phi_max,
                robot,
                trailer,
            } => Ok(Some(Rig {
                robot: TrailerRobot::new(l_r, l_t)?,
                body: robot,
                trailer,
                phi_max,
            })),
        }
    }

    /// The two bodies' poses at `q`: the robot at `(x, y, θ)`, the trailer
    /// at its axle `(x, y) − l_r u(θ) − l_t u(θ + φ)` with heading `θ + φ`.
    pub fn poses(&self, q: &TrailerPose) -> (Pose, Pose) {
        let (l_r, l_t) = (self.robot.l_r(), self.robot.l_t());
        let (s, c) = q.theta.sin_cos();
        let (st, ct) = (q.theta + q.phi).sin_cos();
        (
            Pose::new(q.x, q.y, q.theta),
            Pose::new(
                q.x - l_r * c - l_t * ct,
                q.y - l_r * s - l_t * st,
                q.theta + q.phi,
            ),
        )
    }

    /// Displacement bounds `(K_r, K_t, K_φ)` per unit `|u|` (module docs).
    pub fn speed_bounds(&self) -> (f64, f64, f64) {
        let (l_r, l_t) = (self.robot.l_r(), self.robot.l_t());
        let k_r = (1.0 + self.body.reach().powi(2)).sqrt();
        // The trailer's axle moves along its heading at |u₁cos φ − l_r u₂ sin φ|
        // and the heading turns at |u₁ sin φ + l_r u₂ cos φ|/l_t: together a
        // rotation of (u₁, l_r u₂) (module docs).
        let k_t = (1.0 + (self.trailer.reach() / l_t).powi(2)).sqrt() * l_r.max(1.0);
        let k_phi = (1.0 / (l_t * l_t) + (1.0 + l_r / l_t).powi(2)).sqrt();
        (k_r, k_t, k_phi)
    }

    /// Clearances at `q`: robot body, trailer body, joint `φ_max − |φ|`,
    /// and the distance between the two bodies (`+∞` unless both are
    /// rectangles).
    pub fn clearances(&self, world: &World, q: &TrailerPose) -> [f64; 4] {
        let (pr, pt) = self.poses(q);
        let cr = world.clearance(&self.body, pr);
        let ct = if cr > 0.0 {
            world.clearance(&self.trailer, pt)
        } else {
            0.0
        };
        let cj = self.phi_max - wrap_angle(q.phi).abs();
        let cs = match (self.body.corners(pr), self.trailer.corners(pt)) {
            (Some(a), Some(b)) => {
                if geom::polygons_overlap(&a, &b) {
                    0.0
                } else {
                    geom::polygon_distance(&a, &b)
                }
            }
            _ => f64::INFINITY,
        };
        [cr, ct, cj, cs]
    }
}

/// One motion of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// Constant controls `(u₁, u₂)` for `duration` (a primitive).
    Constant {
        /// Linear speed.
        u1: f64,
        /// Angular speed.
        u2: f64,
        /// Duration `≥ 0`.
        duration: f64,
    },
    /// A piece of exact steering ([`hitch_planner::piece::Piece`]).
    Steered(Piece),
}

impl Motion {
    /// Duration.
    pub fn duration(&self) -> f64 {
        match self {
            Motion::Constant { duration, .. } => *duration,
            Motion::Steered(p) => p.length,
        }
    }

    /// Bound of `|u|` over the motion (`max(μ, 1)` for a steered piece,
    /// whose controls are `(μa₁, a₂)` with `|a| = 1`).
    pub fn speed_bound(&self) -> f64 {
        match self {
            Motion::Constant { u1, u2, .. } => u1.hypot(*u2),
            Motion::Steered(p) => p.mu.abs().max(1.0),
        }
    }

    /// Sub-Riemannian cost `∫|u| dt`.
    pub fn cost(&self) -> f64 {
        match self {
            Motion::Constant { u1, u2, duration } => u1.hypot(*u2) * duration,
            Motion::Steered(p) => p.weighted_cost(1.0),
        }
    }
}

enum Law {
    Constant(f64, f64),
    Steered(PieceLaw),
}

/// The concatenated control law of a sequence of motions.
pub struct MotionLaw {
    laws: Vec<Law>,
    knots: Vec<f64>,
}

impl MotionLaw {
    /// The law of `motions` (at least one).
    pub fn new(motions: &[Motion]) -> Result<MotionLaw, Error> {
        if motions.is_empty() {
            return Err(Error::Invalid {
                field: "motions".into(),
                reason: "a plan needs at least one motion".into(),
            });
        }
        let mut knots = vec![0.0];
        let mut laws = Vec::with_capacity(motions.len());
        for m in motions {
            let d = m.duration();
            if !(d.is_finite() && d >= 0.0) {
                return Err(Error::Invalid {
                    field: "motions".into(),
                    reason: format!("duration {d} is not finite and ≥ 0"),
                });
            }
            laws.push(match m {
                Motion::Constant { u1, u2, .. } => Law::Constant(*u1, *u2),
                Motion::Steered(p) => Law::Steered(p.law()?),
            });
            knots.push(knots[knots.len() - 1] + d);
        }
        Ok(MotionLaw { laws, knots })
    }

    /// Start times of the motions and the total duration.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }
}

impl ControlLaw for MotionLaw {
    fn segments(&self) -> usize {
        self.laws.len()
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        (self.knots[k], self.knots[k + 1])
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        match &self.laws[k] {
            Law::Constant(a, b) => (*a, *b),
            Law::Steered(l) => l.u(t - self.knots[k]),
        }
    }
}

/// A planned path of the robot with a trailer.
#[derive(Debug, Clone)]
pub struct TrailerPlan {
    /// The rig.
    pub rig: Rig,
    /// Start configuration.
    pub start: TrailerPose,
    /// Goal configuration.
    pub goal: TrailerPose,
    /// The motions, applied one after the other from `start`.
    pub motions: Vec<Motion>,
    /// The end configuration (simulated at `rtol = atol = 1e-12`).
    pub reached: TrailerPose,
    /// `|reached − goal|`, max-norm, angles mod 2π (`≤ 1e-6`).
    pub goal_error: f64,
    /// Sub-Riemannian length `∫√(u₁² + u₂²) dt`.
    pub cost: f64,
    /// Sign changes of `u₁`.
    pub cusps: usize,
    /// Certificate of the body clearances (metres) over the whole path.
    pub clearance: Clearance,
    /// Certified lower bound of `φ_max − |φ|` over the whole path.
    pub joint_clearance: f64,
    /// Planning time, seconds (without the one-off warm-up of the Engel
    /// solver's tables).
    pub seconds: f64,
    /// Exact steering calls.
    pub steer_calls: usize,
    /// Search nodes expanded (both trees; RRT-Connect: nodes of both
    /// trees).
    pub expansions: usize,
    /// Accepted shortcuts.
    pub shortcuts: usize,
    /// Cost before the optimization.
    pub initial_cost: f64,
    /// `true` if the time limit cut the optimization short.
    pub timed_out: bool,
    /// `direct exact steering`, `laumond (guide R = …, pad …)`,
    /// `rrt-connect (N nodes)` or `bidirectional primitives + exact
    /// steering`.
    pub method: String,
    /// The steering calls (and primitives) the motions consist of, in
    /// order: each drives its `from` state to its `to` state.
    pub calls: Vec<SteerCall>,
}

/// The trailer planner's method (`hitch plan --method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TrailerMethod {
    /// Laumond's scheme (at most [`LAUMOND_BUDGET`] seconds), else direct
    /// exact steering when the grid distance
    /// is near the straight one, else RRT-Connect (at most
    /// [`rrt::AUTO_ITERATIONS`] iterations), else the primitive search (the
    /// first that finds a path; module docs).
    #[default]
    Auto,
    /// Laumond's scheme only: guide ([`crate::guide`]), subdivision with
    /// exact steering, shortcuts.
    Laumond,
    /// The bidirectional primitive search only (a search-based
    /// fallback), then shortcuts.
    Lattice,
    /// RRT-Connect (Kuffner & LaValle 2000) over closed-form primitives,
    /// the trees joined by exact steering ([`rrt`]; module docs), then
    /// shortcuts: the sampling-based fallback.
    RrtConnect,
}

impl TrailerMethod {
    /// `auto`, `laumond`, `lattice` or `rrt-connect` (the CLI's
    /// `--method` values).
    pub fn name(self) -> &'static str {
        match self {
            TrailerMethod::Auto => "auto",
            TrailerMethod::Laumond => "laumond",
            TrailerMethod::Lattice => "lattice",
            TrailerMethod::RrtConnect => "rrt-connect",
        }
    }
}

impl TrailerPlan {
    /// The simulated path (`rtol = atol = 1e-12`).
    pub fn trajectory(&self) -> Result<Trajectory, Error> {
        simulate(&self.rig, self.start, &self.motions)
    }

    /// `(t, q)` at a step `≤ dt` on every motion (both ends included).
    pub fn sample(&self, dt: f64) -> Result<Vec<(f64, TrailerPose)>, Error> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::Invalid {
                field: "dt".into(),
                reason: format!("{dt} is not a positive number"),
            });
        }
        let law = MotionLaw::new(&self.motions)?;
        let tr = self.trajectory()?;
        let mut out = Vec::new();
        let k = law.knots();
        for w in k.windows(2) {
            let n = ((w[1] - w[0]) / dt).ceil().max(1.0) as usize;
            for i in 0..=n {
                let t = (w[0] + (w[1] - w[0]) * i as f64 / n as f64).min(k[k.len() - 1]);
                out.push((t, tr.pose_at(t)?));
            }
        }
        Ok(out)
    }
}

fn simulate(rig: &Rig, start: TrailerPose, motions: &[Motion]) -> Result<Trajectory, Error> {
    let law = MotionLaw::new(motions)?;
    let o = SimOptions::default().with_tolerance(1e-12);
    Ok(rig.robot.simulate_with(start, &law, &o)?)
}

/// Certificate of one motion (module docs): body clearance, joint
/// clearance.
#[derive(Debug, Clone, Copy)]
struct Cert {
    body: Clearance,
    joint: f64,
}

/// The certified walk over `t ∈ [0, duration]` for poses from `pose_at`.
fn walk(
    world: &World,
    rig: &Rig,
    margin: f64,
    duration: f64,
    speed: f64,
    mut pose_at: impl FnMut(f64) -> Option<TrailerPose>,
) -> Option<Cert> {
    if !(margin.is_finite() && margin > 0.0 && duration.is_finite() && duration >= 0.0) {
        return None;
    }
    let (k_r, k_t, k_phi) = rig.speed_bounds();
    let speed = speed.max(1e-12);
    let ks = [k_r * speed, k_t * speed, k_phi * speed, (k_r + k_t) * speed];
    let mut body = Clearance::NONE;
    let mut joint = f64::INFINITY;
    let mut t = 0.0;
    loop {
        let q = pose_at(t)?;
        let c = rig.clearances(world, &q);
        body.samples += 1;
        if c.iter().any(|v| v.is_nan() || *v < margin) {
            return None;
        }
        let cb = c[0].min(c[1]);
        body.sampled = body.sampled.min(cb);
        if t >= duration {
            body.certified = body.certified.min(cb);
            joint = joint.min(c[2]);
            return Some(Cert { body, joint });
        }
        let mut delta = duration - t;
        for (ci, ki) in c.iter().zip(ks) {
            // The factor 1 − 1e-9 keeps the certified bound ≥ m/2 under rounding.
            delta = delta.min((ci - 0.5 * margin) / ki * (1.0 - 1e-9));
        }
        body.certified = body
            .certified
            .min(c[0] - delta * ks[0])
            .min(c[1] - delta * ks[1]);
        joint = joint.min(c[2] - delta * ks[2]);
        t = if duration - t - delta <= 1e-12 * (1.0 + duration) {
            duration
        } else {
            t + delta
        };
    }
}

/// Certifies `motions` from `start` on the trajectory simulated at
/// tolerance `1e-12`: `Some((body clearance, joint clearance, end pose))`
/// if every sample of every motion keeps all clearances `≥ margin` (module
/// docs: then the whole path keeps them `≥ margin/2`).
pub fn check_motion(
    world: &World,
    rig: &Rig,
    start: TrailerPose,
    motions: &[Motion],
    margin: f64,
) -> Option<(Clearance, f64, TrailerPose)> {
    let tr = simulate(rig, start, motions).ok()?;
    let law = MotionLaw::new(motions).ok()?;
    let mut body = Clearance::NONE;
    let mut joint = f64::INFINITY;
    for (m, w) in motions.iter().zip(law.knots().windows(2)) {
        let t0 = w[0];
        let c = walk(world, rig, margin, m.duration(), m.speed_bound(), |t| {
            tr.pose_at((t0 + t).min(w[1])).ok()
        })?;
        body = body.merge(c.body);
        joint = joint.min(c.joint);
    }
    Some((body, joint, tr.end()))
}

/// Closed-form end state of the constant control `(u1, u2)` for time `t`
/// from `q` (module docs).
pub fn primitive_pose(
    robot: &TrailerRobot,
    q: &TrailerPose,
    u1: f64,
    u2: f64,
    t: f64,
) -> TrailerPose {
    let th = q.theta + u2 * t;
    let (x, y) = if (u2 * t).abs() < 1e-9 {
        // Second-order expansion of the arc (error O((u2 t)^3 u1 t)).
        let a = q.theta + 0.5 * u2 * t;
        (q.x + u1 * t * a.cos(), q.y + u1 * t * a.sin())
    } else {
        let r = u1 / u2;
        (
            q.x + r * (th.sin() - q.theta.sin()),
            q.y - r * (th.cos() - q.theta.cos()),
        )
    };
    let (l_r, l_t) = (robot.l_r(), robot.l_t());
    let a = -0.5 * u2 * (1.0 + l_r / l_t);
    let b = -u1 / l_t;
    let c = -0.5 * u2 * (1.0 - l_r / l_t);
    let lam2 = 0.25 * b * b - a * c;
    // exp(Mt) = ch·I + sh·M with ch = cosh(λt), sh = sinh(λt)/λ.
    let (ch, sh) = if lam2 > 1e-14 {
        let l = lam2.sqrt();
        ((l * t).cosh(), (l * t).sinh() / l)
    } else if lam2 < -1e-14 {
        let l = (-lam2).sqrt();
        ((l * t).cos(), (l * t).sin() / l)
    } else {
        (1.0 + 0.5 * lam2 * t * t, t * (1.0 + lam2 * t * t / 6.0))
    };
    let ph = wrap_angle(q.phi);
    let (p0, q0) = (0.5 * ph).sin_cos();
    let p = (ch + sh * 0.5 * b) * p0 + sh * a * q0;
    let qq = -sh * c * p0 + (ch - sh * 0.5 * b) * q0;
    let phi = 2.0 * p.atan2(qq);
    // Keep φ continuous with the start (the unwrapped start value).
    let phi = q.phi + wrap_angle(phi - ph);
    TrailerPose::new(x, y, th, phi)
}

/// SplitMix64 (deterministic across platforms).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
    /// Uniform in `[0, 1)` (53 bits).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// 2-D grid distance field (8-connected Dijkstra) to `to` over cells whose
/// centre clearance is `≥ r`; `+∞` where unreachable.
struct Field {
    b: [f64; 4],
    h: f64,
    nx: usize,
    ny: usize,
    d: Vec<f64>,
}

impl Field {
    fn new(world: &World, to: [f64; 2], r: f64) -> Field {
        let b = world.bounds();
        let (wx, wy) = (b[2] - b[0], b[3] - b[1]);
        let mut h = 0.25;
        if (wx / h) * (wy / h) > 250_000.0 {
            h = (wx * wy / 250_000.0).sqrt();
        }
        let nx = ((wx / h).ceil() as usize).max(1);
        let ny = ((wy / h).ceil() as usize).max(1);
        let center = |k: usize| {
            [
                b[0] + ((k % nx) as f64 + 0.5) * h,
                b[1] + ((k / nx) as f64 + 0.5) * h,
            ]
        };
        let free: Vec<bool> = (0..nx * ny)
            .map(|k| world.disk_clearance(center(k), 0.0) >= r)
            .collect();
        let mut f = Field {
            b,
            h,
            nx,
            ny,
            d: vec![f64::INFINITY; nx * ny],
        };
        let s = f.cell(to);
        let mut heap = BinaryHeap::new();
        f.d[s] = 0.0;
        heap.push(Open { f: 0.0, idx: s });
        while let Some(Open { f: dk, idx }) = heap.pop() {
            if dk > f.d[idx] {
                continue;
            }
            for (nk, step) in grid_neighbours(idx, nx, ny, h) {
                if !free[nk] {
                    continue;
                }
                let nd = dk + step;
                if nd < f.d[nk] {
                    f.d[nk] = nd;
                    heap.push(Open { f: nd, idx: nk });
                }
            }
        }
        f
    }

    fn cell(&self, p: [f64; 2]) -> usize {
        let i = (((p[0] - self.b[0]) / self.h).floor().max(0.0) as usize).min(self.nx - 1);
        let j = (((p[1] - self.b[1]) / self.h).floor().max(0.0) as usize).min(self.ny - 1);
        j * self.nx + i
    }

    fn at(&self, p: [f64; 2]) -> f64 {
        self.d[self.cell(p)]
    }
}

#[derive(Clone, Copy)]
struct Open {
    f: f64,
    idx: usize,
}

impl PartialEq for Open {
    fn eq(&self, o: &Self) -> bool {
        self.f.total_cmp(&o.f).is_eq() && self.idx == o.idx
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    // Min-heap on f, ties by index (deterministic).
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        o.f.total_cmp(&self.f).then(o.idx.cmp(&self.idx))
    }
}

struct Node {
    q: TrailerPose,
    g: f64,
    parent: usize,
    /// Primitive from the parent (`usize::MAX` for the root).
    prim: usize,
}

struct Tree {
    nodes: Vec<Node>,
    heap: BinaryHeap<Open>,
    cells: HashMap<(i64, i64, i64, i64), usize>,
    coarse: HashMap<(i64, i64, i64), Vec<usize>>,
    field: Field,
}

fn key(q: &TrailerPose) -> (i64, i64, i64, i64) {
    let th = q.theta.rem_euclid(std::f64::consts::TAU);
    (
        (q.x / 0.4).floor() as i64,
        (q.y / 0.4).floor() as i64,
        ((th / 5f64.to_radians()).round() as i64) % 72,
        (wrap_angle(q.phi) / 0.1).round() as i64,
    )
}

fn coarse_key(q: &TrailerPose) -> (i64, i64, i64) {
    let th = q.theta.rem_euclid(std::f64::consts::TAU);
    (
        q.x.floor() as i64,
        q.y.floor() as i64,
        ((th / 15f64.to_radians()).round() as i64) % 24,
    )
}

fn primitives() -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    for s in [1.0, -1.0] {
        for a in [0.0f64, 0.25, -0.25, 0.5, -0.5] {
            v.push((s * a.cos(), a.sin()));
        }
    }
    v
}

struct Ctx<'a> {
    world: &'a World,
    rig: Rig,
    opt: &'a Options,
    t0: Instant,
    calls: usize,
    progress: Option<Progress<'a>>,
}

impl Ctx<'_> {
    fn report(&self, stage: &str, f: f64) {
        if let Some(p) = self.progress {
            p(stage, f);
        }
    }
}

/// The instant `t0 + limit` (`None` without a limit or if it overflows).
pub(crate) fn deadline_of(t0: Instant, limit: Option<f64>) -> Option<Instant> {
    let d = std::time::Duration::try_from_secs_f64(limit?).ok()?;
    t0.checked_add(d)
}

impl Ctx<'_> {
    /// The time limit as an instant (see [`deadline_of`]).
    fn deadline(&self) -> Option<Instant> {
        deadline_of(self.t0, self.opt.time_limit)
    }

    fn out_of_time(&self) -> bool {
        self.opt
            .time_limit
            .is_some_and(|t| self.t0.elapsed().as_secs_f64() > t)
    }

    /// Exact steering `a → b` with the joint limit, certified.
    fn steer(&mut self, a: &TrailerPose, b: &TrailerPose) -> Option<Vec<Motion>> {
        self.calls += 1;
        let o = PlanOptions {
            method: Method::Exact,
            phi_max: Some(self.rig.phi_max),
            seed: self.opt.seed,
            ..PlanOptions::default()
        };
        let p = hitch_planner::plan(&self.rig.robot, a, b, &o).ok()?;
        let m: Vec<Motion> = p.pieces.iter().map(|x| Motion::Steered(*x)).collect();
        check_motion(self.world, &self.rig, *a, &m, self.opt.margin)?;
        Some(m)
    }

    /// [`quick_steer`], counted.
    fn steer_quick(&mut self, a: &TrailerPose, b: &TrailerPose) -> Option<Vec<Motion>> {
        self.calls += 1;
        quick_steer(
            self.world,
            &self.rig,
            self.opt.margin,
            a,
            b,
            self.deadline(),
        )
    }
}

/// The first stage of exact steering only (fails fast, ≈ 1–10 ms): the
/// nilpotent step in the corrected chart split in 3 pieces, refined by
/// [`hitch_planner::exact::refine_with`] to `ε ≤ 1e-9`, certified by
/// [`check_motion`] (joint limit included). `deadline` (the planner's time
/// limit) stops the refinement within one Newton iteration once passed
/// (`None` when the caller must finish, e.g. the goal repair).
pub(crate) fn quick_steer(
    world: &World,
    rig: &Rig,
    margin: f64,
    a: &TrailerPose,
    b: &TrailerPose,
    deadline: Option<Instant>,
) -> Option<Vec<Motion>> {
    let robot = &rig.robot;
    let st = hitch_planner::step::nilpotent_step(
        robot,
        a,
        b,
        hitch_trailer::coords::Coords::Privileged,
        1.0,
    )
    .ok()?;
    let pieces = st.piece.split(3).ok()?;
    let ro = hitch_planner::exact::RefineOptions {
        deadline,
        ..Default::default()
    };
    let r = hitch_planner::exact::refine_with(robot, *a, *b, &pieces, &ro).ok()?;
    if !hitch_planner::plan::reached(r.error) {
        return None;
    }
    let m: Vec<Motion> = r.pieces.iter().map(|x| Motion::Steered(*x)).collect();
    check_motion(world, rig, *a, &m, margin)?;
    Some(m)
}

/// Exact steering `a → b` ([`hitch_planner::plan()`], [`Method::Exact`],
/// joint limit `φ_max`, seed 0), certified by [`check_motion`].
pub(crate) fn exact_steer(
    world: &World,
    rig: &Rig,
    margin: f64,
    a: &TrailerPose,
    b: &TrailerPose,
) -> Option<Vec<Motion>> {
    let o = PlanOptions {
        method: Method::Exact,
        phi_max: Some(rig.phi_max),
        ..PlanOptions::default()
    };
    let p = hitch_planner::plan(&rig.robot, a, b, &o).ok()?;
    let m: Vec<Motion> = p.pieces.iter().map(|x| Motion::Steered(*x)).collect();
    check_motion(world, rig, *a, &m, margin)?;
    Some(m)
}

/// The motions and calls unchanged if their simulated end is within
/// `1e-7` of the goal, else [`rrt::repair_tail`]'s repair (module docs: a
/// Laumond path's reversing pieces amplify the offsets of their starts).
fn close_goal_error(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    motions: Vec<Motion>,
    calls: Vec<SteerCall>,
) -> Result<(Vec<Motion>, Vec<SteerCall>), Error> {
    let end = simulate(&cx.rig, start, &motions)?.end();
    if hitch_planner::piece::pose_error(&end, &goal) <= 1e-7 {
        return Ok((motions, calls));
    }
    rrt::repair_tail(cx, start, goal, motions, calls)
}

/// Plans the scenario's robot with its trailer (module docs).
pub fn plan_scenario(scenario: &Scenario, options: &Options) -> Result<TrailerPlan, Error> {
    plan_scenario_with_progress(scenario, options, None)
}

/// [`plan_scenario`] with progress reports.
pub fn plan_scenario_with_progress(
    scenario: &Scenario,
    options: &Options,
    progress: Option<Progress>,
) -> Result<TrailerPlan, Error> {
    let Some(rig) = Rig::of(&scenario.vehicle)? else {
        return Err(Error::Unsupported(
            "hitch_world::trailer plans trailer vehicles; use plan::plan for a car".into(),
        ));
    };
    let pose = |s: &crate::scenario::State| {
        TrailerPose::new(s.pose.x, s.pose.y, s.pose.theta, s.phi.unwrap_or(0.0))
    };
    plan_trailer_with(
        &scenario.world,
        &rig,
        pose(&scenario.start),
        pose(&scenario.goal),
        options,
        progress,
    )
}

/// Plans `rig` from `start` to `goal` in `world` (module docs).
pub fn plan_trailer(
    world: &World,
    rig: &Rig,
    start: TrailerPose,
    goal: TrailerPose,
    options: &Options,
) -> Result<TrailerPlan, Error> {
    plan_trailer_with(world, rig, start, goal, options, None)
}

fn plan_trailer_with(
    world: &World,
    rig: &Rig,
    start: TrailerPose,
    goal: TrailerPose,
    options: &Options,
    progress: Option<Progress>,
) -> Result<TrailerPlan, Error> {
    rig.body.validate("vehicle.robot")?;
    rig.trailer.validate("vehicle.trailer")?;
    if !(rig.phi_max.is_finite() && rig.phi_max > 0.0 && rig.phi_max < std::f64::consts::PI) {
        return Err(Error::Invalid {
            field: "vehicle.phi_max".into(),
            reason: format!("{} is not in (0, π)", rig.phi_max),
        });
    }
    if !(options.margin.is_finite() && options.margin > 0.0) {
        return Err(Error::Invalid {
            field: "margin".into(),
            reason: format!("{} is not a positive number", options.margin),
        });
    }
    for (field, q) in [("start", &start), ("goal", &goal)] {
        if !q.to_array().iter().all(|v| v.is_finite()) {
            return Err(Error::Invalid {
                field: field.into(),
                reason: "not finite".into(),
            });
        }
        if rig.clearances(world, q).iter().any(|c| *c < options.margin) {
            return Err(Error::Collides {
                field,
                what: format!(
                    "a clearance (bodies, joint limit, robot–trailer) is below the margin {} m",
                    options.margin
                ),
            });
        }
    }
    hitch_planner::warm_up();
    let t0 = Instant::now();
    let mut cx = Ctx {
        world,
        rig: *rig,
        opt: options,
        t0,
        calls: 0,
        progress,
    };
    let mut expansions = 0;
    let method_opt = options.trailer_method;
    // Laumond's scheme; then (auto) direct exact steering, only where the
    // 2-D grid distance is close to the straight one (an exact steering
    // call that fails costs up to 1 s; cells with positive clearance:
    // `disk_clearance` is 0 inside obstacles); then the primitive search.
    let mut found: Option<(Vec<Motion>, Vec<SteerCall>, String)> = None;
    if method_opt == TrailerMethod::RrtConnect {
        cx.report("rrt-connect", 0.0);
        let (groups, nodes) = rrt::rrt_connect(&mut cx, start, goal, rrt::RRT_ITERATIONS)?;
        expansions = nodes;
        let (m, c) = calls_of_groups(rig, start, goal, groups)?;
        let (m, c) = rrt::repair_tail(&mut cx, start, goal, m, c)?;
        found = Some((m, c, format!("rrt-connect ({nodes} nodes)")));
    }
    if method_opt == TrailerMethod::Auto || method_opt == TrailerMethod::Laumond {
        cx.report("laumond", 0.0);
        let budget = (method_opt == TrailerMethod::Auto).then_some(LAUMOND_BUDGET);
        found = laumond(&mut cx, &start, &goal, budget);
        // A Laumond path missing the goal by more than 1e-7 gets the tail
        // repair; if that fails, `auto` goes on to the other methods.
        let mut repair_error = None;
        if let Some((m, c, name)) = found.take() {
            match close_goal_error(&mut cx, start, goal, m, c) {
                Ok((m, c)) => found = Some((m, c, name)),
                Err(e) => repair_error = Some(e),
            }
        }
        if let (None, Some(e), TrailerMethod::Laumond) = (&found, repair_error, method_opt) {
            return Err(e);
        }
        if found.is_none() && method_opt == TrailerMethod::Laumond {
            return Err(Error::NoPath {
                reason: if cx.out_of_time() {
                    format!(
                        "time limit reached before a first feasible path (laumond, {} exact steering calls)",
                        cx.calls
                    )
                } else {
                    "laumond: no guide could be subdivided into certified exact steering pieces (try --method rrt-connect or lattice)".into()
                },
            });
        }
    }
    if found.is_none() && method_opt == TrailerMethod::Auto && !cx.out_of_time() {
        cx.report("exact steering", 0.0);
        let field = Field::new(world, [goal.x, goal.y], 1e-6);
        let straight = (goal.x - start.x).hypot(goal.y - start.y);
        if field.at([start.x, start.y]) <= 1.1 * straight + 1.0
            && let Some(m) = cx.steer(&start, &goal)
        {
            let call = SteerCall {
                first: 0,
                len: m.len(),
                from: start,
                to: goal,
            };
            found = Some((m, vec![call], "direct exact steering".into()));
        }
    }
    if found.is_none() && method_opt == TrailerMethod::Auto {
        cx.report("rrt-connect", 0.0);
        match rrt::rrt_connect(&mut cx, start, goal, rrt::AUTO_ITERATIONS) {
            Ok((groups, nodes)) => {
                expansions = nodes;
                let (m, c) = calls_of_groups(rig, start, goal, groups)?;
                if let Ok((m, c)) = rrt::repair_tail(&mut cx, start, goal, m, c) {
                    found = Some((m, c, format!("rrt-connect ({nodes} nodes)")));
                }
            }
            // Out of time: the lattice reports the limit.
            Err(Error::NoPath { .. }) => {}
            Err(e) => return Err(e),
        }
    }
    let (mut motions, mut calls, method) = match found {
        Some(f) => f,
        None => {
            let groups = search(&mut cx, start, goal, &mut expansions, MAX_EXPANSIONS, 2.0)?;
            let (m, c) = calls_of_groups(rig, start, goal, groups)?;
            (
                m,
                c,
                "bidirectional primitives + exact steering".to_string(),
            )
        }
    };
    let recheck = |m: &[Motion]| {
        check_motion(world, rig, start, m, options.margin).ok_or_else(|| Error::NoPath {
            reason: "internal: the assembled path failed its re-check".into(),
        })
    };
    if method.starts_with("bidirectional") {
        (motions, calls) = close_goal_error(&mut cx, start, goal, motions, calls)?;
    }
    let (_, _, end) = recheck(&motions)?;
    if hitch_planner::piece::pose_error(&end, &goal) > 1e-7 {
        return Err(Error::NoPath {
            reason: format!(
                "the assembled path ends {:.1e} from the goal",
                hitch_planner::piece::pose_error(&end, &goal)
            ),
        });
    }
    let cost_of = |m: &[Motion]| {
        m.iter().map(Motion::cost).sum::<f64>() + options.cusp_penalty * cusps(m) as f64
    };
    let initial_cost: f64 = motions.iter().map(Motion::cost).sum();
    // Shortcut optimization between steering-call boundaries, in rounds of
    // SHORTCUT_BATCH candidates steered in parallel (rayon); the best
    // accepted candidate of a round (largest gain, ties by draw order)
    // wins, so the result does not depend on the number of threads.
    let mut rng = Rng(options.seed ^ 0x0074_7261_696c_6572);
    let mut shortcuts = 0;
    let mut timed_out = false;
    let mut best = cost_of(&motions);
    // RRT-Connect's paths wander: they get rrt::SHORTCUT_FACTOR times the draws.
    let draws = if method.starts_with("rrt-connect") {
        options.trailer_shortcuts * rrt::SHORTCUT_FACTOR
    } else {
        options.trailer_shortcuts
    };
    let mut left = draws;
    while left > 0 {
        if cx.out_of_time() {
            timed_out = true;
            break;
        }
        let n = calls.len();
        if n < 2 {
            break;
        }
        cx.report("shortcuts", 1.0 - left as f64 / draws.max(1) as f64);
        let first = |c: usize| calls.get(c).map_or(motions.len(), |k| k.first);
        // Draw the round's candidates (calls ci..cj, qa, qb, old cost).
        let mut cands = Vec::new();
        while cands.len() < SHORTCUT_BATCH && left > 0 {
            left -= 1;
            let (mut i, mut j) = (rng.below(n + 1), rng.below(n + 1));
            if i > j {
                std::mem::swap(&mut i, &mut j);
            }
            j = j.min(i + MAX_SHORTCUT_SPAN);
            if j < i + 2 {
                continue;
            }
            let old = cost_of(&motions[first(i)..first(j)]);
            let (qa, qb) = (calls[i].from, calls[j - 1].to);
            // |ẋ| ≤ |u|: the straight distance bounds any bridge's cost below.
            if (qb.x - qa.x).hypot(qb.y - qa.y) >= old - 0.05 {
                continue;
            }
            cands.push((i, j, qa, qb, old));
        }
        cx.calls += cands.len();
        let bridges: Vec<Option<Vec<Motion>>> = {
            use rayon::prelude::*;
            cands
                .par_iter()
                .map(|&(_, _, qa, qb, _)| {
                    // Past the limit a candidate is skipped (the round then
                    // keeps the best of those steered).
                    if options
                        .time_limit
                        .is_some_and(|t| t0.elapsed().as_secs_f64() > t)
                    {
                        return None;
                    }
                    quick_steer(
                        world,
                        rig,
                        options.margin,
                        &qa,
                        &qb,
                        deadline_of(t0, options.time_limit),
                    )
                })
                .collect()
        };
        let mut pick: Option<(f64, Vec<Motion>, Vec<SteerCall>)> = None;
        for (&(i, j, qa, qb, old), bridge) in cands.iter().zip(bridges) {
            let Some(bridge) = bridge else { continue };
            if cost_of(&bridge) >= old - 1e-9 {
                continue;
            }
            let (mi, mj) = (first(i), first(j));
            let mut cand: Vec<Motion> = motions[..mi].to_vec();
            let mut cc: Vec<SteerCall> = calls[..i].to_vec();
            cc.push(SteerCall {
                first: mi,
                len: bridge.len(),
                from: qa,
                to: qb,
            });
            let shift = mi + bridge.len();
            cand.extend(bridge);
            cand.extend_from_slice(&motions[mj..]);
            cc.extend(calls[j..].iter().map(|k| SteerCall {
                first: k.first - mj + shift,
                ..*k
            }));
            let c = cost_of(&cand);
            if c >= best - 1e-9 || pick.as_ref().is_some_and(|p| c >= p.0) {
                continue;
            }
            if let Some((_, _, e)) = check_motion(world, rig, start, &cand, options.margin)
                && hitch_planner::piece::pose_error(&e, &goal) <= 1e-7
            {
                pick = Some((c, cand, cc));
            }
        }
        if let Some((c, cand, cc)) = pick {
            best = c;
            motions = cand;
            calls = cc;
            shortcuts += 1;
        }
    }
    let (clearance, joint, reached) = check_motion(world, rig, start, &motions, options.margin)
        .ok_or_else(|| Error::NoPath {
            reason: "internal: the optimized path failed its re-check".into(),
        })?;
    Ok(TrailerPlan {
        rig: *rig,
        start,
        goal,
        reached,
        goal_error: hitch_planner::piece::pose_error(&reached, &goal),
        cost: motions.iter().map(Motion::cost).sum(),
        cusps: cusps(&motions),
        motions,
        clearance,
        joint_clearance: joint,
        seconds: t0.elapsed().as_secs_f64(),
        steer_calls: cx.calls,
        expansions,
        shortcuts,
        initial_cost,
        timed_out,
        method,
        calls,
    })
}

/// Laumond's scheme (module docs): the robot guides ([`guide::GUIDES`])
/// and the axle guides ([`guide::AXLE_GUIDES`]) as two candidates run in
/// parallel (`rayon::join`); within each the guides are tried in order and
/// the first that subdivides wins; of the two results the cheaper
/// (`cost + cusp_penalty · cusps`, ties: the robot guide) is kept — the
/// same on any number of threads. (Planning the robot guides themselves in
/// parallel and keeping the cheaper was measured slower on the loading bay
/// from `[6, 5, 0, 0]`, 0.69–0.78 s against 0.17 s for the same path: the
/// second guide's junction needed the primitive search and competed for
/// the two cores.)
fn laumond(cx: &mut Ctx, start: &TrailerPose, goal: &TrailerPose, budget: Option<f64>) -> Found {
    let (world, rig, t0) = (cx.world, cx.rig, cx.t0);
    // `auto`: the scheme stops at the budget as at the time limit.
    let capped = Options {
        time_limit: match (cx.opt.time_limit, budget) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        },
        ..*cx.opt
    };
    let opt = &capped;
    let run = |axle: bool| first_guide(world, &rig, opt, t0, start, goal, axle);
    let ((a, na), (b, nb)) = rayon::join(|| run(false), || run(true));
    cx.calls += na + nb;
    let score =
        |m: &[Motion]| m.iter().map(Motion::cost).sum::<f64>() + opt.cusp_penalty * cusps(m) as f64;
    match (a, b) {
        (Some(a), Some(b)) => Some(if score(&b.0) < score(&a.0) { b } else { a }),
        (a, b) => a.or(b),
    }
}

/// A first path: motions, steering calls, method name.
type Found = Option<(Vec<Motion>, Vec<SteerCall>, String)>;

/// The first guide of one kind (robot or axle) that subdivides (see
/// [`laumond`]), with the number of steering calls made.
fn first_guide(
    world: &World,
    rig: &Rig,
    opt: &Options,
    t0: Instant,
    start: &TrailerPose,
    goal: &TrailerPose,
    axle: bool,
) -> (Found, usize) {
    let list: &[(f64, f64)] = if axle {
        &guide::AXLE_GUIDES
    } else {
        &guide::GUIDES
    };
    let mut calls = 0;
    let late = || {
        opt.time_limit
            .is_some_and(|t| t0.elapsed().as_secs_f64() > t)
    };
    for &gp in list {
        if late() {
            break;
        }
        // The car planner of the guide gets what is left of the limit.
        let gopt = Options {
            time_limit: opt
                .time_limit
                .map(|t| (t - t0.elapsed().as_secs_f64()).max(1e-9)),
            ..*opt
        };
        let g = if axle {
            guide::axle_guide(world, rig, start, goal, gp, &gopt)
        } else {
            guide::guide(world, rig, start, goal, gp, &gopt)
        };
        let Some(g) = g else {
            continue;
        };
        // The local fallback at a junction: the primitive search between
        // the ends of the spanning piece (its own context: no progress).
        let mut local = |a: &TrailerPose, b: &TrailerPose| {
            let mut lcx = Ctx {
                world,
                rig: *rig,
                opt,
                t0,
                calls: 0,
                progress: None,
            };
            let mut e = 0;
            search(&mut lcx, *a, *b, &mut e, LOCAL_EXPANSIONS, 2.0)
                .ok()
                .map(|g| g.into_iter().flatten().collect::<Vec<Motion>>())
        };
        let (got, n) = guide::subdivide(
            world,
            rig,
            opt.margin,
            &g,
            &mut guide::Hooks {
                local: &mut local,
                out_of_time: &late,
                deadline: deadline_of(t0, opt.time_limit),
            },
        );
        calls += n;
        // (An empty subdivision — start = goal on the guide — is left to
        // the other methods.)
        if let Some((m, c)) = got.filter(|(m, _)| !m.is_empty()) {
            let name = format!(
                "laumond ({}guide R = {} m, pad {} m: {:.2} m, {} cusps; {} pieces)",
                if g.axle { "axle " } else { "" },
                g.params.0,
                g.params.1,
                g.length,
                g.cusps,
                c.len()
            );
            return (Some((m, c, name)), calls);
        }
    }
    (None, calls)
}

/// The motions and calls of the primitive search's groups (a primitive, or
/// a bridge of exact steering); each call's ends from the simulated path
/// (the last one: the goal).
fn calls_of_groups(
    rig: &Rig,
    start: TrailerPose,
    goal: TrailerPose,
    groups: Vec<Vec<Motion>>,
) -> Result<(Vec<Motion>, Vec<SteerCall>), Error> {
    let motions: Vec<Motion> = groups.iter().flatten().copied().collect();
    let tr = simulate(rig, start, &motions)?;
    let law = MotionLaw::new(&motions)?;
    let mut calls = Vec::with_capacity(groups.len());
    let mut first = 0;
    let mut from = start;
    for (k, g) in groups.iter().enumerate() {
        let end = first + g.len();
        let to = if k + 1 == groups.len() {
            goal
        } else {
            tr.pose_at(law.knots()[end])?
        };
        calls.push(SteerCall {
            first,
            len: g.len(),
            from,
            to,
        });
        first = end;
        from = to;
    }
    Ok((motions, calls))
}

/// Sign changes of `u₁` along the motions (steered pieces sampled every
/// `1e-2`).
pub fn cusps(motions: &[Motion]) -> usize {
    let mut last = 0.0f64;
    let mut n = 0;
    let mut see = |u1: f64| {
        if u1.abs() > 1e-12 {
            if last != 0.0 && u1.signum() != last.signum() {
                n += 1;
            }
            last = u1;
        }
    };
    for m in motions {
        match m {
            Motion::Constant { u1, duration, .. } => {
                if *duration > 0.0 {
                    see(*u1)
                }
            }
            Motion::Steered(p) => {
                if let Ok(l) = p.law() {
                    let k = ((p.length / 1e-2).ceil() as usize).max(1);
                    for i in 0..=k {
                        see(l.u(p.length * i as f64 / k as f64).0);
                    }
                }
            }
        }
    }
    n
}

/// Bidirectional weighted A* over the primitives; gaps closed by exact
/// steering (module docs).
fn search(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    expansions: &mut usize,
    max_expansions: usize,
    w: f64,
) -> Result<Vec<Vec<Motion>>, Error> {
    const MAX_CONNECT: usize = 60;
    let prims = primitives();
    let rig = cx.rig;
    let r = rig.body.inner_radius().min(rig.trailer.inner_radius());
    let new_tree = |root: TrailerPose, to: &TrailerPose| {
        let field = Field::new(cx.world, [to.x, to.y], r);
        let mut t = Tree {
            nodes: vec![Node {
                q: root,
                g: 0.0,
                parent: usize::MAX,
                prim: usize::MAX,
            }],
            heap: BinaryHeap::new(),
            cells: HashMap::new(),
            coarse: HashMap::new(),
            field,
        };
        t.cells.insert(key(&root), 0);
        t.coarse.entry(coarse_key(&root)).or_default().push(0);
        t.heap.push(Open { f: 0.0, idx: 0 });
        t
    };
    let mut trees = [new_tree(start, &goal), new_tree(goal, &start)];
    let mut tried: HashSet<(usize, usize)> = HashSet::new();
    let mut connects = 0;
    let mut turn = 0;
    loop {
        if cx.out_of_time() {
            return Err(Error::NoPath {
                reason: format!(
                    "time limit reached before a first feasible path ({} expansions, {} exact steering calls)",
                    *expansions, cx.calls
                ),
            });
        }
        if *expansions >= max_expansions || connects >= MAX_CONNECT {
            break;
        }
        let side = if trees[turn].heap.is_empty() {
            1 - turn
        } else {
            turn
        };
        turn = 1 - turn;
        let Some(Open { idx, .. }) = trees[side].heap.pop() else {
            break;
        };
        *expansions += 1;
        if (*expansions).is_multiple_of(1024) {
            cx.report("search", *expansions as f64 / max_expansions as f64);
        }
        let (q, g, parent_prim) = {
            let n = &trees[side].nodes[idx];
            (n.q, n.g, n.prim)
        };
        for (pi, &(u1, u2)) in prims.iter().enumerate() {
            let q1 = primitive_pose(&rig.robot, &q, u1, u2, PRIMITIVE_TIME);
            let k = key(&q1);
            if trees[side].cells.contains_key(&k) {
                continue;
            }
            let ok = walk(cx.world, &rig, cx.opt.margin, PRIMITIVE_TIME, 1.0, |t| {
                Some(primitive_pose(&rig.robot, &q, u1, u2, t))
            });
            if ok.is_none() {
                continue;
            }
            let mut step = PRIMITIVE_TIME;
            if u1 < 0.0 {
                step *= 1.5;
            }
            if parent_prim != usize::MAX && (prims[parent_prim].0 > 0.0) != (u1 > 0.0) {
                step += 2.0 + cx.opt.cusp_penalty;
            }
            let g1 = g + step;
            let h = trees[side].field.at([q1.x, q1.y]);
            if !h.is_finite() {
                continue;
            }
            // Heading-aware: the Reeds–Shepp length to the other root at
            // the primitives' least turning radius 1/tan 0.5.
            let root = if side == 0 { goal } else { start };
            let rs = hitch_car::reeds_shepp::shortest(
                Pose::new(q1.x, q1.y, q1.theta),
                Pose::new(root.x, root.y, root.theta),
                RS_RADIUS,
            )
            .map_or(0.0, |p| p.length());
            let h = h.max(rs);
            let ni = trees[side].nodes.len();
            trees[side].nodes.push(Node {
                q: q1,
                g: g1,
                parent: idx,
                prim: pi,
            });
            trees[side].cells.insert(k, ni);
            let ck = coarse_key(&q1);
            trees[side].coarse.entry(ck).or_default().push(ni);
            trees[side].heap.push(Open {
                f: g1 + w * h,
                idx: ni,
            });
            // Meet the other tree: closest node of the coarse cell with a
            // similar joint angle.
            let other = 1 - side;
            let mut cands: Vec<(f64, usize)> = Vec::new();
            for (dx, dy, dt) in [(0, 0, 0)] {
                let nk = (ck.0 + dx, ck.1 + dy, (ck.2 + dt).rem_euclid(24));
                let Some(list) = trees[other].coarse.get(&nk) else {
                    continue;
                };
                cands.extend(list.iter().filter_map(|&m| {
                    let o = &trees[other].nodes[m].q;
                    let dphi = wrap_angle(o.phi - q1.phi).abs();
                    let dth = wrap_angle(o.theta - q1.theta).abs();
                    let dxy = (o.x - q1.x).hypot(o.y - q1.y);
                    // Exact steering is cheap and short for gaps small in
                    // φ (the fourth-order direction) and θ.
                    (dphi <= 0.12 && dth <= 0.2 && dxy <= 1.2)
                        .then_some((dxy + 2.0 * dth + 8.0 * dphi, m))
                }));
            }
            cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let Some(&(_, m)) = cands.first() else {
                continue;
            };
            let (a, b) = if side == 0 { (ni, m) } else { (m, ni) };
            if !tried.insert((a, b)) {
                continue;
            }
            connects += 1;
            let (qa, qb) = (trees[0].nodes[a].q, trees[1].nodes[b].q);
            if let Some(bridge) = cx.steer_quick(&qa, &qb) {
                let mut out: Vec<Vec<Motion>> = chain(&trees[0], a, &prims, false)
                    .into_iter()
                    .map(|m| vec![m])
                    .collect();
                out.push(bridge);
                out.extend(
                    chain(&trees[1], b, &prims, true)
                        .into_iter()
                        .map(|m| vec![m]),
                );
                return Ok(out);
            }
        }
    }
    Err(Error::NoPath {
        reason: format!(
            "bidirectional primitive search: the trees did not connect ({} expansions, {} exact steering attempts)",
            *expansions, connects
        ),
    })
}

/// The motions from a tree's root to node `k` (`reverse`: from node `k`
/// back to the root of the goal tree, each primitive driven with `−u`).
fn chain(tree: &Tree, mut k: usize, prims: &[(f64, f64)], reverse: bool) -> Vec<Motion> {
    let mut out = Vec::new();
    while k != 0 && k < tree.nodes.len() {
        let n = &tree.nodes[k];
        let (u1, u2) = prims[n.prim];
        out.push(if reverse {
            Motion::Constant {
                u1: -u1,
                u2: -u2,
                duration: PRIMITIVE_TIME,
            }
        } else {
            Motion::Constant {
                u1,
                u2,
                duration: PRIMITIVE_TIME,
            }
        });
        k = n.parent;
    }
    if !reverse {
        out.reverse();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_trailer::ControlTable;

    #[test]
    fn closed_form_primitives_match_the_simulator() {
        let robot = TrailerRobot::new(0.6, 2.5).unwrap();
        for (u1, u2) in [
            (1.0, 0.0),
            (-0.8, 0.6),
            (0.0, 1.0),
            (0.9, -0.43),
            (-1.0, 0.0),
        ] {
            for phi in [0.0, 0.7, -1.1] {
                let q = TrailerPose::new(1.0, -2.0, 0.4, phi);
                let t = 1.3;
                let u = ControlTable::piecewise_constant(&[t], &[(u1, u2)]).unwrap();
                let tr = robot
                    .simulate_with(q, &u, &SimOptions::default().with_tolerance(1e-12))
                    .unwrap();
                let a = primitive_pose(&robot, &q, u1, u2, t);
                let e = hitch_planner::piece::pose_error(&a, &tr.end());
                assert!(e < 1e-9, "u = ({u1}, {u2}), φ0 = {phi}: {e}");
            }
        }
    }
}
