//! Planning among obstacles for the truck: a car-like tractor with a
//! steering limit towing a trailer (`hitch-tractor`), the scenario kind
//! `truck`.
//!
//! ## The search
//!
//! Hybrid A* (as [`crate::hybrid`] for the car and the robot with a
//! trailer) in `(x, y, θ, φ)`, whose motion primitives respect the
//! steering limit and whose last piece is `hitch-tractor`'s exact
//! curvature-bounded local planner, so that the goal is reached exactly.
//!
//! * **Primitives**: arcs of curvature `κ_max · {0, ±1/2, ±1}` (`κ_max =
//!   1/R_min`), forward and reverse, of length `max(1.5 h, R_min · 10°)`;
//!   the tractor on its arc and the trailer angle `φ` in closed form
//!   ([`hitch_tractor::Piece::state_at`]: the true dynamics, no
//!   integration error).
//! * **Checks on every primitive**: the certified walk of
//!   [`crate::trailer::check_motion`] — both bodies against the world,
//!   the joint limit `|φ| ≤ φ_max` (jackknife) and, for a hitch behind the
//!   axle (`l_r > 0`), the tractor–trailer distance (a fifth wheel's
//!   trailer rides over the tractor's rear: the joint limit is its check),
//!   each sampled with steps `δ = (c − m/2)/K` so that the whole primitive
//!   keeps `≥ m/2` ([`Options::margin`] `= m`), `K` the rate of each
//!   clearance per metre of the tractor's travel. During the search a
//!   body's clearance is first bounded from below, cheaply: by the
//!   distance map's cell clearance less the body's extent, then by the
//!   world's distance field ([`World::clearance_lower_bound`]), and
//!   computed exactly only when both bounds are below the margin (a lower
//!   bound only shortens the steps, and a sample is refused only on its
//!   exact clearance). The tractor–trailer distance depends on `φ` alone:
//!   the search bounds it from a table over `φ` (a trailer point at `r`
//!   from the hitch moves `r |Δφ|`), exactly only below the margin. The
//!   final path is certified again with exact clearances.
//! * **Directions**: two trees race, one grown from each end (the system
//!   is reversible: a piece driven with the opposite sign retraces its
//!   states, so a tree grown from the goal gives the path from the start
//!   all the same). Which end is easier is not known beforehand: from a
//!   dock the trailer is pulled out forward and the analytic expansion,
//!   which knows no obstacles, steers towards the open end, but on a
//!   yard's open goal the tree from the start may end first. They run in
//!   parallel (rayon) and share a stop: the least count of states closed
//!   (over all levels) at which one of them ended — a path, an exhausted
//!   last level or a spent budget. A tree whose count passes it stops,
//!   since it could only end later. The earliest end wins (ties: the tree
//!   from the tighter end, the smaller body clearance), so the answer does
//!   not depend on the thread count or the machine's load; only the
//!   user's time limit, a clock, can end both first.
//! * **Cells**: `h × h × 5° × 0.1 rad` of `(x, y, θ, φ)`, `h = 2` m
//!   coarsened until the planar grid has at most [`Options::max_cells`]
//!   cells ([`Options::grid`] overrides it); one open node per cell.
//! * **Cost**: the tractor's length `+ cusp_penalty ·` gear changes (the
//!   search adds one primitive length per gear change, a tie-break).
//! * **Heuristic** (weighted A*, `w = 5`): the maximum of four lower
//!   bounds of the remaining length, each admissible on its own:
//!   the Reeds–Shepp length at `R_min` without obstacles (the shortest
//!   tractor path of curvature `≤ 1/R_min`, forward and reverse); the
//!   Reeds–Shepp length between the trailer axle's poses at the trailer
//!   axle's least turning radius `l_t / tan(φ_max + atan(l_r κ_max))`
//!   (when that angle is below a right angle), divided by the speed bound
//!   below; the holonomic distance map of the rear axle (a Dijkstra search
//!   among the obstacles over the cells the largest disk about the axle
//!   inside the tractor's body may occupy); and the trailer axle's map
//!   divided by `√(1 + l_r² κ_max²)`, the most the trailer axle moves per
//!   metre of the tractor's (its velocity is the hitch's projected on the
//!   trailer's heading, and the hitch moves at `|v|√(1 + l_r²κ²)`).
//! * **Analytic expansion**: [`hitch_tractor::steer_accepting`] between
//!   a node and the tree's target with a counted budget
//!   ([`steer_options`]: 4 Reeds–Shepp starts, 30 iterations each), the
//!   first converged start whose every piece passes the certified walk
//!   winning. It is tried on the root and then on a count schedule: a
//!   node whose heuristic is below `2 (R_min + l_r + l_t)`, whose way to
//!   the target both distance maps call nearly straight (each map's bound
//!   at most `1.1 ×` the straight distance `+ 2h`) and whose steering's
//!   first start (the tractor's Reeds–Shepp path at `1.1 R_min`, sampled
//!   every `h`) keeps both bodies clear, once the closed count reaches the
//!   next turn: after the `n`-th attempt the next waits `n` expansions
//!   (about `√(2N)` attempts in `N` expansions). Attempts run in batches
//!   of 4 in parallel (rayon); the first success in the batch's order
//!   wins, so the answer does not depend on the thread count.
//! * **Optimization**: the path found goes through greedy shortcuts by
//!   [`hitch_tractor::steer_accepting`] between its piece boundaries (from
//!   each boundary to the goal's, then halfway there, …), each shortcut
//!   certified and kept when it lowers the cost and the path still ends
//!   at the goal within half the steering's tolerance; at most 32 steering
//!   calls (a count). **Gear changes**: with a positive
//!   [`Options::cusp_penalty`] the cost says what a gear change is worth,
//!   so a shortcut may add one only when it saves more than the penalty;
//!   with the default zero penalty a gear change costs nothing in the cost,
//!   yet no driver accepts one more for free, so a shortcut is then kept
//!   only when it adds no gear change (lexicographic: not more gear
//!   changes, then a lower cost). Either way the plan's cost is at most
//!   [`TruckPlan::searched_cost`], the search's path's. A path that ends
//!   more than half that tolerance off the goal (rounding grows along a
//!   long reverse, where the trailer angle is unstable) is refined by up
//!   to 8 shooting iterations from itself ([`hitch_tractor::refine`]),
//!   kept when it certifies.
//! * **Levels**: when the open list empties at `h` the search runs at
//!   `h/2`, then `h/4` and `h/8` (2, 1, 0.5, 0.25 m by default); when it
//!   empties there, the answer is [`Error::NoPathAtResolution`]. A level
//!   closes at most as many states as it has cells.
//! * **Why these constants**: the weight and the first cell were chosen
//!   by a sweep on the motion crate's own seeded family (the example
//!   `truck_family`, 30 problems of seed 1, every level capped at 10,000
//!   closed states, so the outcome is a count, not a clock): `w = 2, 3, 5`
//!   with `h = 1` m reached 23, 26 and 28 of 30 (one is proved without a
//!   path); `h = 2` m reached 29 with `w = 3` and with `w = 5`, the latter
//!   in two thirds of the CPU time (7.4 s against 10.8 s for the 30) at a
//!   median cost 8 % higher (3.43 against 3.16 × the straight distance).
//!
//! Every budget is a count; the user's [`Options::time_limit`] ends the
//! search with [`Error::NoPath`] ("time limit reached").
//!
//! ## Example
//!
//! ```
//! use hitch_motion::{Options, truck};
//! use hitch_tractor::{State, Tractor};
//! use hitch_world::{Obstacle, World};
//!
//! let v = Tractor::car_with_caravan();
//! let mut world = World::new([0.0, 0.0, 50.0, 24.0])?;
//! world.add(Obstacle::Disk { center: [25.0, 12.0], radius: 2.0 }, "tree")?;
//! let a = State::new(10.0, 12.0, 0.0, 0.0);
//! let b = State::new(40.0, 12.0, 0.0, 0.0);
//! let p = truck::plan_truck(&world, &v, a, b, &Options::default())?;
//! assert!(p.goal_error <= 1e-9 && p.clearance.certified > 0.0);
//! assert!(p.path().max_curvature() <= v.max_curvature());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! [`Options::margin`]: crate::Options::margin
//! [`Options::max_cells`]: crate::Options::max_cells
//! [`Options::grid`]: crate::Options::grid
//! [`Options::time_limit`]: crate::Options::time_limit
//! [`Options::cusp_penalty`]: crate::Options::cusp_penalty

