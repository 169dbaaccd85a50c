//! The state of one trailer query: world, rig, options, clock, counters.

use super::certify::check_motion;
use super::motion::Motion;
use super::rig::Rig;
use super::steer::quick_steer_screened;
use crate::options::{Options, Progress};
use hitch_core::Deadline;
use hitch_planner::{Method, PlanOptions};
use hitch_trailer::TrailerPose;
use hitch_world::World;

pub(crate) struct Ctx<'a> {
    pub(crate) world: &'a World,
    pub(crate) rig: Rig,
    pub(crate) opt: &'a Options,
    /// The time limit.
    pub(crate) deadline: Deadline,
    pub(crate) calls: usize,
    pub(crate) progress: Option<Progress<'a>>,
}

impl Ctx<'_> {
    pub(crate) fn report(&self, stage: &str, f: f64) {
        if let Some(p) = self.progress {
            p(stage, f);
        }
    }
}

impl Ctx<'_> {
    pub(crate) fn out_of_time(&self) -> bool {
        self.deadline.expired()
    }

    /// Exact steering `a → b` with the joint limit, certified; the time
    /// limit is passed to the steering (it stops within one Newton
    /// iteration once passed).
    pub(crate) fn steer(&mut self, a: &TrailerPose, b: &TrailerPose) -> Option<Vec<Motion>> {
        self.calls += 1;
        let o = PlanOptions {
            method: Method::Exact,
            phi_max: Some(self.rig.phi_max),
            seed: self.opt.seed,
            deadline: self.deadline,
            ..PlanOptions::default()
        };
        let p = hitch_planner::plan(&self.rig.robot, a, b, &o).ok()?;
        let m: Vec<Motion> = p.pieces.iter().map(|x| Motion::Steered(*x)).collect();
        check_motion(self.world, &self.rig, *a, &m, self.opt.margin)?;
        Some(m)
    }

    /// [`quick_steer_screened`], counted.
    pub(crate) fn steer_quick(&mut self, a: &TrailerPose, b: &TrailerPose) -> Option<Vec<Motion>> {
        self.calls += 1;
        quick_steer_screened(
            self.world,
            &self.rig,
            self.opt.margin,
            a,
            b,
            self.deadline,
            None,
        )
    }
}
