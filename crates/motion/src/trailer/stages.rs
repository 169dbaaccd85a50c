//! The stages of the trailer planner (module docs of [`crate::trailer`],
//! "Scheme"): each returns a first path (`Some`), hands over to the next
//! stage (`None`), or ends the query (`Err`).

use super::ctx::Ctx;
use super::field::Field;
use super::lattice::{MAX_EXPANSIONS, search};
use super::laumond::LAUMOND_CALLS_PER_METRE;
use super::motion::{Motion, MotionLaw, SteerCall, simulate};
use super::rig::Rig;
use super::{laumond, repair, rrt};
use crate::error::Error;
use crate::options::TrailerMethod;
use hitch_trailer::TrailerPose;

/// A stage of the trailer planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Laumond's scheme along robot and axle guides, subdivided by exact
    /// steering (step 1).
    Laumond,
    /// One exact steering call from the start to the goal (step 2).
    DirectSteering,
    /// RRT-Connect over motion primitives, the trees joined by exact
    /// steering (step 3).
    RrtConnect,
    /// The bidirectional primitive lattice (step 4).
    Lattice,
    /// Hybrid A* with analytic expansion by exact steering
    /// ([`crate::hybrid`]).
    HybridAStar,
}

/// The stages [`TrailerMethod::Auto`] tries, in order; the first that
/// finds a path wins: Hybrid A* capped at [`HYBRID_AUTO_FACTOR`] /
/// [`HYBRID_AUTO_DIVISOR`] expansions per planar cell of its first level
/// (its first analytic expansion is the quick exact steering from the
/// start), RRT-Connect capped at 4,000 iterations, Hybrid A* without the
/// cap (every level may close all its states: it finds a path, proves
/// that none exists at its finest resolution, or meets the time limit),
/// and, after such a proof only (a path may exist at another
/// resolution), the lattice (at most as many expansions as the proof
/// closed states: a count scaled to the problem),
/// Laumond's scheme within a budget of steering calls per metre of
/// guide, and direct steering only where the grid distance is near the
/// straight one. When no stage finds a path the proof is `auto`'s answer
/// ([`Error::NoPathAtResolution`]; the second run of Hybrid A* is skipped
/// when the first already proved it). On the families
/// (`crates/scenarios/RESULTS.md`) Hybrid A*'s paths were the cheapest
/// (worst 1.53 × the best against RRT-Connect's 4.01 and Laumond's 2.28)
/// but half its successes needed more than ≈ 600 closed states, while
/// RRT-Connect found a first path most often (92–100 % in five
/// families); Laumond's scheme and the lattice found 2 of 105 first
/// paths when they came before the uncapped search, and on the corridor
/// problems without a path they took most of the time limit before it
/// (the lattice found one of the two, where Hybrid A* proves no path at
/// its 0.2 m; so it comes first after the proof). A failed direct
/// steering call costs up to a second. Every budget is a
/// count of work: the cascade takes the same branch on any machine and
/// under any load.
pub const AUTO_STAGES: [Stage; 6] = [
    Stage::HybridAStar,
    Stage::RrtConnect,
    Stage::HybridAStar,
    Stage::Lattice,
    Stage::Laumond,
    Stage::DirectSteering,
];

/// Expansions per [`HYBRID_AUTO_DIVISOR`] planar cells of its first level
/// that Hybrid A* may close in `auto` before RRT-Connect is tried (a count
/// scaled to the map's area).
pub const HYBRID_AUTO_FACTOR: usize = 1;

/// See [`HYBRID_AUTO_FACTOR`]: Hybrid A* in `auto` closes at most
/// `HYBRID_AUTO_FACTOR · cells / HYBRID_AUTO_DIVISOR` states (a 30 × 20 m
/// yard at 0.4 m: 937).
pub const HYBRID_AUTO_DIVISOR: usize = 4;

/// The stages of a method: all of [`AUTO_STAGES`] for `auto`, else the
/// method's one stage.
pub(crate) fn of(method: TrailerMethod) -> &'static [Stage] {
    match method {
        TrailerMethod::Auto => &AUTO_STAGES,
        TrailerMethod::Laumond => &[Stage::Laumond],
        TrailerMethod::Lattice => &[Stage::Lattice],
        TrailerMethod::RrtConnect => &[Stage::RrtConnect],
        TrailerMethod::HybridAStar => &[Stage::HybridAStar],
    }
}

/// A first path: motions, steering calls, method name.
pub(crate) type First = (Vec<Motion>, Vec<SteerCall>, String);

/// Laumond's scheme (`alone`: without the budget, and its failure ends
/// the query). A path missing the goal by more than `1e-7` gets the tail
/// repair; if that fails, `auto` goes on to the other stages.
pub(crate) fn laumond(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    alone: bool,
) -> Result<Option<First>, Error> {
    cx.report("laumond", 0.0);
    let budget = (!alone).then_some(LAUMOND_CALLS_PER_METRE);
    let mut found = laumond::laumond(cx, &start, &goal, budget);
    let mut repair_error = None;
    if let Some((m, c, name)) = found.take() {
        match close_goal_error(cx, start, goal, m, c) {
            Ok((m, c)) => found = Some((m, c, name)),
            Err(e) => repair_error = Some(e),
        }
    }
    if !alone || found.is_some() {
        return Ok(found);
    }
    if let Some(e) = repair_error {
        return Err(e);
    }
    Err(Error::NoPath {
        reason: if cx.out_of_time() {
            format!(
                "time limit reached before a first feasible path (laumond, {} exact steering calls)",
                cx.calls
            )
        } else {
            "laumond: no guide could be subdivided into certified exact steering pieces (try --method rrt-connect or lattice)".into()
        },
    })
}