mod field;
mod optimize;
mod search;

use std::time::Instant;

use crate::error::Error;
use crate::options::Options;
use field::Field;
use hitch_car::Pose;
use hitch_core::Deadline;
use hitch_core::trajectory::{Trajectory, TrajectoryError};
use hitch_tractor::{Piece, State, SteerOptions, Tractor, TractorPath};
use hitch_world::check::Clearance;
use hitch_world::{Footprint, Scenario, Vehicle, World, geom};

/// A truck's planned path: pieces of constant curvature of the tractor
/// (signed lengths: `< 0` reverse), from `start` exactly to `goal`.
///
/// Per piece the curvature gives the steering angle `δ = atan(κ L)`
/// ([`Tractor::steer_for`]), the sign of the length the gear; the trailer
/// pose along the path is [`State::trailer_pose`] of the states
/// [`TruckPlan::sample`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct TruckPlan {
    /// The vehicle.
    pub vehicle: Tractor,
    /// Start state.
    pub start: State,
    /// Goal state.
    pub goal: State,
    /// The pieces, in order (consecutive primitives of the same curvature
    /// and gear merged).
    pub pieces: Vec<Piece>,
    /// The end state of the pieces (closed form).
    pub reached: State,
    /// `reached`'s error to the goal (largest coordinate, heading mod 2π).
    pub goal_error: f64,
    /// Total length of the tractor's rear axle (m).
    pub length: f64,
    /// `length + cusp_penalty · cusps`.
    pub cost: f64,
    /// Gear changes (pieces shorter than [`hitch_tractor::MIN_PIECE`] do not
    /// count).
    pub cusps: usize,
    /// The cost of the path the search found, before the optimization
    /// pass (which keeps a shortcut only when it lowers the cost and, with
    /// a zero cusp penalty, adds no gear change): `cost ≤ searched_cost`.
    pub searched_cost: f64,
    /// The gear changes of the search's path, before the optimization pass:
    /// with a zero cusp penalty `cusps ≤ searched_cusps`.
    pub searched_cusps: usize,
    /// Body clearance: least sampled and certified (both bodies, the
    /// tractor–trailer distance).
    pub clearance: Clearance,
    /// Certified least `φ_max − |φ|` along the path.
    pub joint_clearance: f64,
    /// States closed by the search level that found the path.
    pub expansions: usize,
    /// Analytic expansions tried (all levels).
    pub analytic: usize,
    /// Solver iterations of the analytic expansions that converged.
    pub steer_iterations: usize,
    /// Planar cell size of the level that found the path (m).
    pub resolution: f64,
    /// Wall-clock time (s): informative, never used by the algorithm.
    pub seconds: f64,
}

