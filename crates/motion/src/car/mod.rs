//! The car planner: Laumond, Jacobs, Taïx & Murray (1994), the scheme of the
//! seed paper's §3.
//!
//! 1. **Holonomic path** of the footprint centre, in stages tried in the
//!    order of one declared list (`holonomic/mod.rs`, `HOLONOMIC_STAGES`; the
//!    first whose subdivision succeeds wins, and the plan records it in
//!    [`CarPlan::holonomic_method`]): a disk of the circumscribed radius
//!    ("outer disk": every heading is free along its path), a disk of the
//!    mean of the inscribed and circumscribed radii ("mid disk", with a
//!    tenth of the steering budget), and the footprint itself on an
//!    `(x, y, θ)` grid ("footprint (x, y, θ)"). The disks' paths are A* on
//!    an 8-connected grid over the bounds, string-pulled by exact disk
//!    sweeps; a cell blocked for the inscribed disk
//!    ([`Footprint::inner_radius`]) is blocked for every heading, so if no
//!    holonomic path exists, no feasible path does.
//! 2. **Subdivision**: configurations along the holonomic path carry the
//!    tangent heading (or its reverse); the Reeds–Shepp shortest path
//!    ([`hitch_car::reeds_shepp::shortest`]) between two of them is
//!    accepted if [`hitch_world::check::check_path`] certifies it, otherwise the piece is split
//!    at its midpoint, recursively (depth [`Options::max_depth`]).
//! 3. **Optimization** (shortcuts): two arc lengths `s_a < s_b` drawn from a
//!    seeded generator; the stretch between them is replaced by the
//!    Reeds–Shepp path of their poses when that is collision-free and
//!    cheaper (`length + cusp_penalty · cusps`).
//!
//! **Second method** ([`CarMethod::RrtConnect`], `hitch plan --method
//! rrt-connect`): RRT-Connect (Kuffner & LaValle 2000) with Reeds–Shepp
//! steering instead of stages 1–2: trees from the start and the goal, each
//! iteration draws a pose (uniform in the bounds and the heading, every
//! tenth draw the other tree's root), extends one tree towards it by at
//! most 2 m of the Reeds–Shepp path from its nearest node (distance
//! `|Δp| + R|Δθ|`), then connects the other tree to the new node by the
//! whole Reeds–Shepp path if [`hitch_world::check::check_path`] certifies it (else extends it
//! one step); the trees swap roles. Goal-tree edges are driven backwards
//! (segments reversed, gears flipped). Then stage 3.
//!
//! **Third method** ([`CarMethod::HybridAStar`], `--method hybrid-a*`):
//! the resolution-complete search of [`crate::hybrid`], then stage 3.
//!
//! **Auto** ([`CarMethod::Auto`], `--method auto`, the default): Hybrid A*
//! within [`AUTO_HYBRID_PER_CELL`] expansions per planar cell of its first
//! level (per level), else Laumond's scheme (stages 1–2 on their budget
//! of steering calls), else RRT-Connect (its iteration cap), else Hybrid
//! A* without a budget, whose answer is a path or
//! [`Error::NoPathAtResolution`]. Two proofs that no path exists end it
//! early: when the footprint's inscribed disk cannot reach the goal
//! (Hybrid A*'s holonomic map, after its first stage: its
//! [`Error::NoPathAtResolution`] at once), and, after Laumond's scheme,
//! when the footprint cannot reach it even omnidirectionally
//! (`holonomic/omni.rs`: cells of poses every one of which keeps less than
//! half the margin separate the start from the goal; within
//! [`AUTO_OMNI_PER_CELL`] cells per planar cell; [`Error::NoPath`] whose
//! reason starts with "no path exists"). The first path found goes through
//! stage 3 ([`CarPlan::holonomic_method`] names the stage that found it:
//! `hybrid-a*`, a holonomic stage of Laumond's scheme, or `rrt-connect`).
//! Every switch is a count, so the same query gives the same path on any
//! machine and load; only [`Options::time_limit`] is a clock. Measured
//! on the committed families (`crates/scenarios/RESULTS.md`): Hybrid A*'s
//! paths are the shortest any method found on nearly every problem it
//! solves, and Laumond's scheme solves the tight manoeuvres (parallel
//! parking with many cusps) Hybrid A*'s fixed-length primitives need many
//! expansions for; hence the order.
//!
//! Deterministic for a given [`Options::seed`] as long as the time limit is
//! not hit (the limit cuts the optimization short and returns the best path
//! so far; hitting it before a first feasible path is [`Error::NoPath`]).

mod ctx;
mod holonomic;
mod optimize;
mod pieces;
mod plan;
mod rrt;
mod shortcut;
mod subdivide;