/// Direct exact steering, only where the 2-D grid distance is close to the
/// straight one (an exact steering call that fails costs up to 1 s; cells
/// with positive clearance: `disk_clearance` is 0 inside obstacles), and
/// not once the time limit has passed.
pub(crate) fn direct(cx: &mut Ctx, start: TrailerPose, goal: TrailerPose) -> Option<First> {
    if cx.out_of_time() {
        return None;
    }
    cx.report("exact steering", 0.0);
    let field = Field::new(cx.world, [goal.x, goal.y], 1e-6);
    let straight = (goal.x - start.x).hypot(goal.y - start.y);
    if field.at([start.x, start.y]) > 1.1 * straight + 1.0 {
        return None;
    }
    let m = cx.steer(&start, &goal)?;
    let call = SteerCall {
        first: 0,
        len: m.len(),
        from: start,
        to: goal,
    };
    Some((m, vec![call], "direct exact steering".into()))
}

/// RRT-Connect, then the tail repair (`alone`: 20,000 iterations, every
/// failure ends the query; in `auto`: 4,000 iterations, a search that
/// finds nothing or runs out of time and a failed repair hand over to the
/// lattice, which reports the limit). `expansions` gets the tree size.
pub(crate) fn rrt_connect(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    alone: bool,
    expansions: &mut usize,
) -> Result<Option<First>, Error> {
    cx.report("rrt-connect", 0.0);
    let iterations = if alone {
        rrt::RRT_ITERATIONS
    } else {
        rrt::AUTO_ITERATIONS
    };
    let (groups, nodes) = match rrt::rrt_connect(cx, start, goal, iterations) {
        Ok(r) => r,
        Err(Error::NoPath { .. }) if !alone => return Ok(None),
        Err(e) => return Err(e),
    };
    *expansions = nodes;
    let (m, c) = calls_of_groups(&cx.rig, start, goal, groups)?;
    let name = format!("rrt-connect ({nodes} nodes)");
    match repair::repair_tail(cx, start, goal, m, c) {
        Ok((m, c)) => Ok(Some((m, c, name))),
        Err(_) if !alone => Ok(None),
        Err(e) => Err(e),
    }
}

/// The bidirectional primitive lattice, then the goal repair; its
/// failure ends the query. `expansions` counts on from what it holds;
/// the lattice expands at most `budget` nodes (capped at
/// [`MAX_EXPANSIONS`]).
pub(crate) fn lattice(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    expansions: &mut usize,
    budget: usize,
) -> Result<First, Error> {
    let max = expansions.saturating_add(budget.min(MAX_EXPANSIONS));
    let groups = search(cx, start, goal, expansions, max, 2.0)?;
    let (m, c) = calls_of_groups(&cx.rig, start, goal, groups)?;
    let (m, c) = close_goal_error(cx, start, goal, m, c)?;
    Ok((
        m,
        c,
        "bidirectional primitives + exact steering".to_string(),
    ))
}

/// The motions and calls unchanged if their simulated end is within
/// `1e-7` of the goal, else [`repair::repair_tail`]'s repair (module docs: a
/// Laumond path's reversing pieces amplify the offsets of their starts).
pub(crate) fn close_goal_error(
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
    repair::repair_tail(cx, start, goal, motions, calls)
}

/// The motions and calls of the primitive search's groups (a primitive, or
/// a bridge of exact steering); each call's ends from the simulated path
/// (the last one: the goal).
pub(crate) fn calls_of_groups(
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

/// Hybrid A* ([`crate::hybrid`]), then the goal repair. Alone, every
/// level may close all its states and a failure ends the query; in `auto`
/// (`alone` false) a failure other than the time limit hands over to the
/// next stage, and a proof that no path exists at the finest resolution
/// ([`Error::NoPathAtResolution`]) is kept in `proof`; `capped`: each
/// level may close [`HYBRID_AUTO_FACTOR`] states per
/// [`HYBRID_AUTO_DIVISOR`] planar cells of the first (`auto`'s first run).
/// `expansions` counts on from what it holds.
pub(crate) fn hybrid(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    alone: bool,
    capped: bool,
    expansions: &mut usize,
    proof: &mut Option<Error>,
) -> Result<Option<First>, Error> {
    cx.report("hybrid a*", 0.0);
    let cap = capped.then(|| {
        let b = cx.world.bounds();
        let h = crate::hybrid::trailer::cell_size(cx.world, cx.opt);
        let cells = ((b[2] - b[0]) * (b[3] - b[1]) / (h * h)).ceil() as usize;
        (HYBRID_AUTO_FACTOR.saturating_mul(cells) / HYBRID_AUTO_DIVISOR).max(1)
    });
    let tq = crate::hybrid::trailer::TrailerQuery {
        world: cx.world,
        rig: cx.rig,
        opt: cx.opt,
        deadline: cx.deadline,
    };
    let (groups, out) = match crate::hybrid::trailer::plan(&tq, start, goal, cap) {
        Ok(r) => r,
        Err(e @ Error::NoPathAtResolution { .. }) if !alone => {
            *proof = Some(e);
            return Ok(None);
        }
        Err(Error::NoPath { .. }) if !alone && !cx.out_of_time() => return Ok(None),
        Err(e) => return Err(e),
    };
    cx.calls += out.steer_calls;
    *expansions += out.closed;
    let (m, c) = calls_of_groups(&cx.rig, start, goal, groups)?;
    let (m, c) = match close_goal_error(cx, start, goal, m, c) {
        Ok(r) => r,
        Err(_) if !alone => return Ok(None),
        Err(e) => return Err(e),
    };
    Ok(Some((
        m,
        c,
        format!("hybrid A* ({} states closed)", out.closed),
    )))
}
