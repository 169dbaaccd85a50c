//! SVG drawings of car paths, reusable by the planner (obstacles are
//! polygons).
//!
//! A [`Scene`] collects items in world coordinates (x right, y up) and
//! writes one self-contained SVG: a grid with labelled coordinates, a scale
//! bar, the items, and a legend. Paths are drawn exactly: straight
//! segments as lines and arcs as SVG elliptic-arc commands of radius `R`
//! (split into pieces of at most a quarter turn); forward segments solid,
//! reverse segments dashed, cusps as dots. Cars are drawn as oriented
//! rectangles with an arrow in the driving direction; the rectangle's rear
//! edge centre is near the pose (the rear-axle midpoint).
//!
//! ```
//! use hitch_car::{Pose, reeds_shepp, svg::{DrawPath, Scene}};
//! let (s, g) = (Pose::new(0.0, 0.0, 0.0), Pose::new(0.0, 2.0, 0.0));
//! let p = reeds_shepp::shortest(s, g, 1.0)?;
//! let mut scene = Scene::new();
//! scene.path(&p, "#1f77b4");
//! scene.car(s, 1.0, "#2ca02c", "start");
//! scene.car(g, 1.0, "#d62728", "goal");
//! let text = scene.to_svg(800.0);
//! assert!(text.starts_with("<svg") && text.contains("</svg>"));
//! # Ok::<(), hitch_car::Error>(())
//! ```

use crate::path::{Gear, Path, Steer};
use crate::pose::Pose;
use std::f64::consts::FRAC_PI_2;

/// The drawing of every figure of hitch, [`hitch_core::draw::Scene`],
/// re-exported; car paths are drawn on it by [`DrawPath::path`].
pub use hitch_core::draw::Scene;
use hitch_core::draw::palette;

/// Car paths on a [`Scene`]: `use hitch_car::svg::DrawPath;` and call
/// `scene.path(&path, color)`.
pub trait DrawPath {
    /// A car path: lines and exact arcs; reverse segments dashed, cusps as
    /// dots. Also adds the turning circles of the first and last arc, faint
    /// and dashed, so the tangencies can be checked by eye.
    fn path(&mut self, path: &Path, color: &str) -> &mut Self;
}

impl DrawPath for Scene {
    fn path(&mut self, path: &Path, color: &str) -> &mut Self {
        let r = path.radius();
        let mut p = path.start();
        let mut last_gear: Option<Gear> = None;
        let segs = path.segments();
        for (i, seg) in segs.iter().enumerate() {
            if seg.length <= 0.0 {
                continue;
            }
            if last_gear.is_some_and(|g| g != seg.gear) {
                // A cusp, at the end of the segment drawn before (already
                // inside the drawn area).
                self.dot(p.x, p.y, 0.08 * r, "#000");
            }
            last_gear = Some(seg.gear);
            let dashed = seg.gear == Gear::Backward;
            if seg.steer == Steer::Straight {
                let q = seg.end(p, r);
                self.line((p.x, p.y), (q.x, q.y), color, 0.05 * r, dashed);
                p = q;
            } else {
                let turn = seg.turn(r).abs();
                let pieces = (turn / FRAC_PI_2).ceil().max(1.0) as usize;
                let step = seg.length / pieces as f64;
                let ccw = seg.turn(r) > 0.0;
                let mut pts = vec![(p.x, p.y)];
                let mut q = p;
                for k in 1..=pieces {
                    q = seg.advance(p, r, step * k as f64);
                    pts.push((q.x, q.y));
                }
                if i == 0 || i + 1 == segs.len() {
                    // The turning circle: the arc's centre is R to its side.
                    let k = seg.steer.sign();
                    let (cx, cy) = (p.x - k * r * p.theta.sin(), p.y + k * r * p.theta.cos());
                    self.circle(cx, cy, r, "#bbbbbb", true);
                }
                self.arc(&pts, r, ccw, color, 0.05 * r, dashed);
                p = q;
            }
        }
        self.include(p.x, p.y);
        self
    }
}

/// One path with its start and goal cars, a title and a legend: the drawing
/// of `hitch dubins|markov|reeds-shepp --svg`.
pub fn path_svg(path: &Path, goal: Option<Pose>, title: &str) -> String {
    let mut s = Scene::new();
    s.title(title);
    let car = 0.6 * path.radius();
    s.legend(
        "#1f77b4",
        &format!(
            "{}  length {:.6}  cusps {}",
            path.word(),
            path.length(),
            path.cusps()
        ),
    );
    s.legend(
        "#999999",
        "solid: forward, dashed: reverse, dot: cusp; grey dashed: turning circles",
    );
    s.path(path, "#1f77b4");
    s.car(path.start(), car, palette::START, "start");
    match goal {
        Some(g) => s.car(g, car, palette::GOAL, "goal"),
        None => {
            let e = path.end_pose();
            s.circle(e.x, e.y, 0.15 * path.radius(), palette::GOAL, false)
                .text(e.x, e.y, " goal", palette::GOAL_TEXT)
        }
    };
    s.to_svg(900.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Model, Segment};

    #[test]
    fn arcs_have_the_right_sweep_and_reverse_is_dashed() {
        let seg = |steer, gear, length| Segment {
            steer,
            gear,
            length,
        };
        let p = Path::from_segments(
            Pose::ORIGIN,
            1.0,
            Model::ReedsShepp,
            &[
                seg(Steer::Left, Gear::Forward, 1.0),
                seg(Steer::Right, Gear::Backward, 4.0),
            ],
        );
        let mut s = Scene::new();
        s.path(&p, "#123456");
        let svg = s.to_svg(400.0);
        // A counter-clockwise world arc (left, forward) has sweep-flag 0 on
        // the y-down screen; the backward right arc turns the heading up
        // again (counter-clockwise too), split into 3 pieces ≤ π/2.
        let arcs: Vec<&str> = svg.matches(" A ").collect();
        assert_eq!(arcs.len(), 1 + 3);
        assert!(svg.contains("stroke-dasharray=\"8 5\""));
        assert!(svg.contains(" 0 0 0 "));
        // A cusp dot between the two segments.
        assert!(svg.contains("<circle"));
        let full = path_svg(&p, Some(p.end_pose()), "t");
        assert!(full.contains("start") && full.contains("goal") && full.contains("grid step"));
    }
}