use std::time::Instant;

use crate::error::Error;
use crate::options::{CarMethod, Options, Progress};
use ctx::Ctx;
use hitch_car::Pose;
use hitch_world::{Footprint, Scenario, Vehicle, World};
use holonomic::{FIELD, HOLONOMIC_STAGES, Path3, Stage, holonomic_path};
pub use pieces::cusps;
pub use plan::CarPlan;
use rrt::rrt_connect;
use shortcut::finish;
use subdivide::subdivide;

/// Plans the scenario's vehicle from its start to its goal.
pub fn plan_scenario(scenario: &Scenario, options: &Options) -> Result<CarPlan, Error> {
    plan_scenario_with_progress(scenario, options, None)
}

/// [`plan_scenario`] with progress reports.
pub fn plan_scenario_with_progress(
    scenario: &Scenario,
    options: &Options,
    progress: Option<Progress>,
) -> Result<CarPlan, Error> {
    match scenario.vehicle {
        Vehicle::Car {
            turning_radius,
            footprint,
        } => plan_car_with(
            &scenario.world,
            &footprint,
            turning_radius,
            scenario.start.pose,
            scenario.goal.pose,
            options,
            progress,
        ),
        Vehicle::Trailer { .. } | Vehicle::Truck { .. } => Err(Error::Unsupported(
            "hitch_motion::car plans cars; plan a robot with a trailer or a truck with hitch_motion::plan".into(),
        )),
    }
}

/// Plans a car with minimal turning radius `radius` and body `footprint`
/// from `start` to `goal` (rear-axle poses) in `world`.
pub fn plan_car(
    world: &World,
    footprint: &Footprint,
    radius: f64,
    start: Pose,
    goal: Pose,
    options: &Options,
) -> Result<CarPlan, Error> {
    plan_car_with(world, footprint, radius, start, goal, options, None)
}

fn plan_car_with(
    world: &World,
    footprint: &Footprint,
    radius: f64,
    start: Pose,
    goal: Pose,
    options: &Options,
    progress: Option<Progress>,
) -> Result<CarPlan, Error> {
    let t0 = Instant::now();
    footprint.validate("footprint")?;
    if !(radius.is_finite() && radius > 0.0) {
        return Err(Error::Invalid {
            field: "turning_radius".into(),
            reason: format!("{radius} is not a positive number"),
        });
    }
    if !(options.margin.is_finite() && options.margin > 0.0) {
        return Err(Error::Invalid {
            field: "margin".into(),
            reason: format!("{} is not a positive number", options.margin),
        });
    }
    let start = start.check_finite("start")?;
    let goal = goal.check_finite("goal")?;
    let mut cx = Ctx {
        world,
        fp: footprint,
        radius,
        opt: options,
        t0,
        deadline: options.deadline_from(t0),
        calls: 0,
        budget: 0,
        progress,
    };
    for (field, q) in [("start", start), ("goal", goal)] {
        if !cx.pose_free(q) {
            return Err(Error::Collides {
                field,
                what: format!("clearance below the margin {} m", options.margin),
            });
        }
    }
    match options.method {
        CarMethod::RrtConnect => {
            let pieces = rrt_connect(&mut cx, start, goal)?;
            finish(&mut cx, pieces, start, goal, Vec::new(), "rrt-connect")
        }
        CarMethod::HybridAStar => {
            let pieces = hybrid(&mut cx, start, goal, None)?;
            finish(&mut cx, pieces, start, goal, Vec::new(), "hybrid-a*")
        }
        CarMethod::Laumond => {
            let (pieces, holonomic, method) = laumond(&mut cx, start, goal)?;
            finish(&mut cx, pieces, start, goal, holonomic, method)
        }
        CarMethod::Auto => auto(&mut cx, start, goal),
    }
}

/// Hybrid A* expansions per planar cell of the first level, `auto`'s
/// budget for its first stage (per level).
pub const AUTO_HYBRID_PER_CELL: usize = 4;

/// Cells of the omnidirectional proof of no path (`auto`, after Laumond's
/// scheme) per planar cell of Hybrid A*'s first level, in all: one
/// clearance evaluation each, as many as about 4 expansions of 6
/// primitives take.
pub const AUTO_OMNI_PER_CELL: usize = 24;