impl TruckPlan {
    /// The path as a [`TractorPath`].
    pub fn path(&self) -> TractorPath {
        TractorPath {
            start: self.start,
            pieces: self.pieces.clone(),
        }
    }

    /// Samples every `ds` metres of the tractor's travel, the ends of every
    /// piece included: `(s, state, curvature, gear)` ([`TractorPath::sample`]).
    pub fn sample(&self, ds: f64) -> Vec<(f64, State, f64, i8)> {
        self.path().sample(&self.vehicle, ds)
    }

    /// The path sampled at the arc-length spacing `ds` (m) of the tractor's
    /// rear axle: pose, curvature `κ`, the steering angle `δ = atan(L κ)`,
    /// gear, `φ` and the trailer axle's pose ([`TractorPath::resample`],
    /// [`hitch_core::trajectory`]); both ends of every piece included.
    ///
    /// # Errors
    /// [`TrajectoryError`] for an invalid `ds` or too many samples.
    pub fn resample(&self, ds: f64) -> Result<Trajectory, TrajectoryError> {
        self.path().resample(&self.vehicle, ds)
    }
}

/// The truck of a scenario's vehicle, checked by [`Tractor::validate`];
/// `Ok(None)` for the other kinds.
///
/// # Errors
/// [`Error::Invalid`] naming the field (`vehicle.<field>`) when the
/// geometry is inconsistent.
pub fn tractor_of(vehicle: &Vehicle) -> Result<Option<Tractor>, Error> {
    let Vehicle::Truck {
        wheelbase,
        max_steer,
        max_steer_rate,
        hitch_offset,
        trailer_length,
        phi_max,
        tractor,
        trailer,
    } = *vehicle
    else {
        return Ok(None);
    };
    let t = Tractor {
        wheelbase,
        max_steer,
        max_steer_rate,
        hitch_offset,
        trailer_length,
        phi_max,
        tractor_body: tractor,
        trailer_body: trailer,
    };
    t.validate().map_err(tractor_error)?;
    Ok(Some(t))
}

