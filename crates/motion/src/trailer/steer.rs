//! The local planner: hitch's exact steering of the true system,
//! certified along the way.

use super::certify::check_motion;
use super::motion::Motion;
use super::rig::Rig;
use hitch_core::Deadline;
use hitch_planner::{Method, PlanOptions};
use hitch_trailer::TrailerPose;
use hitch_world::World;

/// The first stage of exact steering only (fails fast, ≈ 1–10 ms): the
/// nilpotent step in the corrected chart split in 3 pieces, refined by
/// [`hitch_planner::exact::refine_with`] to `ε ≤ 1e-9`, certified by
/// [`check_motion`] (joint limit included). `deadline` (the planner's time
/// limit) stops the refinement within one Newton iteration once passed
/// ([`Deadline::none`] when the caller must finish, e.g. the goal repair).
pub(crate) fn quick_steer(
    world: &World,
    rig: &Rig,
    margin: f64,
    a: &TrailerPose,
    b: &TrailerPose,
    deadline: Deadline,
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
/// joint limit `φ_max`, seed 0), certified by [`check_motion`];
/// `deadline` (the planner's time limit) is the steering's
/// `PlanOptions::deadline`.
pub(crate) fn exact_steer(
    world: &World,
    rig: &Rig,
    margin: f64,
    a: &TrailerPose,
    b: &TrailerPose,
    deadline: Deadline,
) -> Option<Vec<Motion>> {
    let o = PlanOptions {
        method: Method::Exact,
        phi_max: Some(rig.phi_max),
        deadline,
        ..PlanOptions::default()
    };
    let p = hitch_planner::plan(&rig.robot, a, b, &o).ok()?;
    let m: Vec<Motion> = p.pieces.iter().map(|x| Motion::Steered(*x)).collect();
    check_motion(world, rig, *a, &m, margin)?;
    Some(m)
}
