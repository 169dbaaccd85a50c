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
//! `lattice` (4, then 5), `hybrid-a*` ([`crate::hybrid`], then 5), or
//! `auto`, the default: Hybrid A* (capped at [`HYBRID_AUTO_FACTOR`]
//! expansions per [`HYBRID_AUTO_DIVISOR`] planar cells of its first
//! level), else 3 (capped at 4,000 iterations), else Hybrid A* without
//! the cap (a path, a proof that none exists at its finest resolution, or
//! the time limit), else 4 (after a proof, at most as many expansions as
//! it closed states), else 1 (each kind of guide given
//! `LAUMOND_CALLS_PER_METRE` = 30 steering calls per metre of its first
//! guide, at least 10 m), else 2, then 5 (the first that finds a
//! path). When none does, a proof from either run of Hybrid A* that no
//! path exists at its finest resolution is the answer
//! ([`Error::NoPathAtResolution`], with the states closed), else the last
//! stage's failure (the time limit, typically). Every budget
//! of the cascade is a count of work, so the same query takes the same
//! branch and returns the same path on any machine, thread count and load;
//! only [`Options::time_limit`] is a clock. The stages are the declared
//! list [`AUTO_STAGES`]; each plan records the stage that found its first
//! path ([`TrailerPlan::stage`]).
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
//!    Within a kind the guides (`(R, pad)`: robot guides (4, 0.3),
//!    (2.5, 0.2), (3, 0.2), (3, 0.35); axle guides (4, 0.2), (3, 0.2),
//!    (5, 0.1)) are tried in order, the first whose
//!    states are free (all clearances `≥` the margin) and that subdivides
//!    wins. Exact steering (the first stage: the nilpotent step in 3 pieces
//!    refined by [`hitch_planner::exact::refine`] to `ε ≤ 1e-9`) joins
//!    waypoints 1 m apart; a piece refused by [`check_motion`] (bodies,
//!    joint limit) is split at the guide state halfway, recursively, and
//!    the pieces of each pass are steered in parallel (rayon). Consecutive
//!    waypoints differ along the heading, so the pieces are near-straight
//!    and cheap (a 1 m piece on an arc of curvature `κ` with its steady
//!    `φ` costs about `√(1 + κ²)`; `RESULTS.md`). Where the natural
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
//!    the junctions gets it as `PlanOptions::deadline`; the goal repair
//!    runs to its end). A limit passed
//!    before a first path is [`Error::NoPath`] ("time limit reached
//!    before a first feasible path").
//! 2. **Direct exact steering**: [`hitch_planner::plan()`] with
//!    [`hitch_planner::Method::Exact`] (end error `ε ≤ 1e-9`, joint limit `φ_max`) from the
//!    start to the goal; accepted if [`check_motion`] certifies it. Tried
//!    only when the 2-D grid distance between start and goal (obstacles
//!    excluded) is at most `1.1 ×` the straight distance `+ 1 m` (a failing
//!    call costs up to 1 s); the time limit is passed to the steering
//!    (`PlanOptions::deadline`).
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
//!    ±0.8}`, for a control time 1 (the 6 ends nearest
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
//!    grows (up to `3e-6` over 20 primitives), so an end missing the goal by `> 1e-9` is
//!    closed by exact steering from one of the last 1–8 call boundaries
//!    ([`rrt`]'s `repair_tail`). The path gets
//!    4 × [`Options::trailer_shortcuts`] shortcut
//!    draws (its detours are long; `RESULTS.md`). The
//!    limit is checked every iteration and every connect step.
//! 4. **Bidirectional search with motion primitives of the true system**
//!    (a search-based fallback): a weighted A* from the start and one
//!    from the goal, expanded alternately, over the primitives
//!    `u = (±cos a, sin a)`, `a ∈ {0, ±0.25, ±0.5}`, for a time
//!    0.75, on cells of `0.4 m × 5° × 0.1 rad` in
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
//! 5. **Path optimization** (`optimize.rs`), on every method's path:
//!    runs of equal primitives merged into one motion; greedy farthest
//!    shortcuts by exact steering from each steering-call boundary (the
//!    boundaries 8 and 4 calls on steered in parallel, the farthest
//!    certified cheaper bridge kept; a bridge across a cusp removes it), at
//!    most 4 steering calls per call of the path; then random shortcuts:
//!    pairs of steering-call boundaries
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
//! RRT-Connect (`repair.rs`: exact steering to the goal from the
//! *simulated* state at one of the last 1–8 call boundaries). A Laumond
//! path's pieces each reach their targets to `1e-9` from their planned
//! starts, but reversing pieces amplify the small offsets of the states
//! they actually start from, so a path can end `≈ 1e-7` from the goal
//! (seen on random bay starts, `hitch-probe motion trailer-random`). If
//! the repair fails too, `auto` goes on to 2–4 (`laumond` alone reports
//! the error).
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
//! aligned rig is the weight-3 direction, `‖q̃‖ ∝ d^{1/3}`: along a 2-D
//! grid path with headings from a shortest path over 5° layers and `φ`
//! interpolated, the steering refuses even 0.10 m pieces (exact cost 7.6).
//! On the guide the pieces are displaced along the heading with the true
//! system's `φ`, and cost about their length.
//! Measured costs, times and success rates: `RESULTS.md` beside this
//! crate.
//!
//! ## No tunnelling: the displacement bound
//!
//! With `|u| = √(u₁² + u₂²)`, every point of the robot's body moves at
//! speed `≤ |u₁| + ρ_r|u₂| ≤ K_r|u|`, `K_r = √(1 + ρ_r²)`
//! (`ρ_r` = [`hitch_world::Footprint::reach`] of the robot). The trailer's axle moves
//! along the trailer's heading at `v = u₁ cos φ − l_r u₂ sin φ` and the
//! heading `θ + φ` turns at `ω = −(u₁ sin φ + l_r u₂ cos φ)/l_t`, so
//! `(v, l_t ω)` is a rotation of `(u₁, l_r u₂)` and
//! `v² + l_t²ω² = u₁² + l_r²u₂² ≤ max(1, l_r)²|u|²`; a point of the
//! trailer's body within `ρ_t` ([`hitch_world::Footprint::reach`]) of the axle moves at
//! `≤ |v| + ρ_t|ω| ≤ K_t|u|`, `K_t = √(1 + ρ_t²/l_t²)·max(1, l_r)`; and
//! `|φ̇| ≤ K_φ|u|`, `K_φ = √(1/l_t² + (1 + l_r/l_t)²)`. Clearances are
//! 1-Lipschitz in the displacement, the joint clearance `φ_max − |φ|` in
//! `φ`, and the distance between the two bodies in the displacement of
//! either, so the walk of [`hitch_world::check`] applies to each of
//! `(c_r, K_r)`, `(c_t, K_t)`, `(c_φ, K_φ)`, `(c_s, K_r + K_t)`: step
//! `δ = min (c − m/2)/(K|u|)`, reject a sample with any `c < m`; the
//! certified lower bound of every clearance over the whole motion is
//! `≥ m/2` (the margin `m` is in metres for the bodies and radians for the
//! joint). The poses come from a closed form (primitives) or a dense output
//! at tolerance `1e-12` (whose interpolation error, `< 1e-9`, is far below
//! `m/2`).