fn tractor_error(e: hitch_tractor::Error) -> Error {
    let field = match &e {
        hitch_tractor::Error::Vehicle { field, .. } | hitch_tractor::Error::Body { field, .. } => {
            match *field {
                "tractor_body" => "vehicle.tractor".to_string(),
                "trailer_body" => "vehicle.trailer".to_string(),
                f => format!("vehicle.{f}"),
            }
        }
        hitch_tractor::Error::State { field, .. } => field.clone(),
        _ => "vehicle".to_string(),
    };
    Error::Invalid {
        field,
        reason: e.to_string(),
    }
}

/// The counted options of the analytic expansion: 4 Reeds–Shepp starts of
/// 30 iterations, the first converged start returned; the gear-change cost
/// is the options' cusp penalty.
pub fn steer_options(opt: &Options) -> SteerOptions {
    SteerOptions {
        starts: 4,
        enough: 1,
        max_iterations: 30,
        gear_change: opt.cusp_penalty.max(0.0),
        ..SteerOptions::default()
    }
}

/// The query as the search sees it.
pub(crate) struct Truck<'a> {
    pub(crate) world: &'a World,
    pub(crate) vehicle: Tractor,
    pub(crate) opt: &'a Options,
    pub(crate) start: State,
    pub(crate) goal: State,
    pub(crate) deadline: Deadline,
    /// The tractor–trailer distance as a function of `φ` alone, for the
    /// search's cheap bound (`None` without a hitch behind the axle).
    pub(crate) hitch: Option<HitchTable>,
}

/// The distance between the tractor's and the trailer's bodies, which
/// depends on the joint angle `φ` only (the trailer turns about the hitch
/// in the tractor's frame), tabulated on a fine grid of `φ` over
/// `[−φ_max, φ_max]`: a trailer point at distance `r` from the hitch moves
/// by `r |Δφ|` when `φ` changes by `Δφ`, so `d(φ) ≥ d(φᵢ) − r_max |φ − φᵢ|`
/// at the nearest grid point `φᵢ` (a lower bound, as the walk needs; the
/// final certificate computes the distance exactly).
pub(crate) struct HitchTable {
    lo: f64,
    step: f64,
    d: Vec<f64>,
    reach: f64,
}

impl HitchTable {
    /// Grid points of the table.
    const POINTS: usize = 2049;

    fn new(v: &Tractor) -> Option<HitchTable> {
        if v.hitch_offset <= 0.0 {
            return None;
        }
        let at = |phi: f64| {
            let (pr, pt) = poses(v, State::new(0.0, 0.0, 0.0, phi));
            match (v.tractor_body.corners(pr), v.trailer_body.corners(pt)) {
                (Some(a), Some(b)) if geom::polygons_overlap(&a, &b) => Some(0.0),
                (Some(a), Some(b)) => Some(geom::polygon_distance(&a, &b)),
                _ => None,
            }
        };
        let (_, pt) = poses(v, State::new(0.0, 0.0, 0.0, 0.0));
        let hitch = [-v.hitch_offset, 0.0];
        let reach = v
            .trailer_body
            .corners(pt)?
            .iter()
            .map(|c| (c[0] - hitch[0]).hypot(c[1] - hitch[1]))
            .fold(0.0, f64::max);
        let lo = -v.phi_max;
        let step = 2.0 * v.phi_max / (Self::POINTS - 1) as f64;
        let d = (0..Self::POINTS)
            .map(|i| at(lo + i as f64 * step))
            .collect::<Option<Vec<f64>>>()?;
        Some(HitchTable { lo, step, d, reach })
    }

