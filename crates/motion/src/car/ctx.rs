//! The state of one car query: world, body, options, clock, counters.

use std::time::Instant;

use crate::options::{Options, Progress};
use hitch_car::{Path, Pose, reeds_shepp};
use hitch_core::Deadline;
use hitch_world::check::check_path;
use hitch_world::{Footprint, World};

pub(crate) struct Ctx<'a> {
    pub(crate) world: &'a World,
    pub(crate) fp: &'a Footprint,
    pub(crate) radius: f64,
    pub(crate) opt: &'a Options,
    pub(crate) t0: Instant,
    /// The time limit.
    pub(crate) deadline: Deadline,
    pub(crate) calls: usize,
    /// Steering-call count at which the current subdivision gives up.
    pub(crate) budget: usize,
    pub(crate) progress: Option<Progress<'a>>,
}

impl Ctx<'_> {
    pub(crate) fn out_of_time(&self) -> bool {
        self.deadline.expired()
    }

    pub(crate) fn steer(&mut self, a: Pose, b: Pose) -> Option<Path> {
        self.calls += 1;
        reeds_shepp::shortest(a, b, self.radius).ok()
    }

    pub(crate) fn free(&self, p: &Path) -> bool {
        check_path(self.world, self.fp, p, self.opt.margin).is_some()
    }

    pub(crate) fn pose_free(&self, q: Pose) -> bool {
        self.world.clearance(self.fp, q) >= self.opt.margin
    }
}
