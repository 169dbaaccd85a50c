//! Shortcuts of a trailer path between steering-call boundaries.

use super::certify::check_motion;
use super::ctx::{Ctx, deadline_of};
use super::motion::{Motion, SteerCall, cusps};
use super::steer::quick_steer;
use hitch_core::Rng;
use hitch_trailer::TrailerPose;

/// Shortcut candidates steered in parallel per round.
pub(crate) const SHORTCUT_BATCH: usize = 4;

/// Longest stretch (in motions) a shortcut replaces.
pub(crate) const MAX_SHORTCUT_SPAN: usize = 8;

/// Random shortcuts of a trailer path (module docs of [`crate::trailer`],
/// step 5): `draws` draws of two steering-call boundaries `i < j`
/// (at most [`MAX_SHORTCUT_SPAN`] calls apart), the stretch between them
/// replaced by [`quick_steer`]'s bridge when that is certified, cheaper
/// (`cost + cusp_penalty · cusps`) and the whole path still ends at the
/// goal. Returns the motions, the calls, the number of accepted shortcuts,
/// and whether the time limit cut it short.
pub(crate) fn shortcut(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    mut motions: Vec<Motion>,
    mut calls: Vec<SteerCall>,
    draws: usize,
) -> (Vec<Motion>, Vec<SteerCall>, usize, bool) {
    let (world, rig, options, t0) = (cx.world, cx.rig, cx.opt, cx.t0);
    let rig = &rig;
    let cost_of = |m: &[Motion]| {
        m.iter().map(Motion::cost).sum::<f64>() + options.cusp_penalty * cusps(m) as f64
    };
    // Shortcut optimization between steering-call boundaries, in rounds of
    // SHORTCUT_BATCH candidates steered in parallel (rayon); the best
    // accepted candidate of a round (largest gain, ties by draw order)
    // wins, so the result does not depend on the number of threads.
    let mut rng = Rng(options.seed ^ 0x0074_7261_696c_6572);
    let mut shortcuts = 0;
    let mut timed_out = false;
    let mut best = cost_of(&motions);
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
    (motions, calls, shortcuts, timed_out)
}