/// `auto` (module docs, "Auto"): the stages in turn on budgets of work,
/// the first path found optimized by [`finish`].
fn auto(cx: &mut Ctx, start: Pose, goal: Pose) -> Result<CarPlan, Error> {
    let b = cx.world.bounds();
    let h = crate::hybrid::car::cell_size(cx.world, cx.fp, cx.opt);
    let cells = ((b[2] - b[0]) * (b[3] - b[1]) / (h * h)).ceil() as usize + 1;
    let mut failures = Vec::new();
    // The complete answer when the budgeted search already exhausted its
    // finest level (the last stage would repeat it).
    let mut exhausted = None;
    match hybrid(
        cx,
        start,
        goal,
        Some(AUTO_HYBRID_PER_CELL.saturating_mul(cells)),
    ) {
        Ok(pieces) => return finish(cx, pieces, start, goal, Vec::new(), "hybrid-a*"),
        Err(e) => {
            failures.push(format!("hybrid A* (budget): {e}"));
            if matches!(e, Error::NoPathAtResolution { .. }) {
                // Where the footprint's inscribed disk cannot reach the
                // goal, the search's answer is a proof: no method would
                // find a path, so none is tried.
                if crate::hybrid::car::disk_sealed(&hybrid_query(cx), start, goal) {
                    return Err(e);
                }
                exhausted = Some(e);
            }
        }
    }
    if !cx.out_of_time() {
        match laumond(cx, start, goal) {
            Ok((pieces, holonomic, method)) => {
                return finish(cx, pieces, start, goal, holonomic, method);
            }
            Err(e) => failures.push(format!("laumond: {e}")),
        }
    }
    // The proof that the footprint cannot reach the goal even
    // omnidirectionally (`holonomic/omni.rs`), on cells of the first
    // level's size with 72 headings, then half of it with 144, within
    // AUTO_OMNI_PER_CELL cell evaluations per planar cell of the first
    // level in all: a proof ends `auto` before the costlier stages.
    if !cx.out_of_time() {
        let mut left = AUTO_OMNI_PER_CELL.saturating_mul(cells);
        for (cell, headings) in [(h, 72), (0.5 * h, 144)] {
            match holonomic::omni_sealed(
                cx.world,
                cx.fp,
                start,
                goal,
                cx.opt.margin,
                cell,
                headings,
                left,
            ) {
                holonomic::Omni::Sealed(n) => {
                    return Err(Error::NoPath {
                        reason: format!(
                            "no path exists: the footprint cannot reach the goal even omnidirectionally (every pose of the cells around the start's keeps less than half the margin; cells {cell:.4} m × {headings} headings, {n} looked at; {})",
                            failures.join("; ")
                        ),
                    });
                }
                holonomic::Omni::Unknown(n) => left = left.saturating_sub(n),
            }
            if left == 0 || cx.out_of_time() {
                break;
            }
        }
    }
    if !cx.out_of_time() {
        match rrt_connect(cx, start, goal) {
            Ok(pieces) => return finish(cx, pieces, start, goal, Vec::new(), "rrt-connect"),
            Err(e) => failures.push(format!("rrt-connect: {e}")),
        }
    }
    if cx.out_of_time() {
        return Err(Error::NoPath {
            reason: format!(
                "time limit reached before a first feasible path ({})",
                failures.join("; ")
            ),
        });
    }
    if let Some(e) = exhausted {
        return Err(e);
    }
    // The complete search: a path, or "no path at resolution r".
    let pieces = hybrid(cx, start, goal, None)?;
    finish(cx, pieces, start, goal, Vec::new(), "hybrid-a*")
}

/// The query of Hybrid A* for the car of `cx`.
fn hybrid_query<'a>(cx: &Ctx<'a>) -> crate::hybrid::car::CarQuery<'a> {
    crate::hybrid::car::CarQuery {
        world: cx.world,
        fp: cx.fp,
        radius: cx.radius,
        opt: cx.opt,
        deadline: cx.deadline,
    }
}

/// Hybrid A* ([`crate::hybrid::car::plan`]) with an expansion cap per level.
fn hybrid(
    cx: &mut Ctx,
    start: Pose,
    goal: Pose,
    cap: Option<usize>,
) -> Result<Vec<hitch_car::Path>, Error> {
    let (pieces, calls) = crate::hybrid::car::plan(&hybrid_query(cx), start, goal, cap)?;
    cx.calls += calls;
    Ok(pieces)
}

/// Laumond's scheme, stages 1–2 (module docs): the pieces, the holonomic
/// path and the name of its stage.
fn laumond(
    cx: &mut Ctx,
    start: Pose,
    goal: Pose,
) -> Result<
    (
        Vec<hitch_car::Path>,
        Vec<hitch_world::geom::Point>,
        &'static str,
    ),
    Error,
