//! Hybrid A* (Dolgov, Thrun, Montemerlo & Diebel 2008): a
//! resolution-complete search for the car in `(x, y, θ)` and for the robot
//! with a trailer in `(x, y, θ, φ)`, whose last piece is hitch's exact
//! steering, so that the goal is reached exactly.
//!
//! ## The search
//!
//! A best-first search (A*, ties by node index: the same nodes in the same
//! order on every machine) over *continuous* states. Each expansion drives
//! every motion primitive from the node's state; the end state falls in a
//! cell of a grid over the configuration space. Each cell holds at most one
//! open node (a cheaper arrival replaces it) and is *closed* once its node
//! is expanded: later arrivals in a closed cell are dropped. A primitive is
//! kept only if the same certificate as the final path's accepts it (the
//! car: [`hitch_world::check::check_path`]; the trailer: the walk of
//! [`crate::trailer::check_motion`] with both bodies, the robot–trailer
//! distance and the joint limit `|φ| ≤ φ_max`), so every path the search
//! returns is certified piece by piece. The car evaluates the clearance
//! at the node, the first sample of every primitive's walk, once per
//! expansion ([`hitch_world::check::check_path_from`]), and looks the
//! holonomic bound of a primitive's end up before walking it (an end
//! that cannot reach the goal is dropped unchecked).
//!
//! | | car | robot + trailer |
//! |---|---|---|
//! | state | `(x, y, θ)` | `(x, y, θ, φ)` |
//! | primitives | arcs of the turning radius `R` left, right and straight, forward and reverse, length `max(1.5 h, R·5°)` | constant controls `u = (±cos a, sin a)`, `a ∈ {0, ±0.3, ±0.6}`, for a time `max(1.5 h, 0.5)`, in closed form ([`crate::trailer::primitive_pose`]) |
//! | cells | `h × h × 5°` | `h × h × 5° × 0.1 rad` |
//! | cost | length `+ (cusp_penalty + step)` per gear change | `∫√(u₁² + u₂²) dt + (cusp_penalty + step)` per gear change |
//! | heuristic | `max(RS(q, goal), D_c(q)/√(1 + d²/R²))` | `max(√(D_r² + Δθ²), √(D_t² + l_t²Δψ²)/max(1, l_r))` |
//! | analytic expansion | [`hitch_car::reeds_shepp::shortest`] to the goal, checked | the first stage of exact steering (`hitch_planner::exact`) to the goal, certified |
//!
//! The gear-change cost adds one primitive step to the cost's cusp
//! penalty, a tie-break against needless manoeuvres; the search cost is
//! therefore never below the path's cost, and a lower bound of the latter
//! is one of the former.
//!
//! ## The heuristic, and why it is admissible
//!
//! *Holonomic part* (obstacles, no kinematics): a distance-to-goal map, an
//! 8-connected Dijkstra from the goal over cells that *may* hold the
//! centre of a disk inside the body (`field.rs`): a cell is blocked only if
//! its centre's clearance is `≤ r + m/2 − h/√2`, so no point of it keeps
//! the certificate's `m/2` for the disk, and a continuous path of the disk
//! centre only crosses free cells. Its grid distance, less the slack of the
//! two end cells (`2√2 h`) and divided by the octile factor `1/cos(π/8)`,
//! bounds that path's length from below.
//!
//! * Car: the disk is the inscribed one about the footprint's centre
//!   (radius [`hitch_world::Footprint::inner_radius`], at the offset `d`
//!   ahead of the rear axle). The centre moves at `|v|√(1 + d²κ²)` with
//!   `|κ| ≤ 1/R`, so the rear axle's length — the cost — is at least the
//!   centre's divided by `√(1 + d²/R²)`.
//! * Trailer: the robot's reference point `(x, y)` moves at `|u₁| ≤ |u|`,
//!   and `θ` turns at `|u₂| ≤ |u|`; by Minkowski's inequality
//!   `∫|u| ≥ √((∫|u₁|)² + (∫|u₂|)²) ≥ √(D_r² + Δθ²)`, where `D_r` is the
//!   map's bound for the reference point (with the largest disk about it
//!   inside the robot's body, `min(w/2, r, ℓ − r)` for a rectangle) and `Δθ` the wrapped
//!   heading difference to the goal. The trailer's axle moves along the
//!   trailer's heading `ψ = θ + φ` at `v` while `ψ` turns at `ω`, and
//!   `v² + l_t²ω² ≤ max(1, l_r)²|u|²` ([`crate::trailer`], "No
//!   tunnelling"); so likewise `∫|u| ≥ √(D_t² + l_t²Δψ²)/max(1, l_r)`,
//!   `D_t` the bound of the axle's map (to the goal's axle, with the
//!   largest disk about the axle inside the trailer's body) and `Δψ` the
//!   wrapped trailer heading difference.
//!
//! *Kinematic part* (car): the Reeds–Shepp length without obstacles is the
//! shortest length of any path of curvature `≤ 1/R` to the goal. The
//! maximum of two lower bounds is a lower bound.
//!
//! Both search with a weighted heuristic (weighted A*, priority
//! `g + w·h`): the car `w = 1.5`, the trailer `w = 2.5` (its expansions
//! cost a certified walk of two bodies each; on the shipped corridor
//! `w = 1.5` closed 11,104 states for cost 35.41, `w = 2.5` 248 states for
//! 36.24). A weight changes which path is found first, not completeness.
//! The analytic expansion ends a search early with a path that is not
//! necessarily the cheapest at the resolution; the shortcut pass of the
//! car's and the trailer's planners runs on it afterwards.
//!
//! ## Resolution, completeness, budgets
//!
//! The resolution is the planar cell size `h`: for the car half the
//! footprint's inner radius clamped to `[0.05, 0.5]` m ([`Options::grid`]
//! overrides it), for the trailer `0.4` m; both coarsened until the planar
//! grid has at most [`Options::max_cells`] cells. When the open list
//! empties at `h`, the search runs again at `h/2`, the finest level; when it
//! empties there too, every cell reachable by primitives from the start
//! has been closed without reaching the goal and the answer is
//! [`Error::NoPathAtResolution`] ("no path at resolution r", with the
//! number of states closed at that level).
//!
//! Budgets are counts, never clocks: a level may close at most as many
//! states as its grid has cells (`(area/h²)` planar cells times the heading
//! and joint bins, so the budget never cuts a level short of
//! completeness on its own), and `auto` runs it with smaller counts
//! ([`crate::trailer`]). The trailer's analytic expansion follows a count
//! schedule, at most 400 attempts per level, each only where both distance
//! maps' bounds are within `1.1 ×` the straight distance `+ 1 m` (the way
//! is open: exact steering knows no obstacles): on the start; *far* from
//! the goal (heuristic below `2(l_r + l_t) + 4` m) once the closed count
//! reaches 256, 512, 1024, … (a failed far attempt costs as much as
//! hundreds of expansions and, on the families, almost never succeeds);
//! *near* the goal (within twice RRT-Connect's bridge gate, `|Δp| ≤ 3 m`,
//! `|Δθ| ≤ 0.5`, `|Δφ| ≤ 0.3`) on every near node, the `n`-th failure
//! delaying the next near attempt by `n` expansions. The trailer's tree
//! grows from the tighter end (the smaller body clearance of the start and
//! the goal; ties: the start): grown from the goal, its primitives are
//! driven backwards (`−u` inverts the flow of `u`) after a bridge of exact
//! steering from the start, so that the steering, which knows no
//! obstacles, ends in the open. [`Options::time_limit`], the
//! user's clock, stops a search with [`Error::NoPath`] ("time limit
//! reached before a first feasible path").
//!
//! [`Options::grid`]: crate::Options::grid
//! [`Options::max_cells`]: crate::Options::max_cells
//! [`Options::time_limit`]: crate::Options::time_limit
//! [`Error::NoPath`]: crate::Error::NoPath
//! [`Error::NoPathAtResolution`]: crate::Error::NoPathAtResolution