    /// A lower bound of the bodies' distance at joint angle `phi`.
    fn bound(&self, phi: f64) -> f64 {
        let i = ((phi - self.lo) / self.step).round();
        let i = if i.is_nan() {
            0
        } else {
            (i.max(0.0) as usize).min(self.d.len() - 1)
        };
        let at = self.lo + i as f64 * self.step;
        self.d[i] - self.reach * (phi - at).abs() * (1.0 + 1e-9)
    }
}

/// The certificate of a walk: body clearances and the joint clearance.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cert {
    pub(crate) body: Clearance,
    pub(crate) joint: f64,
}

/// The two bodies' poses at `q`: the tractor at its rear axle, the trailer
/// at its axle with heading `θ + φ`.
fn poses(v: &Tractor, q: State) -> (Pose, Pose) {
    let a = q.trailer_pose(v);
    (Pose::new(q.x, q.y, q.theta), Pose::new(a[0], a[1], a[2]))
}

/// Clearances at `q`: tractor body, trailer body, joint `φ_max − |φ|`, and
/// — for a hitch behind the axle (`l_r > 0`, where [`Tractor::validate`]
/// makes the bodies disjoint straight behind) — the distance between the
/// bodies (`+∞` on a fifth wheel, `l_r = 0`, whose trailer rides over the
/// tractor's rear: there the joint limit is the jackknife check). With a
/// map, a body's clearance is first bounded from below by the map's bound
/// at its reference point less the body's extent, and computed exactly only
/// when that bound is below the margin.
fn clearances(t: &Truck, q: State, map: Option<&Field>) -> [f64; 4] {
    let v = &t.vehicle;
    let (pr, pt) = poses(v, q);
    let body = |f: &Footprint, p: Pose| {
        if let Some(m) = map {
            let b = m.clearance_bound([p.x, p.y]) - extent(f);
            if b >= t.opt.margin {
                return b;
            }
            // The world's distance field: a lower bound of the body's
            // clearance from a few dozen look-ups, tight away from contact.
            let b = t.world.clearance_lower_bound(f, p);
            if b >= t.opt.margin {
                return b;
            }
        }
        t.world.clearance(f, p)
    };
    let cr = body(&v.tractor_body, pr);
    let ct = if cr > 0.0 {
        body(&v.trailer_body, pt)
    } else {
        0.0
    };
    let cj = v.phi_max - q.phi.abs();
    let cheap = match (&t.hitch, map) {
        (Some(table), Some(_)) => table.bound(q.phi),
        _ => f64::NEG_INFINITY,
    };
    let cs = if cheap >= t.opt.margin {
        cheap
    } else if v.hitch_offset > 0.0 {
        match (v.tractor_body.corners(pr), v.trailer_body.corners(pt)) {
            (Some(a), Some(b)) if geom::polygons_overlap(&a, &b) => 0.0,
            (Some(a), Some(b)) => geom::polygon_distance(&a, &b),
            _ => f64::INFINITY,
        }
    } else {
        f64::INFINITY
    };
    [cr, ct, cj, cs]
}

/// Whether both bodies at `q` are clear of the obstacles (clearance `> 0`;
/// the map's bound first, the exact clearance when it cannot tell): the
/// analytic expansion's filter, no certificate.
pub(crate) fn bodies_clear(t: &Truck, q: State, map: &Field) -> bool {
    let v = &t.vehicle;
    let (pr, pt) = poses(v, q);
    let clear = |f: &Footprint, p: Pose| {
        map.clearance_bound([p.x, p.y]) - extent(f) > 0.0 || t.world.clearance(f, p) > 0.0
    };
    clear(&v.tractor_body, pr) && clear(&v.trailer_body, pt)
}

/// The largest distance of a body's point from its reference point.
fn extent(f: &Footprint) -> f64 {
    f.reach().max(f.outer_radius() + f.center_offset().abs())
}