> {
    let (world, footprint, options) = (cx.world, cx.fp, cx.opt);
    let d = footprint.center_offset();
    // Holonomic stages, cheapest first; the first whose subdivision succeeds
    // wins (see `holonomic_path`).
    let mut pieces = Vec::new();
    let mut failures = Vec::new();
    FIELD.with(|f| f.set(None));
    for stage in HOLONOMIC_STAGES {
        if let Some(f) = cx.progress {
            f(stage.name(), 0.0);
        }
        if cx.out_of_time() {
            break;
        }
        let path3 = match holonomic_path(world, footprint, start, goal, options, stage, cx.deadline)
        {
            Ok(p) => p,
            Err(e) => {
                failures.push(format!("{}: {e}", stage.name()));
                continue;
            }
        };
        let poly = Path3::new(path3, footprint.outer_radius());
        let total = poly.length;
        cx.budget = cx.calls
            + match stage {
                Stage::MidDisk => options.max_steer_calls / 10,
                _ => options.max_steer_calls,
            };
        let ok = subdivide(
            cx,
            &poly,
            d,
            (start, 0.0),
            (goal, total),
            options.max_depth,
            &mut pieces,
        );
        if ok {
            let holonomic = poly.pts.iter().map(|q| [q[0], q[1]]).collect();
            return Ok((pieces, holonomic, stage.name()));
        }
        pieces.clear();
        failures.push(format!(
            "{}: Reeds–Shepp subdivision failed (depth {}, {} steering calls so far)",
            stage.name(),
            options.max_depth,
            cx.calls
        ));
    }
    let mut reason = failures.join("; ");
    if cx.out_of_time() {
        reason = format!("time limit reached before a first feasible path ({reason})");
    }
    Err(Error::NoPath { reason })
}

#[cfg(test)]
mod tests {
    use super::pieces::split_path;
    use super::*;
    use hitch_car::reeds_shepp;
    use hitch_world::Obstacle;

    #[test]
    fn split_path_keeps_the_geometry() {
        let p =
            reeds_shepp::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(3.0, 4.0, 2.0), 1.5).unwrap();
        for s in [0.0, 0.3, 1.0, p.length() * 0.7, p.length()] {
            let (a, b) = split_path(&p, s);
            assert!((a.length() + b.length() - p.length()).abs() < 1e-12);
            assert!(a.end_pose().distance(p.pose_at(s)) < 1e-12);
            assert!(b.end_pose().distance(p.end_pose()) < 1e-9);
        }
    }

    #[test]
    fn plans_around_a_wall_and_reports_no_path_when_sealed() {
        let car = Footprint::Rectangle {
            length: 2.0,
            width: 1.0,
            rear_overhang: 0.5,
        };
        let mut w = World::new([0.0, 0.0, 30.0, 20.0]).unwrap();
        w.add(
            Obstacle::Polygon {
                points: vec![[14.0, 0.0], [16.0, 0.0], [16.0, 14.0], [14.0, 14.0]],
            },
            "wall",
        )
        .unwrap();
        let (a, b) = (Pose::new(5.0, 5.0, 0.0), Pose::new(25.0, 5.0, 0.0));
        let plan = plan_car(&w, &car, 2.0, a, b, &Options::default()).unwrap();
        assert!(plan.end_pose().distance(b) < 1e-6);
        assert!(plan.length >= 20.0 && plan.length <= plan.initial_length + 1e-9);
        assert!(plan.clearance.certified >= 0.5 * 0.02);
        // Deterministic for a seed; another seed may give another path.
        let again = plan_car(&w, &car, 2.0, a, b, &Options::default()).unwrap();
        assert_eq!(again.length.to_bits(), plan.length.to_bits());
        // A time limit too short for a first path is a clear error.
        let hurry = Options {
            time_limit: Some(1e-9),
            ..Options::default()
        };
        match plan_car(&w, &car, 2.0, a, b, &hurry) {
            Err(Error::NoPath { reason }) => assert!(reason.contains("time limit"), "{reason}"),
            other => panic!("expected a time-limit error, got {other:?}"),
        }
        let mut sealed = w.clone();
        sealed
            .add(
                Obstacle::Polygon {
                    points: vec![[14.0, 14.0], [16.0, 14.0], [16.0, 20.0], [14.0, 20.0]],
                },
                "cap",
            )
            .unwrap();
        // The default (`auto`) ends with the complete search's answer;
        // Laumond's scheme alone says it found no path.
        assert!(matches!(
            plan_car(&sealed, &car, 2.0, a, b, &Options::default()),
            Err(Error::NoPathAtResolution { closed, .. }) if closed > 0
        ));
        let laumond = Options {
            method: CarMethod::Laumond,
            ..Options::default()
        };
        assert!(matches!(
            plan_car(&sealed, &car, 2.0, a, b, &laumond),
            Err(Error::NoPath { .. })
        ));
    }
}
