//! The goal repair of an assembled trailer path: the last steering calls
//! replaced by exact steering from the simulated state where they begin.

use super::ctx::Ctx;
use super::motion::{Motion, MotionLaw, SteerCall, simulate};
use super::steer::quick_steer;
use crate::error::Error;
use hitch_core::Deadline;
use hitch_trailer::TrailerPose;

/// Closes the goal error of an assembled RRT-Connect path (and of any
/// path of `auto` or `laumond` that misses the goal by more than `1e-7`,
/// the acceptance bound). The goal
/// tree's primitives are driven back from the bridge to the goal, and
/// where that drives the trailer in its unstable direction (reversing)
/// the `≈ 1e-9` end error of the bridge grows (up to `3e-6`
/// over 20 primitives). If the simulated end misses the goal by more than
/// `1e-9`, the last `k = 1, 2, 3, 4, 6, 8` calls are replaced by the first
/// stage of exact steering ([`quick_steer`], certified) from the
/// simulated state where they begin straight to the goal: the first whose
/// end is within `1e-9` is kept, else the closest within `1e-7` (the
/// planner's acceptance bound). An error if none is.
pub(crate) fn repair_tail(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    motions: Vec<Motion>,
    calls: Vec<SteerCall>,
) -> Result<(Vec<Motion>, Vec<SteerCall>), Error> {
    let (world, rig, margin) = (cx.world, cx.rig, cx.opt.margin);
    let tr = simulate(&rig, start, &motions)?;
    let miss = hitch_planner::piece::pose_error(&tr.end(), &goal);
    if miss <= 1e-9 {
        return Ok((motions, calls));
    }
    let law = MotionLaw::new(&motions)?;
    let knots = law.knots();
    let mut second: Option<(f64, Vec<Motion>, Vec<SteerCall>)> = None;
    for k in [1, 2, 3, 4, 6, 8] {
        if k > calls.len() {
            break;
        }
        let c = calls[calls.len() - k];
        // From the simulated state where the call begins (a Laumond call's
        // `from` is the guide's state, off by the errors accumulated so far).
        let from = if c.first == 0 {
            start
        } else {
            tr.pose_at(knots[c.first])?
        };
        cx.calls += 1;
        // No deadline: the path is found, only its end is mended.
        let Some(m) = quick_steer(world, &rig, margin, &from, &goal, Deadline::none()) else {
            continue;
        };
        let mut out = motions[..c.first].to_vec();
        let mut cc = calls[..calls.len() - k].to_vec();
        cc.push(SteerCall {
            first: c.first,
            len: m.len(),
            from,
            to: goal,
        });
        out.extend(m);
        let end = simulate(&rig, start, &out)?.end();
        let e = hitch_planner::piece::pose_error(&end, &goal);
        if e <= 1e-9 {
            return Ok((out, cc));
        }
        if e < miss && e <= 1e-7 && second.as_ref().is_none_or(|s| e < s.0) {
            second = Some((e, out, cc));
        }
    }
    // Else the closest repair within the planner's acceptance bound 1e-7.
    if let Some((_, out, cc)) = second {
        return Ok((out, cc));
    }
    Err(Error::NoPath {
        reason: format!(
            "the assembled path ends {miss:.1e} from the goal and no exact steering from its last 8 calls closes the gap"
        ),
    })
}