pub(crate) mod certify;
mod ctx;
mod field;
pub mod guide;
mod lattice;
mod laumond;
pub(crate) mod motion;
mod optimize;
mod repair;
pub(crate) mod rig;
pub mod rrt;
mod shortcut;
mod stages;
pub(crate) mod steer;
pub mod subdivide;

use std::time::Instant;

pub use crate::options::TrailerMethod;
pub use certify::check_motion;
pub use motion::{Motion, MotionLaw, SteerCall, cusps, primitive_pose};
pub use rig::Rig;
pub use stages::{AUTO_STAGES, HYBRID_AUTO_DIVISOR, HYBRID_AUTO_FACTOR, Stage};
pub use steer::{HOLD_ROUNDS, HOLD_STEP, Steering};

use crate::error::Error;
use crate::options::{Options, Progress};
use ctx::Ctx;
use hitch_trailer::{TrailerPose, Trajectory};
use hitch_world::check::Clearance;
use hitch_world::{Scenario, World};
use motion::simulate;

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
    /// The stage that found the first path ([`AUTO_STAGES`]).
    pub stage: Stage,
    /// The steering calls (and primitives) the motions consist of, in
    /// order: each drives its `from` state to its `to` state.
    pub calls: Vec<SteerCall>,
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
            "hitch_motion::trailer plans trailer vehicles; use hitch_motion::plan (or car::plan_car) for a car".into(),
        ));
    };
    let pose = |s: &hitch_world::State| {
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
    let rig = &Rig {
        steering: options.steering,
        ..*rig
    };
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
    // The time limit counts from the call (the one-off warm-up of the
    // Engel solver's tables included: the user waits for it too); the
    // reported `seconds` from after the warm-up.
    let deadline = options.deadline_from(Instant::now());
    hitch_planner::warm_up();
    let t0 = Instant::now();
    let mut cx = Ctx {
        world,
        rig: *rig,
        opt: options,
        deadline,
        calls: 0,
        progress,
    };
    let mut expansions = 0;
    let method_opt = options.trailer_method;
    let alone = method_opt != TrailerMethod::Auto;
    let mut found = None;
    // `auto`: a proof of no path at the finest resolution (either run of
    // Hybrid A*), and the last failure of a stage.
    let mut proof: Option<Error> = None;
    let mut failure: Option<Error> = None;
    let mut hybrid_runs = 0;
    for &stage in stages::of(method_opt) {
        // Past the limit (the warm-up included) no stage starts: each
        // begins with work that does not look at the clock (fields,
        // distance maps). The answer is the failure so far, which names
        // the limit, or this one.
        if cx.out_of_time() {
            let name = match stage {
                Stage::Laumond => "laumond",
                Stage::DirectSteering => "direct exact steering",
                Stage::RrtConnect => "RRT-Connect",
                Stage::Lattice => "lattice",
                Stage::HybridAStar => "hybrid A*",
            };
            if failure.is_none() {
                failure = Some(Error::NoPath {
                    reason: format!(
                        "time limit reached before a first feasible path ({name} not started; {expansions} expansions, {} exact steering calls)",
                        cx.calls
                    ),
                });
            }
            break;
        }
        let got = match stage {
            Stage::Laumond => stages::laumond(&mut cx, start, goal, alone)?,
            Stage::DirectSteering => stages::direct(&mut cx, start, goal),
            Stage::RrtConnect => stages::rrt_connect(&mut cx, start, goal, alone, &mut expansions)?,
            Stage::Lattice => match stages::lattice(&mut cx, start, goal, &mut expansions, {
                // `auto`, after a proof: as many expansions as it closed.
                match &proof {
                    Some(Error::NoPathAtResolution { closed, .. }) if !alone => *closed,
                    _ => usize::MAX,
                }
            }) {
                Ok(f) => Some(f),
                Err(e) if !alone => {
                    failure = Some(e);
                    None
                }
                Err(e) => return Err(e),
            },
            Stage::HybridAStar => {
                hybrid_runs += 1;
                // `auto`'s second run, without the cap, only while no
                // proof is at hand and there is time left.
                if hybrid_runs > 1 && (proof.is_some() || cx.out_of_time()) {
                    None
                } else {
                    let capped = !alone && hybrid_runs == 1;
                    let r = stages::hybrid(
                        &mut cx,
                        start,
                        goal,
                        alone,
                        capped,
                        &mut expansions,
                        &mut proof,
                    );
                    match r {
                        Ok(f) => f,
                        Err(e) if !alone => {
                            failure = Some(e);
                            None
                        }
                        Err(e) => return Err(e),
                    }
                }
            }
        };
        if let Some(f) = got {
            found = Some((f, stage));
            break;
        }
    }
    // A proof of no path at the search's finest resolution is the answer
    // when no stage found a path; else the last stage's failure.
    let Some(((motions, calls, method), stage)) = found else {
        return Err(proof.or(failure).unwrap_or_else(|| Error::NoPath {
            reason: "internal: no stage of the trailer planner answered".into(),
        }));
    };
    let recheck = |m: &[Motion]| {
        check_motion(world, rig, start, m, options.margin).ok_or_else(|| Error::NoPath {
            reason: "internal: the assembled path failed its re-check".into(),
        })
    };
    let (_, _, end) = recheck(&motions)?;
    if hitch_planner::piece::pose_error(&end, &goal) > 1e-7 {
        return Err(Error::NoPath {
            reason: format!(
                "the assembled path ends {:.1e} from the goal",
                hitch_planner::piece::pose_error(&end, &goal)
            ),
        });
    }
    let initial_cost: f64 = motions.iter().map(Motion::cost).sum();
    // RRT-Connect's paths wander: they get rrt::SHORTCUT_FACTOR times the draws.
    let draws = if stage == Stage::RrtConnect {
        options.trailer_shortcuts * rrt::SHORTCUT_FACTOR
    } else {
        options.trailer_shortcuts
    };
    let opt = optimize::optimize(&mut cx, start, goal, motions, calls, draws);
    let (motions, calls, shortcuts, timed_out) =
        (opt.motions, opt.calls, opt.accepted, opt.timed_out);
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
        stage,
        calls,
    })
}