pub(crate) mod car;
mod field;
pub(crate) mod trailer;

use crate::error::Error;

/// A level of the search: its planar cell size (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Resolution {
    pub(crate) cell: f64,
}

/// What a successful search spent.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Outcome {
    /// States closed (expanded) at the level that found the path.
    pub(crate) closed: usize,
    /// Steering calls (Reeds–Shepp evaluations, exact steering calls).
    pub(crate) steer_calls: usize,
    /// Analytic expansions tried.
    pub(crate) analytic: usize,
}

/// The levels `h`, `h/2` (module docs): the first that finds a path, or
/// the finest level's [`Error::NoPathAtResolution`]; any other error ends
/// the search at once. `run(resolution, budget)` searches one level;
/// `states(h)` is the number of cells of the level of cell size `h` (its
/// budget, capped by `cap`).
pub(crate) fn by_levels<T>(
    h: f64,
    cap: Option<usize>,
    states: impl Fn(f64) -> usize,
    mut run: impl FnMut(Resolution, usize) -> Result<T, Error>,
) -> Result<T, Error> {
    let levels = [h, 0.5 * h];
    let mut last = None;
    for (i, &cell) in levels.iter().enumerate() {
        let budget = cap.map_or(states(cell), |c| c.min(states(cell)));
        match run(Resolution { cell }, budget) {
            Ok(t) => return Ok(t),
            Err(e @ Error::NoPathAtResolution { .. }) if i + 1 < levels.len() => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or(Error::NoPath {
        reason: "internal: no level of hybrid A* ran".into(),
    }))
}