/// Per metre of the tractor's travel on a piece of curvature `κ`, bounds of
/// how fast each clearance of [`clearances`] changes: a tractor body point
/// moves at `≤ √(1 + ρ_r² κ²)`; the trailer axle at `≤ s = √(1 + l_r² κ²)`
/// (the hitch's speed projected on the trailer's heading), its heading
/// turns at `≤ s / l_t`, so a trailer body point moves at `≤ s (1 + ρ_t /
/// l_t)`; `|dφ/ds| ≤ s / l_t + |κ|`; the bodies' distance changes at most
/// at the sum of the two bodies' speeds.
fn speed_bounds(v: &Tractor, k: f64) -> [f64; 4] {
    let (lr, lt) = (v.hitch_offset, v.trailer_length);
    let k_r = (1.0 + (v.tractor_body.reach() * k).powi(2)).sqrt();
    let s = (1.0 + (lr * k).powi(2)).sqrt();
    let k_t = s * (1.0 + v.trailer_body.reach() / lt);
    let k_phi = s / lt + k.abs();
    [k_r, k_t, k_phi, k_r + k_t]
}

/// The certified walk over one piece from `q` (the method of
/// [`crate::trailer::check_motion`]): at each sample every clearance must
/// be `≥ m`, and the next sample is `δ = min (cᵢ − m/2)/Kᵢ` further, so
/// every clearance stays `≥ m/2` in between. `None` if a sample fails.
pub(crate) fn certify_piece(
    t: &Truck,
    q: State,
    piece: Piece,
    map: Option<&Field>,
) -> Option<Cert> {
    let m = t.opt.margin;
    let len = piece.length.abs();
    let sign = if piece.length < 0.0 { -1.0 } else { 1.0 };
    let ks = speed_bounds(&t.vehicle, piece.curvature);
    let mut body = Clearance::NONE;
    let mut joint = f64::INFINITY;
    let mut s = 0.0;
    loop {
        let at = piece.state_at(&t.vehicle, q, sign * s);
        let c = clearances(t, at, map);
        body.samples += 1;
        if c.iter().any(|x| x.is_nan() || *x < m) {
            return None;
        }
        let cb = c[0].min(c[1]);
        body.sampled = body.sampled.min(cb);
        if s >= len {
            body.certified = body.certified.min(cb);
            joint = joint.min(c[2]);
            return Some(Cert { body, joint });
        }
        let mut delta = len - s;
        for (ci, ki) in c.iter().zip(ks) {
            // 1 − 1e-9 keeps the certified bound ≥ m/2 under rounding.
            delta = delta.min((ci - 0.5 * m) / ki * (1.0 - 1e-9));
        }
        body.certified = body
            .certified
            .min(c[0] - delta * ks[0])
            .min(c[1] - delta * ks[1]);
        joint = joint.min(c[2] - delta * ks[2]);
        s = if len - s - delta <= 1e-12 * (1.0 + len) {
            len
        } else {
            s + delta
        };
    }
}

/// Plans the scenario's truck (module docs).
///
/// # Errors
/// [`Error::Unsupported`] for another vehicle kind; as [`plan_truck`].
pub fn plan_scenario(scenario: &Scenario, options: &Options) -> Result<TruckPlan, Error> {
    let Some(v) = tractor_of(&scenario.vehicle)? else {
        return Err(Error::Unsupported(
            "hitch_motion::truck plans trucks; use hitch_motion::plan for the other vehicles"
                .into(),
        ));
    };
    let s = |st: &hitch_world::State| {
        State::new(st.pose.x, st.pose.y, st.pose.theta, st.phi.unwrap_or(0.0))
    };
    plan_truck(
        &scenario.world,
        &v,
        s(&scenario.start),
        s(&scenario.goal),
        options,
    )
}

fn check_state(field: &'static str, q: State, v: &Tractor) -> Result<(), Error> {
    let a = q.to_array();
    if let Some(x) = a.iter().find(|x| !x.is_finite()) {
        return Err(Error::Invalid {
            field: field.into(),
            reason: format!("{x} is not finite"),
        });
    }
    if q.phi.abs() > v.phi_max {
        return Err(Error::Invalid {
            field: field.into(),
            reason: format!(
                "joint angle |φ| = {} exceeds phi_max = {}",
                q.phi.abs(),
                v.phi_max
            ),
        });
    }
    Ok(())
}

