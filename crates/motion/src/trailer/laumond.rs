//! Laumond's scheme for the robot with a trailer: guides of two kinds in
//! parallel, each subdivided by exact steering.

use super::ctx::Ctx;
use super::lattice::{LOCAL_EXPANSIONS, search};
use super::motion::{Motion, SteerCall, cusps};
use super::rig::Rig;
use super::{guide, subdivide};
use crate::options::Options;
use hitch_core::Deadline;
use hitch_trailer::TrailerPose;
use hitch_world::World;

/// Steering calls per metre of guide that one kind of guide (robot or
/// axle) may spend in [`crate::TrailerMethod::Auto`] before `auto` moves
/// on to direct steering and RRT-Connect: after a guide fails to
/// subdivide, the next guide of its kind is tried only while the kind's
/// calls are below `LAUMOND_CALLS_PER_METRE × max(L, 10 m)`, `L` the first
/// guide's length. A count of work, not a clock: the same query spends the
/// same calls and returns the same path on any machine and under any load
/// (each subdivision is itself capped at 600 calls).
pub(crate) const LAUMOND_CALLS_PER_METRE: f64 = 30.0;

/// Laumond's scheme (module docs): the robot guides ([`guide::GUIDES`])
/// and the axle guides ([`guide::AXLE_GUIDES`]) as two candidates run in
/// parallel (`rayon::join`); within each the guides are tried in order and
/// the first that subdivides wins; of the two results the cheaper
/// (`cost + cusp_penalty · cusps`, ties: the robot guide) is kept — the
/// same on any number of threads. (The robot guides themselves are not
/// planned in parallel: on the loading bay the second guide's junction
/// needs the primitive search and competes for the cores, for the same
/// path.)
pub(crate) fn laumond(
    cx: &mut Ctx,
    start: &TrailerPose,
    goal: &TrailerPose,
    budget: Option<f64>,
) -> Found {
    let (world, rig, opt) = (cx.world, cx.rig, cx.opt);
    let deadline = cx.deadline;
    let run = |axle: bool| first_guide(world, &rig, opt, deadline, budget, start, goal, axle);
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
pub(crate) type Found = Option<(Vec<Motion>, Vec<SteerCall>, String)>;

/// The first guide of one kind (robot or axle) that subdivides (see
/// [`laumond`]), with the number of steering calls made; `per_metre`:
/// the kind's call budget ([`LAUMOND_CALLS_PER_METRE`]; `None`: all
/// guides are tried).
#[allow(clippy::too_many_arguments)]
pub(crate) fn first_guide(
    world: &World,
    rig: &Rig,
    opt: &Options,
    deadline: Deadline,
    per_metre: Option<f64>,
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
    let mut budget = None;
    for &gp in list {
        if deadline.expired() || budget.is_some_and(|b| calls as f64 >= b) {
            break;
        }
        // The car planner of the guide gets what is left of the limit.
        let gopt = Options {
            time_limit: deadline.remaining().map(|r| r.as_secs_f64().max(1e-9)),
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
        if budget.is_none() {
            budget = per_metre.map(|k| k * g.length.max(10.0));
        }
        // The local fallback at a junction: the primitive search between
        // the ends of the spanning piece (its own context: no progress).
        let mut local = |a: &TrailerPose, b: &TrailerPose| {
            let mut lcx = Ctx {
                world,
                rig: *rig,
                opt,
                deadline,
                calls: 0,
                progress: None,
            };
            let mut e = 0;
            search(&mut lcx, *a, *b, &mut e, LOCAL_EXPANSIONS, 2.0)
                .ok()
                .map(|g| g.into_iter().flatten().collect::<Vec<Motion>>())
        };
        let (got, n) = subdivide::subdivide(
            world,
            rig,
            opt.margin,
            &g,
            &mut subdivide::Hooks {
                local: &mut local,
                deadline,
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
