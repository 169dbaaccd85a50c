//! The result of the car planner.

use crate::error::Error;
use hitch_car::{Path, Pose};
use hitch_world::check::Clearance;
use hitch_world::geom::Point;

/// A planned car path: consecutive Reeds–Shepp pieces and their certificate.
#[derive(Debug, Clone)]
pub struct CarPlan {
    /// The pieces; each starts where the previous ends (to `1e-9`).
    pub pieces: Vec<Path>,
    /// Total length (metres).
    pub length: f64,
    /// Gear changes along the whole path (inside and between pieces).
    pub cusps: usize,
    /// Clearance certificate of the whole path.
    pub clearance: Clearance,
    /// Planning time, seconds.
    pub seconds: f64,
    /// The holonomic path of the footprint centre (string-pulled).
    pub holonomic: Vec<Point>,
    /// Which holonomic stage gave the path: `outer disk`, `mid disk` or
    /// `footprint (x, y, θ)` (see the module docs).
    pub holonomic_method: &'static str,
    /// Reeds–Shepp steering calls made.
    pub steer_calls: usize,
    /// Shortcuts accepted by the optimization.
    pub shortcuts: usize,
    /// Length before the optimization.
    pub initial_length: f64,
    /// `true` if the time limit ended the optimization early.
    pub timed_out: bool,
}

impl CarPlan {
    /// Pose at arc length `s` (clamped to `[0, length]`).
    pub fn pose_at(&self, s: f64) -> Pose {
        let mut rest = if s.is_nan() { 0.0 } else { s.max(0.0) };
        for p in &self.pieces {
            let l = p.length();
            if rest <= l {
                return p.pose_at(rest);
            }
            rest -= l;
        }
        self.end_pose()
    }

    /// The final pose.
    pub fn end_pose(&self) -> Pose {
        self.pieces.last().map_or(Pose::ORIGIN, Path::end_pose)
    }

    /// Poses every `step` along each piece (each piece's end included).
    pub fn sample(&self, step: f64) -> Result<Vec<Pose>, Error> {
        let mut out = Vec::new();
        for p in &self.pieces {
            out.extend(p.sample(step)?);
        }
        Ok(out)
    }
}