/// Plans the truck `v` in `world` from `start` to `goal` (module docs).
///
/// # Errors
/// [`Error::Invalid`] for a bad vehicle, state or margin (naming the
/// field); [`Error::Collides`] when the start or the goal keeps less than
/// the margin; [`Error::NoPathAtResolution`] when the finest level is
/// exhausted; [`Error::NoPath`] when the time limit or a level's budget
/// ends the search first.
pub fn plan_truck(
    world: &World,
    v: &Tractor,
    start: State,
    goal: State,
    options: &Options,
) -> Result<TruckPlan, Error> {
    plan_truck_counted(world, v, start, goal, options, None)
}

/// [`plan_truck`] with a cap on the states each level may close (below its
/// count of cells): a budget of work, for callers that must finish without
/// a clock. A level that spends it ends the search with [`Error::NoPath`].
///
/// # Errors
/// As [`plan_truck`].
pub fn plan_truck_counted(
    world: &World,
    v: &Tractor,
    start: State,
    goal: State,
    options: &Options,
    max_expansions: Option<usize>,
) -> Result<TruckPlan, Error> {
    let t0 = Instant::now();
    v.validate().map_err(tractor_error)?;
    check_state("start", start, v)?;
    check_state("goal", goal, v)?;
    if !(options.margin.is_finite() && options.margin > 0.0) {
        return Err(Error::Invalid {
            field: "margin".into(),
            reason: format!("{} is not a positive number", options.margin),
        });
    }
    let t = Truck {
        world,
        vehicle: *v,
        opt: options,
        start,
        goal,
        deadline: options.deadline_from(t0),
        hitch: HitchTable::new(v),
    };
    for (field, q) in [("start", start), ("goal", goal)] {
        let c = clearances(&t, q, None);
        if let Some(i) = c.iter().position(|c| c.is_nan() || *c < options.margin) {
            let what = [
                "the tractor's body",
                "the trailer's body",
                "the joint limit",
                "the tractor–trailer distance",
            ][i];
            return Err(Error::Collides {
                field,
                what: format!(
                    "{what} keeps {:.4} m, less than the margin {}",
                    c[i], options.margin
                ),
            });
        }
    }
    let h = cell_size(world, options);
    // The tree grows from the tighter end (the smaller body clearance;
    // ties: the start), so that the analytic expansion, which knows no
    // obstacles, steers towards the open one (as the trailer's Hybrid A*).
    let tight = |q: State| {
        let c = clearances(&t, q, None);
        c[0].min(c[1])
    };
    let preferred = tight(goal) < tight(start);
    let rivals = [preferred, !preferred];
    let stop = search::Stop::new(usize::MAX);
    let run = |backward: bool| {
        let mut spent = search::Spent::default();
        let mut found_at = h;
        let r = by_levels(h, max_expansions, &t, |res, budget| {
            found_at = res.cell;
            search::search(&t, res, budget, backward, search::WEIGHT, &stop, &mut spent)
        });
        // A deterministic end (not the user's clock, not a stop): the
        // count at which it came is the rivals' stop.
        let clock = matches!(&r, Err(Error::NoPath { reason }) if reason.starts_with("time limit"));
        if !spent.aborted && !clock {
            stop.fetch_min(spent.total, std::sync::atomic::Ordering::Relaxed);
        }
        (r, spent, found_at)
    };
    let (a, b) = rayon::join(|| run(rivals[0]), || run(rivals[1]));
    let outcomes = [a, b];
    // The earliest deterministic end wins (ties: the preferred direction,
    // the tighter end); with none (the time limit), the preferred one's
    // answer.
    let clocked = |r: &Result<Vec<Piece>, Error>| matches!(r, Err(Error::NoPath { reason }) if reason.starts_with("time limit"));
    let best = outcomes
        .iter()
        .enumerate()
        .filter(|(_, o)| !o.1.aborted && !clocked(&o.0))
        .min_by_key(|(i, o)| (o.1.total, *i))
        .map_or(0, |(i, _)| i);
    let (result, spent, found_at) =
        outcomes
            .into_iter()
            .nth(best)
            .ok_or_else(|| Error::NoPath {
                reason: "internal: no direction of the truck search ran".into(),
            })?;
    let pieces = result?;
    let pieces = merge(pieces);
    let searched = TractorPath {
        start,
        pieces: pieces.clone(),
    };
    let (searched_cost, searched_cusps) =
        (searched.cost(1.0, options.cusp_penalty), searched.cusps());
    let (pieces, _) = optimize::shortcut(&t, pieces);
    let pieces = merge(pieces);
    // The certificate of the whole path, piece by piece.
    let certify = |pieces: &[Piece]| {
        let mut body = Clearance::NONE;
        let mut joint = f64::INFINITY;
        let mut q = start;
        for p in pieces {
            let c = certify_piece(&t, q, *p, None)?;
            body = body.merge(c.body);
            joint = joint.min(c.joint);
            q = p.state_at(v, q, p.length);
        }
        Some((body, joint, q))
    };
    let (mut body, mut joint, mut q) = certify(&pieces).ok_or_else(|| Error::NoPath {
        reason: "internal: a piece of the found path fails its certificate".into(),
    })?;
    // Rounding grows along a long reverse (the trailer angle is unstable
    // there), so a path whose tail is a tree's primitives driven backwards
    // can end a few 1e-9 off the goal: a few shooting iterations from the
    // path itself bring it back, kept when the result certifies.
    let tol = steer_options(options).tolerance;
    let mut pieces = pieces;
    if q.error_to(goal) > 0.5 * tol
        && let Some(r) = hitch_tractor::refine(v, start, &pieces, goal, 0.5 * tol, 8)
        && let Some((b, j, e)) = certify(&r)
    {
        (body, joint, q, pieces) = (b, j, e, r);
    }
    let path = TractorPath {
        start,
        pieces: pieces.clone(),
    };
    let cusps = path.cusps();
    Ok(TruckPlan {
        vehicle: *v,
        start,
        goal,
        reached: q,
        goal_error: q.error_to(goal),
        length: path.length(),
        cost: path.cost(1.0, options.cusp_penalty),
        cusps,
        searched_cost,
        searched_cusps,
        pieces,
        clearance: body,
        joint_clearance: joint,
        expansions: spent.closed,
        analytic: spent.analytic,
        steer_iterations: spent.iterations,
        resolution: found_at,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// The planar cell of the first level: [`search::CELL`] (or
/// [`Options::grid`]), coarsened so the planar grid has at most
/// [`Options::max_cells`] cells.
fn cell_size(world: &World, opt: &Options) -> f64 {
    let b = world.bounds();
    let area = (b[2] - b[0]) * (b[3] - b[1]);
    let h = opt
        .grid
        .filter(|g| g.is_finite() && *g > 0.0)
        .unwrap_or(search::CELL);
    let cap = opt.max_cells.max(16) as f64;
    if area / (h * h) > cap {
        (area / cap).sqrt()
    } else {
        h
    }
}

/// The search by levels `h, h/2, h/4, h/8` (as [`crate::hybrid`]'s two,
/// two more because the first truck level is coarse): a level that empties its
/// open list hands over to the next; the last one's
/// [`Error::NoPathAtResolution`] is the answer. `cap` bounds each level's
/// closed states below its count of states.
fn by_levels<T>(
    h: f64,
    cap: Option<usize>,
    t: &Truck,
    mut run: impl FnMut(crate::hybrid::Resolution, usize) -> Result<T, Error>,
) -> Result<T, Error> {
    let levels = [h, 0.5 * h, 0.25 * h, 0.125 * h];
    let mut last = None;
    for (i, &cell) in levels.iter().enumerate() {
        let states = search::states(t, cell);
        let budget = cap.map_or(states, |c| c.min(states));
        match run(crate::hybrid::Resolution { cell }, budget) {
            Ok(x) => return Ok(x),
            Err(e @ Error::NoPathAtResolution { .. }) if i + 1 < levels.len() => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or(Error::NoPath {
        reason: "internal: no level of the truck search ran".into(),
    }))
}

/// Consecutive pieces of the same curvature and gear as one.
fn merge(pieces: Vec<Piece>) -> Vec<Piece> {
    let mut out: Vec<Piece> = Vec::with_capacity(pieces.len());
    for p in pieces {
        if let Some(last) = out.last_mut()
            && last.curvature.to_bits() == p.curvature.to_bits()
            && (last.length < 0.0) == (p.length < 0.0)
        {
            last.length += p.length;
            continue;
        }
        out.push(p);
    }
    out
}
