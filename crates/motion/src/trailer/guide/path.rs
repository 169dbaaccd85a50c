//! A guide path and what the robot and axle guides share: the body
//! rectangles, the car planner's options, the freeness check, and the
//! sampling of the car plan into arc-length points with curvature.

use super::super::rig::Rig;
use crate::car::CarPlan;
use crate::options::Options;
use hitch_car::Pose;
use hitch_trailer::{TrailerPose, wrap_angle};
use hitch_world::{Footprint, World};

/// Integration step of the joint angle along the guide (metres), and the
/// spacing of its stored states.
pub(crate) const DS: f64 = 0.05;

/// A guide: states of the rig every ≤ 0.05 m of arc length, and the indices
/// of the cusps.
#[derive(Debug, Clone)]
pub struct Guide {
    /// The states, from the start to the goal (both exact).
    pub states: Vec<TrailerPose>,
    /// Arc length of each state along the car path.
    pub s: Vec<f64>,
    /// Indices where the natural joint angles of two sections (or of a
    /// section and the start's or goal's `φ`) do not meet.
    pub junctions: Vec<usize>,
    /// Indices into `states` where the gear changes (and the two ends).
    pub stops: Vec<usize>,
    /// Length of the car path (metres).
    pub length: f64,
    /// Its cusps.
    pub cusps: usize,
    /// `(R, pad)` of the guide.
    pub params: (f64, f64),
    /// `true` for an axle guide ([`super::axle_guide`]).
    pub axle: bool,
}

impl Guide {
    /// The guide with its end states set to the exact `start` and `goal`
    /// (the goal's heading unwrapped next to the last state's, so the
    /// states stay continuous in `θ`).
    pub(super) fn closed(
        mut states: Vec<TrailerPose>,
        start: &TrailerPose,
        goal: &TrailerPose,
        (s, junctions, stops): (Vec<f64>, Vec<usize>, Vec<usize>),
        car: &CarPlan,
        params: (f64, f64),
        axle: bool,
    ) -> Guide {
        if let Some(first) = states.first_mut() {
            *first = *start;
        }
        if let Some(last) = states.last_mut() {
            let prev = last.theta;
            *last = TrailerPose {
                theta: prev + wrap_angle(goal.theta - prev),
                ..*goal
            };
        }
        Guide {
            states,
            s,
            junctions,
            stops,
            length: car.length,
            cusps: car.cusps,
            params,
            axle,
        }
    }
}

/// `([length, width, rear overhang] of the robot, … of the trailer)`, or
/// `None` if a body is not a rectangle (shared by [`envelope`] and
/// [`axle_envelope`]).
pub(super) fn rectangles(rig: &Rig) -> Option<([f64; 3], [f64; 3])> {
    let dims = |f: Footprint| match f {
        Footprint::Rectangle {
            length,
            width,
            rear_overhang,
        } => Some([length, width, rear_overhang]),
        _ => None,
    };
    Some((dims(rig.body)?, dims(rig.trailer)?))
}

/// The car planner's options for a guide: the planner's, with the margin
/// at most [`GUIDE_MARGIN`] (the guide only guides: its states are checked
/// against the planner's margin, and every piece is certified with it).
pub(super) fn car_options(options: &Options) -> Options {
    Options {
        margin: options.margin.min(GUIDE_MARGIN),
        ..*options
    }
}

/// Largest clearance margin of the car planner for a guide (metres).
pub(super) const GUIDE_MARGIN: f64 = 0.02;

/// `g` if its states are free (every clearance ≥ the margin) except at
/// junctions: a guide whose own states collide (the trailer off-tracking
/// beyond the pad, or the joint limit) cannot be subdivided into
/// certified pieces.
pub(super) fn free_guide(world: &World, rig: &Rig, g: Guide, options: &Options) -> Option<Guide> {
    let free = g.states.iter().enumerate().all(|(k, q)| {
        g.junctions.contains(&k)
            || rig
                .clearances(world, q)
                .iter()
                .all(|c| *c >= options.margin)
    });
    free.then_some(g)
}

/// A sample of a car path: pose, gear `±1`, curvature `k/R` and length
/// of the step that arrives at it.
pub(super) struct P {
    pub(super) pose: Pose,
    pub(super) gear: f64,
    pub(super) kappa: f64,
    pub(super) h: f64,
}

/// The car path sampled at `≤ DS` on every segment, from `start`.
pub(super) fn sample(car: &CarPlan, start: Pose) -> Vec<P> {
    let mut pts = vec![P {
        pose: start,
        gear: 0.0,
        kappa: 0.0,
        h: 0.0,
    }];
    for path in &car.pieces {
        let r = path.radius();
        let mut from = path.start();
        for seg in path.segments() {
            if seg.length <= 0.0 {
                continue;
            }
            let n = (seg.length / DS).ceil().max(1.0) as usize;
            for i in 1..=n {
                let s = seg.length * i as f64 / n as f64;
                pts.push(P {
                    pose: seg.advance(from, r, s),
                    gear: seg.gear.sign(),
                    kappa: seg.steer.sign() / r,
                    h: seg.length / n as f64,
                });
            }
            from = seg.end(from, r);
        }
    }
    if pts.len() > 1 {
        pts[0].gear = pts[1].gear;
    }
    pts
}

/// Sections: maximal runs of one gear, as the indices where the gear
/// changes, with the two ends (the arriving step of state `k` is
/// `k − 1 → k`).
pub(super) fn gear_stops(pts: &[P]) -> Vec<usize> {
    let n = pts.len();
    let mut stops = vec![0];
    for k in 1..n.saturating_sub(1) {
        if (pts[k + 1].gear > 0.0) != (pts[k].gear > 0.0) {
            stops.push(k);
        }
    }
    stops.push(n - 1);
    stops
}
