//! The trailer path-optimization pass (module docs of [`crate::trailer`],
//! step 5), applied to every method's first path:
//!
//! 1. **Merge**: consecutive steering calls that are each one constant
//!    motion with the same controls (the straight and arc runs of Hybrid
//!    A*'s and the lattice's primitives) become one call of one motion —
//!    the same trajectory, in fewer, longer pieces, so that the shortcuts
//!    below span more of the path.
//! 2. **Greedy farthest shortcuts**: from each call boundary `i` in order,
//!    the boundaries `j ∈ {i + 8, i + 4}` (clipped to the path) whose
//!    [`cost_lower_bound`] is below the stretch's cost are steered to
//!    together by the first stage of exact steering
//!    ([`quick_steer_screened`], in parallel); the farthest `j` whose bridge is
//!    certified, cheaper (`cost + cusp_penalty · cusps`) and keeps the
//!    path's end at the goal replaces calls `i .. j` (so a bridge across a
//!    cusp that is cheaper removes the cusp), and the same `i` is tried
//!    again; else `i + 1`. The candidates of a boundary are chosen by
//!    their index only, and the farthest accepted wins whatever the order
//!    in which the threads finish: the result does not depend on the
//!    thread count. At most [`GREEDY_CALLS_PER_CALL`] steering calls per
//!    call of the merged path (a count, never a clock).
//! 3. **Random shortcuts** ([`super::shortcut`]): `draws` seeded draws of
//!    stretches of up to 8 calls, then the motions of duration `≤ 1e-9`
//!    dropped.
//!
//! Every accepted path is re-certified as a whole by
//! [`check_motion`] (bodies, robot–trailer distance, joint limit) and its
//! simulated end checked against the goal to `1e-7`. The time limit is
//! checked before every round of candidates; a pass it cuts short reports
//! so.

use rayon::prelude::*;

use super::certify::check_motion;
use super::ctx::Ctx;
use super::motion::{Motion, SteerCall, cusps};
use super::shortcut::shortcut;
use super::steer::{cost_lower_bound, quick_steer_screened};
use hitch_trailer::TrailerPose;

/// The steering calls the greedy pass may spend per call of the merged
/// path.
pub(crate) const GREEDY_CALLS_PER_CALL: usize = 4;

/// The offsets `j − i` the greedy pass tries from a boundary `i`,
/// farthest first (one round of candidates steered in parallel). Two
/// rather than the four `8, 5, 3, 2` of the second shift: the shorter
/// spans' bridges were rarely cheaper and the random shortcuts reach them
/// too. With [`quick_steer_screened`], the trailer problems of the dock,
/// yard, clutter and maps families took 0.4–0.6 × main's wall time per
/// family at a similar load, for median costs 0.6–2.7 % above main's
/// (`crates/scenarios/RESULTS.md`, "Trailer planner, third shift").
const GREEDY_SPANS: [usize; 2] = [8, 4];

/// What the pass did: the motions, the calls, the number of accepted
/// shortcuts (greedy and random), and whether the time limit cut it short.
pub(crate) struct Optimized {
    pub(crate) motions: Vec<Motion>,
    pub(crate) calls: Vec<SteerCall>,
    pub(crate) accepted: usize,
    pub(crate) timed_out: bool,
}

/// The pass (module docs): merge, greedy shortcuts, `draws` random
/// shortcuts.
pub(crate) fn optimize(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    motions: Vec<Motion>,
    calls: Vec<SteerCall>,
    draws: usize,
) -> Optimized {
    cx.report("optimize", 0.0);
    let (motions, calls) = merge(cx, start, goal, motions, calls);
    let (motions, calls, greedy, timed_out) = greedy(cx, start, goal, motions, calls);
    if timed_out {
        return Optimized {
            motions,
            calls,
            accepted: greedy,
            timed_out,
        };
    }
    let (motions, calls, random, timed_out) = shortcut(cx, start, goal, motions, calls, draws);
    Optimized {
        motions,
        calls,
        accepted: greedy + random,
        timed_out,
    }
}

/// `cost + cusp_penalty · cusps`.
fn penalized(cx: &Ctx, m: &[Motion]) -> f64 {
    m.iter().map(Motion::cost).sum::<f64>() + cx.opt.cusp_penalty * cusps(m) as f64
}

/// `true` if the path is certified and ends within `1e-7` of the goal.
fn certified(cx: &Ctx, start: TrailerPose, goal: TrailerPose, m: &[Motion]) -> bool {
    check_motion(cx.world, &cx.rig, start, m, cx.opt.margin)
        .is_some_and(|(_, _, e)| hitch_planner::piece::pose_error(&e, &goal) <= 1e-7)
}

/// The controls of a call that is one constant motion.
fn constant_of(motions: &[Motion], c: &SteerCall) -> Option<(f64, f64, f64)> {
    match (c.len, motions.get(c.first)) {
        (1, Some(Motion::Constant { u1, u2, duration })) => Some((*u1, *u2, *duration)),
        _ => None,
    }
}

/// Step 1 of the pass (module docs): runs of one-constant-motion calls
/// with equal controls merged; the path as it was if the merged one fails
/// its certificate or its goal check.
fn merge(
    cx: &Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    motions: Vec<Motion>,
    calls: Vec<SteerCall>,
) -> (Vec<Motion>, Vec<SteerCall>) {
    let mut out: Vec<Motion> = Vec::with_capacity(motions.len());
    let mut cc: Vec<SteerCall> = Vec::with_capacity(calls.len());
    let mut merged = false;
    let mut next = 0;
    for c in &calls {
        if c.first != next || c.first + c.len > motions.len() {
            return (motions, calls);
        }
        next = c.first + c.len;
        let this = constant_of(&motions, c);
        let last = cc.last().and_then(|l| constant_of(&out, l));
        if let (Some((u1, u2, d)), Some((v1, v2, e))) = (this, last)
            && u1.to_bits() == v1.to_bits()
            && u2.to_bits() == v2.to_bits()
        {
            let k = out.len() - 1;
            out[k] = Motion::Constant {
                u1,
                u2,
                duration: d + e,
            };
            if let Some(l) = cc.last_mut() {
                l.to = c.to;
            }
            merged = true;
            continue;
        }
        let first = out.len();
        out.extend_from_slice(&motions[c.first..c.first + c.len]);
        cc.push(SteerCall { first, ..*c });
    }
    if !merged || next != motions.len() || !certified(cx, start, goal, &out) {
        return (motions, calls);
    }
    (out, cc)
}

/// Step 2 of the pass (module docs): motions, calls, accepted shortcuts,
/// and whether the time limit cut it short.
fn greedy(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    mut motions: Vec<Motion>,
    mut calls: Vec<SteerCall>,
) -> (Vec<Motion>, Vec<SteerCall>, usize, bool) {
    let mut budget = GREEDY_CALLS_PER_CALL.saturating_mul(calls.len());
    let mut accepted = 0;
    let mut i = 0;
    let first = |calls: &[SteerCall], motions: &[Motion], c: usize| {
        calls.get(c).map_or(motions.len(), |k| k.first)
    };
    while i + 2 <= calls.len() && budget > 0 {
        if cx.out_of_time() {
            return (motions, calls, accepted, true);
        }
        let n = calls.len();
        let mi = first(&calls, &motions, i);
        let qa = calls[i].from;
        // Candidates: farthest first, each once, each possibly cheaper
        // (the straight distance bounds any bridge's cost below).
        let mut js: Vec<(usize, f64)> = Vec::with_capacity(GREEDY_SPANS.len());
        for s in GREEDY_SPANS {
            let j = (i + s).min(n);
            if j < i + 2 || js.iter().any(|c| c.0 == j) {
                continue;
            }
            let old = penalized(cx, &motions[mi..first(&calls, &motions, j)]);
            let qb = calls[j - 1].to;
            if cost_lower_bound(&cx.rig, &qa, &qb) < old - 0.05 {
                js.push((j, old));
            }
        }
        js.truncate(budget);
        if js.is_empty() {
            i += 1;
            continue;
        }
        budget -= js.len();
        cx.calls += js.len();
        let (world, rig, margin, deadline) = (cx.world, cx.rig, cx.opt.margin, cx.deadline);
        let bridges: Vec<Option<Vec<Motion>>> = js
            .par_iter()
            .map(|&(j, old)| {
                if deadline.expired() {
                    return None;
                }
                quick_steer_screened(
                    world,
                    &rig,
                    margin,
                    &qa,
                    &calls[j - 1].to,
                    deadline,
                    Some(old),
                )
            })
            .collect();
        let mut took = false;
        for (&(j, _), b) in js.iter().zip(bridges) {
            let Some(b) = b else { continue };
            let mj = first(&calls, &motions, j);
            if penalized(cx, &b) >= penalized(cx, &motions[mi..mj]) - 1e-9 {
                continue;
            }
            let mut cand: Vec<Motion> = motions[..mi].to_vec();
            cand.extend_from_slice(&b);
            cand.extend_from_slice(&motions[mj..]);
            if penalized(cx, &cand) >= penalized(cx, &motions) - 1e-9
                || !certified(cx, start, goal, &cand)
            {
                continue;
            }
            let shift = mi + b.len();
            let mut cc: Vec<SteerCall> = calls[..i].to_vec();
            cc.push(SteerCall {
                first: mi,
                len: b.len(),
                from: qa,
                to: calls[j - 1].to,
            });
            cc.extend(calls[j..].iter().map(|k| SteerCall {
                first: k.first - mj + shift,
                ..*k
            }));
            motions = cand;
            calls = cc;
            accepted += 1;
            took = true;
            break;
        }
        if !took {
            i += 1;
        }
    }
    (motions, calls, accepted, false)
}
